//! The safe instance API: the Co-Simulation lifecycle as a typestate, statuses as `Result`.
//!
//! ```text
//!  Fmu::instantiate ──► Instance<Instantiated> ──enter_initialization_mode──► Instance<Initializing>
//!                        (set_*, setup_experiment)                               (set_*, get_*)
//!                                                                                     │ exit_initialization_mode
//!  Instance<Terminated> ◄──────────────────terminate──────────────── Instance<Stepping> ◄┘
//!        (get_*)                                              (set_*, get_*, do_step, status,
//!                                                              set_fmu_state)
//!  any state ──reset──► Instance<Instantiated>;   any state: get/free/(de)serialize FMU states
//! ```
//!
//! A transition consumes the instance and returns it in the next state; when the FMU refuses
//! the transition, the error is returned and the instance is freed (FMI 2.0 allows little more
//! than `fmi2Reset`/`fmi2FreeInstance` after a failed transition anyway).

use std::ffi::CString;
use std::marker::PhantomData;
use std::sync::Arc;

use fmi_ffi::fmi2::{fmi2Boolean, fmi2False, fmi2Status, fmi2StatusKind, fmi2True};

use crate::binding::RawInstance;
use crate::data_type::DataType;
use crate::description::ModelDescription;
use crate::error::{Fmi2Error, Result};
use crate::logger::LogMessage;

/// Options of `fmi2Instantiate` and `fmi3InstantiateCoSimulation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct InstanceOptions {
    /// `visible`: the FMU may show a window (default false).
    pub visible: bool,
    /// `loggingOn`: debug logging from the start (default false; errors are logged anyway).
    pub logging_on: bool,
}

/// A successful FMI status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`: the call succeeded; the FMU logged something worth reading.
    Warning,
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Instantiated {}
    impl Sealed for super::Initializing {}
    impl Sealed for super::Stepping {}
    impl Sealed for super::Terminated {}
}

/// A lifecycle state of an [`Instance`] (sealed).
pub trait State: sealed::Sealed {
    /// The state's name, for messages.
    const NAME: &'static str;
}
/// States in which inputs and parameters may be set (`fmi2Set*`).
pub trait CanSet: State {}
/// States in which variables may be read (`fmi2Get*`).
pub trait CanGet: State {}

/// After `fmi2Instantiate`: set start values, `setup_experiment`, then enter initialization.
#[derive(Debug)]
pub enum Instantiated {}
/// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
#[derive(Debug)]
pub enum Initializing {}
/// After initialization (FMI "StepComplete"; also after a failed step): `do_step` lives here.
#[derive(Debug)]
pub enum Stepping {}
/// After `fmi2Terminate`: read results, reset, or drop.
#[derive(Debug)]
pub enum Terminated {}

impl State for Instantiated {
    const NAME: &'static str = "Instantiated";
}
impl State for Initializing {
    const NAME: &'static str = "Initializing";
}
impl State for Stepping {
    const NAME: &'static str = "Stepping";
}
impl State for Terminated {
    const NAME: &'static str = "Terminated";
}
impl CanSet for Instantiated {}
impl CanSet for Initializing {}
impl CanSet for Stepping {}
impl CanGet for Initializing {}
impl CanGet for Stepping {}
impl CanGet for Terminated {}

/// A saved FMU state (`fmi2FMUstate`), owned by the instance that made it.
///
/// The handle is an index into the instance's table: it is freed by
/// [`Instance::free_fmu_state`] or, at the latest, when the instance is dropped (before
/// `fmi2FreeInstance`). Using it with another instance is [`Fmi2Error::ForeignFmuState`].
#[derive(Debug, PartialEq, Eq)]
#[must_use = "an FMU state is freed only with the instance unless passed to free_fmu_state"]
pub struct FmuState {
    instance: u64,
    slot: usize,
}

