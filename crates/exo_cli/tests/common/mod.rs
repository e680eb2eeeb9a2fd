//! Running the `exofmu` binary from the repository root.

#![allow(dead_code, clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn exofmu(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exofmu"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The run failed and its stderr contains `needle` (`why`: what the message shows, for the
/// failure report, which also prints the whole stderr).
pub fn assert_fails_naming(o: &Output, needle: &str, why: &str) {
    assert!(!o.status.success(), "expected a failure: {}", stderr(o));
    assert!(stderr(o).contains(needle), "{why}: {}", stderr(o));
}

/// Runs `exofmu` in `dir` (another folder than the repository).
pub fn exofmu_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exofmu"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}
