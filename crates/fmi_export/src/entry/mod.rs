//! The parts of the entry points that FMI 2.0 and FMI 3.0 share: the instance, the call-sequence
//! check with its panic guard and status escalation, pointer checks, and the FMU-state functions
//! (one implementation and one serialized format for both versions). [`fmi2`] and [`fmi3`] hold
//! the bodies of each version's C functions; `export_fmi2!` and `export_fmi3!` emit the symbols.
//!
//! Statuses are handled as `fmi2Status` inside: FMI 3.0's `fmi3Status` has the same codes 0..4, and
//! [`fmi3`] converts at its boundary.

#![allow(unsafe_code, clippy::missing_safety_doc)]

pub mod fmi2;
pub mod fmi3;

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_ffi::fmi2::fmi2Status;

use crate::error::FmuError;
use crate::logger::{Logger, LOG_CATEGORIES};
use crate::model::CoSimulationModel;
use crate::serial::{StateReader, StateWriter};
use crate::state::{mask, ModelState};

/// An opaque pointer of either version (`fmi2Component`, `fmi3Instance`, FMU states).
type Handle = *mut c_void;

/// One FMU instance: the model, where it is in the state machine, the host's logger, and the
/// FMU states it made.
pub struct Instance<M> {
    pub(crate) model: M,
    pub(crate) state: ModelState,
    pub(crate) logger: Logger,
    /// Every live `Handle` this instance made: a pointer the host passes is used only if it
    /// is one of these (so a stale, foreign or garbage pointer is an error, not a wild read), and
    /// `fmi2FreeInstance` frees the ones the host did not (FMI 2.0.4 §2.1.5: it frees all memory
    /// the FMU allocated).
    pub(crate) saved: Vec<*mut SavedState<M>>,
}

impl<M> Instance<M> {
    /// The saved state behind `state`, if this instance made it and it is live.
    fn saved_state(&self, state: Handle) -> Result<&SavedState<M>, FmuError> {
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

pub(crate) fn foreign_state(state: Handle) -> FmuError {
    FmuError::error(format!(
        "FMUstate {state:p} was not made by this instance, or was freed already"
    ))
}

/// A saved FMU state (`Handle` points to one).
pub(crate) struct SavedState<M> {
    model: M,
    state: ModelState,
}

pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_owned())
}

pub(crate) use fmi_ffi::c_string::copy as copy_string;

/// Runs `body` on the instance behind `c` if the call is legal in its state.
///
/// # Safety
/// `c` is NULL or a pointer returned by `instantiate::<M>` and not yet freed, used by one thread
/// at a time (the FMI standard's rule for hosts).
pub(crate) unsafe fn with_instance<M: CoSimulationModel>(
    c: Handle,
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

pub(crate) fn ok() -> Result<fmi2Status, FmuError> {
    Ok(fmi2Status::OK)
}

pub(crate) fn null_argument(name: &str) -> FmuError {
    FmuError::error(format!("argument `{name}` is NULL"))
}

/// Input slice from a host pointer; empty for n = 0 (the pointer may then be NULL).
///
/// # Safety
/// For n > 0, `ptr` is NULL or points to `n` readable values.
pub(crate) unsafe fn input<'a, T>(
    ptr: *const T,
    n: usize,
    name: &str,
) -> Result<&'a [T], FmuError> {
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
pub(crate) unsafe fn output<'a, T>(
    ptr: *mut T,
    n: usize,
    name: &str,
) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null_argument(name));
    }
    // SAFETY: non-NULL and, per the contract, valid for `n` writes during the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// Splits `vrs` into runs of consecutive value references (`vrs[i] = first + i - start`) and
/// calls `f(first, start..end)` on each, in order, up to the first error: a joint vector is one
/// run, so the model looks its table up once per run instead of once per element.
///
/// The common call is one run (a host's joint vector, or q and q̇ side by side), which
/// [`single_run`] recognises without the split's branch per element (~10 instructions an element
/// in the controller FMU's `fmi2SetReal`, callgrind); the split is the same `f(first, 0..n)` then.
pub(crate) fn for_each_run(
    vrs: &[u32],
    mut f: impl FnMut(u32, std::ops::Range<usize>) -> Result<(), FmuError>,
) -> Result<(), FmuError> {
    if let Some(first) = single_run(vrs) {
        return f(first, 0..vrs.len());
    }
    let mut start = 0;
    while let Some(&first) = vrs.get(start) {
        let (mut end, mut last) = (start + 1, first);
        while let Some(&v) = vrs.get(end) {
            if last.checked_add(1) != Some(v) {
                break;
            }
            (end, last) = (end + 1, v);
        }
        f(first, start..end)?;
        start = end;
    }
    Ok(())
}

/// `Some(first)` if `vrs` is `first, first + 1, ..` (at least one reference, the last one at most
/// `u32::MAX`: no wrap to 0). One pass without an early exit, which the compiler vectorizes.
#[inline]
fn single_run(vrs: &[u32]) -> Option<u32> {
    let &first = vrs.first()?;
    u32::try_from(vrs.len() - 1)
        .ok()
        .and_then(|k| first.checked_add(k))?;
    // With the last reference in range, v − first = k (mod 2³²) means v = first + k.
    let (consecutive, _) = vrs.iter().fold((true, 0u32), |(consecutive, k), &v| {
        (
            consecutive & (v.wrapping_sub(first) == k),
            k.wrapping_add(1),
        )
    });
    consecutive.then_some(first)
}

