//! [`Actuator`]: how the commanded torque reaches the joints, and its mapping from a scenario's
//! `[rapier]` table ([`exo_sim::RapierConfig`]).

use exo_control::SinusoidReference;
use exo_model::JointVectorN;
use exo_sim::{RapierActuatorKind, Scenario, ServoSetpointKind};
use serde::Deserialize;

use crate::RapierError;

/// How Rapier integrates; the step size itself comes from [`exo_sim::Plant::step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RapierSettings {
    /// Rapier's `num_solver_iterations`, which for a multibody is the number of semi-implicit
    /// Euler substeps per step (h = dt / iterations); ≥ 1. Cost ∝ iterations, error ∝ h.
    pub num_solver_iterations: usize,
}

impl RapierSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), RapierError> {
        if self.num_solver_iterations == 0 {
            return Err(RapierError::InvalidSetting {
                field: "num_solver_iterations",
                rule: "must be ≥ 1 (it is the number of substeps), found 0".to_owned(),
            });
        }
        Ok(())
    }
}

/// The target velocity of the saturated velocity motor of [`Actuator::Motor`] (rad/s or m/s), far
/// beyond anything the motor can reach within a substep, so that Rapier's PGS row always ends at its
/// impulse bound ±max_force·h (the value the `rapier3d-mjcf` loader uses for a MuJoCo `<motor>`).
pub const UNREACHABLE_MOTOR_VELOCITY: f64 = 1e9;

/// How the commanded joint torque τ is applied. The plant load τ_d + τ_h always enters as body
/// torques (method (a)): it is not the motor's, so a motor limit does not cap it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuator<const N: usize = 5> {
    /// Method (a) of `rapier.md`: equal and opposite body torques, the exact generalized force τ.
    /// No limit is applied here (the controller clips to `[actuator] torque_limits_nm`).
    Torque,
    /// Method (b): each joint's motor is a force-based velocity motor with an unreachable target
    /// velocity in the direction of τ ([`UNREACHABLE_MOTOR_VELOCITY`]) and max_force =
    /// min(|τ|, limit), so Rapier's constraint solver applies exactly that.
    Motor {
        /// Per-joint torque limit (N·m), the motor's max_force; `None` = unlimited.
        torque_limits_nm: Option<JointVectorN<N>>,
    },
    /// Each joint's motor is a force-based position/velocity servo; τ is not applied as such.
    Servo(ServoSettings<N>),
}

/// The joint servo of [`Actuator::Servo`]: Rapier's implicit spring-damper
/// f = k_p (q_sp − q) + k_d (q̇_sp − q̇), capped at max_force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoSettings<const N: usize = 5> {
    /// k_p per joint (N·m/rad), ≥ 0.
    pub stiffness_nm_per_rad: JointVectorN<N>,
    /// k_d per joint (N·m·s/rad), ≥ 0, k_p + k_d > 0.
    pub damping_nm_s_per_rad: JointVectorN<N>,
    /// Per-joint max_force (N·m); `None` = unlimited.
    pub torque_limits_nm: Option<JointVectorN<N>>,
    /// What the servo tracks.
    pub setpoint: ServoSetpoint<N>,
}

/// The servo's setpoint (q_sp, q̇_sp), taken at the end of the step, t_{k+1}, and held over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ServoSetpoint<const N: usize = 5> {
    /// The reference x_d(t_{k+1}), ẋ_d(t_{k+1}): the servo is the whole controller (a baseline); the
    /// commanded τ is ignored.
    Reference(SinusoidReference<N>),
    /// The state the commanded τ_k would reach at t_{k+1} on the arm's own closed-form model without
    /// the load: q̈ = M⁻¹(τ − C q̇ − G), q̇_sp = q̇ + T q̈, q_sp = q + T q̇ + T²/2 q̈.
    Controller,
}

fn check_limits<const N: usize>(
    field: &'static str,
    limits: &Option<JointVectorN<N>>,
) -> Result<(), RapierError> {
    match limits.and_then(|l| {
        l.iter()
            .position(|x| !(x.is_finite() && *x > 0.0))
            .map(|i| (i, l[i]))
    }) {
        Some((i, value)) => Err(RapierError::InvalidSetting {
            field,
            rule: format!("joint {} must be finite and > 0, found {value}", i + 1),
        }),
        None => Ok(()),
    }
}

impl<const N: usize> Actuator<N> {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), RapierError> {
        match self {
            Self::Torque => Ok(()),
            Self::Motor { torque_limits_nm } => {
                check_limits("motor.torque_limits_nm", torque_limits_nm)
            }
            Self::Servo(servo) => {
                check_limits("servo.torque_limits_nm", &servo.torque_limits_nm)?;
                for (field, gains) in [
                    ("servo.stiffness_nm_per_rad", &servo.stiffness_nm_per_rad),
                    ("servo.damping_nm_s_per_rad", &servo.damping_nm_s_per_rad),
                ] {
                    if let Some(i) = gains.iter().position(|g| !(g.is_finite() && *g >= 0.0)) {
                        return Err(RapierError::InvalidSetting {
                            field,
                            rule: format!(
                                "joint {} must be finite and ≥ 0, found {}",
                                i + 1,
                                gains[i]
                            ),
                        });
                    }
                }
                match (0..N)
                    .find(|&i| servo.stiffness_nm_per_rad[i] + servo.damping_nm_s_per_rad[i] <= 0.0)
                {
                    // Rapier reads k = c = 0 as an infinitely stiff velocity constraint, not as "off".
                    Some(i) => Err(RapierError::InvalidSetting {
                        field: "servo",
                        rule: format!("joint {}: stiffness and damping are both 0", i + 1),
                    }),
                    None => Ok(()),
                }
            }
        }
    }

    /// Short name as in the scenario file: `torque`, `motor` or `servo`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Torque => "torque",
            Self::Motor { .. } => "motor",
            Self::Servo(_) => "servo",
        }
    }
}

/// The Rapier settings and actuator a scenario asks for: its `[rapier]` table (defaults when
/// absent: torque path, 4 substeps), `[actuator] torque_limits_nm` as the motor's or servo's
/// max_force, and the scenario's reference for a reference-driven servo.
pub fn scenario_actuator<const N: usize>(
    scenario: &Scenario<N>,
) -> Result<(RapierSettings, Actuator<N>), RapierError> {
    let config = scenario.rapier.clone().unwrap_or_default();
    let settings = RapierSettings {
        num_solver_iterations: config.solver_iterations,
    };
    let torque_limits_nm = scenario.control.torque_limits();
    let actuator = match config.actuator {
        RapierActuatorKind::Torque => Actuator::Torque,
        RapierActuatorKind::Motor => Actuator::Motor { torque_limits_nm },
        RapierActuatorKind::Servo => {
            let servo = config.servo.as_ref().ok_or(RapierError::InvalidSetting {
                field: "servo",
                rule: "the [rapier.servo] table is required when actuator = \"servo\"".to_owned(),
            })?;
            Actuator::Servo(ServoSettings {
                stiffness_nm_per_rad: JointVectorN::from(servo.stiffness_nm_per_rad),
                damping_nm_s_per_rad: JointVectorN::from(servo.damping_nm_s_per_rad),
                torque_limits_nm,
                setpoint: match servo.setpoint {
                    ServoSetpointKind::Reference => ServoSetpoint::Reference(scenario.reference),
                    ServoSetpointKind::Controller => ServoSetpoint::Controller,
                },
            })
        }
    };
    settings.validate()?;
    actuator.validate()?;
    Ok((settings, actuator))
}
