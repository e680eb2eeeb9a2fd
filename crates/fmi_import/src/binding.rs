//! The run-time binding: the loaded binary with its 34 function pointers ([`Library`]) and one
//! live `fmi2Component` ([`RawInstance`]). All of the importer's FFI calls are here; each method
//! upholds the pointer contracts of one FMI function and returns the raw `fmi2Status`. Mapping
//! statuses to results and the lifecycle rules live in the safe layer above (`instance.rs`).

#![allow(unsafe_code)]

use std::ffi::{c_void, CString};
use std::path::Path;
use std::ptr::{null, null_mut, NonNull};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use fmi_ffi::fmi2 as ffi;
use fmi_ffi::fmi2::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2FMUstate, fmi2False, fmi2Integer, fmi2Real, fmi2Status,
    fmi2StatusKind, fmi2String, fmi2True, fmi2Type,
};

use crate::error::{Fmi2Error, Result};
use crate::symbols::{copy_fmu_string, InstanceCore, PendingInstance};

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

crate::function_table! {
    /// The 34 common and Co-Simulation functions, resolved when the library is loaded.
    pub(crate) struct Functions {
        get_types_platform: ffi::fmi2GetTypesPlatformTYPE = "fmi2GetTypesPlatform",
        get_version: ffi::fmi2GetVersionTYPE = "fmi2GetVersion",
        set_debug_logging: ffi::fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging",
        instantiate: ffi::fmi2InstantiateTYPE = "fmi2Instantiate",
        free_instance: ffi::fmi2FreeInstanceTYPE = "fmi2FreeInstance",
        setup_experiment: ffi::fmi2SetupExperimentTYPE = "fmi2SetupExperiment",
        enter_initialization_mode: ffi::fmi2EnterInitializationModeTYPE = "fmi2EnterInitializationMode",
        exit_initialization_mode: ffi::fmi2ExitInitializationModeTYPE = "fmi2ExitInitializationMode",
        terminate: ffi::fmi2TerminateTYPE = "fmi2Terminate",
        reset: ffi::fmi2ResetTYPE = "fmi2Reset",
        get_real: ffi::fmi2GetRealTYPE = "fmi2GetReal",
        get_integer: ffi::fmi2GetIntegerTYPE = "fmi2GetInteger",
        get_boolean: ffi::fmi2GetBooleanTYPE = "fmi2GetBoolean",
        get_string: ffi::fmi2GetStringTYPE = "fmi2GetString",
        set_real: ffi::fmi2SetRealTYPE = "fmi2SetReal",
        set_integer: ffi::fmi2SetIntegerTYPE = "fmi2SetInteger",
        set_boolean: ffi::fmi2SetBooleanTYPE = "fmi2SetBoolean",
        set_string: ffi::fmi2SetStringTYPE = "fmi2SetString",
        get_fmu_state: ffi::fmi2GetFMUstateTYPE = "fmi2GetFMUstate",
        set_fmu_state: ffi::fmi2SetFMUstateTYPE = "fmi2SetFMUstate",
        free_fmu_state: ffi::fmi2FreeFMUstateTYPE = "fmi2FreeFMUstate",
        serialized_fmu_state_size: ffi::fmi2SerializedFMUstateSizeTYPE = "fmi2SerializedFMUstateSize",
        serialize_fmu_state: ffi::fmi2SerializeFMUstateTYPE = "fmi2SerializeFMUstate",
        deserialize_fmu_state: ffi::fmi2DeSerializeFMUstateTYPE = "fmi2DeSerializeFMUstate",
        get_directional_derivative: ffi::fmi2GetDirectionalDerivativeTYPE = "fmi2GetDirectionalDerivative",
        set_real_input_derivatives: ffi::fmi2SetRealInputDerivativesTYPE = "fmi2SetRealInputDerivatives",
        get_real_output_derivatives: ffi::fmi2GetRealOutputDerivativesTYPE = "fmi2GetRealOutputDerivatives",
        do_step: ffi::fmi2DoStepTYPE = "fmi2DoStep",
        cancel_step: ffi::fmi2CancelStepTYPE = "fmi2CancelStep",
        get_status: ffi::fmi2GetStatusTYPE = "fmi2GetStatus",
        get_real_status: ffi::fmi2GetRealStatusTYPE = "fmi2GetRealStatus",
        get_integer_status: ffi::fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus",
        get_boolean_status: ffi::fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus",
        get_string_status: ffi::fmi2GetStringStatusTYPE = "fmi2GetStringStatus",
    }
}

