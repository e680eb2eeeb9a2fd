//! The C types of FMI 3.0 (`fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`), written by hand.
//!
//! No logic lives here: the export layer (`fmi_export`) and the importer build on these types, so
//! both sides of the ABI share one definition. Names follow the standard's C names.
//!
//! Differences from FMI 2.0 that matter at the ABI:
//! - `fmi3Boolean` and `fmi3Clock` are C `bool` (one byte, 0 or 1), not `int`;
//! - `fmi3ValueReference` is `uint32_t`; sizes are `size_t`;
//! - the logger is not variadic: `(instanceEnvironment, status, category, message)`, and the
//!   instance name is not passed (the FMU keeps it);
//! - Get/Set take `nValues` after the values: an array variable contributes all its elements,
//!   row-major, so `nValues >= nValueReferences`.
//!
//! Status-like enumerations are `#[repr(transparent)]` wrappers of `c_int` with associated
//! constants, not Rust enums: a value that comes from the other side of the ABI may be out of range,
//! and an out-of-range Rust enum would be undefined behaviour.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_void};

use crate::{FunctionName, Interface};

/// Opaque instance pointer handed to the importer.
pub type fmi3Instance = *mut c_void;
/// The importer's pointer passed back in callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// Opaque saved FMU state.
pub type fmi3FMUState = *mut c_void;
/// Value reference of a variable (one per variable, also for arrays).
pub type fmi3ValueReference = u32;
/// Single precision floating point.
pub type fmi3Float32 = f32;
/// Double precision floating point.
pub type fmi3Float64 = f64;
/// 8-bit signed integer.
pub type fmi3Int8 = i8;
/// 8-bit unsigned integer.
pub type fmi3UInt8 = u8;
/// 16-bit signed integer.
pub type fmi3Int16 = i16;
/// 16-bit unsigned integer.
pub type fmi3UInt16 = u16;
/// 32-bit signed integer.
pub type fmi3Int32 = i32;
/// 32-bit unsigned integer.
pub type fmi3UInt32 = u32;
/// 64-bit signed integer.
pub type fmi3Int64 = i64;
/// 64-bit unsigned integer.
pub type fmi3UInt64 = u64;
/// C `bool`: Rust's `bool` has the same size, alignment and valid values (0 and 1).
pub type fmi3Boolean = bool;
/// Character.
pub type fmi3Char = c_char;
/// NUL-terminated UTF-8 string.
pub type fmi3String = *const fmi3Char;
/// Byte of binary data and of a serialized state (`uint8_t`, unlike FMI 2.0's `char`).
pub type fmi3Byte = u8;
/// Binary value; its length travels out of band (`valueSizes`).
pub type fmi3Binary = *const fmi3Byte;
/// Clock value: C `bool`, `fmi3ClockActive` or `fmi3ClockInactive`.
pub type fmi3Clock = bool;

/// `fmi3True`.
pub const fmi3True: fmi3Boolean = true;
/// `fmi3False`.
pub const fmi3False: fmi3Boolean = false;
/// `fmi3ClockActive`.
pub const fmi3ClockActive: fmi3Clock = true;
/// `fmi3ClockInactive`.
pub const fmi3ClockInactive: fmi3Clock = false;

/// The value `fmi3GetVersion` returns (the `fmiVersion` attribute's major and minor part).
pub const fmi3Version: &std::ffi::CStr = c"3.0";

/// `fmi3Status` (no `Pending` in FMI 3.0).
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct fmi3Status(pub c_int);

impl fmi3Status {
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
}

/// `fmi3DependencyKind`, written by `fmi3GetVariableDependencies`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi3DependencyKind(pub c_int);

impl fmi3DependencyKind {
    /// Not a dependency kind of an unknown (independent variable itself).
    pub const Independent: Self = Self(0);
    /// The dependency is a constant factor.
    pub const Constant: Self = Self(1);
    /// The factor is fixed after initialization.
    pub const Fixed: Self = Self(2);
    /// The factor changes only at events where tunable parameters change.
    pub const Tunable: Self = Self(3);
    /// The factor changes only at events.
    pub const Discrete: Self = Self(4);
    /// Any functional dependency.
    pub const Dependent: Self = Self(5);
}

/// `fmi3IntervalQualifier`, written by `fmi3GetInterval*`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi3IntervalQualifier(pub c_int);

