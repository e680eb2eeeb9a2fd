//! Closed-loop simulation of the exoskeleton under the fixed-time controller.
//!
//! ```text
//!   scenario ──► controller (FTDO + NTSMC, period T) ──τ (zero-order hold)──► plant (RK4 sub-steps)
//!                    ▲                                                          │
//!                    └──────────────────── q, q̇ sampled at t_k = kT ◄───────────┘
//!                                   plant side: τ_d(t) and τ_h(q, q̇, q_d)
//! ```
//!
//! Principal items:
//! - [`Plant`] and [`AnalyticPlant`] (a closed-form arm integrated with RK4);
//! - [`PlantLoad`]: τ_d and τ_h, which the controller does not know;
//! - [`run_loop`], the one sampled-data loop, for any [`SampledController`] (the native law or a
//!   baseline through [`NativeController`], an FMU through an importer), with the sensor, passive
//!   observers and early stop as options; [`run_closed_loop`] / [`run_closed_loop_with`] /
//!   [`run_sampled_loop`] are its common uses; the recorded [`Sample`];
//! - [`RunMetrics`]: settling times, observer convergence, peak torque, RMS error, chattering;
//! - [`SensorConfig`]: measurement noise and delay between the plant and the controller;
//! - [`Scenario`]: one run as TOML data (`models/scenarios/`), with the control law it names.
//!
//! The loop allocates nothing per step (the recording is preallocated).

mod budget;
mod closed_loop;
mod load;
pub mod metrics;
mod plant;
mod rapier_config;
mod recording;
mod scenario;
mod sensor;

pub use budget::{Budget, Limit, RunCost, CSV_BYTES_PER_VALUE, CSV_VALUES_PER_ROW};
pub use closed_loop::{
    run_closed_loop, run_closed_loop_until, run_closed_loop_with, run_loop, run_sampled_loop,
    ControllerOutput, LoopOptions, LoopSettings, NativeController, NominalAcceleration,
    PassiveObserver, SampledController,
};
pub use load::{InteractionTorque, PlantLoad, SinusoidDisturbance};
pub use metrics::{
    ideal_torque_variation, max_joint_rms, max_joint_step_rms, peak, peak_over_limit, rms,
    second_half, settling_time, variation_rate, ObserverConvergence, RunMetrics, SettlingTimes,
};
pub use plant::{AnalyticPlant, Plant};
pub use recording::{PassiveTrace, Recording, Sample, TorqueTerms};
// The controller's configuration is exo_control's; re-exported where scenarios are read.
pub use exo_control::{ActuatorConfig, ControllerConfig, LawConfig, LawKind};
pub use rapier_config::{RapierActuatorKind, RapierConfig, RapierServoConfig, ServoSetpointKind};
pub use scenario::{
    merge_toml, ClosedLoopSetup, InitialState, MetricsConfig, ModelConfig, ModelSource,
    PassiveObserverConfig, Scenario, SimulationConfig,
};
pub use sensor::{SensorConfig, MAX_DELAY_SAMPLES};

/// The paper's control period T = 0.125 ms (section 4), for tests and benchmarks; a scenario sets
/// its own (`simulation.control_period_s`).
pub const PAPER_CONTROL_PERIOD_S: f64 = 1.25e-4;

/// A value as a message shows it: plain between 1e-4 and 1e9, in exponent form beyond (so that
/// 1e300 is not 301 digits).
pub fn show(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Everything that can go wrong in a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state left its bounds or became NaN/Inf.
    #[error("diverged at t = {time_s:.6} s: {quantity}[{joint}] = {value} (limit ±{limit})")]
    Diverged {
        /// When (s).
        time_s: f64,
        /// 1-based joint number.
        joint: usize,
        /// `q` or `qd`.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// The bound it broke.
        limit: f64,
    },
    /// The controller rejected its input or produced a non-finite torque.
    #[error("controller failed at t = {time_s:.6} s: {reason}")]
    Controller {
        /// When (s).
        time_s: f64,
        /// Why.
        reason: exo_control::ControlError,
    },
    /// The plant model failed.
    #[error("plant failed at t = {time_s:.6} s: {reason}")]
    Plant {
        /// When (s).
        time_s: f64,
        /// Why.
        reason: exo_model::ModelError,
    },
    /// A plant that is not an `exo_model` model (a physics engine, an FMU) failed; the message is its
    /// own and names the joint or setting.
    #[error("plant failed at t = {time_s:.6} s: {message}")]
    PlantEngine {
        /// When (s).
        time_s: f64,
        /// The plant's error.
        message: String,
    },
    /// A controller outside this process (an FMU) failed; the message is its own.
    #[error("external controller failed at t = {time_s:.6} s: {message}")]
    External {
        /// When (s).
        time_s: f64,
        /// The controller's error, with the FMU's last log message.
        message: String,
    },
    /// The scenario's gains break one of the paper's conditions.
    #[error("scenario: {reason}")]
    Config {
        /// The violated condition.
        reason: exo_control::ControlError,
    },
    /// A scenario value breaks a rule.
    #[error("scenario key `{key}`: {rule}")]
    InvalidScenario {
        /// The key, e.g. `simulation.control_period_s`.
        key: String,
        /// The rule.
        rule: String,
    },
    /// A run would cost more than the command's budget (steps, memory, CSV bytes, runs).
    #[error("{keys} = {values}: {estimate}, over the budget of {limit} (raise it with {flag})")]
    OverBudget {
        /// The keys that set the cost.
        keys: String,
        /// Their values.
        values: String,
        /// The estimate with its unit.
        estimate: String,
        /// The limit.
        limit: String,
        /// The flag that raises the limit.
        flag: &'static str,
    },
    /// The scenario is not valid TOML or has a missing or unknown key (the message names it).
    #[error("scenario: {message}")]
    Parse {
        /// The parser's message with key, line and column.
        message: String,
    },
}

/// The error of a scenario key that breaks a rule (`key` as the file spells it).
pub(crate) fn invalid(key: &str, rule: &str) -> SimError {
    SimError::InvalidScenario {
        key: key.to_owned(),
        rule: rule.to_owned(),
    }
}