/// One FMU instance in lifecycle state `S`. Dropping it frees its saved FMU states and then
/// calls `fmi2FreeInstance`; the loaded library stays alive as long as any instance does.
pub struct Instance<S: State> {
    raw: RawInstance,
    description: Arc<ModelDescription>,
    /// Reused conversion buffer for Boolean get/set (no allocation per call once grown).
    booleans: Vec<fmi2Boolean>,
    experiment_set: bool,
    state: PhantomData<S>,
}

impl<S: State> std::fmt::Debug for Instance<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("state", &S::NAME)
            .field("raw", &self.raw)
            .finish_non_exhaustive()
    }
}

impl Instance<Instantiated> {
    pub(crate) fn new(raw: RawInstance, description: Arc<ModelDescription>) -> Self {
        Self {
            raw,
            description,
            booleans: Vec::new(),
            experiment_set: false,
            state: PhantomData,
        }
    }
}

impl<S: State> Instance<S> {
    fn into_state<T: State>(self) -> Instance<T> {
        Instance {
            raw: self.raw,
            description: self.description,
            booleans: self.booleans,
            experiment_set: self.experiment_set,
            state: PhantomData,
        }
    }

    /// Maps a raw status; `before` is the log count taken before the call.
    fn check(&self, function: &'static str, before: u64, status: fmi2Status) -> Result<Status> {
        let last_message = || self.raw.core().sink().message_since(before);
        match status {
            fmi2Status::OK => Ok(Status::Ok),
            fmi2Status::Warning => Ok(Status::Warning),
            fmi2Status::Discard => Err(Fmi2Error::Discard {
                function,
                last_message: last_message(),
            }),
            fmi2Status::Error => Err(Fmi2Error::Error {
                function,
                last_message: last_message(),
            }),
            fmi2Status::Fatal => {
                self.raw.library().set_fatal();
                Err(Fmi2Error::Fatal {
                    function,
                    last_message: last_message(),
                })
            }
            fmi2Status::Pending => Err(Fmi2Error::Pending { function }),
            other => Err(Fmi2Error::UnknownStatus {
                function,
                status: other.0,
            }),
        }
    }

