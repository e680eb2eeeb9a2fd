//! Error chains print each cause once, on one line, with the exit status of bad input (2). The
//! exact text of three chains is pinned: an FMU whose binary is not a shared library, an FMU whose
//! modelDescription.xml is not XML, and a missing file at the end of a `base` chain.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu_in, stderr};

use std::io::Write;
use std::path::Path;

/// The embedded controller FMU with `replace(name, bytes)` applied to its entries.
fn altered_fmu(dir: &Path, name: &str, replace: impl Fn(&str, Vec<u8>) -> Vec<u8>) {
    let o = exofmu_in(dir, &["fmu", "export", "--out", "."]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(dir.join("exo_controller.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(dir.join(name)).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let entry_name = entry.name().to_owned();
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut entry, &mut data).unwrap();
        out.start_file(
            entry_name.as_str(),
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        out.write_all(&replace(&entry_name, data)).unwrap();
    }
    out.finish().unwrap();
}

fn simulate(dir: &Path, fmu: &str) -> (Option<i32>, String) {
    let o = exofmu_in(
        dir,
        &["simulate", fmu, "--stop-time", "0.001", "--step", "0.001"],
    );
    (o.status.code(), stderr(&o))
}

#[test]
fn a_broken_fmu_binary_prints_the_loader_s_message_once() {
    let dir = tempfile::tempdir().unwrap();
    altered_fmu(dir.path(), "broken.fmu", |name, data| {
        if name.starts_with("binaries/") {
            b"not a shared library".to_vec()
        } else {
            data
        }
    });
    let (code, err) = simulate(dir.path(), "broken.fmu");
    assert_eq!(code, Some(2), "{err}");
    // error: loading broken.fmu: cannot load <X>/binaries/linux64/exo_controller.so: <X>/...: <dlerror>
    let rest = err
        .strip_prefix("error: loading broken.fmu: cannot load ")
        .and_then(|r| r.strip_suffix(": file too short\n"))
        .unwrap_or_else(|| panic!("unexpected: {err}"));
    let (library, dlerror_path) = rest.split_once(": ").unwrap();
    assert!(
        library.ends_with("/binaries/linux64/exo_controller.so"),
        "{err}"
    );
    assert_eq!(
        library, dlerror_path,
        "dlerror names the file itself: {err}"
    );
    assert_eq!(err.matches("file too short").count(), 1, "{err}");
}

#[test]
fn a_malformed_model_description_prints_the_parser_s_message_once() {
    let dir = tempfile::tempdir().unwrap();
    altered_fmu(dir.path(), "bad.fmu", |name, data| {
        if name == "modelDescription.xml" {
            b"<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\"".to_vec()
        } else {
            data
        }
    });
    let (code, err) = simulate(dir.path(), "bad.fmu");
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(
        err,
        "error: loading bad.fmu: bad.fmu/modelDescription.xml: malformed XML: \
         syntax error: tag not closed: `>` not found before end of input\n"
    );
}

#[test]
fn a_missing_file_at_the_end_of_a_base_chain_is_named_once() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.toml"), "base = \"b.toml\"\n").unwrap();
    std::fs::write(dir.path().join("b.toml"), "base = \"missing.toml\"\n").unwrap();
    let o = exofmu_in(
        dir.path(),
        &["reproduce", "--scenario", "a.toml", "--out", "out"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: scenario file a.toml: key `base`: scenario file b.toml: key `base`: \
         cannot read missing.toml: No such file or directory (os error 2)\n"
    );
}

#[test]
fn a_divergence_exits_with_1_and_usage_errors_with_2() {
    let dir = tempfile::tempdir().unwrap();
    // The arm starts at rest and the controller moves it: a |q̇| bound of 1e-3 rad/s is broken.
    std::fs::write(
        dir.path().join("diverge.toml"),
        "base = \"embedded:models/scenarios/4.1-fixed-time-tracking.toml\"\nid = \"d\"\n\
         duration_s = 0.5\n[simulation]\nmax_abs_qd_rad_per_s = 1e-3\n",
    )
    .unwrap();
    let o = exofmu_in(
        dir.path(),
        &[
            "reproduce",
            "--scenario",
            "diverge.toml",
            "--skip-convergence",
            "--skip-plants",
            "--out",
            "o",
        ],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("diverged at t = "), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let o = exofmu_in(dir.path(), &["reproduce", "--no-such-flag"]);
    assert_eq!(o.status.code(), Some(2));
    let help = exofmu_in(dir.path(), &["--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(
        text.contains("Exit status: 0 success; 1 a run failed"),
        "{text}"
    );
}
