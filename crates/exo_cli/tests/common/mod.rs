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

/// `models/arms/ARM.toml`.
pub fn arm_file(arm: &str) -> PathBuf {
    repo().join(format!("models/arms/{arm}.toml"))
}

/// `models/scenarios/own-arm-ARM.toml`.
pub fn own_arm_scenario(arm: &str) -> PathBuf {
    repo().join(format!("models/scenarios/own-arm-{arm}.toml"))
}

/// Packs the arm file `arm` (with `scenario`, if any) into `dir/out` by `exofmu fmu SUBCOMMAND`
/// (`arm` or `arm-plant`), a stand-in file as the linux64 binary (the packer copies its bytes):
/// the exit status and stderr.
pub fn pack_arm(
    dir: &Path,
    subcommand: &str,
    arm: &Path,
    scenario: Option<&Path>,
    out: &str,
) -> (Option<i32>, String) {
    let fake = dir.join("fake.so");
    std::fs::write(&fake, b"stand-in binary").unwrap();
    let mut args = vec![
        "fmu".to_owned(),
        subcommand.into(),
        "--arm".into(),
        arm.display().to_string(),
        "--binary".into(),
        format!("linux64={}", fake.display()),
        "--out".into(),
        out.into(),
    ];
    if let Some(s) = scenario {
        args.extend(["--scenario".into(), s.display().to_string()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = exofmu_in(dir, &args);
    (o.status.code(), stderr(&o))
}

/// The text of the file `name` in the zip archive at `path`.
pub fn zip_entry(path: &Path, name: &str) -> String {
    use std::io::Read;
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut text = String::new();
    z.by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// `exofmu fmu SUBCOMMAND` of the Panda with the 2-link scenario: refused with the rule (exit
/// status 2), no archive written.
pub fn assert_other_joint_count_refused(subcommand: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = pack_arm(
        dir.path(),
        subcommand,
        &arm_file("panda"),
        Some(&own_arm_scenario("planar-2link")),
        "x.fmu",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("the arm has 7 joints: every per-joint list needs 7 entries"),
        "{err}"
    );
    assert!(!dir.path().join("x.fmu").exists());
}
