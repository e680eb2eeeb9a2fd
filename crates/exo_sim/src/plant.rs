//! Plants: what the controller drives. The analytic plant integrates a closed-form model with RK4.

use exo_model::{forward_dynamics, ArmDynamics, ArmState, JointVector};

use crate::load::PlantLoad;
use crate::SimError;

/// A simulated arm that takes joint torques held constant over a step (zero-order hold).
///
/// Implemented by [`AnalyticPlant`], the Rapier arm (`exo_rapier`) and plant FMUs (`cosim_master`).
pub trait Plant {
    /// Current simulation time (s).
    fn time_s(&self) -> f64;

    /// Current joint state.
    fn state(&self) -> ArmState;

    /// Advances by `dt_s` with the commanded torque `tau` held constant.
    fn step(&mut self, tau: &JointVector, dt_s: f64) -> Result<(), SimError>;

    /// Joint acceleration at the current state under `tau`, including every plant-side load
    /// (used to record the true lumped disturbance). `&mut` because asking an external plant (an
    /// FMU) means setting its inputs.
    fn acceleration(&mut self, tau: &JointVector) -> Result<JointVector, SimError>;
}

/// A closed-form arm integrated with classical RK4, `substeps` per step, loaded by τ_d and τ_h.
#[derive(Debug, Clone)]
pub struct AnalyticPlant<A> {
    arm: A,
    load: PlantLoad,
    substeps: u32,
    state: ArmState,
    time_s: f64,
}

impl<A: ArmDynamics> AnalyticPlant<A> {
    /// A plant at `initial` and t = 0. `substeps` ≥ 1 RK4 steps are taken per [`Plant::step`].
    pub fn new(arm: A, load: PlantLoad, substeps: u32, initial: ArmState) -> Self {
        Self {
            arm,
            load,
            substeps: substeps.max(1),
            state: initial,
            time_s: 0.0,
        }
    }

    /// Moves the plant to `state` at time `time_s` (a restored FMU state, a start time other than 0).
    pub fn set_state(&mut self, state: ArmState, time_s: f64) {
        self.state = state;
        self.time_s = time_s;
    }

    /// The model being integrated.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    #[inline]
    fn qdd(
        &self,
        t: f64,
        q: &JointVector,
        qd: &JointVector,
        tau: &JointVector,
    ) -> Result<JointVector, SimError> {
        let net = tau - self.load.torque(t, q, qd);
        forward_dynamics(&self.arm, q, qd, &net)
            .map_err(|reason| SimError::Plant { time_s: t, reason })
    }
}

impl<A: ArmDynamics> Plant for AnalyticPlant<A> {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmState {
        self.state
    }

    fn step(&mut self, tau: &JointVector, dt_s: f64) -> Result<(), SimError> {
        let h = dt_s / f64::from(self.substeps);
        let (mut q, mut v) = (self.state.q, self.state.qd);
        let t0 = self.time_s;
        for k in 0..self.substeps {
            let t = t0 + f64::from(k) * h;
            let a1 = self.qdd(t, &q, &v, tau)?;
            let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
            let a2 = self.qdd(t + h / 2.0, &q2, &v2, tau)?;
            let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
            let a3 = self.qdd(t + h / 2.0, &q3, &v3, tau)?;
            let (q4, v4) = (q + v3 * h, v + a3 * h);
            let a4 = self.qdd(t + h, &q4, &v4, tau)?;
            q += (v + (v2 + v3) * 2.0 + v4) * (h / 6.0);
            v += (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
        }
        self.state = ArmState { q, qd: v };
        self.time_s = t0 + dt_s;
        Ok(())
    }

    fn acceleration(&mut self, tau: &JointVector) -> Result<JointVector, SimError> {
        self.qdd(self.time_s, &self.state.q, &self.state.qd, tau)
    }
}
