//! Plants: what the controller drives. The analytic plant integrates a closed-form model with RK4.

use exo_model::{ArmDynamics, ArmStateN, ConfigurationAnchor, JointVectorN};

use crate::load::PlantLoad;
use crate::SimError;

/// A simulated arm that takes joint torques held constant over a step (zero-order hold).
///
/// Implemented by [`AnalyticPlant`], the Rapier arm (`exo_rapier`) and plant FMUs (`cosim_master`).
pub trait Plant<const N: usize = 5> {
    /// Current simulation time (s).
    fn time_s(&self) -> f64;

    /// Current joint state.
    fn state(&self) -> ArmStateN<N>;

    /// Advances by `dt_s` with the commanded torque `tau` held constant.
    fn step(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), SimError>;

    /// Joint acceleration at the current state under `tau`, including every plant-side load
    /// (used to record the true lumped disturbance). `&mut` because asking an external plant (an
    /// FMU) means setting its inputs.
    fn acceleration(&mut self, tau: &JointVectorN<N>) -> Result<JointVectorN<N>, SimError>;
}

/// A closed-form arm integrated with classical RK4, `substeps` per step, loaded by τ_d and τ_h.
///
/// The stages of a substep are evaluated near its start with [`ArmDynamics::joint_acceleration_near`]
/// (the paper arm rotates the start's sines and cosines instead of calling `sin_cos` again).
/// Three caches make a control period cost 4 forward-dynamics solves instead of 5, with
/// bit-identical results: the acceleration that [`Plant::acceleration`] computes at the current
/// state is the first RK4 stage of the next [`Plant::step`] under the same torque, its anchor is
/// that of the step's first substep, and the time-dependent part of the load (τ_d(t) and the
/// human's intent x_d(t), two `sin`/`sin_cos` calls) is evaluated once per distinct stage time:
/// t + h/2 serves two stages, and the end of a step is the next step's start. The caches are read
/// where they are stored and the end load is written into its slot: moving them was three copies
/// of a load and one of an anchor per period (`memcpy` calls, issue 23).
#[derive(Debug, Clone)]
pub struct AnalyticPlant<A, const N: usize = 5> {
    arm: A,
    load: PlantLoad<N>,
    substeps: u32,
    state: ArmStateN<N>,
    time_s: f64,
    /// (τ, q̈) from the last [`Plant::acceleration`] at the current state and time, if any.
    first_stage: Option<(JointVectorN<N>, JointVectorN<N>)>,
    /// The anchor at the current state from the last [`Plant::acceleration`], if any.
    state_anchor: Option<ConfigurationAnchor<N>>,
    /// The load at the last time it was evaluated at the start or end of a (sub)step: at the
    /// current time, unless `set_state` moved it (each use checks the time; stale at first).
    end_load: TimedLoad<N>,
}

/// The time-dependent half of the plant load at one instant (the rest depends on the state).
#[derive(Debug, Clone, Copy)]
struct TimedLoad<const N: usize> {
    time_s: f64,
    /// τ_d(t) (N·m).
    disturbance_nm: JointVectorN<N>,
    /// The human's intended x_d(t) (rad) and ẋ_d(t) (rad/s): τ_h needs no ẍ_d.
    intent: ArmStateN<N>,
}

impl<const N: usize> TimedLoad<N> {
    // Always, as what it calls: compiled into each copy of `Integrate` (libm's sin and sincos
    // stay calls).
    #[inline(always)]
    fn at(load: &PlantLoad<N>, t: f64) -> Self {
        Self {
            time_s: t,
            disturbance_nm: load.disturbance.torque(t),
            intent: load.human_intent.sample_state(t),
        }
    }

    /// The loads at `t_a` and `t_b`, their four sinusoids (the intent's and τ_d's at each time)
    /// in one lane call where τ_d has the paper's form: `exo_model::lane_trig`, with libm's bits
    /// (its sincos's sine is libm's `sin`, tested there).
    #[inline(always)]
    fn pair(load: &PlantLoad<N>, t_a: f64, t_b: f64) -> [Self; 2] {
        let intent = &load.human_intent;
        let disturbance = &load.disturbance;
        match (
            disturbance.uniform_angle_rad(t_a),
            disturbance.uniform_angle_rad(t_b),
        ) {
            (Some(d_a), Some(d_b)) => {
                let angles = [intent.angle_rad(t_a), intent.angle_rad(t_b), d_a, d_b];
                let (sin, cos) = exo_model::lane_trig::sin_cos(&angles);
                [
                    Self::from_trig(load, t_a, sin[2], (sin[0], cos[0])),
                    Self::from_trig(load, t_b, sin[3], (sin[1], cos[1])),
                ]
            }
            _ => [Self::at(load, t_a), Self::at(load, t_b)],
        }
    }