impl fmi3IntervalQualifier {
    /// The interval is not known yet.
    pub const IntervalNotYetKnown: Self = Self(0);
    /// The interval did not change since the last call.
    pub const IntervalUnchanged: Self = Self(1);
    /// The interval changed.
    pub const IntervalChanged: Self = Self(2);
}

// ---------------------------------------------------------------------------------------------
// Callbacks the importer hands to `fmi3Instantiate*`. They are passed as separate arguments, not
// in a struct; each may be NULL, hence `Option` at the use sites.
// ---------------------------------------------------------------------------------------------

/// `fmi3LogMessageCallback`: not variadic; `message` is the finished text.
pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
);
/// `fmi3ClockUpdateCallback` (Scheduled Execution).
pub type fmi3ClockUpdateCallback =
    unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment);
/// `fmi3IntermediateUpdateCallback` (Co-Simulation).
pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    intermediateUpdateTime: fmi3Float64,
    intermediateVariableSetRequested: fmi3Boolean,
    intermediateVariableGetAllowed: fmi3Boolean,
    intermediateStepFinished: fmi3Boolean,
    canReturnEarly: fmi3Boolean,
    earlyReturnRequested: *mut fmi3Boolean,
    earlyReturnTime: *mut fmi3Float64,
);
/// `fmi3LockPreemptionCallback` (Scheduled Execution).
pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
/// `fmi3UnlockPreemptionCallback` (Scheduled Execution).
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

// ---------------------------------------------------------------------------------------------
// Function-pointer types of `fmi3FunctionTypes.h` (`fmi3<Name>TYPE`), used by importers that bind
// the functions at run time. All are `unsafe extern "C"`: the callee trusts its pointer arguments.
// ---------------------------------------------------------------------------------------------

