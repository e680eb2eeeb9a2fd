//! The export layer with a tiny model that misbehaves on purpose: a panic inside the model must come
//! out as fmi2Error (never an abort), the state must escalate, and packaging must be deterministic.

#![allow(unsafe_code, clippy::unwrap_used)]

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_export::entry;
use fmi_export::ffi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2False, fmi2Status, fmi2True, fmi2Type,
};
use fmi_export::package::{write_fmu, Entry};
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

/// x' = 1; `do_step` panics once x > 1 (a stand-in for a bug in a model).
#[derive(Clone)]
struct Fragile {
    x: f64,
    t: f64,
}

impl CoSimulationModel for Fragile {
    const MODEL_IDENTIFIER: &'static str = "fragile";
    fn guid() -> String {
        "{fragile}".into()
    }
    fn instantiate(_: &InstantiationContext) -> Result<Self, FmuError> {
        Ok(Self { x: 0.0, t: 0.0 })
    }
    fn setup_experiment(
        &mut self,
        start: f64,
        _: Option<f64>,
        _: Option<f64>,
    ) -> Result<(), FmuError> {
        self.t = start;
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        if vr == 0 {
            Ok(self.x)
        } else {
            Err(FmuError::unknown_variable("Real", vr))
        }
    }
    fn set_real(&mut self, _: ModelState, vr: u32, v: f64) -> Result<(), FmuError> {
        if vr == 0 {
            self.x = v;
            Ok(())
        } else {
            Err(FmuError::unknown_variable("Real", vr))
        }
    }
    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        Err(FmuError::unknown_variable("Integer", vr))
    }
    fn set_integer(&mut self, _: ModelState, vr: u32, _: i32) -> Result<(), FmuError> {
        Err(FmuError::unknown_variable("Integer", vr))
    }
    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        Err(FmuError::unknown_variable("Boolean", vr))
    }
    fn set_boolean(&mut self, _: ModelState, vr: u32, _: bool) -> Result<(), FmuError> {
        Err(FmuError::unknown_variable("Boolean", vr))
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuError> {
        if self.x > 10.0 {
            return Err(FmuError {
                status: fmi2Status::Fatal,
                message: "x beyond repair".into(),
            });
        }
        assert!(self.x <= 1.0, "x = {} is out of the model's range", self.x);
        self.x += h;
        self.t = t + h;
        Ok(())
    }
    fn time_s(&self) -> f64 {
        self.t
    }
    fn reset(&mut self) -> Result<(), FmuError> {
        *self = Self { x: 0.0, t: 0.0 };
        Ok(())
    }
    fn serialize(&self, w: &mut StateWriter) {
        w.f64(self.x);
        w.f64(self.t);
    }
    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.x = r.f64()?;
        self.t = r.f64()?;
        Ok(())
    }
}

/// `fmi2Instantiate` of a Fragile through the export layer, not visible: `name` (None: NULL),
/// `guid`, no resource location; `callbacks` may be NULL.
fn try_instantiate(
    name: Option<&str>,
    kind: fmi2Type,
    guid: &str,
    callbacks: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = CString::new(guid).unwrap();
    // SAFETY: the strings are valid (or NULL) and `callbacks` is NULL or valid for the duration of
    // the call (the layer copies what it keeps).
    unsafe {
        entry::fmi2::instantiate::<Fragile>(
            name.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()),
            kind,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks,
            fmi2False,
            logging_on,
        )
    }
}

fn instance() -> fmi2Component {
    let c = try_instantiate(
        Some("f"),
        fmi2Type::CoSimulation,
        "{fragile}",
        &fmi2CallbackFunctions::NONE,
        fmi2True,
    );
    assert!(!c.is_null());
    c
}

/// `fmi2DoStep` of the Fragile instance `c` from `t` by `h`.
///
/// # Safety
/// `c` is a live Fragile instance used by this thread only (as for every call below).
unsafe fn step(c: fmi2Component, t: f64, h: f64) -> fmi2Status {
    // SAFETY: the caller's.
    unsafe { entry::fmi2::do_step::<Fragile>(c, t, h, fmi2True) }
}

/// `fmi2SetReal` of the model's one variable, x (value reference 0).
///
/// # Safety
/// As for [`step`].
unsafe fn set_x(c: fmi2Component, x: f64) -> fmi2Status {
    // SAFETY: the caller's; the arrays outlive the call.
    unsafe { entry::fmi2::set_real::<Fragile>(c, [0].as_ptr(), 1, [x].as_ptr()) }
}

/// `fmi2GetReal` of x (the value is not needed, only the status).
///
/// # Safety
/// As for [`step`].
unsafe fn get_x(c: fmi2Component) -> fmi2Status {
    let mut x = [0.0];
    // SAFETY: the caller's; the arrays outlive the call.
    unsafe { entry::fmi2::get_real::<Fragile>(c, [0].as_ptr(), 1, x.as_mut_ptr()) }
}

