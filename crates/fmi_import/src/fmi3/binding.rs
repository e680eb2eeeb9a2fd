//! The FMI 3.0 run-time binding: the loaded binary with its function pointers ([`Library3`]) and
//! one live `fmi3Instance` ([`RawInstance3`]). Every FFI call of the 3.0 importer is here; each
//! method upholds the pointer contracts of one function and returns the raw `fmi3Status`.
//! The logger is FMI 3.0's non-variadic callback, a plain Rust `extern "C"` function: no C shim.

#![allow(unsafe_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::ptr::{null, null_mut, NonNull};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use fmi_ffi::fmi3 as ffi;
use fmi_ffi::fmi3::{fmi3FMUState, fmi3InstanceEnvironment, fmi3Status, fmi3String};

use crate::error::Result;
use crate::logger::LogSink;
use crate::symbols::{InstanceCore, PendingInstance};

crate::function_table! {
    /// The functions this importer calls, resolved when the library is loaded.
    pub(crate) struct Functions {
        get_version: ffi::fmi3GetVersionTYPE = "fmi3GetVersion",
        set_debug_logging: ffi::fmi3SetDebugLoggingTYPE = "fmi3SetDebugLogging",
        instantiate: ffi::fmi3InstantiateCoSimulationTYPE = "fmi3InstantiateCoSimulation",
        free_instance: ffi::fmi3FreeInstanceTYPE = "fmi3FreeInstance",
        enter_initialization_mode: ffi::fmi3EnterInitializationModeTYPE = "fmi3EnterInitializationMode",
        exit_initialization_mode: ffi::fmi3ExitInitializationModeTYPE = "fmi3ExitInitializationMode",
        terminate: ffi::fmi3TerminateTYPE = "fmi3Terminate",
        reset: ffi::fmi3ResetTYPE = "fmi3Reset",
        get_float32: ffi::fmi3GetFloat32TYPE = "fmi3GetFloat32",
        get_float64: ffi::fmi3GetFloat64TYPE = "fmi3GetFloat64",
        get_int8: ffi::fmi3GetInt8TYPE = "fmi3GetInt8",
        get_uint8: ffi::fmi3GetUInt8TYPE = "fmi3GetUInt8",
        get_int16: ffi::fmi3GetInt16TYPE = "fmi3GetInt16",
        get_uint16: ffi::fmi3GetUInt16TYPE = "fmi3GetUInt16",
        get_int32: ffi::fmi3GetInt32TYPE = "fmi3GetInt32",
        get_uint32: ffi::fmi3GetUInt32TYPE = "fmi3GetUInt32",
        get_int64: ffi::fmi3GetInt64TYPE = "fmi3GetInt64",
        get_uint64: ffi::fmi3GetUInt64TYPE = "fmi3GetUInt64",
        get_boolean: ffi::fmi3GetBooleanTYPE = "fmi3GetBoolean",
        get_string: ffi::fmi3GetStringTYPE = "fmi3GetString",
        get_binary: ffi::fmi3GetBinaryTYPE = "fmi3GetBinary",
        set_float32: ffi::fmi3SetFloat32TYPE = "fmi3SetFloat32",
        set_float64: ffi::fmi3SetFloat64TYPE = "fmi3SetFloat64",
        set_int8: ffi::fmi3SetInt8TYPE = "fmi3SetInt8",
        set_uint8: ffi::fmi3SetUInt8TYPE = "fmi3SetUInt8",
        set_int16: ffi::fmi3SetInt16TYPE = "fmi3SetInt16",
        set_uint16: ffi::fmi3SetUInt16TYPE = "fmi3SetUInt16",
        set_int32: ffi::fmi3SetInt32TYPE = "fmi3SetInt32",
        set_uint32: ffi::fmi3SetUInt32TYPE = "fmi3SetUInt32",
        set_int64: ffi::fmi3SetInt64TYPE = "fmi3SetInt64",
        set_uint64: ffi::fmi3SetUInt64TYPE = "fmi3SetUInt64",
        set_boolean: ffi::fmi3SetBooleanTYPE = "fmi3SetBoolean",
        set_string: ffi::fmi3SetStringTYPE = "fmi3SetString",
        set_binary: ffi::fmi3SetBinaryTYPE = "fmi3SetBinary",
        get_fmu_state: ffi::fmi3GetFMUStateTYPE = "fmi3GetFMUState",
        set_fmu_state: ffi::fmi3SetFMUStateTYPE = "fmi3SetFMUState",
        free_fmu_state: ffi::fmi3FreeFMUStateTYPE = "fmi3FreeFMUState",
        serialized_fmu_state_size: ffi::fmi3SerializedFMUStateSizeTYPE = "fmi3SerializedFMUStateSize",
        serialize_fmu_state: ffi::fmi3SerializeFMUStateTYPE = "fmi3SerializeFMUState",
        deserialize_fmu_state: ffi::fmi3DeserializeFMUStateTYPE = "fmi3DeserializeFMUState",
        do_step: ffi::fmi3DoStepTYPE = "fmi3DoStep",
    }
}

