//! `exofmu` away from the repository: the embedded model files are listed, printed and written
//! out, and a written-out scenario, edited, runs from the folder it was written to; paths on the
//! command line are relative to the current folder, paths inside a file relative to that file.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu_in, repo, stderr};

#[test]
fn the_embedded_scenarios_are_listed_shown_and_written_out_to_edit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let list = exofmu_in(d, &["scenarios", "list"]);
    assert!(list.status.success(), "{}", stderr(&list));
    let text = String::from_utf8_lossy(&list.stdout);
    for line in [
        "embedded:models/scenarios/4.1-fixed-time-tracking.toml  (scenario 4.1: ",
        "embedded:models/scenarios/4.2-observer-comparison.toml  (scenario 4.2: ",
        "embedded:models/constants/paper.toml",
        "embedded:models/campaigns/robustness.toml",
    ] {
        assert!(text.contains(line), "{line} not in {text}");
    }
    // `show` prints the file as it is in the repository.
    let show = exofmu_in(d, &["scenarios", "show", "4.1-torque-limited"]);
    assert_eq!(
        String::from_utf8_lossy(&show.stdout),
        std::fs::read_to_string(repo().join("models/scenarios/4.1-torque-limited.toml")).unwrap()
    );
    let o = exofmu_in(d, &["scenarios", "show", "nothing"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`nothing` names no embedded file"));

    // `write` writes the file and what it names, in the layout of models/.
    let o = exofmu_in(
        d,
        &["scenarios", "write", "4.1-torque-limited", "--out", "m"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "m/scenarios/4.1-torque-limited.toml",
        "m/scenarios/4.1-fixed-time-tracking.toml",
        "m/constants/paper.toml",
    ] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let again = exofmu_in(
        d,
        &["scenarios", "write", "4.1-torque-limited", "--out", "m"],
    );
    assert_eq!(again.status.code(), Some(2), "no silent overwrite");
    assert!(stderr(&again).contains("--force"));

    // Edited (a 0.05-s run), it runs from here; the CSV has the edited length.
    let path = d.join("m/scenarios/4.1-torque-limited.toml");
    let edited = std::fs::read_to_string(&path).unwrap().replace(
        "id = \"4.1-torque-limited\"",
        "id = \"mine\"\nduration_s = 0.05",
    );
    std::fs::write(&path, edited).unwrap();
    let o = exofmu_in(
        d,
        &[
            "reproduce",
            "--scenario",
            "m/scenarios/4.1-torque-limited.toml",
            "--skip-convergence",
            "--skip-plants",
            "--csv-period-s",
            "0.01",
            "--out",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(d.join("o/mine/timeseries.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 6,
        "header and t = 0, 0.01, ..., 0.05"
    );
    let metrics = std::fs::read_to_string(d.join("o/mine/metrics.json")).unwrap();
    assert!(
        metrics.contains("\"file\": \"m/scenarios/4.1-torque-limited.toml\""),
        "{metrics}"
    );

    // The FMU export is the FMU reproduce runs.
    let o = exofmu_in(d, &["fmu", "export", "--out", "f"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fmu = fmi_import::Fmu::from_file(d.join("f/exo_controller.fmu")).unwrap();
    assert_eq!(
        fmu.description().co_simulation.model_identifier,
        "exo_controller"
    );
}
