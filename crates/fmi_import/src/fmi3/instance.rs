//! [`Instance3`]: one FMI 3.0 Co-Simulation instance with a run-time state (FMI 3.0 has more
//! states than 2.0 and the master drives both versions through one object-safe trait, so the
//! lifecycle is checked at run time here instead of in the type). A call the standard forbids
//! in the current state is refused with [`Fmi2Error::WrongState`] before it reaches the FMU.

use std::sync::Arc;

use fmi_ffi::fmi3::fmi3Status;

use super::binding::{RawInstance3, StepResult};
use super::ModelDescription3;
use crate::error::{Fmi2Error, Result};
use crate::instance::{c_strings, Status};
use crate::logger::LogMessage;

/// The FMI 3.0 Co-Simulation states this importer reaches (no event or configuration mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State3 {
    /// After instantiation or `fmi3Reset`.
    Instantiated,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    InitializationMode,
    /// Stepping (`fmi3DoStep`).
    StepMode,
    /// After `fmi3Terminate`.
    Terminated,
    /// After a call returned `fmi3Error` (only reset, free and FMU-state restore remain).
    Failed,
}

impl State3 {
    fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "InitializationMode",
            Self::StepMode => "StepMode",
            Self::Terminated => "Terminated",
            Self::Failed => "Failed (after fmi3Error)",
        }
    }
}

/// A saved FMI 3.0 FMU state, owned by the instance that saved it.
#[derive(Debug, PartialEq, Eq)]
#[must_use = "an FMU state is freed only with the instance unless passed to free_fmu_state"]
pub struct FmuState3 {
    instance: u64,
    slot: usize,
}

/// One FMI 3.0 Co-Simulation instance. Dropping it frees its saved states, then the instance.
#[derive(Debug)]
pub struct Instance3 {
    raw: RawInstance3,
    description: Arc<ModelDescription3>,
    state: State3,
}

// The Co-Simulation states of the Reference FMUs' masks (`fmi3Functions.c`,
// MASK_fmi3GetFloat64 and MASK_fmi3SetInt8, the narrower of the Set masks).
const SETTABLE: &[State3] = &[
    State3::Instantiated,
    State3::InitializationMode,
    State3::StepMode,
    State3::Terminated,
];
const GETTABLE: &[State3] = SETTABLE;
const SETTABLE_NAMES: &str = "Instantiated, InitializationMode, StepMode, Terminated";
const GETTABLE_NAMES: &str = SETTABLE_NAMES;

macro_rules! typed {
    ($($get:ident, $set:ident: $t:ty, $gname:literal, $sname:literal;)*) => {
        $(
            #[doc = concat!("`", $gname, "`: `values` holds every element of every referenced variable (arrays in row-major order).")]
            pub fn $get(&mut self, vrs: &[u32], values: &mut [$t]) -> Result<Status> {
                self.allowed($gname, GETTABLE, GETTABLE_NAMES)?;
                self.call($gname, |raw| raw.$get(vrs, values))
            }

            #[doc = concat!("`", $sname, "`.")]
            pub fn $set(&mut self, vrs: &[u32], values: &[$t]) -> Result<Status> {
                self.allowed($sname, SETTABLE, SETTABLE_NAMES)?;
                self.call($sname, |raw| raw.$set(vrs, values))
            }
        )*
    };
}

impl Instance3 {
    pub(crate) fn new(raw: RawInstance3, description: Arc<ModelDescription3>) -> Self {
        Self {
            raw,
            description,
            state: State3::Instantiated,
        }
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        self.raw.core().name().to_str().unwrap_or_default()
    }

    /// The model description.
    pub fn description(&self) -> &ModelDescription3 {
        &self.description
    }

    /// The current state.
    pub fn state(&self) -> State3 {
        self.state
    }

    /// The messages logged so far (at most [`crate::MAX_LOG_MESSAGES`]).
    pub fn log_messages(&self) -> Vec<LogMessage> {
        self.raw.core().sink().snapshot()
    }

    fn allowed(
        &self,
        function: &'static str,
        states: &[State3],
        names: &'static str,
    ) -> Result<()> {
        if states.contains(&self.state) {
            Ok(())
        } else {
            Err(Fmi2Error::WrongState {
                function,
                state: self.state.name(),
                allowed: names,
            })
        }
    }

