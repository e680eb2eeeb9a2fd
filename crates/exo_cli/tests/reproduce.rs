//! The main job end to end: `exofmu reproduce` on the repository's scenarios, and its error
//! messages for bad input.

#![allow(clippy::unwrap_used)]

mod common;

use common::{assert_fails_naming, exofmu, exofmu_in, repo, stderr};

use std::path::{Path, PathBuf};

/// The main job from a folder that is not the repository: everything it needs is compiled in.
#[test]
fn reproduce_writes_csv_figures_and_a_summary_of_every_claim() {
    let tmp = tempfile::tempdir().unwrap();
    let o = exofmu_in(tmp.path(), &["reproduce", "--out", "out"]);
    assert!(o.status.success(), "reproduce failed: {}", stderr(&o));
    let out = tmp.path().join("out");
    let out = out.as_path();

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let claims = summary["claims"].as_array().unwrap();
    assert_eq!(
        claims.len(),
        11,
        "6 claims of section 4.1 and 5 of section 4.2"
    );
    for c in claims {
        let v = c["verdict"].as_str().unwrap();
        assert!(["holds", "partly", "does_not_hold"].contains(&v), "{c}");
        assert!(!c["measured"].as_str().unwrap().is_empty());
    }
    let bounds = claims
        .iter()
        .find(|c| c["claim"].as_str().unwrap().starts_with("ε = 0.998"))
        .unwrap();
    assert_eq!(bounds["verdict"], "holds");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("| scenario | source | claim |") && md.contains("4.2"));

    // CSV: t_s + 11 quantities × 5 joints, one row per millisecond over 10 s.
    let csv = std::fs::read_to_string(out.join("4.1/timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 11 * 5);
    assert_eq!(header[0], "t_s");
    assert!(header.contains(&"tau_nm_3") && header.contains(&"d_rad_per_s2_5"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 10_001);
    assert!((rows.last().unwrap()[0] - 10.0).abs() < 1e-9);
    assert!(rows
        .iter()
        .all(|r| r.len() == header.len() && r.iter().all(|x| x.is_finite())));
    // The CSV carries the same initial state as the scenario file.
    assert_eq!(&rows[0][1..6], &[0.1, 0.2, 0.3, 0.4, 0.5]);

    let csv42 = std::fs::read_to_string(out.join("4.2/timeseries.csv")).unwrap();
    let header42 = csv42.lines().next().unwrap();
    assert!(header42.contains("v_ftdo_rad_per_s2_1") && header42.contains("v_fto_rad_per_s2_5"));

    for png in [
        "4.1/fig04_joint1_tracking.png",
        "4.1/fig08_joint5_tracking.png",
        "4.1/fig09_control_torque.png",
        "4.1/fig10_observer_error.png",
        "4.1/fig11_tracking_error.png",
        "4.2/fig12_observer_comparison.png",
    ] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 10_000,
            "{png}"
        );
    }

    // The controller FMU is compiled in and written beside the results.
    let fmu = &summary["fmu_in_the_loop"];
    assert!(fmu.is_object(), "no FMU-in-the-loop run");
    assert_eq!(fmu["fmu"], "fmu/exo_controller.fmu");
    assert!(out.join("fmu/exo_controller.fmu").is_file());
    assert_eq!(fmu["bit_identical"], true, "{fmu}");
    assert_eq!(fmu["max_abs_tau_diff_nm"], 0.0);
    assert!(md.contains("Controller FMU in the loop"));

    // 4.1 on the paper, rigid-body and Rapier plants, natively and with the FMU.
    let plants = summary["plants"].as_array().expect("plants section");
    assert_eq!(plants.len(), 3);
    for p in plants {
        let settle = p["tracking_settle_s"].as_array().unwrap();
        let last = settle.last().unwrap().as_array().unwrap();
        assert_eq!(last[0], 1e-3);
        assert!(last[1].as_f64().is_some_and(|t| t < 1.0), "{p}");
        assert!(p["rms_e1_second_half_rad"].as_f64().unwrap() < 1e-5, "{p}");
        assert_eq!(p["fmu"]["bit_identical"], true, "{p}");
    }
    // The paper plant is the nominal model; the rigid arms differ from it by a few per cent (model.md §7).
    assert_eq!(plants[0]["rms_d_mismatch"], 0.0);
    for p in &plants[1..] {
        let share = p["mismatch_share"].as_f64().unwrap();
        assert!((0.01..0.3).contains(&share), "{p}");
    }
    // Each plant's time series, for `exofmu view` to overlay on out/4.1.
    for plant in ["paper", "rigid", "rapier"] {
        let csv = std::fs::read_to_string(out.join(format!("plants/4.1/{plant}/timeseries.csv")))
            .unwrap();
        let native = std::fs::read_to_string(out.join("4.1/timeseries.csv")).unwrap();
        assert_eq!(
            csv.lines().next(),
            native.lines().next(),
            "{plant}: same columns"
        );
        assert_eq!(
            csv.lines().count(),
            native.lines().count(),
            "{plant}: same rows"
        );
    }
    // ... and the viewer page of 4.1 overlays them; 4.2's has no plants to overlay.
    for (id, overlaid) in [("4.1", true), ("4.2", false)] {
        let o = exofmu_in(tmp.path(), &["view", &format!("out/{id}")]);
        assert!(o.status.success(), "view {id} failed: {}", stderr(&o));
        let page = std::fs::read_to_string(out.join(format!("{id}/view.html"))).unwrap();
        for plant in ["paper", "rigid", "rapier"] {
            let name = format!("\"name\":\"plant {plant}\"");
            assert_eq!(page.contains(&name), overlaid, "{id}: {plant}");
        }
    }
    assert!(md.contains("Scenario 4.1 on three plants"));
    let plants_md = std::fs::read_to_string(out.join("plants/plants.md")).unwrap();
    assert!(
        !plants_md.contains("not run") && !md.contains("Not run"),
        "{plants_md}"
    );

    // 4.1 and 4.1-torque-limited on the Rapier arm with each actuator.
    let actuators = summary["rapier_actuators"]
        .as_array()
        .expect("actuator section");
    assert_eq!(actuators.len(), 6, "2 scenarios × torque, motor, servo");
    for a in actuators {
        let m = &a["metrics"];
        assert!(m.is_object(), "{a}");
        if a["actuator"] == "motor" {
            let dq = m["max_abs_q_diff_from_torque_rad"].as_f64().unwrap();
            assert!(dq > 0.0 && dq < 1e-4, "motor vs torque path: {a}");
        }
        if a["scenario"] == "4.1-torque-limited" {
            let over = m["max_applied_over_limit"].as_f64().unwrap();
            assert!(over <= 1.001, "a joint got more than its limit: {a}");
        }
    }
    assert!(md.contains("Rapier arm: torque, motor and servo actuators"));
    assert!(std::fs::read(out.join("plants/tracking.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));

    let convergence: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("4.1/convergence.json")).unwrap())
            .unwrap();
    assert_eq!(convergence["period_rows"].as_array().unwrap().len(), 6);
    let converged = convergence["largest_converged_period_s"].as_f64().unwrap();
    let default = convergence["default_period_s"].as_f64().unwrap();
    assert!(
        converged >= default,
        "the default period {default} s must be one the study accepts ({converged} s)"
    );
}

/// A second run does not overwrite the first silently: the earlier results move to OUT.previous,
/// and the run writes into OUT.partial until it has finished.
#[test]
fn a_second_reproduce_keeps_the_first_results_in_out_previous() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let args = [
        "reproduce",
        "--scenario",
        "models/scenarios/4.2b-ftdo-in-the-loop.toml",
        "--skip-convergence",
        "--skip-plants",
        "--out",
        out.to_str().unwrap(),
    ];
    let first = exofmu(&args);
    assert!(first.status.success(), "{}", stderr(&first));
    std::fs::write(out.join("marker"), "first run").unwrap();
    let second = exofmu(&args);
    assert!(second.status.success(), "{}", stderr(&second));
    let previous = tmp.path().join("out.previous");
    assert_eq!(
        std::fs::read_to_string(previous.join("marker")).unwrap(),
        "first run"
    );
    assert!(out.join("summary.md").is_file() && !out.join("marker").exists());
    assert!(!tmp.path().join("out.partial").exists());
    assert!(String::from_utf8_lossy(&second.stdout).contains("out.previous"));
}

