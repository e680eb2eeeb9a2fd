//! [`RapierError`] and its mapping onto [`exo_sim::SimError`].

use exo_sim::SimError;

/// Everything that can go wrong in this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RapierError {
    /// A [`crate::RapierSettings`] field breaks its rule.
    #[error("Rapier settings `{field}`: {rule}")]
    InvalidSetting {
        /// The field, e.g. `num_solver_iterations`.
        field: &'static str,
        /// The rule and the offending value.
        rule: String,
    },
    /// The analytic companion model could not be built (wrong joint count, ...).
    /// The cause is part of the message and not also a `source()` (a chain printer would repeat
    /// it), so `to_string()` is complete where the error becomes a plant message.
    #[error("arm description: {0}")]
    Description(exo_rigid::RigidError),
    /// Rapier refused the arm or did not end up with one DOF per joint.
    #[error("building the Rapier multibody at joint `{joint}`: {reason}")]
    Build {
        /// The joint being built (or `<arm>` for the whole chain).
        joint: String,
        /// What went wrong.
        reason: String,
    },
    /// The initial or reset state is not finite.
    #[error("state {quantity}[{joint}] (`{name}`) must be finite, found {value}")]
    InvalidState {
        /// `q` or `qd`.
        quantity: &'static str,
        /// 1-based joint number.
        joint: usize,
        /// The joint's URDF name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// The step size is not a finite positive number.
    #[error("at t = {time_s:.6} s: step size dt_s must be finite and > 0, found {dt_s}")]
    InvalidStep {
        /// When (s).
        time_s: f64,
        /// The offending step (s).
        dt_s: f64,
    },
    /// A torque on a joint is NaN or infinite; nothing was stepped.
    #[error(
        "at t = {time_s:.6} s: {source_name} on joint {joint} (`{name}`) must be finite, \
         found {value}"
    )]
    NonFiniteTorque {
        /// When (s).
        time_s: f64,
        /// `commanded torque` or `plant load` (τ_d + τ_h).
        source_name: &'static str,
        /// 1-based joint number.
        joint: usize,
        /// The joint's URDF name.
        name: String,
        /// The offending value (N·m).
        value: f64,
    },
    /// The servo setpoint of `setpoint = "controller"` could not be computed (M(q) not positive
    /// definite); nothing was stepped.
    #[error("at t = {time_s:.6} s: servo setpoint from the commanded torque: {reason}")]
    Setpoint {
        /// When (s).
        time_s: f64,
        /// Why.
        reason: exo_model::ModelError,
    },
    /// Rapier's state became NaN or infinite during a step.
    #[error(
        "state became non-finite at t = {time_s:.6} s: {quantity}[{joint}] (`{name}`) = {value}"
    )]
    NonFiniteState {
        /// End of the failed step (s).
        time_s: f64,
        /// `q` or `qd`.
        quantity: &'static str,
        /// 1-based joint number.
        joint: usize,
        /// The joint's URDF name.
        name: String,
        /// The offending value.
        value: f64,
    },
}

/// How the plant's errors appear to the simulation loop: a non-finite state is
/// [`SimError::Diverged`] (quantity `q` or `qd`, 1-based joint, limit ±∞), as the loop reports it for
/// the analytic plant; everything else is [`SimError::PlantEngine`] with this error's message.
impl From<exo_rigid::RigidError> for RapierError {
    fn from(e: exo_rigid::RigidError) -> Self {
        Self::Description(e)
    }
}

impl From<RapierError> for SimError {
    fn from(e: RapierError) -> Self {
        match e {
            RapierError::NonFiniteState {
                time_s,
                quantity,
                joint,
                value,
                ..
            } => SimError::Diverged {
                time_s,
                joint,
                quantity,
                value,
                limit: f64::INFINITY,
            },
            RapierError::NonFiniteTorque { time_s, .. }
            | RapierError::InvalidStep { time_s, .. }
            | RapierError::Setpoint { time_s, .. } => SimError::PlantEngine {
                time_s,
                message: e.to_string(),
            },
            other => SimError::PlantEngine {
                time_s: 0.0,
                message: other.to_string(),
            },
        }
    }
}
