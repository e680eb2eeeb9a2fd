//! [`export_fmi3!`](crate::export_fmi3): the FMI 3.0 symbols.

/// Emits all 75 `fmi3*` functions of an FMI 3.0 FMU for an [`Fmi3Model`](crate::Fmi3Model)
/// ([`EXPORTED_FUNCTIONS_FMI3`](crate::EXPORTED_FUNCTIONS_FMI3)): Co-Simulation implemented; Model
/// Exchange, Scheduled Execution, events, clocks, configuration mode, dependencies and derivatives
/// log and return `fmi3Error` (the two other instantiate functions NULL). The names do not clash
/// with [`export_fmi2!`](crate::export_fmi2), so one library carries both.
///
/// Invoke it once, in a module with `#![allow(unsafe_code)]` (the symbols are `#[no_mangle]`).
/// Every body is one call into [`entry::fmi3`](crate::entry::fmi3); the pointers' validity is the
/// host's side of the FMI contract.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        use ::std::ffi::{c_char, c_int};
        use $crate::entry::fmi3 as e;
        use $crate::ffi3::{
            fmi3Boolean as Bool, fmi3ClockUpdateCallback as ClockUpdate, fmi3FMUState as State,
            fmi3Float64 as F64, fmi3Instance as Inst, fmi3InstanceEnvironment as Env,
            fmi3IntermediateUpdateCallback as Intermediate, fmi3LockPreemptionCallback as Lock,
            fmi3LogMessageCallback as Log, fmi3Status as Status, fmi3String as Str,
            fmi3UnlockPreemptionCallback as Unlock, fmi3ValueReference as Vr,
        };

        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> *const c_char {
            e::get_version()
        }
        // The functions that forward their arguments unchanged to `entry::fmi3`.
        $crate::__fmi3_forward! {
            $model;
            fmi3SetDebugLogging(on: Bool, n: usize, cats: *const Str) => set_debug_logging;
            fmi3EnterInitializationMode(tol_defined: Bool, tol: F64, start: F64, stop_defined: Bool, stop: F64) => enter_initialization_mode;
            fmi3ExitInitializationMode() => exit_initialization_mode;
            fmi3Terminate() => terminate;
            fmi3Reset() => reset;
            fmi3GetFloat64(vr: *const Vr, nvr: usize, v: *mut F64, nv: usize) => get_float64;
            fmi3SetFloat64(vr: *const Vr, nvr: usize, v: *const F64, nv: usize) => set_float64;
            fmi3GetInt32(vr: *const Vr, nvr: usize, v: *mut i32, nv: usize) => get_int32;
            fmi3SetInt32(vr: *const Vr, nvr: usize, v: *const i32, nv: usize) => set_int32;
            fmi3GetBoolean(vr: *const Vr, nvr: usize, v: *mut Bool, nv: usize) => get_boolean;
            fmi3SetBoolean(vr: *const Vr, nvr: usize, v: *const u8, nv: usize) => set_boolean;
            fmi3GetFMUState(s: *mut State) => get_fmu_state;
            fmi3SetFMUState(s: State) => set_fmu_state;
            fmi3FreeFMUState(s: *mut State) => free_fmu_state;
            fmi3SerializedFMUStateSize(s: State, size: *mut usize) => serialized_fmu_state_size;
            fmi3SerializeFMUState(s: State, bytes: *mut u8, size: usize) => serialize_fmu_state;
            fmi3DeserializeFMUState(bytes: *const u8, size: usize, s: *mut State) => deserialize_fmu_state;
            fmi3DoStep(t: F64, h: F64, no_set: Bool, event: *mut Bool, terminate: *mut Bool, early: *mut Bool, last: *mut F64) => do_step;
        }
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            name: Str,
            token: Str,
            resources: Str,
            visible: Bool,
            logging_on: Bool,
            event_mode_used: Bool,
            early_return_allowed: Bool,
            required: *const Vr,
            n_required: usize,
            env: Env,
            log: Option<Log>,
            intermediate: Option<Intermediate>,
        ) -> Inst {
            unsafe {
                e::instantiate_co_simulation::<$model>(
                    name, token, resources, visible, logging_on, event_mode_used,
                    early_return_allowed, required, n_required, env, log, intermediate,
                )
            }
        }
        // The two other interfaces: NULL and a log line.
        $crate::__fmi3_instantiate_unsupported! {
            $model;
            fmi3InstantiateModelExchange();
            fmi3InstantiateScheduledExecution(
                _clock_update: Option<ClockUpdate>,
                _lock: Option<Lock>,
                _unlock: Option<Unlock>
            );
        }
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeInstance(c: Inst) {
            unsafe { e::free_instance::<$model>(c) }
        }

        // Get/Set of the types without variables: OK for no references, else fmi3Error naming
        // the first value reference.
        $crate::__fmi3_no_variables! {
            $model;
            fmi3GetFloat32(_v: *mut f32, _nv: usize) => "Float32", true;
            fmi3SetFloat32(_v: *const f32, _nv: usize) => "Float32", false;
            fmi3GetInt8(_v: *mut i8, _nv: usize) => "Int8", true;
            fmi3SetInt8(_v: *const i8, _nv: usize) => "Int8", false;
            fmi3GetUInt8(_v: *mut u8, _nv: usize) => "UInt8", true;
            fmi3SetUInt8(_v: *const u8, _nv: usize) => "UInt8", false;
            fmi3GetInt16(_v: *mut i16, _nv: usize) => "Int16", true;
            fmi3SetInt16(_v: *const i16, _nv: usize) => "Int16", false;
            fmi3GetUInt16(_v: *mut u16, _nv: usize) => "UInt16", true;
            fmi3SetUInt16(_v: *const u16, _nv: usize) => "UInt16", false;
            fmi3GetUInt32(_v: *mut u32, _nv: usize) => "UInt32", true;
            fmi3SetUInt32(_v: *const u32, _nv: usize) => "UInt32", false;
            fmi3GetInt64(_v: *mut i64, _nv: usize) => "Int64", true;
            fmi3SetInt64(_v: *const i64, _nv: usize) => "Int64", false;
            fmi3GetUInt64(_v: *mut u64, _nv: usize) => "UInt64", true;
            fmi3SetUInt64(_v: *const u64, _nv: usize) => "UInt64", false;
            fmi3GetString(_v: *mut Str, _nv: usize) => "String", true;
            fmi3SetString(_v: *const Str, _nv: usize) => "String", false;
            fmi3GetBinary(_sizes: *mut usize, _v: *mut *const u8, _nv: usize) => "Binary", true;
            fmi3SetBinary(_sizes: *const usize, _v: *const *const u8, _nv: usize) => "Binary", false;
            fmi3GetClock(_v: *mut Bool) => "Clock", true;
            fmi3SetClock(_v: *const Bool) => "Clock", false;
        }

        // Everything outside Co-Simulation without events: fmi3Error and a log line.
        $crate::__fmi3_unsupported! {
            $model;
            fmi3GetNumberOfVariableDependencies(_vr: Vr, _n: *mut usize);
            fmi3GetVariableDependencies(_dep: Vr, _ei: *mut usize, _ind: *mut Vr, _eii: *mut usize, _kinds: *mut c_int, _n: usize);
            fmi3GetDirectionalDerivative(_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const F64, _ns: usize, _sens: *mut F64, _nsens: usize);
            fmi3GetAdjointDerivative(_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const F64, _ns: usize, _sens: *mut F64, _nsens: usize);
            fmi3EnterConfigurationMode();
            fmi3ExitConfigurationMode();
            fmi3GetIntervalDecimal(_vr: *const Vr, _n: usize, _i: *mut F64, _q: *mut c_int);
            fmi3GetIntervalFraction(_vr: *const Vr, _n: usize, _counters: *mut u64, _r: *mut u64, _q: *mut c_int);
            fmi3GetShiftDecimal(_vr: *const Vr, _n: usize, _s: *mut F64);
            fmi3GetShiftFraction(_vr: *const Vr, _n: usize, _counters: *mut u64, _r: *mut u64);
            fmi3SetIntervalDecimal(_vr: *const Vr, _n: usize, _i: *const F64);
            fmi3SetIntervalFraction(_vr: *const Vr, _n: usize, _counters: *const u64, _r: *const u64);
            fmi3SetShiftDecimal(_vr: *const Vr, _n: usize, _s: *const F64);
            fmi3SetShiftFraction(_vr: *const Vr, _n: usize, _counters: *const u64, _r: *const u64);
            fmi3EvaluateDiscreteStates();
            fmi3UpdateDiscreteStates(_a: *mut Bool, _b: *mut Bool, _nominals: *mut Bool, _d: *mut Bool, _e: *mut Bool, _t: *mut F64);
            fmi3EnterEventMode();
            fmi3EnterContinuousTimeMode();
            fmi3CompletedIntegratorStep(_no_set: Bool, _enter: *mut Bool, _term: *mut Bool);
            fmi3SetTime(_t: F64);
            fmi3SetContinuousStates(_x: *const F64, _n: usize);
            fmi3GetContinuousStateDerivatives(_dx: *mut F64, _n: usize);
            fmi3GetEventIndicators(_z: *mut F64, _n: usize);
            fmi3GetContinuousStates(_x: *mut F64, _n: usize);
            fmi3GetNominalsOfContinuousStates(_x: *mut F64, _n: usize);
            fmi3GetNumberOfEventIndicators(_n: *mut usize);
            fmi3GetNumberOfContinuousStates(_n: *mut usize);
            fmi3EnterStepMode();
            fmi3GetOutputDerivatives(_vr: *const Vr, _n: usize, _o: *const i32, _v: *mut F64, _nv: usize);
            fmi3ActivateModelPartition(_clock: Vr, _t: F64);
        }
    };
}

