//! What the plant FMUs (`exo_plant_paper`, `exo_plant_rapier`: the paper's 5 joints;
//! `exo_arm_plant`: any arm of 1 to 7) share: the variable table, the instance logic and its FMU
//! states, generic over the plant and the joint count N (5 by default).
//!
//! - [`variables`]: the shared variables ([`variables::COMMON`]; [`variables::ARM_COMMON`] with
//!   the loads per joint) and the [`variables::Slot`] type; each FMU appends its integrator's
//!   Integer parameters with [`variables::groups`] ([`variables::groups_on`]);
//! - [`PlantKind`]`<N>`: what an FMU crate provides (identifier, table, resources, how to build
//!   the plant); [`PlantFmu`]`<K, N>` is the [`fmi_export::CoSimulationModel`] it exports;
//! - [`description`] and [`documentation`]: `modelDescription.xml` (GUID = hash of its content)
//!   and `documentation/index.html` of an FMU;
//! - [`arm`]: the plant of any arm of 1 to 7 joints (`exo_arm_plant`): its kind, variable
//!   tables, modelDescriptions, its models for `exo_arm_common::ArmFmu` and its packing, shared
//!   by the FMU and `exofmu fmu arm-plant`;
//! - `testing` (feature `testing`): the checks both FMUs' tests run on the built `.fmu`.
//!
//! # Step
//! `fmi2DoStep(t, h)` calls `plant.step(&(tau - tau_d), h)` on the [`exo_sim::Plant`]: the input
//! torque minus the extra disturbance input, held over the step; the plant adds its internal load
//! τ_d(t) + τ_h(q, q̇, x_d(t)) (paper eqs 1-2) on its own clock, which starts at 0. With the
//! default parameters and `tau_d = 0` this is bit for bit scenario 4.1's plant stepped natively.
//! Then the state is checked against `max_abs_q`, `max_abs_qd` ([`exo_sim::SimError::Diverged`]).
//!
//! # Outputs and ModelStructure
//! `q`, `qd` are `initial="calculated"` outputs: before the first step they are `q0`, `qd0`
//! (InitialUnknowns lists that dependency), afterwards the plant's state. They do not depend on the
//! inputs at the same instant (`dependencies=""` in Outputs): no direct feedthrough, so a master
//! can close the loop with a feedthrough controller without an algebraic loop.
//!
//! # FMU states
//! `fmi2GetFMUstate` clones the instance (the plant included); the serialized form is the
//! parameters, inputs, q, q̇, the plant's clock, the FMU's time and grid, and deserializing rebuilds
//! the plant there ([`PlantKind::build`]).

pub mod arm;
mod model;
#[cfg(feature = "testing")]
pub mod testing;
pub mod variables;

pub use model::{
    description, documentation, documentation_page, parameters_of, Parameters, PlantFmu, PlantKind,
    DEFAULT_STEP_S,
};

/// Most integrator substeps (`rk4_substeps`, `num_solver_iterations`) per communication step: one
/// `fmi2DoStep` stays bounded in time (without it, `rk4_substeps = 2147483647`, which the
/// call-sequence fuzzer of `crates/fmi_stress` sets, would make one step run for hours).
pub const MAX_SUBSTEPS: i32 = 1000;

/// The rule of a substep count (`rk4_substeps`, `num_solver_iterations`): 1 to [`MAX_SUBSTEPS`].
/// The cap keeps one fmi2DoStep bounded in time (2^31 RK4 steps would hang the host).
pub fn check_substeps(value: i32) -> Result<(), String> {
    if (1..=MAX_SUBSTEPS).contains(&value) {
        Ok(())
    } else {
        Err(format!("must be >= 1 and <= {MAX_SUBSTEPS}, got {value}"))
    }
}
