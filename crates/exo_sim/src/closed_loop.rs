//! The sampled-data loop: a discrete controller at a fixed period, zero-order hold on τ, and a plant
//! integrated in between.

use exo_control::{
    ControllerData, DisturbanceObserver, JointController, ObserverState, SinusoidReference,
};
use std::ops::ControlFlow;

use exo_model::{ArmState, JointVector};

use crate::plant::Plant;
use crate::sensor::{Sensor, SensorConfig};
use crate::SimError;

/// One recorded control instant t_k (all angles in rad, rates in rad/s, torques in N·m,
/// accelerations in rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// t_k (s).
    pub t_s: f64,
    /// The plant's true q (the controller measures it through the sensor model).
    pub q: JointVector,
    /// The plant's true q̇.
    pub qd: JointVector,
    /// Reference x_d.
    pub q_ref: JointVector,
    /// Reference ẋ_d.
    pub qd_ref: JointVector,
    /// True tracking error e1 = q − x_d.
    pub e1: JointVector,
    /// True velocity error e2 = q̇ − ẋ_d.
    pub e2: JointVector,
    /// Commanded (and applied) τ, held until t_{k+1}.
    pub tau: JointVector,
    /// Disturbance estimate v_o.
    pub v_o: JointVector,
    /// True lumped disturbance d: plant acceleration minus the nominal model's prediction
    /// (= −M⁻¹(τ_d + τ_h) when plant and nominal model agree, eq 3).
    pub d: JointVector,
    /// Sliding variable s.
    pub s: JointVector,
    /// Observer sliding variable s_o.
    pub s_o: JointVector,
    /// The parts of τ from the reaching term, the switching term and the disturbance compensation
    /// (N·m; zero for laws without them): where peaks and chattering come from.
    pub tau_terms: TorqueTerms,
}

/// Three parts of the NTSMC torque, each M(q) times its acceleration term (N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorqueTerms {
    /// −M (n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1).
    pub reach: JointVector,
    /// −M k1 sgn s, or its variant.
    pub switching: JointVector,
    /// −M v_o.
    pub observer: JointVector,
}

/// An observer that estimates d from the loop's signals (e2, u, the nominal model) without acting
/// on the loop: several observers can be compared on one and the same trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct PassiveObserver {
    /// Name used in plots and tables.
    pub label: String,
    /// The observer law.
    pub observer: DisturbanceObserver,
    /// Its state (w, z).
    pub state: ObserverState,
    /// s_o at the current sample.
    pub s_o: JointVector,
    /// v_o at the current sample.
    pub v_o: JointVector,
}

impl PassiveObserver {
    /// A passive observer starting at `state`.
    pub fn new(
        label: impl Into<String>,
        observer: DisturbanceObserver,
        state: ObserverState,
    ) -> Self {
        Self {
            label: label.into(),
            observer,
            state,
            s_o: JointVector::zeros(),
            v_o: JointVector::zeros(),
        }
    }
}

/// Every sample of a run, plus the estimates of the passive observers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// One sample per control instant.
    pub samples: Vec<Sample>,
    /// One trace per passive observer, aligned with `samples`.
    pub passive: Vec<PassiveTrace>,
}

/// The estimates of one passive observer.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PassiveTrace {
    /// The observer's label.
    pub label: String,
    /// v_o at each sample.
    pub v_o: Vec<JointVector>,
}

/// Timing and divergence limits of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSettings {
    /// Run length (s).
    pub duration_s: f64,
    /// Control period = zero-order-hold interval (s).
    pub control_period_s: f64,
    /// A |q_i| beyond this is divergence (rad).
    pub max_abs_q_rad: f64,
    /// A |q̇_i| beyond this is divergence (rad/s).
    pub max_abs_qd_rad_per_s: f64,
    /// What the controller measures (noise, delay); the default is the true state.
    pub sensor: SensorConfig,
    /// Whether each sample gets the true disturbance d, which costs one more forward dynamics of
    /// the plant per period; without it `Sample::d` is NaN (benchmarks, runs that never read d).
    pub record_disturbance: bool,
}

impl LoopSettings {
    /// Number of control periods in the run.
    pub fn steps(&self) -> usize {
        (self.duration_s / self.control_period_s).round() as usize
    }
}

pub(crate) fn check_state(
    state: &ArmState,
    time_s: f64,
    settings: &LoopSettings,
) -> Result<(), SimError> {
    for (quantity, v, limit) in [
        ("q", &state.q, settings.max_abs_q_rad),
        ("qd", &state.qd, settings.max_abs_qd_rad_per_s),
    ] {
        if let Some(joint) = v.iter().position(|x| x.is_nan() || x.abs() > limit) {
            return Err(SimError::Diverged {
                time_s,
                joint: joint + 1,
                quantity,
                value: v[joint],
                limit,
            });
        }
    }
    Ok(())
}

