//! The raw C ABI of a built FMU: its 44 `fmi2*` symbols as plain function pointers, the C
//! logger, and helpers to call the few functions every driver needs.

#![allow(unsafe_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::ptr::null_mut;

use fmi_ffi::fmi2::*;
use fmi_import::{DataType, Fmu, ScalarVariable};

use crate::StressError;

fmi_import::function_table! {
    /// The 44 `fmi2*` functions of one binary.
    #[derive(Clone, Copy)]
    #[allow(missing_docs)]
    pub struct Functions {
        get_types_platform: fmi2GetTypesPlatformTYPE = "fmi2GetTypesPlatform",
        get_version: fmi2GetVersionTYPE = "fmi2GetVersion",
        set_debug_logging: fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging",
        instantiate: fmi2InstantiateTYPE = "fmi2Instantiate",
        free_instance: fmi2FreeInstanceTYPE = "fmi2FreeInstance",
        setup_experiment: fmi2SetupExperimentTYPE = "fmi2SetupExperiment",
        enter_initialization_mode: fmi2EnterInitializationModeTYPE = "fmi2EnterInitializationMode",
        exit_initialization_mode: fmi2ExitInitializationModeTYPE = "fmi2ExitInitializationMode",
        terminate: fmi2TerminateTYPE = "fmi2Terminate",
        reset: fmi2ResetTYPE = "fmi2Reset",
        get_real: fmi2GetRealTYPE = "fmi2GetReal",
        get_integer: fmi2GetIntegerTYPE = "fmi2GetInteger",
        get_boolean: fmi2GetBooleanTYPE = "fmi2GetBoolean",
        get_string: fmi2GetStringTYPE = "fmi2GetString",
        set_real: fmi2SetRealTYPE = "fmi2SetReal",
        set_integer: fmi2SetIntegerTYPE = "fmi2SetInteger",
        set_boolean: fmi2SetBooleanTYPE = "fmi2SetBoolean",
        set_string: fmi2SetStringTYPE = "fmi2SetString",
        get_fmu_state: fmi2GetFMUstateTYPE = "fmi2GetFMUstate",
        set_fmu_state: fmi2SetFMUstateTYPE = "fmi2SetFMUstate",
        free_fmu_state: fmi2FreeFMUstateTYPE = "fmi2FreeFMUstate",
        serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE = "fmi2SerializedFMUstateSize",
        serialize_fmu_state: fmi2SerializeFMUstateTYPE = "fmi2SerializeFMUstate",
        deserialize_fmu_state: fmi2DeSerializeFMUstateTYPE = "fmi2DeSerializeFMUstate",
        get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = "fmi2GetDirectionalDerivative",
        enter_event_mode: fmi2EnterEventModeTYPE = "fmi2EnterEventMode",
        new_discrete_states: fmi2NewDiscreteStatesTYPE = "fmi2NewDiscreteStates",
        enter_continuous_time_mode: fmi2EnterContinuousTimeModeTYPE = "fmi2EnterContinuousTimeMode",
        completed_integrator_step: fmi2CompletedIntegratorStepTYPE = "fmi2CompletedIntegratorStep",
        set_time: fmi2SetTimeTYPE = "fmi2SetTime",
        set_continuous_states: fmi2SetContinuousStatesTYPE = "fmi2SetContinuousStates",
        get_derivatives: fmi2GetDerivativesTYPE = "fmi2GetDerivatives",
        get_event_indicators: fmi2GetEventIndicatorsTYPE = "fmi2GetEventIndicators",
        get_continuous_states: fmi2GetContinuousStatesTYPE = "fmi2GetContinuousStates",
        get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStatesTYPE = "fmi2GetNominalsOfContinuousStates",
        set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = "fmi2SetRealInputDerivatives",
        get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE = "fmi2GetRealOutputDerivatives",
        do_step: fmi2DoStepTYPE = "fmi2DoStep",
        cancel_step: fmi2CancelStepTYPE = "fmi2CancelStep",
        get_status: fmi2GetStatusTYPE = "fmi2GetStatus",
        get_real_status: fmi2GetRealStatusTYPE = "fmi2GetRealStatus",
        get_integer_status: fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus",
        get_boolean_status: fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus",
        get_string_status: fmi2GetStringStatusTYPE = "fmi2GetStringStatus",
    }
}

/// Opens `binary` a second time (the importer loaded it already: its initializers have run and
/// it passed the importer's checks) and binds a function table with `resolve`; a missing symbol
/// is named (the first, in binding order).
pub(crate) fn open_again<F>(
    binary: &Path,
    resolve: impl FnOnce(&libloading::Library) -> Result<F, Vec<&'static str>>,
) -> Result<(libloading::Library, F), StressError> {
    // SAFETY: the importer loaded this very library already (its initializers have run) and
    // checked it.
    let library =
        unsafe { libloading::Library::new(binary) }.map_err(|source| StressError::Load {
            path: binary.to_owned(),
            source,
        })?;
    let f = resolve(&library).map_err(|missing| StressError::MissingSymbol {
        path: binary.to_owned(),
        symbol: missing.first().copied().unwrap_or_default(),
    })?;
    Ok((library, f))
}

