//! A safe layer for exporting FMI 2.0 and FMI 3.0 Co-Simulation FMUs from Rust, from one model.
//!
//! An FMU implements [`CoSimulationModel`] (its physics and variable access, shared by both
//! versions) and [`Fmi3Model`] (FMI 3.0's token and array layout), and invokes [`export_fmi2!`]
//! (the 44 `fmi2*` C functions) and [`export_fmi3!`] (the 75 `fmi3*`) in two modules of one
//! library. The layer below them ([`entry`]: shared parts, `entry::fmi2`, `entry::fmi3`) does what
//! every FMU needs and is easy to get wrong:
//! - the state machines as data ([`ModelState`], [`mask`], [`mask3`]), after Reference-FMUs: an
//!   illegal call sequence is `fmi2Error`/`fmi3Error` plus a log line;
//! - status escalation: `fmi2Error` → Terminated, `fmi2Fatal` → unusable;
//! - `catch_unwind` around every entry point: a panic is `fmi2Error` and a log line, never an abort
//!   of the host;
//! - NULL checks on every pointer, copies of every incoming string;
//! - the logger: FMI 2.0's variadic one called with the format `"%s"`, FMI 3.0's with the message
//!   ([`Logger`]);
//! - FMU states: Get/Set/Free, and an explicit, versioned, little-endian serialization
//!   ([`StateWriter`], [`StateReader`]) that restores in another process;
//! - the resource URI parsed tolerantly ([`resource_folder`]);
//! - deterministic `.fmu` packaging ([`package`]);
//! - one variable table per FMU that writes both `modelDescription.xml` versions (GUID and
//!   instantiation token = hashes of their content; the joint vectors as FMI 3.0 arrays) and
//!   drives get/set dispatch, and the host-grid clock ([`description`]).
//!
//! There are no globals and no thread-locals: all state lives in the instance.

pub mod description;
pub mod entry;
mod error;
mod export3;
mod logger;
mod model;
pub mod package;
mod serial;
mod state;
mod uri;

pub use error::FmuError;
pub use fmi_ffi::fmi2 as ffi;
pub use fmi_ffi::fmi3 as ffi3;
pub use logger::{Logger, LOG_CATEGORIES};
pub use model::{run_vr, CoSimulationModel, Fmi3Model, FmiVersion, InstantiationContext};
pub use serial::{StateReader, StateWriter};
pub use state::{mask, mask3, ModelState};
pub use uri::resource_folder;

/// The functions [`export_fmi2!`] exports: all 44 of FMI 2.0 (common, Co-Simulation and Model
/// Exchange; the Model Exchange ones log and return `fmi2Error`).
pub const EXPORTED_FUNCTIONS: &[fmi_ffi::FunctionName] = &fmi_ffi::fmi2::FUNCTION_NAMES;

/// The functions [`export_fmi3!`] exports: all 75 of FMI 3.0 (only Co-Simulation implemented; the
/// rest log and return `fmi3Error`, the other two instantiate functions NULL).
pub const EXPORTED_FUNCTIONS_FMI3: &[fmi_ffi::FunctionName] = &fmi_ffi::fmi3::FUNCTION_NAMES;

