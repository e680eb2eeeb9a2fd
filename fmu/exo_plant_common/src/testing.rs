//! The checks both plant FMUs' tests run, on the built `.fmu` through [`fmi_import`] (the same
//! binary and the same `fmi2*` calls a host makes; log lines come back through its C logger).
//!
//! Every check panics with a message saying what differed; they are meant for `#[test]`s.

#![allow(clippy::unwrap_used, clippy::missing_panics_doc)]

use std::path::PathBuf;

use exo_model::{ArmState, JointVector, N_JOINTS};
use exo_sim::{Plant, Scenario};
use fmi_import::{Fmi2Error, Fmu, Instance, Stepping};

use crate::{Parameters, PlantKind, DEFAULT_STEP_S};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Scenario 4.1 as the native loop reads it.
pub fn scenario_4_1() -> Scenario {
    let path = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    Scenario::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Loads `target/fmu/<id>.fmu` and checks that it is the current build (same GUID as `guid`).
pub fn open<K: PlantKind>() -> Fmu {
    let id = K::MODEL_IDENTIFIER;
    let path = repo().join(format!("target/fmu/{id}.fmu"));
    let hint = format!("build it with `bash fmu/{id}/build.sh`");
    assert!(path.is_file(), "{} not found: {hint}", path.display());
    let fmu = Fmu::from_file(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()));
    assert_eq!(
        fmu.description().guid,
        crate::description::<K, N_JOINTS>().guid(),
        "{} is stale (another GUID than this source): {hint}",
        path.display()
    );
    fmu
}

/// The value references of `name[1]`..`name[5]`.
pub fn joints(fmu: &Fmu, name: &str) -> [u32; N_JOINTS] {
    std::array::from_fn(|i| fmu.vr_by_name(&format!("{name}[{}]", i + 1)).unwrap())
}

/// An instance with Integer parameters `integers` set, initialized at t = 0.
pub fn start(
    fmu: &Fmu,
    name: &str,
    integers: &[(&str, i32)],
) -> Result<Instance<Stepping>, Fmi2Error> {
    let mut inst = fmu.instantiate(name)?;
    for (parameter, value) in integers {
        inst.set_integer_by_name(parameter, *value)?;
    }
    inst.setup_experiment(None, 0.0, None)?;
    inst.enter_initialization_mode()?.exit_initialization_mode()
}

/// A torque sequence that keeps the arm moving without leaving its bounds (N·m).
pub fn torques(n: usize) -> Vec<JointVector> {
    (0..n)
        .map(|k| JointVector::from_fn(|i, _| 8.0 * (0.01 * k as f64 + i as f64).sin()))
        .collect()
}

fn read_state(inst: &mut Instance<Stepping>, q: &[u32], qd: &[u32]) -> ArmState {
    let mut state = ArmState::default();
    inst.get_real(q, state.q.as_mut_slice()).unwrap();
    inst.get_real(qd, state.qd.as_mut_slice()).unwrap();
    state
}

/// Steps `k0..k0 + torques.len()` with `tau = torques[k]` (and `tau_d`) and h = 1.25e-4 s; the
/// state after each step.
pub fn drive(
    fmu: &Fmu,
    inst: &mut Instance<Stepping>,
    k0: usize,
    torques: &[JointVector],
    tau_d: &JointVector,
) -> Vec<ArmState> {
    let (tau_vr, tau_d_vr, q, qd) = (
        joints(fmu, "tau"),
        joints(fmu, "tau_d"),
        joints(fmu, "q"),
        joints(fmu, "qd"),
    );
    inst.set_real(&tau_d_vr, tau_d.as_slice()).unwrap();
    torques
        .iter()
        .enumerate()
        .map(|(j, tau)| {
            inst.set_real(&tau_vr, tau.as_slice()).unwrap();
            let t = (k0 + j) as f64 * DEFAULT_STEP_S;
            inst.do_step(t, DEFAULT_STEP_S)
                .unwrap_or_else(|e| panic!("step {}: {e}", k0 + j));
            read_state(inst, &q, &qd)
        })
        .collect()
}