/// A loaded binary with the FMI 3.0 functions this importer calls.
pub(crate) type Library3 = crate::symbols::Library<Functions>;

impl Library3 {
    /// Loads `path` and checks that it exports every common and Co-Simulation function of
    /// `fmi_ffi::fmi3::FUNCTION_NAMES` (the error lists all missing ones), then binds those
    /// this importer calls.
    pub(crate) fn load(path: &Path, folder: Option<tempfile::TempDir>) -> Result<Self> {
        Self::open_co_simulation(path, folder, &ffi::FUNCTION_NAMES, Functions::resolve)
    }
}

/// The FMI 3.0 logger: forwards to the instance's [`LogSink`] (`instanceEnvironment`).
///
/// # Safety
/// `env` is the sink handed to `fmi3InstantiateCoSimulation` (live while the instance is);
/// `category` and `message` are NULL or NUL-terminated and valid during the call.
unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let _ignored = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: `env` is the boxed sink owned by the instance, dropped after fmi3FreeInstance.
        let sink = unsafe { &*env.cast::<LogSink>() };
        // SAFETY: per the function's contract.
        unsafe { sink.push_c(status.0, category, message) };
    }));
}

static NEXT_INSTANCE_ID: AtomicU64 = AtomicU64::new(1);

/// What `fmi3InstantiateCoSimulation` needs.
pub(crate) struct InstantiateArgs3<'a> {
    pub(crate) name: &'a str,
    pub(crate) token: &'a str,
    pub(crate) resource_path: &'a str,
    pub(crate) visible: bool,
    pub(crate) logging_on: bool,
}

/// The out-arguments of `fmi3DoStep`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepResult {
    /// `eventHandlingNeeded` (only with event mode, which this importer does not request).
    pub event_handling_needed: bool,
    /// `terminateSimulation`: the FMU asks the master to stop.
    pub terminate_simulation: bool,
    /// `earlyReturn`: the step ended before its end (never requested by this importer).
    pub early_return: bool,
    /// `lastSuccessfulTime` (s).
    pub last_successful_time_s: f64,
}

/// One live `fmi3Instance`. Invariant: `instance` came from `fmi3InstantiateCoSimulation` of
/// `library` and is freed only in `Drop`, after the saved FMU states.
pub(crate) struct RawInstance3 {
    instance: NonNull<c_void>,
    pub(crate) states: Vec<fmi3FMUState>,
    /// The id, the sink and the instance name, token and resource path.
    core: InstanceCore,
    library: Arc<Library3>,
}

// SAFETY: the instance is used through `&mut self` only (one call at a time), as FMI 3.0 asks;
// moving it between threads between calls is allowed. The sink is Sync.
unsafe impl Send for RawInstance3 {}

impl std::fmt::Debug for RawInstance3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RawInstance3")
            .field("name", &self.core.name())
            .field("id", &self.core.id())
            .finish_non_exhaustive()
    }
}

macro_rules! get_set {
    ($($get:ident, $set:ident: $t:ty;)*) => {
        $(
            /// `fmi3Get<Type>`: `values` holds every element of every referenced variable.
            pub(crate) fn $get(&mut self, vrs: &[u32], values: &mut [$t]) -> fmi3Status {
                // SAFETY: live instance; `vrs` and `values` are valid for their lengths, which
                // are passed, so the FMU writes at most `values.len()` elements.
                unsafe {
                    (self.library.functions.$get)(
                        self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len(),
                    )
                }
            }

            /// `fmi3Set<Type>`.
            pub(crate) fn $set(&mut self, vrs: &[u32], values: &[$t]) -> fmi3Status {
                // SAFETY: as for the getter; the FMU only reads.
                unsafe {
                    (self.library.functions.$set)(
                        self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len(),
                    )
                }
            }
        )*
    };
}