/// Emits the 44 `fmi2*` functions of an FMI 2.0 FMU for a [`CoSimulationModel`].
///
/// Invoke it once, in a module with `#![allow(unsafe_code)]` (the symbols are `#[no_mangle]`).
/// Every body is one call into [`entry`]; the pointers' validity is the host's side of the FMI
/// contract.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        use ::std::ffi::{c_char, c_void};
        use $crate::entry::fmi2 as e;
        use $crate::ffi::{
            fmi2Boolean as Bool, fmi2Byte as Byte, fmi2CallbackFunctions as Callbacks,
            fmi2Component as Comp, fmi2FMUstate as State, fmi2Integer as Int, fmi2Real as Real,
            fmi2Status as Status, fmi2StatusKind as Kind, fmi2String as Str, fmi2Type as Type,
            fmi2ValueReference as Vr,
        };

        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
            e::get_types_platform()
        }
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const c_char {
            e::get_version()
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: Comp,
            on: Bool,
            n: usize,
            cats: *const Str,
        ) -> Status {
            unsafe { e::set_debug_logging::<$model>(c, on, n, cats) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            name: Str,
            kind: Type,
            guid: Str,
            resources: Str,
            functions: *const Callbacks,
            visible: Bool,
            logging_on: Bool,
        ) -> Comp {
            unsafe {
                e::instantiate::<$model>(
                    name, kind, guid, resources, functions, visible, logging_on,
                )
            }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: Comp) {
            unsafe { e::free_instance::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: Comp,
            tol_defined: Bool,
            tol: Real,
            start: Real,
            stop_defined: Bool,
            stop: Real,
        ) -> Status {
            unsafe { e::setup_experiment::<$model>(c, tol_defined, tol, start, stop_defined, stop) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Comp) -> Status {
            unsafe { e::enter_initialization_mode::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Comp) -> Status {
            unsafe { e::exit_initialization_mode::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(c: Comp) -> Status {
            unsafe { e::terminate::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(c: Comp) -> Status {
            unsafe { e::reset::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *mut Real,
        ) -> Status {
            unsafe { e::get_real::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *mut Int,
        ) -> Status {
            unsafe { e::get_integer::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *mut Bool,
        ) -> Status {
            unsafe { e::get_boolean::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *mut Str,
        ) -> Status {
            unsafe { e::get_string::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *const Real,
        ) -> Status {
            unsafe { e::set_real::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *const Int,
        ) -> Status {
            unsafe { e::set_integer::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *const Bool,
        ) -> Status {
            unsafe { e::set_boolean::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: Comp,
            vr: *const Vr,
            n: usize,
            v: *const Str,
        ) -> Status {
            unsafe { e::set_string::<$model>(c, vr, n, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(c: Comp, s: *mut State) -> Status {
            unsafe { e::get_fmu_state::<$model>(c, s) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(c: Comp, s: State) -> Status {
            unsafe { e::set_fmu_state::<$model>(c, s) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(c: Comp, s: *mut State) -> Status {
            unsafe { e::free_fmu_state::<$model>(c, s) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: Comp,
            s: State,
            size: *mut usize,
        ) -> Status {
            unsafe { e::serialized_fmu_state_size::<$model>(c, s, size) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: Comp,
            s: State,
            bytes: *mut Byte,
            size: usize,
        ) -> Status {
            unsafe { e::serialize_fmu_state::<$model>(c, s, bytes, size) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: Comp,
            bytes: *const Byte,
            size: usize,
            s: *mut State,
        ) -> Status {
            unsafe { e::deserialize_fmu_state::<$model>(c, bytes, size, s) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: Comp,
            _u: *const Vr,
            _nu: usize,
            _k: *const Vr,
            _nk: usize,
            _dk: *const Real,
            _du: *mut Real,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetDirectionalDerivative") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterEventMode(c: Comp) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2EnterEventMode") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Comp, _info: *mut c_void) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2NewDiscreteStates") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Comp) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2EnterContinuousTimeMode") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: Comp,
            _no_set: Bool,
            _event: *mut Bool,
            _stop: *mut Bool,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2CompletedIntegratorStep") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetTime(c: Comp, _t: Real) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2SetTime") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: Comp,
            _x: *const Real,
            _n: usize,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2SetContinuousStates") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDerivatives(c: Comp, _dx: *mut Real, _n: usize) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetDerivatives") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: Comp,
            _z: *mut Real,
            _n: usize,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetEventIndicators") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: Comp,
            _x: *mut Real,
            _n: usize,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetContinuousStates") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: Comp,
            _x: *mut Real,
            _n: usize,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetNominalsOfContinuousStates") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: Comp,
            _vr: *const Vr,
            _n: usize,
            _o: *const Int,
            _v: *const Real,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2SetRealInputDerivatives") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: Comp,
            _vr: *const Vr,
            _n: usize,
            _o: *const Int,
            _v: *mut Real,
        ) -> Status {
            unsafe { e::unsupported::<$model>(c, "fmi2GetRealOutputDerivatives") }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(c: Comp, t: Real, h: Real, no_set: Bool) -> Status {
            unsafe { e::do_step::<$model>(c, t, h, no_set) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(c: Comp) -> Status {
            unsafe { e::cancel_step::<$model>(c) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(c: Comp, k: Kind, _v: *mut Status) -> Status {
            unsafe { e::status_not_available::<$model>(c, "fmi2GetStatus", k) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(c: Comp, k: Kind, v: *mut Real) -> Status {
            unsafe { e::get_real_status::<$model>(c, k, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Comp, k: Kind, _v: *mut Int) -> Status {
            unsafe { e::status_not_available::<$model>(c, "fmi2GetIntegerStatus", k) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Comp, k: Kind, v: *mut Bool) -> Status {
            unsafe { e::get_boolean_status::<$model>(c, k, v) }
        }
        /// # Safety
        /// The host keeps the FMI 2.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(c: Comp, k: Kind, _v: *mut Str) -> Status {
            unsafe { e::status_not_available::<$model>(c, "fmi2GetStringStatus", k) }
        }
    };
}
