//! The 5-DOF arm as a Rapier multibody ([`exo_rapier::RapierArm`]), an FMI 2.0 Co-Simulation
//! plant FMU.
//!
//! The arm is read at instantiation from the FMU's `resources/`: [`ARM_FILE`] and the URDF it
//! names ([`URDF_FILE`]), copies of `models/arms/`. A missing or invalid file is an instantiation
//! error naming it. `num_solver_iterations` (1 to 1000) is Rapier's number of semi-implicit Euler
//! substeps per communication step. Everything else (variables, doStep, FMU states) is
//! [`exo_plant_common`].
//!
//! # The load and the FMU state
//! [`RapierPlant`] evaluates τ_d(t) + τ_h(q, q̇, x_d(t)) once at the start of the step, on its own
//! clock, exactly as [`exo_rapier::RapierArm::try_step`] does, and passes τ − load to an arm built
//! without a load: the arm's own clock then never matters, so an arm rebuilt at a saved (q, q̇)
//! (Rapier's world cannot be cloned) continues the run, and the result is bit for bit the arm built
//! with the load. An FMU state holds (q, q̇, clock); the arm is rebuilt at the first step after it
//! is restored.
//!
//! Build the `.fmu` with `bash fmu/exo_plant_rapier/build.sh` (writes
//! `target/fmu/exo_plant_rapier.fmu`).

use std::sync::Arc;

use exo_model::{ArmState, JointVector, N_JOINTS};
use exo_plant_common::variables::{groups, Slot, N_COMMON};
use exo_plant_common::{Parameters, PlantFmu, PlantKind};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::ArmDescription;
use exo_sim::{Plant, PlantLoad, SimError};
use fmi_export::description::{Group, Table, Type};
use fmi_export::{start_fn, FmuError, InstantiationContext};

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_plant_rapier";

/// The arm file in `resources/` (from `models/arms/`).
pub const ARM_FILE: &str = "puma560-5dof-paper.toml";

/// The URDF the arm file names, in `resources/`.
pub const URDF_FILE: &str = "puma560-5dof.urdf";

const GROUPS: [Group<Slot>; N_COMMON + 1] = groups([Group::parameter(
    "num_solver_iterations",
    Type::Integer,
    None,
    start_fn!(4.0),
    Slot::Engine(0),
    "Rapier's semi-implicit Euler substeps per communication step (1 to 1000)",
)]);

fmi_export::variable_table! {
    /// The variables in value-reference order.
    pub static TABLE: Slot = GROUPS, joints = N_JOINTS;
}

/// The Rapier plant.
#[derive(Debug)]
pub enum RapierKind {}

/// The FMU's model: [`PlantFmu`] on the Rapier arm.
pub type RapierPlantFmu = PlantFmu<RapierKind>;

/// [`RapierArm`] with the load applied outside it, rebuildable at any (q, q̇, t).
#[derive(Debug)]
pub struct RapierPlant {
    description: Arc<ArmDescription>,
    /// The analytic model of the same arm, for the continuous-time acceleration (`qdd`).
    model: exo_rigid::RigidBodyModel<N_JOINTS>,
    settings: RapierSettings,
    load: PlantLoad,
    state: ArmState,
    time_s: f64,
    /// Built at the first step (again after a clone: Rapier's world is not `Clone`).
    arm: Option<RapierArm>,
}

impl Clone for RapierPlant {
    fn clone(&self) -> Self {
        Self {
            description: Arc::clone(&self.description),
            model: self.model,
            settings: self.settings,
            load: self.load,
            state: self.state,
            time_s: self.time_s,
            arm: None,
        }
    }
}

impl RapierPlant {
    fn arm(&mut self) -> Result<&mut RapierArm, SimError> {
        let arm = match self.arm.take() {
            Some(arm) => arm,
            None => RapierArm::new(
                &self.description,
                self.settings,
                PlantLoad::none(),
                self.state,
            )
            .map_err(SimError::from)?,
        };
        Ok(self.arm.insert(arm))
    }
}

impl Plant for RapierPlant {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmState {
        self.state
    }

