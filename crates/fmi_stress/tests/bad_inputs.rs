//! Bad measurements and torque limits at the controller FMU's boundary, and the plant FMUs'
//! acceleration under overflowing torques (the fuzzer's finding, seed 20260101).

#![allow(unsafe_code)]

use std::ffi::CString;

use fmi_ffi::fmi2::{fmi2Component, fmi2False, fmi2Status, fmi2True};
use fmi_import::Fmu;
use fmi_stress::closed_loop::{self, LoopSetup, JOINTS};
use fmi_stress::fuzz::STEP_S;
use fmi_stress::raw::LogCounters;
use fmi_stress::{built_fmu, FmuUnderTest};

fn open_raw(name: &str) -> FmuUnderTest {
    FmuUnderTest::open(&built_fmu(name))
        .unwrap_or_else(|e| panic!("{e} (build it with `bash fmu/{name}/build.sh`)"))
}

/// An instance after fmi2ExitInitializationMode, or the FMU's log line.
fn ready(fmu: &FmuUnderTest, log: &mut LogCounters) -> fmi2Component {
    let name = CString::new("bad-inputs").unwrap_or_default();
    let c = fmu.instantiate(&name, log);
    assert!(!c.is_null(), "instantiate: {}", log.last());
    let f = fmu.f;
    // SAFETY: `c` is live; scalar arguments.
    unsafe {
        assert_eq!(
            (f.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2Status::OK
        );
        assert_eq!((f.enter_initialization_mode)(c), fmi2Status::OK);
        assert_eq!(
            (f.exit_initialization_mode)(c),
            fmi2Status::OK,
            "{}",
            log.last()
        );
    }
    c
}

fn get(fmu: &FmuUnderTest, c: fmi2Component, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: live instance, equal-length buffers.
    let s = unsafe { (fmu.f.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    (s, out)
}

fn set(fmu: &FmuUnderTest, c: fmi2Component, vrs: &[u32], values: &[f64]) -> fmi2Status {
    assert_eq!(vrs.len(), values.len());
    // SAFETY: live instance, equal-length buffers.
    unsafe { (fmu.f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

fn joint_vrs(fmu: &FmuUnderTest, base: &str) -> Vec<u32> {
    (1..=JOINTS)
        .map(|j| {
            fmu.vr(&format!("{base}[{j}]"))
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect()
}

#[test]
fn a_non_finite_measurement_is_an_error_with_a_message_and_never_a_nan_torque() {
    let fmu = open_raw("exo_controller");
    let tau = joint_vrs(&fmu, "tau");
    let mut tried = 0;
    for base in ["q", "qd"] {
        for (j, vr) in joint_vrs(&fmu, base).into_iter().enumerate() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut log = LogCounters::new();
                let c = ready(&fmu, &mut log);
                let (s, before) = get(&fmu, c, &tau);
                assert_eq!(s, fmi2Status::OK);
                let errors = log.at_error_or_worse;
                assert_eq!(
                    set(&fmu, c, &[vr], &[bad]),
                    fmi2Status::Error,
                    "{base}[{}] = {bad}",
                    j + 1
                );
                assert_eq!(log.at_error_or_worse, errors + 1, "no error logged");
                let name = format!("{base}[{}]", j + 1);
                let message = log.last();
                assert!(
                    message.contains(&format!("non-finite {name} = {bad}"))
                        && message.contains("must be finite"),
                    "{message}"
                );
                // The instance is terminated; its outputs stay readable and finite (the bad value
                // was not stored), and it does not step.
                let (s, after) = get(&fmu, c, &tau);
                assert_eq!(s, fmi2Status::OK);
                assert!(
                    after.iter().all(|t| t.is_finite()) && after == before,
                    "{after:?}"
                );
                // SAFETY: live instance.
                let stepped = unsafe { (fmu.f.do_step)(c, 0.0, STEP_S, fmi2True) };
                assert_eq!(stepped, fmi2Status::Error);
                // SAFETY: live instance, not used again.
                unsafe { (fmu.f.free_instance)(c) };
                tried += 1;
            }
        }
    }
    assert_eq!(tried, 30);
}

#[test]
fn torque_limits_hold_on_every_step_of_a_closed_loop() {
    let controller = Fmu::from_file(built_fmu("exo_controller")).unwrap_or_else(|e| panic!("{e}"));
    let plant = Fmu::from_file(built_fmu("exo_plant_paper")).unwrap_or_else(|e| panic!("{e}"));
    // Tight limits, so the law saturates at the start of section 4.1 (the unlimited peak is
    // tens of N·m).
    let tau_max = [8.0, 12.0, 6.0, 2.0, 1.5];
    let steps = 4000;
    let setup = LoopSetup {
        q0: [0.0; JOINTS],
        steps,
        tau_max: Some(tau_max),
    };
    let limited =
        closed_loop::run(&controller, &plant, "limited", &setup).unwrap_or_else(|e| panic!("{e}"));
    let mut saturated = 0;
    for (k, tau) in limited.tau.chunks(JOINTS).enumerate() {
        for j in 0..JOINTS {
            assert!(
                tau[j].abs() <= tau_max[j],
                "step {k}: |tau[{}]| = {} > {}",
                j + 1,
                tau[j].abs(),
                tau_max[j]
            );
            saturated += usize::from(tau[j].abs() == tau_max[j]);
        }
    }
    assert_eq!(limited.tau.len(), steps * JOINTS);
    assert!(
        saturated > 100,
        "the limits were hit only {saturated} times: the test would not see a missing clip"
    );
    // Without limits the same loop exceeds them, so the limits did the work.
    let free = closed_loop::run(
        &controller,
        &plant,
        "free",
        &LoopSetup {
            tau_max: None,
            ..setup
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let exceeded = free
        .tau
        .chunks(JOINTS)
        .any(|t| (0..JOINTS).any(|j| t[j].abs() > tau_max[j]));
    assert!(exceeded);
}

#[test]
fn an_overflowing_input_torque_gives_an_error_not_a_nan_acceleration() {
    for name in ["exo_plant_paper", "exo_plant_rapier"] {
        let fmu = open_raw(name);
        let mut log = LogCounters::new();
        let c = ready(&fmu, &mut log);
        let (tau, tau_d, qdd) = (
            joint_vrs(&fmu, "tau"),
            joint_vrs(&fmu, "tau_d"),
            joint_vrs(&fmu, "qdd"),
        );
        assert_eq!(set(&fmu, c, &tau[1..2], &[1e308]), fmi2Status::OK);
        assert_eq!(set(&fmu, c, &tau_d[1..2], &[-1e308]), fmi2Status::OK);
        let (s, values) = get(&fmu, c, &qdd);
        assert_eq!(s, fmi2Status::Error, "{name}: qdd = {values:?}");
        let message = log.last();
        assert!(
            message.contains("is not finite") && message.contains("qdd["),
            "{name}: {message}"
        );
        // SAFETY: live instance, not used again.
        unsafe { (fmu.f.free_instance)(c) };
    }
}