    /// Runs one FFI call: refuses after an `fmi2Fatal`, maps the status.
    #[inline]
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(&mut RawInstance) -> Result<fmi2Status>,
    ) -> Result<Status> {
        if self.raw.library().is_fatal() {
            return Err(Fmi2Error::FmuCorrupted { function });
        }
        let before = self.raw.core().sink().count();
        let status = f(&mut self.raw)?;
        self.check(function, before, status)
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn name(&self) -> &str {
        self.raw.core().name().to_str().unwrap_or_default()
    }

    /// The model description of the FMU.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The value reference of the variable `name`.
    pub fn vr_by_name(&self, name: &str) -> Result<u32> {
        self.description.value_reference(name)
    }

    /// The messages the FMU logged for this instance (the last [`crate::MAX_LOG_MESSAGES`]).
    pub fn log_messages(&self) -> Vec<LogMessage> {
        self.raw.core().sink().snapshot()
    }

    /// Takes the logged messages out, leaving the log empty.
    pub fn take_log_messages(&mut self) -> Vec<LogMessage> {
        self.raw.core().sink().take()
    }

    /// The most recent log message.
    pub fn last_log_message(&self) -> Option<LogMessage> {
        self.raw.core().sink().last()
    }

    /// `fmi2SetDebugLogging`: `categories` empty means all categories.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Status> {
        let categories = c_strings("log category", categories)?;
        self.call("fmi2SetDebugLogging", |raw| {
            Ok(raw.set_debug_logging(logging_on, &categories))
        })
    }

    /// `fmi2Reset`: back to [`Instantiated`] with the start values (allowed in every state, also
    /// after `fmi2Error`).
    pub fn reset(mut self) -> Result<Instance<Instantiated>> {
        self.call("fmi2Reset", |raw| Ok(raw.reset()))?;
        self.experiment_set = false;
        Ok(self.into_state())
    }

    /// `fmi2GetFMUstate` into a new saved state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState> {
        let mut slot = None;
        self.call("fmi2GetFMUstate", |raw| {
            let (status, s) = raw.get_fmu_state(None)?;
            slot = s;
            Ok(status)
        })?;
        let slot = slot.ok_or(Fmi2Error::ContractViolation {
            function: "fmi2GetFMUstate",
            problem: "returned success but no state",
        })?;
        Ok(FmuState {
            instance: self.raw.core().id(),
            slot,
        })
    }

    fn slot(&self, state: &FmuState) -> Result<usize> {
        if state.instance == self.raw.core().id() {
            Ok(state.slot)
        } else {
            Err(Fmi2Error::ForeignFmuState)
        }
    }

    /// `fmi2GetFMUstate` over an existing saved state (the FMU reuses its memory).
    pub fn update_fmu_state(&mut self, state: &FmuState) -> Result<Status> {
        let slot = self.slot(state)?;
        self.call("fmi2GetFMUstate", |raw| {
            raw.get_fmu_state(Some(slot)).map(|(status, _)| status)
        })
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Status> {
        let slot = self.slot(&state)?;
        self.call("fmi2FreeFMUstate", |raw| raw.free_fmu_state(slot))
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let slot = self.slot(state)?;
        let mut bytes = Vec::new();
        if self.raw.library().is_fatal() {
            return Err(Fmi2Error::FmuCorrupted {
                function: "fmi2SerializeFMUstate",
            });
        }
        let before = self.raw.core().sink().count();
        let (function, status) = self.raw.serialize_fmu_state(slot, &mut bytes)?;
        self.check(function, before, status)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new saved state (of this instance; it can then be set
    /// with [`Instance::set_fmu_state`]).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut slot = None;
        self.call("fmi2DeSerializeFMUstate", |raw| {
            let (status, s) = raw.deserialize_fmu_state(bytes);
            slot = s;
            Ok(status)
        })?;
        let slot = slot.ok_or(Fmi2Error::ContractViolation {
            function: "fmi2DeSerializeFMUstate",
            problem: "returned success but no state",
        })?;
        Ok(FmuState {
            instance: self.raw.core().id(),
            slot,
        })
    }
}

impl<S: CanSet> Instance<S> {
    /// `fmi2SetReal`: `values[i]` to `vrs[i]`.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        self.call("fmi2SetReal", |raw| raw.set_real(vrs, values))
    }

    /// `fmi2SetInteger` (also for Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        self.call("fmi2SetInteger", |raw| raw.set_integer(vrs, values))
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        let mut booleans = std::mem::take(&mut self.booleans);
        booleans.clear();
        booleans.extend(values.iter().map(|&b| if b { fmi2True } else { fmi2False }));
        let result = self.call("fmi2SetBoolean", |raw| raw.set_boolean(vrs, &booleans));
        self.booleans = booleans;
        result
    }

    /// `fmi2SetString` (the strings are copied to C strings for the call).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        let values = values
            .iter()
            .map(|v| {
                CString::new(*v).map_err(|_| Fmi2Error::NulInString {
                    what: "string value",
                    value: (*v).to_owned(),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        self.call("fmi2SetString", |raw| raw.set_string(vrs, &values))
    }

    /// Sets the Real variable `name`.
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Status> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Real)?;
        self.set_real(&[vr], &[value])
    }

    /// Sets the Integer (or Enumeration) variable `name`.
    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Status> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Integer)?;
        self.set_integer(&[vr], &[value])
    }

    /// Sets the Boolean variable `name`.
    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Status> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Boolean)?;
        self.set_boolean(&[vr], &[value])
    }

    /// Sets the String variable `name`.
    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Status> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::String)?;
        self.set_string(&[vr], &[value])
    }

    /// `fmi2SetRealInputDerivatives`: derivative of order `orders[i]` of input `vrs[i]`.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Status> {
        self.call("fmi2SetRealInputDerivatives", |raw| {
            raw.set_real_input_derivatives(vrs, orders, values)
        })
    }
}

