//! The FMU through its C ABI, in-process: the same `fmi2*` functions a host calls.
//! Cross-tool checks (fmpy validate/simulate, exported symbols, logs, another process) are in
//! `tests/python/`, on the packaged `.fmu`.

#![allow(unsafe_code, clippy::unwrap_used)]

use std::ffi::CString;
use std::ptr::{null, null_mut};

use exo_controller::description;
use exo_controller::exports::*;
use exo_controller::variables::all;
use fmi_export::ffi::{
    fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False, fmi2Status, fmi2True, fmi2Type,
};

const DT: f64 = 1.25e-4;

fn vr(name: &str) -> u32 {
    all()
        .find(|v| v.name() == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn joints(base: &str) -> [u32; 5] {
    std::array::from_fn(|i| vr(&format!("{base}[{}]", i + 1)))
}

fn instantiate_with(guid: &str) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let guid = CString::new(guid).unwrap();
    let uri = CString::new("file:///tmp/nowhere/resources").unwrap();
    // SAFETY: valid NUL-terminated strings and callbacks that outlive the call.
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            uri.as_ptr(),
            &fmi2CallbackFunctions::NONE,
            fmi2False,
            fmi2False,
        )
    }
}

/// An instance ready to step, with the internal reference on.
fn ready() -> fmi2Component {
    let c = instantiate_with(&description::guid());
    assert!(!c.is_null());
    let internal = [vr("use_internal_reference")];
    // SAFETY: `c` is a live instance; pointers refer to live locals of the right length.
    unsafe {
        assert_eq!(
            fmi2SetBoolean(c, internal.as_ptr(), 1, [fmi2True].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2Status::OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
    }
    c
}

fn set(c: fmi2Component, vrs: &[u32], values: &[f64]) -> fmi2Status {
    // SAFETY: live instance, equal-length slices.
    unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

fn get(c: fmi2Component, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: live instance, equal-length buffers.
    let status = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    if status == fmi2Status::OK {
        Ok(out)
    } else {
        Err(status)
    }
}

fn step(c: fmi2Component, t: f64) -> fmi2Status {
    // SAFETY: live instance.
    unsafe { fmi2DoStep(c, t, DT, fmi2True) }
}

fn free(c: fmi2Component) {
    // SAFETY: live instance, not used afterwards.
    unsafe { fmi2FreeInstance(c) }
}

/// The native closed loop of section 4.1, first second, as the recorded plant trajectory.
fn native_run() -> exo_sim::Recording {
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(format!(
        "{root}/models/scenarios/4.1-fixed-time-tracking.toml"
    ))
    .unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(1.0));
    let scenario = exo_sim::Scenario::from_table(table).unwrap();
    assert_eq!(scenario.simulation.control_period_s, DT);
    let k = exo_model::PaperConstants::from_toml_str(
        &std::fs::read_to_string(format!("{root}/models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    scenario.build(&k, &k).unwrap().run().unwrap()
}

#[test]
fn model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription.xml", env!("CARGO_MANIFEST_DIR"));
    let generated = description::model_description();
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let golden = std::fs::read_to_string(&path).unwrap();
    assert!(
        golden == generated,
        "modelDescription.xml differs from the generated one; rerun with BLESS=1 and review the diff"
    );
    assert!(generated.contains(&format!("guid=\"{}\"", description::guid())));
}

/// Drives the FMU with the recorded q, q̇ and returns the largest relative difference of τ, v_o
/// and e1 from the native run. With `reference_inputs` the reference comes in through q_ref,
/// qd_ref, qdd_ref (ẍ_d = −x_d for sin(t + iπ/5)); without, the FMU's internal generator runs at
/// the FMU's own time, which must be the same grid k·T.
fn largest_difference(recording: &exo_sim::Recording, reference_inputs: bool) -> f64 {
    let c = ready();
    if reference_inputs {
        // SAFETY: live instance; a fixed parameter may not change after initialization, so reset.
        unsafe {
            assert_eq!(fmi2Reset(c), fmi2Status::OK);
            assert_eq!(
                fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
                fmi2Status::OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        }
    }
    let (q, qd, tau, v_o, e1) = (
        joints("q"),
        joints("qd"),
        joints("tau"),
        joints("v_o"),
        joints("e1"),
    );
    let (q_ref, qd_ref, qdd_ref) = (joints("q_ref"), joints("qd_ref"), joints("qdd_ref"));
    let mut worst = 0.0_f64;
    for (k, s) in recording.samples.iter().enumerate() {
        assert_eq!(set(c, &q, s.q.as_slice()), fmi2Status::OK);
        assert_eq!(set(c, &qd, s.qd.as_slice()), fmi2Status::OK);
        if reference_inputs {
            set(c, &q_ref, s.q_ref.as_slice());
            set(c, &qd_ref, s.qd_ref.as_slice());
            set(c, &qdd_ref, (-s.q_ref).as_slice());
        }
        for (vrs, native) in [(&tau, &s.tau), (&v_o, &s.v_o), (&e1, &s.e1)] {
            let fmu = get(c, vrs).unwrap();
            for (a, b) in fmu.iter().zip(native.iter()) {
                worst = worst.max((a - b).abs() / (1.0 + b.abs()));
            }
        }
        assert_eq!(step(c, k as f64 * DT), fmi2Status::OK, "step {k}");
    }
    free(c);
    worst
}

#[test]
fn the_fmu_reproduces_the_native_controller() {
    let recording = native_run();
    let exact = largest_difference(&recording, true);
    let internal = largest_difference(&recording, false);
    eprintln!("FMU vs native over {} steps: {exact:e} (reference inputs), {internal:e} (internal reference)", recording.samples.len());
    assert!(exact <= 1e-12, "FMU and native differ by {exact:e}");
    assert!(
        internal <= 1e-6,
        "internal reference: FMU and native differ by {internal:e}"
    );
}

#[test]
fn two_instances_are_independent_and_states_restore_exactly() {
    let recording = native_run();
    let (q, qd, tau) = (joints("q"), joints("qd"), joints("tau"));
    let drive = |c: fmi2Component, range: std::ops::Range<usize>| -> Vec<f64> {
        let mut out = Vec::new();
        for k in range {
            let s = &recording.samples[k];
            set(c, &q, s.q.as_slice());
            set(c, &qd, s.qd.as_slice());
            out.extend(get(c, &tau).unwrap());
            assert_eq!(step(c, k as f64 * DT), fmi2Status::OK);
        }
        out
    };
    let (a, b) = (ready(), ready());
    let a_first = drive(a, 0..300);
    set(b, &q, &[3.0; 5]);
    let _ = get(b, &tau).unwrap();
    assert_eq!(step(b, 0.0), fmi2Status::OK);
    let lone = ready();
    assert_eq!(
        drive(lone, 0..300),
        a_first,
        "instance B changed instance A"
    );

    // Save A at step 300, run on, restore, and run the same steps again: bit-identical.
    let mut saved: fmi2FMUstate = null_mut();
    // SAFETY: live instance and a writable state slot.
    let status = unsafe { fmi2GetFMUstate(a, &mut saved) };
    assert_eq!(status, fmi2Status::OK);
    let first = drive(a, 300..600);
    // SAFETY: `saved` came from fmi2GetFMUstate of the same model.
    let status = unsafe { fmi2SetFMUstate(a, saved) };
    assert_eq!(status, fmi2Status::OK);
    assert_eq!(drive(a, 300..600), first);

    // Serialize, restore into a fresh instance, continue: bit-identical.
    let mut size = 0usize;
    // SAFETY: live instance, live state, writable size.
    let status = unsafe { fmi2SerializedFMUstateSize(a, saved, &mut size) };
    assert_eq!(status, fmi2Status::OK);
    let mut blob = vec![0 as std::ffi::c_char; size];
    // SAFETY: `blob` has `size` writable bytes.
    let status = unsafe { fmi2SerializeFMUstate(a, saved, blob.as_mut_ptr(), size) };
    assert_eq!(status, fmi2Status::OK);
    let fresh = ready();
    let mut restored: fmi2FMUstate = null_mut();
    // SAFETY: `blob` has `size` readable bytes; `restored` is a writable NULL slot.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh, blob.as_ptr(), size, &mut restored),
            fmi2Status::OK
        );
        assert_eq!(fmi2SetFMUstate(fresh, restored), fmi2Status::OK);
    }
    assert_eq!(drive(fresh, 300..600), first);

    // A damaged blob is refused, the target state untouched.
    blob[0] ^= 0x55;
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh, blob.as_ptr(), size, &mut restored),
            fmi2Status::Error
        );
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh, blob.as_ptr(), 3, &mut restored),
            fmi2Status::Error
        );
        assert_eq!(fmi2FreeFMUstate(a, &mut saved), fmi2Status::OK);
        assert!(saved.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
    }
    for c in [a, b, lone, fresh] {
        free(c);
    }
}

