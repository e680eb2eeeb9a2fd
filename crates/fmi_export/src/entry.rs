//! The bodies of the 44 `fmi2*` functions, generic over the model. `export_fmi2!` emits the
//! `extern "C"` symbols that forward here.
//!
//! Every function: checks its pointers for NULL, checks the call sequence against the state masks,
//! runs the model inside `catch_unwind` (a panic becomes `fmi2Error` and a log line), logs errors
//! and escalates the state (Error → Terminated, Fatal → Fatal). All state lives in the instance
//! behind `fmi2Component`; there are no globals.

#![allow(unsafe_code, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_ffi::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2True, fmi2Type,
    fmi2ValueReference,
};

use crate::logger::{Logger, LOG_CATEGORIES};
use crate::model::{CoSimulationModel, FmuError, InstantiationContext};
use crate::serial::{StateReader, StateWriter};
use crate::state::{mask, ModelState};
use crate::uri::resource_folder;

/// One FMU instance: the model, where it is in the state machine, the host's logger, and the
/// FMU states it made.
pub struct Instance<M> {
    model: M,
    state: ModelState,
    logger: Logger,
    /// Every live `fmi2FMUstate` this instance made: a pointer the host passes is used only if it
    /// is one of these (so a stale, foreign or garbage pointer is an error, not a wild read), and
    /// `fmi2FreeInstance` frees the ones the host did not (FMI 2.0.4 §2.1.5: it frees all memory
    /// the FMU allocated).
    saved: Vec<*mut SavedState<M>>,
}

impl<M> Instance<M> {
    /// The saved state behind `state`, if this instance made it and it is live.
    fn saved_state(&self, state: fmi2FMUstate) -> Result<&SavedState<M>, FmuError> {
        if state.is_null() {
            return Err(null_argument("FMUstate"));
        }
        let ptr = state.cast::<SavedState<M>>();
        if !self.saved.contains(&ptr) {
            return Err(foreign_state(state));
        }
        // SAFETY: `ptr` is in `saved`: made by `Box::into_raw` in `store` and not freed yet.
        Ok(unsafe { &*ptr })
    }
}

impl<M> Drop for Instance<M> {
    fn drop(&mut self) {
        for ptr in self.saved.drain(..) {
            // SAFETY: each entry came from `Box::into_raw` in `store` and is freed only here or
            // in `free_fmu_state`, which removes it from the list first.
            drop(unsafe { Box::from_raw(ptr) });
        }
    }
}

fn foreign_state(state: fmi2FMUstate) -> FmuError {
    FmuError::error(format!(
        "FMUstate {state:p} was not made by this instance, or was freed already"
    ))
}

/// A saved FMU state (`fmi2FMUstate` points to one).
struct SavedState<M> {
    model: M,
    state: ModelState,
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_owned())
}

/// Copies a C string the host passes; `None` for NULL.
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string valid for the duration of the call.
unsafe fn copy_string(ptr: fmi2String) -> Option<String> {
    if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL, and the caller guarantees a NUL-terminated string for this call.
        Some(
            unsafe { CStr::from_ptr(ptr) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// Runs `body` on the instance behind `c` if the call is legal in its state.
///
/// # Safety
/// `c` is NULL or a pointer returned by `instantiate::<M>` and not yet freed, used by one thread
/// at a time (the FMI standard's rule for hosts).
unsafe fn with_instance<M: CoSimulationModel>(
    c: fmi2Component,
    function: &'static str,
    allowed: ModelState,
    body: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, FmuError>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::Error;
    }
    // SAFETY: per this function's contract, `c` came from `Box::into_raw` in `instantiate::<M>`,
    // is still alive, and no other reference to it exists during the call.
    let instance = unsafe { &mut *c.cast::<Instance<M>>() };
    if !instance.state.intersects(allowed) {
        instance.logger.error(&format!(
            "{function}: illegal call sequence: not allowed in state {}",
            instance.state.name()
        ));
        return fmi2Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            let category = if e.status >= fmi2Status::Error {
                "logStatusError"
            } else {
                "logStatusWarning"
            };
            instance
                .logger
                .log(e.status, category, &format!("{function}: {}", e.message));
            // Escalation only: a failing call that Fatal allows (an unsupported function,
            // fmi2FreeFMUstate) must not bring a Fatal instance back to Terminated.
            if e.status == fmi2Status::Fatal {
                instance.state = ModelState::FATAL;
            } else if e.status == fmi2Status::Error && instance.state != ModelState::FATAL {
                instance.state = ModelState::TERMINATED;
            }
            e.status
        }
        Err(payload) => {
            instance.logger.error(&format!(
                "{function}: internal error (Rust panic): {}",
                panic_text(payload.as_ref())
            ));
            if instance.state != ModelState::FATAL {
                instance.state = ModelState::TERMINATED;
            }
            fmi2Status::Error
        }
    }
}

fn ok() -> Result<fmi2Status, FmuError> {
    Ok(fmi2Status::OK)
}

fn null_argument(name: &str) -> FmuError {
    FmuError::error(format!("argument `{name}` is NULL"))
}

/// Input slice from a host pointer; empty for n = 0 (the pointer may then be NULL).
///
/// # Safety
/// For n > 0, `ptr` is NULL or points to `n` readable values.
unsafe fn input<'a, T>(ptr: *const T, n: usize, name: &str) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(null_argument(name));
    }
    // SAFETY: non-NULL and, per the contract, valid for `n` reads during the call.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Output slice from a host pointer.