impl<S: CanGet> Instance<S> {
    /// `fmi2GetReal` into `values` (same length as `vrs`).
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status> {
        self.call("fmi2GetReal", |raw| raw.get_real(vrs, values))
    }

    /// `fmi2GetInteger` (also for Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status> {
        self.call("fmi2GetInteger", |raw| raw.get_integer(vrs, values))
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status> {
        let mut booleans = std::mem::take(&mut self.booleans);
        booleans.clear();
        booleans.resize(values.len(), fmi2False);
        let result = self.call("fmi2GetBoolean", |raw| raw.get_boolean(vrs, &mut booleans));
        if result.is_ok() {
            for (out, &b) in values.iter_mut().zip(&booleans) {
                *out = b != fmi2False;
            }
        }
        self.booleans = booleans;
        result
    }

    /// `fmi2GetString`; every string is copied before the next FMI call.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let mut values = vec![String::new(); vrs.len()];
        self.call("fmi2GetString", |raw| raw.get_string(vrs, &mut values))?;
        Ok(values)
    }

    /// Reads the Real variable `name`.
    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Real)?;
        let mut value = [0.0];
        self.get_real(&[vr], &mut value)?;
        Ok(value[0])
    }

    /// Reads the Integer (or Enumeration) variable `name`.
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Integer)?;
        let mut value = [0];
        self.get_integer(&[vr], &mut value)?;
        Ok(value[0])
    }

    /// Reads the Boolean variable `name`.
    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::Boolean)?;
        let mut value = [false];
        self.get_boolean(&[vr], &mut value)?;
        Ok(value[0])
    }

    /// Reads the String variable `name`.
    pub fn get_string_by_name(&mut self, name: &str) -> Result<String> {
        let vr = self
            .description
            .typed_value_reference(name, DataType::String)?;
        Ok(self.get_string(&[vr])?.pop().unwrap_or_default())
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = J · dv_known` for the given unknowns/knowns.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Status> {
        self.call("fmi2GetDirectionalDerivative", |raw| {
            raw.get_directional_derivative(unknowns, knowns, dv_known, dv_unknown)
        })
    }

    /// `fmi2GetRealOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Status> {
        self.call("fmi2GetRealOutputDerivatives", |raw| {
            raw.get_real_output_derivatives(vrs, orders, values)
        })
    }
}

impl Instance<Instantiated> {
    /// `fmi2SetupExperiment`. Optional: [`Instance::enter_initialization_mode`] calls it with
    /// no tolerance, start time 0 and no stop time if it was not called.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status> {
        let status = self.call("fmi2SetupExperiment", |raw| {
            Ok(raw.setup_experiment(tolerance, start_time, stop_time))
        })?;
        self.experiment_set = true;
        Ok(status)
    }

    /// `fmi2EnterInitializationMode` (after `fmi2SetupExperiment`, which is called with the
    /// defaults if [`Instance::setup_experiment`] was not).
    pub fn enter_initialization_mode(mut self) -> Result<Instance<Initializing>> {
        if !self.experiment_set {
            self.setup_experiment(None, 0.0, None)?;
        }
        self.call("fmi2EnterInitializationMode", |raw| {
            Ok(raw.enter_initialization_mode())
        })?;
        Ok(self.into_state())
    }
}

impl Instance<Initializing> {
    /// `fmi2ExitInitializationMode`: the FMU checks its parameters and computes its outputs.
    pub fn exit_initialization_mode(mut self) -> Result<Instance<Stepping>> {
        self.call("fmi2ExitInitializationMode", |raw| {
            Ok(raw.exit_initialization_mode())
        })?;
        Ok(self.into_state())
    }
}