#[test]
fn a_missing_scenario_file_is_named() {
    let o = exofmu(&[
        "reproduce",
        "--scenario",
        "models/scenarios/nope.toml",
        "--out",
        "/tmp/never",
    ]);
    assert_fails_naming(&o, "models/scenarios/nope.toml", "the error names it");
}

fn write_scenario(dir: &Path, body: &str) -> PathBuf {
    let path = dir.join("bad.toml");
    let base = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    std::fs::write(&path, format!("base = \"{}\"\n{body}", base.display())).unwrap();
    path
}

#[test]
fn a_bad_scenario_names_the_file_the_key_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cases = [
        ("[controller]\nkone = 1.0\n", "kone"),
        (
            "[simulation]\nplant_substeps = 0\n",
            "simulation.plant_substeps",
        ),
        ("[controller]\nn2 = 4\n", "controller.n2"),
        (
            "[model]\nplant_constants = \"missing.toml\"\n",
            "model.plant_constants",
        ),
        ("duration_s = \"ten\"\n", "duration_s"),
    ];
    for (body, key) in cases {
        let file = write_scenario(dir.path(), body);
        let o = exofmu(&[
            "reproduce",
            "--scenario",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{body} was accepted");
        assert!(
            err.contains("bad.toml") && err.contains(key),
            "for {body:?}: {err}"
        );
        assert!(!out.exists(), "nothing is written when an input is bad");
    }
}

/// `exofmu simulate` runs the controller FMU like `fmpy simulate`: inputs from CSV (held), outputs
/// to CSV, start values; the τ it reports equals the native controller's for the same inputs.
#[test]
fn simulate_runs_an_fmu_from_csv_to_csv() {
    let fmu = repo().join("target/fmu/exo_controller.fmu");
    assert!(
        fmu.is_file(),
        "build {} with `bash fmu/exo_controller/build.sh`",
        fmu.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let (input, output) = (dir.path().join("in.csv"), dir.path().join("out.csv"));
    // q[1] steps from 0 to 0.2 rad at t = 0.5 ms; the reference is the internal sin(t + iπ/5).
    std::fs::write(&input, "time,q[1]\n0,0\n0.0005,0.2\n").unwrap();
    // 1 ms in steps of 0.125 ms, then the options of each run.
    let simulate = |options: &[&str]| {
        let mut args = vec![
            "simulate",
            fmu.to_str().unwrap(),
            "--stop-time",
            "0.001",
            "--step",
            "1.25e-4",
        ];
        args.extend_from_slice(options);
        exofmu(&args)
    };
    let o = simulate(&[
        "--input",
        input.to_str().unwrap(),
        "--output",
        output.to_str().unwrap(),
        "--start",
        "use_internal_reference=true",
        "--outputs",
        "e1[1],tau[1]",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&output).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(text.lines().next(), Some("time,e1[1],tau[1]"));
    assert_eq!(rows.len(), 9, "t0 and 8 steps");
    // e1 = q − x_d with x_d,1 = sin(t + π/5); the row at time t_(k+1) was computed with the input of
    // t_k (fmpy's order: set inputs, step, read), so the step shows one row after t = 0.5 ms.
    for (k, r) in rows.iter().enumerate() {
        let q_in = if k >= 5 { 0.2 } else { 0.0 };
        let x_d = (r[0] + std::f64::consts::PI / 5.0).sin();
        assert!(
            (r[1] - (q_in - x_d)).abs() < 1e-12,
            "row {k}: e1 = {}",
            r[1]
        );
        assert!(r[2].is_finite());
    }
    let o = simulate(&["--start", "m1=4"]);
    assert_fails_naming(
        &o,
        "invalid gain `m1`",
        "the FMU's own message, naming its parameter, reaches the user",
    );
}

/// `exofmu system export` writes the bundle, and `exofmu system run` of its `.ssp` reproduces the
/// native 4.1 loop bit for bit (the ordered scheme is the native loop's), its state at t = 0.5 s
/// read back from the CSV; a missing FMU folder is named.
#[test]
fn system_export_and_run_reproduce_the_native_loop() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("system");
    let o = exofmu(&[
        "system",
        "export",
        "--out",
        out.to_str().unwrap(),
        "--stop-time",
        "0.5",
    ]);
    assert!(o.status.success(), "export failed: {}", stderr(&o));
    for f in [
        "OspSystemStructure.xml",
        "SystemStructure.ssd",
        "closed_loop.ssp",
        "exo_plant_paper.fmu",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = dir.path().join("run.csv");
    let ssp = out.join("closed_loop.ssp");
    let o = exofmu(&[
        "system",
        "run",
        ssp.to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "run failed: {}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[0], 0.5);
    let column = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];

    let scenario_text =
        std::fs::read_to_string(repo().join("models/scenarios/4.1-fixed-time-tracking.toml"))
            .unwrap();
    let mut table: toml::Table = toml::from_str(&scenario_text).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(0.5));
    let scenario = exo_sim::Scenario::from_table(table).unwrap();
    let k = exo_model::PaperConstants::from_toml_str(
        &std::fs::read_to_string(repo().join("models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    let native = scenario.build(&k, &k).unwrap().run().unwrap();
    let end = native.samples.last().unwrap();
    for i in 0..5 {
        assert_eq!(
            column(&format!("plant.q[{}]", i + 1)),
            end.q[i],
            "q[{}]",
            i + 1
        );
        assert_eq!(
            column(&format!("plant.qd[{}]", i + 1)),
            end.qd[i],
            "qd[{}]",
            i + 1
        );
    }

    let o = exofmu(&[
        "system",
        "export",
        "--out",
        out.to_str().unwrap(),
        "--fmu-dir",
        "/nonexistent",
    ]);
    assert_fails_naming(
        &o,
        "/nonexistent/exo_controller.fmu not found",
        "the error names it",
    );
}