///
/// # Safety
/// For n > 0, `ptr` is NULL or points to `n` writable values not aliased during the call.
unsafe fn output<'a, T>(ptr: *mut T, n: usize, name: &str) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null_argument(name));
    }
    // SAFETY: non-NULL and, per the contract, valid for `n` writes during the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    fmi_ffi::fmi2::fmi2TypesPlatform.as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    fmi_ffi::fmi2::fmi2Version.as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// String arguments are NULL or NUL-terminated; `functions` is NULL or points to a valid
/// `fmi2CallbackFunctions` for the duration of the call.
pub unsafe fn instantiate<M: CoSimulationModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let callbacks = if functions.is_null() {
            None
        } else {
            // SAFETY: non-NULL and valid for this call by contract; the struct is copied.
            Some(unsafe { *functions })
        };
        // SAFETY: the three strings are NULL or NUL-terminated by contract; they are copied.
        let (name, guid, location) = unsafe {
            (
                copy_string(instance_name),
                copy_string(fmu_guid),
                copy_string(resource_location),
            )
        };
        let logger = Logger::new(
            callbacks.and_then(|f| f.logger),
            callbacks.map_or(std::ptr::null_mut(), |f| f.componentEnvironment),
            name.as_deref().unwrap_or(M::MODEL_IDENTIFIER),
            logging_on != fmi2False,
        );
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            logger.error("fmi2Instantiate: instanceName is NULL or empty");
            return std::ptr::null_mut();
        };
        if fmu_type != fmi2Type::CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: fmuType {} requested, this FMU supports only Co-Simulation (1)",
                fmu_type.0
            ));
            return std::ptr::null_mut();
        }
        let expected = M::guid();
        if guid.as_deref() != Some(expected.as_str()) {
            logger.error(&format!(
                "fmi2Instantiate: wrong GUID {:?}, this binary is {expected}: the modelDescription.xml and the binary do not belong together",
                guid.unwrap_or_default()
            ));
            return std::ptr::null_mut();
        }
        let context = InstantiationContext {
            instance_name: name,
            resource_folder: location.as_deref().and_then(resource_folder),
        };
        match M::instantiate(&context) {
            Ok(model) => {
                logger.event(&format!(
                    "instantiated {} as {}",
                    M::MODEL_IDENTIFIER,
                    context.instance_name
                ));
                let instance = Box::new(Instance {
                    model,
                    state: ModelState::INSTANTIATED,
                    logger,
                    saved: Vec::new(),
                });
                Box::into_raw(instance).cast::<c_void>()
            }
            Err(e) => {
                logger.error(&format!("fmi2Instantiate: {}", e.message));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: valid in every state, and for NULL.
///
/// # Safety
/// `c` is NULL or a live pointer from `instantiate::<M>`; it is invalid afterwards.
pub unsafe fn free_instance<M: CoSimulationModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from `Box::into_raw` in `instantiate::<M>` and is freed exactly once here.
    let instance = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    // Dropping runs only Rust destructors; a panic there must not cross the ABI.
    let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `categories` is NULL or points to `n` strings.
pub unsafe fn set_debug_logging<M: CoSimulationModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetDebugLogging", mask::ALWAYS, |inst| {
            let on = logging_on != fmi2False;
            // SAFETY: forwarded contract: `n` string pointers.
            let names = input(categories, n, "categories")?;
            if names.is_empty() {
                inst.logger.logging_on = on;
                inst.logger.enabled = [on; LOG_CATEGORIES.len()];
                return ok();
            }
            for &ptr in names {
                // SAFETY: each entry is NULL or NUL-terminated by contract.
                let name = copy_string(ptr).ok_or_else(|| null_argument("categories[i]"))?;
                let i = LOG_CATEGORIES
                    .iter()
                    .position(|(c, _)| *c == name)
                    .ok_or_else(|| FmuError::error(format!("unknown log category `{name}`")))?;
                inst.logger.enabled[i] = on;
            }
            inst.logger.logging_on = inst.logger.logging_on || on;
            ok()
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn setup_experiment<M: CoSimulationModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SetupExperiment",
            mask::BEFORE_INITIALIZATION,
            |inst| {
                if !start_time.is_finite() {
                    return Err(FmuError::error(format!(
                        "startTime must be finite, got {start_time}"
                    )));
                }
                let stop = (stop_time_defined != fmi2False).then_some(stop_time);
                if stop.is_some_and(|s| s.is_nan() || s < start_time) {
                    return Err(FmuError::error(format!(
                        "stopTime {stop_time} is before startTime {start_time}"
                    )));
                }
                inst.model.setup_experiment(
                    start_time,
                    stop,
                    (tolerance_defined != fmi2False).then_some(tolerance),
                )?;
                ok()
            },
        )
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn enter_initialization_mode<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2EnterInitializationMode",
            mask::BEFORE_INITIALIZATION,
            |inst| {
                inst.state = ModelState::INITIALIZATION_MODE;
                ok()
            },
        )
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn exit_initialization_mode<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2ExitInitializationMode",
            mask::EXIT_INITIALIZATION,
            |inst| {
                inst.model.exit_initialization_mode()?;
                inst.state = ModelState::STEP_COMPLETE;
                inst.logger.event("initialization done");
                ok()
            },
        )
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn terminate<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2Terminate", mask::TERMINATE, |inst| {
            if inst.state == ModelState::TERMINATED {
                // A host that cleans up after an fmi2Error terminates every FMU (OMSimulator
                // does, and then aborts when one refuses): nothing is left to do, so say so.
                inst.logger.log(
                    fmi2Status::Warning,
                    "logStatusWarning",
                    "fmi2Terminate: already in state Terminated (after fmi2Terminate or an fmi2Error); nothing to do",
                );
                return Ok(fmi2Status::Warning);
            }
            inst.state = ModelState::TERMINATED;
            inst.logger.event("terminated");
            ok()
        })
    }
}