fn bits(states: &[ArmState]) -> Vec<u64> {
    states
        .iter()
        .flat_map(|s| s.q.iter().chain(s.qd.iter()).map(|x| x.to_bits()))
        .collect()
}

/// The first step at which two runs differ in any bit of q or q̇, with both states.
fn first_difference(a: &[ArmState], b: &[ArmState]) -> Option<(usize, ArmState, ArmState)> {
    if a.len() != b.len() {
        return Some((
            a.len().min(b.len()),
            ArmState::default(),
            ArmState::default(),
        ));
    }
    (0..a.len())
        .find(|&k| bits(&a[k..=k]) != bits(&b[k..=k]))
        .map(|k| (k, a[k], b[k]))
}

fn assert_same(what: &str, a: &[ArmState], b: &[ArmState]) {
    if let Some((k, x, y)) = first_difference(a, b) {
        panic!("{what}: first difference after step {k}:\n  {x:?}\nvs\n  {y:?}");
    }
}

/// With the defaults, the parameters are scenario 4.1's plant load and initial state, bit for bit.
pub fn defaults_are_scenario_4_1<K: PlantKind>() {
    let scenario = scenario_4_1();
    let p = Parameters::<N_JOINTS>::start_values(K::table());
    assert_eq!(p.load(), scenario.plant_load());
    let (ours, theirs) = (p.initial_state(), scenario.initial_arm_state());
    assert_eq!(bits(&[ours]), bits(&[theirs]), "{ours:?} vs {theirs:?}");
    assert_eq!(p.max_abs_q, scenario.simulation.max_abs_q_rad);
    assert_eq!(p.max_abs_qd, scenario.simulation.max_abs_qd_rad_per_s);
}

/// The FMU with default parameters (and `integers`) stepped with [`torques`] equals `native`
/// stepped with the same torques, bit for bit; with a constant `tau_d` input it equals `native2`
/// stepped with τ − τ_d. Returns the number of steps compared.
pub fn steps_like_native(
    fmu: &Fmu,
    integers: &[(&str, i32)],
    mut native: impl Plant,
    mut native2: impl Plant,
    n: usize,
) -> usize {
    let torques = torques(n);
    let mut inst = start(fmu, "native_agreement", integers).unwrap();
    // Before the first step the outputs are q0, qd0.
    let before = read_state(&mut inst, &joints(fmu, "q"), &joints(fmu, "qd"));
    assert_same("state before the first step", &[before], &[native.state()]);
    let fmu_run = drive(fmu, &mut inst, 0, &torques, &JointVector::zeros());
    let native_run: Vec<ArmState> = torques
        .iter()
        .map(|tau| {
            native.step(tau, DEFAULT_STEP_S).unwrap();
            native.state()
        })
        .collect();
    assert_same("FMU vs native plant", &fmu_run, &native_run);

    let tau_d = JointVector::from_fn(|i, _| 0.25 * (i as f64 + 1.0));
    let mut inst = start(fmu, "native_agreement_tau_d", integers).unwrap();
    let fmu_run = drive(fmu, &mut inst, 0, &torques, &tau_d);
    let native_run: Vec<ArmState> = torques
        .iter()
        .map(|tau| {
            native2.step(&(tau - tau_d), DEFAULT_STEP_S).unwrap();
            native2.state()
        })
        .collect();
    assert_same(
        "FMU with a tau_d input vs native plant under tau - tau_d",
        &fmu_run,
        &native_run,
    );
    n
}

