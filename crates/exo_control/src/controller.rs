//! The NTSMC fixed-time control law (eqs 19-21) fed by a disturbance observer (eqs 13-16).
//!
//! Model/Data split, as in Pinocchio: [`FixedTimeController`] is immutable (nominal model, gains,
//! precomputed exponents); [`ControllerData`] holds the observer state and the last outputs, and
//! [`crate::JointController::step`] updates it in place without allocating.

use std::f64::consts::FRAC_PI_2;

use exo_model::{ArmDynamics, ArmState, JointVector, N_JOINTS};

use crate::gains::NtsmcGains;
use crate::law::{clip_to_limits, validate_limits};
use crate::observer::{DisturbanceObserver, ObserverState};
use crate::power::OddRoot;
use crate::reference::ReferenceSample;
use crate::variant::{LawVariant, SwitchingTerm};
use crate::ControlError;

/// The roots behind every power of eqs (19) and (21), and the constant ratios.
///
/// Each base (e1, e2, s and the bracket (a s^(m2/n2) + b s^(m3/n3))) needs one root of degree n1,
/// n2, n3 or m1; every exponent is then an integer power of that root.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Roots {
    /// Degree n1: powers of e2.
    n1: OddRoot,
    /// Degree n2: powers m2/n2 of e1 and s.
    n2: OddRoot,
    /// Degree n3: powers m3/n3 of e1 and s.
    n3: OddRoot,
    /// Degree m1: the outer power n1/m1.
    m1: OddRoot,
    /// n1/m1.
    n1_over_m1: f64,
    /// m2/n2.
    m2_over_n2: f64,
    /// m3/n3.
    m3_over_n3: f64,
}

/// The fixed-time controller: nominal model, NTSMC gains and the observer that feeds it.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedTimeController<A> {
    nominal: A,
    gains: NtsmcGains,
    observer: DisturbanceObserver,
    roots: Roots,
    torque_limits: Option<JointVector>,
    finite_time_surface: bool,
    variant: LawVariant,
}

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
    /// Torque of the reaching term, M (n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1), with the
    /// sign it enters τ (N·m): a diagnostic of where peaks come from.
    pub tau_reach: JointVector,
    /// Torque of the switching term (−M k1 sgn s or its variant) (N·m).
    pub tau_switching: JointVector,
    /// Torque of the disturbance compensation, −M v_o (N·m).
    pub tau_observer: JointVector,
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
}

/// φ(x)/x for x ≥ 0 (eq 20 divided by its argument), with its limit 0 at x = 0.
///
/// This is the product φ(e2^(m1/n1−1)) · e2^(1−m1/n1) of eq (21): computing it as one function
/// removes the 0 · ∞ at e2 = 0 that the separate factors would produce.
#[inline]
pub fn phi_over_argument(x: f64, eta: f64) -> f64 {
    if x > eta {
        1.0 / x
    } else if x > 0.0 {
        (FRAC_PI_2 * (x / eta) * (x / eta)).sin() / x
    } else {
        0.0
    }
}

/// Checks the measurement and the reference, then evaluates the nominal model at the measured
/// state and factors its mass matrix (shared by every law).
#[inline]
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
    check_finite("q", &measured.q)?;
    check_finite("qd", &measured.qd)?;
    check_finite("q_d", &reference.q)?;
    check_finite("qd_d", &reference.qd)?;
    check_finite("qdd_d", &reference.qdd)?;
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

impl<A: ArmDynamics> FixedTimeController<A> {
    /// A controller for the nominal model `nominal`; the gains are validated.
    pub fn new(
        nominal: A,
        gains: NtsmcGains,
        observer: DisturbanceObserver,
    ) -> Result<Self, ControlError> {
        gains.validate()?;
        let g = &gains;
        let roots = Roots {
            n1: OddRoot::new(g.n1)?,
            n2: OddRoot::new(g.n2)?,
            n3: OddRoot::new(g.n3)?,
            m1: OddRoot::new(g.m1)?,
            n1_over_m1: g.n1 as f64 / g.m1 as f64,
            m2_over_n2: g.m2 as f64 / g.n2 as f64,
            m3_over_n3: g.m3 as f64 / g.n3 as f64,
        };
        Ok(Self {
            nominal,
            gains,
            observer,
            roots,
            torque_limits: None,
            finite_time_surface: false,
            variant: LawVariant::default(),
        })
    }

