//! What the two arm FMUs share: `exo_arm_controller` (the FTDO + NTSMC controller) and
//! `exo_arm_plant` (the rigid-body plant, RK4), both for any serial arm of 1 to 7 joints given as
//! a URDF and an arm file, read from the FMU's `resources/` at `fmi2Instantiate` /
//! `fmi3InstantiateCoSimulation`. One source for:
//!
//! - [`Manifest`]: `resources/<model identifier>.toml` (N, the arm file's name, every parameter's
//!   start value), written by the packing command and read by the binary; [`ArmFmuError`], why a
//!   packing or an instantiation is refused (the file, the key or the rule);
//! - [`resources`]: reading the manifest and the arm from `resources/`, and [`HostToken`], the
//!   check of the host's GUID (FMI 3.0: instantiation token) against the description the
//!   resources give;
//! - [`package`]: the archives' entries besides the binary (each version's modelDescription and
//!   documentation, and the same `resources/`);
//! - [`ArmFmu`]: the FMU's instance, the model for the arm's N (one variant per N, chosen at
//!   instantiation; [`ArmModels`] says which models), and [`for_joints!`], the one dispatch from
//!   a joint count to the const generic N.
//!
//! Each FMU names itself with an [`ArmFmuKind`]. No C symbols here: the CLI links this crate
//! beside both FMUs' packing code.

mod error;
mod instance;
pub mod manifest;
pub mod package;
pub mod resources;

pub use error::ArmFmuError;
pub use instance::{ArmFmu, ArmModels};
pub use manifest::Manifest;
pub use resources::{HostToken, Resources};

/// What names one arm FMU in its files and messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArmFmuKind {
    /// The `modelIdentifier` and binary name (`exo_arm_controller`).
    pub model_identifier: &'static str,
    /// The manifest's name in `resources/` (`exo_arm_controller.toml`).
    pub manifest_file: &'static str,
    /// The command that packs it (`exofmu fmu arm`), for the messages that say to repack.
    pub command: &'static str,
    /// What it is, in messages ("controller", "plant").
    pub what: &'static str,
}

/// `$body` with the const `$n: usize` set to `$joints` (an expression of 1 to
/// [`exo_model::MAX_JOINTS`]), or `$fallback` for any other count (`$other` bound to it): the one
/// dispatch from a run-time joint count to the const generic N of both arm FMUs.
///
/// ```
/// fn zeros<const N: usize>() -> usize { [0.0_f64; N].len() }
/// let n = exo_arm_common::for_joints!(5, N => zeros::<N>(), other => other + 100);
/// assert_eq!(n, 5);
/// assert_eq!(exo_arm_common::for_joints!(8, N => zeros::<N>(), other => other + 100), 108);
/// ```
#[macro_export]
macro_rules! for_joints {
    ($joints:expr, $n:ident => $body:expr, $other:pat => $fallback:expr) => {
        match $joints {
            1 => {
                const $n: usize = 1;
                $body
            }
            2 => {
                const $n: usize = 2;
                $body
            }
            3 => {
                const $n: usize = 3;
                $body
            }
            4 => {
                const $n: usize = 4;
                $body
            }
            5 => {
                const $n: usize = 5;
                $body
            }
            6 => {
                const $n: usize = 6;
                $body
            }
            7 => {
                const $n: usize = 7;
                $body
            }
            $other => $fallback,
        }
    };
}

const _: () = assert!(
    exo_model::MAX_JOINTS == 7,
    "for_joints! and ArmFmu have one arm per joint count 1..=MAX_JOINTS"
);
