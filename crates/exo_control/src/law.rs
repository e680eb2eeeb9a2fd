//! One interface for every joint-torque controller the project compares: the paper's NTSMC (with
//! the FTDO, the FTO or no observer, and in its finite-time form) and two classical baselines.
//!
//! ```text
//!   PD + gravity compensation   τ = −Kp e1 − Kd e2 + Ĝ(q)
//!   computed torque (PD)        τ = M̂(q) (ẍ_d − Kp e1 − Kd e2) + Ĉ(q, q̇) q̇ + Ĝ(q)
//! ```
//!
//! and the same two with the observer's estimate fed forward (`baseline_ftdo.rs`).
//!
//! Every law evaluates into the same [`ControllerData<N>`] (e1, e2, τ and the nominal model's
//! acceleration), so the simulation loop, the metrics and the campaign tools take any of them.

use exo_model::{ArmDynamics, ArmStateN, JointVectorN};
use serde::Deserialize;

use crate::controller::FixedTimeController;
use crate::data::{check_finite, clip_to_limits, nominal_terms, validate_limits, ControllerData};
use crate::reference::ReferenceSample;
use crate::ControlError;

/// A sampled joint-torque controller: `evaluate` at each sample, then `advance` by the period.
pub trait JointController<const N: usize = 5> {
    /// Computes τ (and the diagnostics in `data`) at the current sample without advancing any
    /// internal state; calling it again with other inputs replaces the outputs.
    fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError>;

    /// Advances the internal state (the observer, if any) by `dt_s` with the last evaluation.
    fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError>;

    /// One control period: `evaluate`, then `advance` by `dt_s`.
    fn step(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
        dt_s: f64,
    ) -> Result<JointVectorN<N>, ControlError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ControlError::InvalidStep { dt_s });
        }
        let tau = self.evaluate(data, measured, reference)?;
        self.advance(data, dt_s)?;
        Ok(tau)
    }
}

/// Which classical controller a [`BaselineGains`] describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaselineKind {
    /// τ = −Kp e1 − Kd e2 + Ĝ(q); Kp in N·m/rad, Kd in N·m·s/rad.
    PdGravity,
    /// τ = M̂(ẍ_d − Kp e1 − Kd e2) + Ĉ q̇ + Ĝ; Kp in 1/s², Kd in 1/s.
    ComputedTorque,
}

/// Gains of a classical baseline (per joint, each finite and > 0).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineGains<const N: usize = 5> {
    /// Which law.
    pub kind: BaselineKind,
    /// Proportional gains.
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub kp: [f64; N],
    /// Derivative gains.
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub kd: [f64; N],
}

impl<const N: usize> BaselineGains<N> {
    /// Every gain finite and > 0.
    pub fn validate(&self) -> Result<(), ControlError> {
        for (field, gains) in [("kp", &self.kp), ("kd", &self.kd)] {
            if let Some(j) = gains.iter().position(|k| !(k.is_finite() && *k > 0.0)) {
                return Err(ControlError::InvalidGain {
                    table: String::new(),
                    field,
                    rule: "each gain must be finite and > 0",
                    got: format!("joint {}: {}", j + 1, gains[j]),
                });
            }
        }
        Ok(())
    }
}

/// A classical controller on the nominal model: PD + gravity compensation or computed torque.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineController<A, const N: usize = 5> {
    nominal: A,
    gains: BaselineGains<N>,
    kp: JointVectorN<N>,
    kd: JointVectorN<N>,
    torque_limits: Option<JointVectorN<N>>,
}

impl<const N: usize, A: ArmDynamics<N>> BaselineController<A, N> {
    /// A baseline on `nominal`; the gains are validated.
    pub fn new(nominal: A, gains: BaselineGains<N>) -> Result<Self, ControlError> {
        gains.validate()?;
        Ok(Self {
            nominal,
            gains,
            kp: JointVectorN::from(gains.kp),
            kd: JointVectorN::from(gains.kd),
            torque_limits: None,
        })
    }

    /// Clips |τ_i| to `limits_nm[i]` (each finite and > 0).
    pub fn with_torque_limits(mut self, limits_nm: JointVectorN<N>) -> Result<Self, ControlError> {
        self.torque_limits = Some(validate_limits(limits_nm)?);
        Ok(self)
    }

    /// The gains.
    pub fn gains(&self) -> &BaselineGains<N> {
        &self.gains
    }

    /// The nominal model.
    pub fn nominal(&self) -> &A {
        &self.nominal
    }

    /// The torque limits, if any (N·m).
    pub fn torque_limits(&self) -> Option<&JointVectorN<N>> {
        self.torque_limits.as_ref()
    }

    /// The feedback Kp e1 + Kd e2.
    pub(crate) fn pd(&self, e1: &JointVectorN<N>, e2: &JointVectorN<N>) -> JointVectorN<N> {
        self.kp.component_mul(e1) + self.kd.component_mul(e2)
    }
}

impl<const N: usize, A: ArmDynamics<N>> JointController<N> for BaselineController<A, N> {
    fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        let (terms, chol) = nominal_terms(&self.nominal, measured, reference)?;
        let e1 = measured.q - reference.q;
        let e2 = measured.qd - reference.qd;
        let pd = self.pd(&e1, &e2);
        let tau_commanded = match self.gains.kind {
            BaselineKind::PdGravity => terms.gravity - pd,
            BaselineKind::ComputedTorque => {
                terms.mass * (reference.qdd - pd) + terms.velocity_torque + terms.gravity
            }
        };
        check_finite("tau", &tau_commanded)?;
        let tau =
            clip_to_limits(&tau_commanded, self.torque_limits.as_ref()).unwrap_or(tau_commanded);
        let qdd_model = chol.solve(&(tau - terms.velocity_torque - terms.gravity));
        *data = ControllerData {
            e1,
            e2,
            u: qdd_model,
            tau,
            tau_commanded,
            e2_rate_model: qdd_model - reference.qdd,
            nominal_mass: terms.mass,
            evaluated: true,
            ..*data
        };
        Ok(tau)
    }

    fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ControlError::InvalidStep { dt_s });
        }
        if !data.evaluated {
            return Err(ControlError::NotEvaluated);
        }
        data.evaluated = false;
        data.steps += 1;
        Ok(())
    }
}

impl<const N: usize, A: ArmDynamics<N>> JointController<N> for FixedTimeController<A, N> {
    #[inline]
    fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        FixedTimeController::evaluate(self, data, measured, reference)
    }

    #[inline]
    fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError> {
        FixedTimeController::advance(self, data, dt_s)
    }
}