    /// The finite-time NTSM this controller reduces to without its fixed-time terms: b = 0, so
    /// s = e2^(m1/n1) + a e1^(m2/n2) and the reaching bracket is a s^(m2/n2). Both phases then
    /// converge in a time that grows with the initial error (the baseline of the fixed-time claim).
    pub fn with_finite_time_surface(mut self) -> Self {
        self.gains.b = 0.0;
        self.finite_time_surface = true;
        self
    }

    /// A practical form of the law ([`LawVariant`]: boundary layer, super-twisting, smoothed φ).
    pub fn with_variant(mut self, variant: LawVariant) -> Self {
        self.variant = variant;
        self
    }

    /// The law's variant (the paper's by default).
    pub fn variant(&self) -> &LawVariant {
        &self.variant
    }

    /// Whether this is the finite-time form (b = 0) of [`Self::with_finite_time_surface`].
    pub fn is_finite_time_surface(&self) -> bool {
        self.finite_time_surface
    }

    /// Limits |τ_i| ≤ `limits_nm[i]` (N·m, each finite and > 0). The applied torque is clipped and
    /// the observer is fed the applied torque.
    pub fn with_torque_limits(mut self, limits_nm: JointVector) -> Result<Self, ControlError> {
        self.torque_limits = Some(validate_limits(limits_nm)?);
        Ok(self)
    }

    /// The torque limits, if any (N·m).
    pub fn torque_limits(&self) -> Option<&JointVector> {
        self.torque_limits.as_ref()
    }

    /// The controller gains.
    pub fn gains(&self) -> &NtsmcGains {
        &self.gains
    }

    /// The observer.
    pub fn observer(&self) -> &DisturbanceObserver {
        &self.observer
    }

    /// The nominal model the controller inverts.
    pub fn nominal(&self) -> &A {
        &self.nominal
    }

    /// s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3), element-wise (eq 19).
    pub fn sliding_variable(&self, e1: &JointVector, e2: &JointVector) -> JointVector {
        self.sliding_law(e1, e2).0
    }

    /// The sliding variable s (eq 19) and the feedback part of eq (21), i.e. u without
    /// M⁻¹(C x2 + G) + ẍ_d − v_o:
    /// −(n1/m1)(a (m2/n2) e1^(m2/n2−1) + b (m3/n3) e1^(m3/n3−1)) e2^(2−m1/n1)
    /// −(n1/m1) φ(e2^(m1/n1−1)) e2^(1−m1/n1) (a s^(m2/n2) + b s^(m3/n3))^(n1/m1) − k1 sgn s
    /// (with the variant's φ and switching term; a super-twisting state ν = 0).
    pub fn sliding_law(&self, e1: &JointVector, e2: &JointVector) -> (JointVector, JointVector) {
        let mut s = JointVector::zeros();
        let mut feedback = JointVector::zeros();
        for i in 0..e1.len() {
            let (si, cancel, reach) = self.joint_law(e1[i], e2[i]);
            s[i] = si;
            feedback[i] =
                -cancel - reach + self.variant.switching.acceleration(si, self.gains.k1, 0.0);
        }
        (s, feedback)
    }

    /// s and the magnitudes of the cancelling and reaching terms of eq (21) for one joint.
    #[inline]
    fn joint_law(&self, e1: f64, e2: f64) -> (f64, f64, f64) {
        let (g, r) = (&self.gains, &self.roots);
        let pow = OddRoot::power;
        let root_e2 = r.n1.root(e2);
        let root2_e1 = r.n2.root(e1);
        let root3_e1 = if g.n3 == g.n2 {
            root2_e1
        } else {
            r.n3.root(e1)
        };
        let s =
            pow(e2, root_e2, g.m1) + g.a * pow(e1, root2_e1, g.m2) + g.b * pow(e1, root3_e1, g.m3);

        let surface_rate = g.a * r.m2_over_n2 * pow(e1, root2_e1, g.m2 - g.n2)
            + g.b * r.m3_over_n3 * pow(e1, root3_e1, g.m3 - g.n3);
        let cancel = r.n1_over_m1 * surface_rate * pow(e2, root_e2, 2 * g.n1 - g.m1);

        let root2_s = r.n2.root(s);
        let root3_s = if g.n3 == g.n2 { root2_s } else { r.n3.root(s) };
        let bracket = g.a * pow(s, root2_s, g.m2) + g.b * pow(s, root3_s, g.m3);
        let outer = pow(bracket, r.m1.root(bracket), g.n1);
        let phi = self
            .variant
            .phi
            .over_argument(pow(e2, root_e2, g.m1 - g.n1), g.eta);
        (s, cancel, r.n1_over_m1 * phi * outer)
    }

