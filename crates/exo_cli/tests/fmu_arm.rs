//! `exofmu fmu arm`: the archive is deterministic and sized to the arm; the parameters come from
//! the scenario or the documented defaults; a scenario written for another joint count is refused
//! with the rule (exit status 2). The FMU's behaviour is `cosim_master`'s `arm_fmu` test.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu_in, repo, stderr};

use std::io::Read;
use std::path::Path;

/// Packs `arm` (with `scenario`, if any) into `dir/out.fmu`, a stand-in file as the binary (the
/// packer copies its bytes); the exit status and stderr.
fn pack(dir: &Path, arm: &str, scenario: Option<&str>, out: &str) -> (Option<i32>, String) {
    let fake = dir.join("fake.so");
    std::fs::write(&fake, b"stand-in binary").unwrap();
    let arm = repo().join(format!("models/arms/{arm}.toml"));
    let binary = format!("linux64={}", fake.display());
    let mut args = vec![
        "fmu".to_owned(),
        "arm".into(),
        "--arm".into(),
        arm.display().to_string(),
        "--binary".into(),
        binary,
        "--out".into(),
        out.into(),
    ];
    if let Some(s) = scenario {
        args.extend([
            "--scenario".into(),
            repo()
                .join(format!("models/scenarios/{s}.toml"))
                .display()
                .to_string(),
        ]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = exofmu_in(dir, &args);
    (o.status.code(), stderr(&o))
}

fn entry(path: &Path, name: &str) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut text = String::new();
    z.by_name(name).unwrap().read_to_string(&mut text).unwrap();
    text
}

#[test]
fn the_archive_is_deterministic_and_sized_to_the_arm() {
    let dir = tempfile::tempdir().unwrap();
    for out in ["a.fmu", "b.fmu"] {
        let (code, err) = pack(dir.path(), "panda", Some("own-arm-panda"), out);
        assert_eq!(code, Some(0), "{err}");
    }
    let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let xml = entry(&a, "modelDescription.xml");
    assert!(xml.contains(r#"name="q[7]""#) && !xml.contains(r#"name="q[8]""#));
    assert!(!xml.contains("constant_set"));
    // The scenario's FTDO gain g (own-arm-panda.toml) is the start value.
    let scenario =
        std::fs::read_to_string(repo().join("models/scenarios/own-arm-panda.toml")).unwrap();
    let table: toml::Table = scenario.parse().unwrap();
    let g = table["observer"]["fixed_time"]["g"].as_float().unwrap();
    assert!(
        xml.contains(r#"name="g" valueReference"#) && xml.contains(&format!(r#"start="{g:?}""#)),
        "g = {g}"
    );
    let doc = entry(&a, "documentation/index.html");
    assert!(doc.contains("<code>panda</code>, 7 joints"), "{doc}");
    assert!(doc.contains("own-arm-panda.toml"), "{doc}");
    assert_eq!(
        entry(&a, "resources/panda.toml"),
        std::fs::read_to_string(repo().join("models/arms/panda.toml")).unwrap()
    );
}

#[test]
fn without_a_scenario_the_defaults_start_the_observer_at_zero() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = pack(dir.path(), "planar-2link", None, "d.fmu");
    assert_eq!(code, Some(0), "{err}");
    let path = dir.path().join("d.fmu");
    let manifest = entry(&path, "resources/exo_arm_controller.toml");
    assert!(manifest.contains("joints = 2\n"), "{manifest}");
    assert!(manifest.contains("\"w0[1]\" = 0.0\n"), "{manifest}");
    assert!(entry(&path, "documentation/index.html").contains("the defaults"));
}

#[test]
fn a_scenario_for_another_joint_count_is_refused_with_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = pack(dir.path(), "panda", Some("own-arm-planar-2link"), "x.fmu");
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("the arm has 7 joints: every per-joint list needs 7 entries"),
        "{err}"
    );
    assert!(!dir.path().join("x.fmu").exists());
}
