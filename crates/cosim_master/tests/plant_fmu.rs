//! Section 4.1 with both the controller and the plant as FMUs, in exo_sim's sampled loop through
//! `FmuController` and `FmuPlant`: q, q̇, τ, v_o, s, s_o equal the native closed loop's bit for bit;
//! the true d (from the plant FMU's `qdd`) and the metrics equal the same sampled loop run natively
//! (the native closed loop forms the nominal q̈ from the controller's own terms, which rounds
//! differently, by ~1e-14). On the Rapier plant FMU the run equals the native loops on `RapierArm`.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use cosim_master::{FmuController, FmuPlant};
use exo_model::PaperConstants;
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::ArmDescription;
use exo_sim::{run_sampled_loop, NativeController, Recording, RunMetrics, Scenario};

use common::error_chain;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario(duration_s: f64) -> (Scenario, PaperConstants) {
    let text =
        std::fs::read_to_string(root().join("models/scenarios/4.1-fixed-time-tracking.toml"))
            .unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(duration_s));
    let k = PaperConstants::from_toml_str(
        &std::fs::read_to_string(root().join("models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    (Scenario::from_table(table).unwrap(), k)
}

fn fmu(name: &str) -> fmi_import::Fmu {
    let path = root().join(format!("target/fmu/{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: build it with `bash fmu/{name}/build.sh` (the test command does)",
        path.display()
    );
    fmi_import::Fmu::from_file(&path).unwrap()
}

/// `cosim` against the native closed loop (`native`) and the native sampled loop (`sampled`).
fn assert_identical(native: &Recording, sampled: &Recording, cosim: &Recording) {
    assert_eq!(native.samples.len(), cosim.samples.len());
    assert_eq!(sampled.samples.len(), cosim.samples.len());
    for ((a, s), b) in native
        .samples
        .iter()
        .zip(&sampled.samples)
        .zip(&cosim.samples)
    {
        assert_eq!(
            (a.q, a.qd, a.tau, a.v_o, a.s, a.s_o),
            (b.q, b.qd, b.tau, b.v_o, b.s, b.s_o),
            "t = {}",
            a.t_s
        );
        assert_eq!(s.d, b.d, "d at t = {}", a.t_s);
    }
}

/// The scenario's loop with the controller FMU and the plant FMU `plant`.
fn with_fmus(sc: &Scenario, k: &PaperConstants, plant: &str) -> Recording {
    let plant_fmu = fmu(plant);
    let mut plant = FmuPlant::for_scenario(&plant_fmu, sc, &k.name).unwrap();
    with_controller_fmu(sc, k, &mut plant).unwrap()
}

/// The scenario's loop with the controller FMU on the plant FMU instance `plant`.
fn with_controller_fmu(
    sc: &Scenario,
    k: &PaperConstants,
    plant: &mut FmuPlant,
) -> Result<Recording, exo_sim::SimError> {
    let controller_fmu = fmu("exo_controller");
    let mut controller = FmuController::for_scenario(&controller_fmu, sc, &k.name).unwrap();
    let setup = sc.build(k, k).unwrap();
    run_sampled_loop(
        &mut controller,
        setup.controller.nominal(),
        plant,
        &setup.reference,
        &setup.settings,
    )
}

/// The scenario's loop with the native controller on `plant`, through `run_sampled_loop`.
fn native_sampled<P: exo_sim::Plant>(sc: &Scenario, k: &PaperConstants, plant: P) -> Recording {
    let mut setup = sc.build_with_plant(k, plant).unwrap();
    let mut controller = NativeController {
        controller: &setup.controller,
        data: &mut setup.data,
    };
    run_sampled_loop(
        &mut controller,
        setup.controller.nominal(),
        &mut setup.plant,
        &setup.reference,
        &setup.settings,
    )
    .unwrap()
}

#[test]
fn controller_and_paper_plant_fmus_equal_the_native_loop() {
    let (sc, k) = scenario(1.0);
    let mut setup = sc.build(&k, &k).unwrap();
    let native = setup.run().unwrap();
    let sampled = native_sampled(&sc, &k, sc.build(&k, &k).unwrap().plant);
    let cosim = with_fmus(&sc, &k, "exo_plant_paper");
    assert_identical(&native, &sampled, &cosim);
    let metrics = |r: &Recording| {
        RunMetrics::compute(
            &r.samples,
            &sc.metrics.tracking_tolerances_rad,
            sc.metrics.observer_tolerance,
        )
    };
    assert_eq!(metrics(&sampled), metrics(&cosim));
}

#[test]
fn controller_and_rapier_plant_fmus_equal_the_native_loop_on_rapier() {
    let (sc, k) = scenario(0.25);
    let desc = ArmDescription::load(&root().join("models/arms/puma560-5dof-paper.toml")).unwrap();
    let settings = RapierSettings {
        num_solver_iterations: 4,
    };
    let arm = || RapierArm::new(&desc, settings, sc.plant_load(), sc.initial_arm_state()).unwrap();
    let native = sc.build_with_plant(&k, arm()).unwrap().run().unwrap();
    let sampled = native_sampled(&sc, &k, arm());
    let cosim = with_fmus(&sc, &k, "exo_plant_rapier");
    assert_identical(&native, &sampled, &cosim);
}

#[test]
fn a_plant_fmu_error_stops_the_run_with_its_message() {
    let (mut sc, k) = scenario(0.1);
    sc.simulation.max_abs_q_rad = 0.15; // q[5] starts at 0.5 rad: the first step is beyond it
    let plant_fmu = fmu("exo_plant_paper");
    let err = match FmuPlant::for_scenario(&plant_fmu, &sc, &k.name) {
        // The message and its causes (each cause is a `source()`, not part of the message).
        Err(e) => error_chain(&e),
        Ok(mut plant) => with_controller_fmu(&sc, &k, &mut plant)
            .unwrap_err()
            .to_string(),
    };
    assert!(err.contains("q[") && err.contains("0.15"), "{err}");
}

/// The plant FMUs take one value for every joint: a scenario with per-joint loads is refused
/// before it runs, naming the key.
#[test]
fn per_joint_loads_are_refused_for_the_plant_fmu_by_key() {
    let (sc, k) = scenario(0.1);
    let plant_fmu = fmu("exo_plant_paper");
    let five = |v: f64| exo_model::per_joint::PerJoint::Each([v; 5]);
    let mut cases = Vec::new();
    let mut s = sc.clone();
    s.interaction.stiffness_nm_per_rad = five(50.0);
    cases.push((s, "`interaction.stiffness_nm_per_rad` is given per joint"));
    let mut s = sc.clone();
    s.interaction.damping_nm_s_per_rad = five(9.47);
    cases.push((s, "`interaction.damping_nm_s_per_rad` is given per joint"));
    let mut s = sc.clone();
    s.disturbance.angular_frequency_rad_per_s = five(1.0);
    cases.push((
        s,
        "`disturbance.angular_frequency_rad_per_s` is given per joint",
    ));
    let mut s = sc.clone();
    s.disturbance.phase_rad = Some([0.0; 5]);
    cases.push((s, "`disturbance.phase_rad` is given per joint"));
    let mut s = sc.clone();
    s.reference = s.reference.with_offsets([0.0; 5]);
    cases.push((s, "`reference` gives joints their own"));
    for (s, expected) in cases {
        match FmuPlant::for_scenario(&plant_fmu, &s, &k.name) {
            Err(e) => assert!(e.to_string().contains(expected), "{e}"),
            Ok(_) => panic!("accepted: {expected}"),
        }
    }
    // The one-number forms are accepted.
    assert!(FmuPlant::for_scenario(&plant_fmu, &sc, &k.name).is_ok());
}
