//! The NTSMC fixed-time control law (eqs 19-21) fed by a disturbance observer (eqs 13-16).
//!
//! Model/Data split, as in Pinocchio: [`FixedTimeController`] is immutable (nominal model, gains,
//! precomputed exponents); [`ControllerData`] holds the observer state and the last outputs, and
//! [`crate::JointController::step`] updates it in place without allocating.

use exo_model::{ArmDynamics, ArmStateN, JointVectorN};

use crate::data::{check_finite, clip_to_limits, nominal_terms, validate_limits, ControllerData};
use crate::dispatch::{self, LaneKernel};
use crate::gains::NtsmcGains;
use crate::implicit::SurfacePredictor;
use crate::lanes::{self, Lanes};
use crate::observer::DisturbanceObserver;
use crate::power::OddRoot;
use crate::reference::ReferenceSample;
use crate::variant::{LawVariant, ObserverDiscretization, SwitchingTerm};
use crate::ControlError;

/// The exponents of eqs (19) and (21).
///
/// Each base (e1, e2, s and the bracket (a s^(m2/n2) + b s^(m3/n3))) needs one root of degree n1,
/// n2, n3 or m1; every exponent is then an integer power of that root. Two implementations: the
/// gains' values read at run time ([`GainExponents`]), and Table 1's set as constants
/// ([`TableOneExponents`]), for which the compiler folds the root degrees, the integer powers and
/// their parities into straight-line code. Both run the same generic code, so they give the same
/// bits (tested). With the constants, power.rs went from 3,157 to 1,680 instructions per control
/// period of the 4.1 loop (callgrind, `bench/instructions.sh`).
trait Exponents: Copy {
    fn m1(self) -> i64;
    fn n1(self) -> i64;
    fn m2(self) -> i64;
    fn n2(self) -> i64;
    fn m3(self) -> i64;
    fn n3(self) -> i64;
    /// n1/m1.
    fn n1_over_m1(self) -> f64 {
        self.n1() as f64 / self.m1() as f64
    }
    /// m2/n2.
    fn m2_over_n2(self) -> f64 {
        self.m2() as f64 / self.n2() as f64
    }
    /// m3/n3.
    fn m3_over_n3(self) -> f64 {
        self.m3() as f64 / self.n3() as f64
    }
}

/// The exponents of validated gains, with their ratios precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GainExponents {
    m1: i64,
    n1: i64,
    m2: i64,
    n2: i64,
    m3: i64,
    n3: i64,
    n1_over_m1: f64,
    m2_over_n2: f64,
    m3_over_n3: f64,
}

impl GainExponents {
    /// The exponents of `g`; the root degrees n1, n2, n3 and m1 must be odd.
    fn new(g: &NtsmcGains) -> Result<Self, ControlError> {
        for den in [g.n1, g.n2, g.n3, g.m1] {
            OddRoot::new(den)?;
        }
        Ok(Self {
            m1: g.m1,
            n1: g.n1,
            m2: g.m2,
            n2: g.n2,
            m3: g.m3,
            n3: g.n3,
            n1_over_m1: g.n1 as f64 / g.m1 as f64,
            m2_over_n2: g.m2 as f64 / g.n2 as f64,
            m3_over_n3: g.m3 as f64 / g.n3 as f64,
        })
    }

    /// Whether these are Table 1's m1/n1 = 5/3, m2/n2 = 7/5, m3/n3 = 9/5.
    fn is_table_one(&self) -> bool {
        let t = TableOneExponents;
        (self.m1, self.n1, self.m2, self.n2, self.m3, self.n3)
            == (t.m1(), t.n1(), t.m2(), t.n2(), t.m3(), t.n3())
    }
}

impl Exponents for GainExponents {
    fn m1(self) -> i64 {
        self.m1
    }
    fn n1(self) -> i64 {
        self.n1
    }
    fn m2(self) -> i64 {
        self.m2
    }
    fn n2(self) -> i64 {
        self.n2
    }
    fn m3(self) -> i64 {
        self.m3
    }
    fn n3(self) -> i64 {
        self.n3
    }
    fn n1_over_m1(self) -> f64 {
        self.n1_over_m1
    }
    fn m2_over_n2(self) -> f64 {
        self.m2_over_n2
    }
    fn m3_over_n3(self) -> f64 {
        self.m3_over_n3
    }
}

