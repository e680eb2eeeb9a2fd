//! Mutated values in scenario and campaign files: NaN, ±inf, 0, negatives, 1e300, 1e-300 and
//! huge integers in every numeric key. Each run must end within a few seconds with status 0, 1
//! (a run that failed) or 2 (bad input), and a failure must be one `error:` line: never a panic
//! (status 101), an abort (a signal), or a run without end.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The values every numeric key is replaced with (TOML literals).
const VALUES: [&str; 10] = [
    "nan",
    "inf",
    "-inf",
    "0",
    "-1.0",
    "1e300",
    "1e-300",
    "-1e300",
    "9223372036854775807",
    "-9223372036854775808",
];

/// Longest accepted wall time of one run.
const LIMIT: Duration = Duration::from_secs(10);

/// Every numeric leaf of `table` as a key path (the first element of an array stands for it).
fn numeric_paths(value: &toml::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match value {
        toml::Value::Integer(_) | toml::Value::Float(_) => out.push(path.clone()),
        toml::Value::Table(t) => {
            for (k, v) in t {
                path.push(k.clone());
                numeric_paths(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            if let Some(first) = a.first() {
                path.push("0".to_owned());
                numeric_paths(first, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// `text` with the value at `path` replaced by the TOML literal `literal`.
fn mutate(table: &toml::Table, path: &[String], literal: &str) -> String {
    let mut t = table.clone();
    let replacement: toml::Value = toml::from_str::<toml::Table>(&format!("x = {literal}"))
        .unwrap()
        .remove("x")
        .unwrap();
    let mut slot: &mut toml::Value = t.get_mut(&path[0]).unwrap();
    for key in &path[1..] {
        slot = match slot {
            toml::Value::Table(inner) => inner.get_mut(key).unwrap(),
            toml::Value::Array(a) => &mut a[key.parse::<usize>().unwrap()],
            _ => unreachable!(),
        };
    }
    *slot = replacement;
    toml::to_string(&t).unwrap()
}

struct Outcome {
    code: Option<i32>,
    stderr: String,
    elapsed: Duration,
}

fn run(dir: &Path, args: &[&str]) -> Outcome {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_exofmu"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if started.elapsed() > LIMIT {
            child.kill().ok();
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let o = child.wait_with_output().unwrap();
    Outcome {
        code: o.status.code(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        elapsed: started.elapsed(),
    }
}

/// Runs every mutation of `base` (written to `name` in a fresh folder) with `args`; returns the
/// number of runs and the slowest.
fn fuzz(base: &str, name: &str, args: &[&str]) -> (usize, Duration) {
    let table: toml::Table = toml::from_str(base).unwrap();
    let mut paths = Vec::new();
    numeric_paths(
        &toml::Value::Table(table.clone()),
        &mut Vec::new(),
        &mut paths,
    );
    assert!(paths.len() > 5, "{paths:?}");
    let dir = tempfile::tempdir().unwrap();
    // The file as given must run: the mutations start from a valid input.
    std::fs::write(dir.path().join(name), base).unwrap();
    let o = run(dir.path(), args);
    assert_eq!(o.code, Some(0), "the unmutated file fails: {}", o.stderr);
    let (mut runs, mut slowest) = (0, Duration::ZERO);
    let mut statuses = [0usize; 3];
    let mut failures = Vec::new();
    for path in &paths {
        for literal in VALUES {
            std::fs::write(dir.path().join(name), mutate(&table, path, literal)).unwrap();
            let o = run(dir.path(), args);
            runs += 1;
            slowest = slowest.max(o.elapsed);
            let key = path.join(".");
            if let Some(c @ 0..=2) = o.code {
                statuses[c as usize] += 1;
            }
            let errors: Vec<&str> = o
                .stderr
                .lines()
                .filter(|l| l.starts_with("error:"))
                .collect();
            let ok = match o.code {
                Some(0) => true,
                Some(1 | 2) => {
                    errors.len() == 1 && o.stderr.ends_with('\n') && {
                        let last = o.stderr.lines().last().unwrap_or("");
                        last.starts_with("error:")
                    }
                }
                _ => false,
            };
            if !ok || o.elapsed > LIMIT {
                failures.push(format!(
                    "{key} = {literal}: status {:?} after {:.1} s: {}",
                    o.code,
                    o.elapsed.as_secs_f64(),
                    o.stderr
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {runs} runs:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("exit status 0, 1, 2: {statuses:?}");
    assert!(statuses[0] > 0 && statuses[2] > 0, "{statuses:?}");
    (runs, slowest)
}

#[test]
fn mutated_scenario_values_end_in_a_result_or_one_line_of_error() {
    // Scenario 4.1 written out whole (its base merged in), shortened to 0.02 s so that the
    // mutations that stay valid run quickly; a passive observer so that its keys are mutated too.
    let text = std::fs::read_to_string(
        common::repo().join("models/scenarios/4.2-observer-comparison.toml"),
    )
    .unwrap();
    let mut own: toml::Table = toml::from_str(&text).unwrap();
    own.remove("base");
    let base: toml::Table = toml::from_str(
        &std::fs::read_to_string(
            common::repo().join("models/scenarios/4.1-fixed-time-tracking.toml"),
        )
        .unwrap(),
    )
    .unwrap();
    let mut merged = base;
    exo_sim::merge_toml(&mut merged, own);
    merged.insert("duration_s".into(), toml::Value::Float(0.02));
    let model = merged.get_mut("model").unwrap().as_table_mut().unwrap();
    for key in ["plant_constants", "nominal_constants"] {
        model.insert(key.into(), "embedded:models/constants/paper.toml".into());
    }
    let mut sim = merged["simulation"].as_table().unwrap().clone();
    sim.insert("control_period_s".into(), toml::Value::Float(1e-4));
    merged.insert("simulation".into(), toml::Value::Table(sim));
    let (runs, slowest) = fuzz(
        &toml::to_string(&merged).unwrap(),
        "s.toml",
        &[
            "reproduce",
            "--scenario",
            "s.toml",
            "--skip-convergence",
            "--skip-plants",
            "--out",
            "out",
        ],
    );
    eprintln!(
        "{runs} scenario mutations, slowest {:.2} s",
        slowest.as_secs_f64()
    );
}

#[test]
fn mutated_campaign_values_end_in_a_result_or_one_line_of_error() {
    let text = std::fs::read_to_string(common::repo().join("models/campaigns/ci-small.toml"))
        .unwrap()
        .replace(
            "base_scenario = \"../scenarios/4.1-fixed-time-tracking.toml\"",
            "base_scenario = \"embedded:models/scenarios/4.1-fixed-time-tracking.toml\"",
        )
        .replace("runs = 6", "runs = 1")
        .replace("duration_s = 10.0", "duration_s = 0.02");
    let (runs, slowest) = fuzz(
        &text,
        "c.toml",
        &[
            "sweep",
            "run",
            "c.toml",
            "--out",
            "sweep",
            "--force",
            "--threads",
            "1",
        ],
    );
    eprintln!(
        "{runs} campaign mutations, slowest {:.2} s",
        slowest.as_secs_f64()
    );
}
