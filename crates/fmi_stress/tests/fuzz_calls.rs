//! The short seeded call-sequence fuzz of the three built FMUs (the long run:
//! `bash tests/fuzz/run_long.sh`). Needs `target/fmu/*.fmu` (`bash fmu/NAME/build.sh`).

use fmi_stress::{built_fmu, fuzz, FmuUnderTest};

/// Calls per FMU in the test command.
const CALLS: u64 = 20_000;

fn fuzz_one(name: &str, seed: u64) {
    let path = built_fmu(name);
    assert!(
        path.is_file(),
        "{} is missing: run `bash fmu/{name}/build.sh`",
        path.display()
    );
    let fmu = FmuUnderTest::open(&path).unwrap_or_else(|e| panic!("{e}"));
    let report = fuzz::run(&fmu, seed, CALLS);
    eprintln!(
        "{name}: seed {seed}: {} calls, {} instances, {} OK steps, {} blobs, {} errors, {} successes, \
         {} log messages, longest call {:?} ({}), {} violations",
        report.calls,
        report.instances,
        report.steps_ok,
        report.blobs,
        report.errors(),
        report.successes(),
        report.log_messages,
        report.longest_call,
        report.longest_function,
        report.violation_count
    );
    for v in &report.violations {
        eprintln!("  {v}");
    }
    assert_eq!(report.violation_count, 0, "{:#?}", report.violations);
    assert!(report.calls >= CALLS);
    // The run reached the interesting states, not just the refusals.
    assert!(
        report.steps_ok > 100,
        "only {} successful steps",
        report.steps_ok
    );
    assert!(report.blobs > 10, "only {} serialized states", report.blobs);
    assert!(
        report.errors() > 1000 && report.successes() > 1000,
        "{report:?}"
    );
}

#[test]
fn controller_survives_random_call_sequences() {
    fuzz_one("exo_controller", 1);
}

#[test]
fn paper_plant_survives_random_call_sequences() {
    fuzz_one("exo_plant_paper", 2);
}

#[test]
fn rapier_plant_survives_random_call_sequences() {
    fuzz_one("exo_plant_rapier", 3);
}
