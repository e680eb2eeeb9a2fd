//! A seeded call-sequence fuzzer for one FMU, through its raw C symbols.
//!
//! Each step picks an action: instantiate (valid or bad arguments), free an instance, call any
//! function with a NULL component, or call one of the 42 instance functions on a live instance
//! (60 % of the time one that is legal in the instance's state, else any) with random arguments:
//! NULL pointers (component, value and value-reference arrays, strings, callbacks, state slots),
//! unknown value references, NaN/Inf/huge values, negative, zero and non-finite steps, time
//! going backwards, garbage, stale and foreign FMU-state pointers, garbage, truncated,
//! bit-flipped and extended serialized states, and too-small buffers.
//!
//! The driver models the FMI 2.0 Co-Simulation state machine of every instance itself (the
//! standard's table, written here independently of `fmi_export::mask`) and checks each call:
//! - the status is one of 0..=5 and never `fmi2Pending` (steps are synchronous);
//! - a call in the wrong state, with a NULL component or a NULL required pointer, an unknown
//!   value reference, a non-finite Real, a bad step or communication point, or a foreign or
//!   damaged FMU state returns `fmi2Error`;
//! - calls that must succeed (e.g. `fmi2EnterInitializationMode` when instantiated, a valid blob
//!   deserialized, an own state freed) do;
//! - every Real read with `fmi2OK` is finite, every Boolean 0 or 1;
//! - `fmi2Instantiate` returns NULL exactly when name, type or GUID is wrong;
//! - the logger never gets a NULL string.
//!
//! It never passes a freed component (undefined behaviour by the standard) and never lies about
//! buffer lengths. A watchdog aborts the process with the seed and the call if one call takes
//! longer than [`STALL_LIMIT`].

#![allow(unsafe_code)]

use std::collections::BTreeMap;
use std::ffi::{c_char, c_void, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use fmi_ffi::fmi2::*;
use fmi_import::DataType;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::raw::{FmuUnderTest, LogCounters};

/// Violations kept in the report (all are counted).
pub const MAX_RECORDED_VIOLATIONS: usize = 50;
/// Live instances at most (more would only slow the run down).
pub const MAX_LIVE_INSTANCES: usize = 4;
/// A call that takes longer than this aborts the process as a hang.
pub const STALL_LIMIT: Duration = Duration::from_secs(30);
/// The communication step the drivers use when they mean a valid one (scenario 4.1's period).
pub const STEP_S: f64 = 1.25e-4;

/// What a run did and found.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The seed.
    pub seed: u64,
    /// `fmi2*` calls made.
    pub calls: u64,
    /// Per function: how many calls returned OK, Warning, Discard, Error, Fatal, Pending.
    pub statuses: BTreeMap<&'static str, [u64; 6]>,
    /// Instances created.
    pub instances: u64,
    /// `fmi2DoStep` calls that returned OK.
    pub steps_ok: u64,
    /// Serialized states captured (valid blobs).
    pub blobs: u64,
    /// Messages the FMU logged.
    pub log_messages: u64,
    /// The longest single call.
    pub longest_call: Duration,
    /// The function of the longest call.
    pub longest_function: &'static str,
    /// Violations found.
    pub violation_count: u64,
    /// The first [`MAX_RECORDED_VIOLATIONS`] violations, each with seed, call index and rule.
    pub violations: Vec<String>,
}

impl Report {
    /// Calls that returned `fmi2Error`.
    pub fn errors(&self) -> u64 {
        self.statuses.values().map(|s| s[3]).sum()
    }

    /// Calls that returned OK or Warning.
    pub fn successes(&self) -> u64 {
        self.statuses.values().map(|s| s[0] + s[1]).sum()
    }
}

/// The instance state as the driver models it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initializing,
    StepComplete,
    StepFailed,
    Terminated,
    Fatal,
    /// After restoring a state whose phase the driver cannot know (never, with checksummed
    /// blobs, but a prediction is only made from a known phase).
    Unknown,
}

/// What the driver requires of a call's status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    Any,
    Error,
    /// OK or Warning.
    Success,
}

/// The instance functions, for the state table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get(DataType),
    Set(DataType),
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedSize,
    Serialize,
    Deserialize,
    DoStep,
    CancelStep,
    Status(u8),
    Unsupported(u8),
}

const FUNCS: [Func; 30] = [
    Func::SetDebugLogging,
    Func::SetupExperiment,
    Func::EnterInit,
    Func::ExitInit,
    Func::Terminate,
    Func::Reset,
    Func::Get(DataType::Real),
    Func::Get(DataType::Integer),
    Func::Get(DataType::Boolean),
    Func::Get(DataType::String),
    Func::Set(DataType::Real),
    Func::Set(DataType::Integer),
    Func::Set(DataType::Boolean),
    Func::Set(DataType::String),
    Func::GetFmuState,
    Func::SetFmuState,
    Func::FreeFmuState,
    Func::SerializedSize,
    Func::Serialize,
    Func::Deserialize,
    Func::DoStep,
    Func::CancelStep,
    Func::Status(0),
    Func::Status(1),
    Func::Status(2),
    Func::Status(3),
    Func::Status(4),
    Func::Unsupported(0),
    Func::Unsupported(1),
    Func::Unsupported(2),
];

/// The 13 functions these Co-Simulation FMUs do not support (always `fmi2Error`).
const UNSUPPORTED: [&str; 13] = [
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
];

const STATUS_FUNCTIONS: [&str; 5] = [
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Whether the standard allows `func` in `phase` (FMI 2.0.4 table 3.2, Co-Simulation).
fn allowed(func: Func, phase: Phase) -> bool {
    use Phase::*;
    let any_but_fatal = phase != Fatal;
    match func {
        Func::SetDebugLogging => any_but_fatal,
        Func::SetupExperiment | Func::EnterInit => phase == Instantiated,
        Func::ExitInit => phase == Initializing,
        // The standard's StepComplete and StepFailed, plus Terminated: the project's FMUs accept a
        // second fmi2Terminate (a host's cleanup after an error) as a no-op with a warning
        // (crates/fmi_export/src/state.rs, mask::TERMINATE).
        Func::Terminate => matches!(phase, StepComplete | StepFailed | Terminated),
        Func::Reset
        | Func::GetFmuState
        | Func::SetFmuState
        | Func::FreeFmuState
        | Func::SerializedSize
        | Func::Serialize
        | Func::Deserialize => any_but_fatal,
        Func::Get(_) => matches!(phase, Initializing | StepComplete | StepFailed | Terminated),
        Func::Set(_) => matches!(phase, Instantiated | Initializing | StepComplete),
        Func::DoStep => phase == StepComplete,
        // Only in StepInProgress, which a synchronous FMU never enters.
        Func::CancelStep => false,
        Func::Status(_) => matches!(phase, StepComplete | StepFailed | Terminated),
        Func::Unsupported(_) => false,
    }
}

fn type_name(t: DataType) -> &'static str {
    match t {
        DataType::Real => "Real",
        DataType::Integer => "Integer",
        DataType::Boolean => "Boolean",
        DataType::String => "String",
        DataType::Enumeration => "Enumeration",
    }
}

struct Saved {
    ptr: fmi2FMUstate,
    phase: Phase,
}