impl RawInstance3 {
    pub(crate) fn instantiate(
        library: &Arc<Library3>,
        args: &InstantiateArgs3<'_>,
    ) -> Result<Self> {
        let pending = PendingInstance::new([
            ("instance name", args.name),
            ("instantiation token", args.token),
            ("resource path", args.resource_path),
        ])?;
        let strings = &pending.strings;
        let env: fmi3InstanceEnvironment = std::ptr::from_ref(&*pending.sink).cast_mut().cast();
        // SAFETY: NUL-terminated strings and the boxed sink are owned by the returned instance
        // (or dropped here after the FMU returned NULL); no event mode, no early return, no
        // intermediate variables: the importer runs plain fixed communication steps.
        let instance = unsafe {
            (library.functions.instantiate)(
                strings[0].as_ptr(),
                strings[1].as_ptr(),
                strings[2].as_ptr(),
                args.visible,
                args.logging_on,
                false,
                false,
                null(),
                0,
                env,
                Some(log_message),
                None,
            )
        };
        let (instance, core) = pending.finish(instance, &NEXT_INSTANCE_ID)?;
        Ok(Self {
            instance,
            states: Vec::new(),
            core,
            library: Arc::clone(library),
        })
    }

    fn c(&self) -> ffi::fmi3Instance {
        self.instance.as_ptr()
    }

    pub(crate) fn library(&self) -> &Library3 {
        &self.library
    }

    /// The id, the log sink and the instance name.
    pub(crate) fn core(&self) -> &InstanceCore {
        &self.core
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[CString]) -> fmi3Status {
        let pointers: Vec<fmi3String> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `pointers` holds `len` NUL-terminated strings alive during the call.
        unsafe {
            (self.library.functions.set_debug_logging)(
                self.c(),
                on,
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    pub(crate) fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_s: f64,
        stop_s: Option<f64>,
    ) -> fmi3Status {
        // SAFETY: live instance, plain values.
        unsafe {
            (self.library.functions.enter_initialization_mode)(
                self.c(),
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start_s,
                stop_s.is_some(),
                stop_s.unwrap_or(0.0),
            )
        }
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.library.functions.exit_initialization_mode)(self.c()) }
    }

