//! The bodies of the 44 `fmi2*` functions, generic over the model. `export_fmi2!` emits the
//! `extern "C"` symbols that forward here.
//!
//! Every function: checks its pointers for NULL, checks the call sequence against the state masks,
//! runs the model inside `catch_unwind` (a panic becomes `fmi2Error` and a log line), logs errors
//! and escalates the state (Error → Terminated, Fatal → Fatal). All state lives in the instance
//! behind `fmi2Component`; there are no globals.

#![allow(unsafe_code, clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_ffi::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2True, fmi2Type,
    fmi2ValueReference,
};

use super::{copy_string, for_each_run, input, ok, output, with_instance, Instance};
use crate::error::FmuError;
use crate::logger::{Callback, Logger};
use crate::model::{CoSimulationModel, FmiVersion, InstantiationContext};
use crate::state::{mask, ModelState};
use crate::uri::resource_folder;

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
            callbacks.and_then(|f| f.logger).map(Callback::Fmi2),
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
        if !M::GUID_FROM_RESOURCES && guid.as_deref() != Some(expected.as_str()) {
            logger.error(&format!(
                "fmi2Instantiate: wrong GUID {:?}, this binary is {expected}: the modelDescription.xml and the binary do not belong together",
                guid.unwrap_or_default()
            ));
            return std::ptr::null_mut();
        }
        let context = InstantiationContext {
            instance_name: name,
            resource_folder: location.as_deref().and_then(resource_folder),
            guid,
            fmi_version: FmiVersion::Fmi2,
        };
        super::new_instance::<M>("fmi2Instantiate", logger, &context)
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
        super::set_debug_logging::<M>(
            "fmi2SetDebugLogging",
            c,
            logging_on != fmi2False,
            n,
            categories,
        )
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
                super::experiment(
                    &mut inst.model,
                    start_time,
                    (stop_time_defined != fmi2False).then_some(stop_time),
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
    unsafe { super::exit_initialization_mode::<M>("fmi2ExitInitializationMode", c) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn terminate<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { super::terminate::<M>("fmi2Terminate", c) }
}

/// `fmi2Reset`.
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time).
pub unsafe fn reset<M: CoSimulationModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { super::reset::<M>("fmi2Reset", c) }
}

/// A scalar Get (`get`) or Set (`set`) of `fmi2Integer`/`fmi2Boolean`: the guard, the two
/// arrays, then the model's `method` per reference, the value converted by `convert`.
macro_rules! scalar_access {
    (@each get, $model:expr, $state:expr, $vrs:ident, $values:ident, $method:ident, $convert:expr) => {
        for (v, slot) in $vrs.iter().zip($values.iter_mut()) {
            *slot = $convert($model.$method(*v)?);
        }
    };
    (@each set, $model:expr, $state:expr, $vrs:ident, $values:ident, $method:ident, $convert:expr) => {
        for (v, x) in $vrs.iter().zip($values) {
            $model.$method($state, *v, $convert(*x))?;
        }
    };
    ($(#[$doc:meta])* $dir:ident $name:ident, $c_name:literal, $allowed:expr,
     $slice:ident: $ptr:ty, $method:ident, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` and `value` point to `n` elements.
        pub unsafe fn $name<M: CoSimulationModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: $ptr,
        ) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance::<M>(c, $c_name, $allowed, |inst| {
                    // SAFETY: forwarded contract: `n` readable references, `n` values.
                    let (vrs, values) = (input(vr, n, "vr")?, $slice(value, n, "value")?);
                    scalar_access!(@each $dir, inst.model, inst.state, vrs, values, $method, $convert);
                    ok()
                })
            }
        }
    };
}

/// `fmi2GetReal`: the references in runs of consecutive ones (a joint vector is one run).
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` and `value` point to `n` elements.
pub unsafe fn get_real<M: CoSimulationModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2GetReal", mask::GET, |inst| {
            // SAFETY: forwarded contract: `n` readable references, `n` writable values.
            let (vrs, out) = (input(vr, n, "vr")?, output(value, n, "value")?);
            for_each_run(vrs, |first, run| {
                inst.model.get_real_run(first, &mut out[run])
            })?;
            ok()
        })
    }
}

