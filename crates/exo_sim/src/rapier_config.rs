//! The `[rapier]` table of a scenario: how the Rapier plant (`exo_rapier`) is driven.
//!
//! These types live here, not in `exo_rapier`, because `exo_rapier` depends on `exo_sim` (its arm
//! is an exo_sim `Plant`) and the scenario reads and validates `[rapier]` when the file is read,
//! so every bad key is refused before any run. They are plain data: nothing here depends on
//! Rapier.

use serde::Deserialize;

use crate::{invalid, SimError};

/// How the Rapier plant turns the commanded torque into joint motion (`[rapier] actuator`). Only
/// `exo_rapier` acts on it; the analytic plants ignore the `[rapier]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RapierActuatorKind {
    /// Equal and opposite body torques: the exact generalized force τ (the reference path).
    #[default]
    Torque,
    /// Each joint's Rapier motor delivers τ (a force-based velocity motor saturated at
    /// max_force = |τ|, capped by `[actuator] torque_limits_nm`).
    Motor,
    /// Each joint's Rapier motor is a position/velocity servo (`[rapier.servo]`); the controller's
    /// torque is not applied as such.
    Servo,
}

/// What the servo tracks (`[rapier.servo] setpoint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServoSetpointKind {
    /// x_d(t_{k+1}), ẋ_d(t_{k+1}) of the scenario's reference: the servo alone, a baseline; the
    /// controller runs but its torque is not applied.
    Reference,
    /// The state the controller's τ_k would reach at t_{k+1} on the arm's own model without the
    /// load (q̈ = M⁻¹(τ − C q̇ − G), held over the period).
    Controller,
}

/// The joint servo of `actuator = "servo"` (`[rapier.servo]`), per joint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RapierServoConfig<const N: usize = 5> {
    /// Position gain k_p ≥ 0 (N·m/rad).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub stiffness_nm_per_rad: [f64; N],
    /// Velocity gain k_d ≥ 0 (N·m·s/rad); k_p + k_d > 0 on every joint.
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub damping_nm_s_per_rad: [f64; N],
    /// What the servo tracks.
    pub setpoint: ServoSetpointKind,
}

fn default_solver_iterations() -> usize {
    4
}

/// The Rapier plant's settings (`[rapier]`, optional; all keys have defaults).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RapierConfig<const N: usize = 5> {
    /// How the commanded torque reaches the joints; `torque` by default.
    #[serde(default)]
    pub actuator: RapierActuatorKind,
    /// Rapier substeps per control period (`num_solver_iterations`), ≥ 1; 4 by default.
    #[serde(default = "default_solver_iterations")]
    pub solver_iterations: usize,
    /// The servo, required when `actuator = "servo"` (ignored otherwise).
    #[serde(default)]
    pub servo: Option<RapierServoConfig<N>>,
    /// Per-joint [lower, upper] (rad), enforced by Rapier's joint-limit rows in every mode; none by
    /// default, like the analytic plants. In `motor` and `servo` Rapier also clamps the motor's
    /// target velocity to [(lower − q)/h, (upper − q)/h], so near a limit the motor delivers less
    /// than asked.
    #[serde(default, deserialize_with = "exo_model::per_joint::deserialize_option")]
    pub joint_limits_rad: Option<[[f64; 2]; N]>,
}

impl<const N: usize> Default for RapierConfig<N> {
    fn default() -> Self {
        Self {
            actuator: RapierActuatorKind::default(),
            solver_iterations: default_solver_iterations(),
            servo: None,
            joint_limits_rad: None,
        }
    }
}

impl<const N: usize> RapierConfig<N> {
    /// Checks every key (as `rapier.<key>`).
    pub fn validate(&self) -> Result<(), SimError> {
        if self.solver_iterations == 0 {
            return Err(invalid(
                "rapier.solver_iterations",
                "must be ≥ 1 (it is the number of substeps), found 0",
            ));
        }
        for (i, [lower, upper]) in self.joint_limits_rad.iter().flatten().enumerate() {
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(invalid(
                    &format!("rapier.joint_limits_rad[{i}]"),
                    &format!("must be finite with lower < upper (got [{lower}, {upper}])"),
                ));
            }
        }
        match &self.servo {
            None if self.actuator == RapierActuatorKind::Servo => Err(invalid(
                "rapier.servo",
                "is required when rapier.actuator = \"servo\"",
            )),
            None => Ok(()),
            Some(servo) => {
                for (key, gains) in [
                    (
                        "rapier.servo.stiffness_nm_per_rad",
                        &servo.stiffness_nm_per_rad,
                    ),
                    (
                        "rapier.servo.damping_nm_s_per_rad",
                        &servo.damping_nm_s_per_rad,
                    ),
                ] {
                    if let Some(i) = gains.iter().position(|g| !(g.is_finite() && *g >= 0.0)) {
                        return Err(invalid(
                            &format!("{key}[{i}]"),
                            &format!("must be finite and ≥ 0 (got {})", gains[i]),
                        ));
                    }
                }
                let stiff = &servo.stiffness_nm_per_rad;
                match (0..N).find(|&i| stiff[i] + servo.damping_nm_s_per_rad[i] <= 0.0) {
                    Some(i) => Err(invalid(
                        &format!("rapier.servo[{i}]"),
                        "stiffness and damping are both 0: the servo would do nothing",
                    )),
                    None => Ok(()),
                }
            }
        }
    }
}