/// `fmi2Reset`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn reset<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2Reset", mask::ANY_BUT_BUSY, |inst| {
            inst.model.reset()?;
            inst.state = ModelState::INSTANTIATED;
            ok()
        })
    }
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $t:ty, $method:ident, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` and `value` point to `n` elements.
        pub unsafe fn $name<M: CoSimulationModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance::<M>(c, $c_name, mask::GET, |inst| {
                    // SAFETY: forwarded contract: `n` readable references, `n` writable values.
                    let (vrs, out) = (input(vr, n, "vr")?, output(value, n, "value")?);
                    for (v, slot) in vrs.iter().zip(out.iter_mut()) {
                        *slot = $convert(inst.model.$method(*v)?);
                    }
                    ok()
                })
            }
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $t:ty, $method:ident, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` and `value` point to `n` elements.
        pub unsafe fn $name<M: CoSimulationModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $t,
        ) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance::<M>(c, $c_name, mask::SET, |inst| {
                    // SAFETY: forwarded contract: `n` readable references and values.
                    let (vrs, values) = (input(vr, n, "vr")?, input(value, n, "value")?);
                    let state = inst.state;
                    for (v, x) in vrs.iter().zip(values) {
                        inst.model.$method(state, *v, $convert(*x))?;
                    }
                    ok()
                })
            }
        }
    };
}

getter!(/// `fmi2GetReal`.
    get_real, "fmi2GetReal", fmi2Real, get_real, |x: f64| x);
getter!(/// `fmi2GetInteger`.
    get_integer, "fmi2GetInteger", fmi2Integer, get_integer, |x: i32| x);
getter!(/// `fmi2GetBoolean`.
    get_boolean, "fmi2GetBoolean", fmi2Boolean, get_boolean, |x: bool| if x { fmi2True } else { fmi2False });
setter!(/// `fmi2SetReal`.
    set_real, "fmi2SetReal", fmi2Real, set_real, |x: f64| x);
