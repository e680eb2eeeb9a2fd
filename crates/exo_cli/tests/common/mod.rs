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

/// Runs `exofmu` in `dir` (another folder than the repository).
pub fn exofmu_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exofmu"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}
