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

/// The FMI 3.0 archives `dir/a-fmi3.fmu` and `dir/b-fmi3.fmu` that `exofmu fmu arm` or
/// `arm-plant` wrote beside the Panda's FMI 2.0 `dir/a.fmu`: equal (deterministic), the joint
/// vectors as arrays of 7 (`arrays_of_7` Dimension elements), the FMI 2.0 archive's `resources`
/// files, the linux64 binary `MODEL.so` in FMI 3.0's x86_64-linux folder. Its modelDescription and
/// documentation, for the caller's own checks.
pub fn assert_fmi3_archive_beside(
    dir: &Path,
    model_identifier: &str,
    arrays_of_7: usize,
    resources: &[&str],
) -> (String, String) {
    let (a, a3, b3) = (
        dir.join("a.fmu"),
        dir.join("a-fmi3.fmu"),
        dir.join("b-fmi3.fmu"),
    );
    assert_eq!(std::fs::read(&a3).unwrap(), std::fs::read(&b3).unwrap());
    let xml3 = zip_entry(&a3, "modelDescription.xml");
    assert!(xml3.contains(r#"fmiVersion="3.0""#), "{xml3}");
    assert!(
        xml3.contains(r#"<Float64 name="q" "#) && !xml3.contains(r#"name="q[1]""#),
        "{xml3}"
    );
    assert_eq!(
        xml3.matches(r#"<Dimension start="7"/>"#).count(),
        arrays_of_7,
        "{xml3}"
    );
    let doc3 = zip_entry(&a3, "documentation/index.html");
    assert!(doc3.contains("An FMI 3.0 Co-Simulation FMU"), "{doc3}");
    for file in resources {
        let name = format!("resources/{file}");
        assert_eq!(zip_entry(&a3, &name), zip_entry(&a, &name), "{name}");
    }
    assert_eq!(
        zip_entry(&a3, &format!("binaries/x86_64-linux/{model_identifier}.so")),
        "stand-in binary"
    );
    (xml3, doc3)
}

/// `exofmu fmu SUBCOMMAND` of the 2-link without a scenario into `dir/d.fmu`: packed, for 2
/// joints; its `resources/MANIFEST` and documentation.
pub fn pack_without_scenario(dir: &Path, subcommand: &str, manifest: &str) -> (String, String) {
    let (code, err) = pack_arm(dir, subcommand, &arm_file("planar-2link"), None, "d.fmu");
    assert_eq!(code, Some(0), "{err}");
    let path = dir.join("d.fmu");
    let manifest = zip_entry(&path, &format!("resources/{manifest}"));
    assert!(manifest.contains("joints = 2\n"), "{manifest}");
    (manifest, zip_entry(&path, "documentation/index.html"))
}
