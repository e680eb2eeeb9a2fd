//! The bodies of the `fmi3*` functions, generic over the model. `export_fmi3!` emits the
//! `extern "C"` symbols that forward here.
//!
//! Same guard as FMI 2.0 (shared in [`super`]): NULL checks, the call sequence against the masks
//! ([`mask3`] where FMI 3.0 differs), `catch_unwind`, logging and status escalation. What is
//! FMI 3.0's own: the instantiation arguments, the experiment in `fmi3EnterInitializationMode`,
//! array variables in Get/Set (`nValues` elements, row-major per value reference), `time` as the
//! independent variable at value reference 0, and `fmi3DoStep`'s out-arguments.

#![allow(unsafe_code, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use fmi_ffi::fmi2::fmi2Status;
use fmi_ffi::fmi3::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int32,
    fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3Status, fmi3String,
    fmi3ValueReference,
};

use super::{copy_string, input, ok, output, with_instance};
use crate::description::{Array, Type, TIME_VR};
use crate::error::FmuError;
use crate::logger::{Callback, Logger};
use crate::model::{run_vr, Fmi3Model, FmiVersion, InstantiationContext};
use crate::state::{mask3, ModelState};

/// FMI 3.0's status for the shared layer's: the codes 0..4 are the same in both versions.
pub fn status(s: fmi2Status) -> fmi3Status {
    fmi3Status(s.0)
}

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    fmi_ffi::fmi3::fmi3Version.as_ptr()
}

fn logger_for<M: Fmi3Model>(
    environment: fmi3InstanceEnvironment,
    callback: Option<fmi3LogMessageCallback>,
    name: Option<&str>,
    logging_on: bool,
) -> Logger {
    Logger::new(
        callback.map(Callback::Fmi3),
        environment,
        name.unwrap_or(M::MODEL_IDENTIFIER),
        logging_on,
    )
}

/// `fmi3InstantiateCoSimulation`. Early return and intermediate updates are not offered
/// (`mightReturnEarlyFromDoStep="false"`, `providesIntermediateUpdate="false"`), so those
/// arguments are ignored; event mode is refused (`hasEventMode="false"`).
///
/// # Safety
/// String arguments are NULL or NUL-terminated; `required` is NULL or points to `n_required`
/// references; the callbacks are NULL or valid for the instance's life.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    _n_required: usize,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the three strings are NULL or NUL-terminated by contract; they are copied.
        let (name, token, resources) = unsafe {
            (
                copy_string(instance_name),
                copy_string(instantiation_token),
                copy_string(resource_path),
            )
        };
        let logger = logger_for::<M>(environment, log_message, name.as_deref(), logging_on);
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            logger.error("fmi3InstantiateCoSimulation: instanceName is NULL or empty");
            return std::ptr::null_mut();
        };
        if event_mode_used {
            logger.error("fmi3InstantiateCoSimulation: eventModeUsed = true, but this FMU has no event mode (hasEventMode=\"false\")");
            return std::ptr::null_mut();
        }
        // A model whose token comes from its resources checks it in `instantiate`.
        if !M::GUID_FROM_RESOURCES {
            let expected = M::instantiation_token();
            if token.as_deref() != Some(expected.as_str()) {
                logger.error(&format!(
                    "fmi3InstantiateCoSimulation: wrong instantiationToken {:?}, this binary is {expected}: the modelDescription.xml and the binary do not belong together",
                    token.unwrap_or_default()
                ));
                return std::ptr::null_mut();
            }
        }
        // FMI 3.0 passes a native path (ending in a separator), not a URI.
        let context = InstantiationContext {
            instance_name: name,
            resource_folder: resources.filter(|r| !r.is_empty()).map(PathBuf::from),
            guid: token,
            fmi_version: FmiVersion::Fmi3,
        };
        super::new_instance::<M>("fmi3InstantiateCoSimulation", logger, &context)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: this FMU is
/// Co-Simulation only, so NULL, with the reason sent to `log_message`.
///
/// # Safety
/// `instance_name` is NULL or NUL-terminated; `log_message` is NULL or a valid callback.
pub unsafe fn instantiate_unsupported<M: Fmi3Model>(
    function: &'static str,
    instance_name: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated by contract; copied.
        let name = unsafe { copy_string(instance_name) };
        logger_for::<M>(environment, log_message, name.as_deref(), logging_on).error(&format!(
            "{function}: this FMU implements Co-Simulation only (fmi3InstantiateCoSimulation)"
        ));
    }));
    std::ptr::null_mut()
}

