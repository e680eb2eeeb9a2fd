//! Budgets: every command estimates its steps, memory, CSV and runs before it starts, and refuses
//! beyond the limit with the keys, the estimate, the limit and the flag. Each edge is tested at the
//! limit (accepted) and one step beyond (refused), with small limits so that the accepted runs are
//! short.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu_in, stderr};

use std::path::{Path, PathBuf};
use std::process::Output;

/// Scenario 4.1 (embedded) with `body` overriding it, as `edge.toml` in `dir`; id `edge` so that
/// `reproduce` runs it alone (no FMU or plant stages).
fn scenario(dir: &Path, body: &str) -> PathBuf {
    let path = dir.join("edge.toml");
    std::fs::write(
        &path,
        format!(
            "base = \"embedded:models/scenarios/4.1-fixed-time-tracking.toml\"\nid = \"edge\"\n{body}"
        ),
    )
    .unwrap();
    path
}

fn reproduce(dir: &Path, body: &str, extra: &[&str]) -> Output {
    let file = scenario(dir, body);
    let mut args = vec![
        "reproduce",
        "--skip-convergence",
        "--skip-plants",
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        "out",
    ];
    args.extend_from_slice(extra);
    exofmu_in(dir, &args)
}

fn assert_refused(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

fn assert_ran(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

#[test]
fn scenario_steps_at_the_limit_run_and_one_period_more_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // T = 1.25e-4 s; 400 periods = 0.05 s.
    assert_ran(&reproduce(
        d,
        "duration_s = 0.05\n",
        &["--max-steps", "400"],
    ));
    assert_refused(
        &reproduce(d, "duration_s = 0.050125\n", &["--max-steps", "400"]),
        &[
            "duration_s, simulation.control_period_s, simulation.plant_substeps = 0.050125 s, 0.000125 s, 1",
            "4.010e2 steps",
            "over the budget of 4.000e2",
            "--max-steps",
        ],
    );
    // The period: 0.05 s / 400 accepted, / 401 refused.
    assert_ran(&reproduce(
        d,
        "duration_s = 0.05\n[simulation]\ncontrol_period_s = 1.25e-4\n",
        &["--max-steps", "400"],
    ));
    assert_refused(
        &reproduce(
            d,
            &format!(
                "duration_s = 0.05\n[simulation]\ncontrol_period_s = {:e}\n",
                0.05 / 401.0
            ),
            &["--max-steps", "400"],
        ),
        &["4.010e2 steps", "--max-steps"],
    );
    // Sub-steps: 400 periods × 2 = 800 accepted at 800, refused at 799.
    let two = "duration_s = 0.05\n[simulation]\nplant_substeps = 2\n";
    assert_ran(&reproduce(d, two, &["--max-steps", "800"]));
    assert_refused(
        &reproduce(d, two, &["--max-steps", "799"]),
        &["8.000e2 steps"],
    );
    // Absurd values: refused, never an abort or a run without end.
    assert_refused(&reproduce(d, "duration_s = 1e300\n", &[]), &["--max-steps"]);
    assert_refused(
        &reproduce(d, "[simulation]\nplant_substeps = 4294967295\n", &[]),
        &["4294967295", "--max-steps"],
    );
}

#[test]
fn the_smallest_run_is_one_period() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert_ran(&reproduce(d, "duration_s = 1.25e-4\n", &[]));
    for (body, key) in [
        ("duration_s = 6e-5\n", "simulation.control_period_s"),
        ("duration_s = 1e-300\n", "simulation.control_period_s"),
        ("duration_s = 0.0\n", "duration_s"),
        ("duration_s = -1.0\n", "duration_s"),
        ("[simulation]\ncontrol_period_s = 1e-300\n", "--max-steps"),
        (
            "[simulation]\ncontrol_period_s = 0.0\n",
            "simulation.control_period_s",
        ),
        (
            "[simulation]\nplant_substeps = 0\n",
            "simulation.plant_substeps",
        ),
    ] {
        assert_refused(&reproduce(d, body, &[]), &[key]);
    }
}

#[test]
fn memory_and_csv_are_held_to_their_limits() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let short = "duration_s = 0.05\n";
    // 401 samples of the recording; a limit just below refuses.
    let o = reproduce(d, short, &["--max-memory-mib", "0.0001"]);
    assert_refused(&o, &["bytes of recordings in memory", "--max-memory-mib"]);
    assert_ran(&reproduce(d, short, &["--max-memory-mib", "1"]));
    // Every period to the CSV: 402 rows × 56 values × 25 bytes = 562800 bytes ≤ 0.537 MiB.
    let every = ["--csv-period-s", "0", "--max-csv-mib"];
    let limit = format!("{}", 562_800.0 / 1024.0 / 1024.0);
    let below = format!("{}", 562_799.0 / 1024.0 / 1024.0);
    assert_ran(&reproduce(
        d,
        short,
        &[every[0], every[1], every[2], &limit],
    ));
    let o = reproduce(d, short, &[every[0], every[1], every[2], &below]);
    assert_refused(&o, &["--csv-period-s", "bytes of CSV", "--max-csv-mib"]);
    // The bound is an upper bound of what is written.
    let csv = d.join("out/edge/timeseries.csv");
    assert!(std::fs::metadata(csv).unwrap().len() <= 562_800);
    // A bad limit is a usage error.
    assert_refused(
        &reproduce(d, short, &["--max-steps", "NaN"]),
        &["--max-steps"],
    );
}

