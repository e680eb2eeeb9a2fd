//! The same sampled-data loop for any controller behind a small interface: the native controller,
//! or an FMU through an importer (co-simulation with a native plant).

use exo_control::{ControllerData, JointController, SinusoidReference};
use exo_model::{forward_dynamics, ArmDynamics, ArmState, JointVector};

use crate::closed_loop::{LoopSettings, Recording, Sample};
use crate::plant::Plant;
use crate::SimError;

/// What a controller reports at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerOutput {
    /// Torque to hold until the next sample (N·m).
    pub tau: JointVector,
    /// Disturbance estimate (rad/s²).
    pub v_o: JointVector,
    /// Sliding variable.
    pub s: JointVector,
    /// Observer sliding variable (rad/s).
    pub s_o: JointVector,
    /// Position error (rad).
    pub e1: JointVector,
    /// Velocity error (rad/s).
    pub e2: JointVector,
}

/// A controller the loop samples every control period.
pub trait SampledController {
    /// Gives the measured state at `t_s` and returns the outputs (direct feedthrough).
    fn output(&mut self, t_s: f64, measured: &ArmState) -> Result<ControllerOutput, SimError>;

    /// Advances the controller's internal state from `t_s` by `dt_s`.
    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError>;
}

/// A native controller with its reference, as a [`SampledController`].
pub struct NativeController<'a, C> {
    /// The controller.
    pub controller: &'a C,
    /// Its data.
    pub data: &'a mut ControllerData,
    /// The reference it tracks.
    pub reference: SinusoidReference,
}

impl<C: JointController> SampledController for NativeController<'_, C> {
    fn output(&mut self, t_s: f64, measured: &ArmState) -> Result<ControllerOutput, SimError> {
        let desired = self.reference.sample(t_s);
        let tau = self
            .controller
            .evaluate(self.data, measured, &desired)
            .map_err(|reason| SimError::Controller {
                time_s: t_s,
                reason,
            })?;
        let d = &self.data;
        Ok(ControllerOutput {
            tau,
            v_o: d.v_o,
            s: d.s,
            s_o: d.s_o,
            e1: d.e1,
            e2: d.e2,
        })
    }

    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError> {
        self.controller
            .advance(self.data, dt_s)
            .map_err(|reason| SimError::Controller {
                time_s: t_s,
                reason,
            })
    }
}

/// Runs the loop with any [`SampledController`]: at t_k = k·T the plant's state goes to the
/// controller, its torque is held for T, then the controller advances. The true disturbance d is
/// the plant's acceleration minus `nominal`'s under the same torque.
pub fn run_sampled_loop<C, A, P>(
    controller: &mut C,
    nominal: &A,
    plant: &mut P,
    reference: &SinusoidReference,
    settings: &LoopSettings,
) -> Result<Recording, SimError>
where
    C: SampledController,
    A: ArmDynamics,
    P: Plant,
{
    let dt = settings.control_period_s;
    let steps = settings.steps();
    let mut samples = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let state = plant.state();
        let out = controller.output(t, &state)?;
        let nominal_qdd = forward_dynamics(nominal, &state.q, &state.qd, &out.tau)
            .map_err(|reason| SimError::Plant { time_s: t, reason })?;
        let desired = reference.sample(t);
        samples.push(Sample {
            t_s: t,
            q: state.q,
            qd: state.qd,
            q_ref: desired.q,
            qd_ref: desired.qd,
            e1: out.e1,
            e2: out.e2,
            tau: out.tau,
            v_o: out.v_o,
            d: plant.acceleration(&out.tau)? - nominal_qdd,
            s: out.s,
            s_o: out.s_o,
            tau_terms: Default::default(),
        });
        if k < steps {
            plant.step(&out.tau, dt)?;
            crate::closed_loop::check_state(&plant.state(), t + dt, settings)?;
            controller.advance(t, dt)?;
        }
    }
    Ok(Recording {
        samples,
        passive: Vec::new(),
    })
}
