//! The plant FMU of any serial arm of 1 to 7 joints, given as a URDF and an arm file
//! (`exo_rigid`), read from the FMU's `resources/` at `fmi2Instantiate` /
//! `fmi3InstantiateCoSimulation`: FMI 2.0 and FMI 3.0 Co-Simulation from one binary.
//!
//! The plant is `exo_sim::AnalyticPlant<RigidBodyModel<N>, N>` (CRBA/RNEA forward dynamics,
//! classical RK4, `rk4_substeps` per communication step) under the load τ_d(t) + τ_h of
//! `exo_sim` (each load parameter one per joint, [`exo_plant_common::variables::ARM_COMMON`]):
//! what `exofmu run --plant rigid` steps natively. Variables, doStep and FMU states are
//! [`exo_plant_common::arm::ArmPlant`]`<N>`, the paper plant FMUs' code for N joints; the kind,
//! tables and packing are [`exo_plant_common::arm`], which the CLI links (this crate's `fmi2*` and
//! `fmi3*` symbols would clash there with the arm controller FMU's).
//!
//! One binary serves every arm: the packing command (`exofmu fmu arm-plant`,
//! [`exo_plant_common::arm::package`]) writes the modelDescriptions for the arm's N (FMI 2.0:
//! `q[1]`..`q[N]`; FMI 3.0: `q` a Float64 array with `<Dimension start="N"/>`) with the start
//! values of a scenario (or the table's), and puts the arm file, its URDF and [`MANIFEST_FILE`]
//! (N, the arm file's name and every parameter's start value) into `resources/`. At
//! instantiation the binary reads them (`exo_arm_common::Resources`), builds
//! `RigidBodyModel<N>`, recomputes the GUID (FMI 3.0: the instantiation token) of the description
//! they give and holds the plant for that N ([`ArmPlantFmu`], `exo_arm_common::ArmFmu`, the same
//! instance type as the arm controller FMU's). A bad file, an arm of another N, or a
//! modelDescription that is not the one the resources give is an error through the FMI logger
//! naming the file, link or joint and the rule; the instantiate function returns NULL.
//!
//! Build the binary and the two example arms' FMUs with `bash fmu/exo_arm_plant/build.sh`
//! (`target/fmu/exo_arm_plant-{planar-2link,panda}.fmu` and `...-fmi3.fmu`).

pub use exo_plant_common::arm::{ArmPlantFmu, MANIFEST_FILE, MODEL_IDENTIFIER};

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::ArmPlantFmu);
}

/// The 75 `fmi3*` functions, from the same model (the names do not clash with `fmi2*`).
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(crate::ArmPlantFmu);
}
