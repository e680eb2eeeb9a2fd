//! One instance call: the dispatch over the functions, and the calls that are not value or state
//! calls (logging, experiment, steps, status queries, the unsupported Model Exchange functions).

#![allow(unsafe_code)]

use std::ffi::c_char;
use std::ptr::{null, null_mut};

use fmi_ffi::fmi2::*;
use rand::Rng;

use super::rules::{Expect, Func, Phase, STATUS_FUNCTIONS, UNSUPPORTED};
use super::{Fuzzer, Outcome, STEP_S};

impl Fuzzer<'_> {
    /// Makes the call; returns (name, status, what a legal call must return, context, the phase
    /// a successful fmi2SetFMUstate restores).
    pub(super) fn dispatch(&mut self, i: usize, func: Func, legal: bool) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        match func {
            Func::SetDebugLogging => self.set_debug_logging(c),
            Func::SetupExperiment => self.setup_experiment(c),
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
            Func::GetFmuState => self.get_fmu_state(i, legal),
            Func::SetFmuState => self.set_fmu_state(i),
            Func::FreeFmuState => self.free_fmu_state(i),
            Func::SerializedSize => self.serialized_size(i),
            Func::Serialize => self.serialize(i, legal),
            Func::Deserialize => self.deserialize(i, legal),
            Func::DoStep => self.do_step(i, legal),
            Func::CancelStep => self.simple("fmi2CancelStep", f.cancel_step, c, Expect::Error),
            Func::Status(k) => self.status(i, k),
            Func::Unsupported(_) => self.unsupported(i),
        }
    }

    /// `fmi2SetDebugLogging` with known, unknown and NULL categories.
    pub(super) fn set_debug_logging(&mut self, c: fmi2Component) -> Outcome {
        let f = self.fmu.f;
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
                _ if !self.categories.is_empty() => {
                    self.categories[self.rng.random_range(0..self.categories.len())].as_ptr()
                }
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

    /// `fmi2SetupExperiment` with good and bad start, stop and tolerance.
    pub(super) fn setup_experiment(&mut self, c: fmi2Component) -> Outcome {
        let f = self.fmu.f;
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
        let bad = !start.is_finite() || (stop_defined != 0 && (stop.is_nan() || stop < start));
        let must = if bad { Expect::Error } else { Expect::Success };
        (
            "fmi2SetupExperiment",
            s,
            must,
            format!("start {start}, stop {stop} (defined {stop_defined})"),
            None,
        )
    }

    /// A function whose only argument is the component.
    pub(super) fn simple(
        &mut self,
        name: &'static str,
        ffi: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
        c: fmi2Component,
        must: Expect,
    ) -> Outcome {
        // SAFETY: live instance.
        let s = self.call(name, || unsafe { ffi(c) });
        (name, s, must, String::new(), None)
    }

    /// The FMU's time, asked through `fmi2GetRealStatus` (a counted call).
    pub(super) fn fmu_time(&mut self, i: usize) -> Option<f64> {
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

    pub(super) fn do_step(&mut self, i: usize, legal: bool) -> Outcome {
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

    pub(super) fn status(&mut self, i: usize, k: u8) -> Outcome {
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

    pub(super) fn unsupported(&mut self, i: usize) -> Outcome {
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
}
