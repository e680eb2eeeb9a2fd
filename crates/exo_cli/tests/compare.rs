//! `exofmu compare` on a small comparison file: every cell present, torque limits respected,
//! the mismatch condition changes the result, refusals.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu, repo};

fn comparison(extra: &str) -> String {
    let base = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    let arm = repo().join("models/arms/puma560-5dof-paper.toml");
    format!(
        r#"
name = "small"
title = "Small"
base_scenario = {base:?}
rigid_arm = {arm:?}
rapier_solver_iterations = 1

[[controllers]]
label = "computed torque"
law = "computed_torque"
kp = [400.0, 400.0, 400.0, 400.0, 400.0]
kd = [40.0, 40.0, 40.0, 40.0, 40.0]

[[controllers]]
label = "NTSMC + FTDO"
law = "ntsmc"

[[conditions]]
label = "base"
overlay = {{ duration_s = 0.5 }}

[[conditions]]
label = "limits"
overlay = {{ duration_s = 0.5, actuator = {{ torque_limits_nm = [97.6, 186.4, 89.4, 24.2, 20.1] }} }}

[[conditions]]
label = "heavier"
plant_inertia_scale = 1.2
overlay = {{ duration_s = 0.5 }}
{extra}"#,
        base = base.to_string_lossy(),
        arm = arm.to_string_lossy()
    )
}

/// Runs `exofmu compare FILE --out OUT` and requires success.
fn compare_succeeds(file: &str, out: &str) {
    let run = exofmu(&["compare", file, "--out", out]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

#[test]
fn compare_fills_every_cell_and_respects_the_torque_limits() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("small.toml");
    std::fs::write(&file, comparison("")).unwrap();
    let out = dir.path().join("out");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    compare_succeeds(f, o);
    let cells: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cells.json")).unwrap()).unwrap();
    let cells = cells.as_array().unwrap();
    assert_eq!(cells.len(), 6);
    let get = |cond: &str, ctrl: &str, key: &str| -> f64 {
        cells
            .iter()
            .find(|c| c["condition"] == cond && c["controller"] == ctrl)
            .unwrap()[key]
            .as_f64()
            .unwrap()
    };
    for ctrl in ["computed torque", "NTSMC + FTDO"] {
        // Unlimited, both laws ask for more than the largest limit at the start of 4.1.
        assert!(get("base", ctrl, "peak_abs_tau_nm") > 186.4);
        assert!(get("limits", ctrl, "peak_abs_tau_nm") <= 186.4);
        assert_ne!(
            get("base", ctrl, "rms_e1_rad"),
            get("heavier", ctrl, "rms_e1_rad")
        );
    }
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(!readme.contains("failed"), "{readme}");
    assert!(out.join("tracking.png").exists() && out.join("by_condition.png").exists());

    let again = exofmu(&["compare", f, "--out", o]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));

    std::fs::write(
        &file,
        comparison("[[conditions]]\nlabel = \"x\"\nplant = \"mujoco\"\n"),
    )
    .unwrap();
    let bad = exofmu(&["compare", f, "--out", o, "--force"]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("small.toml") && err.contains("mujoco"),
        "{err}"
    );
}

/// The tuned columns: each found ω_n meets its rule's criterion and the next grid point does
/// not, the column runs with kp = ω_n², kd = 2 ω_n, and the table names the search.
#[test]
fn compare_tunes_the_baselines_to_their_budget() {
    let tuning = r#"
torque_budget_nm = [97.6, 186.4, 89.4, 24.2, 20.1]

[tuning]
omega_min_rad_per_s = 2.0
omega_max_rad_per_s = 256.0
points_per_octave = 1
max_overshoot = 0.05

[[tuned]]
label = "CT + FTDO (torque budget)"
law = "computed_torque_ftdo"
rule = "torque_budget"
overlay = { duration_s = 0.5 }

[[tuned]]
label = "CT + FTDO (bandwidth)"
law = "computed_torque_ftdo"
rule = "bandwidth"
overlay = { duration_s = 0.5, sensor = { noise_q_rad = 1e-4, noise_qd_rad_per_s = 1e-3, seed = 1 } }
"#;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tuned.toml");
    // The tuning keys are top-level: before the first [[controllers]].
    let text = comparison("");
    let (head, tail) = text.split_at(text.find("[[controllers]]").unwrap());
    std::fs::write(&file, format!("{head}{tuning}\n{tail}")).unwrap();
    let out = dir.path().join("out");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    compare_succeeds(f, o);
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(name)).unwrap()).unwrap()
    };
    let (tunings, cells) = (read("tuning.json"), read("cells.json"));
    assert_eq!(cells.as_array().unwrap().len(), 3 * 4);
    for t in tunings.as_array().unwrap() {
        let omega = t["omega_rad_per_s"].as_f64().unwrap();
        let points = t["points"].as_array().unwrap();
        let k = points
            .iter()
            .position(|p| p["omega_rad_per_s"].as_f64() == Some(omega))
            .unwrap();
        let (found, next) = (&points[k], &points[k + 1]);
        assert!(found["passes"].as_bool().unwrap() && !next["passes"].as_bool().unwrap());
        assert_eq!(next["omega_rad_per_s"].as_f64().unwrap(), 2.0 * omega);
        assert!(found["overshoot"].as_f64().unwrap() <= 0.05);
        if t["rule"] == "torque_budget" {
            assert!(found["peak_over_budget"].as_f64().unwrap() <= 1.0);
            assert!(next["peak_over_budget"].as_f64().unwrap() > 1.0);
        } else {
            let bound = t["chattering_bound_nm_per_s"].as_f64().unwrap();
            assert!(found["chattering_nm_per_s"].as_f64().unwrap() <= bound);
            let over = next["overshoot"].as_f64().is_none_or(|o| o > 0.05);
            assert!(over || next["chattering_nm_per_s"].as_f64().unwrap() > bound);
        }
        assert_eq!(t["kp"][0].as_f64().unwrap(), omega * omega);
        assert_eq!(t["kd"][4].as_f64().unwrap(), 2.0 * omega);
    }
    // The torque-budget column, run on the tuning's own scenario (the base condition), stays under
    // the budget: the same run as the search's.
    let budget_cell = cells
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["condition"] == "base" && c["controller"] == "CT + FTDO (torque budget)")
        .unwrap();
    assert!(budget_cell["peak_over_budget"].as_f64().unwrap() <= 1.0);
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(readme.contains("## Tuned gains") && out.join("trade.png").exists());

    // [[tuned]] without its [tuning] table is refused, naming it.
    let no_grid = text.replacen(
        "[[controllers]]",
        "torque_budget_nm = [1.0, 1.0, 1.0, 1.0, 1.0]\n[[tuned]]\nlabel = \"t\"\nlaw = \"computed_torque\"\nrule = \"bandwidth\"\n\n[[controllers]]",
        1,
    );
    std::fs::write(&file, no_grid).unwrap();
    let bad = exofmu(&["compare", f, "--out", o, "--force"]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains("[tuning]"), "{err}");
}