    /// The load at `time_s` from τ_d's sine and the intent's (sin, cos), both of their angles at
    /// that time. A function rather than a closure or `array::map`, which stayed calls outside
    /// the AVX2 copy.
    #[inline(always)]
    fn from_trig(
        load: &PlantLoad<N>,
        time_s: f64,
        disturbance_sin: f64,
        intent_sin_cos: (f64, f64),
    ) -> Self {
        Self {
            time_s,
            disturbance_nm: load.disturbance.torque_from_sin(disturbance_sin),
            intent: load.human_intent.sample_state_from(intent_sin_cos),
        }
    }

    /// A load of no time (`is_at` is false for every t): NaN, which no stage time is.
    fn stale() -> Self {
        Self {
            time_s: f64::NAN,
            disturbance_nm: JointVectorN::zeros(),
            intent: ArmStateN {
                q: JointVectorN::zeros(),
                qd: JointVectorN::zeros(),
            },
        }
    }

    /// Whether this is the load at `t`, to the bit (the sign of a zero time changes τ_d's).
    #[inline(always)]
    fn is_at(&self, t: f64) -> bool {
        !t.is_nan() && self.time_s.to_bits() == t.to_bits()
    }

    /// The load at `t`: the one in `slot` if it is that time's, else evaluated into the slot.
    #[inline(always)]
    fn in_slot<'a>(slot: &'a mut Self, load: &PlantLoad<N>, t: f64) -> &'a Self {
        if !slot.is_at(t) {
            *slot = Self::at(load, t);
        }
        slot
    }
}

/// Bit-for-bit equality (unlike `==`, it tells −0 from +0), the condition for reusing a result.
fn same_bits<const N: usize>(a: &JointVectorN<N>, b: &JointVectorN<N>) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

/// q̈ of `arm` under `tau` and the load, near `anchor`: the same sums as [`PlantLoad::torque`],
/// with its time-dependent part `timed` evaluated beforehand. Always inlined, as the model's path
/// (`joint_acceleration_near` and what it calls): [`Plant::step`] compiles the four stages into
/// each copy of [`Integrate`].
#[inline(always)]
fn qdd<const N: usize, A: ArmDynamics<N>>(
    arm: &A,
    load: &PlantLoad<N>,
    timed: &TimedLoad<N>,
    anchor: &ConfigurationAnchor<N>,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    tau: &JointVectorN<N>,
) -> Result<JointVectorN<N>, SimError> {
    let interaction = load
        .interaction
        .torque(q, qd, &timed.intent.q, &timed.intent.qd);
    let net = tau - (timed.disturbance_nm + interaction);
    arm.joint_acceleration_near(anchor, q, qd, &net)
        .map_err(|reason| SimError::Plant {
            time_s: timed.time_s,
            reason,
        })
}

/// The RK4 substeps of one [`Plant::step`], compiled twice and chosen at run time
/// ([`exo_control::run_kernel`]): with AVX2 (no FMA: the same bits) the scalar chains of M, C q̇,
/// G and the Cholesky pivots need none of SSE2's register-to-register copies. One dispatch per
/// step rather than per stage: a stage's wrapper cost 34 instructions (callgrind).
struct Integrate<'a, A, const N: usize> {
    plant: &'a mut AnalyticPlant<A, N>,
    tau: &'a JointVectorN<N>,
    dt_s: f64,
}

impl<const N: usize, A: ArmDynamics<N>> exo_control::Kernel for Integrate<'_, A, N> {
    type Output = Result<(), SimError>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        self.plant.integrate(self.tau, self.dt_s)
    }
}

