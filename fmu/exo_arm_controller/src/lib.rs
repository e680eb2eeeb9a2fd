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
//! ([`resources`]), builds `RigidBodyModel<N>` and picks the variant of [`ArmControllerFmu`] for
//! N; get/set, doStep and FMU states are `exo_controller_core::Controller<ArmNominal<N>, N>`, the paper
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

use exo_controller_core::variables::{arm_table_for, Slot};
use exo_controller_core::{Controller, Nominal, Parameters};
use exo_model::MAX_JOINTS;
use exo_rigid::RigidBodyModel;
use fmi_export::description::{Array, Table};
use fmi_export::{
    CoSimulationModel, Fmi3Model, FmuError, InstantiationContext, ModelState, StateReader,
    StateWriter,
};

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_arm_controller";

/// The manifest the packaging command writes into `resources/` ([`resources::Manifest`]).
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

/// The FMU's instance: the controller for the arm's joint count, chosen at instantiation.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one instance per FMU; the largest variant is the one used
pub enum ArmControllerFmu {
    /// 1 joint.
    J1(ArmController<1>),
    /// 2 joints.
    J2(ArmController<2>),
    /// 3 joints.
    J3(ArmController<3>),
    /// 4 joints.
    J4(ArmController<4>),
    /// 5 joints.
    J5(ArmController<5>),
    /// 6 joints.
    J6(ArmController<6>),
    /// 7 joints.
    J7(ArmController<7>),
}

const _: () = assert!(
    MAX_JOINTS == 7,
    "ArmControllerFmu has one variant per joint count"
);

/// `$body` with `$c` bound to the controller of whichever variant `$self` is.
macro_rules! each {
    ($self:expr, $c:ident => $body:expr) => {
        match $self {
            ArmControllerFmu::J1($c) => $body,
            ArmControllerFmu::J2($c) => $body,
            ArmControllerFmu::J3($c) => $body,
            ArmControllerFmu::J4($c) => $body,
            ArmControllerFmu::J5($c) => $body,
            ArmControllerFmu::J6($c) => $body,
            ArmControllerFmu::J7($c) => $body,
        }
    };
}

/// The variable table of an N-joint controller (the N of a variant in [`each!`]).
fn table_of<const N: usize>(_: &ArmController<N>) -> &'static Table<Slot> {
    arm_table_for::<N>()
}

impl ArmControllerFmu {
    /// The joint count.
    pub fn joints(&self) -> usize {
        each!(self, c => c.joints())
    }

    /// The variable table of the instance's joint count.
    pub fn table(&self) -> &'static Table<Slot> {
        each!(self, c => table_of(c))
    }
}

impl CoSimulationModel for ArmControllerFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID_FROM_RESOURCES: bool = true;

    /// The binary's token in its FMU states (the GUID of a description depends on the arm, which
    /// the instance checks at instantiation; a state restores only into an instance of the same
    /// joint count, [`Self::deserialize`]).
    fn guid() -> String {
        format!("{MODEL_IDENTIFIER} {}", env!("CARGO_PKG_VERSION"))
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        resources::instantiate(context).map_err(|e| FmuError::error(e.to_string()))
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop: Option<f64>,
        tol: Option<f64>,
    ) -> Result<(), FmuError> {
        each!(self, c => c.setup_experiment(start_time_s, stop, tol))
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        each!(self, c => c.exit_initialization_mode())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        each!(self, c => c.get_real(vr))
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        each!(self, c => c.set_real(state, vr, value))
    }

    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        each!(self, c => c.get_real_run(first_vr, out))
    }

    fn set_real_run(&mut self, state: ModelState, vr: u32, values: &[f64]) -> Result<(), FmuError> {
        each!(self, c => c.set_real_run(state, vr, values))
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        each!(self, c => c.get_integer(vr))
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        each!(self, c => c.set_integer(state, vr, value))
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        each!(self, c => c.get_boolean(vr))
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        each!(self, c => c.set_boolean(state, vr, value))
    }

    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        each!(self, c => c.do_step(current_time_s, step_s))
    }

    fn time_s(&self) -> f64 {
        each!(self, c => c.time_s())
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        each!(self, c => c.reset())
    }

    fn serialize(&self, w: &mut StateWriter) {
        w.u64(self.joints() as u64);
        each!(self, c => c.serialize(w));
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let joints = r.u64()?;
        if joints != self.joints() as u64 {
            return Err(format!(
                "serialized state of a {joints}-joint arm, this instance's arm has {} joints",
                self.joints()
            ));
        }
        each!(self, c => c.deserialize(r))
    }
}

impl Fmi3Model for ArmControllerFmu {
    /// The binary's token, as [`CoSimulationModel::guid`]: the export layer does not check it
    /// (`GUID_FROM_RESOURCES`); the instance checks the host's token against the FMI 3.0
    /// description its resources give ([`resources::instantiate`]).
    fn instantiation_token() -> String {
        Self::guid()
    }

    fn array(&self, vr: u32) -> Option<Array> {
        self.table().array(vr)
    }
}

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
