//! What every law shares: the data it evaluates into ([`ControllerData<N>`]), the nominal model's
//! terms at the measured state, the finiteness checks and the torque limits.

use exo_model::{ArmDynamics, ArmStateN, JointMatrixN, JointVectorN};
use nalgebra::Const;

use crate::observer::ObserverState;
use crate::reference::ReferenceSample;
use crate::ControlError;

/// Observer state and the last step's outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerData<const N: usize = 5> {
    /// Observer state (w, z).
    pub observer: ObserverState<N>,
    /// Position error e1 = x1 − x_d (rad).
    pub e1: JointVectorN<N>,
    /// Velocity error e2 = x2 − ẋ_d (rad/s).
    pub e2: JointVectorN<N>,
    /// Sliding variable s, eq (19).
    pub s: JointVectorN<N>,
    /// Auxiliary sliding variable s_o = e2 − w, eq (14).
    pub s_o: JointVectorN<N>,
    /// Disturbance estimate v_o (rad/s²).
    pub v_o: JointVectorN<N>,
    /// Control acceleration u, eq (21) (rad/s²); with torque limits, the acceleration M⁻¹ τ of the
    /// applied torque.
    pub u: JointVectorN<N>,
    /// Joint torque applied: τ = M(q) u, clipped to the torque limits if any (N·m).
    pub tau: JointVectorN<N>,
    /// Joint torque the law asks for, before the limits (N·m).
    pub tau_commanded: JointVectorN<N>,
    /// u − M⁻¹(C x2 + G) − ẍ_d: the rate of e2 the nominal model predicts without disturbance
    /// (rad/s²). Passive observers advance with it.
    pub e2_rate_model: JointVectorN<N>,
    /// Super-twisting state ν (rad/s²); stays 0 for the other switching forms.
    pub twisting: JointVectorN<N>,
    /// The nominal inertia matrix M̂(q) at the measured state (kg·m²).
    pub nominal_mass: JointMatrixN<N>,
    /// Acceleration of the reaching term, −(n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1),
    /// with the sign it enters u (rad/s²); 0 for laws without it.
    pub u_reach: JointVectorN<N>,
    /// Acceleration of the switching term (−k1 sgn s or its variant) (rad/s²); 0 for laws
    /// without it.
    pub u_switching: JointVectorN<N>,
    /// z_k of the implicit observer's last evaluation, which `advance` stores (rad/s²).
    pub observer_z_next: JointVectorN<N>,
    /// The period of the last `advance` (s), which the implicit forms take as the next one; 0
    /// before the first.
    pub period_s: f64,
    /// Number of completed steps.
    pub steps: u64,
    /// Whether the outputs belong to the current sample (set by `evaluate`, cleared by `advance`).
    pub evaluated: bool,
}

// By hand: nalgebra's `Default` needs `[[f64; N]; 1]: Default`, which a generic `N` lacks.
impl<const N: usize> Default for ControllerData<N> {
    fn default() -> Self {
        let zero = JointVectorN::<N>::zeros();
        Self {
            observer: ObserverState::default(),
            e1: zero,
            e2: zero,
            s: zero,
            s_o: zero,
            v_o: zero,
            u: zero,
            tau: zero,
            tau_commanded: zero,
            e2_rate_model: zero,
            twisting: zero,
            nominal_mass: JointMatrixN::<N>::zeros(),
            u_reach: zero,
            u_switching: zero,
            observer_z_next: zero,
            period_s: 0.0,
            steps: 0,
            evaluated: false,
        }
    }
}

impl<const N: usize> ControllerData<N> {
    /// Fresh data with observer initial conditions w(0) and z(0).
    pub fn new(w0: JointVectorN<N>, z0: JointVectorN<N>) -> Self {
        Self {
            observer: ObserverState { w: w0, z: z0 },
            ..Self::default()
        }
    }

    /// The torques of the reaching term, the switching term and the disturbance compensation
    /// (−M̂ v_o), in that order (N·m): a diagnostic of where peaks and chattering come from. Computed
    /// on demand, so that a loop that does not record them does not pay three products by M̂.
    #[inline]
    pub fn torque_terms(&self) -> [JointVectorN<N>; 3] {
        let m = &self.nominal_mass;
        [m * self.u_reach, m * self.u_switching, -(m * self.v_o)]
    }
}

/// Checks the measurement and the reference, then evaluates the nominal model at the measured
/// state and factors its mass matrix (shared by every law). Always inlined: returned by value, its
/// 60-number result was copied twice per step (callgrind).
#[inline(always)]
pub(crate) fn nominal_terms<const N: usize, A: ArmDynamics<N>>(
    nominal: &A,
    measured: &ArmStateN<N>,
    reference: &ReferenceSample<N>,
) -> Result<
    (
        exo_model::DynamicsTerms<N>,
        nalgebra::Cholesky<f64, Const<N>>,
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
    // `ok_or_else`: the error owns a list of q, built only when Cholesky fails.
    let chol = terms.mass.cholesky().ok_or_else(|| {
        ControlError::Model(exo_model::ModelError::MassMatrixNotPositiveDefinite {
            q: measured.q.iter().copied().collect(),
        })
    })?;
    Ok((terms, chol))
}

pub(crate) fn check_finite<const N: usize>(
    quantity: &'static str,
    v: &JointVectorN<N>,
) -> Result<(), ControlError> {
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
pub(crate) fn validate_limits<const N: usize>(
    limits_nm: JointVectorN<N>,
) -> Result<JointVectorN<N>, ControlError> {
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
pub(crate) fn clip_to_limits<const N: usize>(
    tau: &JointVectorN<N>,
    limits: Option<&JointVectorN<N>>,
) -> Option<JointVectorN<N>> {
    let limit = limits?;
    tau.iter()
        .zip(limit.iter())
        .any(|(t, l)| t.abs() > *l)
        .then(|| tau.zip_map(limit, |t, l| t.clamp(-l, l)))
}