/// The names of the 34 FMI 2.0 functions a Co-Simulation binary must export, all bound when an
/// FMU is loaded (the 10 Model Exchange ones are not needed).
pub const COSIMULATION_FUNCTIONS: [&str; 34] = Functions::NAMES;

/// A loaded binary with the 34 functions.
pub(crate) type Library = crate::symbols::Library<Functions>;

impl Library {
    /// Loads `path` and binds the 34 functions; `folder` is deleted after the library is
    /// unloaded.
    pub(crate) fn load(path: &Path, folder: Option<tempfile::TempDir>) -> Result<Self> {
        // The required names come from fmi_ffi's one table of FMI 2.0 names; the typed binding
        // then resolves the same 34 (a unit test keeps the two lists equal).
        Self::open_co_simulation(path, folder, &ffi::FUNCTION_NAMES, Functions::resolve)
    }
}

/// Identifies instances so that an `FmuState` cannot be used with another one.
static NEXT_INSTANCE_ID: AtomicU64 = AtomicU64::new(1);

/// What `fmi2Instantiate` needs.
pub(crate) struct InstantiateArgs<'a> {
    pub(crate) name: &'a str,
    pub(crate) guid: &'a str,
    pub(crate) resource_uri: &'a str,
    pub(crate) visible: bool,
    pub(crate) logging_on: bool,
}

/// One live `fmi2Component`, with everything the FMU may point into while it lives.
///
/// Invariant: `component` came from `fmi2Instantiate` of `library` and is freed only in `Drop`.
/// Drop frees the saved FMU states, then the instance; then the callbacks, the sink and the
/// strings go (declaration order), and last the `Arc<Library>`.
pub(crate) struct RawInstance {
    component: NonNull<c_void>,
    /// Saved FMU states; NULL marks a free slot.
    states: Vec<fmi2FMUstate>,
    _callbacks: Box<fmi2CallbackFunctions>,
    /// The id, the sink and the instance name, GUID and resource URI, kept for the instance's
    /// lifetime.
    core: InstanceCore,
    library: Arc<Library>,
}

// SAFETY: the component is only used through `&mut self` (one call at a time), which is what
// FMI 2.0 asks of the importer; moving it to another thread between calls is allowed and done by
// common masters (libcosim's worker threads). The sink is Sync (atomics and a Mutex).
unsafe impl Send for RawInstance {}

impl std::fmt::Debug for RawInstance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RawInstance")
            .field("name", &self.core.name())
            .field("id", &self.core.id())
            .field(
                "saved_states",
                &self.states.iter().filter(|s| !s.is_null()).count(),
            )
            .finish_non_exhaustive()
    }
}

fn same_length(function: &'static str, references: usize, values: usize) -> Result<()> {
    if references == values {
        Ok(())
    } else {
        Err(Fmi2Error::LengthMismatch {
            function,
            references,
            values,
        })
    }
}

impl RawInstance {
    /// `fmi2Instantiate` as Co-Simulation.
    pub(crate) fn instantiate(library: &Arc<Library>, args: &InstantiateArgs<'_>) -> Result<Self> {
        let pending = PendingInstance::new([
            ("instance name", args.name),
            ("GUID", args.guid),
            ("resource URI", args.resource_uri),
        ])?;
        let (strings, callbacks) = (&pending.strings, Box::new(pending.sink.callbacks()));
        // SAFETY: the strings are NUL-terminated; `callbacks` and the sink it points to are
        // boxed and owned by the returned instance (or dropped right here on failure, after the
        // FMU returned NULL and so holds no instance that could use them).
        let component = unsafe {
            (library.functions.instantiate)(
                strings[0].as_ptr(),
                fmi2Type::CoSimulation,
                strings[1].as_ptr(),
                strings[2].as_ptr(),
                &*callbacks,
                boolean(args.visible),
                boolean(args.logging_on),
            )
        };
        let (component, core) = pending.finish(component, &NEXT_INSTANCE_ID)?;
        Ok(Self {
            component,
            states: Vec::new(),
            _callbacks: callbacks,
            core,
            library: Arc::clone(library),
        })
    }