/// Runs the loop from the plant's current state, calling `sink` at every control instant
/// t_k = k·T for k = 0..=N. Allocation-free: the caller decides what to keep.
pub fn run_closed_loop_with<C, P, F>(
    controller: &C,
    data: &mut ControllerData,
    plant: &mut P,
    reference: &SinusoidReference,
    passive: &mut [PassiveObserver],
    settings: &LoopSettings,
    mut sink: F,
) -> Result<(), SimError>
where
    C: JointController,
    P: Plant,
    F: FnMut(&Sample, &[PassiveObserver]),
{
    run_closed_loop_until(
        controller,
        data,
        plant,
        reference,
        passive,
        settings,
        |s, p| {
            sink(s, p);
            ControlFlow::Continue(())
        },
    )
    .map(|_| ())
}

/// [`run_closed_loop_with`], stopping early when `sink` returns `Break` (a campaign stops a run
/// once it has settled). Returns the time of the last sample taken (s).
pub fn run_closed_loop_until<C, P, F>(
    controller: &C,
    data: &mut ControllerData,
    plant: &mut P,
    reference: &SinusoidReference,
    passive: &mut [PassiveObserver],
    settings: &LoopSettings,
    mut sink: F,
) -> Result<f64, SimError>
where
    C: JointController,
    P: Plant,
    F: FnMut(&Sample, &[PassiveObserver]) -> ControlFlow<()>,
{
    let dt = settings.control_period_s;
    let steps = settings.steps();
    let mut sensor = Sensor::new(settings.sensor);
    check_state(&plant.state(), 0.0, settings)?;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let state = plant.state();
        let measured = sensor.measure(&state);
        let desired = reference.sample(t);
        let tau = controller
            .step(data, &measured, &desired, dt)
            .map_err(|reason| SimError::Controller { time_s: t, reason })?;
        // The nominal model's acceleration under τ = M̂ u is u − M̂⁻¹(Ĉ q̇ + Ĝ) = ė2_model + ẍ_d.
        let d = if settings.record_disturbance {
            let nominal_qdd = data.e2_rate_model + desired.qdd;
            plant.acceleration(&tau)? - nominal_qdd
        } else {
            JointVector::repeat(f64::NAN)
        };
        for p in passive.iter_mut() {
            (p.s_o, p.v_o) = p.observer.output(&p.state, &data.e2);
        }
        let [reach, switching, observer] = data.torque_terms();
        let flow = sink(
            &Sample {
                t_s: t,
                q: state.q,
                qd: state.qd,
                q_ref: desired.q,
                qd_ref: desired.qd,
                e1: state.q - desired.q,
                e2: state.qd - desired.qd,
                tau,
                v_o: data.v_o,
                d,
                s: data.s,
                s_o: data.s_o,
                tau_terms: TorqueTerms {
                    reach,
                    switching,
                    observer,
                },
            },
            passive,
        );
        if flow.is_break() {
            return Ok(t);
        }
        for p in passive.iter_mut() {
            p.observer
                .advance(&mut p.state, &p.s_o, &p.v_o, &data.e2_rate_model, dt);
        }
        if k < steps {
            plant.step(&tau, dt)?;
            check_state(&plant.state(), t + dt, settings)?;
        }
    }
    Ok(steps as f64 * dt)
}

/// Runs the loop and keeps every sample and every passive estimate.
pub fn run_closed_loop<C: JointController, P: Plant>(
    controller: &C,
    data: &mut ControllerData,
    plant: &mut P,
    reference: &SinusoidReference,
    passive: &mut [PassiveObserver],
    settings: &LoopSettings,
) -> Result<Recording, SimError> {
    let n = settings.steps() + 1;
    let mut recording = Recording {
        samples: Vec::with_capacity(n),
        passive: passive
            .iter()
            .map(|p| PassiveTrace {
                label: p.label.clone(),
                v_o: Vec::with_capacity(n),
            })
            .collect(),
    };
    run_closed_loop_with(
        controller,
        data,
        plant,
        reference,
        passive,
        settings,
        |s, ps| {
            recording.samples.push(*s);
            for (trace, p) in recording.passive.iter_mut().zip(ps) {
                trace.v_o.push(p.v_o);
            }
        },
    )?;
    Ok(recording)
}
