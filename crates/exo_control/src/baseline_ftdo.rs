//! The classical baselines fed by the paper's disturbance observer: the same FTDO (or FTO) that
//! feeds the NTSMC, its estimate fed forward, so that a comparison shows what the fixed-time
//! surface adds over the observer.
//!
//! ```text
//!   computed torque + observer   τ = M̂(q) (ẍ_d − Kp e1 − Kd e2 − v_o) + Ĉ(q, q̇) q̇ + Ĝ(q)
//!   PD + gravity + observer      τ = −Kp e1 − Kd e2 + Ĝ(q) − M̂(q) v_o
//! ```
//!
//! Sign convention (the NTSMC's, `controller.rs`): the plant is q̈ = M⁻¹(τ − C q̇ − G) + d, with d
//! the lumped disturbance as an acceleration (rad/s², d = M⁻¹ τ_d for an exact model); the observer
//! of eqs (13)-(16) makes v_o → d, and the law subtracts it (u = … − v_o, τ = M̂ u), so M̂ v_o is the
//! torque estimate of τ_d and −M̂ v_o cancels it.
//!
//! The observer is advanced exactly as the NTSMC's default (paper) form: explicit Euler at the
//! control period (eqs 13 and 16, no boundary layer), with ẇ = M̂⁻¹τ_applied − M̂⁻¹(Ĉ q̇ + Ĝ) − ẍ_d
//! + v_o, where τ_applied is the clipped torque when there are limits.

use exo_model::{ArmDynamics, ArmStateN, JointVectorN};

use crate::data::{check_finite, clip_to_limits, nominal_terms, ControllerData};
use crate::law::{BaselineController, BaselineKind, JointController};
use crate::observer::DisturbanceObserver;
use crate::reference::ReferenceSample;
use crate::ControlError;

/// A classical baseline (PD + gravity or computed torque) with a disturbance observer whose
/// estimate is fed forward (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineFtdoController<A, const N: usize = 5> {
    baseline: BaselineController<A, N>,
    observer: DisturbanceObserver,
}

impl<const N: usize, A: ArmDynamics<N>> BaselineFtdoController<A, N> {
    /// `baseline` (its gains and torque limits) fed by `observer`; with limits, the observer is fed
    /// the clipped torque.
    pub fn new(baseline: BaselineController<A, N>, observer: DisturbanceObserver) -> Self {
        Self { baseline, observer }
    }

    /// The baseline without the observer.
    pub fn baseline(&self) -> &BaselineController<A, N> {
        &self.baseline
    }

    /// The observer.
    pub fn observer(&self) -> &DisturbanceObserver {
        &self.observer
    }

    /// The nominal model.
    pub fn nominal(&self) -> &A {
        self.baseline.nominal()
    }
}

impl<const N: usize, A: ArmDynamics<N>> JointController<N> for BaselineFtdoController<A, N> {
    fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        let (terms, chol) = nominal_terms(self.baseline.nominal(), measured, reference)?;
        let e1 = measured.q - reference.q;
        let e2 = measured.qd - reference.qd;
        let (s_o, v_o) = self.observer.output(&data.observer, &e2);
        let pd = self.baseline.pd(&e1, &e2);
        let tau_commanded = match self.baseline.gains().kind {
            BaselineKind::PdGravity => terms.gravity - pd - terms.mass * v_o,
            BaselineKind::ComputedTorque => {
                terms.mass * (reference.qdd - pd - v_o) + terms.velocity_torque + terms.gravity
            }
        };
        check_finite("tau", &tau_commanded)?;
        let tau =
            clip_to_limits(&tau_commanded, self.baseline.torque_limits()).unwrap_or(tau_commanded);
        // As the NTSMC computes it: the applied acceleration M̂⁻¹τ and the drift M̂⁻¹(Ĉ q̇ + Ĝ).
        let drift = chol.solve(&(terms.velocity_torque + terms.gravity));
        let u_applied = chol.solve(&tau);
        *data = ControllerData {
            e1,
            e2,
            s_o,
            v_o,
            u: u_applied,
            tau,
            tau_commanded,
            e2_rate_model: u_applied - drift - reference.qdd,
            nominal_mass: terms.mass,
            evaluated: true,
            ..*data
        };
        Ok(tau)
    }

    fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError> {
        // The baseline's checks (a valid period, an evaluated sample) and step count first.
        self.baseline.advance(data, dt_s)?;
        self.observer.advance(
            &mut data.observer,
            &data.s_o,
            &data.v_o,
            &data.e2_rate_model,
            dt_s,
        );
        data.period_s = dt_s;
        Ok(())
    }
}
