//! What an FMU implements: its physics and its variable access, nothing of the C ABI.

use std::path::PathBuf;

use crate::error::FmuError;
use crate::serial::{StateReader, StateWriter};
use crate::state::ModelState;

/// The value reference `first_vr + k` of a run; an error past `u32::MAX` (a run the export layer
/// built never gets there: its references are the host's).
#[inline]
pub fn run_vr(first_vr: u32, k: usize) -> Result<u32, FmuError> {
    u32::try_from(k)
        .ok()
        .and_then(|k| first_vr.checked_add(k))
        .ok_or_else(|| past_last_vr(first_vr, k))
}

#[cold]
#[inline(never)]
fn past_last_vr(first_vr: u32, k: usize) -> FmuError {
    FmuError::error(format!(
        "value reference {first_vr} + {k} is past the largest value reference"
    ))
}

/// The FMI version a host instantiates through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// `fmi2Instantiate`: [`InstantiationContext::guid`] is the FMI 2.0 `guid`.
    Fmi2,
    /// `fmi3InstantiateCoSimulation`: [`InstantiationContext::guid`] is the FMI 3.0
    /// `instantiationToken`.
    Fmi3,
}

/// What `fmi2Instantiate` (or `fmi3InstantiateCoSimulation`) passes, already copied and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct InstantiationContext {
    /// The host's name for the instance.
    pub instance_name: String,
    /// The resources folder, when the URI named a local folder.
    pub resource_folder: Option<PathBuf>,
    /// The host's `fmuGUID` (`instantiationToken` in FMI 3.0): checked by the export layer
    /// against [`CoSimulationModel::guid`] ([`Fmi3Model::instantiation_token`]), or by the model
    /// itself when [`CoSimulationModel::GUID_FROM_RESOURCES`].
    pub guid: Option<String>,
    /// Which version's function instantiates, so that a model checking the token itself knows
    /// which description's token to expect.
    pub fmi_version: FmiVersion,
}

/// A Co-Simulation model. The export layer (`export_fmi2!`) turns it into the 44 `fmi2*` functions:
/// it checks pointers and the call sequence, catches panics, logs errors and escalates statuses, so
/// the model only implements its behaviour.
pub trait CoSimulationModel: Sized + Clone + 'static {
    /// The `modelIdentifier` (and the shared library's name).
    const MODEL_IDENTIFIER: &'static str;

    /// The instantiation token (`guid`) this binary accepts (and writes into its FMU states).
    fn guid() -> String;

    /// Whether the GUID (and the FMI 3.0 instantiation token) the binary accepts depends on the
    /// FMU's `resources/` (an FMU whose modelDescription is written for the files it is packed
    /// with): the export layer then leaves the check to [`Self::instantiate`]
    /// (`InstantiationContext::guid`, `InstantiationContext::fmi_version`).
    const GUID_FROM_RESOURCES: bool = false;

    /// A new instance with its start values.
    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError>;

    /// `fmi2SetupExperiment`.
    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), FmuError>;

    /// `fmi2ExitInitializationMode`: validate the parameters and get ready to step.
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError>;

    /// The value of a Real variable (outputs are computed from the current inputs).
    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError>;

    /// Sets a Real variable; `state` tells which variables may change now.
    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError>;

    /// The Real variables `first_vr`, `first_vr + 1`, .. into `out`: a run of consecutive value
    /// references, as hosts pass a joint vector (the export layer splits every Get into runs).
    /// On an error the values before the failing one are written, as element by element.
    /// The default reads element by element; a model overrides it to look its table up once per
    /// run.
    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = self.get_real(run_vr(first_vr, k)?)?;
        }
        Ok(())
    }

    /// Sets the Real variables `vr`, `vr + 1`, .. to `values` (see [`Self::get_real_run`]); on
    /// an error the values before the refused one are set, as element by element.
    fn set_real_run(&mut self, state: ModelState, vr: u32, values: &[f64]) -> Result<(), FmuError> {
        for (k, value) in values.iter().enumerate() {
            self.set_real(state, run_vr(vr, k)?, *value)?;
        }
        Ok(())
    }

    /// The value of an Integer variable.
    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError>;

    /// Sets an Integer variable.
    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError>;

    /// The value of a Boolean variable.
    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError>;

    /// Sets a Boolean variable.
    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError>;

    /// `fmi2DoStep` from `current_time_s` over `step_s` (> 0, checked by the caller).
    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError>;

    /// The model time (s), for `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    fn time_s(&self) -> f64;

    /// `fmi2Reset`: back to the start values.
    fn reset(&mut self) -> Result<(), FmuError>;

    /// Writes every internal state (parameters, inputs, observer states, time, counters).
    fn serialize(&self, out: &mut StateWriter);

    /// Reads what [`Self::serialize`] wrote, into this instance.
    fn deserialize(&mut self, input: &mut StateReader<'_>) -> Result<(), String>;
}

/// What FMI 3.0 adds to [`CoSimulationModel`]: the FMI 3.0 description's own instantiation token,
/// and the variables as FMI 3.0 sees them (one value reference per group, the joint vectors as
/// arrays). Values still go through the [`CoSimulationModel`] getters and setters element by
/// element, so both versions run the same code on the same numbers.
pub trait Fmi3Model: CoSimulationModel {
    /// The `instantiationToken` of the FMI 3.0 modelDescription, which the export layer checks
    /// at `fmi3InstantiateCoSimulation`; not consulted when
    /// [`CoSimulationModel::GUID_FROM_RESOURCES`] (the model checks the host's token itself).
    fn instantiation_token() -> String;

    /// The FMI 3.0 variable with value reference `vr` (`time`, value reference 0, is handled by
    /// the export layer). A method of the instance: an FMU whose variables are sized at
    /// instantiation (from its `resources/`) knows its layout only then.
    fn array(&self, vr: u32) -> Option<crate::description::Array>;
}
