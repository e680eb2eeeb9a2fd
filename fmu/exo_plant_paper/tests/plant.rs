//! The paper plant FMU: its golden modelDescription, and the built `.fmu` (through fmi_import)
//! against `AnalyticPlant` stepped natively. Build it first: `bash fmu/exo_plant_paper/build.sh`.

#![allow(clippy::unwrap_used)]

use exo_model::{ClosedFormArm, ModelVariant, PaperConstants};
use exo_plant_common::testing;
use exo_plant_paper::PaperArm;
use exo_sim::AnalyticPlant;

#[test]
fn model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription.xml", env!("CARGO_MANIFEST_DIR"));
    fmi_export::description::check_golden(&path, &exo_plant_paper::model_description());
}

#[test]
fn defaults_are_scenario_4_1() {
    testing::defaults_are_scenario_4_1::<PaperArm>();
}

/// Scenario 4.1's plant, as `Scenario::build` makes it, with `substeps` RK4 steps.
fn native(constants: &str, substeps: u32) -> AnalyticPlant<ClosedFormArm> {
    let scenario = testing::scenario_4_1();
    let text = std::fs::read_to_string(testing::repo().join(constants)).unwrap();
    let k = PaperConstants::from_toml_str(&text).unwrap();
    AnalyticPlant::new(
        ClosedFormArm::new(ModelVariant::Corrected, &k),
        scenario.plant_load(),
        substeps,
        scenario.initial_arm_state(),
    )
}

#[test]
fn steps_bit_identically_to_the_native_plant() {
    let fmu = testing::open::<PaperArm>();
    let paper = "models/constants/paper.toml";
    let n = testing::steps_like_native(&fmu, &[], native(paper, 1), native(paper, 1), 2000);
    let armstrong = "models/constants/armstrong.toml";
    let three = [("constant_set", 2), ("rk4_substeps", 3)];
    testing::steps_like_native(
        &fmu,
        &three,
        native(armstrong, 3),
        native(armstrong, 3),
        500,
    );
    eprintln!("{n} steps bit-identical (paper constants, 1 substep); 500 (Armstrong, 3 substeps)");
}

#[test]
fn fmu_states_restore_exactly() {
    testing::states_restore_exactly(&testing::open::<PaperArm>(), &[]);
}

#[test]
fn an_experiment_may_start_after_zero() {
    let paper = "models/constants/paper.toml";
    testing::starts_at_any_time(&testing::open::<PaperArm>(), &[], native(paper, 1));
}

#[test]
fn instances_are_independent() {
    testing::instances_are_independent(&testing::open::<PaperArm>(), &[]);
}

#[test]
fn bad_calls_are_errors_with_a_message() {
    let fmu = testing::open::<PaperArm>();
    testing::bad_calls_are_errors(&fmu, &[], ("rk4_substeps", 0));
    testing::bad_calls_are_errors(&fmu, &[], ("constant_set", 3));
}

#[test]
fn divergence_is_an_error_with_a_message() {
    testing::divergence_is_an_error(&testing::open::<PaperArm>(), &[]);
}

#[test]
fn fmi3_model_description_matches_the_golden_file() {
    let path = format!("{}/modelDescription-fmi3.xml", env!("CARGO_MANIFEST_DIR"));
    fmi_export::description::check_golden(&path, &exo_plant_paper::model_description_fmi3());
}
