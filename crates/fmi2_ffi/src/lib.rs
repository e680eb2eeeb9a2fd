//! The C types of FMI 2.0 (`fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`), written by hand.
//!
//! No logic lives here: the export layer (`fmi2_export`) and the importer build on these types, so
//! both sides of the ABI share one definition. Names follow the standard's C names.
//!
//! Status-like enumerations are `#[repr(transparent)]` wrappers of `c_int` with associated
//! constants, not Rust enums: a value that comes from the other side of the ABI may be out of range,
//! and an out-of-range Rust enum would be undefined behaviour.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// Opaque instance pointer handed to the importer.
pub type fmi2Component = *mut c_void;
/// The importer's pointer passed back in callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// Value reference of a variable.
pub type fmi2ValueReference = c_uint;
/// Real.
pub type fmi2Real = f64;
/// Integer.
pub type fmi2Integer = c_int;
/// Boolean: `fmi2True` or `fmi2False`.
pub type fmi2Boolean = c_int;
/// Character.
pub type fmi2Char = c_char;
/// NUL-terminated string.
pub type fmi2String = *const fmi2Char;
/// Byte of a serialized state.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// The value `fmi2GetTypesPlatform` returns.
pub const fmi2TypesPlatform: &std::ffi::CStr = c"default";
/// The value `fmi2GetVersion` returns.
pub const fmi2Version: &std::ffi::CStr = c"2.0";

/// `fmi2Status`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct fmi2Status(pub c_int);

impl fmi2Status {
    /// All well.
    pub const OK: Self = Self(0);
    /// Something is odd, the computation goes on.
    pub const Warning: Self = Self(1);
    /// The step could not be completed; the master may retry or stop.
    pub const Discard: Self = Self(2);
    /// The instance is unusable until reset or freed.
    pub const Error: Self = Self(3);
    /// Every instance of the model is unusable.
    pub const Fatal: Self = Self(4);
    /// An asynchronous step is running.
    pub const Pending: Self = Self(5);
}

/// `fmi2Type`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi2Type(pub c_int);

impl fmi2Type {
    /// Model Exchange.
    pub const ModelExchange: Self = Self(0);
    /// Co-Simulation.
    pub const CoSimulation: Self = Self(1);
}

/// `fmi2StatusKind`, the question of `fmi2Get*Status`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct fmi2StatusKind(pub c_int);

impl fmi2StatusKind {
    /// Status of an asynchronous `fmi2DoStep`.
    pub const DoStepStatus: Self = Self(0);
    /// Text describing a pending step.
    pub const PendingStatus: Self = Self(1);
    /// The last time a step completed.
    pub const LastSuccessfulTime: Self = Self(2);
    /// Whether the FMU asks to end the simulation.
    pub const Terminated: Self = Self(3);
}

/// `fmi2CallbackLogger`: C-variadic (call it with the format `"%s"` and one string).
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    componentEnvironment: fmi2ComponentEnvironment,
    instanceName: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`.
pub type fmi2StepFinished =
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status);

/// `fmi2CallbackFunctions`; the importer owns it. Function pointers may be NULL, hence `Option`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: Option<fmi2CallbackLogger>,
    /// calloc-like allocator.
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    /// free-like deallocator.
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    /// Completion callback of asynchronous steps.
    pub stepFinished: Option<fmi2StepFinished>,
    /// Passed back as the first argument of `logger` and `stepFinished`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}
