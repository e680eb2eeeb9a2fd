//! What every law shares: the data it evaluates into ([`ControllerData`]), the nominal model's
//! terms at the measured state, the finiteness checks and the torque limits.

use exo_model::{ArmDynamics, ArmState, JointMatrix, JointVector};

use crate::observer::ObserverState;
use crate::reference::ReferenceSample;
use crate::ControlError;

/// Observer state and the last step's outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerData {
    /// Observer state (w, z).
    pub observer: ObserverState,
    /// Position error e1 = x1 − x_d (rad).
    pub e1: JointVector,
    /// Velocity error e2 = x2 − ẋ_d (rad/s).
    pub e2: JointVector,
    /// Sliding variable s, eq (19).
    pub s: JointVector,
    /// Auxiliary sliding variable s_o = e2 − w, eq (14).
    pub s_o: JointVector,
    /// Disturbance estimate v_o (rad/s²).
    pub v_o: JointVector,
    /// Control acceleration u, eq (21) (rad/s²); with torque limits, the acceleration M⁻¹ τ of the
    /// applied torque.
    pub u: JointVector,
    /// Joint torque applied: τ = M(q) u, clipped to the torque limits if any (N·m).
    pub tau: JointVector,
    /// Joint torque the law asks for, before the limits (N·m).
    pub tau_commanded: JointVector,
    /// u − M⁻¹(C x2 + G) − ẍ_d: the rate of e2 the nominal model predicts without disturbance
    /// (rad/s²). Passive observers advance with it.
    pub e2_rate_model: JointVector,
    /// Super-twisting state ν (rad/s²); stays 0 for the other switching forms.
    pub twisting: JointVector,
    /// The nominal inertia matrix M̂(q) at the measured state (kg·m²).
    pub nominal_mass: JointMatrix,
    /// Acceleration of the reaching term, −(n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1),
    /// with the sign it enters u (rad/s²); 0 for laws without it.
    pub u_reach: JointVector,
    /// Acceleration of the switching term (−k1 sgn s or its variant) (rad/s²); 0 for laws
    /// without it.
    pub u_switching: JointVector,
    /// z_k of the implicit observer's last evaluation, which `advance` stores (rad/s²).
    pub observer_z_next: JointVector,
    /// The period of the last `advance` (s), which the implicit forms take as the next one; 0
    /// before the first.
    pub period_s: f64,
    /// Number of completed steps.
    pub steps: u64,
    /// Whether the outputs belong to the current sample (set by `evaluate`, cleared by `advance`).
    pub evaluated: bool,
}

impl ControllerData {
    /// Fresh data with observer initial conditions w(0) and z(0).
    pub fn new(w0: JointVector, z0: JointVector) -> Self {
        Self {
            observer: ObserverState { w: w0, z: z0 },
            ..Self::default()
        }
    }

    /// The torques of the reaching term, the switching term and the disturbance compensation
    /// (−M̂ v_o), in that order (N·m): a diagnostic of where peaks and chattering come from. Computed
    /// on demand, so that a loop that does not record them does not pay three products by M̂.
    #[inline]
    pub fn torque_terms(&self) -> [JointVector; 3] {
        let m = &self.nominal_mass;
        [m * self.u_reach, m * self.u_switching, -(m * self.v_o)]
    }
}

/// Checks the measurement and the reference, then evaluates the nominal model at the measured
/// state and factors its mass matrix (shared by every law). Always inlined: returned by value, its
/// 60-number result was copied twice per step (callgrind).
#[inline(always)]
pub(crate) fn nominal_terms<A: ArmDynamics>(
    nominal: &A,
    measured: &ArmState,
    reference: &ReferenceSample,
) -> Result<
    (
        exo_model::DynamicsTerms,
        nalgebra::Cholesky<f64, nalgebra::U5>,
    ),
    ControlError,
> {
    // One test for all 25 inputs (0·x is ±0 for a finite x, NaN otherwise); the named checks run only
    // to say which input failed.
    let inputs = [
        &measured.q,
        &measured.qd,
        &reference.q,
        &reference.qd,
        &reference.qdd,
    ];
    let spread: f64 = inputs.iter().flat_map(|v| v.iter()).map(|x| 0.0 * x).sum();
    if spread != 0.0 {
        check_finite("q", &measured.q)?;
        check_finite("qd", &measured.qd)?;
        check_finite("q_d", &reference.q)?;
        check_finite("qd_d", &reference.qd)?;
        check_finite("qdd_d", &reference.qdd)?;
    }
    let terms = nominal.terms(&measured.q, &measured.qd);
    let chol = terms.mass.cholesky().ok_or(ControlError::Model(
        exo_model::ModelError::MassMatrixNotPositiveDefinite {
            q: measured.q.into(),
        },
    ))?;
    Ok((terms, chol))
}

pub(crate) fn check_finite(quantity: &'static str, v: &JointVector) -> Result<(), ControlError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(joint) => Err(ControlError::NonFiniteInput {
            quantity,
            joint: joint + 1,
            value: v[joint],
        }),
    }
}

/// Checks torque limits: each finite and > 0.
pub(crate) fn validate_limits(limits_nm: JointVector) -> Result<JointVector, ControlError> {
    match limits_nm.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
        None => Ok(limits_nm),
        Some(j) => Err(ControlError::InvalidGain {
            table: String::new(),
            field: "torque_limits_nm",
            rule: "each limit must be finite and > 0",
            got: format!("joint {}: {}", j + 1, limits_nm[j]),
        }),
    }
}

/// τ clipped to ±limits, or `None` when no limit is exceeded (the common case costs no copy).
#[inline]
pub(crate) fn clip_to_limits(
    tau: &JointVector,
    limits: Option<&JointVector>,
) -> Option<JointVector> {
    let limit = limits?;
    tau.iter()
        .zip(limit.iter())
        .any(|(t, l)| t.abs() > *l)
        .then(|| tau.zip_map(limit, |t, l| t.clamp(-l, l)))
}