pub(crate) fn serialize_saved<M: CoSimulationModel>(saved: &SavedState<M>) -> Vec<u8> {
    let mut w = StateWriter::new(M::MODEL_IDENTIFIER, &M::guid());
    w.u16(saved.state.bits());
    saved.model.serialize(&mut w);
    w.finish()
}

/// Stores `saved` in `*slot`: a new state for NULL, else the live state of `saved_states` that
/// `*slot` points to is overwritten (FMI's reuse of a state); any other pointer is refused.
pub(crate) fn store<M: CoSimulationModel>(
    saved_states: &mut Vec<*mut SavedState<M>>,
    slot: &mut Handle,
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

/// `fmi2GetFMUstate` / `fmi3GetFMUState`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` is writable (`*state` may be anything: only NULL or a live state of this instance is used).
pub(crate) unsafe fn get_fmu_state<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    state: *mut Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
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

/// `fmi2SetFMUstate` / `fmi3SetFMUState`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` may be any value (only a live state of this instance is used).
pub(crate) unsafe fn set_fmu_state<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    state: Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
            let saved = inst.saved_state(state)?;
            let (model, saved_state) = (saved.model.clone(), saved.state);
            inst.model = model;
            inst.state = saved_state;
            ok()
        })
    }
}

/// `fmi2FreeFMUstate` / `fmi3FreeFMUState`: frees `*state` and sets it to NULL.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `state` is writable (`*state` may be anything: only a live state of this instance is freed).
pub(crate) unsafe fn free_fmu_state<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    state: *mut Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            function,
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

/// `fmi2SerializedFMUstateSize` / `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// See `set_fmu_state`; `size` is writable.
pub(crate) unsafe fn serialized_fmu_state_size<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    state: Handle,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
            let length = serialize_saved(inst.saved_state(state)?).len();
            // SAFETY: forwarded contract: one writable size.
            output(size, 1, "size")?[0] = length;
            ok()
        })
    }
}

/// `fmi2SerializeFMUstate` / `fmi3SerializeFMUState`.
///
/// # Safety
/// See `set_fmu_state`; `bytes` points to `size` writable bytes.
pub(crate) unsafe fn serialize_fmu_state<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    state: Handle,
    bytes: *mut u8,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
            let blob = serialize_saved(inst.saved_state(state)?);
            if size < blob.len() {
                return Err(FmuError::error(format!(
                    "buffer of {size} bytes, the state needs {}",
                    blob.len()
                )));
            }
            // SAFETY: forwarded contract: `size` ≥ blob.len() writable bytes.
            let out = output(bytes, blob.len(), "serializedState")?;
            out.copy_from_slice(&blob);
            ok()
        })
    }
}

/// `fmi2DeSerializeFMUstate` / `fmi3DeserializeFMUState`: refuses blobs of another model, build or format version, and
/// truncated or corrupted ones.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `bytes` points to `size` readable bytes; `state` as in `get_fmu_state`.
pub(crate) unsafe fn deserialize_fmu_state<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    bytes: *const u8,
    size: usize,
    state: *mut Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
            // SAFETY: forwarded contract: `size` readable bytes.
            let blob = input(bytes, size, "serializedState")?;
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

/// `fmi2SetDebugLogging` / `fmi3SetDebugLogging`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `categories` is NULL or points to `n` strings.
pub(crate) unsafe fn set_debug_logging<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
    on: bool,
    n: usize,
    categories: *const *const std::ffi::c_char,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ALWAYS, |inst| {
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

/// `fmi2ExitInitializationMode` / `fmi3ExitInitializationMode` (to StepComplete / Step Mode).
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub(crate) unsafe fn exit_initialization_mode<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::EXIT_INITIALIZATION, |inst| {
            inst.model.exit_initialization_mode()?;
            inst.state = ModelState::STEP_COMPLETE;
            inst.logger.event("initialization done");
            ok()
        })
    }
}

/// `fmi2Terminate` / `fmi3Terminate`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub(crate) unsafe fn terminate<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::TERMINATE, |inst| {
            if inst.state == ModelState::TERMINATED {
                // A host that cleans up after an fmi2Error terminates every FMU (OMSimulator
                // does, and then aborts when one refuses): nothing is left to do, so say so.
                inst.logger.log(
                    fmi2Status::Warning,
                    "logStatusWarning",
                    &format!("{function}: already in state Terminated (after a terminate or an error); nothing to do"),
                );
                return Ok(fmi2Status::Warning);
            }
            inst.state = ModelState::TERMINATED;
            inst.logger.event("terminated");
            ok()
        })
    }
}

/// `fmi2Reset` / `fmi3Reset`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub(crate) unsafe fn reset<M: CoSimulationModel>(function: &'static str, c: Handle) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, mask::ANY_BUT_BUSY, |inst| {
            inst.model.reset()?;
            inst.state = ModelState::INSTANTIATED;
            ok()
        })
    }
}

