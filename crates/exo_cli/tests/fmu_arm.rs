//! `exofmu fmu arm`: the archives (FMI 2.0 and 3.0) are deterministic and sized to the arm; the
//! parameters come from the scenario or the documented defaults; a scenario written for another
//! joint count is refused with the rule (exit status 2). The FMUs' behaviour is `cosim_master`'s
//! `arm_fmu` test.

#![allow(clippy::unwrap_used)]

mod common;

use common::{
    arm_file, assert_fmi3_archive_beside, assert_other_joint_count_refused, exofmu_in, pack_arm,
    pack_without_scenario, repo, stderr, zip_entry as entry,
};

use std::path::Path;

/// Packs the example `arm` (with the example scenario `scenario`, if any) into `dir/out`.
fn pack(dir: &Path, arm: &str, scenario: Option<&str>, out: &str) -> (Option<i32>, String) {
    let scenario = scenario.map(|s| repo().join(format!("models/scenarios/{s}.toml")));
    pack_arm(dir, "arm", &arm_file(arm), scenario.as_deref(), out)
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
    // The FMI 3.0 archive beside it.
    let (xml3, doc3) = assert_fmi3_archive_beside(
        dir.path(),
        "exo_arm_controller",
        14,
        &["panda.toml", "exo_arm_controller.toml"],
    );
    assert!(xml3.contains(&format!(r#"start="{g:?}""#)), "g = {g}");
    assert!(doc3.contains("<code>panda</code>, 7 joints"), "{doc3}");
}

#[test]
fn a_darwin64_binary_goes_into_the_fmi2_archive_only() {
    let dir = tempfile::tempdir().unwrap();
    let fake = dir.path().join("fake.dylib");
    std::fs::write(&fake, b"stand-in binary").unwrap();
    let arm = repo().join("models/arms/planar-2link.toml");
    let binary = format!("darwin64={}", fake.display());
    let arm = arm.display().to_string();
    let args = [
        "fmu", "arm", "--arm", &arm, "--binary", &binary, "--out", "m.fmu",
    ];
    let o = exofmu_in(dir.path(), &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.path().join("m.fmu").is_file());
    assert!(!dir.path().join("m-fmi3.fmu").exists());
}

#[test]
fn without_a_scenario_the_defaults_start_the_observer_at_zero() {
    let dir = tempfile::tempdir().unwrap();
    let (manifest, doc) = pack_without_scenario(dir.path(), "arm", "exo_arm_controller.toml");
    assert!(manifest.contains("\"w0[1]\" = 0.0\n"), "{manifest}");
    assert!(doc.contains("the defaults"));
}

#[test]
fn a_scenario_for_another_joint_count_is_refused_with_the_rule() {
    assert_other_joint_count_refused("arm");
}