/// An instance after fmi2ExitInitializationMode.
fn stepping() -> fmi2Component {
    let c = instance();
    // SAFETY: `c` is a live Fragile instance used by this thread only.
    unsafe {
        assert_eq!(
            entry::fmi2::enter_initialization_mode::<Fragile>(c),
            fmi2Status::OK
        );
        assert_eq!(
            entry::fmi2::exit_initialization_mode::<Fragile>(c),
            fmi2Status::OK
        );
    }
    c
}

#[test]
fn a_panic_in_the_model_is_an_error_status_and_terminates_the_instance() {
    let c = stepping();
    // SAFETY: `c` is a live Fragile instance used by this thread only; arrays outlive the calls.
    unsafe {
        assert_eq!(step(c, 0.0, 0.5), fmi2Status::OK);
        assert_eq!(set_x(c, 5.0), fmi2Status::OK);
        // The model panics inside: the host sees fmi2Error and keeps running.
        assert_eq!(step(c, 0.5, 0.5), fmi2Status::Error);
        // Escalated to Terminated: stepping is illegal, reading and resetting are allowed.
        assert_eq!(step(c, 0.5, 0.5), fmi2Status::Error);
        assert_eq!(get_x(c), fmi2Status::OK);
        // Terminate after an error (a host's cleanup) is a no-op with a warning, not a refusal:
        // OMSimulator aborts its process when an FMU refuses it.
        for _ in 0..2 {
            assert_eq!(entry::fmi2::terminate::<Fragile>(c), fmi2Status::Warning);
            assert_eq!(step(c, 0.5, 0.5), fmi2Status::Error, "still Terminated");
        }
        assert_eq!(entry::fmi2::reset::<Fragile>(c), fmi2Status::OK);
        assert_eq!(
            entry::fmi2::enter_initialization_mode::<Fragile>(c),
            fmi2Status::OK
        );
        entry::fmi2::free_instance::<Fragile>(c);
    }
}

#[test]
fn fatal_stays_fatal() {
    let c = stepping();
    // SAFETY: as above.
    unsafe {
        assert_eq!(set_x(c, 20.0), fmi2Status::OK);
        assert_eq!(step(c, 0.0, 0.5), fmi2Status::Fatal);
        // Calls that run in the Fatal state and fail (an unsupported function, freeing a
        // state that is not the instance's) must not de-escalate it to Terminated.
        assert_eq!(
            entry::fmi2::unsupported::<Fragile>(c, "fmi2SetTime"),
            fmi2Status::Error
        );
        let mut garbage = 0x10 as fmi_export::ffi::fmi2FMUstate;
        assert_eq!(
            entry::fmi2::free_fmu_state::<Fragile>(c, &mut garbage),
            fmi2Status::Error
        );
        assert_eq!(
            entry::fmi2::reset::<Fragile>(c),
            fmi2Status::Error,
            "reset after fmi2Fatal"
        );
        assert_eq!(get_x(c), fmi2Status::Error);
        entry::fmi2::free_instance::<Fragile>(c);
    }
}

#[test]
fn calls_out_of_sequence_are_refused() {
    let c = instance();
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            entry::fmi2::exit_initialization_mode::<Fragile>(c),
            fmi2Status::Error,
            "exit before enter"
        );
        assert_eq!(
            step(c, 0.0, 0.1),
            fmi2Status::Error,
            "step while Instantiated"
        );
        assert_eq!(get_x(c), fmi2Status::Error, "get while Instantiated");
        assert_eq!(entry::fmi2::terminate::<Fragile>(c), fmi2Status::Error);
        assert_eq!(
            entry::fmi2::enter_initialization_mode::<Fragile>(c),
            fmi2Status::OK
        );
        assert_eq!(
            entry::fmi2::setup_experiment::<Fragile>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2Status::Error,
            "setup in init mode"
        );
        assert_eq!(
            entry::fmi2::exit_initialization_mode::<Fragile>(c),
            fmi2Status::OK
        );
        assert_eq!(step(c, 0.0, f64::NAN), fmi2Status::Error, "NaN step");
        assert_eq!(
            entry::fmi2::cancel_step::<Fragile>(c),
            fmi2Status::Error,
            "nothing to cancel"
        );
        assert_eq!(
            entry::fmi2::unsupported::<Fragile>(c, "fmi2GetDerivatives"),
            fmi2Status::Error
        );
        entry::fmi2::free_instance::<Fragile>(c);
    }
    // Wrong type, wrong GUID and no instance name give NULL.
    let none: *const fmi2CallbackFunctions = &fmi2CallbackFunctions::NONE;
    let co_simulation = fmi2Type::CoSimulation;
    for (name, kind, guid) in [
        (Some("f"), fmi2Type::ModelExchange, "{fragile}"),
        (Some("f"), co_simulation, "{other}"),
        (None, co_simulation, "{fragile}"),
    ] {
        assert!(try_instantiate(name, kind, guid, none, fmi2False).is_null());
    }
    // No callbacks at all is legal (nothing can be logged).
    let c = try_instantiate(Some("f"), co_simulation, "{fragile}", null(), fmi2False);
    assert!(!c.is_null());
    // SAFETY: `c` is a live Fragile instance, not used afterwards.
    unsafe {
        entry::fmi2::free_instance::<Fragile>(c);
    }
}