impl Instance<Stepping> {
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = false)`: integrates from `t` to
    /// `t + h`. `false` keeps every saved FMU state restorable; see [`Instance::do_step_with`].
    ///
    /// `fmi2Discard` ([`Fmi2Error::Discard`]) leaves the instance usable for status queries
    /// ([`Instance::terminated`], [`Instance::last_successful_time`]) and `terminate`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        self.do_step_with(t, h, false)
    }

    /// `fmi2DoStep` with an explicit `noSetFMUStatePriorToCurrentPoint`: `true` promises not to
    /// restore a state from before `t`, which lets the FMU drop history.
    #[inline]
    pub fn do_step_with(
        &mut self,
        t: f64,
        h: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<Status> {
        self.call("fmi2DoStep", |raw| {
            Ok(raw.do_step(t, h, no_set_fmu_state_prior_to_current_point))
        })
    }

    /// `fmi2CancelStep` (only meaningful after `fmi2Pending`).
    pub fn cancel_step(&mut self) -> Result<Status> {
        self.call("fmi2CancelStep", |raw| Ok(raw.cancel_step()))
    }

    /// `fmi2GetStatus(kind)`: the status value the FMU reports (raw, as it may be `fmi2Pending`).
    pub fn status(&mut self, kind: fmi2StatusKind) -> Result<fmi2Status> {
        let mut value = fmi2Status::OK;
        self.call("fmi2GetStatus", |raw| {
            let (status, v) = raw.get_status(kind);
            value = v;
            Ok(status)
        })?;
        Ok(value)
    }

    /// `fmi2GetRealStatus(kind)`.
    pub fn real_status(&mut self, kind: fmi2StatusKind) -> Result<f64> {
        let mut value = 0.0;
        self.call("fmi2GetRealStatus", |raw| {
            let (status, v) = raw.get_real_status(kind);
            value = v;
            Ok(status)
        })?;
        Ok(value)
    }

    /// `fmi2GetIntegerStatus(kind)`.
    pub fn integer_status(&mut self, kind: fmi2StatusKind) -> Result<i32> {
        let mut value = 0;
        self.call("fmi2GetIntegerStatus", |raw| {
            let (status, v) = raw.get_integer_status(kind);
            value = v;
            Ok(status)
        })?;
        Ok(value)
    }

    /// `fmi2GetBooleanStatus(kind)`.
    pub fn boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool> {
        let mut value = false;
        self.call("fmi2GetBooleanStatus", |raw| {
            let (status, v) = raw.get_boolean_status(kind);
            value = v;
            Ok(status)
        })?;
        Ok(value)
    }

    /// `fmi2GetStringStatus(kind)`, copied.
    pub fn string_status(&mut self, kind: fmi2StatusKind) -> Result<Option<String>> {
        let mut value = None;
        self.call("fmi2GetStringStatus", |raw| {
            let (status, v) = raw.get_string_status(kind);
            value = v;
            Ok(status)
        })?;
        Ok(value)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: the FMU asks to end the simulation (after a
    /// `Discard` from `do_step`).
    pub fn terminated(&mut self) -> Result<bool> {
        self.boolean_status(fmi2StatusKind::Terminated)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        self.real_status(fmi2StatusKind::LastSuccessfulTime)
    }

    /// `fmi2SetFMUstate`: restores a state saved (or deserialized) by this instance.
    ///
    /// Offered on [`Stepping`] only: restoring a state saved in another mode would move the FMU
    /// to that mode behind the typestate's back.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Status> {
        let slot = self.slot(state)?;
        self.call("fmi2SetFMUstate", |raw| raw.set_fmu_state(slot))
    }

    /// `fmi2Terminate`.
    pub fn terminate(mut self) -> Result<Instance<Terminated>> {
        self.call("fmi2Terminate", |raw| Ok(raw.terminate()))?;
        Ok(self.into_state())
    }
}

/// C copies of `values`; a NUL inside one is refused, naming `what` and the value.
pub(crate) fn c_strings(what: &'static str, values: &[&str]) -> Result<Vec<CString>> {
    values
        .iter()
        .map(|v| {
            CString::new(*v).map_err(|_| Fmi2Error::NulInString {
                what,
                value: (*v).to_owned(),
            })
        })
        .collect()
}
