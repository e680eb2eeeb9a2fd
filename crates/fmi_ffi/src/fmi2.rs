//! The C types of FMI 2.0 (`fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`), written by hand.
//!
//! No logic lives here: the export layer (`fmi_export`) and the importer build on these types, so
//! both sides of the ABI share one definition. Names follow the standard's C names.
//!
//! Status-like enumerations are `#[repr(transparent)]` wrappers of `c_int` with associated
//! constants, not Rust enums: a value that comes from the other side of the ABI may be out of range,
//! and an out-of-range Rust enum would be undefined behaviour.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

use crate::{FunctionName, Interface};

/// Opaque instance pointer handed to the importer.
pub type fmi2Component = *mut c_void;
/// The importer's pointer passed back in callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// Value reference of a variable.
pub type fmi2ValueReference = c_uint;
/// Real.
pub type fmi2Real = f64;
/// Integer.
pub type fmi2Integer = c_int;
/// Boolean: `fmi2True` or `fmi2False`.
pub type fmi2Boolean = c_int;
/// Character.
pub type fmi2Char = c_char;
/// NUL-terminated string.
pub type fmi2String = *const fmi2Char;
/// Byte of a serialized state.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// The value `fmi2GetTypesPlatform` returns.
pub const fmi2TypesPlatform: &std::ffi::CStr = c"default";
/// The value `fmi2GetVersion` returns.
pub const fmi2Version: &std::ffi::CStr = c"2.0";

/// `fmi2Status`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct fmi2Status(pub c_int);

impl fmi2Status {
    /// All well.
    pub const OK: Self = Self(0);
    /// Something is odd, the computation goes on.
    pub const Warning: Self = Self(1);
    /// The step could not be completed; the master may retry or stop.
    pub const Discard: Self = Self(2);
    /// The instance is unusable until reset or freed.
    pub const Error: Self = Self(3);
    /// Every instance of the model is unusable.
    pub const Fatal: Self = Self(4);
    /// An asynchronous step is running.
    pub const Pending: Self = Self(5);
}

/// `fmi2Type`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi2Type(pub c_int);

impl fmi2Type {
    /// Model Exchange.
    pub const ModelExchange: Self = Self(0);
    /// Co-Simulation.
    pub const CoSimulation: Self = Self(1);
}

/// `fmi2StatusKind`, the question of `fmi2Get*Status`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi2StatusKind(pub c_int);

impl fmi2StatusKind {
    /// Status of an asynchronous `fmi2DoStep`.
    pub const DoStepStatus: Self = Self(0);
    /// Text describing a pending step.
    pub const PendingStatus: Self = Self(1);
    /// The last time a step completed.
    pub const LastSuccessfulTime: Self = Self(2);
    /// Whether the FMU asks to end the simulation.
    pub const Terminated: Self = Self(3);
}

/// `fmi2CallbackLogger`: C-variadic (call it with the format `"%s"` and one string).
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    componentEnvironment: fmi2ComponentEnvironment,
    instanceName: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`.
pub type fmi2StepFinished =
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status);

/// `fmi2CallbackFunctions`; the importer owns it. Function pointers may be NULL, hence `Option`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: Option<fmi2CallbackLogger>,
    /// calloc-like allocator.
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    /// free-like deallocator.
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    /// Completion callback of asynchronous steps.
    pub stepFinished: Option<fmi2StepFinished>,
    /// Passed back as the first argument of `logger` and `stepFinished`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

impl fmi2CallbackFunctions {
    /// No callbacks at all, which is legal: the FMU then logs nothing (the tests' and benches'
    /// host).
    pub const NONE: Self = Self {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
}

// ---------------------------------------------------------------------------------------------
// Function-pointer types of `fmi2FunctionTypes.h` (`fmi2<Name>TYPE`), used by importers that bind
// the functions at run time. All are `unsafe extern "C"`: the callee trusts its pointer arguments.
// ---------------------------------------------------------------------------------------------

/// `fmi2EventInfo` (Model Exchange), written by `fmi2NewDiscreteStates`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The FMU asks to end the simulation.
    pub terminateSimulation: fmi2Boolean,
    /// The nominal values of the continuous states changed.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// The values of the continuous states changed.
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` is valid.
    pub nextEventTimeDefined: fmi2Boolean,
    /// The time of the next time event.
    pub nextEventTime: fmi2Real,
}