/// `fmi3GetVersionTYPE`.
pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
/// `fmi3SetDebugLoggingTYPE`.
pub type fmi3SetDebugLoggingTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status;
/// Declares an `fmi3Instantiate*TYPE`: the arguments every interface's instantiation takes, with
/// the interface's own after `loggingOn` (`$mid`) and after `logMessage` (`$end`).
macro_rules! instantiate_type {
    ($(#[$doc:meta])* $name:ident { $($mid:ident: $mid_ty:ty,)* } { $($end:ident: $end_ty:ty,)* }) => {
        $(#[$doc])*
        pub type $name = unsafe extern "C" fn(
            instanceName: fmi3String,
            instantiationToken: fmi3String,
            resourcePath: fmi3String,
            visible: fmi3Boolean,
            loggingOn: fmi3Boolean,
            $($mid: $mid_ty,)*
            instanceEnvironment: fmi3InstanceEnvironment,
            logMessage: Option<fmi3LogMessageCallback>,
            $($end: $end_ty,)*
        ) -> fmi3Instance;
    };
}

instantiate_type! {
    /// `fmi3InstantiateModelExchangeTYPE`: NULL on failure.
    fmi3InstantiateModelExchangeTYPE {} {}
}
instantiate_type! {
    /// `fmi3InstantiateCoSimulationTYPE`: NULL on failure. `resourcePath` is a native path ending
    /// in a separator, not a URI as in FMI 2.0.
    fmi3InstantiateCoSimulationTYPE {
        eventModeUsed: fmi3Boolean,
        earlyReturnAllowed: fmi3Boolean,
        requiredIntermediateVariables: *const fmi3ValueReference,
        nRequiredIntermediateVariables: usize,
    } {
        intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
    }
}
instantiate_type! {
    /// `fmi3InstantiateScheduledExecutionTYPE`: NULL on failure.
    fmi3InstantiateScheduledExecutionTYPE {} {
        clockUpdate: Option<fmi3ClockUpdateCallback>,
        lockPreemption: Option<fmi3LockPreemptionCallback>,
        unlockPreemption: Option<fmi3UnlockPreemptionCallback>,
    }
}
/// `fmi3FreeInstanceTYPE`.
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(instance: fmi3Instance);
/// `fmi3EnterInitializationModeTYPE`: the experiment (FMI 2.0's `fmi2SetupExperiment`) is here.
pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status;
/// `fmi3ExitInitializationModeTYPE`.
pub type fmi3ExitInitializationModeTYPE =
    unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3EnterEventModeTYPE`.
pub type fmi3EnterEventModeTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3TerminateTYPE`.
pub type fmi3TerminateTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3ResetTYPE`.
pub type fmi3ResetTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;

/// Declares `fmi3Get<T>TYPE` and `fmi3Set<T>TYPE` of each value type `T` that FMI 3.0 gets and
/// sets by reference list and value array (every type but Binary and Clock): the two differ only
/// in the values' pointer (`*mut` to get, `*const` to set).
macro_rules! get_set_types {
    (@one $name:ident, $doc:expr, $values:ty) => {
        #[doc = $doc]
        pub type $name = unsafe extern "C" fn(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> fmi3Status;
    };
    ($($get:ident, $set:ident: $value:ty;)*) => {$(
        get_set_types!(@one $get, concat!("`", stringify!($get), "`: `nValues` counts the scalar elements of all arrays."), *mut $value);
        get_set_types!(@one $set, concat!("`", stringify!($set), "`."), *const $value);
    )*};
}

get_set_types! {
    fmi3GetFloat32TYPE, fmi3SetFloat32TYPE: fmi3Float32;
    fmi3GetFloat64TYPE, fmi3SetFloat64TYPE: fmi3Float64;
    fmi3GetInt8TYPE, fmi3SetInt8TYPE: fmi3Int8;
    fmi3GetUInt8TYPE, fmi3SetUInt8TYPE: fmi3UInt8;
    fmi3GetInt16TYPE, fmi3SetInt16TYPE: fmi3Int16;
    fmi3GetUInt16TYPE, fmi3SetUInt16TYPE: fmi3UInt16;
    fmi3GetInt32TYPE, fmi3SetInt32TYPE: fmi3Int32;
    fmi3GetUInt32TYPE, fmi3SetUInt32TYPE: fmi3UInt32;
    fmi3GetInt64TYPE, fmi3SetInt64TYPE: fmi3Int64;
    fmi3GetUInt64TYPE, fmi3SetUInt64TYPE: fmi3UInt64;
    fmi3GetBooleanTYPE, fmi3SetBooleanTYPE: fmi3Boolean;
    fmi3GetStringTYPE, fmi3SetStringTYPE: fmi3String;
}

/// `fmi3GetBinaryTYPE`: the FMU owns the returned buffers until the next call on the instance.
pub type fmi3GetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status;
/// `fmi3SetBinaryTYPE`.
pub type fmi3SetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status;
/// `fmi3GetClockTYPE`: one value per reference (clocks are never arrays).
pub type fmi3GetClockTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status;
/// `fmi3SetClockTYPE`.
pub type fmi3SetClockTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Clock,
) -> fmi3Status;
/// `fmi3GetNumberOfVariableDependenciesTYPE`.
pub type fmi3GetNumberOfVariableDependenciesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status;
/// `fmi3GetVariableDependenciesTYPE`: the four arrays have `nDependencies` elements each.
pub type fmi3GetVariableDependenciesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status;
/// `fmi3GetFMUStateTYPE`: allocates when `*FMUState` is NULL, overwrites it otherwise.
pub type fmi3GetFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status;
/// `fmi3SetFMUStateTYPE`.
pub type fmi3SetFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status;
/// `fmi3FreeFMUStateTYPE`: sets `*FMUState` to NULL.
pub type fmi3FreeFMUStateTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status;
/// `fmi3SerializedFMUStateSizeTYPE`.
pub type fmi3SerializedFMUStateSizeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status;
/// `fmi3SerializeFMUStateTYPE`.
pub type fmi3SerializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status;
/// `fmi3DeserializeFMUStateTYPE` (lower-case s, unlike FMI 2.0): allocates when `*FMUState` is
/// NULL.
pub type fmi3DeserializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status;
/// `fmi3GetDirectionalDerivativeTYPE`.
pub type fmi3GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status;
/// `fmi3GetAdjointDerivativeTYPE`: the arguments of [`fmi3GetDirectionalDerivativeTYPE`].
pub type fmi3GetAdjointDerivativeTYPE = fmi3GetDirectionalDerivativeTYPE;
/// `fmi3EnterConfigurationModeTYPE`.
pub type fmi3EnterConfigurationModeTYPE =
    unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3ExitConfigurationModeTYPE`.
pub type fmi3ExitConfigurationModeTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3GetIntervalDecimalTYPE`.
pub type fmi3GetIntervalDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status;
/// `fmi3GetIntervalFractionTYPE`.
pub type fmi3GetIntervalFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status;
/// `fmi3GetShiftDecimalTYPE`.
pub type fmi3GetShiftDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    shifts: *mut fmi3Float64,
) -> fmi3Status;
/// `fmi3GetShiftFractionTYPE`.
pub type fmi3GetShiftFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3Status;
/// `fmi3SetIntervalDecimalTYPE`.
pub type fmi3SetIntervalDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    intervals: *const fmi3Float64,
) -> fmi3Status;
/// `fmi3SetIntervalFractionTYPE`.
pub type fmi3SetIntervalFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status;
/// `fmi3SetShiftDecimalTYPE`.
pub type fmi3SetShiftDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    shifts: *const fmi3Float64,
) -> fmi3Status;
/// `fmi3SetShiftFractionTYPE`: the arguments of [`fmi3SetIntervalFractionTYPE`].
pub type fmi3SetShiftFractionTYPE = fmi3SetIntervalFractionTYPE;
/// `fmi3EvaluateDiscreteStatesTYPE`.
pub type fmi3EvaluateDiscreteStatesTYPE =
    unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3UpdateDiscreteStatesTYPE`.
pub type fmi3UpdateDiscreteStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status;

/// `fmi3EnterContinuousTimeModeTYPE` (Model Exchange).
pub type fmi3EnterContinuousTimeModeTYPE =
    unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3CompletedIntegratorStepTYPE` (Model Exchange).
pub type fmi3CompletedIntegratorStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status;
/// `fmi3SetTimeTYPE` (Model Exchange).
pub type fmi3SetTimeTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status;
/// `fmi3SetContinuousStatesTYPE` (Model Exchange).
pub type fmi3SetContinuousStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status;
/// `fmi3GetContinuousStateDerivativesTYPE` (Model Exchange).
pub type fmi3GetContinuousStateDerivativesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status;
/// `fmi3GetEventIndicatorsTYPE` (Model Exchange).
pub type fmi3GetEventIndicatorsTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status;
/// `fmi3GetContinuousStatesTYPE` (Model Exchange).
pub type fmi3GetContinuousStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status;
/// `fmi3GetNominalsOfContinuousStatesTYPE` (Model Exchange).
pub type fmi3GetNominalsOfContinuousStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status;
/// `fmi3GetNumberOfEventIndicatorsTYPE` (Model Exchange).
pub type fmi3GetNumberOfEventIndicatorsTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, nEventIndicators: *mut usize) -> fmi3Status;
/// `fmi3GetNumberOfContinuousStatesTYPE` (Model Exchange).
pub type fmi3GetNumberOfContinuousStatesTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, nContinuousStates: *mut usize) -> fmi3Status;

/// `fmi3EnterStepModeTYPE` (Co-Simulation).
pub type fmi3EnterStepModeTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
/// `fmi3GetOutputDerivativesTYPE` (Co-Simulation).
pub type fmi3GetOutputDerivativesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status;
/// `fmi3DoStepTYPE` (Co-Simulation): the four out-arguments are written on every return.
pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status;

/// `fmi3ActivateModelPartitionTYPE` (Scheduled Execution).
pub type fmi3ActivateModelPartitionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    clockReference: fmi3ValueReference,
    activationTime: fmi3Float64,
) -> fmi3Status;

/// Every function of `fmi3Functions.h`, in the header's order, with its interface. The
/// `fmi3Instantiate*` functions are listed under the interface they instantiate (the header
/// groups them with the common functions).
pub const FUNCTION_NAMES: [FunctionName; 75] = [
    FunctionName::new("fmi3GetVersion", Interface::Common),
    FunctionName::new("fmi3SetDebugLogging", Interface::Common),
    FunctionName::new("fmi3InstantiateModelExchange", Interface::ModelExchange),
    FunctionName::new("fmi3InstantiateCoSimulation", Interface::CoSimulation),
    FunctionName::new(
        "fmi3InstantiateScheduledExecution",
        Interface::ScheduledExecution,
    ),
    FunctionName::new("fmi3FreeInstance", Interface::Common),
    FunctionName::new("fmi3EnterInitializationMode", Interface::Common),
    FunctionName::new("fmi3ExitInitializationMode", Interface::Common),
    FunctionName::new("fmi3EnterEventMode", Interface::Common),
    FunctionName::new("fmi3Terminate", Interface::Common),
    FunctionName::new("fmi3Reset", Interface::Common),
    FunctionName::new("fmi3GetFloat32", Interface::Common),
    FunctionName::new("fmi3GetFloat64", Interface::Common),
    FunctionName::new("fmi3GetInt8", Interface::Common),
    FunctionName::new("fmi3GetUInt8", Interface::Common),
    FunctionName::new("fmi3GetInt16", Interface::Common),
    FunctionName::new("fmi3GetUInt16", Interface::Common),
    FunctionName::new("fmi3GetInt32", Interface::Common),
    FunctionName::new("fmi3GetUInt32", Interface::Common),
    FunctionName::new("fmi3GetInt64", Interface::Common),
    FunctionName::new("fmi3GetUInt64", Interface::Common),
    FunctionName::new("fmi3GetBoolean", Interface::Common),
    FunctionName::new("fmi3GetString", Interface::Common),
    FunctionName::new("fmi3GetBinary", Interface::Common),
    FunctionName::new("fmi3GetClock", Interface::Common),
    FunctionName::new("fmi3SetFloat32", Interface::Common),
    FunctionName::new("fmi3SetFloat64", Interface::Common),
    FunctionName::new("fmi3SetInt8", Interface::Common),
    FunctionName::new("fmi3SetUInt8", Interface::Common),
    FunctionName::new("fmi3SetInt16", Interface::Common),
    FunctionName::new("fmi3SetUInt16", Interface::Common),
    FunctionName::new("fmi3SetInt32", Interface::Common),
    FunctionName::new("fmi3SetUInt32", Interface::Common),
    FunctionName::new("fmi3SetInt64", Interface::Common),
    FunctionName::new("fmi3SetUInt64", Interface::Common),
    FunctionName::new("fmi3SetBoolean", Interface::Common),
    FunctionName::new("fmi3SetString", Interface::Common),
    FunctionName::new("fmi3SetBinary", Interface::Common),
    FunctionName::new("fmi3SetClock", Interface::Common),
    FunctionName::new("fmi3GetNumberOfVariableDependencies", Interface::Common),
    FunctionName::new("fmi3GetVariableDependencies", Interface::Common),
    FunctionName::new("fmi3GetFMUState", Interface::Common),
    FunctionName::new("fmi3SetFMUState", Interface::Common),
    FunctionName::new("fmi3FreeFMUState", Interface::Common),
    FunctionName::new("fmi3SerializedFMUStateSize", Interface::Common),
    FunctionName::new("fmi3SerializeFMUState", Interface::Common),
    FunctionName::new("fmi3DeserializeFMUState", Interface::Common),
    FunctionName::new("fmi3GetDirectionalDerivative", Interface::Common),
    FunctionName::new("fmi3GetAdjointDerivative", Interface::Common),
    FunctionName::new("fmi3EnterConfigurationMode", Interface::Common),
    FunctionName::new("fmi3ExitConfigurationMode", Interface::Common),
    FunctionName::new("fmi3GetIntervalDecimal", Interface::Common),
    FunctionName::new("fmi3GetIntervalFraction", Interface::Common),
    FunctionName::new("fmi3GetShiftDecimal", Interface::Common),
    FunctionName::new("fmi3GetShiftFraction", Interface::Common),
    FunctionName::new("fmi3SetIntervalDecimal", Interface::Common),
    FunctionName::new("fmi3SetIntervalFraction", Interface::Common),
    FunctionName::new("fmi3SetShiftDecimal", Interface::Common),
    FunctionName::new("fmi3SetShiftFraction", Interface::Common),
    FunctionName::new("fmi3EvaluateDiscreteStates", Interface::Common),
    FunctionName::new("fmi3UpdateDiscreteStates", Interface::Common),
    FunctionName::new("fmi3EnterContinuousTimeMode", Interface::ModelExchange),
    FunctionName::new("fmi3CompletedIntegratorStep", Interface::ModelExchange),
    FunctionName::new("fmi3SetTime", Interface::ModelExchange),
    FunctionName::new("fmi3SetContinuousStates", Interface::ModelExchange),
    FunctionName::new(
        "fmi3GetContinuousStateDerivatives",
        Interface::ModelExchange,
    ),
    FunctionName::new("fmi3GetEventIndicators", Interface::ModelExchange),
    FunctionName::new("fmi3GetContinuousStates", Interface::ModelExchange),
    FunctionName::new(
        "fmi3GetNominalsOfContinuousStates",
        Interface::ModelExchange,
    ),
    FunctionName::new("fmi3GetNumberOfEventIndicators", Interface::ModelExchange),
    FunctionName::new("fmi3GetNumberOfContinuousStates", Interface::ModelExchange),
    FunctionName::new("fmi3EnterStepMode", Interface::CoSimulation),
    FunctionName::new("fmi3GetOutputDerivatives", Interface::CoSimulation),
    FunctionName::new("fmi3DoStep", Interface::CoSimulation),
    FunctionName::new("fmi3ActivateModelPartition", Interface::ScheduledExecution),
];