impl<const N: usize, A: ArmDynamics<N>> AnalyticPlant<A, N> {
    /// A plant at `initial` and t = 0. `substeps` ≥ 1 RK4 steps are taken per [`Plant::step`].
    pub fn new(arm: A, load: PlantLoad<N>, substeps: u32, initial: ArmStateN<N>) -> Self {
        Self {
            arm,
            load,
            substeps: substeps.max(1),
            state: initial,
            time_s: 0.0,
            first_stage: None,
            state_anchor: None,
            end_load: TimedLoad::stale(),
        }
    }

    /// Moves the plant to `state` at time `time_s` (a restored FMU state, a start time other than 0).
    pub fn set_state(&mut self, state: ArmStateN<N>, time_s: f64) {
        self.state = state;
        self.time_s = time_s;
        self.first_stage = None;
        self.state_anchor = None;
        self.end_load = TimedLoad::stale();
    }

    /// The model being integrated.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    /// The RK4 substeps of [`Plant::step`], the caches read in place.
    #[inline(always)]
    fn integrate(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), SimError> {
        let Self {
            arm,
            load,
            substeps,
            state,
            time_s,
            first_stage,
            state_anchor,
            end_load,
        } = self;
        let h = dt_s / f64::from(*substeps);
        let (mut q, mut v) = (state.q, state.qd);
        let t0 = *time_s;
        let cached_a1 = match &*first_stage {
            Some((cached_tau, a1)) if same_bits(cached_tau, tau) => Some(*a1),
            _ => None,
        };
        for k in 0..*substeps {
            let t = t0 + f64::from(k) * h;
            let fresh_anchor;
            // The anchor depends on q alone, so the cached one serves wherever q has its bits.
            let anchor = match &*state_anchor {
                Some(anchor) if same_bits(anchor.configuration(), &q) => anchor,
                _ => {
                    fresh_anchor = arm.anchor(&q);
                    &fresh_anchor
                }
            };
            // The cached stage was evaluated at t0 itself; t0 + 0·h has other bits only for t0 = −0.
            let a1 = match cached_a1 {
                Some(a1) if k == 0 && t.to_bits() == t0.to_bits() => a1,
                _ => {
                    let start_load = TimedLoad::in_slot(end_load, load, t);
                    qdd(arm, load, start_load, anchor, &q, &v, tau)?
                }
            };
            let (t_mid, t_end) = (t + h / 2.0, t + h);
            let mid_load = if end_load.is_at(t_end) {
                TimedLoad::at(load, t_mid)
            } else {
                let [mid, end] = TimedLoad::pair(load, t_mid, t_end);
                *end_load = end;
                mid
            };
            let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
            let a2 = qdd(arm, load, &mid_load, anchor, &q2, &v2, tau)?;
            let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
            let a3 = qdd(arm, load, &mid_load, anchor, &q3, &v3, tau)?;
            let (q4, v4) = (q + v3 * h, v + a3 * h);
            let a4 = qdd(arm, load, end_load, anchor, &q4, &v4, tau)?;
            q += (v + (v2 + v3) * 2.0 + v4) * (h / 6.0);
            v += (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
        }
        *state = ArmStateN { q, qd: v };
        *time_s = t0 + dt_s;
        Ok(())
    }
}

impl<const N: usize, A: ArmDynamics<N>> Plant<N> for AnalyticPlant<A, N> {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmStateN<N> {
        self.state
    }

    fn step(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), SimError> {
        let result = exo_control::run_kernel(Integrate {
            plant: &mut *self,
            tau,
            dt_s,
        });
        // Both caches were of the state the step started from.
        self.first_stage = None;
        self.state_anchor = None;
        result
    }

    fn acceleration(&mut self, tau: &JointVectorN<N>) -> Result<JointVectorN<N>, SimError> {
        exo_control::run_kernel(Accelerate { plant: self, tau })
    }
}

/// [`Plant::acceleration`] as a [`exo_control::Kernel`], compiled into the AVX2 copy as the
/// step's stages are (the same bits).
struct Accelerate<'a, A, const N: usize> {
    plant: &'a mut AnalyticPlant<A, N>,
    tau: &'a JointVectorN<N>,
}

impl<const N: usize, A: ArmDynamics<N>> exo_control::Kernel for Accelerate<'_, A, N> {
    type Output = Result<JointVectorN<N>, SimError>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        self.plant.acceleration_here(self.tau)
    }
}