/// Table 1's exponents as compile-time constants (the ratios fold to the same correctly rounded
/// quotients as [`GainExponents`]' run-time divisions).
#[derive(Debug, Clone, Copy)]
struct TableOneExponents;

impl Exponents for TableOneExponents {
    fn m1(self) -> i64 {
        5
    }
    fn n1(self) -> i64 {
        3
    }
    fn m2(self) -> i64 {
        7
    }
    fn n2(self) -> i64 {
        5
    }
    fn m3(self) -> i64 {
        9
    }
    fn n3(self) -> i64 {
        5
    }
}

/// The fixed-time controller: nominal model, NTSMC gains and the observer that feeds it.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedTimeController<A, const N: usize = 5> {
    nominal: A,
    gains: NtsmcGains,
    observer: DisturbanceObserver,
    exponents: GainExponents,
    /// Whether the exponents are Table 1's, run through [`TableOneExponents`]' constant path.
    table_one: bool,
    torque_limits: Option<JointVectorN<N>>,
    finite_time_surface: bool,
    variant: LawVariant,
}

/// The per-joint part of eq (21): s and the parts of the feedback acceleration (rad/s²).
#[derive(Debug, Clone, Copy)]
struct JointLaws<const N: usize> {
    s: JointVectorN<N>,
    /// The reaching term, with its sign in u.
    reach: JointVectorN<N>,
    /// The switching term, with its sign in u.
    switching: JointVectorN<N>,
    /// −(cancel term) − (reaching term): the feedback without the switching term.
    smooth: JointVectorN<N>,
    /// u without M⁻¹(C x2 + G) + ẍ_d − v_o.
    feedback: JointVectorN<N>,
}

impl<const N: usize> JointLaws<N> {
    fn zero() -> Self {
        let zero = JointVectorN::<N>::zeros();
        Self {
            s: zero,
            reach: zero,
            switching: zero,
            smooth: zero,
            feedback: zero,
        }
    }
}

/// [`JointLaws`] for one block of L lanes.
struct LaneLaws<const L: usize> {
    s: Lanes<L>,
    reach: Lanes<L>,
    switching: Lanes<L>,
    smooth: Lanes<L>,
    feedback: Lanes<L>,
}

/// The law of one sample as a [`LaneKernel`], so that [`dispatch::run`] compiles it for each
/// instruction set.
struct LawKernel<'a, A, E, const N: usize> {
    controller: &'a FixedTimeController<A, N>,
    exponents: E,
    e1: &'a JointVectorN<N>,
    e2: &'a JointVectorN<N>,
    twisting: &'a JointVectorN<N>,
}

impl<const N: usize, A: ArmDynamics<N>, E: Exponents> LaneKernel for LawKernel<'_, A, E, N> {
    type Output = JointLaws<N>;

    #[inline(always)]
    fn run<const L: usize>(self) -> JointLaws<N> {
        self.controller
            .joint_laws_with::<L, E>(self.exponents, self.e1, self.e2, self.twisting)
    }
}

/// [`FixedTimeController::evaluate`] as a [`crate::Kernel`]: the nominal model, its Cholesky
/// factor and the observer's output in the AVX2 copy too (VEX's three-operand form; the same bits).
struct EvaluateKernel<'a, A, const N: usize> {
    controller: &'a FixedTimeController<A, N>,
    data: &'a mut ControllerData<N>,
    measured: &'a ArmStateN<N>,
    reference: &'a ReferenceSample<N>,
}

impl<const N: usize, A: ArmDynamics<N>> crate::Kernel for EvaluateKernel<'_, A, N> {
    type Output = Result<JointVectorN<N>, ControlError>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        self.controller
            .evaluate_here(self.data, self.measured, self.reference)
    }
}

