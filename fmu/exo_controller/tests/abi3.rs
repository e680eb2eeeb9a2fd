//! The controller's FMI 3.0 C ABI, in-process: the `fmi3*` functions a host calls, against the
//! `fmi2*` ones of the same library (same numbers, same FMU-state bytes), and the guard (illegal
//! sequences, NULL pointers, unsupported interfaces, array sizes). fmpy checks are in
//! `tests/python/test_fmi3_fmus.py`.

#![allow(unsafe_code, clippy::unwrap_used)]

use std::ffi::{c_void, CString};
use std::ptr::{null, null_mut};

use exo_controller::description;
use exo_controller::exports as v2;
use exo_controller::exports3 as v3;
use exo_controller::variables::{all, TABLE};
use fmi_export::ffi::{fmi2CallbackFunctions, fmi2False, fmi2Status, fmi2True, fmi2Type};
use fmi_export::ffi3::fmi3Status;
use fmi_export::Fmi3Model;

const DT: f64 = 1.25e-4;

/// FMI 3.0 value reference of an array (or scalar) by name.
fn vr3(name: &str) -> u32 {
    TABLE
        .arrays()
        .find(|a| a.name == name)
        .unwrap_or_else(|| panic!("no FMI 3.0 variable {name}"))
        .vr
}

fn vr2(name: &str) -> u32 {
    all().find(|v| v.name() == name).unwrap().vr
}

#[test]
fn fmi3_model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription-fmi3.xml", env!("CARGO_MANIFEST_DIR"));
    let generated = description::model_description_fmi3();
    fmi_export::description::check_golden(&path, &generated);
    let token = <exo_controller::ControllerFmu as Fmi3Model>::instantiation_token();
    assert!(generated.contains(&format!("instantiationToken=\"{token}\"")));
    assert_ne!(token, description::guid(), "each version has its own token");
    assert!(generated.contains("<Dimension start=\"5\"/>"));
}

fn instantiate3(token: &str, event_mode: bool) -> *mut c_void {
    let (name, token, resources) = (
        CString::new("test3").unwrap(),
        CString::new(token).unwrap(),
        CString::new("/tmp/nowhere/").unwrap(),
    );
    // SAFETY: valid NUL-terminated strings for the call; no callbacks.
    unsafe {
        v3::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            event_mode,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    }
}

fn token() -> String {
    <exo_controller::ControllerFmu as Fmi3Model>::instantiation_token()
}

/// An FMI 3.0 instance ready to step, with the internal reference on.
fn ready3() -> *mut c_void {
    let c = instantiate3(&token(), false);
    assert!(!c.is_null());
    // SAFETY: live instance; arrays outlive the calls.
    unsafe {
        let internal = [vr3("use_internal_reference")];
        // A non-canonical true (2): read as a byte, any non-zero is true (the FMI 2.0 twin of
        // this instance sets fmi2True, and the runs must agree).
        assert_eq!(
            v3::fmi3SetBoolean(c, internal.as_ptr(), 1, [2u8].as_ptr(), 1),
            fmi3Status::OK
        );
        assert_eq!(
            v3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            fmi3Status::OK
        );
        assert_eq!(v3::fmi3ExitInitializationMode(c), fmi3Status::OK);
    }
    c
}

