//! The FMI 3.0 call-sequence fuzzer (`fmi_stress::fuzz3`) on the six Co-Simulation Reference
//! FMUs of FMI 3.0 and our FMI 3.0 FMUs (the paper's controller, both plants, the arm controller
//! and the arm plant of the two example arms): 2·10^4 seeded calls each, no disagreement with
//! the 3.0 state-machine model, and forbidden calls actually made (so the refusals were
//! exercised).
//!
//! Needs target/fmu/*-fmi3.fmu (`bash fmu/<model>/build.sh`) and the Reference FMUs
//! (`$EXO_REFERENCE_FMUS`, else ../shared/reference-fmus or /work/shared/reference-fmus).

#![allow(clippy::unwrap_used)]

// The importer's tests find the Reference FMUs; one rule for where they are.
#[path = "../../fmi_import/tests/reference/mod.rs"]
mod reference;

use std::path::Path;

use fmi_stress::fuzz3::Rules;

const CALLS: u64 = 20_000;

fn check(fmu: &Path, step_s: f64, rules: Rules) {
    assert!(fmu.is_file(), "{} is missing", fmu.display());
    let r = fmi_stress::fuzz3::run(fmu, 19, CALLS, step_s, rules).unwrap();
    assert!(
        r.violations.is_empty(),
        "{}: {:#?}",
        fmu.display(),
        r.violations
    );
    assert!(
        r.calls > CALLS / 2 && r.forbidden > 100,
        "{}: {r:?}",
        fmu.display()
    );
}

/// Our FMI 3.0 FMUs against exofmu's documented rules (`Rules::Exofmu`: they differ from the
/// Reference FMUs' in three places, listed in `fmi_stress::fuzz3`), and the proof that the
/// difference is exactly those rules: against `Rules::Reference` they do disagree.
#[test]
fn our_fmi3_fmus_follow_the_state_machine() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu");
    // The arm FMUs' layout and token come from their resources at instantiation
    // (`bash fmu/exo_arm_controller/build.sh`, `bash fmu/exo_arm_plant/build.sh` pack the example
    // arms).
    for model in [
        "exo_controller",
        "exo_plant_paper",
        "exo_plant_rapier",
        "exo_arm_controller-planar-2link",
        "exo_arm_controller-panda",
        "exo_arm_plant-planar-2link",
        "exo_arm_plant-panda",
    ] {
        let fmu = dir.join(format!("{model}-fmi3.fmu"));
        check(&fmu, 1.25e-4, Rules::Exofmu);
        let strict = fmi_stress::fuzz3::run(&fmu, 19, CALLS, 1.25e-4, Rules::Reference).unwrap();
        assert!(
            strict.violation_count > 0,
            "{}: no disagreement with the Reference rules: Rules::Exofmu is out of date",
            fmu.display()
        );
    }
}

#[test]
fn the_fmi3_reference_fmus_follow_the_state_machine() {
    for model in reference::CO_SIMULATION_MODELS {
        check(&reference::fmu("fmi3", model), 0.01, Rules::Reference);
    }
}