/// `fmi2SetReal`: the references in runs of consecutive ones (a joint vector is one run).
///
/// # Safety
/// See `with_instance` (c is NULL or a live instance of this model, one thread at a time); `vr` and `value` point to `n` elements.
pub unsafe fn set_real<M: CoSimulationModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetReal", mask::SET, |inst| {
            // SAFETY: forwarded contract: `n` readable references and values.
            let (vrs, values) = (input(vr, n, "vr")?, input(value, n, "value")?);
            let state = inst.state;
            for_each_run(vrs, |first, run| {
                inst.model.set_real_run(state, first, &values[run])
            })?;
            ok()
        })
    }
}

scalar_access!(/// `fmi2GetInteger`.
    get get_integer, "fmi2GetInteger", mask::GET, output: *mut fmi2Integer, get_integer, |x: i32| x);
scalar_access!(/// `fmi2GetBoolean`.
    get get_boolean, "fmi2GetBoolean", mask::GET, output: *mut fmi2Boolean, get_boolean, |x: bool| if x { fmi2True } else { fmi2False });
scalar_access!(/// `fmi2SetInteger`.
    set set_integer, "fmi2SetInteger", mask::SET, input: *const fmi2Integer, set_integer, |x: i32| x);
scalar_access!(/// `fmi2SetBoolean`.
    set set_boolean, "fmi2SetBoolean", mask::SET, input: *const fmi2Boolean, set_boolean, |x: fmi2Boolean| x != fmi2False);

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
    unsafe { no_string_variables::<M>(c, "fmi2GetString", mask::GET, vr, n) }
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
    unsafe { no_string_variables::<M>(c, "fmi2SetString", mask::SET, vr, n) }
}

/// `fmi2GetString` and `fmi2SetString` (`function`, in the states `allowed`): OK for no
/// references, else `fmi2Error` naming the first one.
///
/// # Safety
/// See `with_instance`; `vr` points to `n` references.
unsafe fn no_string_variables<M: CoSimulationModel>(
    c: fmi2Component,
    function: &'static str,
    allowed: ModelState,
    vr: *const fmi2ValueReference,
    n: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, allowed, |_| {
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
            match super::step(
                &mut inst.model,
                current_communication_point,
                communication_step_size,
            ) {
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
    // SAFETY: forwarded contract.
    unsafe { super::unsupported::<M>(function, c) }
}

macro_rules! fmu_state_functions {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $t:ty),*) => $c_name:literal;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the shared function in [`super`]: `c` is NULL or a live instance of this model,
        /// one thread at a time; the pointers are valid as FMI 2.0 describes.
        pub unsafe fn $name<M: CoSimulationModel>(c: fmi2Component, $($arg: $t),*) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { super::$name::<M>($c_name, c, $($arg),*) }
        }
    )*};
}

fmu_state_functions! {
    /// `fmi2GetFMUstate`.
    get_fmu_state(state: *mut fmi2FMUstate) => "fmi2GetFMUstate";
    /// `fmi2SetFMUstate`.
    set_fmu_state(state: fmi2FMUstate) => "fmi2SetFMUstate";
    /// `fmi2FreeFMUstate`.
    free_fmu_state(state: *mut fmi2FMUstate) => "fmi2FreeFMUstate";
    /// `fmi2SerializedFMUstateSize`.
    serialized_fmu_state_size(state: fmi2FMUstate, size: *mut usize) => "fmi2SerializedFMUstateSize";
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// See the shared function in [`super`]; `bytes` points to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract; `fmi2Byte` (char) and `u8` have the same layout.
    unsafe {
        super::serialize_fmu_state::<M>("fmi2SerializeFMUstate", c, state, bytes.cast(), size)
    }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// See the shared function in [`super`]; `bytes` points to `size` readable bytes.
pub unsafe fn deserialize_fmu_state<M: CoSimulationModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract; `fmi2Byte` (char) and `u8` have the same layout.
    unsafe {
        super::deserialize_fmu_state::<M>("fmi2DeSerializeFMUstate", c, bytes.cast(), size, state)
    }
}