/// Get/set FMU state rolls a run back bit for bit; serialize → deserialize in a fresh instance
/// continues bit for bit.
pub fn states_restore_exactly(fmu: &Fmu, integers: &[(&str, i32)]) {
    let (split, n) = (200, 400);
    let torques = torques(n);
    let zero = JointVector::zeros();
    let mut a = start(fmu, "A", integers).unwrap();
    drive(fmu, &mut a, 0, &torques[..split], &zero);
    let saved = a.get_fmu_state().unwrap();
    let first = drive(fmu, &mut a, split, &torques[split..], &zero);
    a.set_fmu_state(&saved).unwrap();
    let again = drive(fmu, &mut a, split, &torques[split..], &zero);
    assert_same("after fmi2SetFMUstate", &first, &again);

    let blob = a.serialize_fmu_state(&saved).unwrap();
    let mut fresh = start(fmu, "fresh", integers).unwrap();
    let state = fresh.deserialize_fmu_state(&blob).unwrap();
    fresh.set_fmu_state(&state).unwrap();
    let restored = drive(fmu, &mut fresh, split, &torques[split..], &zero);
    assert_same(
        "after deserialization in a fresh instance",
        &first,
        &restored,
    );
    // A damaged blob is refused.
    let mut damaged = blob.clone();
    damaged[0] ^= 0x55;
    let e = fresh.deserialize_fmu_state(&damaged).unwrap_err();
    assert!(e.to_string().contains("magic"), "{e}");
}

/// Two instances stepped alternately give the same results as one alone.
pub fn instances_are_independent(fmu: &Fmu, integers: &[(&str, i32)]) {
    let torques = torques(100);
    let zero = JointVector::zeros();
    let mut alone = start(fmu, "alone", integers).unwrap();
    let want = drive(fmu, &mut alone, 0, &torques, &zero);
    let (mut a, mut b) = (
        start(fmu, "A", integers).unwrap(),
        start(fmu, "B", integers).unwrap(),
    );
    let mut got = Vec::new();
    for (k, tau) in torques.iter().enumerate() {
        got.extend(drive(fmu, &mut a, k, std::slice::from_ref(tau), &zero));
        drive(fmu, &mut b, k, &[-tau * 3.0], &zero);
    }
    assert_same("instance A beside B vs alone", &got, &want);
}

fn assert_error_names(e: &Fmi2Error, what: &str, needle: &str) {
    let text = e.to_string();
    assert!(
        matches!(
            e,
            Fmi2Error::Error { .. } | Fmi2Error::InstantiationFailed { .. }
        ),
        "{what}: expected fmi2Error, got {text}"
    );
    assert!(
        text.contains(needle),
        "{what}: the log line does not name {needle:?}: {text}"
    );
}

/// NaN inputs and parameters, a bad Integer parameter, setting an output or a fixed parameter
/// after initialization, a time jump and a non-zero start time: fmi2Error with a log line naming
/// the variable or the rule, never a crash. `bad_integer` is an out-of-range value of one of the
/// FMU's own parameters.
pub fn bad_calls_are_errors(fmu: &Fmu, integers: &[(&str, i32)], bad_integer: (&str, i32)) {
    let mut inst = start(fmu, "nan_input", integers).unwrap();
    let e = inst
        .set_real(&[fmu.vr_by_name("tau[2]").unwrap()], &[f64::NAN])
        .unwrap_err();
    assert_error_names(&e, "tau[2] = NaN", "`tau[2]` must be finite");
    let e = inst.do_step(0.0, DEFAULT_STEP_S).unwrap_err();
    assert_error_names(&e, "step after an error", "illegal call sequence");
    let mut inst = start(fmu, "inf_input", integers).unwrap();
    let e = inst
        .set_real(&[fmu.vr_by_name("tau_d[5]").unwrap()], &[f64::INFINITY])
        .unwrap_err();
    assert_error_names(&e, "tau_d[5] = inf", "`tau_d[5]` must be finite");

    let mut inst = fmu.instantiate("bad_integer").unwrap();
    let e = inst
        .set_integer_by_name(bad_integer.0, bad_integer.1)
        .unwrap_err();
    assert_error_names(&e, "bad Integer parameter", &format!("`{}`", bad_integer.0));
    let mut inst = fmu.instantiate("nan_parameter").unwrap();
    let e = inst.set_real_by_name("k_s", f64::NAN).unwrap_err();
    assert_error_names(&e, "k_s = NaN", "`k_s` must be finite");
    let mut inst = fmu.instantiate("bad_bound").unwrap();
    let e = inst.set_real_by_name("max_abs_q", 0.0).unwrap_err();
    assert_error_names(&e, "max_abs_q = 0", "`max_abs_q` must be > 0");

    let mut inst = start(fmu, "fixed", integers).unwrap();
    let e = inst.set_real_by_name("q0[1]", 0.0).unwrap_err();
    assert_error_names(
        &e,
        "fixed parameter after initialization",
        "`q0[1]` is fixed",
    );
    let mut inst = start(fmu, "output", integers).unwrap();
    let e = inst.set_real_by_name("q[1]", 0.0).unwrap_err();
    assert_error_names(&e, "setting an output", "`q[1]` is an output");
    let mut inst = start(fmu, "jump", integers).unwrap();
    let e = inst.do_step(0.5, DEFAULT_STEP_S).unwrap_err();
    assert_error_names(&e, "time jump", "does not match the FMU time");
}

