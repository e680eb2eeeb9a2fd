//! The sampled-data loop, one for every controller: at t_k = k·T the plant's state goes through
//! the sensor model to a [`SampledController`] (the native law, a baseline, an FMU), its torque is
//! held on the plant for T (zero-order hold), then the plant is integrated to t_{k+1}. Options:
//! the sensor (noise, delay), passive observers that watch without acting, and a sink that may
//! stop the run early. Allocation-free per step for the native controller: the caller decides
//! what to keep.

use std::ops::ControlFlow;

use exo_control::{
    ControllerData, DisturbanceObserver, JointController, ObserverState, ReferenceSample,
    SinusoidReference,
};
use exo_model::{forward_dynamics, ArmDynamics, ArmStateN, JointVectorN};

use crate::plant::Plant;
use crate::recording::{PassiveTrace, Recording, Sample, TorqueTerms};
use crate::sensor::{Sensor, SensorConfig};
use crate::SimError;

/// An observer that estimates d from the loop's signals (e2, u, the nominal model) without acting
/// on the loop: several observers can be compared on one and the same trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct PassiveObserver<const N: usize = 5> {
    /// Name used in plots and tables.
    pub label: String,
    /// The observer law.
    pub observer: DisturbanceObserver,
    /// Its state (w, z).
    pub state: ObserverState<N>,
    /// s_o at the current sample.
    pub s_o: JointVectorN<N>,
    /// v_o at the current sample.
    pub v_o: JointVectorN<N>,
}

impl<const N: usize> PassiveObserver<N> {
    /// A passive observer starting at `state`.
    pub fn new(
        label: impl Into<String>,
        observer: DisturbanceObserver,
        state: ObserverState<N>,
    ) -> Self {
        Self {
            label: label.into(),
            observer,
            state,
            s_o: JointVectorN::zeros(),
            v_o: JointVectorN::zeros(),
        }
    }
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

pub(crate) fn check_state<const N: usize>(
    state: &ArmStateN<N>,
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

/// What a controller reports at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutput<const N: usize = 5> {
    /// Torque to hold until the next sample (N·m).
    pub tau: JointVectorN<N>,
    /// Disturbance estimate (rad/s²).
    pub v_o: JointVectorN<N>,
    /// Sliding variable.
    pub s: JointVectorN<N>,
    /// Observer sliding variable (rad/s).
    pub s_o: JointVectorN<N>,
    /// Position error (rad), from the measured state.
    pub e1: JointVectorN<N>,
    /// Velocity error (rad/s), from the measured state.
    pub e2: JointVectorN<N>,
    /// The rate of e2 the controller's nominal model predicts without disturbance (rad/s²), if
    /// the controller reports it (the native ones): passive observers advance with it.
    pub e2_rate_model: Option<JointVectorN<N>>,
    /// The parts of τ (zero for a controller that does not report them).
    pub tau_terms: TorqueTerms<N>,
}

/// A controller the loop samples every control period.
pub trait SampledController<const N: usize = 5> {
    /// Gives the measured state and the reference at `t_s` and returns the outputs (direct
    /// feedthrough).
    fn output(
        &mut self,
        t_s: f64,
        measured: &ArmStateN<N>,
        desired: &ReferenceSample<N>,
    ) -> Result<ControllerOutput<N>, SimError>;

    /// Advances the controller's internal state from `t_s` by `dt_s`.
    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError>;
}

/// A native controller (the NTSMC or a baseline) with its data, as a [`SampledController`].
pub struct NativeController<'a, C, const N: usize = 5> {
    /// The controller.
    pub controller: &'a C,
    /// Its data.
    pub data: &'a mut ControllerData<N>,
}

impl<const N: usize, C: JointController<N>> SampledController<N> for NativeController<'_, C, N> {
    #[inline]
    fn output(
        &mut self,
        t_s: f64,
        measured: &ArmStateN<N>,
        desired: &ReferenceSample<N>,
    ) -> Result<ControllerOutput<N>, SimError> {
        let tau = self
            .controller
            .evaluate(self.data, measured, desired)
            .map_err(|reason| SimError::Controller {
                time_s: t_s,
                reason,
            })?;
        let d = &self.data;
        let [reach, switching, observer] = d.torque_terms();
        Ok(ControllerOutput {
            tau,
            v_o: d.v_o,
            s: d.s,
            s_o: d.s_o,
            e1: d.e1,
            e2: d.e2,
            e2_rate_model: Some(d.e2_rate_model),
            tau_terms: TorqueTerms {
                reach,
                switching,
                observer,
            },
        })
    }

    #[inline]
    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError> {
        self.controller
            .advance(self.data, dt_s)
            .map_err(|reason| SimError::Controller {
                time_s: t_s,
                reason,
            })
    }
}