fn ready2() -> *mut c_void {
    let callbacks = fmi2CallbackFunctions::NONE;
    let (name, guid, uri) = (
        CString::new("test2").unwrap(),
        CString::new(description::guid()).unwrap(),
        CString::new("file:///tmp/nowhere/").unwrap(),
    );
    // SAFETY: valid strings and callbacks for the calls; `c` is live.
    unsafe {
        let c = v2::fmi2Instantiate(
            name.as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            fmi2False,
            fmi2False,
        );
        assert!(!c.is_null());
        let internal = [vr2("use_internal_reference")];
        assert_eq!(
            v2::fmi2SetBoolean(c, internal.as_ptr(), 1, [fmi2True].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(
            v2::fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2Status::OK
        );
        assert_eq!(v2::fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(v2::fmi2ExitInitializationMode(c), fmi2Status::OK);
        c
    }
}

/// One step from `t`; `lastSuccessfulTime` must be the FMU's time on the host's grid, k·DT.
fn step3(c: *mut c_void, t: f64) -> fmi3Status {
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
    // SAFETY: live instance; locals outlive the call.
    let status = unsafe {
        v3::fmi3DoStep(
            c,
            t,
            DT,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    if status == fmi3Status::OK {
        assert!(!event && !terminate && !early);
        let k = (t / DT).round() + 1.0;
        assert_eq!(last.to_bits(), (k * DT).to_bits());
    }
    status
}

fn get3(c: *mut c_void, vrs: &[u32], n_values: usize) -> Result<Vec<f64>, fmi3Status> {
    let mut out = vec![f64::NAN; n_values];
    // SAFETY: live instance; `out` holds n_values.
    let s = unsafe { v3::fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values) };
    if s == fmi3Status::OK {
        Ok(out)
    } else {
        Err(s)
    }
}

/// The same run through both versions of the same library: tau (one array of 5 in FMI 3.0, five
/// scalars in FMI 2.0) equal bit for bit at every step, and the serialized FMU states equal byte
/// for byte (one format for both versions).
#[test]
fn fmi3_equals_fmi2_bit_for_bit_and_serializes_the_same_bytes() {
    let (c3, c2) = (ready3(), ready2());
    let q_vrs: [u32; 5] = std::array::from_fn(|i| vr2(&format!("q[{}]", i + 1)));
    let tau_vrs: [u32; 5] = std::array::from_fn(|i| vr2(&format!("tau[{}]", i + 1)));
    for k in 0..400 {
        let t = k as f64 * DT;
        let q: Vec<f64> = (0..5)
            .map(|j| 0.1 * (j as f64 + 1.0) * (t + 0.3).sin())
            .collect();
        let mut tau2 = [0.0; 5];
        // SAFETY: live instances; arrays of the stated lengths.
        unsafe {
            assert_eq!(
                v3::fmi3SetFloat64(c3, [vr3("q")].as_ptr(), 1, q.as_ptr(), 5),
                fmi3Status::OK
            );
            assert_eq!(
                v2::fmi2SetReal(c2, q_vrs.as_ptr(), 5, q.as_ptr()),
                fmi2Status::OK
            );
            assert_eq!(
                v2::fmi2GetReal(c2, tau_vrs.as_ptr(), 5, tau2.as_mut_ptr()),
                fmi2Status::OK
            );
        }
        let tau3 = get3(c3, &[vr3("tau")], 5).unwrap();
        assert_eq!(
            tau3.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            tau2.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "step {k}"
        );
        assert_eq!(step3(c3, t), fmi3Status::OK);
        // SAFETY: live instance.
        let s2 = unsafe { v2::fmi2DoStep(c2, t, DT, fmi2True) };
        assert_eq!(s2, fmi2Status::OK);
    }
    // time (vr 0) and an array in one call: nValues = 1 + 5.
    let both = get3(c3, &[0, vr3("tau")], 6).unwrap();
    assert_eq!(both[0].to_bits(), (400.0 * DT).to_bits());
    // The same read in FMI 2.0 (a read computes the outputs, which the state holds).
    let mut tau2 = [0.0; 5];
    // SAFETY: live instance, arrays of 5.
    let s = unsafe { v2::fmi2GetReal(c2, tau_vrs.as_ptr(), 5, tau2.as_mut_ptr()) };
    assert_eq!(s, fmi2Status::OK);
    assert_eq!(both[1..], tau2[..]);
    let serialize = |get: &dyn Fn(*mut *mut c_void) -> i32,
                     size: &dyn Fn(*mut c_void, *mut usize) -> i32,
                     ser: &dyn Fn(*mut c_void, *mut u8, usize) -> i32| {
        let mut state = null_mut();
        assert_eq!(get(&mut state), 0);
        let mut n = 0;
        assert_eq!(size(state, &mut n), 0);
        let mut bytes = vec![0u8; n];
        assert_eq!(ser(state, bytes.as_mut_ptr(), n), 0);
        (state, bytes)
    };
    // SAFETY: live instances; buffers of the stated sizes; states made by these instances.
    unsafe {
        let (s3, b3) = serialize(
            &|s| v3::fmi3GetFMUState(c3, s).0,
            &|s, n| v3::fmi3SerializedFMUStateSize(c3, s, n).0,
            &|s, b, n| v3::fmi3SerializeFMUState(c3, s, b, n).0,
        );
        let (s2, b2) = serialize(
            &|s| v2::fmi2GetFMUstate(c2, s).0,
            &|s, n| v2::fmi2SerializedFMUstateSize(c2, s, n).0,
            &|s, b, n| v2::fmi2SerializeFMUstate(c2, s, b.cast(), n).0,
        );
        assert_eq!(b3, b2, "one serialized format for both versions");
        // Round trip in FMI 3.0: step on, restore the deserialized state, the same step again.
        let before = get3(c3, &[vr3("tau"), vr3("v_o")], 10).unwrap();
        assert_eq!(step3(c3, 400.0 * DT), fmi3Status::OK);
        let mut restored = null_mut();
        assert_eq!(
            v3::fmi3DeserializeFMUState(c3, b3.as_ptr(), b3.len(), &mut restored),
            fmi3Status::OK
        );
        assert_eq!(v3::fmi3SetFMUState(c3, restored), fmi3Status::OK);
        assert_eq!(get3(c3, &[vr3("tau"), vr3("v_o")], 10).unwrap(), before);
        for mut s in [s3, restored] {
            assert_eq!(v3::fmi3FreeFMUState(c3, &mut s), fmi3Status::OK);
            assert!(s.is_null());
        }
        let mut s2 = s2;
        assert_eq!(v2::fmi2FreeFMUstate(c2, &mut s2), fmi2Status::OK);
        v3::fmi3FreeInstance(c3);
        v2::fmi2FreeInstance(c2);
    }
}

#[test]
fn fmi3_guard_refuses_bad_calls_with_fmi3_error() {
    // Wrong token, event mode: NULL.
    assert!(instantiate3("{not-the-token}", false).is_null());
    assert!(instantiate3(&token(), true).is_null());
    let c = instantiate3(&token(), false);
    assert!(!c.is_null());
    let tau = vr3("tau");
    let mut out = [0.0; 5];
    // SAFETY: `c` is live; NULLs are what is tested; arrays outlive the calls.
    unsafe {
        // Illegal sequence: no get before initialization, no step before step mode.
        assert_eq!(get3(c, &[tau], 5), Err(fmi3Status::Error));
        assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        assert_eq!(step3(c, 0.0), fmi3Status::Error);
        assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        assert_eq!(
            v3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, -1.0),
            fmi3Status::Error,
            "stop before start"
        );
        assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        assert_eq!(
            v3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            fmi3Status::OK
        );
        // Array sizes: nValues must be the elements' count.
        assert_eq!(get3(c, &[tau], 4), Err(fmi3Status::Error));
        assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        assert_eq!(
            v3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            fmi3Status::OK
        );
        // NULL values with references, NULL instance.
        assert_eq!(
            v3::fmi3GetFloat64(c, [tau].as_ptr(), 1, null_mut(), 5),
            fmi3Status::Error
        );
        assert_eq!(
            v3::fmi3GetFloat64(null_mut(), [tau].as_ptr(), 1, out.as_mut_ptr(), 5),
            fmi3Status::Error
        );
        assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        assert_eq!(
            v3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            fmi3Status::OK
        );
        // Wrong type, time is not settable, no Float32 variables, an output is not settable.
        assert_eq!(
            v3::fmi3GetInt32(c, [tau].as_ptr(), 1, [0i32; 5].as_mut_ptr(), 5),
            fmi3Status::Error
        );
        for call in [
            v3::fmi3SetFloat64(c, [0].as_ptr(), 1, [1.0].as_ptr(), 1),
            v3::fmi3GetFloat32(c, [1].as_ptr(), 1, [0f32].as_mut_ptr(), 1),
            v3::fmi3SetFloat64(c, [tau].as_ptr(), 1, [0.0; 5].as_ptr(), 5),
            v3::fmi3EnterEventMode(c),
            v3::fmi3GetNumberOfContinuousStates(c, &mut 0),
            v3::fmi3ActivateModelPartition(c, 0, 0.0),
        ] {
            assert_eq!(call, fmi3Status::Error);
            assert_eq!(v3::fmi3Reset(c), fmi3Status::OK);
        }
        // No types without references: OK.
        assert_eq!(
            v3::fmi3GetUInt64(c, null(), 0, null_mut(), 0),
            fmi3Status::Error,
            "Get is illegal in Instantiated even for no references"
        );
        let name = CString::new("me").unwrap();
        assert!(v3::fmi3InstantiateModelExchange(
            name.as_ptr(),
            null(),
            null(),
            false,
            false,
            null_mut(),
            None
        )
        .is_null());
        v3::fmi3FreeInstance(c);
        v3::fmi3FreeInstance(null_mut());
    }
}