setter!(/// `fmi2SetInteger`.
    set_integer, "fmi2SetInteger", fmi2Integer, set_integer, |x: i32| x);
setter!(/// `fmi2SetBoolean`.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, set_boolean, |x: fmi2Boolean| x != fmi2False);

/// `fmi2GetString`: the model has no String variables, so any reference is unknown.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn get_string<M: CoSimulationModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2GetString", mask::GET, |_| {
            match input(vr, n, "vr")?.first() {
                None => ok(),
                Some(v) => Err(FmuError::unknown_variable("String", *v)),
            }
        })
    }
}

/// `fmi2SetString`: the model has no String variables.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn set_string<M: CoSimulationModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetString", mask::SET, |_| {
            match input(vr, n, "vr")?.first() {
                None => ok(),
                Some(v) => Err(FmuError::unknown_variable("String", *v)),
            }
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn do_step<M: CoSimulationModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", mask::DO_STEP, |inst| {
            let (t, h) = (current_communication_point, communication_step_size);
            if !(h.is_finite() && h > 0.0) {
                return Err(FmuError::error(format!(
                    "communicationStepSize must be finite and > 0, got {h}"
                )));
            }
            let now = inst.model.time_s();
            if !(t.is_finite() && (t - now).abs() <= 1e-9 * now.abs().max(1.0)) {
                return Err(FmuError::error(format!(
                    "currentCommunicationPoint {t} s does not match the FMU time {now} s"
                )));
            }
            match inst.model.do_step(t, h) {
                Ok(()) => ok(),
                Err(e) => {
                    if e.status == fmi2Status::Discard {
                        inst.state = ModelState::STEP_FAILED;
                    }
                    Err(e)
                }
            }
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn cancel_step<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance::<M>(c, "fmi2CancelStep", mask::CANCEL_STEP, |_| ok()) }
}

/// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus`: nothing is ever pending.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn status_not_available<M: CoSimulationModel>(
    c: fmi2Component,
    function: &'static str,
    kind: fmi2StatusKind,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::STATUS, |_| {
            Err(FmuError::discard(format!(
                "status kind {} is not available (steps never pend)",
                kind.0
            )))
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the model time.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `value` is writable.
pub unsafe fn get_real_status<M: CoSimulationModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2GetRealStatus", mask::STATUS, |inst| {
            if kind != fmi2StatusKind::LastSuccessfulTime {
                return Err(FmuError::discard(format!(
                    "real status kind {} is not available",
                    kind.0
                )));
            }
            // SAFETY: forwarded contract: one writable value.
            output(value, 1, "value")?[0] = inst.model.time_s();
            ok()
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never asks to stop).
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `value` is writable.
pub unsafe fn get_boolean_status<M: CoSimulationModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2GetBooleanStatus", mask::STATUS, |_| {
            if kind != fmi2StatusKind::Terminated {
                return Err(FmuError::discard(format!(
                    "boolean status kind {} is not available",
                    kind.0
                )));
            }
            // SAFETY: forwarded contract: one writable value.
            output(value, 1, "value")?[0] = fmi2False;
            ok()
        })
    }
}

/// Any function this FMU does not support: logs and returns `fmi2Error`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn unsupported<M: CoSimulationModel>(
    c: fmi2Component,
    function: &'static str,
) -> fmi2Status {
    // SAFETY: forwarded contract; the mask allows every state so that the reason is logged.
    unsafe {
        with_instance::<M>(c, function, mask::ALWAYS.or(ModelState::FATAL), |_| {
            Err(FmuError::error(format!(
                "{function} is not supported by this FMU (Co-Simulation only, no derivatives)"
            )))
        })
    }
}

fn serialize_saved<M: CoSimulationModel>(saved: &SavedState<M>) -> Vec<u8> {
    let mut w = StateWriter::new(M::MODEL_IDENTIFIER, &M::guid());
    w.u16(saved.state.bits());
    saved.model.serialize(&mut w);
    w.finish()
}