/// The nominal model's acceleration q̈ under τ at the true state, for the true disturbance
/// d = q̈_plant − q̈_nominal of each sample.
#[derive(Clone, Copy)]
pub enum NominalAcceleration<'a, const N: usize = 5> {
    /// The controller's own prediction ė2_model + ẍ_d (under τ = M̂ u it is u − M̂⁻¹(Ĉ q̇ + Ĝ)).
    FromController,
    /// Forward dynamics of a nominal model (for a controller that does not report ė2, an FMU).
    Model(
        &'a dyn Fn(
            &ArmStateN<N>,
            &JointVectorN<N>,
        ) -> Result<JointVectorN<N>, exo_model::ModelError>,
    ),
}

/// The loop's options beyond its settings.
pub struct LoopOptions<'a, const N: usize = 5> {
    /// Observers run alongside without acting (they need the controller's ė2).
    pub passive: &'a mut [PassiveObserver<N>],
    /// How d is computed (when `LoopSettings::record_disturbance`).
    pub nominal: NominalAcceleration<'a, N>,
}

/// Runs the loop from the plant's current state, calling `sink` at every control instant
/// t_k = k·T for k = 0..=N, and stopping early when it returns `Break`. Returns the time of the
/// last sample taken (s). The controller advances after each sample but the last (there is no
/// next period), before the plant steps; the two do not depend on each other within a period.
pub fn run_loop<const N: usize, C, P, F>(
    controller: &mut C,
    plant: &mut P,
    reference: &SinusoidReference<N>,
    options: LoopOptions<'_, N>,
    settings: &LoopSettings,
    mut sink: F,
) -> Result<f64, SimError>
where
    C: SampledController<N>,
    P: Plant<N>,
    F: FnMut(&Sample<N>, &[PassiveObserver<N>]) -> ControlFlow<()>,
{
    let LoopOptions { passive, nominal } = options;
    let dt = settings.control_period_s;
    let steps = settings.steps();
    let mut sensor = Sensor::new(settings.sensor);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let state = plant.state();
        let measured = sensor.measure(&state);
        let desired = reference.sample(t);
        let out = controller.output(t, &measured, &desired)?;
        if k < steps {
            controller.advance(t, dt)?;
        }
        let d = if settings.record_disturbance {
            let nominal_qdd = match nominal {
                NominalAcceleration::FromController => {
                    out.e2_rate_model
                        .ok_or_else(|| no_rate("the true disturbance d"))?
                        + desired.qdd
                }
                NominalAcceleration::Model(f) => {
                    f(&state, &out.tau).map_err(|reason| SimError::Plant { time_s: t, reason })?
                }
            };
            plant.acceleration(&out.tau)? - nominal_qdd
        } else {
            JointVectorN::repeat(f64::NAN)
        };
        let e2_rate_model = match (passive.is_empty(), out.e2_rate_model) {
            (true, rate) => rate.unwrap_or_else(JointVectorN::zeros),
            (false, Some(rate)) => rate,
            (false, None) => return Err(no_rate("passive observers")),
        };
        for p in passive.iter_mut() {
            (p.s_o, p.v_o) = p.observer.output(&p.state, &out.e2);
        }
        let flow = sink(
            &Sample {
                t_s: t,
                q: state.q,
                qd: state.qd,
                q_ref: desired.q,
                qd_ref: desired.qd,
                e1: state.q - desired.q,
                e2: state.qd - desired.qd,
                tau: out.tau,
                v_o: out.v_o,
                d,
                s: out.s,
                s_o: out.s_o,
                tau_terms: out.tau_terms,
            },
            passive,
        );
        if flow.is_break() {
            return Ok(t);
        }
        for p in passive.iter_mut() {
            p.observer
                .advance(&mut p.state, &p.s_o, &p.v_o, &e2_rate_model, dt);
        }
        if k < steps {
            plant.step(&out.tau, dt)?;
            check_state(&plant.state(), t + dt, settings)?;
        }
    }
    Ok(steps as f64 * dt)
}