#[test]
fn packaging_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let entries = || {
        vec![
            Entry {
                path: "modelDescription.xml".into(),
                bytes: b"<x/>".to_vec(),
                mode: 0o644,
            },
            Entry {
                path: "binaries/linux64/m.so".into(),
                bytes: vec![7; 1000],
                mode: 0o755,
            },
        ]
    };
    let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
    write_fmu(&a, entries()).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let mut reversed = entries();
    reversed.reverse();
    write_fmu(&b, reversed).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let bytes = std::fs::read(&a).unwrap();
    let first = bytes.windows(4).position(|w| w == b"bina").unwrap();
    let second = bytes.windows(4).position(|w| w == b"mode").unwrap();
    assert!(first < second, "entries are sorted by path");
}

/// Fragile as an FMI 3.0 model: one scalar Float64 `x` at FMI 3.0 value reference 1 (FMI 2.0's 0).
impl fmi_export::Fmi3Model for Fragile {
    fn instantiation_token() -> String {
        "{fragile-3}".into()
    }
    fn array(&self, vr: u32) -> Option<fmi_export::description::Array> {
        (vr == 1).then_some(fmi_export::description::Array {
            vr,
            first_vr: 0,
            len: 1,
            ty: fmi_export::description::Type::Real,
            name: "x",
            per_joint: false,
        })
    }
}

fn instance3() -> *mut std::ffi::c_void {
    let (name, token) = (
        CString::new("f").unwrap(),
        CString::new("{fragile-3}").unwrap(),
    );
    // SAFETY: valid strings for the duration of the call; no callbacks.
    let c = unsafe {
        entry::fmi3::instantiate_co_simulation::<Fragile>(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    c
}

#[test]
fn fmi3_a_panic_in_the_model_is_fmi3_error_and_the_out_arguments_are_written() {
    use fmi_export::ffi3::fmi3Status;
    let c = instance3();
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, -1.0);
    // SAFETY: `c` is a live Fragile instance used by this thread only; locals outlive the calls.
    unsafe {
        let step = |c, t: f64, e: &mut bool, term: &mut bool, early: &mut bool, last: &mut f64| {
            entry::fmi3::do_step::<Fragile>(c, t, 0.5, true, e, term, early, last)
        };
        // Illegal before initialization.
        assert_eq!(
            step(c, 0.0, &mut event, &mut terminate, &mut early, &mut last),
            fmi3Status::Error
        );
        // Reset, then initialize again (with x set to `x`, if given).
        let reinitialize = |x: Option<f64>| {
            assert_eq!(entry::fmi3::reset::<Fragile>(c), fmi3Status::OK);
            assert_eq!(
                entry::fmi3::enter_initialization_mode::<Fragile>(c, false, 0.0, 0.0, false, 0.0),
                fmi3Status::OK
            );
            if let Some(x) = x {
                assert_eq!(
                    entry::fmi3::set_float64::<Fragile>(c, [1].as_ptr(), 1, [x].as_ptr(), 1),
                    fmi3Status::OK
                );
            }
            assert_eq!(
                entry::fmi3::exit_initialization_mode::<Fragile>(c),
                fmi3Status::OK
            );
        };
        reinitialize(None);
        assert_eq!(
            step(c, 0.0, &mut event, &mut terminate, &mut early, &mut last),
            fmi3Status::OK
        );
        assert_eq!((event, terminate, early, last), (false, false, false, 0.5));
        // NULL out-argument: an error before the model steps.
        assert_eq!(
            entry::fmi3::do_step::<Fragile>(
                c,
                0.5,
                0.5,
                true,
                null_mut(),
                &mut terminate,
                &mut early,
                &mut last
            ),
            fmi3Status::Error
        );
        reinitialize(Some(5.0));
        // The model panics inside (x > 1): fmi3Error, terminateSimulation, no abort.
        assert_eq!(
            step(c, 0.0, &mut event, &mut terminate, &mut early, &mut last),
            fmi3Status::Error
        );
        assert!(terminate);
        // Terminated: stepping is illegal, reading is allowed, time (vr 0) too.
        assert_eq!(
            step(c, 0.0, &mut event, &mut terminate, &mut early, &mut last),
            fmi3Status::Error
        );
        let mut x = [0.0; 2];
        assert_eq!(
            entry::fmi3::get_float64::<Fragile>(c, [0, 1].as_ptr(), 2, x.as_mut_ptr(), 2),
            fmi3Status::OK
        );
        assert_eq!(x[1], 5.0);
        entry::fmi3::free_instance::<Fragile>(c);
    }
}