    /// τ − (τ_d + τ_h)(t_k, q_k, q̇_k), held over the step, as [`RapierArm::try_step`] forms it.
    fn step(&mut self, tau: &JointVector, dt_s: f64) -> Result<(), SimError> {
        let load = self.load.torque(self.time_s, &self.state.q, &self.state.qd);
        let arm = self.arm()?;
        arm.step(&(tau - load), dt_s)?;
        self.state = arm.state();
        self.time_s += dt_s;
        Ok(())
    }

    /// The closed-form q̈ of the same arm under τ − load (see [`RapierArm`]'s `acceleration`).
    fn acceleration(&mut self, tau: &JointVector) -> Result<JointVector, SimError> {
        let load = self.load.torque(self.time_s, &self.state.q, &self.state.qd);
        exo_model::forward_dynamics(&self.model, &self.state.q, &self.state.qd, &(tau - load))
            .map_err(|reason| SimError::Plant {
                time_s: self.time_s,
                reason,
            })
    }
}

impl PlantKind for RapierKind {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const DESCRIPTION: &'static str = "The 5-DOF upper-limb exoskeleton arm (PUMA 560-class URDF + arm file) as a Rapier reduced-coordinate multibody, under the paper's disturbance and human interaction torque";
    type Resources = Arc<ArmDescription>;
    type Engine = RapierPlant;

    fn table() -> &'static Table<Slot> {
        &TABLE
    }

    fn load_resources(context: &InstantiationContext) -> Result<Self::Resources, FmuError> {
        let folder = context.resource_folder.as_ref().ok_or_else(|| {
            FmuError::error(format!(
                "no resources folder (fmuResourceLocation is missing or not a local file: URI); \
                 the FMU needs resources/{ARM_FILE} and resources/{URDF_FILE}"
            ))
        })?;
        let description = ArmDescription::load(&folder.join(ARM_FILE))
            .map_err(|e| FmuError::error(format!("reading the arm from resources/: {e}")))?;
        Ok(Arc::new(description))
    }

    fn check_engine_parameter(_: u8, value: i32) -> Result<(), String> {
        exo_plant_common::check_substeps(value)
    }

    fn build(
        description: &Self::Resources,
        parameters: &Parameters<N_JOINTS>,
        state: ArmState,
        time_s: f64,
    ) -> Result<Self::Engine, FmuError> {
        let settings = RapierSettings {
            num_solver_iterations: usize::try_from(parameters.engine[0].max(1)).unwrap_or(1),
        };
        let mut plant = RapierPlant {
            description: Arc::clone(description),
            model: exo_rigid::RigidBodyModel::new(description)
                .map_err(|e| FmuError::error(e.to_string()))?,
            settings,
            load: parameters.load(),
            state,
            time_s,
            arm: None,
        };
        // Build now, so that a bad description or state fails here and not at the first step.
        plant.arm().map_err(|e| FmuError::error(e.to_string()))?;
        Ok(plant)
    }
}

/// The FMI 3.0 `modelDescription.xml` (the joint vectors as arrays).
pub fn model_description_fmi3() -> String {
    exo_plant_common::description::<RapierKind, N_JOINTS>().xml3()
}

/// `modelDescription.xml`.
pub fn model_description() -> String {
    exo_plant_common::description::<RapierKind, N_JOINTS>().xml()
}

/// The GUID the binary accepts.
pub fn guid() -> String {
    exo_plant_common::description::<RapierKind, N_JOINTS>().guid()
}

/// `documentation/index.html`.
pub fn documentation() -> String {
    exo_plant_common::documentation::<RapierKind>(
        "the arm as a Rapier multibody",
        "<p>An FMI 2.0 Co-Simulation FMU of the 5-DOF upper-limb exoskeleton arm as a Rapier \
         (rapier3d-f64) reduced-coordinate multibody, built at instantiation from \
         <code>resources/puma560-5dof-paper.toml</code> and the URDF it names. Rapier integrates \
         with semi-implicit Euler, <code>num_solver_iterations</code> substeps per communication \
         step (first order in the substep); the load is evaluated once per step.</p>",
    )
}

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::RapierPlantFmu);
}

/// The 75 `fmi3*` functions, from the same model (the names do not clash with `fmi2*`).
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(crate::RapierPlantFmu);
}
