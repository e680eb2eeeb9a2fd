//! `exofmu run --plant analytic`: the paper's closed-form plant, which is the default plant of a
//! scenario without `plant_arm_file`, gives `exofmu reproduce`'s run bit for bit; the plants a
//! scenario's `[model]` cannot give are refused by key.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use common::{exofmu, repo, stderr};

/// Section 4.1 shortened to 0.5 s (its id stays "4.1").
fn short_41(dir: &Path) -> PathBuf {
    let base = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    let path = dir.join("short-4.1.toml");
    std::fs::write(
        &path,
        format!(
            "base = {:?}\nduration_s = 0.5\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    path
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `exofmu run SCENARIO --out OUT [--plant PLANT]`.
fn exofmu_run(scenario: &Path, out: &Path, plant: Option<&str>) -> std::process::Output {
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(plant.map(|p| ["--plant", p]).into_iter().flatten());
    exofmu(&args)
}

fn run(scenario: &Path, out: &Path, plant: Option<&str>) -> String {
    let o = exofmu_run(scenario, out, plant);
    assert!(o.status.success(), "{plant:?}: {}", stderr(&o));
    read(&out.join("4.1/analytic/timeseries.csv"))
}

#[test]
fn the_analytic_plant_is_the_run_of_reproduce_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_41(dir.path());
    let reproduced = dir.path().join("reproduce");
    let o = exofmu(&[
        "reproduce",
        "--scenario",
        scenario.to_str().unwrap(),
        "--csv-period-s",
        "0",
        "--skip-convergence",
        "--skip-plants",
        "--out",
        reproduced.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let expected = read(&reproduced.join("4.1/timeseries.csv"));
    // Every control period, every column (q, q̇, x_d, e, τ, v_o, d, s, s_o and the passive
    // observers), as text: `{:e}` is the shortest text of each f64, so equal text is equal bits.
    let rows = expected.lines().count();
    assert_eq!(rows, 2 + 4000, "header, t = 0 and 4000 periods of 0.125 ms");
    let analytic = run(&scenario, &dir.path().join("analytic"), Some("analytic"));
    for (k, (got, want)) in analytic.lines().zip(expected.lines()).enumerate() {
        assert_eq!(got, want, "row {k}");
    }
    assert_eq!(analytic.lines().count(), rows);
    // `paper` names the same plant, and it is the default of a scenario without an arm file.
    assert_eq!(
        run(&scenario, &dir.path().join("paper"), Some("paper")),
        analytic
    );
    assert_eq!(run(&scenario, &dir.path().join("default"), None), analytic);
    let metrics = read(&dir.path().join("default/4.1/analytic/metrics.json"));
    assert!(
        metrics.contains("\"plant_constants\"") && !metrics.contains("\"plant_arm_file\""),
        "{metrics}"
    );
}

fn refused(scenario: &Path, plant: &str) -> String {
    let o = exofmu_run(scenario, Path::new("unused"), Some(plant));
    assert_eq!(o.status.code(), Some(2), "--plant {plant}: {}", stderr(&o));
    stderr(&o)
}

#[test]
fn a_plant_the_scenario_cannot_give_is_refused_by_key() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_41(dir.path());
    for plant in ["rigid", "rapier", "all"] {
        let e = refused(&scenario, plant);
        assert!(
            e.contains(&format!("--plant {plant}"))
                && e.contains("model.plant_constants")
                && e.contains("--plant analytic"),
            "{e}"
        );
    }
    // The Panda has 7 joints: the paper's closed form (5 joints) is no plant for it.
    let panda = repo().join("models/scenarios/own-arm-panda.toml");
    let e = refused(&panda, "analytic");
    assert!(
        e.contains("--plant analytic")
            && e.contains("model.plant_arm_file, 7 joints")
            && e.contains("5-joint arm of model.plant_constants"),
        "{e}"
    );
}
