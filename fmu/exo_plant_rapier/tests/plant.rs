//! The Rapier plant FMU: its golden modelDescription, and the built `.fmu` (through fmi_import)
//! against `RapierArm` stepped natively. Build it first: `bash fmu/exo_plant_rapier/build.sh`.

#![allow(clippy::unwrap_used)]

use exo_plant_common::testing;
use exo_plant_rapier::{RapierKind, ARM_FILE};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::ArmDescription;

#[test]
fn model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription.xml", env!("CARGO_MANIFEST_DIR"));
    fmi_export::description::check_golden(&path, &exo_plant_rapier::model_description());
}

#[test]
fn defaults_are_scenario_4_1() {
    testing::defaults_are_scenario_4_1::<RapierKind>();
}

/// Scenario 4.1's load and start on the Rapier arm, as `exofmu reproduce` builds it.
fn native(iterations: usize) -> RapierArm {
    let scenario = testing::scenario_4_1();
    let desc = ArmDescription::load(&testing::repo().join("models/arms").join(ARM_FILE)).unwrap();
    let settings = RapierSettings {
        num_solver_iterations: iterations,
    };
    RapierArm::new(
        &desc,
        settings,
        scenario.plant_load(),
        scenario.initial_arm_state(),
    )
    .unwrap()
}

#[test]
fn steps_bit_identically_to_the_native_plant() {
    let fmu = testing::open::<RapierKind>();
    let n = testing::steps_like_native(&fmu, &[], native(4), native(4), 2000);
    let one = [("num_solver_iterations", 1)];
    testing::steps_like_native(&fmu, &one, native(1), native(1), 500);
    eprintln!("{n} steps bit-identical (4 iterations); 500 (1 iteration)");
}

#[test]
fn fmu_states_restore_exactly() {
    testing::states_restore_exactly(&testing::open::<RapierKind>(), &[]);
}

#[test]
fn instances_are_independent() {
    testing::instances_are_independent(&testing::open::<RapierKind>(), &[]);
}

#[test]
fn bad_calls_are_errors_with_a_message() {
    let fmu = testing::open::<RapierKind>();
    testing::bad_calls_are_errors(&fmu, &[], ("num_solver_iterations", 0));
}

#[test]
fn a_missing_resource_is_an_instantiation_error_naming_the_file() {
    let fmu = testing::open::<RapierKind>();
    std::fs::remove_file(fmu.unpacked_folder().join("resources").join(ARM_FILE)).unwrap();
    let e = fmu.instantiate("no_arm_file").unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, fmi_import::Fmi2Error::InstantiationFailed { .. }),
        "{text}"
    );
    assert!(
        text.contains(ARM_FILE),
        "the log line does not name the file: {text}"
    );
}

#[test]
fn divergence_is_an_error_with_a_message() {
    testing::divergence_is_an_error(&testing::open::<RapierKind>(), &[]);
}

#[test]
fn fmi3_model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription-fmi3.xml", env!("CARGO_MANIFEST_DIR"));
    fmi_export::description::check_golden(&path, &exo_plant_rapier::model_description_fmi3());
}