fn no_rate(what: &str) -> SimError {
    SimError::InvalidScenario {
        key: "passive_observers".to_owned(),
        rule: format!(
            "{what} needs a controller that reports its model's rate of e2 (a native one)"
        ),
    }
}

/// [`run_loop`] for a native controller with the scenario's passive observers, d from the
/// controller's prediction, and a sink that sees every sample. Allocation-free.
pub fn run_closed_loop_with<const N: usize, C, P, F>(
    controller: &C,
    data: &mut ControllerData<N>,
    plant: &mut P,
    reference: &SinusoidReference<N>,
    passive: &mut [PassiveObserver<N>],
    settings: &LoopSettings,
    mut sink: F,
) -> Result<(), SimError>
where
    C: JointController<N>,
    P: Plant<N>,
    F: FnMut(&Sample<N>, &[PassiveObserver<N>]),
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
pub fn run_closed_loop_until<const N: usize, C, P, F>(
    controller: &C,
    data: &mut ControllerData<N>,
    plant: &mut P,
    reference: &SinusoidReference<N>,
    passive: &mut [PassiveObserver<N>],
    settings: &LoopSettings,
    sink: F,
) -> Result<f64, SimError>
where
    C: JointController<N>,
    P: Plant<N>,
    F: FnMut(&Sample<N>, &[PassiveObserver<N>]) -> ControlFlow<()>,
{
    let options = LoopOptions {
        passive,
        nominal: NominalAcceleration::FromController,
    };
    // The native loop refuses a diverged initial state; an FMU's host leaves that to the FMU.
    check_state(&plant.state(), 0.0, settings)?;
    let mut native = NativeController { controller, data };
    run_loop(&mut native, plant, reference, options, settings, sink)
}

/// A recording with room for `settings`' samples and one trace per passive observer.
fn recording_for<const N: usize>(
    passive: &[PassiveObserver<N>],
    settings: &LoopSettings,
) -> Recording<N> {
    let n = settings.steps() + 1;
    Recording {
        samples: Vec::with_capacity(n),
        passive: passive
            .iter()
            .map(|p| PassiveTrace {
                label: p.label.clone(),
                v_o: Vec::with_capacity(n),
            })
            .collect(),
    }
}

/// Runs the loop and keeps every sample and every passive estimate.
pub fn run_closed_loop<const N: usize, C: JointController<N>, P: Plant<N>>(
    controller: &C,
    data: &mut ControllerData<N>,
    plant: &mut P,
    reference: &SinusoidReference<N>,
    passive: &mut [PassiveObserver<N>],
    settings: &LoopSettings,
) -> Result<Recording<N>, SimError> {
    let mut recording = recording_for(passive, settings);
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

/// Runs the loop with any [`SampledController`] (an FMU through an importer) and keeps every
/// sample. The true disturbance d is the plant's acceleration minus `nominal`'s under the same
/// torque; the controller measures the true state (no sensor model: an FMU comparison runs the
/// loop as the FMU's host would) and there are no passive observers.
pub fn run_sampled_loop<const N: usize, C, A, P>(
    controller: &mut C,
    nominal: &A,
    plant: &mut P,
    reference: &SinusoidReference<N>,
    settings: &LoopSettings,
) -> Result<Recording<N>, SimError>
where
    C: SampledController<N>,
    A: ArmDynamics<N>,
    P: Plant<N>,
{
    let settings = LoopSettings {
        sensor: SensorConfig::default(),
        record_disturbance: true,
        ..*settings
    };
    let model = |state: &ArmStateN<N>, tau: &JointVectorN<N>| {
        forward_dynamics(nominal, &state.q, &state.qd, tau)
    };
    let options = LoopOptions {
        passive: &mut [],
        nominal: NominalAcceleration::Model(&model),
    };
    let mut recording = recording_for(&[], &settings);
    run_loop(controller, plant, reference, options, &settings, |s, _| {
        recording.samples.push(*s);
        ControlFlow::Continue(())
    })?;
    Ok(recording)
}
