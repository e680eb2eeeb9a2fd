//! The plant FMU of any serial arm of 1 to 7 joints, given as a URDF and an arm file
//! (`exo_rigid`), read from the FMU's `resources/` at `fmi2Instantiate`: FMI 2.0 Co-Simulation.
//!
//! The plant is `exo_sim::AnalyticPlant<RigidBodyModel<N>, N>` (CRBA/RNEA forward dynamics,
//! classical RK4, `rk4_substeps` per communication step) under the load τ_d(t) + τ_h of
//! `exo_sim` (each load parameter one per joint, [`exo_plant_common::variables::ARM_COMMON`]):
//! what `exofmu run --plant rigid` steps natively. Variables, doStep and FMU states are
//! [`exo_plant_common::arm::ArmPlant`]`<N>`, the paper plant FMUs' code for N joints; the kind,
//! tables, manifest and packing are [`exo_plant_common::arm`], which the CLI links (this crate's
//! `fmi2*` symbols would clash there with the arm controller FMU's).
//!
//! One binary serves every arm: the packaging command (`exofmu fmu arm-plant`,
//! [`exo_plant_common::arm::package`])
//! writes the modelDescription for the arm's N (`q[1]`..`q[N]`) with the start values of a
//! scenario (or the table's), and puts the arm file, its URDF and [`MANIFEST_FILE`] (N, the arm
//! file's name and every parameter's start value) into `resources/`. At instantiation the binary
//! reads them ([`resources`]), builds `RigidBodyModel<N>`, recomputes the GUID of the description
//! they give and holds the instance for that N behind [`exo_plant_common::DynModel`]. A bad file,
//! an arm of another N, or a modelDescription that is not the one the resources give is an error
//! through the FMI logger naming the file, link or joint and the rule; `fmi2Instantiate` returns
//! NULL.
//!
//! Build the binary and the two example arms' FMUs with `bash fmu/exo_arm_plant/build.sh`
//! (`target/fmu/exo_arm_plant-{planar-2link,panda}.fmu`).

pub mod resources;

use exo_plant_common::arm::ArmPlant;
use exo_plant_common::DynModel;
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

pub use exo_plant_common::arm::{MANIFEST_FILE, MODEL_IDENTIFIER};

/// The FMU's instance: the plant for the arm's joint count, chosen at instantiation.
#[derive(Debug)]
pub struct ArmPlantFmu {
    joints: usize,
    plant: Box<dyn DynModel>,
}

impl ArmPlantFmu {
    /// The instance of an N-joint plant.
    pub fn new<const N: usize>(plant: ArmPlant<N>) -> Self {
        Self {
            joints: N,
            plant: Box::new(plant),
        }
    }

    /// The joint count.
    pub fn joints(&self) -> usize {
        self.joints
    }
}

impl Clone for ArmPlantFmu {
    fn clone(&self) -> Self {
        Self {
            joints: self.joints,
            plant: self.plant.clone_box(),
        }
    }
}

impl CoSimulationModel for ArmPlantFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID_FROM_RESOURCES: bool = true;

    /// The binary's token in its FMU states (the description's GUID depends on the resources,
    /// which the instance checks at instantiation; a state restores only into an instance of the
    /// same joint count, [`Self::deserialize`]).
    fn guid() -> String {
        format!("{MODEL_IDENTIFIER} {}", env!("CARGO_PKG_VERSION"))
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        resources::instantiate(context).map_err(|e| FmuError::error(e.to_string()))
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), FmuError> {
        self.plant
            .setup_experiment(start_time_s, stop_time_s, tolerance)
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        self.plant.exit_initialization_mode()
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        self.plant.get_real(vr)
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        self.plant.set_real(state, vr, value)
    }

    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        self.plant.get_real_run(first_vr, out)
    }

    fn set_real_run(
        &mut self,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), FmuError> {
        self.plant.set_real_run(state, first_vr, values)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        self.plant.get_integer(vr)
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        self.plant.set_integer(state, vr, value)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        self.plant.get_boolean(vr)
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        self.plant.set_boolean(state, vr, value)
    }

    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        self.plant.do_step(current_time_s, step_s)
    }

    fn time_s(&self) -> f64 {
        self.plant.time_s()
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        self.plant.reset()
    }

    fn serialize(&self, w: &mut StateWriter) {
        w.u64(self.joints as u64);
        self.plant.serialize(w);
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let joints = r.u64()?;
        if joints != self.joints as u64 {
            return Err(format!(
                "serialized state of a {joints}-joint arm plant, this instance's arm has {} joints",
                self.joints
            ));
        }
        self.plant.deserialize(r)
    }
}

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::ArmPlantFmu);
}