/// The `fmi3*` functions this FMU does not support (part of [`export_fmi3!`]): each logs and
/// returns `fmi3Error`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($model:ty; $($name:ident($($arg:ident: $t:ty),*);)*) => {$(
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Inst, $($arg: $t),*) -> Status {
            unsafe { e::unsupported::<$model>(c, stringify!($name)) }
        }
    )*};
}

/// Get/Set of the types the model has no variables of (part of [`export_fmi3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($model:ty; $($name:ident($($arg:ident: $t:ty),*) => $ty:literal, $getter:literal;)*) => {$(
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Inst, vr: *const Vr, nvr: usize, $($arg: $t),*) -> Status {
            unsafe { e::no_variables_of_type::<$model>(c, stringify!($name), $ty, $getter, vr, nvr) }
        }
    )*};
}

/// The `fmi3*` functions whose body is one call into [`entry::fmi3`](crate::entry::fmi3) with
/// the same arguments (part of [`export_fmi3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_forward {
    ($model:ty; $($name:ident($($arg:ident: $t:ty),*) => $target:ident;)*) => {$(
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Inst, $($arg: $t),*) -> Status {
            unsafe { e::$target::<$model>(c, $($arg),*) }
        }
    )*};
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution` (part of
/// [`export_fmi3!`]): the arguments both share, then `$extra` ones; each logs and returns NULL.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_instantiate_unsupported {
    ($model:ty; $($name:ident($($extra:ident: $t:ty),*);)*) => {$(
        /// # Safety
        /// The host keeps the FMI 3.0 calling contract for every pointer argument.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            name: Str,
            _token: Str,
            _resources: Str,
            _visible: Bool,
            logging_on: Bool,
            env: Env,
            log: Option<Log>,
            $($extra: $t),*
        ) -> Inst {
            unsafe { e::instantiate_unsupported::<$model>(stringify!($name), name, logging_on, env, log) }
        }
    )*};
}