struct Live {
    c: fmi2Component,
    phase: Phase,
    saved: Vec<Saved>,
    /// Pointers this instance freed (for stale-pointer calls; only compared, never used).
    freed: Vec<fmi2FMUstate>,
    /// The logger's environment; outlives the instance (freed after it).
    log: Box<LogCounters>,
    /// Whether `log` is the instance's logger (it got our callbacks).
    logs_here: bool,
}

/// A `*mut fmi2FMUstate` argument: what `*slot` holds and whether the slot pointer is NULL.
struct SlotArg {
    init: fmi2FMUstate,
    /// Index into the instance's `saved` when `init` is one of its live states.
    own: Option<usize>,
    kind: &'static str,
    null_slot: bool,
}

impl SlotArg {
    /// A NULL slot pointer, or a `*slot` that is neither NULL nor an own live state, is an error.
    fn must(&self) -> Expect {
        if self.null_slot || (!self.init.is_null() && self.own.is_none()) {
            Expect::Error
        } else {
            Expect::Success
        }
    }

    fn context(&self) -> String {
        format!("slot {}, NULL slot pointer {}", self.kind, self.null_slot)
    }
}

fn succeeded(s: fmi2Status) -> bool {
    s == fmi2Status::OK || s == fmi2Status::Warning
}

struct Blob {
    bytes: Vec<u8>,
    phase: Phase,
}

/// Shared with the watchdog: (calls so far, function in progress, when it started).
type Progress = Arc<Mutex<(u64, &'static str, Instant)>>;

struct Fuzzer<'a> {
    fmu: &'a FmuUnderTest,
    rng: Pcg64Mcg,
    live: Vec<Live>,
    blobs: Vec<Blob>,
    report: Report,
    progress: Progress,
    /// Value references by type.
    vrs: BTreeMap<&'static str, Vec<u32>>,
    wrong_guid: CString,
    long_name: CString,
    bad_uri: CString,
    missing_uri: CString,
    unknown_category: CString,
    categories: Vec<CString>,
    garbage_state: Box<[u8; 64]>,
    /// The last log line of the instance of the current call (for violation reports).
    last_log: String,
}

/// Runs `calls` random calls on `fmu` from `seed`; frees every instance at the end.
pub fn run(fmu: &FmuUnderTest, seed: u64, calls: u64) -> Report {
    let progress: Progress = Arc::new(Mutex::new((0, "start", Instant::now())));
    let done = Arc::new(AtomicBool::new(false));
    let watchdog = {
        let (progress, done) = (Arc::clone(&progress), Arc::clone(&done));
        let model = fmu.model_identifier.clone();
        std::thread::spawn(move || watch(&progress, &done, &model, seed))
    };
    let mut vrs: BTreeMap<&'static str, Vec<u32>> = BTreeMap::new();
    for v in &fmu.variables {
        vrs.entry(type_name(v.data_type)).or_default().push(v.vr);
    }
    let cstring = |s: &str| CString::new(s).unwrap_or_default();
    let mut fz = Fuzzer {
        fmu,
        rng: Pcg64Mcg::seed_from_u64(seed),
        live: Vec::new(),
        blobs: Vec::new(),
        report: Report {
            seed,
            ..Report::default()
        },
        progress,
        vrs,
        wrong_guid: cstring("{00000000-0000-0000-0000-000000000000}"),
        long_name: CString::new(vec![b'x'; 10_000]).unwrap_or_default(),
        bad_uri: cstring("not a URI %zz %s %n"),
        missing_uri: cstring("file:///nonexistent/fmi_stress/resources"),
        unknown_category: cstring("logNoSuchCategory"),
        categories: fmu.log_categories.iter().map(|c| cstring(c)).collect(),
        garbage_state: Box::new([0xA5; 64]),
        last_log: String::new(),
    };
    while fz.report.calls < calls {
        fz.step();
    }
    fz.teardown();
    done.store(true, Ordering::Relaxed);
    let _ = watchdog.join();
    fz.report
}

fn watch(progress: &Progress, done: &AtomicBool, model: &str, seed: u64) {
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(200));
        let (calls, function, since) = *progress.lock().unwrap_or_else(|e| e.into_inner());
        if since.elapsed() > STALL_LIMIT {
            eprintln!(
                "fmi_stress: {model}: call {calls} ({function}) has not returned after {:?} \
                 (seed {seed}): a hang",
                STALL_LIMIT
            );
            std::process::abort();
        }
    }
}