    fn c(&self) -> ffi::fmi2Component {
        self.component.as_ptr()
    }

    fn f(&self) -> &Functions {
        &self.library.functions
    }

    pub(crate) fn library(&self) -> &Library {
        &self.library
    }

    /// The id, the log sink and the instance name.
    pub(crate) fn core(&self) -> &InstanceCore {
        &self.core
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[CString]) -> fmi2Status {
        let pointers: Vec<fmi2String> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live component; `pointers` holds `len` NUL-terminated strings that outlive the call.
        unsafe {
            (self.f().set_debug_logging)(self.c(), boolean(on), pointers.len(), pointers.as_ptr())
        }
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> fmi2Status {
        // SAFETY: live component; scalar arguments only.
        unsafe {
            (self.f().setup_experiment)(
                self.c(),
                boolean(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                boolean(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        }
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { (self.f().enter_initialization_mode)(self.c()) }
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { (self.f().exit_initialization_mode)(self.c()) }
    }

    pub(crate) fn terminate(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { (self.f().terminate)(self.c()) }
    }

    pub(crate) fn reset(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { (self.f().reset)(self.c()) }
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], values: &mut [fmi2Real]) -> Result<fmi2Status> {
        same_length("fmi2GetReal", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe { (self.f().get_real)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) })
    }

    pub(crate) fn get_integer(
        &mut self,
        vrs: &[u32],
        values: &mut [fmi2Integer],
    ) -> Result<fmi2Status> {
        same_length("fmi2GetInteger", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe {
            (self.f().get_integer)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        })
    }

    pub(crate) fn get_boolean(
        &mut self,
        vrs: &[u32],
        values: &mut [fmi2Boolean],
    ) -> Result<fmi2Status> {
        same_length("fmi2GetBoolean", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe {
            (self.f().get_boolean)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        })
    }

    /// `fmi2GetString`; the strings are copied into `values` before any other call.
    pub(crate) fn get_string(&mut self, vrs: &[u32], values: &mut [String]) -> Result<fmi2Status> {
        same_length("fmi2GetString", vrs.len(), values.len())?;
        let mut pointers: Vec<fmi2String> = vec![null(); vrs.len()];
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        let status = unsafe {
            (self.f().get_string)(self.c(), vrs.as_ptr(), vrs.len(), pointers.as_mut_ptr())
        };
        if status <= fmi2Status::Warning {
            for (value, &p) in values.iter_mut().zip(&pointers) {
                // SAFETY: the FMU's strings stay valid until the next call on this instance;
                // they are copied now.
                *value = unsafe { copy_fmu_string(p) }.unwrap_or_default();
            }
        }
        Ok(status)
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[fmi2Real]) -> Result<fmi2Status> {
        same_length("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe { (self.f().set_real)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub(crate) fn set_integer(
        &mut self,
        vrs: &[u32],
        values: &[fmi2Integer],
    ) -> Result<fmi2Status> {
        same_length("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe { (self.f().set_integer)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub(crate) fn set_boolean(
        &mut self,
        vrs: &[u32],
        values: &[fmi2Boolean],
    ) -> Result<fmi2Status> {
        same_length("fmi2SetBoolean", vrs.len(), values.len())?;
        // SAFETY: live component; both buffers hold `vrs.len()` elements.
        Ok(unsafe { (self.f().set_boolean)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> Result<fmi2Status> {
        same_length("fmi2SetString", vrs.len(), values.len())?;
        let pointers: Vec<fmi2String> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: live component; both buffers hold `vrs.len()` elements; the strings outlive the call.
        Ok(unsafe { (self.f().set_string)(self.c(), vrs.as_ptr(), vrs.len(), pointers.as_ptr()) })
    }

    pub(crate) fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[fmi2Real],
        dv_unknown: &mut [fmi2Real],
    ) -> Result<fmi2Status> {
        same_length("fmi2GetDirectionalDerivative", knowns.len(), dv_known.len())?;
        same_length(
            "fmi2GetDirectionalDerivative",
            unknowns.len(),
            dv_unknown.len(),
        )?;
        // SAFETY: live component; each pointer/length pair matches.
        Ok(unsafe {
            (self.f().get_directional_derivative)(
                self.c(),
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        })
    }

    pub(crate) fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[fmi2Integer],
        values: &[fmi2Real],
    ) -> Result<fmi2Status> {
        same_length("fmi2SetRealInputDerivatives", vrs.len(), orders.len())?;
        same_length("fmi2SetRealInputDerivatives", vrs.len(), values.len())?;
        // SAFETY: live component; the three buffers hold `vrs.len()` elements.
        Ok(unsafe {
            (self.f().set_real_input_derivatives)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    }

    pub(crate) fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[fmi2Integer],
        values: &mut [fmi2Real],
    ) -> Result<fmi2Status> {
        same_length("fmi2GetRealOutputDerivatives", vrs.len(), orders.len())?;
        same_length("fmi2GetRealOutputDerivatives", vrs.len(), values.len())?;
        // SAFETY: live component; the three buffers hold `vrs.len()` elements.
        Ok(unsafe {
            (self.f().get_real_output_derivatives)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        })
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> fmi2Status {
        // SAFETY: live component; scalar arguments only.
        unsafe { (self.f().do_step)(self.c(), t, h, boolean(no_set_prior)) }
    }

    pub(crate) fn cancel_step(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { (self.f().cancel_step)(self.c()) }
    }

    pub(crate) fn get_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut value = fmi2Status::OK;
        // SAFETY: live component; `value` is writable.
        let status = unsafe { (self.f().get_status)(self.c(), kind, &mut value) };
        (status, value)
    }

    pub(crate) fn get_real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut value = 0.0;
        // SAFETY: live component; `value` is writable.
        let status = unsafe { (self.f().get_real_status)(self.c(), kind, &mut value) };
        (status, value)
    }

    pub(crate) fn get_integer_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut value = 0;
        // SAFETY: live component; `value` is writable.
        let status = unsafe { (self.f().get_integer_status)(self.c(), kind, &mut value) };
        (status, value)
    }

    pub(crate) fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, bool) {
        let mut value = fmi2False;
        // SAFETY: live component; `value` is writable.
        let status = unsafe { (self.f().get_boolean_status)(self.c(), kind, &mut value) };
        (status, value != fmi2False)
    }

    pub(crate) fn get_string_status(
        &mut self,
        kind: fmi2StatusKind,
    ) -> (fmi2Status, Option<String>) {
        let mut value: fmi2String = null();
        // SAFETY: live component; `value` is writable.
        let status = unsafe { (self.f().get_string_status)(self.c(), kind, &mut value) };
        // SAFETY: NULL or a string the FMU keeps valid at least until the next call; copied now.
        (status, unsafe { copy_fmu_string(value) })
    }

    // ----- FMU states, kept in slots owned by this instance ------------------------------------

    fn state(&self, slot: usize) -> Result<fmi2FMUstate> {
        match self.states.get(slot) {
            Some(s) if !s.is_null() => Ok(*s),
            _ => Err(Fmi2Error::ForeignFmuState),
        }
    }

    fn store(&mut self, state: fmi2FMUstate) -> usize {
        if let Some(i) = self.states.iter().position(|s| s.is_null()) {
            self.states[i] = state;
            i
        } else {
            self.states.push(state);
            self.states.len() - 1
        }
    }

    /// `fmi2GetFMUstate` into a new slot (`slot = None`) or over the state in `slot`. Returns
    /// the slot if the FMU returned a state (even with a failing status, so that it is freed).
    pub(crate) fn get_fmu_state(
        &mut self,
        slot: Option<usize>,
    ) -> Result<(fmi2Status, Option<usize>)> {
        let mut state = match slot {
            Some(i) => self.state(i)?,
            None => null_mut(),
        };
        // SAFETY: live component; `state` is NULL or a state this instance got from the FMU.
        let status = unsafe { (self.f().get_fmu_state)(self.c(), &mut state) };
        let slot = match (slot, state.is_null()) {
            (Some(i), _) => {
                self.states[i] = state;
                (!state.is_null()).then_some(i)
            }
            (None, false) => Some(self.store(state)),
            (None, true) => None,
        };
        Ok((status, slot))
    }

    pub(crate) fn set_fmu_state(&mut self, slot: usize) -> Result<fmi2Status> {
        let state = self.state(slot)?;
        // SAFETY: live component; `state` is a live state of this instance.
        Ok(unsafe { (self.f().set_fmu_state)(self.c(), state) })
    }

    /// `fmi2FreeFMUstate`; the slot is released whatever the status.
    pub(crate) fn free_fmu_state(&mut self, slot: usize) -> Result<fmi2Status> {
        let mut state = self.state(slot)?;
        // SAFETY: live component; `state` is a live state of this instance, freed once (the
        // slot is cleared below).
        let status = unsafe { (self.f().free_fmu_state)(self.c(), &mut state) };
        self.states[slot] = null_mut();
        Ok(status)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate` into `out` (resized).
    pub(crate) fn serialize_fmu_state(
        &mut self,
        slot: usize,
        out: &mut Vec<u8>,
    ) -> Result<(&'static str, fmi2Status)> {
        let state = self.state(slot)?;
        let mut size = 0usize;
        // SAFETY: live component and state; `size` is writable.
        let status = unsafe { (self.f().serialized_fmu_state_size)(self.c(), state, &mut size) };
        if status > fmi2Status::Warning {
            return Ok(("fmi2SerializedFMUstateSize", status));
        }
        out.clear();
        out.resize(size, 0);
        // SAFETY: live component and state; `out` has `size` writable bytes (u8 and c_char
        // have the same layout).
        let status = unsafe {
            (self.f().serialize_fmu_state)(self.c(), state, out.as_mut_ptr().cast(), size)
        };
        Ok(("fmi2SerializeFMUstate", status))
    }

    /// `fmi2DeSerializeFMUstate` into a new slot.
    pub(crate) fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> (fmi2Status, Option<usize>) {
        let mut state: fmi2FMUstate = null_mut();
        // SAFETY: live component; `bytes` has `len` readable bytes; `state` is a NULL slot.
        let status = unsafe {
            (self.f().deserialize_fmu_state)(
                self.c(),
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        };
        let slot = (!state.is_null()).then(|| self.store(state));
        (status, slot)
    }
}

impl Drop for RawInstance {
    fn drop(&mut self) {
        if self.library.is_fatal() {
            // After fmi2Fatal no function may be called, not even the free functions: leak.
            return;
        }
        for i in 0..self.states.len() {
            let mut state = self.states[i];
            if !state.is_null() {
                // SAFETY: live component; each non-NULL slot is a live state, freed once.
                let _status = unsafe { (self.f().free_fmu_state)(self.c(), &mut state) };
                self.states[i] = null_mut();
            }
        }
        // SAFETY: live component, freed exactly once; callbacks and sink are still alive
        // during the call (fields drop after this body).
        unsafe { (self.f().free_instance)(self.c()) };
        self.library.instantiated.store(false, Ordering::Release);
    }
}

#[cfg(test)]
mod tests {
    use fmi_ffi::{names_of, Interface};

    use super::*;

    /// The typed binding's names are exactly fmi_ffi's common + Co-Simulation FMI 2.0 names.
    #[test]
    fn the_bound_functions_are_the_tables_co_simulation_functions() {
        let table: Vec<&str> = names_of(&ffi::FUNCTION_NAMES, Interface::Common)
            .chain(names_of(&ffi::FUNCTION_NAMES, Interface::CoSimulation))
            .collect();
        assert_eq!(table, COSIMULATION_FUNCTIONS);
    }
}
