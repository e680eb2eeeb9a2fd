//! Closed-form dynamics of the wearable 5-DOF upper-limb exoskeleton of Zhang, Yang, Wang and Sun
//! (Control Theory & Applications 37(1), 2020), whose appendix is the simplified PUMA 560 model of
//! Armstrong, Khatib and Burdick (1986) with q4 = q5 = 0 inside every trigonometric term.
//!
//! ```text
//!     M(q) q̈ + C(q, q̇) q̇ + G(q) = τ − τ_d − τ_h          (paper eq. 1)
//! ```
//!
//! Units: q in rad, q̇ in rad/s, torques in N·m, inertias in kg·m².
//!
//! Principal items:
//! - [`PaperConstants`]: the constant set (I1..I24, Im3, g1..g5), loaded from TOML in `models/constants/`.
//! - [`PaperArm`]: the corrected model (corrections 1-5 of `shared/design/model.md`, Christoffel C,
//!   printed G). This is *the* paper model used everywhere else.
//! - [`PrintedAppendixArm`]: the appendix exactly as printed (typos and an energy-creating C),
//!   kept only so that users can see what the corrections change. Do not control with it.
//! - [`ClosedFormArm`], [`ModelVariant`]: either variant, chosen at run time.
//! - [`ArmDynamics`]: the trait both implement, and that the controller and the plants consume.
//! - [`forward_dynamics`], [`kinetic_energy`]: model-independent helpers.
//!
//! Everything here is allocation-free: joint quantities are stack-allocated nalgebra types.

mod constants;
mod dynamics;
pub mod lane_trig;
mod paper;
pub mod per_joint;
mod printed;
mod trig;
mod variant;

pub use constants::{GravityConstants, InertiaConstants, PaperConstants};
pub use dynamics::{
    dense_forward_dynamics, forward_dynamics, kinetic_energy, ArmDynamics, ConfigurationAnchor,
    DynamicsTerms,
};
pub use paper::PaperArm;
pub use printed::PrintedAppendixArm;
pub use variant::{ClosedFormArm, ModelVariant};

/// Number of actuated joints.
pub const N_JOINTS: usize = 5;

/// The PUMA 560 joint torque limits of joints 1-5 (N·m): the `effort` of
/// `models/arms/puma560-5dof.urdf` and the limits of `models/scenarios/4.1-torque-limited.toml`
/// (`exo_rapier/tests/actuators.rs` checks both against this table).
pub const PUMA_TORQUE_LIMITS_NM: [f64; N_JOINTS] = [97.6, 186.4, 89.4, 24.2, 20.1];

/// The most joints an arm may have (the run-time dispatch over N in the CLI covers 1..=7).
pub const MAX_JOINTS: usize = 7;

/// A per-joint column vector (q, q̇, τ, ...) of an arm with `N` joints.
pub type JointVectorN<const N: usize> = nalgebra::SVector<f64, N>;

/// A joint-space matrix (M, C, ...) of an arm with `N` joints.
pub type JointMatrixN<const N: usize> = nalgebra::SMatrix<f64, N, N>;

/// A per-joint column vector of the paper's 5 joints. Not `JointVectorN<N = 5>` with a default: in
/// an expression (`JointVector::new(..)`) an alias's default is not applied, N is inferred, and the
/// 5-argument `new` becomes ambiguous at every such call.
pub type JointVector = JointVectorN<N_JOINTS>;

/// A joint-space matrix of the paper's 5 joints.
pub type JointMatrix = JointMatrixN<N_JOINTS>;

/// Joint positions and velocities of the paper's 5 joints (a plain alias, like [`JointVector`]:
/// `ArmState::default()` must not leave N to inference).
pub type ArmState = ArmStateN<N_JOINTS>;

/// Joint positions and velocities: the measured state of an arm with `N` joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmStateN<const N: usize> {
    /// Joint angles q (rad).
    pub q: JointVectorN<N>,
    /// Joint velocities q̇ (rad/s).
    pub qd: JointVectorN<N>,
}

// By hand: the derive would ask `JointVectorN<N>: Default`, which nalgebra gives only for sizes it
// lists, not for a generic `N`.
impl<const N: usize> Default for ArmStateN<N> {
    fn default() -> Self {
        Self {
            q: JointVectorN::<N>::zeros(),
            qd: JointVectorN::<N>::zeros(),
        }
    }
}

/// Everything that can go wrong in this crate.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ModelError {
    /// The constant file is not valid TOML or lacks a constant (the message names it).
    #[error("constant set: {message}")]
    Parse {
        /// The parser's message, naming the key, line and column.
        message: String,
    },
    /// A constant is NaN or infinite.
    #[error("constant `{name}` must be finite, found {value}")]
    NonFiniteConstant {
        /// The constant's name as written in the TOML file (e.g. `I13`).
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The inertia matrix lost positive definiteness (only possible with unphysical constants or a
    /// non-finite configuration).
    #[error("mass matrix is not positive definite at q = {q:?}")]
    MassMatrixNotPositiveDefinite {
        /// The configuration at which Cholesky failed (rad), one entry per joint (built only on
        /// this error path, so the hot path allocates nothing).
        q: Vec<f64>,
    },
}