impl<const N: usize, A: ArmDynamics<N>> AnalyticPlant<A, N> {
    /// The body of [`Plant::acceleration`].
    #[inline(always)]
    fn acceleration_here(&mut self, tau: &JointVectorN<N>) -> Result<JointVectorN<N>, SimError> {
        let (q, qd) = (self.state.q, self.state.qd);
        let anchor = self.arm.anchor(&q);
        let load = TimedLoad::in_slot(&mut self.end_load, &self.load, self.time_s);
        let qdd = qdd(&self.arm, &self.load, load, &anchor, &q, &qd, tau)?;
        self.first_stage = Some((*tau, qdd));
        self.state_anchor = Some(anchor);
        Ok(qdd)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use exo_model::{forward_dynamics, ClosedFormArm, PaperConstants};

    use super::*;
    use crate::Scenario;
    use exo_model::{ArmState, JointVector};

    /// Scenario 4.1's plant (paper arm, τ_d and τ_h) with `substeps`, from a moving start.
    fn plant(substeps: u32) -> AnalyticPlant<ClosedFormArm> {
        let file = |path: &str| {
            std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
        };
        let constants =
            PaperConstants::from_toml_str(&file("models/constants/paper.toml")).unwrap();
        let scenario =
            Scenario::from_toml_str(&file("models/scenarios/4.1-fixed-time-tracking.toml"))
                .unwrap();
        let setup = scenario.build(&constants, &constants).unwrap();
        let initial = ArmState {
            q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
            qd: JointVector::new(0.3, -0.2, 0.1, 0.05, 0.4),
        };
        AnalyticPlant::new(*setup.plant.arm(), setup.plant.load, substeps, initial)
    }

    /// RK4 written out with `PlantLoad::torque` at every stage, each substep's stages near its
    /// start, and no cache: the plain form the cached plant must reproduce bit for bit.
    fn reference_step(p: &AnalyticPlant<ClosedFormArm>, tau: &JointVector, dt_s: f64) -> ArmState {
        let h = dt_s / f64::from(p.substeps);
        let (mut q, mut v) = (p.state.q, p.state.qd);
        for k in 0..p.substeps {
            let t = p.time_s + f64::from(k) * h;
            let anchor = p.arm.anchor(&q);
            let qdd = |t: f64, q: &JointVector, v: &JointVector| {
                let net = tau - p.load.torque(t, q, v);
                p.arm.joint_acceleration_near(&anchor, q, v, &net).unwrap()
            };
            ArmState { q, qd: v } = plain_rk4(qdd, &ArmState { q, qd: v }, t, h);
        }
        ArmState { q, qd: v }
    }

    /// One classical RK4 step of (q, q̇) under `qdd(t, q, q̇)`, in the plant's order of operations.
    fn plain_rk4(
        qdd: impl Fn(f64, &JointVector, &JointVector) -> JointVector,
        state: &ArmState,
        t: f64,
        h: f64,
    ) -> ArmState {
        let (q, v) = (state.q, state.qd);
        let a1 = qdd(t, &q, &v);
        let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
        let a2 = qdd(t + h / 2.0, &q2, &v2);
        let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
        let a3 = qdd(t + h / 2.0, &q3, &v3);
        let (q4, v4) = (q + v3 * h, v + a3 * h);
        let a4 = qdd(t + h, &q4, &v4);
        ArmState {
            q: q + (v + (v2 + v3) * 2.0 + v4) * (h / 6.0),
            qd: v + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0),
        }
    }

    fn assert_same_bits(a: &ArmState, b: &ArmState, what: &str) {
        assert!(
            same_bits(&a.q, &b.q) && same_bits(&a.qd, &b.qd),
            "{what}: {a:?} != {b:?}"
        );
    }