extern "C" {
    /// Defined in `logger.c`: formats the message and counts it in the [`LogCounters`] that
    /// `componentEnvironment` points to.
    fn fmi_stress_logger(
        component_environment: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// What the C logger saw for one instance (`fmi_stress_log` in `logger.c`).
#[repr(C)]
pub struct LogCounters {
    /// Messages logged.
    pub messages: u64,
    /// Messages at `fmi2Error` or `fmi2Fatal`.
    pub at_error_or_worse: u64,
    /// Messages with a NULL instance name, category or text (a defect of the FMU).
    pub null_fields: u64,
    last: [c_char; 512],
}

impl LogCounters {
    /// Zero counts, boxed so that its address is stable for `componentEnvironment`.
    pub fn new() -> Box<Self> {
        Box::new(Self {
            messages: 0,
            at_error_or_worse: 0,
            null_fields: 0,
            last: [0; 512],
        })
    }

    /// The last message (truncated to 511 bytes).
    pub fn last(&self) -> String {
        // SAFETY: `last` is NUL-terminated: zeroed at creation and the C side always terminates.
        unsafe { CStr::from_ptr(self.last.as_ptr()) }
            .to_string_lossy()
            .into_owned()
    }

    /// The callbacks with this log as `componentEnvironment`.
    pub fn callbacks(&mut self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: Some(fmi_stress_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (self as *mut Self).cast::<c_void>(),
        }
    }
}

/// One variable as the drivers need it.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableInfo {
    /// The name.
    pub name: String,
    /// The value reference.
    pub vr: u32,
    /// Real, Integer, Boolean (the FMUs have no String or Enumeration variables).
    pub data_type: DataType,
    /// `causality="input"`.
    pub is_input: bool,
}

impl VariableInfo {
    fn new(v: &ScalarVariable) -> Self {
        Self {
            name: v.name.clone(),
            vr: v.value_reference,
            data_type: v.data_type(),
            is_input: v.causality == fmi_import::Causality::Input,
        }
    }
}

/// A built FMU, unpacked and loaded, with its raw functions.
pub struct FmuUnderTest {
    /// The raw functions (valid while `self` lives).
    pub f: Functions,
    /// `guid` of the model description.
    pub guid: CString,
    /// `file:` URI of the unpacked `resources/` folder.
    pub resource_uri: CString,
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// Every variable, in model-description order.
    pub variables: Vec<VariableInfo>,
    /// The `<LogCategories>` names.
    pub log_categories: Vec<String>,
    // Field order is drop order: the second handle, then the importer's (which deletes the
    // unpacked folder last).
    _library: libloading::Library,
    _fmu: Fmu,
}

impl FmuUnderTest {
    /// Unpacks and checks `path` with `fmi_import`, then opens its binary a second time for raw
    /// calls.
    pub fn open(path: &Path) -> Result<Self, StressError> {
        let fmu = Fmu::from_file(path).map_err(|source| StressError::Import {
            path: path.to_owned(),
            source,
        })?;
        let binary = fmu.binary_path().to_owned();
        let (library, f) = open_again(&binary, Functions::resolve)?;
        let md = fmu.description();
        let nul = |what| move |_| StressError::Nul { what };
        Ok(Self {
            f,
            guid: CString::new(md.guid.clone()).map_err(nul("guid"))?,
            resource_uri: CString::new(fmu.resource_uri()).map_err(nul("resource URI"))?,
            model_identifier: md.co_simulation.model_identifier.clone(),
            variables: md.model_variables.iter().map(VariableInfo::new).collect(),
            log_categories: md.log_categories.iter().map(|c| c.name.clone()).collect(),
            _library: library,
            _fmu: fmu,
        })
    }

    /// The value reference of `name`.
    pub fn vr(&self, name: &str) -> Result<u32, StressError> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.vr)
            .ok_or_else(|| StressError::UnknownVariable {
                model: self.model_identifier.clone(),
                name: name.to_owned(),
            })
    }

    /// `fmi2Instantiate` with valid arguments and `log` as the logger's environment; NULL on
    /// failure.
    pub fn instantiate(&self, name: &CStr, log: &mut LogCounters) -> fmi2Component {
        let callbacks = log.callbacks();
        // SAFETY: valid NUL-terminated strings and a callback struct that outlive the call; `log`
        // outlives the instance by the callers' contract (they free the instance first).
        unsafe {
            (self.f.instantiate)(
                name.as_ptr(),
                fmi2Type::CoSimulation,
                self.guid.as_ptr(),
                self.resource_uri.as_ptr(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        }
    }
}

/// Turns a status into `Ok` for OK/Warning, else [`StressError::CallFailed`] with the log's last
/// message.
pub fn check(
    function: &'static str,
    status: fmi2Status,
    log: &LogCounters,
) -> Result<(), StressError> {
    if status == fmi2Status::OK || status == fmi2Status::Warning {
        Ok(())
    } else {
        Err(StressError::CallFailed {
            function,
            status: status.0,
            context: format!("FMU log: {}", log.last()),
        })
    }
}

/// A NULL component, for the calls that must refuse it.
pub const NULL_COMPONENT: fmi2Component = null_mut();

#[cfg(test)]
mod names_tests {
    /// Every symbol the stress tests bind is an FMI 2.0 name of fmi_ffi's one table.
    #[test]
    fn bound_names_are_in_the_fmi2_table() {
        for name in &super::Functions::NAMES {
            assert!(
                fmi_ffi::fmi2::FUNCTION_NAMES
                    .iter()
                    .any(|f| f.name == *name),
                "{name} is not in fmi_ffi::fmi2::FUNCTION_NAMES"
            );
        }
    }
}