impl<const N: usize, A: ArmDynamics<N>> FixedTimeController<A, N> {
    /// A controller for the nominal model `nominal`; the gains are validated.
    pub fn new(
        nominal: A,
        gains: NtsmcGains,
        observer: DisturbanceObserver,
    ) -> Result<Self, ControlError> {
        gains.validate()?;
        let exponents = GainExponents::new(&gains)?;
        Ok(Self {
            nominal,
            gains,
            observer,
            exponents,
            table_one: exponents.is_table_one(),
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
    pub fn with_torque_limits(mut self, limits_nm: JointVectorN<N>) -> Result<Self, ControlError> {
        self.torque_limits = Some(validate_limits(limits_nm)?);
        Ok(self)
    }

    /// The torque limits, if any (N·m).
    pub fn torque_limits(&self) -> Option<&JointVectorN<N>> {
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
    pub fn sliding_variable(&self, e1: &JointVectorN<N>, e2: &JointVectorN<N>) -> JointVectorN<N> {
        self.sliding_law(e1, e2).0
    }

    /// The sliding variable s (eq 19) and the feedback part of eq (21), i.e. u without
    /// M⁻¹(C x2 + G) + ẍ_d − v_o:
    /// −(n1/m1)(a (m2/n2) e1^(m2/n2−1) + b (m3/n3) e1^(m3/n3−1)) e2^(2−m1/n1)
    /// −(n1/m1) φ(e2^(m1/n1−1)) e2^(1−m1/n1) (a s^(m2/n2) + b s^(m3/n3))^(n1/m1) − k1 sgn s
    /// (with the variant's φ and switching term; a super-twisting state ν = 0).
    pub fn sliding_law(
        &self,
        e1: &JointVectorN<N>,
        e2: &JointVectorN<N>,
    ) -> (JointVectorN<N>, JointVectorN<N>) {
        let laws = self.joint_laws(e1, e2, &JointVectorN::zeros());
        (laws.s, laws.feedback)
    }

    /// The per-joint part of eq (21) for all joints, on the constant path for Table 1's exponents,
    /// with the best instruction set found ([`crate::dispatch`]).
    #[inline]
    fn joint_laws(
        &self,
        e1: &JointVectorN<N>,
        e2: &JointVectorN<N>,
        twisting: &JointVectorN<N>,
    ) -> JointLaws<N> {
        if self.table_one {
            dispatch::run(LawKernel {
                controller: self,
                exponents: TableOneExponents,
                e1,
                e2,
                twisting,
            })
        } else {
            dispatch::run(LawKernel {
                controller: self,
                exponents: self.exponents,
                e1,
                e2,
                twisting,
            })
        }
    }

    /// The law for all joints, L joints at a time.
    #[inline(always)]
    fn joint_laws_with<const L: usize, E: Exponents>(
        &self,
        x: E,
        e1: &JointVectorN<N>,
        e2: &JointVectorN<N>,
        twisting: &JointVectorN<N>,
    ) -> JointLaws<N> {
        let mut laws = JointLaws::zero();
        for start in (0..N).step_by(L) {
            let block = self.lane_laws::<L, E>(
                x,
                N - start,
                &lanes::load(e1, start),
                &lanes::load(e2, start),
                &lanes::load(twisting, start),
            );
            lanes::store(&block.s, &mut laws.s, start);
            lanes::store(&block.reach, &mut laws.reach, start);
            lanes::store(&block.switching, &mut laws.switching, start);
            lanes::store(&block.smooth, &mut laws.smooth, start);
            lanes::store(&block.feedback, &mut laws.feedback, start);
        }
        laws
    }

    /// The law for one block of joints, in phases across the lanes: each phase is one operation
    /// sequence for every lane (vector instructions; a root's Newton steps depend on each other,
    /// the roots of s on those of e1 and e2, so the law is a latency chain per joint, and the
    /// lanes run the joints' chains side by side). Each lane's arithmetic is that of one joint at
    /// a time, in the same order, so are the bits.
    #[inline(always)]
    fn lane_laws<const L: usize, E: Exponents>(
        &self,
        x: E,
        joints: usize,
        e1: &Lanes<L>,
        e2: &Lanes<L>,
        twisting: &Lanes<L>,
    ) -> LaneLaws<L> {
        let g = &self.gains;
        let pow = OddRoot::power;
        let root_e2 = lanes::odd_roots(x.n1(), e2);
        let root2_e1 = lanes::odd_roots(x.n2(), e1);
        let root3_e1 = if x.n3() == x.n2() {
            root2_e1
        } else {
            lanes::odd_roots(x.n3(), e1)
        };
        let mut s = [0.0; L];
        for i in 0..L {
            s[i] = pow(e2[i], root_e2[i], x.m1())
                + g.a * pow(e1[i], root2_e1[i], x.m2())
                + g.b * pow(e1[i], root3_e1[i], x.m3());
        }

        let root2_s = lanes::odd_roots(x.n2(), &s);
        let root3_s = if x.n3() == x.n2() {
            root2_s
        } else {
            lanes::odd_roots(x.n3(), &s)
        };
        let mut bracket = [0.0; L];
        for i in 0..L {
            bracket[i] = g.a * pow(s[i], root2_s[i], x.m2()) + g.b * pow(s[i], root3_s[i], x.m3());
        }
        let root_bracket = lanes::odd_roots(x.m1(), &bracket);

        let mut cancel = [0.0; L];
        let mut outer = [0.0; L];
        let mut phi_argument = [0.0; L];
        for i in 0..L {
            let surface_rate = g.a * x.m2_over_n2() * pow(e1[i], root2_e1[i], x.m2() - x.n2())
                + g.b * x.m3_over_n3() * pow(e1[i], root3_e1[i], x.m3() - x.n3());
            cancel[i] = x.n1_over_m1() * surface_rate * pow(e2[i], root_e2[i], 2 * x.n1() - x.m1());
            outer[i] = pow(bracket[i], root_bracket[i], x.n1());
            phi_argument[i] = pow(e2[i], root_e2[i], x.m1() - x.n1());
        }
        // φ one joint at a time (`libm::sin` has no vector form with the same bits), and not for
        // the padded lanes.
        let mut phi = [0.0; L];
        for i in 0..joints.min(L) {
            phi[i] = self.variant.phi.over_argument(phi_argument[i], g.eta);
        }
        let mut laws = LaneLaws {
            s,
            reach: [0.0; L],
            switching: [0.0; L],
            smooth: [0.0; L],
            feedback: [0.0; L],
        };
        for i in 0..L {
            let reach_i = x.n1_over_m1() * phi[i] * outer[i];
            let switch_i = self.variant.switching.acceleration(s[i], g.k1, twisting[i]);
            laws.reach[i] = -reach_i;
            laws.switching[i] = switch_i;
            laws.smooth[i] = -cancel[i] - reach_i;
            laws.feedback[i] = -cancel[i] - reach_i + switch_i;
        }
        laws
    }

    /// Computes e1, e2, s, s_o, v_o, u and τ at the current sample from the measured state and the
    /// reference, without advancing the observer. Calling it again with other inputs replaces the
    /// outputs (an FMU host may set its inputs several times before stepping).
    pub fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        crate::run_kernel(EvaluateKernel {
            controller: self,
            data,
            measured,
            reference,
        })
    }

    /// The body of [`Self::evaluate`], compiled into each copy of [`EvaluateKernel`].
    #[inline(always)]
    fn evaluate_here(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        // The sliding law before the model: their latency chains (the odd roots; the Cholesky
        // pivots) are independent, and the processor overlaps the second with the first only as
        // far as its reorder window reaches (4 % off the 4.1 loop). On a non-finite input the law
        // computes NaNs and `nominal_terms` then names the input.
        let e1 = measured.q - reference.q;
        let e2 = measured.qd - reference.qd;
        let mut laws = self.joint_laws(&e1, &e2, &data.twisting);
        let (terms, chol) = nominal_terms(&self.nominal, measured, reference)?;
        // The implicit term needs the period; before the first one, its limit −k1 sgn(s) stands.
        let h = data.period_s;
        if self.variant.switching == SwitchingTerm::Implicit && h > 0.0 {
            // Built here rather than stored: a handful of divisions, and it keeps the controller
            // (and `ControlLaw`) small.
            let predictor = SurfacePredictor::new(&self.gains)?;
            for i in 0..N {
                let w = predictor.switching(e1[i], e2[i], laws.smooth[i], h, self.gains.k1);
                laws.switching[i] = w;
                laws.feedback[i] = laws.smooth[i] + w;
            }
        }
        // M⁻¹ (C x2 + G): the acceleration the nominal model predicts with τ = 0, negated.
        let drift = chol.solve(&(terms.velocity_torque + terms.gravity));
        let (s_o, v_o) = match self.variant.observer_discretization {
            ObserverDiscretization::Explicit => {
                self.observer
                    .output_layered(&data.observer, &e2, self.variant.observer_layer)
            }
            ObserverDiscretization::Implicit => {
                let step =
                    self.observer
                        .implicit_output(&data.observer.w, &data.observer.z, &e2, h);
                data.observer_z_next = step.z_next;
                (step.s_o, step.v_o)
            }
        };
        let u = drift + reference.qdd - v_o + laws.feedback;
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
        data.s = laws.s;
        data.u = u_applied;
        data.tau = tau;
        data.tau_commanded = tau_commanded;
        data.e2_rate_model = u_applied - drift - reference.qdd;
        data.nominal_mass = terms.mass;
        data.u_reach = laws.reach;
        data.u_switching = laws.switching;
        data.evaluated = true;
        Ok(tau)
    }

    /// Advances the observer by `dt_s` with the outputs of the last [`Self::evaluate`]
    /// (explicit Euler at the control rate, eq 13 and eq 16).
    pub fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ControlError::InvalidStep { dt_s });
        }
        if !data.evaluated {
            return Err(ControlError::NotEvaluated);
        }
        match self.variant.observer_discretization {
            ObserverDiscretization::Explicit => self.observer.advance_layered(
                &mut data.observer,
                &data.s_o,
                &data.v_o,
                &data.e2_rate_model,
                dt_s,
                self.variant.observer_layer,
            ),
            // w as the explicit step (it is the a-priori w of the next sample); z_k was solved for.
            ObserverDiscretization::Implicit => {
                data.observer.w += (data.e2_rate_model + data.v_o) * dt_s;
                data.observer.z = data.observer_z_next;
            }
        }
        data.period_s = dt_s;
        if let SwitchingTerm::SuperTwisting { .. } = self.variant.switching {
            for i in 0..N {
                data.twisting[i] += self.variant.switching.state_rate(data.s[i]) * dt_s;
            }
        }
        data.evaluated = false;
        data.steps += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use exo_model::{PaperArm, PaperConstants};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;
    use crate::gains::FtdoGains;
    use crate::lanes::{NARROW_LANES, WIDE_LANES};
    use crate::variant::PhiForm;
    use exo_model::JointVector;

    fn controller(variant: LawVariant) -> FixedTimeController<PaperArm> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/constants/paper.toml"
        );
        let constants =
            PaperConstants::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        // Table 1, from the scenario file.
        let scenario: toml::Table = toml::from_str(
            &std::fs::read_to_string(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../models/scenarios/4.1-fixed-time-tracking.toml"
            ))
            .unwrap(),
        )
        .unwrap();
        let gains: NtsmcGains = scenario["controller"].clone().try_into().unwrap();
        let observer = DisturbanceObserver::FixedTime(FtdoGains {
            lambda1: 20.0,
            lambda2: 30.0,
            p: 1.5,
            g: 20.0,
        });
        FixedTimeController::new(PaperArm::new(&constants), gains, observer)
            .unwrap()
            .with_variant(variant)
    }

    /// Errors over 1e-12..1e3 in magnitude, of either sign, and exact zeros.
    fn random_error(rng: &mut Pcg64) -> f64 {
        if rng.random_bool(0.05) {
            return 0.0;
        }
        let magnitude = 10f64.powf(rng.random_range(-12.0..3.0));
        if rng.random_bool(0.5) {
            magnitude
        } else {
            -magnitude
        }
    }

    /// The paper's law, super-twisting with the smoothed φ and the observer's layer, and the
    /// boundary layer.
    fn variants() -> [LawVariant; 3] {
        [
            LawVariant::default(),
            LawVariant {
                switching: SwitchingTerm::SuperTwisting {
                    k_sqrt: 1.5,
                    k_int: 1.1,
                },
                phi: PhiForm::Smoothed { epsilon: 0.3 },
                observer_layer: 0.01,
                observer_discretization: ObserverDiscretization::Explicit,
            },
            LawVariant {
                switching: SwitchingTerm::BoundaryLayer { width: 0.05 },
                ..LawVariant::default()
            },
        ]
    }

    /// Errors of [`random_error`], or now and then beyond the roots' Newton range (subnormal,
    /// huge), so that blocks mix the vector path and the one-lane fix.
    fn random_wide_error(rng: &mut Pcg64) -> f64 {
        match rng.random_range(0..40) {
            0 => 1e-310,
            1 => -3e301,
            _ => random_error(rng),
        }
    }

    /// The law with L lanes per block, without dispatch (compiled for the baseline), and with
    /// the dispatch (AVX2 where the processor has it).
    fn layouts<E: Exponents>(
        c: &FixedTimeController<PaperArm>,
        x: E,
        [e1, e2, nu]: [&JointVector; 3],
    ) -> [JointLaws<5>; 4] {
        let kernel = LawKernel {
            controller: c,
            exponents: x,
            e1,
            e2,
            twisting: nu,
        };
        [
            c.joint_laws_with::<1, E>(x, e1, e2, nu),
            c.joint_laws_with::<NARROW_LANES, E>(x, e1, e2, nu),
            c.joint_laws_with::<WIDE_LANES, E>(x, e1, e2, nu),
            dispatch::run(kernel),
        ]
    }

    /// One joint at a time (L = 1: no vectors), the baseline's lanes, the wide lanes and the
    /// dispatched copy give the same bits (NaN: any NaN), for every form of the law and both
    /// exponent paths.
    #[test]
    fn every_lane_layout_and_instruction_set_gives_the_same_bits() {
        let mut rng = Pcg64::seed_from_u64(32);
        let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
        for variant in variants() {
            let c = controller(variant);
            for _ in 0..5_000 {
                let e1 = JointVector::from_fn(|_, _| random_wide_error(&mut rng));
                let e2 = JointVector::from_fn(|_, _| random_wide_error(&mut rng));
                let nu = JointVector::from_fn(|_, _| rng.random_range(-2.0..2.0));
                let args = [&e1, &e2, &nu];
                let runs = [
                    layouts(&c, TableOneExponents, args),
                    layouts(&c, c.exponents, args),
                ];
                let first = &runs[0][0];
                for laws in runs.iter().flatten() {
                    for (x, y) in [
                        (laws.s, first.s),
                        (laws.reach, first.reach),
                        (laws.switching, first.switching),
                        (laws.smooth, first.smooth),
                        (laws.feedback, first.feedback),
                    ] {
                        assert!(
                            x.iter().zip(&y).all(|(&x, &y)| same(x, y)),
                            "e1 = {e1}, e2 = {e2}: {x} against {y} ({})",
                            dispatch::instruction_set()
                        );
                    }
                }
            }
        }
    }

    /// The constant path for Table 1 must be the run-time path with the exponents folded, so the
    /// same bits, for every form of the law.
    #[test]
    fn table_one_constants_give_the_run_time_path_bit_for_bit() {
        let mut rng = Pcg64::seed_from_u64(31);
        for variant in variants() {
            let fast = controller(variant);
            assert!(fast.table_one, "Table 1's gains take the constant path");
            let mut slow = fast.clone();
            slow.table_one = false;
            for _ in 0..20_000 {
                let e1 = JointVector::from_fn(|_, _| random_error(&mut rng));
                let e2 = JointVector::from_fn(|_, _| random_error(&mut rng));
                let nu = JointVector::from_fn(|_, _| rng.random_range(-2.0..2.0));
                let (a, b) = (
                    fast.joint_laws(&e1, &e2, &nu),
                    slow.joint_laws(&e1, &e2, &nu),
                );
                for (x, y) in [(a.s, b.s), (a.reach, b.reach), (a.switching, b.switching)]
                    .into_iter()
                    .chain([(a.feedback, b.feedback)])
                {
                    let bits = |v: JointVector| v.map(f64::to_bits);
                    assert_eq!(bits(x), bits(y), "e1 = {e1}, e2 = {e2}");
                }
            }
        }
        // Other exponents take the run-time path.
        let mut gains = *controller(LawVariant::default()).gains();
        (gains.m2, gains.n2) = (11, 9);
        let other = FixedTimeController::new(
            *controller(LawVariant::default()).nominal(),
            gains,
            DisturbanceObserver::None,
        )
        .unwrap();
        assert!(!other.table_one);
    }
}