#[test]
fn the_whole_reproduce_is_estimated_with_its_study_and_plants() {
    let dir = tempfile::tempdir().unwrap();
    // The default scenarios with their step-size studies, FMU and plant runs: about 2.6e7 steps.
    let o = exofmu_in(
        dir.path(),
        &["reproduce", "--out", "x", "--max-steps", "1e6"],
    );
    assert_refused(
        &o,
        &["scenario embedded:models/scenarios/4.1", "--max-steps"],
    );
    assert!(!dir.path().join("x").exists() && !dir.path().join("x.partial").exists());
    let o = exofmu_in(
        dir.path(),
        &[
            "reproduce",
            "--out",
            "x",
            "--rapier-iterations",
            "1000000000000",
        ],
    );
    assert_refused(&o, &["--max-steps"]);
}

fn campaign(dir: &Path, runs: &str, refinements: &str) -> PathBuf {
    let text = std::fs::read_to_string(common::repo().join("models/campaigns/ci-small.toml"))
        .unwrap()
        .replace(
            "base_scenario = \"../scenarios/4.1-fixed-time-tracking.toml\"",
            "base_scenario = \"embedded:models/scenarios/4.1-fixed-time-tracking.toml\"",
        )
        .replace("runs = 6", &format!("runs = {runs}"))
        .replace(
            "max_refinements = 1",
            &format!("max_refinements = {refinements}"),
        )
        .replace("duration_s = 10.0", "duration_s = 0.01");
    let path = dir.join("campaign.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn campaign_runs_at_the_limit_run_and_one_more_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 2 draws × 3 controllers × 2 attempts = 12 runs.
    let file = campaign(d, "2", "1");
    let run = |limit: &str| {
        exofmu_in(
            d,
            &[
                "sweep",
                "run",
                file.to_str().unwrap(),
                "--out",
                "s",
                "--force",
                "--max-runs",
                limit,
            ],
        )
    };
    assert_ran(&run("12"));
    assert_refused(
        &run("11"),
        &[
            "runs × controllers × (step.max_refinements + 1) = 2 × 3 × 2",
            "1.200e1 runs",
            "--max-runs",
        ],
    );
    let huge = campaign(d, "9223372036854775807", "1");
    let o = exofmu_in(
        d,
        &[
            "sweep",
            "run",
            huge.to_str().unwrap(),
            "--out",
            "s",
            "--force",
        ],
    );
    assert_refused(&o, &["--max-runs"]);
}

#[test]
fn simulate_and_system_run_are_held_to_the_step_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = exofmu_in(d, &["fmu", "export", "--out", "."]);
    assert_ran(&o);
    let sim = |stop: &str, limit: &str| {
        exofmu_in(
            d,
            &[
                "simulate",
                "exo_controller.fmu",
                "--stop-time",
                stop,
                "--step",
                "0.001",
                "--output",
                "o.csv",
                "--max-steps",
                limit,
            ],
        )
    };
    assert_ran(&sim("0.1", "100"));
    assert_refused(
        &sim("0.101", "100"),
        &["--start-time, --stop-time, --step", "1.010e2 steps"],
    );
    assert_refused(&sim("1e300", "1e9"), &["--max-steps"]);

    let ssp = common::repo().join("target/system/closed_loop.ssp");
    assert!(
        ssp.is_file(),
        "{} is written by tests/run_all.sh (cosim_master's write_system example)",
        ssp.display()
    );
    // Its 1 s at 1.25e-4 s: 8000 steps × 2 FMUs.
    let run = |limit: &str| {
        exofmu_in(
            d,
            &[
                "system",
                "run",
                ssp.to_str().unwrap(),
                "--output",
                "r.csv",
                "--max-steps",
                limit,
            ],
        )
    };
    assert_refused(
        &run("15999"),
        &["DefaultExperiment", "1.600e4 steps", "--max-steps"],
    );
    assert_ran(&run("16000"));
}

#[test]
fn exofmu_run_refuses_a_csv_over_the_budget_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 4.1 on the URDF paper arm writes every one of its 80,000 samples per plant: ~4e7 bytes.
    let o = exofmu_in(
        d,
        &[
            "run",
            "embedded:models/scenarios/urdf-puma560-4.1.toml",
            "--plant",
            "rigid",
            "--max-csv-mib",
            "1",
            "--out",
            "out",
        ],
    );
    assert_refused(&o, &["duration_s", "bytes of CSV", "--max-csv-mib"]);
    assert!(!d.join("out/urdf-puma560-4.1/rigid/timeseries.csv").exists());
}