/// An experiment starting at t0 = 1.5 s equals `native` moved to t0 (its disturbance and human intent
/// are functions of absolute time), stepped with the same torques, bit for bit.
pub fn starts_at_any_time(fmu: &Fmu, integers: &[(&str, i32)], mut native: impl Plant + SetTime) {
    let t0 = 1.5;
    let mut inst = fmu.instantiate("t0").unwrap();
    for (parameter, value) in integers {
        inst.set_integer_by_name(parameter, *value).unwrap();
    }
    inst.setup_experiment(None, t0, None).unwrap();
    let mut inst = inst
        .enter_initialization_mode()
        .unwrap()
        .exit_initialization_mode()
        .unwrap();
    native.set_time(t0);
    let (tau_vr, q, qd) = (joints(fmu, "tau"), joints(fmu, "q"), joints(fmu, "qd"));
    let torques = torques(300);
    let mut fmu_run = Vec::new();
    let mut native_run = Vec::new();
    for (k, tau) in torques.iter().enumerate() {
        inst.set_real(&tau_vr, tau.as_slice()).unwrap();
        inst.do_step(t0 + k as f64 * DEFAULT_STEP_S, DEFAULT_STEP_S)
            .unwrap();
        fmu_run.push(read_state(&mut inst, &q, &qd));
        native.step(tau, DEFAULT_STEP_S).unwrap();
        native_run.push(native.state());
    }
    assert_same(
        "FMU started at t0 vs native plant at t0",
        &fmu_run,
        &native_run,
    );
}

/// A native plant whose clock can be moved (to compare with an FMU that starts later than 0).
pub trait SetTime {
    /// Moves the clock to `time_s`, state unchanged.
    fn set_time(&mut self, time_s: f64);
}

impl<A: exo_model::ArmDynamics> SetTime for exo_sim::AnalyticPlant<A> {
    fn set_time(&mut self, time_s: f64) {
        let state = self.state();
        self.set_state(state, time_s);
    }
}

/// A huge torque drives the arm beyond its bounds in one step: fmi2Error naming the time, the
/// joint and the value; later calls are refused, the instance frees cleanly.
pub fn divergence_is_an_error(fmu: &Fmu, integers: &[(&str, i32)]) {
    let mut inst = start(fmu, "diverge", integers).unwrap();
    inst.set_real(&joints(fmu, "tau"), &[1e12; N_JOINTS])
        .unwrap();
    let e = inst.do_step(0.0, DEFAULT_STEP_S).unwrap_err();
    assert_error_names(&e, "huge torque", "diverged at t = 0.000125 s: q");
    assert!(e.to_string().contains("(limit ±"), "{e}");
    let e = inst.do_step(DEFAULT_STEP_S, DEFAULT_STEP_S).unwrap_err();
    assert_error_names(&e, "step after divergence", "illegal call sequence");
}