    #[test]
    fn cached_stages_give_the_uncached_result_bit_for_bit() {
        for substeps in [1, 3] {
            let mut p = plant(substeps);
            for k in 0..50 {
                let tau =
                    JointVector::new(1.0, -30.0, -3.0, 0.1, 0.2) * (1.0 + 0.01 * f64::from(k));
                // The loop's pattern (acceleration, then step with the same τ), a step without
                // acceleration, and an acceleration under another τ than the step's (cache unused).
                let asked = match k % 3 {
                    0 => Some(tau),
                    1 => None,
                    _ => Some(tau * 0.5),
                };
                if let Some(asked) = asked {
                    let expected = forward_dynamics(&p.arm, &p.state.q, &p.state.qd, &{
                        asked - p.load.torque(p.time_s, &p.state.q, &p.state.qd)
                    })
                    .unwrap();
                    let got = p.acceleration(&asked).unwrap();
                    assert!(same_bits(&got, &expected), "acceleration at step {k}");
                }
                let expected = reference_step(&p, &tau, crate::PAPER_CONTROL_PERIOD_S);
                p.step(&tau, crate::PAPER_CONTROL_PERIOD_S).unwrap();
                assert_same_bits(
                    &p.state,
                    &expected,
                    &format!("{substeps} substeps, step {k}"),
                );
            }
        }
    }

    /// The anchored stages change RK4 only at round-off: against RK4 with the plain forward
    /// dynamics at every stage over 0.5 s of 4.1's plant under a varying torque.
    #[test]
    fn anchored_stages_follow_plain_rk4_to_round_off() {
        let plain_step = |p: &AnalyticPlant<ClosedFormArm>, state: &ArmState, t: f64, tau| {
            let qdd = |t: f64, q: &JointVector, v: &JointVector| {
                forward_dynamics(&p.arm, q, v, &(tau - p.load.torque(t, q, v))).unwrap()
            };
            plain_rk4(qdd, state, t, crate::PAPER_CONTROL_PERIOD_S)
        };
        let mut p = plant(1);
        let mut plain = p.state;
        let mut worst = 0.0f64;
        for k in 0..4000 {
            let phase = f64::from(k) * 2e-3;
            let tau = JointVector::new(5.0, -30.0, -3.0, 0.1, 0.2) * (1.0 + phase.sin());
            plain = plain_step(&p, &plain, p.time_s, tau);
            p.acceleration(&tau).unwrap();
            p.step(&tau, crate::PAPER_CONTROL_PERIOD_S).unwrap();
            let scale = plain.q.amax() + plain.qd.amax();
            worst =
                worst.max(((p.state.q - plain.q).amax() + (p.state.qd - plain.qd).amax()) / scale);
        }
        assert!(p.state.qd.amax() > 1.0, "the arm moved: {:?}", p.state);
        assert!(worst < 1e-14, "{worst}");
    }

    /// The dispatched step (AVX2 where the processor has it) against the same substeps compiled
    /// for the baseline, called without the dispatch: the same bits over 0.5 s of 4.1's plant.
    #[test]
    fn the_dispatched_step_is_the_baseline_step_bit_for_bit() {
        let (mut dispatched, mut baseline) = (plant(1), plant(1));
        for k in 0..4000 {
            let tau = JointVector::new(5.0, -30.0, -3.0, 0.1, 0.2) * (1.0 + f64::from(k).sin());
            if k % 2 == 0 {
                dispatched.acceleration(&tau).unwrap();
                baseline.acceleration(&tau).unwrap();
            }
            dispatched
                .step(&tau, crate::PAPER_CONTROL_PERIOD_S)
                .unwrap();
            baseline
                .integrate(&tau, crate::PAPER_CONTROL_PERIOD_S)
                .unwrap();
            (baseline.first_stage, baseline.state_anchor) = (None, None);
            assert_same_bits(
                &dispatched.state,
                &baseline.state,
                &format!("step {k} ({})", exo_control::lane_instruction_set()),
            );
        }
    }

    #[test]
    fn set_state_drops_the_cached_stage_and_load() {
        let mut p = plant(1);
        let tau = JointVector::new(1.0, -30.0, -3.0, 0.1, 0.2);
        p.step(&tau, 1e-3).unwrap();
        p.acceleration(&tau).unwrap();
        let moved = ArmState {
            q: JointVector::new(-0.3, 0.1, 0.7, 0.0, -0.2),
            qd: JointVector::repeat(0.1),
        };
        p.set_state(moved, 2.5);
        let expected = reference_step(&p, &tau, 1e-3);
        p.step(&tau, 1e-3).unwrap();
        assert_same_bits(&p.state, &expected, "after set_state");
    }
}