/// A tunable gain changes the law between steps and keeps the observer state.
#[test]
fn tunable_gains_change_between_steps() {
    let (a, b) = (ready(), ready());
    let (q, tau, w_like) = (joints("q"), joints("tau"), joints("s_o"));
    for c in [a, b] {
        set(c, &q, &[0.2, 0.1, 0.0, -0.1, 0.3]);
        let _ = get(c, &tau).unwrap();
        assert_eq!(step(c, 0.0), fmi2Status::OK);
    }
    assert_eq!(set(a, &[vr("k1")], &[3.0]), fmi2Status::OK);
    let (ta, tb) = (get(a, &tau).unwrap(), get(b, &tau).unwrap());
    assert_ne!(ta, tb, "k1 = 3 changes the torque");
    assert_eq!(
        get(a, &w_like).unwrap(),
        get(b, &w_like).unwrap(),
        "the observer state is kept"
    );
    let k1 = get(a, &[vr("k1")]).unwrap();
    assert_eq!(k1, vec![3.0]);
    free(a);
    free(b);
}

#[test]
fn bad_calls_are_errors_not_crashes() {
    assert!(
        instantiate_with("{00000000-0000-0000-0000-000000000000}").is_null(),
        "wrong GUID"
    );

    let c = instantiate_with(&description::guid());
    assert_eq!(
        step(c, 0.0),
        fmi2Status::Error,
        "fmi2DoStep before initialization"
    );
    let m1 = [vr("m1")];
    // SAFETY: live instance, one-element arrays.
    unsafe {
        assert_eq!(
            fmi2SetInteger(c, m1.as_ptr(), 1, [4].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(
            fmi2ExitInitializationMode(c),
            fmi2Status::Error,
            "m1 = 4 is even"
        );
        assert_eq!(
            fmi2Reset(c),
            fmi2Status::OK,
            "an errored instance can be reset"
        );
    }
    free(c);

    let c = ready();
    // SAFETY: live instance; NULL pointers with n > 0 must be refused, not read.
    unsafe {
        assert_eq!(fmi2GetReal(c, null(), 3, null_mut()), fmi2Status::Error);
    }
    let c = ready();
    let m1 = [vr("m1")];
    // SAFETY: live instance, one-element arrays.
    let status = unsafe { fmi2SetInteger(c, m1.as_ptr(), 1, [7].as_ptr()) };
    assert_eq!(
        status,
        fmi2Status::Error,
        "fixed parameter after initialization"
    );
    let c = ready();
    assert_eq!(
        set(c, &[vr("k1")], &[-1.0]),
        fmi2Status::Error,
        "tunable gain breaking k1 > 0"
    );
    let c = ready();
    assert_eq!(
        set(c, &[9999], &[1.0]),
        fmi2Status::Error,
        "unknown value reference"
    );
    let c = ready();
    assert_eq!(
        set(c, &[vr("q[2]")], &[f64::NAN]),
        fmi2Status::Error,
        "NaN input"
    );
    // Terminated, but outputs stay readable: the NaN was not stored, so tau is finite.
    assert_eq!(get(c, &[vr("q[2]")]), Ok(vec![0.0]), "NaN not stored");
    let tau = get(c, &joints("tau")).unwrap();
    assert!(tau.iter().all(|t| t.is_finite()), "{tau:?}");
    assert_eq!(
        step(c, 0.0),
        fmi2Status::Error,
        "the instance is terminated after an error"
    );
    let c = ready();
    // SAFETY: live instance.
    let status = unsafe { fmi2DoStep(c, 0.5, DT, fmi2True) };
    assert_eq!(status, fmi2Status::Error, "time jump");
    let c = ready();
    // SAFETY: live instance.
    let status = unsafe { fmi2DoStep(c, 0.0, -DT, fmi2True) };
    assert_eq!(status, fmi2Status::Error, "negative step");
    // SAFETY: NULL instances are refused.
    unsafe {
        assert_eq!(fmi2DoStep(null_mut(), 0.0, DT, fmi2True), fmi2Status::Error);
        fmi2FreeInstance(null_mut());
    }
}

/// A Get or Set of several references (a run of consecutive ones, across groups, or in any order)
/// is the same as one reference at a time: a Set stores every value before the first refused one
/// and none after it.
#[test]
fn several_references_at_once_act_as_one_at_a_time() {
    let (q, qd) = (joints("q"), joints("qd"));
    let c = ready();
    let q_values = [0.1, -0.2, 0.3, -0.4, 0.5];
    let shuffled = [q[2], q[0], q[4], q[1], q[3]];
    assert_eq!(
        set(c, &shuffled, &[0.3, 0.1, 0.5, -0.2, -0.4]),
        fmi2Status::OK
    );
    assert_eq!(get(c, &q), Ok(q_values.to_vec()));
    // One run across q_ref, qd_ref, qdd_ref and into the outputs: each element as read alone.
    let first = vr("qdd_ref[1]");
    let run: Vec<u32> = (first..first + 10).collect();
    let together = get(c, &run).unwrap();
    let alone: Vec<f64> = run.iter().map(|v| get(c, &[*v]).unwrap()[0]).collect();
    assert_eq!(together, alone);
    assert_eq!(run[5], vr("tau[1]"));
    assert!(together[5..].iter().any(|t| *t != 0.0), "{together:?}");
    // q[1..5], qd[1..5] as one run with a NaN at qd[3]: q and qd[1..2] are set, qd[3..5] not.
    let c = ready();
    let mut values = q_values.to_vec();
    values.extend([0.01, 0.02, f64::NAN, 0.04, 0.05]);
    let all: Vec<u32> = q.iter().chain(&qd).copied().collect();
    assert_eq!(qd[0], q[4] + 1, "q and qd are consecutive");
    assert_eq!(set(c, &all, &values), fmi2Status::Error);
    assert_eq!(get(c, &q), Ok(q_values.to_vec()));
    assert_eq!(get(c, &qd), Ok(vec![0.01, 0.02, 0.0, 0.0, 0.0]));
    // A run from an input into an output: the input is set, then the output refused.
    let c = ready();
    let last_input = vr("qdd_ref[5]");
    assert_eq!(vr("tau[1]"), last_input + 1);
    assert_eq!(
        set(c, &[last_input, last_input + 1], &[0.7, 1.0]),
        fmi2Status::Error
    );
    assert_eq!(get(c, &[last_input]), Ok(vec![0.7]));
}

/// With `torque_limited` the torque stays within `tau_max`; without, the same step exceeds it.
#[test]
fn torque_limits_clip_the_output() {
    let (q, tau) = (joints("q"), joints("tau"));
    let far = [1.0, 1.0, 1.0, 1.0, 1.0];
    let free_run = ready();
    set(free_run, &q, &far);
    let unclipped = get(free_run, &tau).unwrap();
    let limits = [97.6, 186.4, 89.4, 24.2, 20.1];
    assert!(
        unclipped.iter().zip(limits).any(|(t, l)| t.abs() > l),
        "{unclipped:?}"
    );

    let c = instantiate_with(&description::guid());
    let (internal, limited) = ([vr("use_internal_reference")], [vr("torque_limited")]);
    // SAFETY: live instance; one-element arrays.
    unsafe {
        fmi2SetBoolean(c, internal.as_ptr(), 1, [fmi2True].as_ptr());
        fmi2SetBoolean(c, limited.as_ptr(), 1, [fmi2True].as_ptr());
        fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        fmi2EnterInitializationMode(c);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
    }
    set(c, &q, &far);
    let clipped = get(c, &tau).unwrap();
    for ((t, l), u) in clipped.iter().zip(limits).zip(&unclipped) {
        assert!(t.abs() <= l, "{t} beyond {l}");
        assert_eq!(*t, u.clamp(-l, l));
    }
    free(free_run);
    free(c);
}

/// Where the gains are validated (fmu/README.md, ARCHITECTURE.md): when the controller is first
/// needed, at the first fmi2GetReal of an output in initialization mode, or at
/// fmi2ExitInitializationMode if the host reads nothing there. Then a second fmi2Terminate (a
/// host's cleanup after the error) is a warning no-op.
#[test]
fn gains_are_validated_at_the_first_output_read_or_at_exit_initialization() {
    for read_in_initialization in [true, false] {
        let c = instantiate_with(&description::guid());
        assert!(!c.is_null());
        assert_eq!(
            set(c, &[vr("k1")], &[-1.0]),
            fmi2Status::OK,
            "stored, not yet checked"
        );
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
                fmi2Status::OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        }
        if read_in_initialization {
            assert_eq!(
                get(c, &joints("tau")),
                Err(fmi2Status::Error),
                "first output read"
            );
        } else {
            // SAFETY: live instance.
            let status = unsafe { fmi2ExitInitializationMode(c) };
            assert_eq!(status, fmi2Status::Error, "exit initialization");
        }
        for _ in 0..2 {
            // SAFETY: live instance.
            let status = unsafe { fmi2Terminate(c) };
            assert_eq!(
                status,
                fmi2Status::Warning,
                "terminate after the error: a no-op"
            );
        }
        assert_eq!(step(c, 0.0), fmi2Status::Error, "still terminated");
        free(c);
    }
}
