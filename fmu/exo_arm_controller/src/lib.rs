//! The FTDO + NTSMC fixed-time controller as an FMI 2.0 and FMI 3.0 Co-Simulation FMU for any
//! serial arm of 1 to 7 joints, given as a URDF and an arm file (`exo_rigid`), read from the
//! FMU's `resources/` at `fmi2Instantiate` / `fmi3InstantiateCoSimulation`.
//!
//! One binary serves every arm and both versions: the packaging command (`exofmu fmu arm`,
//! [`package`]) writes the modelDescription for the arm's joint count N (FMI 2.0: `q[1]`..`q[N]`;
//! FMI 3.0: `q` a Float64 array with `<Dimension start="N"/>`; the paper FMU's names and groups
//! without `constant_set` and `use_internal_reference`: `exo_controller_core::variables::ARM_GROUPS`)
//! and puts the arm file, its URDF and [`MANIFEST_FILE`] (N, the arm file's name and every
//! parameter's start value) into `resources/`. At instantiation the binary reads them
//! ([`exo_arm_common::Resources`], [`resources`]), builds `RigidBodyModel<N>` and picks the variant
//! of [`ArmControllerFmu`] for N (`exo_arm_common::ArmFmu`, shared with the arm plant FMU); get/set, doStep and FMU states are `exo_controller_core::Controller<ArmNominal<N>, N>`, the paper
//! FMU's code for N joints, and the FMI 3.0 array layout is the N-joint table's
//! ([`fmi_export::Fmi3Model::array`] of the instance). A bad file, an arm with another N than the
//! modelDescription, or a modelDescription that is not the one the resources give (its GUID, or
//! its instantiation token in FMI 3.0) is an error through the FMI logger naming the file, link
//! or joint and the rule, and the instantiate function returns NULL.
//!
//! Build the binary with `bash fmu/exo_arm_controller/build.sh` (also packs the two example arms
//! into `target/fmu/exo_arm_controller-{planar-2link,panda}.fmu` and `...-fmi3.fmu`).

pub mod description;
pub mod package;
pub mod resources;

use exo_arm_common::{ArmFmu, ArmFmuError, ArmFmuKind, ArmModels, HostToken, Resources};
use exo_controller_core::variables::{arm_table_for, Slot};
use exo_controller_core::{Controller, Nominal, Parameters};
use exo_rigid::RigidBodyModel;
use fmi_export::description::{Array, Table};
use fmi_export::{CoSimulationModel, FmuError, InstantiationContext};

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_arm_controller";

/// The manifest the packaging command writes into `resources/` ([`exo_arm_common::Manifest`]).
pub const MANIFEST_FILE: &str = "exo_arm_controller.toml";

/// The nominal model of an N-joint arm: its rigid-body model, built once at instantiation.
#[derive(Debug, Clone)]
pub struct ArmNominal<const N: usize>(pub RigidBodyModel<N>);

impl<const N: usize> Nominal<N> for ArmNominal<N> {
    type Arm = RigidBodyModel<N>;

    fn table() -> &'static Table<Slot> {
        arm_table_for::<N>()
    }

    fn guid() -> String {
        ArmControllerFmu::guid()
    }

    fn instantiate(_context: &InstantiationContext) -> Result<Self, FmuError> {
        Err(FmuError::error(
            "an arm controller is instantiated through ArmControllerFmu, which reads the arm",
        ))
    }

    fn nominal(&self, _p: &Parameters<N>) -> Result<RigidBodyModel<N>, FmuError> {
        Ok(self.0)
    }
}

/// The controller for N joints.
pub type ArmController<const N: usize> = Controller<ArmNominal<N>, N>;

/// The names of this FMU in its files and messages.
pub const KIND: ArmFmuKind = ArmFmuKind {
    model_identifier: MODEL_IDENTIFIER,
    manifest_file: MANIFEST_FILE,
    command: "exofmu fmu arm",
    what: "controller",
};

/// The arm controller's models: [`ArmController`]`<N>` for N = 1..7, built from the resources
/// ([`resources::build`]).
#[derive(Debug)]
pub struct ArmControllers;

impl ArmModels for ArmControllers {
    const KIND: ArmFmuKind = KIND;
    type Model<const N: usize> = ArmController<N>;

    fn build<const N: usize>(
        resources: &Resources,
        host: HostToken<'_>,
    ) -> Result<ArmController<N>, ArmFmuError> {
        resources::build::<N>(resources, host)
    }

    fn array<const N: usize>(vr: u32) -> Option<Array> {
        arm_table_for::<N>().array(vr)
    }
}

/// The FMU's instance: the controller for the arm's joint count, chosen at instantiation from
/// `resources/` (`exo_arm_common::ArmFmu`: get/set, doStep, FMU states and the FMI 3.0 layout of
/// the variant for N).
pub type ArmControllerFmu = ArmFmu<ArmControllers>;

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::ArmControllerFmu);
}

/// The 75 `fmi3*` functions.
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(crate::ArmControllerFmu);
}