    pub(crate) fn terminate(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.library.functions.terminate)(self.c()) }
    }

    pub(crate) fn reset(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.library.functions.reset)(self.c()) }
    }

    get_set! {
        get_float32, set_float32: f32;
        get_float64, set_float64: f64;
        get_int8, set_int8: i8;
        get_uint8, set_uint8: u8;
        get_int16, set_int16: i16;
        get_uint16, set_uint16: u16;
        get_int32, set_int32: i32;
        get_uint32, set_uint32: u32;
        get_int64, set_int64: i64;
        get_uint64, set_uint64: u64;
        get_boolean, set_boolean: bool;
    }

    /// `fmi3GetString`, each string copied before returning.
    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> fmi3Status {
        let mut pointers: Vec<fmi3String> = vec![null(); out.len()];
        // SAFETY: live instance; `pointers` has `out.len()` slots the FMU fills.
        let status = unsafe {
            (self.library.functions.get_string)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_mut_ptr(),
                pointers.len(),
            )
        };
        for (o, p) in out.iter_mut().zip(&pointers) {
            *o = if p.is_null() {
                String::new()
            } else {
                // SAFETY: NUL-terminated, valid until the next call on the instance; copied now.
                unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned()
            };
        }
        status
    }

    /// `fmi3SetString`.
    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> fmi3Status {
        let pointers: Vec<*const c_char> = values.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; NUL-terminated strings alive during the call.
        unsafe {
            (self.library.functions.set_string)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_ptr(),
                pointers.len(),
            )
        }
    }

    /// `fmi3GetBinary`, each value copied before returning.
    pub(crate) fn get_binary(&mut self, vrs: &[u32], out: &mut [Vec<u8>]) -> fmi3Status {
        let mut sizes = vec![0_usize; out.len()];
        let mut pointers: Vec<*const u8> = vec![null(); out.len()];
        // SAFETY: live instance; `sizes` and `pointers` have `out.len()` slots.
        let status = unsafe {
            (self.library.functions.get_binary)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_mut_ptr(),
                pointers.as_mut_ptr(),
                pointers.len(),
            )
        };
        for ((o, p), n) in out.iter_mut().zip(&pointers).zip(&sizes) {
            o.clear();
            if !p.is_null() {
                // SAFETY: the FMU returned `n` readable bytes at `p`, valid until the next call.
                o.extend_from_slice(unsafe { std::slice::from_raw_parts(*p, *n) });
            }
        }
        status
    }

    /// `fmi3SetBinary`.
    pub(crate) fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> fmi3Status {
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let pointers: Vec<*const u8> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: live instance; each pointer is valid for its size during the call.
        unsafe {
            (self.library.functions.set_binary)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_ptr(),
                pointers.as_ptr(),
                pointers.len(),
            )
        }
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64, out: &mut StepResult) -> fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        // SAFETY: live instance; the four out-pointers point to locals.
        let status = unsafe {
            (self.library.functions.do_step)(
                self.c(),
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        *out = StepResult {
            event_handling_needed: event,
            terminate_simulation: terminate,
            early_return: early,
            last_successful_time_s: last,
        };
        status
    }

    /// `fmi3GetFMUState` into a new state (`None`) or over a saved one.
    pub(crate) fn get_fmu_state(&mut self, slot: Option<usize>) -> (fmi3Status, fmi3FMUState) {
        let mut state = slot.map_or(null_mut(), |s| self.states[s]);
        // SAFETY: live instance; `state` is NULL or one this instance got from the FMU.
        let status = unsafe { (self.library.functions.get_fmu_state)(self.c(), &mut state) };
        (status, state)
    }

    pub(crate) fn set_fmu_state(&mut self, slot: usize) -> fmi3Status {
        // SAFETY: live instance; a state this instance got from the FMU.
        unsafe { (self.library.functions.set_fmu_state)(self.c(), self.states[slot]) }
    }

    pub(crate) fn free_fmu_state(&mut self, slot: usize) -> fmi3Status {
        let mut state = self.states[slot];
        // SAFETY: live instance; a state this instance got from the FMU, freed once.
        let status = unsafe { (self.library.functions.free_fmu_state)(self.c(), &mut state) };
        self.states[slot] = null_mut();
        status
    }

    pub(crate) fn serialize_fmu_state(&mut self, slot: usize, out: &mut Vec<u8>) -> fmi3Status {
        let state = self.states[slot];
        let mut size = 0_usize;
        // SAFETY: live instance and state; `size` is a local.
        let status = unsafe {
            (self.library.functions.serialized_fmu_state_size)(self.c(), state, &mut size)
        };
        if status != fmi3Status::OK && status != fmi3Status::Warning {
            return status;
        }
        out.clear();
        out.resize(size, 0);
        // SAFETY: `out` has `size` writable bytes.
        unsafe {
            (self.library.functions.serialize_fmu_state)(self.c(), state, out.as_mut_ptr(), size)
        }
    }

    pub(crate) fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut state = null_mut();
        // SAFETY: live instance; `bytes` is readable for its length; NULL asks for a new state.
        let status = unsafe {
            (self.library.functions.deserialize_fmu_state)(
                self.c(),
                bytes.as_ptr(),
                bytes.len(),
                &mut state,
            )
        };
        (status, state)
    }
}

impl Drop for RawInstance3 {
    fn drop(&mut self) {
        if self.library.is_fatal() {
            // After fmi3Fatal nothing of this binary is called again, not even to free.
            return;
        }
        for slot in 0..self.states.len() {
            if !self.states[slot].is_null() {
                let _status = self.free_fmu_state(slot);
            }
        }
        // SAFETY: live instance, freed exactly once; the sink outlives this call.
        unsafe { (self.library.functions.free_instance)(self.c()) };
        self.library.instantiated.store(false, Ordering::Release);
    }
}