/// `fmi2GetTypesPlatformTYPE`.
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> fmi2String;
/// `fmi2GetVersionTYPE`.
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> fmi2String;
/// `fmi2SetDebugLoggingTYPE`.
pub type fmi2SetDebugLoggingTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status;
/// `fmi2InstantiateTYPE`: NULL on failure.
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component;
/// `fmi2FreeInstanceTYPE`.
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(c: fmi2Component);
/// `fmi2SetupExperimentTYPE`.
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status;
/// `fmi2EnterInitializationModeTYPE`.
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2ExitInitializationModeTYPE`.
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2TerminateTYPE`.
pub type fmi2TerminateTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2ResetTYPE`.
pub type fmi2ResetTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2GetRealTYPE`.
pub type fmi2GetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status;
/// `fmi2GetIntegerTYPE`.
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status;
/// `fmi2GetBooleanTYPE`.
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status;
/// `fmi2GetStringTYPE`: the strings stay valid only until the next call on the instance.
pub type fmi2GetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status;
/// `fmi2SetRealTYPE`.
pub type fmi2SetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status;
/// `fmi2SetIntegerTYPE`.
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status;
/// `fmi2SetBooleanTYPE`.
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status;
/// `fmi2SetStringTYPE`.
pub type fmi2SetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status;
/// `fmi2GetFMUstateTYPE`: allocates when `*FMUstate` is NULL, overwrites it otherwise.
pub type fmi2GetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2SetFMUstateTYPE`.
pub type fmi2SetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
/// `fmi2FreeFMUstateTYPE`: sets `*FMUstate` to NULL.
pub type fmi2FreeFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2SerializedFMUstateSizeTYPE`.
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
/// `fmi2SerializeFMUstateTYPE`.
pub type fmi2SerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status;
/// `fmi2DeSerializeFMUstateTYPE`: allocates when `*FMUstate` is NULL.
pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status;
/// `fmi2GetDirectionalDerivativeTYPE`.
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status;