    /// Computes e1, e2, s, s_o, v_o, u and τ at the current sample from the measured state and the
    /// reference, without advancing the observer. Calling it again with other inputs replaces the
    /// outputs (an FMU host may set its inputs several times before stepping).
    pub fn evaluate(
        &self,
        data: &mut ControllerData,
        measured: &ArmState,
        reference: &ReferenceSample,
    ) -> Result<JointVector, ControlError> {
        let (terms, chol) = nominal_terms(&self.nominal, measured, reference)?;
        // M⁻¹ (C x2 + G): the acceleration the nominal model predicts with τ = 0, negated.
        let drift = chol.solve(&(terms.velocity_torque + terms.gravity));

        let e1 = measured.q - reference.q;
        let e2 = measured.qd - reference.qd;
        let (s_o, v_o) =
            self.observer
                .output_layered(&data.observer, &e2, self.variant.observer_layer);
        let mut s = JointVector::zeros();
        let mut reach = JointVector::zeros();
        let mut switching = JointVector::zeros();
        let mut feedback = JointVector::zeros();
        for i in 0..N_JOINTS {
            let (si, cancel, reach_i) = self.joint_law(e1[i], e2[i]);
            let switch_i = self
                .variant
                .switching
                .acceleration(si, self.gains.k1, data.twisting[i]);
            s[i] = si;
            reach[i] = -reach_i;
            switching[i] = switch_i;
            feedback[i] = -cancel - reach_i + switch_i;
        }
        let u = drift + reference.qdd - v_o + feedback;
        let tau_commanded = terms.mass * u;
        check_finite("tau", &tau_commanded)?;
        // Actuator limits: the observer must see the torque actually applied, or it would read the
        // clipped part as disturbance. With τ = M u the applied acceleration is M⁻¹ τ_applied.
        let (tau, u_applied) = match clip_to_limits(&tau_commanded, self.torque_limits.as_ref()) {
            Some(clipped) => (clipped, chol.solve(&clipped)),
            None => (tau_commanded, u),
        };
        data.e1 = e1;
        data.e2 = e2;
        data.s_o = s_o;
        data.v_o = v_o;
        data.s = s;
        data.u = u_applied;
        data.tau = tau;
        data.tau_commanded = tau_commanded;
        data.e2_rate_model = u_applied - drift - reference.qdd;
        data.tau_reach = terms.mass * reach;
        data.tau_switching = terms.mass * switching;
        data.tau_observer = -(terms.mass * v_o);
        data.evaluated = true;
        Ok(tau)
    }

    /// Advances the observer by `dt_s` with the outputs of the last [`Self::evaluate`]
    /// (explicit Euler at the control rate, eq 13 and eq 16).
    pub fn advance(&self, data: &mut ControllerData, dt_s: f64) -> Result<(), ControlError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ControlError::InvalidStep { dt_s });
        }
        if !data.evaluated {
            return Err(ControlError::NotEvaluated);
        }
        self.observer.advance_layered(
            &mut data.observer,
            &data.s_o,
            &data.v_o,
            &data.e2_rate_model,
            dt_s,
            self.variant.observer_layer,
        );
        if let SwitchingTerm::SuperTwisting { .. } = self.variant.switching {
            for i in 0..N_JOINTS {
                data.twisting[i] += self.variant.switching.state_rate(data.s[i]) * dt_s;
            }
        }
        data.evaluated = false;
        data.steps += 1;
        Ok(())
    }
}