/// `fmi3EnterInitializationMode`: the experiment (FMI 2.0's `fmi2SetupExperiment`) and the
/// transition to Initialization Mode.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(
            c,
            "fmi3EnterInitializationMode",
            mask3::ENTER_INITIALIZATION,
            |inst| {
                super::experiment(
                    &mut inst.model,
                    start_time,
                    stop_time_defined.then_some(stop_time),
                    tolerance_defined.then_some(tolerance),
                )?;
                inst.state = ModelState::INITIALIZATION_MODE;
                ok()
            },
        )
    })
}

/// The FMI 3.0 variable `vr` of `model` if it has type `ty`, else the error naming the value
/// reference.
fn typed<M: Fmi3Model>(model: &M, vr: u32, ty: Type, type_name: &str) -> Result<Array, FmuError> {
    model
        .array(vr)
        .filter(|a| a.ty == ty)
        .ok_or_else(|| FmuError::unknown_variable(type_name, vr))
}

fn count_mismatch(n_values: usize, elements: usize) -> FmuError {
    FmuError::error(format!(
        "nValues = {n_values}, but the value references have {elements} elements"
    ))
}

/// The element count of `vrs` (type-checked), to compare with `nValues` before touching values.
fn elements<M: Fmi3Model>(
    model: &M,
    vrs: &[u32],
    ty: Type,
    type_name: &str,
    time_allowed: bool,
) -> Result<usize, FmuError> {
    let mut n = 0;
    for &vr in vrs {
        n += if vr == TIME_VR && time_allowed {
            1
        } else {
            typed(model, vr, ty, type_name)?.len
        };
    }
    Ok(n)
}

/// The value of `time` as a Get of this type: only `fmi3GetFloat64` reads it.
trait TimeValue: Sized {
    fn from_time(time_s: f64) -> Option<Self>;
}
impl TimeValue for f64 {
    fn from_time(time_s: f64) -> Option<Self> {
        Some(time_s)
    }
}
impl TimeValue for i32 {
    fn from_time(_: f64) -> Option<Self> {
        None
    }
}
impl TimeValue for bool {
    fn from_time(_: f64) -> Option<Self> {
        None
    }
}

/// How a Get of this type reaches the model: a Float64 array as one run of the FMI 2.0 scalars
/// (`get_real_run`: one table lookup), the others element by element.
trait GetElements: Sized {
    fn get<M: Fmi3Model>(model: &mut M, first_vr: u32, out: &mut [Self]) -> Result<(), FmuError>;
}
impl GetElements for f64 {
    fn get<M: Fmi3Model>(model: &mut M, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        model.get_real_run(first_vr, out)
    }
}
impl GetElements for i32 {
    fn get<M: Fmi3Model>(model: &mut M, first_vr: u32, out: &mut [i32]) -> Result<(), FmuError> {
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = model.get_integer(run_vr(first_vr, k)?)?;
        }
        Ok(())
    }
}
impl GetElements for bool {
    fn get<M: Fmi3Model>(model: &mut M, first_vr: u32, out: &mut [bool]) -> Result<(), FmuError> {
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = model.get_boolean(run_vr(first_vr, k)?)?;
        }
        Ok(())
    }
}

/// How a Set of this type reaches the model, as [`GetElements`]. Booleans arrive as bytes: a C
/// `bool` array from a careless host may hold bytes other than 0 and 1, which a Rust `bool` must
/// never hold, so any non-zero byte is true.
trait SetElements: Sized {
    fn set<M: Fmi3Model>(
        model: &mut M,
        state: ModelState,
        first_vr: u32,
        values: &[Self],
    ) -> Result<(), FmuError>;
}
impl SetElements for f64 {
    fn set<M: Fmi3Model>(
        model: &mut M,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), FmuError> {
        model.set_real_run(state, first_vr, values)
    }
}
impl SetElements for i32 {
    fn set<M: Fmi3Model>(
        model: &mut M,
        state: ModelState,
        first_vr: u32,
        values: &[i32],
    ) -> Result<(), FmuError> {
        for (k, x) in values.iter().enumerate() {
            model.set_integer(state, run_vr(first_vr, k)?, *x)?;
        }
        Ok(())
    }
}
impl SetElements for u8 {
    fn set<M: Fmi3Model>(
        model: &mut M,
        state: ModelState,
        first_vr: u32,
        values: &[u8],
    ) -> Result<(), FmuError> {
        for (k, x) in values.iter().enumerate() {
            model.set_boolean(state, run_vr(first_vr, k)?, *x != 0)?;
        }
        Ok(())
    }
}

