//! `exofmu sweep` on the small CI campaign: the recorded settling times against an independent
//! computation (each run re-simulated in full and its settling times computed offline from the
//! whole recording), shards merged against one whole run, resume after an interruption, and the
//! refusals.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu, repo};

use std::path::Path;
use std::process::Output;

use exo_campaign::{overlay, read_csv, Campaign, JobResult};
use exo_model::PaperConstants;
use exo_sim::{merge_toml, settling_time, Scenario};

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exofmu failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

const CAMPAIGN: &str = "models/campaigns/ci-small.toml";

fn rows(path: &Path) -> Vec<JobResult> {
    read_csv(&std::fs::read_to_string(path).unwrap(), "x", false).unwrap()
}

/// Rows without the wall-clock column, which differs between runs.
fn comparable(mut rows: Vec<JobResult>) -> Vec<JobResult> {
    for r in &mut rows {
        r.wall_time_s = 0.0;
    }
    rows
}

fn base_table() -> toml::Table {
    let path = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    let mut t: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let model = t.get_mut("model").unwrap().as_table_mut().unwrap();
    for key in ["plant_constants", "nominal_constants"] {
        let abs = repo().join("models/scenarios/../constants/paper.toml");
        model.insert(key.into(), abs.to_string_lossy().into_owned().into());
    }
    t
}

fn paper() -> PaperConstants {
    PaperConstants::from_toml_str(
        &std::fs::read_to_string(repo().join("models/constants/paper.toml")).unwrap(),
    )
    .unwrap()
}

/// Settling times computed offline from a full recording of the scenario (no early stop).
fn offline_settling(scenario: &Scenario, observer: bool, c: &Campaign) -> [Option<f64>; 3] {
    let constants = paper();
    let rec = scenario
        .build(&constants, &constants)
        .unwrap()
        .run()
        .unwrap();
    let times: Vec<f64> = rec.samples.iter().map(|s| s.t_s).collect();
    let st = &c.settling;
    [
        settling_time(
            &times,
            rec.samples.iter().map(|s| s.e1.amax()),
            st.tracking_tolerance_rad,
        ),
        settling_time(
            &times,
            rec.samples.iter().map(|s| s.s.amax()),
            st.surface_tolerance,
        ),
        if observer {
            settling_time(
                &times,
                rec.samples.iter().map(|s| (s.d - s.v_o).amax()),
                st.observer_tolerance,
            )
        } else {
            None
        },
    ]
}

