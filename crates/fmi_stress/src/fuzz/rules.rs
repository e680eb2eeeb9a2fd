//! The FMI 2.0 Co-Simulation state machine as the fuzzer models it: the instance phases, the
//! functions it calls and the standard's table of which is allowed where.

use fmi_import::DataType;

/// The instance state as the driver models it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Phase {
    Instantiated,
    Initializing,
    StepComplete,
    StepFailed,
    Terminated,
    Fatal,
    /// After restoring a state whose phase the driver cannot know (never, with checksummed
    /// blobs, but a prediction is only made from a known phase).
    Unknown,
}

/// What the driver requires of a call's status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Expect {
    Any,
    Error,
    /// OK or Warning.
    Success,
}

/// The instance functions, for the state table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get(DataType),
    Set(DataType),
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedSize,
    Serialize,
    Deserialize,
    DoStep,
    CancelStep,
    Status(u8),
    Unsupported(u8),
}

pub(super) const FUNCS: [Func; 30] = [
    Func::SetDebugLogging,
    Func::SetupExperiment,
    Func::EnterInit,
    Func::ExitInit,
    Func::Terminate,
    Func::Reset,
    Func::Get(DataType::Real),
    Func::Get(DataType::Integer),
    Func::Get(DataType::Boolean),
    Func::Get(DataType::String),
    Func::Set(DataType::Real),
    Func::Set(DataType::Integer),
    Func::Set(DataType::Boolean),
    Func::Set(DataType::String),
    Func::GetFmuState,
    Func::SetFmuState,
    Func::FreeFmuState,
    Func::SerializedSize,
    Func::Serialize,
    Func::Deserialize,
    Func::DoStep,
    Func::CancelStep,
    Func::Status(0),
    Func::Status(1),
    Func::Status(2),
    Func::Status(3),
    Func::Status(4),
    Func::Unsupported(0),
    Func::Unsupported(1),
    Func::Unsupported(2),
];

/// The 13 functions these Co-Simulation FMUs do not support (always `fmi2Error`).
pub(super) const UNSUPPORTED: [&str; 13] = [
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
];

pub(super) const STATUS_FUNCTIONS: [&str; 5] = [
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Whether the standard allows `func` in `phase` (FMI 2.0.4 table 3.2, Co-Simulation).
pub(super) fn allowed(func: Func, phase: Phase) -> bool {
    use Phase::*;
    let any_but_fatal = phase != Fatal;
    match func {
        Func::SetDebugLogging => any_but_fatal,
        Func::SetupExperiment | Func::EnterInit => phase == Instantiated,
        Func::ExitInit => phase == Initializing,
        // The standard's StepComplete and StepFailed, plus Terminated: the project's FMUs accept a
        // second fmi2Terminate (a host's cleanup after an error) as a no-op with a warning
        // (crates/fmi_export/src/state.rs, mask::TERMINATE).
        Func::Terminate => matches!(phase, StepComplete | StepFailed | Terminated),
        Func::Reset
        | Func::GetFmuState
        | Func::SetFmuState
        | Func::FreeFmuState
        | Func::SerializedSize
        | Func::Serialize
        | Func::Deserialize => any_but_fatal,
        Func::Get(_) => matches!(phase, Initializing | StepComplete | StepFailed | Terminated),
        Func::Set(_) => matches!(phase, Instantiated | Initializing | StepComplete),
        Func::DoStep => phase == StepComplete,
        // Only in StepInProgress, which a synchronous FMU never enters.
        Func::CancelStep => false,
        Func::Status(_) => matches!(phase, StepComplete | StepFailed | Terminated),
        Func::Unsupported(_) => false,
    }
}

pub(super) fn type_name(t: DataType) -> &'static str {
    match t {
        DataType::Real => "Real",
        DataType::Integer => "Integer",
        DataType::Boolean => "Boolean",
        DataType::String => "String",
        DataType::Enumeration => "Enumeration",
    }
}
