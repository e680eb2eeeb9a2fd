//! The FMI 2.0 and FMI 3.0 Co-Simulation state machines as data, after the masks of Reference-FMUs
//! (`src/fmi2Functions.c`, `src/fmi3Functions.c`): each function has the set of states in which it
//! may be called. Both versions use the same states: FMI 3.0's Step Mode is [`ModelState::STEP_COMPLETE`]
//! (so a serialized FMU state is the same bytes in both versions); FMI 3.0's Event, Configuration,
//! Clock Activation and Intermediate Update modes are never entered (no events, no structural
//! parameters, no clocks).

/// A set of instance states (bit flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ModelState(u16);

impl ModelState {
    /// After `fmi2Instantiate` (and after `fmi2Reset`).
    pub const INSTANTIATED: Self = Self(1 << 0);
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    pub const INITIALIZATION_MODE: Self = Self(1 << 1);
    /// Ready for `fmi2DoStep`.
    pub const STEP_COMPLETE: Self = Self(1 << 2);
    /// An asynchronous step is running (never entered: this FMU steps synchronously).
    pub const STEP_IN_PROGRESS: Self = Self(1 << 3);
    /// `fmi2DoStep` returned `fmi2Discard`.
    pub const STEP_FAILED: Self = Self(1 << 4);
    /// An asynchronous step was cancelled (never entered).
    pub const STEP_CANCELED: Self = Self(1 << 5);
    /// After `fmi2Terminate`, or after an `fmi2Error`.
    pub const TERMINATED: Self = Self(1 << 6);
    /// After an `fmi2Fatal`: only `fmi2FreeInstance` is allowed.
    pub const FATAL: Self = Self(1 << 7);

    const NAMES: [(Self, &'static str); 8] = [
        (Self::INSTANTIATED, "Instantiated"),
        (Self::INITIALIZATION_MODE, "InitializationMode"),
        (Self::STEP_COMPLETE, "StepComplete"),
        (Self::STEP_IN_PROGRESS, "StepInProgress"),
        (Self::STEP_FAILED, "StepFailed"),
        (Self::STEP_CANCELED, "StepCanceled"),
        (Self::TERMINATED, "Terminated"),
        (Self::FATAL, "Fatal"),
    ];

    /// The union of two sets.
    pub const fn or(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Whether the sets share a state.
    pub const fn intersects(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }

    /// The raw bits (for serialized states).
    pub const fn bits(self) -> u16 {
        self.0
    }

    /// The state with these bits, if it is exactly one known state.
    pub fn from_bits(bits: u16) -> Option<Self> {
        Self::NAMES.iter().map(|(s, _)| *s).find(|s| s.0 == bits)
    }

    /// The state's name as the standard spells it.
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(s, _)| *s == self)
            .map_or("(several states)", |(_, n)| n)
    }
}

/// Where each function may be called (FMI 2.0.4 table 3.2 for Co-Simulation).
pub mod mask {
    use super::ModelState as S;

    const INST: S = S::INSTANTIATED;
    const INIT: S = S::INITIALIZATION_MODE;
    const DONE: S = S::STEP_COMPLETE;
    const BUSY: S = S::STEP_IN_PROGRESS;
    const FAIL: S = S::STEP_FAILED;
    const CANC: S = S::STEP_CANCELED;
    const TERM: S = S::TERMINATED;

    /// `fmi2SetupExperiment`, `fmi2EnterInitializationMode`.
    pub const BEFORE_INITIALIZATION: S = INST;
    /// `fmi2ExitInitializationMode`.
    pub const EXIT_INITIALIZATION: S = INIT;
    /// `fmi2Set*`, `fmi2SetRealInputDerivatives`.
    pub const SET: S = INST.or(INIT).or(DONE);
    /// `fmi2Get*`, `fmi2GetRealOutputDerivatives`, `fmi2GetDirectionalDerivative`.
    pub const GET: S = INIT.or(DONE).or(FAIL).or(CANC).or(TERM);
    /// `fmi2DoStep`.
    pub const DO_STEP: S = DONE;
    /// `fmi2CancelStep`.
    pub const CANCEL_STEP: S = BUSY;
    /// `fmi2Get*Status`.
    pub const STATUS: S = DONE.or(BUSY).or(FAIL).or(TERM);
    /// `fmi2Terminate`. Terminated too, unlike the Reference-FMUs' mask (StepComplete,
    /// StepFailed): there a second fmi2Terminate (a host's cleanup after an fmi2Error) is an
    /// fmi2Warning no-op with a log line instead of an fmi2Error, which makes OMSimulator's
    /// cleanup abort the process (double free).
    pub const TERMINATE: S = DONE.or(FAIL).or(TERM);
    /// `fmi2Reset`, FMU-state functions.
    pub const ANY_BUT_BUSY: S = INST.or(INIT).or(DONE).or(FAIL).or(CANC).or(TERM);
    /// `fmi2SetDebugLogging`.
    pub const ALWAYS: S = ANY_BUT_BUSY.or(BUSY);
}

/// Where each FMI 3.0 Co-Simulation function may be called (FMI 3.0.2 §4.2, without event mode),
/// where it differs from FMI 2.0. The functions shared with FMI 2.0 (exit initialization,
/// terminate, reset, debug logging, FMU states) use [`super::mask`]: on the states FMI 3.0 enters
/// (Instantiated, Initialization, Step, Terminated, Fatal) those sets are FMI 3.0's too.
pub mod mask3 {
    use super::ModelState as S;

    const INST: S = S::INSTANTIATED;
    const INIT: S = S::INITIALIZATION_MODE;
    const STEP: S = S::STEP_COMPLETE;
    const TERM: S = S::TERMINATED;

    /// `fmi3EnterInitializationMode` (it also carries FMI 2.0's `fmi2SetupExperiment`).
    pub const ENTER_INITIALIZATION: S = INST;
    /// `fmi3Get*` (no StepFailed state in FMI 3.0: a discarded step stays in Step Mode).
    pub const GET: S = INIT.or(STEP).or(TERM);
    /// `fmi3Set*`: which variables may change in which state is the model's check.
    pub const SET: S = INST.or(INIT).or(STEP);
    /// `fmi3DoStep`.
    pub const DO_STEP: S = STEP;
}
