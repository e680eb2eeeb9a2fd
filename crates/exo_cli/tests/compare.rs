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

#[test]
fn compare_fills_every_cell_and_respects_the_torque_limits() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("small.toml");
    std::fs::write(&file, comparison("")).unwrap();
    let out = dir.path().join("out");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let run = exofmu(&["compare", f, "--out", o]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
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