macro_rules! array_access3 {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $allowed:expr, $ty:expr, $type_name:literal,
     $values:ident: $ptr:ty => $body:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` points to `nvr` references, `value` to `n_values` elements.
        pub unsafe fn $name<M: Fmi3Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            value: $ptr,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded contract.
            status(unsafe {
                with_instance::<M>(c, $c_name, $allowed, |inst| {
                    // SAFETY: forwarded contract: `nvr` readable references, `n_values` values.
                    let (vrs, values) = (input(vr, nvr, "valueReferences")?, $values(value, n_values, "values")?);
                    $body::<M, _>(&mut inst.model, inst.state, vrs, values, $ty, $type_name)
                })
            })
        }
    };
}

/// The body of an array Get: `time` (value reference 0) where the type reads it, every other
/// reference one run of the model's scalars.
fn get_elements<M: Fmi3Model, T: GetElements + TimeValue + Copy>(
    model: &mut M,
    _state: ModelState,
    vrs: &[u32],
    out: &mut [T],
    ty: Type,
    type_name: &'static str,
) -> Result<fmi2Status, FmuError> {
    let time = T::from_time(model.time_s());
    let n = elements(model, vrs, ty, type_name, time.is_some())?;
    if n != out.len() {
        return Err(count_mismatch(out.len(), n));
    }
    let mut k = 0;
    for &v in vrs {
        if let (TIME_VR, Some(t)) = (v, time) {
            out[k] = t;
            k += 1;
            continue;
        }
        let a = typed(model, v, ty, type_name)?;
        T::get(model, a.first_vr, &mut out[k..k + a.len])?;
        k += a.len;
    }
    ok()
}

/// The body of an array Set: `time` is refused, every other reference one run of the model's
/// scalars.
fn set_elements<M: Fmi3Model, T: SetElements>(
    model: &mut M,
    state: ModelState,
    vrs: &[u32],
    values: &[T],
    ty: Type,
    type_name: &'static str,
) -> Result<fmi2Status, FmuError> {
    if vrs.contains(&TIME_VR) {
        return Err(FmuError::error(format!(
            "value reference {TIME_VR} is the independent variable `time`; it cannot be set"
        )));
    }
    let n = elements(model, vrs, ty, type_name, false)?;
    if n != values.len() {
        return Err(count_mismatch(values.len(), n));
    }
    let mut k = 0;
    for &v in vrs {
        let a = typed(model, v, ty, type_name)?;
        T::set(model, state, a.first_vr, &values[k..k + a.len])?;
        k += a.len;
    }
    ok()
}

array_access3!(/// `fmi3GetFloat64` (also `time`, value reference 0).
    get_float64, "fmi3GetFloat64", mask3::GET, Type::Real, "Float64", output: *mut fmi3Float64 => get_elements);
array_access3!(/// `fmi3GetInt32`.
    get_int32, "fmi3GetInt32", mask3::GET, Type::Integer, "Int32", output: *mut fmi3Int32 => get_elements);
array_access3!(/// `fmi3GetBoolean`.
    get_boolean, "fmi3GetBoolean", mask3::GET, Type::Boolean, "Boolean", output: *mut fmi3Boolean => get_elements);
array_access3!(/// `fmi3SetFloat64`.
    set_float64, "fmi3SetFloat64", mask3::SET, Type::Real, "Float64", input: *const fmi3Float64 => set_elements);
array_access3!(/// `fmi3SetInt32`.
    set_int32, "fmi3SetInt32", mask3::SET, Type::Integer, "Int32", input: *const fmi3Int32 => set_elements);
array_access3!(/// `fmi3SetBoolean` (the values read as bytes, see `SetElements`).
    set_boolean, "fmi3SetBoolean", mask3::SET, Type::Boolean, "Boolean", input: *const u8 => set_elements);

/// Get or Set of a type the model has no variables of (Float32, the 8/16/64-bit and unsigned
/// integers, String, Binary, Clock): OK for no references, else `fmi3Error` naming the first one.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr`
/// points to `nvr` references.
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    c: fmi3Instance,
    function: &'static str,
    type_name: &'static str,
    getter: bool,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    let allowed = if getter { mask3::GET } else { mask3::SET };
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, function, allowed, |_| {
            match input(vr, nvr, "valueReferences")?.first() {
                None => ok(),
                Some(v) => Err(FmuError::error(format!(
                    "value reference {v}: this FMU has no {type_name} variables"
                ))),
            }
        })
    })
}

