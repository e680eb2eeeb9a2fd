//! Section 4.1 with the controller FMU in the loop, through the importer, against the native
//! closed loop: the same discrete scheme, so the same numbers, bit for bit.

#![allow(clippy::unwrap_used)]

mod common;

use cosim_master::FmuController;
use exo_model::PaperConstants;
use exo_sim::{run_sampled_loop, Plant, Scenario};

fn root() -> String {
    format!("{}/../..", env!("CARGO_MANIFEST_DIR"))
}

fn scenario(overrides: &str) -> (Scenario, PaperConstants) {
    let text = std::fs::read_to_string(format!(
        "{}/models/scenarios/4.1-fixed-time-tracking.toml",
        root()
    ))
    .unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    exo_sim::merge_toml(&mut table, toml::from_str(overrides).unwrap());
    let k = PaperConstants::from_toml_str(
        &std::fs::read_to_string(format!("{}/models/constants/paper.toml", root())).unwrap(),
    )
    .unwrap();
    (Scenario::from_table(table).unwrap(), k)
}

fn controller_fmu() -> fmi_import::Fmu {
    let path = format!("{}/target/fmu/exo_controller.fmu", root());
    assert!(
        std::path::Path::new(&path).is_file(),
        "{path} is missing: build it with `bash fmu/exo_controller/build.sh` (the test command does)"
    );
    fmi_import::Fmu::from_file(&path).unwrap()
}

fn compare(overrides: &str) {
    let (sc, k) = scenario(overrides);
    let native = sc.build(&k, &k).unwrap().run().unwrap();
    let fmu = controller_fmu();
    let mut controller = FmuController::for_scenario(&fmu, &sc, &k.name).unwrap();
    let mut setup = sc.build(&k, &k).unwrap();
    let cosim = common::run_with(&mut controller, &mut setup);
    common::assert_same_run(&sc.id, &native, &cosim);
}

#[test]
fn scenario_41_with_the_fmu_in_the_loop_equals_the_native_loop_bit_for_bit() {
    compare("duration_s = 1.0");
}

#[test]
fn the_fto_and_torque_limits_also_match() {
    compare("duration_s = 0.5\n[observer]\nkind = \"finite_time\"\n[actuator]\ntorque_limits_nm = [97.6, 186.4, 89.4, 24.2, 20.1]");
}

/// The practical variants are FMU parameters too: each one, run through the FMU at 1 kHz with the
/// torque limits, equals the native run bit for bit (super-twisting also checks that ν is stepped;
/// the implicit law, its root search and the implicit observer step).
#[test]
fn the_practical_variants_match_through_the_fmu() {
    let limits = "[actuator]\ntorque_limits_nm = [97.6, 186.4, 89.4, 24.2, 20.1]\n[simulation]\ncontrol_period_s = 1e-3\nplant_substeps = 8\n";
    for variant in [
        "switching = \"boundary_layer\"\nboundary_layer_width = 0.1\nobserver_boundary_layer = 0.01",
        "switching = \"super_twisting\"\nsuper_twisting_k_sqrt = 1.5\nsuper_twisting_k_int = 1.1",
        "phi = \"smoothed\"\nphi_epsilon = 0.3",
        "switching = \"implicit\"\nobserver_discretization = \"implicit\"",
    ] {
        compare(&format!("duration_s = 2.0\n{limits}[variant]\n{variant}\n"));
    }
}

/// An invalid variant parameter is refused by the FMU with a message naming it.
#[test]
fn an_invalid_variant_parameter_is_refused_by_name() {
    let (sc, k) = scenario("duration_s = 0.1");
    let fmu = controller_fmu();
    let mut c = fmu.instantiate("bad-variant").unwrap();
    c.set_integer_by_name("switching", 1).unwrap();
    c.set_real_by_name("boundary_layer_width", -0.5).unwrap();
    c.setup_experiment(None, 0.0, Some(sc.duration_s)).unwrap();
    let err = c
        .enter_initialization_mode()
        .and_then(|c| c.exit_initialization_mode())
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(err.contains("boundary_layer_width"), "{err}");
    let _ = k;
}

#[test]
fn an_fmu_error_stops_the_run_with_the_fmu_message() {
    let (sc, k) = scenario("duration_s = 0.1");
    let fmu = controller_fmu();
    let mut controller = FmuController::for_scenario(&fmu, &sc, &k.name).unwrap();
    let mut setup = sc.build(&k, &k).unwrap();
    let nominal = *setup.controller.nominal();
    // A NaN measurement: the plant starts with a NaN velocity.
    setup.settings.max_abs_qd_rad_per_s = f64::INFINITY;
    let mut state = setup.plant.state();
    state.qd[2] = f64::NAN;
    let mut plant = exo_sim::AnalyticPlant::new(*setup.plant.arm(), scenario_load(&sc), 1, state);
    let err = run_sampled_loop(
        &mut controller,
        &nominal,
        &mut plant,
        &setup.reference,
        &setup.settings,
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("non-finite qd[3]"), "{text}");
}

fn scenario_load(sc: &Scenario) -> exo_sim::PlantLoad {
    exo_sim::PlantLoad {
        disturbance: sc.disturbance,
        interaction: sc.interaction,
        human_intent: sc.reference,
    }
}

/// The implicit switching term with the explicit observer has no FMU parameters (the switching
/// code selects the observer's discretization): refused, naming both keys, not run differently.
#[test]
fn implicit_switching_with_the_explicit_observer_is_refused_for_the_fmu() {
    let (sc, k) = scenario("duration_s = 0.1\n[variant]\nswitching = \"implicit\"\n");
    let fmu = controller_fmu();
    let Err(err) = FmuController::for_scenario(&fmu, &sc, &k.name) else {
        panic!("implicit switching with the explicit observer was accepted for the FMU");
    };
    let text = err.to_string();
    assert!(
        text.contains("variant.observer_discretization") && text.contains("variant.switching"),
        "{text}"
    );
}

/// The baselines (also those fed by the observer) have no FMU form: refused by the law's name,
/// not run as the NTSMC.
#[test]
fn a_baseline_law_is_refused_for_the_fmu_by_name() {
    let fmu = controller_fmu();
    for kind in [
        "pd_gravity",
        "computed_torque",
        "pd_gravity_ftdo",
        "computed_torque_ftdo",
    ] {
        let (sc, k) = scenario(&format!(
            "duration_s = 0.1\n[law]\nkind = \"{kind}\"\nkp = [1.0, 1.0, 1.0, 1.0, 1.0]\nkd = [1.0, 1.0, 1.0, 1.0, 1.0]\n"
        ));
        let Err(err) = FmuController::for_scenario(&fmu, &sc, &k.name) else {
            panic!("law.kind = {kind} was accepted for the FMU");
        };
        let text = err.to_string();
        assert!(
            text.contains("law.kind") && text.contains("implements the NTSMC"),
            "{kind}: {text}"
        );
    }
}