impl Fuzzer<'_> {
    fn chance(&mut self, p: f64) -> bool {
        self.rng.random_bool(p)
    }

    fn violation(&mut self, text: String) {
        self.report.violation_count += 1;
        if self.report.violations.len() < MAX_RECORDED_VIOLATIONS {
            self.report.violations.push(format!(
                "{} seed {} call {}: {text}",
                self.fmu.model_identifier, self.report.seed, self.report.calls
            ));
        }
    }

    /// Runs one C call, timed and watched.
    fn call<T>(&mut self, function: &'static str, f: impl FnOnce() -> T) -> T {
        {
            let mut p = self.progress.lock().unwrap_or_else(|e| e.into_inner());
            *p = (self.report.calls, function, Instant::now());
        }
        let start = Instant::now();
        let out = f();
        let took = start.elapsed();
        self.report.calls += 1;
        if took > self.report.longest_call {
            self.report.longest_call = took;
            self.report.longest_function = function;
        }
        out
    }

    /// Checks a status against the expectation; returns it.
    fn judge(
        &mut self,
        function: &'static str,
        status: fmi2Status,
        expect: Expect,
        context: &str,
    ) -> fmi2Status {
        let raw = status.0;
        if !(0..=5).contains(&raw) {
            self.violation(format!(
                "{function} returned {raw}, not an fmi2Status ({context})"
            ));
            return status;
        }
        self.report.statuses.entry(function).or_default()[raw as usize] += 1;
        if status == fmi2Status::Pending {
            self.violation(format!("{function} returned fmi2Pending ({context})"));
        }
        match expect {
            Expect::Error if status != fmi2Status::Error && status != fmi2Status::Fatal => {
                self.violation(format!(
                    "{function} must be fmi2Error, returned {raw} ({context})"
                ));
            }
            Expect::Success if status != fmi2Status::OK && status != fmi2Status::Warning => {
                let last = self.last_log.clone();
                self.violation(format!(
                    "{function} must succeed, returned {raw} ({context}; a log line: {last})"
                ));
            }
            _ => {}
        }
        status
    }

    fn step(&mut self) {
        let roll = self.rng.random_range(0..100);
        if self.live.is_empty() || (roll < 4 && self.live.len() < MAX_LIVE_INSTANCES) {
            self.instantiate();
        } else if roll < 6 {
            let i = self.rng.random_range(0..self.live.len());
            self.free(i);
        } else if roll < 9 {
            self.null_component();
        } else if roll < 10 {
            self.platform_strings();
        } else if roll < 15 {
            let i = self.rng.random_range(0..self.live.len());
            self.drive(i);
        } else {
            let i = self.rng.random_range(0..self.live.len());
            let phase = self.live[i].phase;
            let legal: Vec<Func> = FUNCS
                .iter()
                .copied()
                .filter(|f| allowed(*f, phase))
                .collect();
            let func = if !legal.is_empty() && self.chance(0.6) {
                legal[self.rng.random_range(0..legal.len())]
            } else {
                FUNCS[self.rng.random_range(0..FUNCS.len())]
            };
            self.instance_call(i, func);
        }
    }

    /// A burst of legal calls that moves an instance towards stepping and steps it with valid
    /// inputs, so the random calls also hit instances deep in a run.
    fn drive(&mut self, i: usize) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        for _ in 0..8 {
            let phase = self.live[i].phase;
            let func = match phase {
                Phase::Instantiated if self.chance(0.5) => Func::SetupExperiment,
                Phase::Instantiated => Func::EnterInit,
                Phase::Initializing => Func::ExitInit,
                Phase::StepComplete => {
                    let inputs: Vec<u32> = self
                        .fmu
                        .variables
                        .iter()
                        .filter(|v| v.is_input)
                        .map(|v| v.vr)
                        .collect();
                    let values: Vec<f64> = (0..inputs.len())
                        .map(|_| self.rng.random_range(-0.5..0.5))
                        .collect();
                    // SAFETY: live instance; equal-length live buffers.
                    let s = self.call("fmi2SetReal", || unsafe {
                        (f.set_real)(c, inputs.as_ptr(), inputs.len(), values.as_ptr())
                    });
                    self.judge(
                        "fmi2SetReal",
                        s,
                        Expect::Success,
                        "valid inputs in StepComplete",
                    );
                    self.transition(i, Func::Set(DataType::Real), s, None);
                    if self.live[i].phase != Phase::StepComplete {
                        return;
                    }
                    let Some(t) = self.fmu_time(i) else { return };
                    // SAFETY: live instance, scalar arguments.
                    let s = self.call("fmi2DoStep", || unsafe {
                        (f.do_step)(c, t, STEP_S, fmi2True)
                    });
                    if s == fmi2Status::OK {
                        self.report.steps_ok += 1;
                    }
                    self.judge("fmi2DoStep", s, Expect::Any, "valid step");
                    self.transition(i, Func::DoStep, s, None);
                    continue;
                }
                Phase::Unknown => return,
                _ => Func::Reset,
            };
            if func == Func::SetupExperiment {
                // SAFETY: live instance, scalar arguments.
                let s = self.call("fmi2SetupExperiment", || unsafe {
                    (f.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                });
                self.judge(
                    "fmi2SetupExperiment",
                    s,
                    Expect::Success,
                    "valid experiment",
                );
                self.transition(i, func, s, None);
            } else {
                self.instance_call(i, func);
            }
        }
    }

    fn platform_strings(&mut self) {
        let f = self.fmu.f;
        for (name, want, get) in [
            (
                "fmi2GetTypesPlatform",
                "default",
                f.get_types_platform as unsafe extern "C" fn() -> fmi2String,
            ),
            ("fmi2GetVersion", "2.0", f.get_version),
        ] {
            // SAFETY: no arguments; the FMU returns a static string.
            let ptr = self.call(name, || unsafe { get() });
            let text = if ptr.is_null() {
                None
            } else {
                // SAFETY: non-NULL, NUL-terminated static string of the FMU.
                Some(
                    unsafe { std::ffi::CStr::from_ptr(ptr) }
                        .to_string_lossy()
                        .into_owned(),
                )
            };
            if text.as_deref() != Some(want) {
                self.violation(format!("{name} returned {text:?}, not {want:?}"));
            }
        }
    }

    fn instantiate(&mut self) {
        let mut log = LogCounters::new();
        let name = CString::new(format!("fuzz{}", self.report.instances)).unwrap_or_default();
        let empty = CString::default();
        let non_utf8 = CString::new(vec![0xff, 0xfe, b'a']).unwrap_or_default();
        let (name_ptr, name_ok) = match self.rng.random_range(0..20) {
            0 => (null(), false),
            1 => (empty.as_ptr(), false),
            2 => (self.long_name.as_ptr(), true),
            3 => (non_utf8.as_ptr(), true),
            _ => (name.as_ptr(), true),
        };
        let (kind, kind_ok) = match self.rng.random_range(0..20) {
            0 | 1 => (fmi2Type::ModelExchange, false),
            2 => (fmi2Type(self.rng.random()), false),
            _ => (fmi2Type::CoSimulation, true),
        };
        let kind_ok = kind_ok || kind == fmi2Type::CoSimulation;
        let guid_suffixed =
            CString::new(format!("{}x", self.fmu.guid.to_string_lossy())).unwrap_or_default();
        let (guid_ptr, guid_ok) = match self.rng.random_range(0..20) {
            0 => (null(), false),
            1 => (self.wrong_guid.as_ptr(), false),
            2 => (guid_suffixed.as_ptr(), false),
            _ => (self.fmu.guid.as_ptr(), true),
        };
        let (uri_ptr, uri_ok) = match self.rng.random_range(0..20) {
            0 => (null(), false),
            1 => (self.bad_uri.as_ptr(), false),
            2 => (self.missing_uri.as_ptr(), false),
            _ => (self.fmu.resource_uri.as_ptr(), true),
        };
        let ours = log.callbacks();
        let silent = fmi2CallbackFunctions {
            logger: None,
            ..ours
        };
        let (callbacks, logs_here): (*const fmi2CallbackFunctions, bool) =
            match self.rng.random_range(0..10) {
                0 => (null(), false),
                1 => (&silent, false),
                _ => (&ours, true),
            };
        let visible = self.rng.random_range(-1..3);
        let logging_on = self.rng.random_range(-1..3);
        let f = self.fmu.f;
        // SAFETY: every pointer is NULL or a live NUL-terminated string / callback struct that
        // outlives the call; `log` outlives the instance (kept in `Live`).
        let c = self.call("fmi2Instantiate", || unsafe {
            (f.instantiate)(
                name_ptr, kind, guid_ptr, uri_ptr, callbacks, visible, logging_on,
            )
        });
        let args_ok = name_ok && kind_ok && guid_ok;
        let context = format!(
            "name ok {name_ok}, type {}, guid ok {guid_ok}, resources ok {uri_ok}",
            kind.0
        );
        if !args_ok && !c.is_null() {
            self.violation(format!(
                "fmi2Instantiate returned an instance for bad arguments ({context})"
            ));
        }
        if args_ok && uri_ok && c.is_null() {
            self.violation(format!(
                "fmi2Instantiate returned NULL for valid arguments ({context}; log: {})",
                log.last()
            ));
        }
        if !c.is_null() {
            self.report.instances += 1;
            self.live.push(Live {
                c,
                phase: Phase::Instantiated,
                saved: Vec::new(),
                freed: Vec::new(),
                log,
                logs_here,
            });
        }
    }

    fn free(&mut self, i: usize) {
        let f = self.fmu.f;
        // Half the time the instance's states are left to fmi2FreeInstance (valgrind checks it).
        if self.chance(0.5) {
            while let Some(s) = self.live[i].saved.pop() {
                let c = self.live[i].c;
                let mut ptr = s.ptr;
                // SAFETY: live instance and a writable slot holding one of its live states.
                let status = self.call("fmi2FreeFMUstate", || unsafe {
                    (f.free_fmu_state)(c, &mut ptr)
                });
                self.judge(
                    "fmi2FreeFMUstate",
                    status,
                    Expect::Success,
                    "own state, at free",
                );
                if !ptr.is_null() {
                    self.violation("fmi2FreeFMUstate left the pointer non-NULL".into());
                }
            }
        }
        let live = self.live.swap_remove(i);
        let c = live.c;
        // SAFETY: a live instance, not used again.
        self.call("fmi2FreeInstance", || unsafe { (f.free_instance)(c) });
        self.absorb_log(&live);
    }

    fn absorb_log(&mut self, live: &Live) {
        self.report.log_messages += live.log.messages;
        if live.log.null_fields > 0 {
            self.violation(format!(
                "the FMU logged {} message(s) with a NULL string",
                live.log.null_fields
            ));
        }
    }

    fn teardown(&mut self) {
        while !self.live.is_empty() {
            self.free(0);
        }
    }

    fn null_component(&mut self) {
        let f = self.fmu.f;
        let c = null_mut();
        let vr = [0u32; 4];
        let mut reals = [0.0f64; 4];
        let mut state: fmi2FMUstate = null_mut();
        let mut size = 0usize;
        let which = self.rng.random_range(0..12);
        // SAFETY: NULL component; every other pointer is a live local of the stated length.
        let (name, status) = unsafe {
            match which {
                0 => (
                    "fmi2SetupExperiment",
                    self.call("fmi2SetupExperiment", || {
                        (f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)
                    }),
                ),
                1 => (
                    "fmi2EnterInitializationMode",
                    self.call("fmi2EnterInitializationMode", || {
                        (f.enter_initialization_mode)(c)
                    }),
                ),
                2 => (
                    "fmi2ExitInitializationMode",
                    self.call("fmi2ExitInitializationMode", || {
                        (f.exit_initialization_mode)(c)
                    }),
                ),
                3 => (
                    "fmi2DoStep",
                    self.call("fmi2DoStep", || (f.do_step)(c, 0.0, STEP_S, fmi2True)),
                ),
                4 => (
                    "fmi2GetReal",
                    self.call("fmi2GetReal", || {
                        (f.get_real)(c, vr.as_ptr(), 4, reals.as_mut_ptr())
                    }),
                ),
                5 => (
                    "fmi2SetReal",
                    self.call("fmi2SetReal", || {
                        (f.set_real)(c, vr.as_ptr(), 4, reals.as_ptr())
                    }),
                ),
                6 => (
                    "fmi2GetFMUstate",
                    self.call("fmi2GetFMUstate", || (f.get_fmu_state)(c, &mut state)),
                ),
                7 => (
                    "fmi2SerializedFMUstateSize",
                    self.call("fmi2SerializedFMUstateSize", || {
                        (f.serialized_fmu_state_size)(c, null_mut(), &mut size)
                    }),
                ),
                8 => ("fmi2Reset", self.call("fmi2Reset", || (f.reset)(c))),
                9 => (
                    "fmi2Terminate",
                    self.call("fmi2Terminate", || (f.terminate)(c)),
                ),
                10 => (
                    "fmi2SetDebugLogging",
                    self.call("fmi2SetDebugLogging", || {
                        (f.set_debug_logging)(c, fmi2True, 0, null())
                    }),
                ),
                _ => {
                    self.call("fmi2FreeInstance", || (f.free_instance)(c));
                    return;
                }
            }
        };
        self.judge(name, status, Expect::Error, "NULL component");
        if !state.is_null() {
            self.violation("fmi2GetFMUstate(NULL component) produced a state".into());
        }
    }

    /// After a call from a known, legal phase: the standard's transitions.
    fn transition(&mut self, i: usize, func: Func, status: fmi2Status, restored: Option<Phase>) {
        let live = &mut self.live[i];
        if status == fmi2Status::Fatal {
            live.phase = Phase::Fatal;
            return;
        }
        if status == fmi2Status::Error {
            live.phase = Phase::Terminated;
            return;
        }
        if status == fmi2Status::Discard {
            if func == Func::DoStep {
                live.phase = Phase::StepFailed;
            }
            return;
        }
        if status != fmi2Status::OK && status != fmi2Status::Warning {
            return;
        }
        live.phase = match func {
            Func::EnterInit => Phase::Initializing,
            Func::ExitInit | Func::DoStep => Phase::StepComplete,
            Func::Terminate => Phase::Terminated,
            Func::Reset => Phase::Instantiated,
            Func::SetFmuState => restored.unwrap_or(Phase::Unknown),
            _ => live.phase,
        };
    }

    fn instance_call(&mut self, i: usize, func: Func) {
        let phase = self.live[i].phase;
        let known = phase != Phase::Unknown;
        let legal = allowed(func, phase);
        let errors_logged = self.live[i].log.at_error_or_worse;
        let (name, status, must, context, restored) = self.dispatch(i, func, legal);
        self.last_log = self.live[i].log.last();
        if status == fmi2Status::Error
            && self.live[i].logs_here
            && self.live[i].log.at_error_or_worse == errors_logged
        {
            self.violation(format!(
                "{name} returned fmi2Error without logging why ({context})"
            ));
        }
        let mut expect = if !known {
            Expect::Any
        } else if !legal {
            Expect::Error
        } else {
            must
        };
        if matches!(func, Func::Unsupported(_) | Func::CancelStep) {
            expect = Expect::Error;
        }
        if func == Func::FreeFmuState && phase == Phase::Fatal {
            expect = Expect::Any;
        }
        self.judge(name, status, expect, &format!("in {phase:?}: {context}"));
        if !known {
            // Only a successful Reset brings the model back.
            if func == Func::Reset && status == fmi2Status::OK {
                self.live[i].phase = Phase::Instantiated;
            }
            return;
        }
        if legal {
            self.transition(i, func, status, restored);
        } else if matches!(func, Func::Unsupported(_)) && phase != Phase::Fatal {
            // They run in every state and fail like any failing call.
            self.live[i].phase = Phase::Terminated;
        }
    }

    fn pick_count(&mut self) -> usize {
        match self.rng.random_range(0..10) {
            0 => 0,
            1..=4 => 1,
            5..=8 => self.rng.random_range(2..=8),
            _ => self.rng.random_range(9..=64),
        }
    }

    /// Value references for `t`: mostly valid, some of another type, some unknown.
    fn pick_vrs(&mut self, t: DataType, n: usize) -> (Vec<u32>, bool) {
        let own = self.vrs.get(type_name(t)).cloned().unwrap_or_default();
        let all: Vec<u32> = self.vrs.values().flatten().copied().collect();
        let mut all_valid = true;
        let vrs = (0..n)
            .map(|_| {
                let v = match self.rng.random_range(0..10) {
                    0..=6 if !own.is_empty() => own[self.rng.random_range(0..own.len())],
                    7 if !all.is_empty() => all[self.rng.random_range(0..all.len())],
                    8 => self.rng.random_range(0..(2 * all.len() as u32 + 2)),
                    _ => *[u32::MAX, u32::MAX - 1, 1 << 31, self.rng.random()]
                        .get(self.rng.random_range(0..4))
                        .unwrap_or(&u32::MAX),
                };
                all_valid &= own.contains(&v);
                v
            })
            .collect();
        (vrs, all_valid)
    }

    fn pick_real(&mut self) -> f64 {
        match self.rng.random_range(0..20) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e308,
            4 => -1e308,
            5 => f64::MIN_POSITIVE / 4.0,
            6 => -0.0,
            7 => f64::from_bits(self.rng.random()),
            8 => self.rng.random_range(-1e6..1e6),
            _ => self.rng.random_range(-2.0..2.0),
        }
    }

    fn pick_integer(&mut self) -> i32 {
        match self.rng.random_range(0..10) {
            0 => i32::MIN,
            1 => i32::MAX,
            2 => self.rng.random(),
            3 => 0,
            4 => -1,
            _ => *[1, 2, 3, 5, 7, 9]
                .get(self.rng.random_range(0..6))
                .unwrap_or(&1),
        }
    }

    /// A pointer for n elements: usually `ptr`, sometimes NULL (then an error for n > 0).
    fn maybe_null<T>(&mut self, ptr: *const T) -> (*const T, bool) {
        if self.chance(0.08) {
            (null(), true)
        } else {
            (ptr, false)
        }
    }

    /// After a successful call that wrote state `slot` from the argument `arg`: a reused own
    /// state now holds `phase`; a new one is tracked (and must not alias a live state).
    fn track_new_state(&mut self, i: usize, arg: &SlotArg, slot: fmi2FMUstate, phase: Phase) {
        match arg.own {
            Some(k) => {
                if slot != arg.init {
                    self.violation("a call moved a reused FMU state to another address".into());
                }
                self.live[i].saved[k].phase = phase;
            }
            None if arg.init.is_null() && !slot.is_null() => {
                if self
                    .live
                    .iter()
                    .any(|l| l.saved.iter().any(|x| x.ptr == slot))
                {
                    self.violation("a new FMU state has the address of a live one".into());
                }
                self.live[i].freed.retain(|p| *p != slot);
                self.live[i].saved.push(Saved { ptr: slot, phase });
            }
            _ => {}
        }
    }

    /// A state slot for the functions that write one (`*slot` NULL with probability `p_null`,
    /// else any state pointer), and sometimes a NULL slot pointer.
    fn pick_slot(&mut self, i: usize, p_null: f64) -> SlotArg {
        let (init, own, kind) = if self.chance(p_null) {
            (null_mut(), None, "NULL")
        } else {
            self.pick_state(i)
        };
        SlotArg {
            init,
            own,
            kind,
            null_slot: self.chance(0.05),
        }
    }

    /// A state pointer to pass: (pointer, index into `saved` when it is the instance's own).
    fn pick_state(&mut self, i: usize) -> (fmi2FMUstate, Option<usize>, &'static str) {
        let own = self.live[i].saved.len();
        let foreign: Vec<fmi2FMUstate> = self
            .live
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .flat_map(|(_, l)| l.saved.iter().map(|s| s.ptr))
            .collect();
        let garbage = self.garbage_state.as_mut_ptr().cast::<c_void>();
        let choice = self.rng.random_range(0..10);
        let (ptr, kind) = match choice {
            0..=5 if own > 0 => {
                let k = self.rng.random_range(0..own);
                return (self.live[i].saved[k].ptr, Some(k), "own");
            }
            6 if !foreign.is_empty() => {
                (foreign[self.rng.random_range(0..foreign.len())], "foreign")
            }
            7 if !self.live[i].freed.is_empty() => {
                let freed = &self.live[i].freed;
                (freed[self.rng.random_range(0..freed.len())], "stale")
            }
            8 => (garbage, "garbage"),
            9 => (0x10 as fmi2FMUstate, "small integer"),
            _ => (null_mut(), "NULL"),
        };
        // A freed address may have been reused for a live state of this instance.
        match self.live[i].saved.iter().position(|s| s.ptr == ptr) {
            Some(k) if !ptr.is_null() => (ptr, Some(k), "own (reused address)"),
            _ => (ptr, None, kind),
        }
    }

    /// Makes the call; returns (name, status, what a legal call must return, context, the phase
    /// a successful fmi2SetFMUstate restores).
    fn dispatch(
        &mut self,
        i: usize,
        func: Func,
        legal: bool,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        match func {
            Func::SetDebugLogging => {
                let n = self.rng.random_range(0..4);
                let mut names: Vec<*const c_char> = Vec::new();
                let mut bad = false;
                for _ in 0..n {
                    let p = match self.rng.random_range(0..10) {
                        0 => {
                            bad = true;
                            null()
                        }
                        1 => {
                            bad = true;
                            self.unknown_category.as_ptr()
                        }
                        _ if !self.categories.is_empty() => self.categories
                            [self.rng.random_range(0..self.categories.len())]
                        .as_ptr(),
                        _ => {
                            bad = true;
                            self.unknown_category.as_ptr()
                        }
                    };
                    names.push(p);
                }
                let (array, null_array) = self.maybe_null(names.as_ptr());
                let on = self.rng.random_range(0..2);
                // SAFETY: live instance; `array` is NULL or `n` string pointers (NULL or live).
                let s = self.call("fmi2SetDebugLogging", || unsafe {
                    (f.set_debug_logging)(c, on, n, array)
                });
                let must = if n > 0 && (bad || null_array) {
                    Expect::Error
                } else {
                    Expect::Success
                };
                (
                    "fmi2SetDebugLogging",
                    s,
                    must,
                    format!("{n} categories, bad {bad}, NULL array {null_array}"),
                    None,
                )
            }
            Func::SetupExperiment => {
                let start = *[0.0, 1.5, -3.0, f64::NAN, f64::INFINITY, 1e300]
                    .get(self.rng.random_range(0..6))
                    .unwrap_or(&0.0);
                let start = if self.chance(0.6) { 0.0 } else { start };
                let stop_defined = self.rng.random_range(0..2);
                let stop = *[start + 10.0, start - 1.0, f64::NAN, f64::INFINITY, start]
                    .get(self.rng.random_range(0..5))
                    .unwrap_or(&10.0);
                let tol_defined = self.rng.random_range(0..2);
                let tol = self.pick_real();
                // SAFETY: live instance, scalar arguments.
                let s = self.call("fmi2SetupExperiment", || unsafe {
                    (f.setup_experiment)(c, tol_defined, tol, start, stop_defined, stop)
                });
                let bad =
                    !start.is_finite() || (stop_defined != 0 && (stop.is_nan() || stop < start));
                let must = if bad { Expect::Error } else { Expect::Success };
                (
                    "fmi2SetupExperiment",
                    s,
                    must,
                    format!("start {start}, stop {stop} (defined {stop_defined})"),
                    None,
                )
            }
            Func::EnterInit => self.simple(
                "fmi2EnterInitializationMode",
                f.enter_initialization_mode,
                c,
                Expect::Success,
            ),
            // Parameters the fuzzer set may be refused here.
            Func::ExitInit => self.simple(
                "fmi2ExitInitializationMode",
                f.exit_initialization_mode,
                c,
                Expect::Any,
            ),
            Func::Terminate => self.simple("fmi2Terminate", f.terminate, c, Expect::Success),
            Func::Reset => self.simple("fmi2Reset", f.reset, c, Expect::Success),
            Func::Get(t) => self.get(i, t, legal),
            Func::Set(t) => self.set(i, t),
            Func::GetFmuState => {
                let arg = self.pick_slot(i, 0.6);
                let mut slot = arg.init;
                let slot_ptr: *mut fmi2FMUstate =
                    if arg.null_slot { null_mut() } else { &mut slot };
                // SAFETY: live instance; `slot_ptr` is NULL or a writable local.
                let s = self.call("fmi2GetFMUstate", || unsafe {
                    (f.get_fmu_state)(c, slot_ptr)
                });
                if legal && succeeded(s) && !arg.null_slot {
                    let phase = self.live[i].phase;
                    self.track_new_state(i, &arg, slot, phase);
                } else if slot != arg.init && !arg.null_slot {
                    self.violation(format!(
                        "fmi2GetFMUstate failed but changed the slot ({})",
                        arg.kind
                    ));
                }
                ("fmi2GetFMUstate", s, arg.must(), arg.context(), None)
            }
            Func::SetFmuState => {
                let (ptr, own, kind) = self.pick_state(i);
                // SAFETY: live instance; the FMU checks `ptr` against its own list before use.
                let s = self.call("fmi2SetFMUstate", || unsafe { (f.set_fmu_state)(c, ptr) });
                let restored = own.map(|k| self.live[i].saved[k].phase);
                let must = if own.is_some() {
                    Expect::Success
                } else {
                    Expect::Error
                };
                (
                    "fmi2SetFMUstate",
                    s,
                    must,
                    format!("state {kind}"),
                    restored,
                )
            }
            Func::FreeFmuState => {
                let arg = self.pick_slot(i, 0.1);
                let mut slot = arg.init;
                let slot_ptr: *mut fmi2FMUstate =
                    if arg.null_slot { null_mut() } else { &mut slot };
                // SAFETY: live instance; `slot_ptr` is NULL or a writable local.
                let s = self.call("fmi2FreeFMUstate", || unsafe {
                    (f.free_fmu_state)(c, slot_ptr)
                });
                if succeeded(s) && !arg.null_slot {
                    if let Some(k) = arg.own {
                        let gone = self.live[i].saved.swap_remove(k);
                        self.live[i].freed.push(gone.ptr);
                        if self.live[i].freed.len() > 16 {
                            self.live[i].freed.remove(0);
                        }
                    }
                    if !slot.is_null() {
                        self.violation(
                            "fmi2FreeFMUstate returned OK and left the pointer set".into(),
                        );
                    }
                }
                ("fmi2FreeFMUstate", s, arg.must(), arg.context(), None)
            }
            Func::SerializedSize => {
                let (ptr, own, kind) = self.pick_state(i);
                let mut size = usize::MAX;
                let null_size = self.chance(0.05);
                let size_ptr: *mut usize = if null_size { null_mut() } else { &mut size };
                // SAFETY: live instance; state checked by the FMU; `size_ptr` NULL or writable.
                let s = self.call("fmi2SerializedFMUstateSize", || unsafe {
                    (f.serialized_fmu_state_size)(c, ptr, size_ptr)
                });
                let must = if own.is_some() && !null_size {
                    Expect::Success
                } else {
                    Expect::Error
                };
                if s == fmi2Status::OK && !null_size && (size == 0 || size > 1 << 20) {
                    self.violation(format!("fmi2SerializedFMUstateSize gave {size} bytes"));
                }
                (
                    "fmi2SerializedFMUstateSize",
                    s,
                    must,
                    format!("state {kind}"),
                    None,
                )
            }
            Func::Serialize => self.serialize(i, legal),
            Func::Deserialize => self.deserialize(i, legal),
            Func::DoStep => self.do_step(i, legal),
            Func::CancelStep => self.simple("fmi2CancelStep", f.cancel_step, c, Expect::Error),
            Func::Status(k) => self.status(i, k),
            Func::Unsupported(_) => self.unsupported(i),
        }
    }

    /// A function whose only argument is the component.
    fn simple(
        &mut self,
        name: &'static str,
        ffi: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
        c: fmi2Component,
        must: Expect,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        // SAFETY: live instance.
        let s = self.call(name, || unsafe { ffi(c) });
        (name, s, must, String::new(), None)
    }

    /// One `fmi2Get*` call with `n` elements; the buffer's content after the call.
    #[allow(clippy::too_many_arguments)]
    fn get_values<T: Copy>(
        &mut self,
        name: &'static str,
        ffi: unsafe extern "C" fn(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *mut T,
        ) -> fmi2Status,
        c: fmi2Component,
        vr_ptr: *const fmi2ValueReference,
        n: usize,
        fill: T,
        null_out: bool,
    ) -> (fmi2Status, Vec<T>) {
        let mut out = vec![fill; n];
        let p = if null_out {
            null_mut()
        } else {
            out.as_mut_ptr()
        };
        // SAFETY: live instance; `vr_ptr` and `p` are NULL or hold `n` elements.
        let s = self.call(name, || unsafe { ffi(c, vr_ptr, n, p) });
        (s, out)
    }

    fn get(
        &mut self,
        i: usize,
        t: DataType,
        legal: bool,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let n = self.pick_count();
        let (vrs, valid) = self.pick_vrs(t, n);
        let (vr_ptr, null_vr) = self.maybe_null(vrs.as_ptr());
        let null_out = self.chance(0.08);
        let bad = n > 0 && (null_vr || !valid || null_out);
        let context =
            format!("{n} refs, all valid {valid}, NULL vr {null_vr}, NULL values {null_out}");
        let checked = |s: fmi2Status| legal && succeeded(s) && !null_out;
        let (name, s, must) = match t {
            DataType::Real => {
                let (s, out) =
                    self.get_values("fmi2GetReal", f.get_real, c, vr_ptr, n, 0.25, null_out);
                if checked(s) {
                    if let Some(k) = out.iter().position(|x| !x.is_finite()) {
                        self.violation(format!(
                            "fmi2GetReal returned OK with the non-finite value {} for vr {}",
                            out[k], vrs[k]
                        ));
                    }
                }
                // Outputs need a valid parameter set (the controller is built on first use).
                (
                    "fmi2GetReal",
                    s,
                    if bad { Expect::Error } else { Expect::Any },
                )
            }
            DataType::Integer | DataType::Enumeration => {
                let (s, _) =
                    self.get_values("fmi2GetInteger", f.get_integer, c, vr_ptr, n, 0, null_out);
                (
                    "fmi2GetInteger",
                    s,
                    if bad { Expect::Error } else { Expect::Success },
                )
            }
            DataType::Boolean => {
                let (s, out) =
                    self.get_values("fmi2GetBoolean", f.get_boolean, c, vr_ptr, n, 7, null_out);
                if checked(s) && out.iter().any(|b| *b != 0 && *b != 1) {
                    self.violation(format!("fmi2GetBoolean returned OK with {out:?}"));
                }
                (
                    "fmi2GetBoolean",
                    s,
                    if bad { Expect::Error } else { Expect::Success },
                )
            }
            DataType::String => {
                let (s, _) = self.get_values(
                    "fmi2GetString",
                    f.get_string,
                    c,
                    vr_ptr,
                    n,
                    null(),
                    null_out,
                );
                // No String variables: any reference is unknown.
                (
                    "fmi2GetString",
                    s,
                    if n > 0 {
                        Expect::Error
                    } else {
                        Expect::Success
                    },
                )
            }
        };
        (name, s, must, context, None)
    }

    /// One `fmi2Set*` call with `values` (sometimes passed as NULL).
    #[allow(clippy::too_many_arguments)]
    fn set_values<T: std::fmt::Debug>(
        &mut self,
        name: &'static str,
        ffi: unsafe extern "C" fn(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const T,
        ) -> fmi2Status,
        c: fmi2Component,
        vr_ptr: *const fmi2ValueReference,
        values: &[T],
        bad: bool,
        fine: Expect,
        context: String,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let n = values.len();
        let (p, null_values) = self.maybe_null(values.as_ptr());
        let bad = bad || (n > 0 && null_values);
        // SAFETY: live instance; `vr_ptr` and `p` are NULL or hold `n` elements (strings NULL
        // or live).
        let s = self.call(name, || unsafe { ffi(c, vr_ptr, n, p) });
        let must = if bad { Expect::Error } else { fine };
        (
            name,
            s,
            must,
            format!("{context}, NULL values {null_values}, values {values:?}"),
            None,
        )
    }

    fn set(
        &mut self,
        i: usize,
        t: DataType,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let n = self.pick_count();
        let (vrs, valid) = self.pick_vrs(t, n);
        let (vr_ptr, null_vr) = self.maybe_null(vrs.as_ptr());
        let bad = n > 0 && (null_vr || !valid);
        let context = format!("{n} refs, all valid {valid}, NULL vr {null_vr}");
        match t {
            DataType::Real => {
                let values: Vec<f64> = (0..n).map(|_| self.pick_real()).collect();
                let bad = bad || values.iter().any(|v| !v.is_finite());
                self.set_values(
                    "fmi2SetReal",
                    f.set_real,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::Integer | DataType::Enumeration => {
                let values: Vec<i32> = (0..n).map(|_| self.pick_integer()).collect();
                self.set_values(
                    "fmi2SetInteger",
                    f.set_integer,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::Boolean => {
                let values: Vec<fmi2Boolean> = (0..n)
                    .map(|_| [0, 1, 1, 0, -1, 7][self.rng.random_range(0..6)])
                    .collect();
                self.set_values(
                    "fmi2SetBoolean",
                    f.set_boolean,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::String => {
                let text = CString::new("text").unwrap_or_default();
                let values: Vec<fmi2String> = (0..n)
                    .map(|k| if k % 3 == 2 { null() } else { text.as_ptr() })
                    .collect();
                // No String variables: any reference is unknown.
                self.set_values(
                    "fmi2SetString",
                    f.set_string,
                    c,
                    vr_ptr,
                    &values,
                    n > 0,
                    Expect::Success,
                    context,
                )
            }
        }
    }

    /// The FMU's time, asked through `fmi2GetRealStatus` (a counted call).
    fn fmu_time(&mut self, i: usize) -> Option<f64> {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let mut t = f64::NAN;
        // SAFETY: live instance; one writable value.
        let s = self.call("fmi2GetRealStatus", || unsafe {
            (f.get_real_status)(c, fmi2StatusKind::LastSuccessfulTime, &mut t)
        });
        self.judge(
            "fmi2GetRealStatus",
            s,
            Expect::Success,
            "LastSuccessfulTime in StepComplete",
        );
        (s == fmi2Status::OK).then_some(t)
    }

    fn do_step(
        &mut self,
        i: usize,
        legal: bool,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let now = if legal && self.live[i].phase == Phase::StepComplete {
            self.fmu_time(i)
        } else {
            None
        };
        let base = now.unwrap_or(0.0);
        let (t, t_ok) = match self.rng.random_range(0..20) {
            0 => (base - 1.0, false),
            1 => (base + 1.0, false),
            2 => (f64::NAN, false),
            3 => (f64::INFINITY, false),
            4 => (base - STEP_S, false),
            _ => (base, now.is_some()),
        };
        let (h, h_ok) = match self.rng.random_range(0..20) {
            0 => (0.0, false),
            1 => (-STEP_S, false),
            2 => (f64::NAN, false),
            3 => (f64::INFINITY, false),
            4 => (1e300, true),
            5 => (f64::MIN_POSITIVE, true),
            6 => (self.rng.random_range(1e-6..1e-2), true),
            _ => (STEP_S, true),
        };
        let no_set_prior = self.rng.random_range(-1..3);
        // SAFETY: live instance, scalar arguments.
        let s = self.call("fmi2DoStep", || unsafe {
            (f.do_step)(c, t, h, no_set_prior)
        });
        if s == fmi2Status::OK {
            self.report.steps_ok += 1;
        }
        // A valid step may still fail (a diverging plant, an observer out of range).
        let must = if !h_ok || (!t_ok && now.is_some()) {
            Expect::Error
        } else {
            Expect::Any
        };
        (
            "fmi2DoStep",
            s,
            must,
            format!("t {t} (FMU at {now:?}), h {h}"),
            None,
        )
    }

    fn status(
        &mut self,
        i: usize,
        k: u8,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let kind = fmi2StatusKind(match self.rng.random_range(0..6) {
            4 => self.rng.random(),
            5 => -1,
            x => x,
        });
        let null_value = self.chance(0.1);
        let name = STATUS_FUNCTIONS[usize::from(k)];
        // SAFETY: live instance; the value pointer is NULL or a writable local of the right type.
        let s = unsafe {
            match k {
                0 => {
                    let mut v = fmi2Status(99);
                    let p: *mut fmi2Status = if null_value { null_mut() } else { &mut v };
                    self.call(name, || (f.get_status)(c, kind, p))
                }
                1 => {
                    let mut v = 0.0;
                    let p: *mut f64 = if null_value { null_mut() } else { &mut v };
                    let s = self.call(name, || (f.get_real_status)(c, kind, p));
                    if s == fmi2Status::OK && !null_value && !v.is_finite() {
                        self.violation(format!("fmi2GetRealStatus returned OK with {v}"));
                    }
                    s
                }
                2 => {
                    let mut v = 0;
                    let p: *mut i32 = if null_value { null_mut() } else { &mut v };
                    self.call(name, || (f.get_integer_status)(c, kind, p))
                }
                3 => {
                    let mut v = 7;
                    let p: *mut i32 = if null_value { null_mut() } else { &mut v };
                    let s = self.call(name, || (f.get_boolean_status)(c, kind, p));
                    if s == fmi2Status::OK && !null_value && v != 0 && v != 1 {
                        self.violation(format!("fmi2GetBooleanStatus returned OK with {v}"));
                    }
                    s
                }
                _ => {
                    let mut v: fmi2String = null();
                    let p: *mut fmi2String = if null_value { null_mut() } else { &mut v };
                    self.call(name, || (f.get_string_status)(c, kind, p))
                }
            }
        };
        let available = (k == 1 && kind == fmi2StatusKind::LastSuccessfulTime)
            || (k == 3 && kind == fmi2StatusKind::Terminated);
        let must = match (available, null_value) {
            (true, true) => Expect::Error,
            (true, false) => Expect::Success,
            // Not available: fmi2Discard, which the FMI standard allows for an unknown kind.
            (false, _) => Expect::Any,
        };
        (
            name,
            s,
            must,
            format!("kind {}, NULL value {null_value}", kind.0),
            None,
        )
    }

    fn unsupported(
        &mut self,
        i: usize,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let k = self.rng.random_range(0..UNSUPPORTED.len());
        let name = UNSUPPORTED[k];
        let vr = [0u32; 2];
        let order = [1i32; 2];
        let mut reals = [0.0f64; 2];
        let mut b = [0i32; 2];
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        let n = self.rng.random_range(0..3);
        // SAFETY: live instance; each buffer is a live local with at least `n` (≤ 2) elements.
        let s = unsafe {
            match k {
                0 => self.call(name, || {
                    (f.get_directional_derivative)(
                        c,
                        vr.as_ptr(),
                        n,
                        vr.as_ptr(),
                        n,
                        reals.as_ptr(),
                        reals.as_mut_ptr(),
                    )
                }),
                1 => self.call(name, || (f.enter_event_mode)(c)),
                2 => self.call(name, || (f.new_discrete_states)(c, &mut info)),
                3 => self.call(name, || (f.enter_continuous_time_mode)(c)),
                4 => self.call(name, || {
                    (f.completed_integrator_step)(c, fmi2True, &mut b[0], &mut b[1])
                }),
                5 => self.call(name, || (f.set_time)(c, f64::NAN)),
                6 => self.call(name, || (f.set_continuous_states)(c, reals.as_ptr(), n)),
                7 => self.call(name, || (f.get_derivatives)(c, reals.as_mut_ptr(), n)),
                8 => self.call(name, || (f.get_event_indicators)(c, reals.as_mut_ptr(), n)),
                9 => self.call(name, || (f.get_continuous_states)(c, reals.as_mut_ptr(), n)),
                10 => self.call(name, || {
                    (f.get_nominals_of_continuous_states)(c, null_mut(), n)
                }),
                11 => self.call(name, || {
                    (f.set_real_input_derivatives)(
                        c,
                        vr.as_ptr(),
                        n,
                        order.as_ptr(),
                        reals.as_ptr(),
                    )
                }),
                _ => self.call(name, || {
                    (f.get_real_output_derivatives)(
                        c,
                        vr.as_ptr(),
                        n,
                        order.as_ptr(),
                        reals.as_mut_ptr(),
                    )
                }),
            }
        };
        (name, s, Expect::Error, String::new(), None)
    }

    fn serialize(
        &mut self,
        i: usize,
        legal: bool,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (ptr, own, kind) = self.pick_state(i);
        // The size the FMU needs, if it will say (a counted call of its own).
        let mut needed = 0usize;
        if own.is_some() && legal {
            // SAFETY: live instance, own live state, writable size.
            let s = self.call("fmi2SerializedFMUstateSize", || unsafe {
                (f.serialized_fmu_state_size)(c, ptr, &mut needed)
            });
            self.judge(
                "fmi2SerializedFMUstateSize",
                s,
                Expect::Success,
                "own state, before serializing",
            );
            if s != fmi2Status::OK {
                self.transition(i, Func::SerializedSize, s, None);
                return (
                    "fmi2SerializeFMUstate",
                    fmi2Status::Error,
                    Expect::Any,
                    "size failed".into(),
                    None,
                );
            }
        }
        let len = match self.rng.random_range(0..10) {
            0 => needed.saturating_sub(1),
            1 => needed / 2,
            2 => needed + 13,
            3 => 0,
            _ => needed,
        };
        let mut buffer = vec![0 as fmi2Byte; len];
        let null_buffer = self.chance(0.05);
        let p = if null_buffer {
            null_mut()
        } else {
            buffer.as_mut_ptr()
        };
        // SAFETY: live instance; state checked by the FMU; `p` is NULL or `len` writable bytes.
        let s = self.call("fmi2SerializeFMUstate", || unsafe {
            (f.serialize_fmu_state)(c, ptr, p, len)
        });
        let must = if own.is_some() && !null_buffer && len >= needed && needed > 0 {
            Expect::Success
        } else {
            Expect::Error
        };
        if legal && s == fmi2Status::OK && own.is_some() && !null_buffer {
            let phase = own.map_or(Phase::Unknown, |k| self.live[i].saved[k].phase);
            let bytes: Vec<u8> = buffer[..needed].iter().map(|b| *b as u8).collect();
            if self.blobs.len() >= 32 {
                self.blobs.remove(0);
            }
            self.blobs.push(Blob { bytes, phase });
            self.report.blobs += 1;
        }
        (
            "fmi2SerializeFMUstate",
            s,
            must,
            format!("state {kind}, buffer {len} of {needed}, NULL {null_buffer}"),
            None,
        )
    }

    fn deserialize(
        &mut self,
        i: usize,
        legal: bool,
    ) -> (&'static str, fmi2Status, Expect, String, Option<Phase>) {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (mut bytes, mut valid, mut phase, mut kind) =
            (Vec::new(), false, Phase::Unknown, "empty");
        if !self.blobs.is_empty() {
            let b = &self.blobs[self.rng.random_range(0..self.blobs.len())];
            (bytes, valid, phase, kind) = (b.bytes.clone(), true, b.phase, "valid");
        }
        match self.rng.random_range(0..10) {
            0 if !bytes.is_empty() => {
                let cut = self.rng.random_range(0..bytes.len());
                bytes.truncate(cut);
                (valid, kind) = (false, "truncated");
            }
            1 if !bytes.is_empty() => {
                let bit = self.rng.random_range(0..bytes.len() * 8);
                bytes[bit / 8] ^= 1 << (bit % 8);
                (valid, kind) = (false, "bit-flipped");
            }
            2 if !bytes.is_empty() => {
                bytes.push(self.rng.random());
                (valid, kind) = (false, "extended");
            }
            3 | 4 => {
                let n = self.rng.random_range(0..600);
                bytes = (0..n).map(|_| self.rng.random()).collect();
                if n > 8 && self.chance(0.5) {
                    bytes[..8].copy_from_slice(b"EXOFMI2S");
                }
                (valid, kind) = (false, "garbage");
            }
            _ => {}
        }
        let arg = self.pick_slot(i, 0.7);
        let mut slot = arg.init;
        let slot_ptr: *mut fmi2FMUstate = if arg.null_slot { null_mut() } else { &mut slot };
        let null_bytes = self.chance(0.05);
        let data = if null_bytes {
            null()
        } else {
            bytes.as_ptr().cast::<fmi2Byte>()
        };
        let n = bytes.len();
        // SAFETY: live instance; `data` is NULL or `n` readable bytes; `slot_ptr` NULL or a
        // writable local (its content is checked by the FMU before use).
        let s = self.call("fmi2DeSerializeFMUstate", || unsafe {
            (f.deserialize_fmu_state)(c, data, n, slot_ptr)
        });
        let must = if valid && !null_bytes && n > 0 {
            arg.must()
        } else {
            Expect::Error
        };
        if legal && succeeded(s) && !arg.null_slot {
            let restored_phase = if valid { phase } else { Phase::Unknown };
            self.track_new_state(i, &arg, slot, restored_phase);
        }
        (
            "fmi2DeSerializeFMUstate",
            s,
            must,
            format!(
                "{kind} blob of {n} bytes, NULL bytes {null_bytes}, {}",
                arg.context()
            ),
            None,
        )
    }
}
