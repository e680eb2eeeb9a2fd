//! The paper's closed-form 5-DOF arm as an FMI 2.0 Co-Simulation plant FMU.
//!
//! The plant is [`exo_sim::AnalyticPlant`]`<`[`exo_model::ClosedFormArm`]`>` (corrected model,
//! constants chosen by `constant_set`: 1 paper, 2 Armstrong), integrated with classical RK4,
//! `rk4_substeps` per communication step, and loaded by τ_d(t) + τ_h; everything else (variables,
//! doStep, FMU states) is [`exo_plant_common`]. With the default parameters it is scenario 4.1's
//! plant, stepped exactly as the native closed loop steps it.
//!
//! Build the `.fmu` with `bash fmu/exo_plant_paper/build.sh` (writes
//! `target/fmu/exo_plant_paper.fmu`).

use exo_model::{ArmState, ClosedFormArm, ModelVariant, PaperConstants, N_JOINTS};
use exo_plant_common::variables::{groups, rk4_substeps, Slot, N_COMMON};
use exo_plant_common::{Parameters, PlantFmu, PlantKind};
use exo_sim::AnalyticPlant;
use fmi_export::description::{Group, Table, Type};
use fmi_export::{start_fn, FmuError, InstantiationContext};

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_plant_paper";

const PAPER_CONSTANTS: &str = include_str!("../../../models/constants/paper.toml");
const ARMSTRONG_CONSTANTS: &str = include_str!("../../../models/constants/armstrong.toml");

const GROUPS: [Group<Slot>; N_COMMON + 2] = groups([
    Group::parameter(
        "constant_set",
        Type::Integer,
        None,
        start_fn!(1.0),
        Slot::Engine(0),
        "Model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong",
    ),
    rk4_substeps(Slot::Engine(1)),
]);

fmi_export::variable_table! {
    /// The variables in value-reference order.
    pub static TABLE: Slot = GROUPS, joints = N_JOINTS;
}

/// The closed-form plant.
#[derive(Debug)]
pub enum PaperArm {}

/// The FMU's model: [`PlantFmu`] on the closed-form arm.
pub type PaperPlantFmu = PlantFmu<PaperArm>;

impl PlantKind for PaperArm {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const DESCRIPTION: &'static str = "The 5-DOF upper-limb exoskeleton arm of Zhang et al. (2020), closed-form corrected model integrated with RK4, under the paper's disturbance and human interaction torque";
    type Resources = ();
    type Engine = AnalyticPlant<ClosedFormArm>;

    fn table() -> &'static Table<Slot> {
        &TABLE
    }

    fn load_resources(_: &InstantiationContext) -> Result<(), FmuError> {
        Ok(())
    }

    fn check_engine_parameter(k: u8, value: i32) -> Result<(), String> {
        match (k, value) {
            (0, 1 | 2) => Ok(()),
            (0, _) => Err(format!("must be 1 (paper) or 2 (Armstrong), got {value}")),
            _ => exo_plant_common::check_substeps(value),
        }
    }

    fn build(
        _: &(),
        parameters: &Parameters<N_JOINTS>,
        state: ArmState,
        time_s: f64,
    ) -> Result<Self::Engine, FmuError> {
        let [constant_set, substeps] = parameters.engine;
        let text = match constant_set {
            1 => PAPER_CONSTANTS,
            _ => ARMSTRONG_CONSTANTS,
        };
        let constants = PaperConstants::from_toml_str(text)
            .map_err(|e| FmuError::error(format!("built-in constant set: {e}")))?;
        let mut plant = AnalyticPlant::new(
            ClosedFormArm::new(ModelVariant::Corrected, &constants),
            parameters.load(),
            substeps.max(1) as u32,
            state,
        );
        plant.set_state(state, time_s);
        Ok(plant)
    }
}

/// The FMI 3.0 `modelDescription.xml` (the joint vectors as arrays).
pub fn model_description_fmi3() -> String {
    exo_plant_common::description::<PaperArm, N_JOINTS>().xml3()
}

/// `modelDescription.xml`.
pub fn model_description() -> String {
    exo_plant_common::description::<PaperArm, N_JOINTS>().xml()
}

/// The GUID the binary accepts.
pub fn guid() -> String {
    exo_plant_common::description::<PaperArm, N_JOINTS>().guid()
}

/// `documentation/index.html`.
pub fn documentation() -> String {
    exo_plant_common::documentation::<PaperArm>(
        "the paper's closed-form arm",
        "<p>An FMI 2.0 Co-Simulation FMU of the 5-DOF upper-limb exoskeleton arm of Zhang, Yang, \
         Wang and Sun (Control Theory &amp; Applications 37(1), 2020): the closed-form M(q), C(q, qd), \
         G(q) of the appendix with the corrections of shared/design/model.md, constants chosen by \
         <code>constant_set</code>, integrated with classical RK4 (<code>rk4_substeps</code> steps \
         per communication step).</p>",
    )
}

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::PaperPlantFmu);
}

/// The 75 `fmi3*` functions, from the same model (the names do not clash with `fmi2*`).
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(crate::PaperPlantFmu);
}
