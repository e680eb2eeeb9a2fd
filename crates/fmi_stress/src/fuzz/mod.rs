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

mod calls;
mod instances;
mod pick;
mod rules;
mod states;
mod values;

use std::collections::BTreeMap;
use std::ffi::CString;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use fmi_ffi::fmi2::*;
use fmi_import::DataType;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::raw::{FmuUnderTest, LogCounters};

use rules::{allowed, type_name, Expect, Func, Phase, FUNCS};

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

pub(super) fn succeeded(s: fmi2Status) -> bool {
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

/// What a dispatched call returns: (name, status, what a legal call must return, context, the
/// phase a successful fmi2SetFMUstate restores).
type Outcome = (&'static str, fmi2Status, Expect, String, Option<Phase>);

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
}