/// `fmi2EnterEventModeTYPE` (Model Exchange).
pub type fmi2EnterEventModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2NewDiscreteStatesTYPE` (Model Exchange).
pub type fmi2NewDiscreteStatesTYPE =
    unsafe extern "C" fn(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status;
/// `fmi2EnterContinuousTimeModeTYPE` (Model Exchange).
pub type fmi2EnterContinuousTimeModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2CompletedIntegratorStepTYPE` (Model Exchange).
pub type fmi2CompletedIntegratorStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status;
/// `fmi2SetTimeTYPE` (Model Exchange).
pub type fmi2SetTimeTYPE = unsafe extern "C" fn(c: fmi2Component, time: fmi2Real) -> fmi2Status;
/// `fmi2SetContinuousStatesTYPE` (Model Exchange).
pub type fmi2SetContinuousStatesTYPE =
    unsafe extern "C" fn(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status;
/// `fmi2GetDerivativesTYPE` (Model Exchange).
pub type fmi2GetDerivativesTYPE =
    unsafe extern "C" fn(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status;
/// `fmi2GetEventIndicatorsTYPE` (Model Exchange).
pub type fmi2GetEventIndicatorsTYPE =
    unsafe extern "C" fn(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status;
/// `fmi2GetContinuousStatesTYPE` (Model Exchange).
pub type fmi2GetContinuousStatesTYPE =
    unsafe extern "C" fn(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status;
/// `fmi2GetNominalsOfContinuousStatesTYPE` (Model Exchange).
pub type fmi2GetNominalsOfContinuousStatesTYPE =
    unsafe extern "C" fn(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status;

/// `fmi2SetRealInputDerivativesTYPE` (Co-Simulation).
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status;
/// `fmi2GetRealOutputDerivativesTYPE` (Co-Simulation).
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status;
/// `fmi2DoStepTYPE` (Co-Simulation).
pub type fmi2DoStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status;
/// `fmi2CancelStepTYPE` (Co-Simulation).
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2GetStatusTYPE` (Co-Simulation).
pub type fmi2GetStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
/// `fmi2GetRealStatusTYPE` (Co-Simulation).
pub type fmi2GetRealStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
/// `fmi2GetIntegerStatusTYPE` (Co-Simulation).
pub type fmi2GetIntegerStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status;
/// `fmi2GetBooleanStatusTYPE` (Co-Simulation).
pub type fmi2GetBooleanStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status;
/// `fmi2GetStringStatusTYPE` (Co-Simulation): the string is owned by the FMU.
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;

/// Every function of `fmi2Functions.h`, in the header's order, with its interface
/// (`fmi2Instantiate` serves both interfaces and is common).
pub const FUNCTION_NAMES: [FunctionName; 44] = [
    FunctionName::new("fmi2GetTypesPlatform", Interface::Common),
    FunctionName::new("fmi2GetVersion", Interface::Common),
    FunctionName::new("fmi2SetDebugLogging", Interface::Common),
    FunctionName::new("fmi2Instantiate", Interface::Common),
    FunctionName::new("fmi2FreeInstance", Interface::Common),
    FunctionName::new("fmi2SetupExperiment", Interface::Common),
    FunctionName::new("fmi2EnterInitializationMode", Interface::Common),
    FunctionName::new("fmi2ExitInitializationMode", Interface::Common),
    FunctionName::new("fmi2Terminate", Interface::Common),
    FunctionName::new("fmi2Reset", Interface::Common),
    FunctionName::new("fmi2GetReal", Interface::Common),
    FunctionName::new("fmi2GetInteger", Interface::Common),
    FunctionName::new("fmi2GetBoolean", Interface::Common),
    FunctionName::new("fmi2GetString", Interface::Common),
    FunctionName::new("fmi2SetReal", Interface::Common),
    FunctionName::new("fmi2SetInteger", Interface::Common),
    FunctionName::new("fmi2SetBoolean", Interface::Common),
    FunctionName::new("fmi2SetString", Interface::Common),
    FunctionName::new("fmi2GetFMUstate", Interface::Common),
    FunctionName::new("fmi2SetFMUstate", Interface::Common),
    FunctionName::new("fmi2FreeFMUstate", Interface::Common),
    FunctionName::new("fmi2SerializedFMUstateSize", Interface::Common),
    FunctionName::new("fmi2SerializeFMUstate", Interface::Common),
    FunctionName::new("fmi2DeSerializeFMUstate", Interface::Common),
    FunctionName::new("fmi2GetDirectionalDerivative", Interface::Common),
    FunctionName::new("fmi2EnterEventMode", Interface::ModelExchange),
    FunctionName::new("fmi2NewDiscreteStates", Interface::ModelExchange),
    FunctionName::new("fmi2EnterContinuousTimeMode", Interface::ModelExchange),
    FunctionName::new("fmi2CompletedIntegratorStep", Interface::ModelExchange),
    FunctionName::new("fmi2SetTime", Interface::ModelExchange),
    FunctionName::new("fmi2SetContinuousStates", Interface::ModelExchange),
    FunctionName::new("fmi2GetDerivatives", Interface::ModelExchange),
    FunctionName::new("fmi2GetEventIndicators", Interface::ModelExchange),
    FunctionName::new("fmi2GetContinuousStates", Interface::ModelExchange),
    FunctionName::new(
        "fmi2GetNominalsOfContinuousStates",
        Interface::ModelExchange,
    ),
    FunctionName::new("fmi2SetRealInputDerivatives", Interface::CoSimulation),
    FunctionName::new("fmi2GetRealOutputDerivatives", Interface::CoSimulation),
    FunctionName::new("fmi2DoStep", Interface::CoSimulation),
    FunctionName::new("fmi2CancelStep", Interface::CoSimulation),
    FunctionName::new("fmi2GetStatus", Interface::CoSimulation),
    FunctionName::new("fmi2GetRealStatus", Interface::CoSimulation),
    FunctionName::new("fmi2GetIntegerStatus", Interface::CoSimulation),
    FunctionName::new("fmi2GetBooleanStatus", Interface::CoSimulation),
    FunctionName::new("fmi2GetStringStatus", Interface::CoSimulation),
];