#[test]
fn sweep_settling_times_match_a_full_offline_recomputation_and_shards_merge_to_the_whole() {
    let campaign =
        Campaign::from_toml_str(&std::fs::read_to_string(repo().join(CAMPAIGN)).unwrap()).unwrap();
    let whole = tempfile::tempdir().unwrap();
    let whole_dir = whole.path().to_str().unwrap();
    ok(&exofmu(&["sweep", "run", CAMPAIGN, "--out", whole_dir]));
    let all = rows(&whole.path().join("runs.csv"));
    assert_eq!(all.len(), campaign.runs * campaign.controllers.len());
    assert!(all.iter().all(|r| r.error.is_none()), "{all:?}");

    // Every row against the full re-simulation at the row's period.
    let base_table = base_table();
    let base = Scenario::from_table(base_table.clone()).unwrap();
    let mut checked = 0;
    for row in &all {
        let spec = campaign
            .controllers
            .iter()
            .find(|c| c.label == row.controller)
            .unwrap();
        let draw = campaign.draw(row.run);
        assert!((draw.e1.norm() - row.e1_norm_rad).abs() <= 1e-12 * row.e1_norm_rad);
        let mut t = base_table.clone();
        merge_toml(
            &mut t,
            overlay(&campaign, &base, &draw, spec, row.control_period_s),
        );
        let scenario = Scenario::from_table(t).unwrap();
        let [tracking, surface, observer] =
            offline_settling(&scenario, spec.has_observer(), &campaign);
        assert_eq!(
            row.tracking_settle_s, tracking,
            "run {} {}",
            row.run, row.controller
        );
        assert_eq!(
            row.surface_settle_s, surface,
            "run {} {}",
            row.run, row.controller
        );
        assert_eq!(
            row.observer_settle_s, observer,
            "run {} {}",
            row.run, row.controller
        );
        checked += 1;
    }
    assert_eq!(checked, all.len());
    // The draws span the campaign's decades.
    let (lo, hi) = all.iter().fold((f64::MAX, 0.0_f64), |(lo, hi), r| {
        (lo.min(r.e1_norm_rad), hi.max(r.e1_norm_rad))
    });
    assert!(hi / lo > 1e3, "|e1(0)| only spans {lo:e}..{hi:e}");

    // The summary's verdict agrees with the rows and the bound T = 6.8606 s (eq 48, Table 1 gains).
    let summary = std::fs::read_to_string(whole.path().join("summary.md")).unwrap();
    let paper_max = all
        .iter()
        .filter(|r| r.controller == "FTDO + NTSMC")
        .map(|r| r.tracking_settle_s.unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max);
    let held = paper_max <= 6.8606;
    assert_eq!(
        summary.contains("claim held in every run"),
        held,
        "max {paper_max}: {summary}"
    );
    assert!(whole.path().join("settling.png").metadata().unwrap().len() > 10_000);

    // The slowest paper-design run, written as a scenario file, reproduces its row when loaded as
    // a file (base = the 4.1 scenario).
    let worst_dir = whole.path().join("worst");
    let file = std::fs::read_dir(&worst_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            name.starts_with("ftdo") && !name.contains("unsettled")
        })
        .unwrap();
    let mut worst: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let base_path = worst.remove("base").unwrap();
    let base_path = worst_dir.join(base_path.as_str().unwrap());
    assert!(base_path.ends_with("4.1-fixed-time-tracking.toml"));
    assert_eq!(
        std::fs::canonicalize(&base_path).unwrap(),
        std::fs::canonicalize(repo().join("models/scenarios/4.1-fixed-time-tracking.toml"))
            .unwrap()
    );
    let mut t = base_table.clone();
    merge_toml(&mut t, worst);
    let run: usize = file
        .to_string_lossy()
        .rsplit("run")
        .next()
        .unwrap()
        .trim_end_matches(".toml")
        .parse()
        .unwrap();
    let row = all
        .iter()
        .find(|r| r.run == run && r.controller == "FTDO + NTSMC")
        .unwrap();
    // The slowest run that settled: never a failed one (whose time would be "infinite").
    let slowest_settled = all
        .iter()
        .filter(|r| r.controller == "FTDO + NTSMC" && r.error.is_none())
        .filter_map(|r| r.tracking_settle_s)
        .fold(0.0, f64::max);
    assert_eq!(row.tracking_settle_s, Some(slowest_settled));
    let [tracking, _, _] = offline_settling(&Scenario::from_table(t).unwrap(), true, &campaign);
    assert_eq!(tracking, row.tracking_settle_s);

    // Two shards, merged, give the whole campaign's rows.
    let sharded = tempfile::tempdir().unwrap();
    let sdir = sharded.path().to_str().unwrap();
    ok(&exofmu(&[
        "sweep", "run", CAMPAIGN, "--out", sdir, "--shard", "1/2",
    ]));
    ok(&exofmu(&[
        "sweep", "run", CAMPAIGN, "--out", sdir, "--shard", "2/2",
    ]));
    let s1 = sharded.path().join("shard-1-of-2.csv");
    let s2 = sharded.path().join("shard-2-of-2.csv");
    assert!(rows(&s1).iter().all(|r| r.run % 2 == 0));
    let merged_dir = sharded.path().join("merged");
    let m = merged_dir.to_str().unwrap();
    // One shard alone is refused: runs are missing.
    let o = exofmu(&["sweep", "merge", CAMPAIGN, s1.to_str().unwrap(), "--out", m]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    // The same shard twice is refused: duplicates.
    let o = exofmu(&[
        "sweep",
        "merge",
        CAMPAIGN,
        s1.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        m,
    ]);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("twice"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    ok(&exofmu(&[
        "sweep",
        "merge",
        CAMPAIGN,
        s1.to_str().unwrap(),
        s2.to_str().unwrap(),
        "--out",
        m,
    ]));
    assert_eq!(
        comparable(rows(&merged_dir.join("runs.csv"))),
        comparable(all.clone())
    );

    // A second run into the same folder is refused unless asked.
    let o = exofmu(&["sweep", "run", CAMPAIGN, "--out", whole_dir]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));

    // Resume: an interrupted shard (some rows, then a truncated line) continues to the same result.
    let resumed = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(whole.path().join("runs.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.truncate(1 + 7);
    let mut partial = lines.join("\n");
    partial.push_str("\n0123abc,4,FTDO");
    std::fs::write(resumed.path().join("runs.csv.partial"), partial).unwrap();
    let rdir = resumed.path().to_str().unwrap();
    let o = exofmu(&["sweep", "run", CAMPAIGN, "--out", rdir]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    ok(&exofmu(&[
        "sweep", "run", CAMPAIGN, "--out", rdir, "--resume",
    ]));
    assert_eq!(
        comparable(rows(&resumed.path().join("runs.csv"))),
        comparable(all)
    );
    assert!(!resumed.path().join("runs.csv.partial").exists());
}

#[test]
fn bad_campaign_files_are_errors_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join(CAMPAIGN)).unwrap();
    let base = repo().join("models/scenarios/4.1-fixed-time-tracking.toml");
    let text = text.replace(
        "\"../scenarios/4.1-fixed-time-tracking.toml\"",
        &format!("{:?}", base.to_string_lossy()),
    );
    for (from, to, expected) in [
        (
            "min = 1e-3\nmax = 1e3",
            "min = 0.0\nmax = 1e3",
            "initial_error",
        ),
        ("runs = 6", "runs = 0", "runs"),
        ("hold_s = 1.0", "hold_s = -1.0", "settling.hold_s"),
        (
            "law = \"finite_time_ntsm\"",
            "law = \"sliding\"",
            "unknown variant",
        ),
        (
            "seed = 20201",
            "seed = 20201\nrunz = 3",
            "unknown field `runz`",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let path = dir.path().join("c.toml");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let o = exofmu(&[
            "sweep",
            "run",
            path.to_str().unwrap(),
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(expected) && err.contains("c.toml"),
            "{to}: {err}"
        );
    }
    let o = exofmu(&["sweep", "run", CAMPAIGN, "--shard", "3/2"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 ≤ k ≤ n"));
}