    /// Runs one FFI call: refused after `fmi3Fatal`; Discard/Error/Fatal become errors with the
    /// FMU's most severe message logged during the call; `fmi3Error` moves to [`State3::Failed`].
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(&mut RawInstance3) -> fmi3Status,
    ) -> Result<Status> {
        if self.raw.library().is_fatal() {
            return Err(Fmi2Error::FmuCorrupted { function });
        }
        let before = self.raw.core().sink().count();
        let status = f(&mut self.raw);
        let last_message = || self.raw.core().sink().message_since(before);
        match status {
            fmi3Status::OK => Ok(Status::Ok),
            fmi3Status::Warning => Ok(Status::Warning),
            fmi3Status::Discard => Err(Fmi2Error::Discard {
                function,
                last_message: last_message(),
            }),
            fmi3Status::Error => {
                self.state = State3::Failed;
                Err(Fmi2Error::Error {
                    function,
                    last_message: last_message(),
                })
            }
            fmi3Status::Fatal => {
                self.raw.library().set_fatal();
                Err(Fmi2Error::Fatal {
                    function,
                    last_message: last_message(),
                })
            }
            other => Err(Fmi2Error::UnknownStatus {
                function,
                status: other.0,
            }),
        }
    }

    /// `fmi3SetDebugLogging`.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Status> {
        let categories = c_strings("log category", categories)?;
        self.call("fmi3SetDebugLogging", |raw| {
            raw.set_debug_logging(logging_on, &categories)
        })
    }

    /// `fmi3EnterInitializationMode(tolerance, startTime, stopTime)` (FMI 2.0's
    /// `fmi2SetupExperiment` is folded in).
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_s: f64,
        stop_s: Option<f64>,
    ) -> Result<Status> {
        let f = "fmi3EnterInitializationMode";
        self.allowed(f, &[State3::Instantiated], "Instantiated")?;
        let s = self.call(f, |raw| {
            raw.enter_initialization_mode(tolerance, start_s, stop_s)
        })?;
        self.state = State3::InitializationMode;
        Ok(s)
    }

    /// `fmi3ExitInitializationMode`: into step mode (no event mode was requested).
    pub fn exit_initialization_mode(&mut self) -> Result<Status> {
        let f = "fmi3ExitInitializationMode";
        self.allowed(f, &[State3::InitializationMode], "InitializationMode")?;
        let s = self.call(f, RawInstance3::exit_initialization_mode)?;
        self.state = State3::StepMode;
        Ok(s)
    }

    /// `fmi3DoStep(t, h)` with `noSetFMUStatePriorToCurrentPoint = true`; the out-arguments are
    /// returned. A step that ends early or asks to terminate is reported in [`StepResult`].
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepResult> {
        let f = "fmi3DoStep";
        self.allowed(f, &[State3::StepMode], "StepMode")?;
        let mut out = StepResult::default();
        self.call(f, |raw| raw.do_step(t_s, h_s, &mut out))?;
        Ok(out)
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Result<Status> {
        let f = "fmi3Terminate";
        self.allowed(f, &[State3::StepMode], "StepMode")?;
        let s = self.call(f, RawInstance3::terminate)?;
        self.state = State3::Terminated;
        Ok(s)
    }

    /// `fmi3Reset`: back to [`State3::Instantiated`] from any state.
    pub fn reset(&mut self) -> Result<Status> {
        let s = self.call("fmi3Reset", RawInstance3::reset)?;
        self.state = State3::Instantiated;
        Ok(s)
    }

    typed! {
        get_float32, set_float32: f32, "fmi3GetFloat32", "fmi3SetFloat32";
        get_float64, set_float64: f64, "fmi3GetFloat64", "fmi3SetFloat64";
        get_int8, set_int8: i8, "fmi3GetInt8", "fmi3SetInt8";
        get_uint8, set_uint8: u8, "fmi3GetUInt8", "fmi3SetUInt8";
        get_int16, set_int16: i16, "fmi3GetInt16", "fmi3SetInt16";
        get_uint16, set_uint16: u16, "fmi3GetUInt16", "fmi3SetUInt16";
        get_int32, set_int32: i32, "fmi3GetInt32", "fmi3SetInt32";
        get_uint32, set_uint32: u32, "fmi3GetUInt32", "fmi3SetUInt32";
        get_int64, set_int64: i64, "fmi3GetInt64", "fmi3SetInt64";
        get_uint64, set_uint64: u64, "fmi3GetUInt64", "fmi3SetUInt64";
        get_boolean, set_boolean: bool, "fmi3GetBoolean", "fmi3SetBoolean";
    }

    /// `fmi3GetString` into `out` (its length is the number of elements asked for).
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<Status> {
        self.allowed("fmi3GetString", GETTABLE, GETTABLE_NAMES)?;
        self.call("fmi3GetString", |raw| raw.get_string(vrs, out))
    }

    /// `fmi3SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        self.allowed("fmi3SetString", SETTABLE, SETTABLE_NAMES)?;
        let values = c_strings("String value", values)?;
        self.call("fmi3SetString", |raw| raw.set_string(vrs, &values))
    }

    /// `fmi3GetBinary` into `out` (one buffer per element).
    pub fn get_binary(&mut self, vrs: &[u32], out: &mut [Vec<u8>]) -> Result<Status> {
        self.allowed("fmi3GetBinary", GETTABLE, GETTABLE_NAMES)?;
        self.call("fmi3GetBinary", |raw| raw.get_binary(vrs, out))
    }

    /// `fmi3SetBinary`.
    pub fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> Result<Status> {
        self.allowed("fmi3SetBinary", SETTABLE, SETTABLE_NAMES)?;
        self.call("fmi3SetBinary", |raw| raw.set_binary(vrs, values))
    }

    fn slot(&self, state: &FmuState3) -> Result<usize> {
        if state.instance == self.raw.core().id() {
            Ok(state.slot)
        } else {
            Err(Fmi2Error::ForeignFmuState)
        }
    }

    fn store(&mut self, state: fmi_ffi::fmi3::fmi3FMUState) -> Result<FmuState3> {
        if state.is_null() {
            return Err(Fmi2Error::ContractViolation {
                function: "fmi3GetFMUState",
                problem: "returned OK and a NULL state",
            });
        }
        let slot = match self.raw.states.iter().position(|s| s.is_null()) {
            Some(free) => {
                self.raw.states[free] = state;
                free
            }
            None => {
                self.raw.states.push(state);
                self.raw.states.len() - 1
            }
        };
        Ok(FmuState3 {
            instance: self.raw.core().id(),
            slot,
        })
    }

    /// `fmi3GetFMUState` into a new saved state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState3> {
        let mut saved = std::ptr::null_mut();
        self.call("fmi3GetFMUState", |raw| {
            let (status, s) = raw.get_fmu_state(None);
            saved = s;
            status
        })?;
        self.store(saved)
    }

    /// `fmi3GetFMUState` over an existing saved state.
    pub fn update_fmu_state(&mut self, state: &FmuState3) -> Result<Status> {
        let slot = self.slot(state)?;
        let mut saved = std::ptr::null_mut();
        let s = self.call("fmi3GetFMUState", |raw| {
            let (status, s) = raw.get_fmu_state(Some(slot));
            saved = s;
            status
        })?;
        self.raw.states[slot] = saved;
        Ok(s)
    }

    /// `fmi3SetFMUState`: the instance continues from `state` (in the state it was saved in,
    /// which for this importer is step mode).
    pub fn set_fmu_state(&mut self, state: &FmuState3) -> Result<Status> {
        let slot = self.slot(state)?;
        let s = self.call("fmi3SetFMUState", |raw| raw.set_fmu_state(slot))?;
        if self.state == State3::Failed {
            self.state = State3::StepMode;
        }
        Ok(s)
    }

    /// `fmi3FreeFMUState`.
    pub fn free_fmu_state(&mut self, state: FmuState3) -> Result<Status> {
        let slot = self.slot(&state)?;
        self.call("fmi3FreeFMUState", |raw| raw.free_fmu_state(slot))
    }

    /// `fmi3SerializedFMUStateSize` + `fmi3SerializeFMUState`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState3) -> Result<Vec<u8>> {
        let slot = self.slot(state)?;
        let mut bytes = Vec::new();
        self.call("fmi3SerializeFMUState", |raw| {
            raw.serialize_fmu_state(slot, &mut bytes)
        })?;
        Ok(bytes)
    }

    /// `fmi3DeserializeFMUState` into a new saved state of this instance.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState3> {
        let mut saved = std::ptr::null_mut();
        self.call("fmi3DeserializeFMUState", |raw| {
            let (status, s) = raw.deserialize_fmu_state(bytes);
            saved = s;
            status
        })?;
        self.store(saved)
    }
}