/// Stores `saved` in `*slot`: a new state for NULL, else the live state of `saved_states` that
/// `*slot` points to is overwritten (FMI's reuse of a state); any other pointer is refused.
fn store<M: CoSimulationModel>(
    saved_states: &mut Vec<*mut SavedState<M>>,
    slot: &mut fmi2FMUstate,
    saved: SavedState<M>,
) -> Result<(), FmuError> {
    if slot.is_null() {
        let ptr = Box::into_raw(Box::new(saved));
        saved_states.push(ptr);
        *slot = ptr.cast::<c_void>();
        return Ok(());
    }
    let ptr = slot.cast::<SavedState<M>>();
    if !saved_states.contains(&ptr) {
        return Err(foreign_state(*slot));
    }
    // SAFETY: `ptr` is a live `SavedState<M>` of this instance (checked just above).
    unsafe { *ptr = saved };
    Ok(())
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` is writable (`*state` may be anything: only NULL or a live state of this instance is used).
pub unsafe fn get_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2GetFMUstate", mask::ANY_BUT_BUSY, |inst| {
            // SAFETY: forwarded contract: one writable state pointer.
            let slot = &mut output(state, 1, "FMUstate")?[0];
            let saved = SavedState {
                model: inst.model.clone(),
                state: inst.state,
            };
            store(&mut inst.saved, slot, saved)?;
            ok()
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` may be any value (only a live state of this instance is used).
pub unsafe fn set_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetFMUstate", mask::ANY_BUT_BUSY, |inst| {
            let saved = inst.saved_state(state)?;
            let (model, saved_state) = (saved.model.clone(), saved.state);
            inst.model = model;
            inst.state = saved_state;
            ok()
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` is writable (`*state` may be anything: only a live state of this instance is freed).
pub unsafe fn free_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2FreeFMUstate",
            mask::ANY_BUT_BUSY.or(ModelState::FATAL),
            |inst| {
                // SAFETY: forwarded contract: one writable state pointer.
                let slot = &mut output(state, 1, "FMUstate")?[0];
                if !slot.is_null() {
                    let ptr = slot.cast::<SavedState<M>>();
                    let at = inst
                        .saved
                        .iter()
                        .position(|p| *p == ptr)
                        .ok_or_else(|| foreign_state(*slot))?;
                    inst.saved.swap_remove(at);
                    // SAFETY: `ptr` was a live state of this instance and is no longer listed,
                    // so it is freed exactly once, here.
                    drop(Box::from_raw(ptr));
                    *slot = std::ptr::null_mut();
                }
                ok()
            },
        )
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See `set_fmu_state`; `size` is writable.
pub unsafe fn serialized_fmu_state_size<M: CoSimulationModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SerializedFMUstateSize",
            mask::ANY_BUT_BUSY,
            |inst| {
                let length = serialize_saved(inst.saved_state(state)?).len();
                // SAFETY: forwarded contract: one writable size.
                output(size, 1, "size")?[0] = length;
                ok()
            },
        )
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// See `set_fmu_state`; `bytes` points to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2SerializeFMUstate", mask::ANY_BUT_BUSY, |inst| {
            let blob = serialize_saved(inst.saved_state(state)?);
            if size < blob.len() {
                return Err(FmuError::error(format!(
                    "buffer of {size} bytes, the state needs {}",
                    blob.len()
                )));
            }
            // SAFETY: forwarded contract: `size` ≥ blob.len() writable bytes.
            let out = output(bytes.cast::<u8>(), blob.len(), "serializedState")?;
            out.copy_from_slice(&blob);
            ok()
        })
    }
}

/// `fmi2DeSerializeFMUstate`: refuses blobs of another model, build or format version, and
/// truncated or corrupted ones.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `bytes` points to `size` readable bytes; `state` as in `get_fmu_state`.
pub unsafe fn deserialize_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2DeSerializeFMUstate", mask::ANY_BUT_BUSY, |inst| {
            // SAFETY: forwarded contract: `size` readable bytes.
            let blob = input(bytes.cast::<u8>(), size, "serializedState")?;
            let parse = || -> Result<SavedState<M>, String> {
                let mut r = StateReader::new(blob, M::MODEL_IDENTIFIER, &M::guid())?;
                let bits = r.u16()?;
                let saved_state = ModelState::from_bits(bits).ok_or_else(|| {
                    format!("serialized state: unknown instance state bits {bits:#x}")
                })?;
                let mut model = inst.model.clone();
                model.deserialize(&mut r)?;
                r.finish()?;
                Ok(SavedState {
                    model,
                    state: saved_state,
                })
            };
            let saved = parse().map_err(FmuError::error)?;
            // SAFETY: forwarded contract: one writable state pointer, NULL or ours.
            let slot = &mut output(state, 1, "FMUstate")?[0];
            store(&mut inst.saved, slot, saved)?;
            ok()
        })
    }
}
