//! The plant of any serial arm of 1 to 7 joints (URDF + arm file, `exo_rigid`): what the arm
//! plant FMU (`fmu/exo_arm_plant`, the C symbols and the reading of `resources/`) and its packing
//! command (`exofmu fmu arm-plant`) share, here because a crate with the FMU's `#[no_mangle]`
//! symbols cannot be linked into the CLI beside the arm controller FMU's.
//!
//! - [`RigidArm`]`<N>`: the [`PlantKind`] of `AnalyticPlant<RigidBodyModel<N>, N>` (RK4,
//!   `rk4_substeps`), [`table_for`] its variables ([`crate::variables::ARM_COMMON`]: the loads per
//!   joint);
//! - [`description`], [`model_description`], [`model_description_fmi3`]: the modelDescriptions for N (FMI 2.0 and 3.0) with the start
//!   values of the resources (the GUID or token the binary recomputes at instantiation);
//! - [`ArmPlants`]: the models of `exo_arm_common::ArmFmu` (the FMU's instance, shared with the
//!   arm controller FMU), built from `resources/` by [`resources::build`];
//! - [`package`]: the archives' entries from an arm file, its URDF and a scenario.
//!
//! The manifest (`resources/exo_arm_plant.toml`), its errors and the reading and packing of the
//! resources both arm FMUs share are `exo_arm_common`.

pub mod package;
pub mod resources;
mod tables;

use exo_arm_common::{ArmFmu, ArmFmuError, ArmFmuKind, ArmModels, HostToken, Resources};
use exo_model::ArmStateN;
use exo_rigid::RigidBodyModel;
use exo_sim::AnalyticPlant;
use fmi_export::description::{Array, ModelDescription, Table, Variable};
use fmi_export::{FmuError, InstantiationContext};

use crate::variables::Slot;
use crate::{Parameters, PlantFmu, PlantKind};

pub use tables::table_for;

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_arm_plant";

/// The manifest the packing command writes into `resources/` ([`exo_arm_common::Manifest`]).
pub const MANIFEST_FILE: &str = "exo_arm_plant.toml";

/// The names of the arm plant FMU in its files and messages.
pub const KIND: ArmFmuKind = ArmFmuKind {
    model_identifier: MODEL_IDENTIFIER,
    manifest_file: MANIFEST_FILE,
    command: "exofmu fmu arm-plant",
    what: "plant",
};

/// What an instance for N joints is built from: the arm's model and the start values of the
/// resources (what `fmi2Reset` returns to).
#[derive(Debug, Clone)]
pub struct ArmResources<const N: usize> {
    /// The rigid-body model of the arm.
    pub model: RigidBodyModel<N>,
    /// The parameters' start values (the manifest's).
    pub start: Parameters<N>,
}

/// The rigid-body plant of an N-joint arm.
#[derive(Debug)]
pub struct RigidArm<const N: usize>;

impl<const N: usize> PlantKind<N> for RigidArm<N> {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const DESCRIPTION: &'static str = "A serial arm read from resources/ (URDF + arm file) as a rigid-body model (CRBA, RNEA) integrated with RK4, under a sinusoidal disturbance and a human interaction torque";
    type Resources = ArmResources<N>;
    type Engine = AnalyticPlant<RigidBodyModel<N>, N>;

    fn table() -> &'static Table<Slot> {
        table_for::<N>()
    }

    fn load_resources(_: &InstantiationContext) -> Result<ArmResources<N>, FmuError> {
        Err(FmuError::error(
            "an arm plant is instantiated through ArmPlantFmu, which reads the arm",
        ))
    }

    fn start_values(resources: &ArmResources<N>) -> Parameters<N> {
        resources.start.clone()
    }

    fn check_engine_parameter(_: u8, value: i32) -> Result<(), String> {
        crate::check_substeps(value)
    }

    fn build(
        resources: &ArmResources<N>,
        parameters: &Parameters<N>,
        state: ArmStateN<N>,
        time_s: f64,
    ) -> Result<Self::Engine, FmuError> {
        let substeps = u32::try_from(parameters.engine[0]).unwrap_or(1).max(1);
        let mut plant = AnalyticPlant::new(resources.model, parameters.load(), substeps, state);
        plant.set_state(state, time_s);
        Ok(plant)
    }
}

/// The FMU's model for N joints.
pub type ArmPlant<const N: usize> = PlantFmu<RigidArm<N>, N>;

/// The arm plant's models: [`ArmPlant`]`<N>` for N = 1..7, built from the resources
/// ([`resources::build`]).
#[derive(Debug)]
pub struct ArmPlants;

impl ArmModels for ArmPlants {
    const KIND: ArmFmuKind = KIND;
    type Model<const N: usize> = ArmPlant<N>;

    fn build<const N: usize>(
        resources: &Resources,
        host: HostToken<'_>,
    ) -> Result<ArmPlant<N>, ArmFmuError> {
        resources::build::<N>(resources, host)
    }

    fn array<const N: usize>(vr: u32) -> Option<Array> {
        table_for::<N>().array(vr)
    }
}

/// The arm plant FMU's instance: the plant for the arm's joint count, chosen at instantiation.
pub type ArmPlantFmu = ArmFmu<ArmPlants>;

/// The description of the N-joint plant (the start values come with it:
/// [`model_description`], [`model_description_fmi3`]).
pub fn description<const N: usize>() -> ModelDescription<Slot> {
    crate::description::<RigidArm<N>, N>()
}

/// The start value of `v` in the description of the parameters `p`: a parameter's from `p`,
/// an input's from the table.
pub(crate) fn start_in<const N: usize>(p: &Parameters<N>, v: &Variable<Slot>) -> Option<f64> {
    p.value(v).or_else(|| v.start())
}

/// `modelDescription.xml` with the start values `p`.
pub fn model_description<const N: usize>(p: &Parameters<N>) -> String {
    description::<N>().xml_with_starts(&|v| start_in(p, v))
}

/// The FMI 3.0 `modelDescription.xml` with the start values `p` (the joint vectors as arrays
/// with `<Dimension start="N"/>`).
pub fn model_description_fmi3<const N: usize>(p: &Parameters<N>) -> String {
    description::<N>().xml3_with_starts(&|v| start_in(p, v))
}