/// Any function this FMU does not support: logs and returns `fmi2Error` (= `fmi3Error`).
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub(crate) unsafe fn unsupported<M: CoSimulationModel>(
    function: &'static str,
    c: Handle,
) -> fmi2Status {
    // SAFETY: forwarded contract; the mask allows every state so that the reason is logged.
    unsafe {
        with_instance::<M>(c, function, mask::ALWAYS.or(ModelState::FATAL), |_| {
            Err(FmuError::error(format!(
                "{function} is not supported by this FMU (it implements Co-Simulation only, without derivatives, events or clocks)"
            )))
        })
    }
}

/// The model's instance for the host, or NULL with the reason logged (the end of
/// `fmi2Instantiate` and `fmi3InstantiateCoSimulation`, after their own argument checks).
pub(crate) fn new_instance<M: CoSimulationModel>(
    function: &str,
    logger: Logger,
    context: &crate::model::InstantiationContext,
) -> Handle {
    match M::instantiate(context) {
        Ok(model) => {
            logger.event(&format!(
                "{function}: instantiated {} as {}",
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
            logger.error(&format!("{function}: {}", e.message));
            std::ptr::null_mut()
        }
    }
}

/// Checks the experiment (`fmi2SetupExperiment`, `fmi3EnterInitializationMode`) and hands it to
/// the model.
pub(crate) fn experiment<M: CoSimulationModel>(
    model: &mut M,
    start_time: f64,
    stop: Option<f64>,
    tolerance: Option<f64>,
) -> Result<(), FmuError> {
    if !start_time.is_finite() {
        return Err(FmuError::error(format!(
            "startTime must be finite, got {start_time}"
        )));
    }
    if let Some(stop_time) = stop.filter(|s| s.is_nan() || *s < start_time) {
        return Err(FmuError::error(format!(
            "stopTime {stop_time} is before startTime {start_time}"
        )));
    }
    model.setup_experiment(start_time, stop, tolerance)
}

/// Checks a communication step (`fmi2DoStep`, `fmi3DoStep`) and takes it.
pub(crate) fn step<M: CoSimulationModel>(model: &mut M, t: f64, h: f64) -> Result<(), FmuError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(FmuError::error(format!(
            "communicationStepSize must be finite and > 0, got {h}"
        )));
    }
    let now = model.time_s();
    if !(t.is_finite() && (t - now).abs() <= 1e-9 * now.abs().max(1.0)) {
        return Err(FmuError::error(format!(
            "currentCommunicationPoint {t} s does not match the FMU time {now} s"
        )));
    }
    model.do_step(t, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(vrs: &[u32]) -> Vec<(u32, std::ops::Range<usize>)> {
        let mut out = Vec::new();
        for_each_run(vrs, |first, run| {
            out.push((first, run));
            Ok(())
        })
        .unwrap();
        out
    }

    #[test]
    fn value_references_split_into_runs_of_consecutive_ones() {
        assert_eq!(runs(&[]), []);
        assert_eq!(runs(&[4]), [(4, 0..1)]);
        assert_eq!(runs(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 9]), [(0, 0..10)]);
        // Descending and repeated references start new runs; u32::MAX does not wrap to 0.
        assert_eq!(
            runs(&[3, 2, 2, 7, 8, u32::MAX - 1, u32::MAX, 0]),
            [
                (3, 0..1),
                (2, 1..2),
                (2, 2..3),
                (7, 3..5),
                (u32::MAX - 1, 5..7),
                (0, 7..8)
            ]
        );
    }

    /// The one-run shortcut against the split element by element: the same runs for every list,
    /// including the ones that almost are one run.
    #[test]
    fn a_single_run_is_recognised_as_the_split_would_find_it() {
        let split = |vrs: &[u32]| {
            let mut out = Vec::new();
            let mut start = 0;
            while start < vrs.len() {
                let mut end = start + 1;
                while end < vrs.len() && vrs[end - 1].checked_add(1) == Some(vrs[end]) {
                    end += 1;
                }
                out.push((vrs[start], start..end));
                start = end;
            }
            out
        };
        let max = u32::MAX;
        for vrs in [
            &[][..],
            &[7],
            &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9],
            &[3, 4, 6],
            &[3, 4, 4],
            &[5, 4],
            &[max - 2, max - 1, max],
            &[max - 1, max, 0],
            &[max, 0],
            &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 0],
        ] {
            assert_eq!(runs(vrs), split(vrs), "{vrs:?}");
            let one = split(vrs).len() == 1;
            assert_eq!(single_run(vrs), one.then(|| vrs[0]), "{vrs:?}");
        }
    }

    #[test]
    fn the_first_error_stops_the_split() {
        let mut seen = Vec::new();
        let e = for_each_run(&[0, 1, 5, 6, 9], |first, _| {
            seen.push(first);
            if first == 5 {
                Err(FmuError::error("refused"))
            } else {
                Ok(())
            }
        });
        assert_eq!(e.unwrap_err().message, "refused");
        assert_eq!(seen, [0, 5]);
    }
}
