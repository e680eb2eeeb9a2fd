//! Creating, freeing and abusing instances: `fmi2Instantiate` with bad arguments, calls with a
//! NULL component, the platform strings.

#![allow(unsafe_code)]

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_ffi::fmi2::*;
use rand::Rng;

use super::rules::{Expect, Phase};
use super::{Fuzzer, Live, STEP_S};
use crate::raw::LogCounters;

impl Fuzzer<'_> {
    pub(super) fn platform_strings(&mut self) {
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

    pub(super) fn instantiate(&mut self) {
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

    pub(super) fn free(&mut self, i: usize) {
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

    pub(super) fn absorb_log(&mut self, live: &Live) {
        self.report.log_messages += live.log.messages;
        if live.log.null_fields > 0 {
            self.violation(format!(
                "the FMU logged {} message(s) with a NULL string",
                live.log.null_fields
            ));
        }
    }

    pub(super) fn teardown(&mut self) {
        while !self.live.is_empty() {
            self.free(0);
        }
    }

    pub(super) fn null_component(&mut self) {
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
}