/// `fmi3DoStep`: never an event, never early; `terminateSimulation` is true when the step ends
/// in `fmi3Error` or a panic; `lastSuccessfulTime` is the model time after the call.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); the
/// four out-pointers are writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Fmi3Model>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe {
        with_instance::<M>(c, "fmi3DoStep", mask3::DO_STEP, |inst| {
            // SAFETY: forwarded contract: one writable value each (checked before stepping, so a
            // NULL leaves the instance unchanged).
            let event = output(event_handling_needed, 1, "eventHandlingNeeded")?;
            let terminate = output(terminate_simulation, 1, "terminateSimulation")?;
            let early = output(early_return, 1, "earlyReturn")?;
            let last = output(last_successful_time, 1, "lastSuccessfulTime")?;
            // Written before stepping, so that a panic inside the model (caught by the guard)
            // leaves "terminate, nothing done" rather than stale values.
            event[0] = false;
            early[0] = false;
            terminate[0] = true;
            last[0] = inst.model.time_s();
            let result = super::step(
                &mut inst.model,
                current_communication_point,
                communication_step_size,
            );
            terminate[0] = result
                .as_ref()
                .is_err_and(|e| e.status >= fmi2Status::Error);
            last[0] = inst.model.time_s();
            result?;
            ok()
        })
    })
}

macro_rules! forward {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $t:ty),*) => $shared:ident, $c_name:literal;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the shared function in [`super`]: `c` is NULL or a live instance of this model,
        /// one thread at a time; the pointers are valid as FMI 3.0 describes.
        pub unsafe fn $name<M: Fmi3Model>(c: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            // SAFETY: forwarded contract.
            status(unsafe { super::$shared::<M>($c_name, c, $($arg),*) })
        }
    )*};
}

forward! {
    /// `fmi3SetDebugLogging`.
    set_debug_logging(on: fmi3Boolean, n: usize, categories: *const fmi3String) => set_debug_logging, "fmi3SetDebugLogging";
    /// `fmi3ExitInitializationMode`: to Step Mode (no event mode).
    exit_initialization_mode() => exit_initialization_mode, "fmi3ExitInitializationMode";
    /// `fmi3Terminate`.
    terminate() => terminate, "fmi3Terminate";
    /// `fmi3Reset`.
    reset() => reset, "fmi3Reset";
    /// `fmi3GetFMUState`.
    get_fmu_state(state: *mut *mut c_void) => get_fmu_state, "fmi3GetFMUState";
    /// `fmi3SetFMUState`.
    set_fmu_state(state: *mut c_void) => set_fmu_state, "fmi3SetFMUState";
    /// `fmi3FreeFMUState`.
    free_fmu_state(state: *mut *mut c_void) => free_fmu_state, "fmi3FreeFMUState";
    /// `fmi3SerializedFMUStateSize`.
    serialized_fmu_state_size(state: *mut c_void, size: *mut usize) => serialized_fmu_state_size, "fmi3SerializedFMUStateSize";
    /// `fmi3SerializeFMUState`: the same bytes as `fmi2SerializeFMUstate` for the same state.
    serialize_fmu_state(state: *mut c_void, bytes: *mut u8, size: usize) => serialize_fmu_state, "fmi3SerializeFMUState";
    /// `fmi3DeserializeFMUState`.
    deserialize_fmu_state(bytes: *const u8, size: usize, state: *mut *mut c_void) => deserialize_fmu_state, "fmi3DeserializeFMUState";
}

/// Any FMI 3.0 function this FMU does not support: logs and returns `fmi3Error`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn unsupported<M: Fmi3Model>(c: fmi3Instance, function: &'static str) -> fmi3Status {
    // SAFETY: forwarded contract.
    status(unsafe { super::unsupported::<M>(function, c) })
}

/// `fmi3FreeInstance`: valid in every state, and for NULL.
///
/// # Safety
/// `c` is NULL or a live pointer from `instantiate_co_simulation::<M>`; invalid afterwards.
pub unsafe fn free_instance<M: Fmi3Model>(c: fmi3Instance) {
    // SAFETY: the same instance type as FMI 2.0's; forwarded contract.
    unsafe { super::fmi2::free_instance::<M>(c) }
}
