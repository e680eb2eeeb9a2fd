//! `exofmu fmu arm-plant`: the archives (FMI 2.0 and 3.0) are deterministic and sized to the arm; the start values
//! come from the scenario's plant or the table's defaults; what the plant FMU cannot take (a
//! scenario for another joint count, per-joint phases, a URDF outside the arm's folder) is refused
//! naming the key or file (exit status 2), and no archive is written. The FMU's behaviour is
//! `cosim_master`'s `arm_plant_fmu` test.

#![allow(clippy::unwrap_used)]

mod common;

use common::{
    arm_file as example, assert_fmi3_archive_beside, assert_other_joint_count_refused, exofmu_in,
    own_arm_scenario as own_arm, pack_arm, pack_without_scenario, repo, stderr, zip_entry as entry,
};

use std::path::Path;

fn pack(dir: &Path, arm: &Path, scenario: Option<&Path>, out: &str) -> (Option<i32>, String) {
    pack_arm(dir, "arm-plant", arm, scenario, out)
}

#[test]
fn the_archive_is_deterministic_and_sized_to_the_arm() {
    let dir = tempfile::tempdir().unwrap();
    for out in ["a.fmu", "b.fmu"] {
        let (code, err) = pack(dir.path(), &example("panda"), Some(&own_arm("panda")), out);
        assert_eq!(code, Some(0), "{err}");
    }
    let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let xml = entry(&a, "modelDescription.xml");
    assert!(xml.contains(r#"modelName="exo_arm_plant""#), "{xml}");
    for base in ["tau", "q", "qd", "qdd", "q0", "k_s", "intent_offset"] {
        assert!(xml.contains(&format!(r#"name="{base}[7]""#)), "{base}[7]");
        assert!(!xml.contains(&format!(r#"name="{base}[8]""#)), "{base}[8]");
    }
    assert!(!xml.contains("constant_set") && xml.contains(r#"name="rk4_substeps""#));
    // The scenario's q(0) and per-joint reference offsets (the human intent) are the start values.
    let scenario: toml::Table = std::fs::read_to_string(own_arm("panda"))
        .unwrap()
        .parse()
        .unwrap();
    let q0 = scenario["initial_state"]["q_rad"][3].as_float().unwrap();
    let o4 = scenario["reference"]["offset_rad"][3].as_float().unwrap();
    assert!(o4 != 0.0 && q0 != 0.0);
    for (name, value) in [("q0[4]", q0), ("intent_offset[4]", o4)] {
        let at = xml.find(&format!(r#"name="{name}""#)).unwrap();
        let tail = &xml[at..];
        let element = &tail[..tail.find("</ScalarVariable>").unwrap()];
        assert!(
            element.contains(&format!(r#"start="{value:?}""#)),
            "{element}"
        );
    }
    let manifest = entry(&a, "resources/exo_arm_plant.toml");
    assert!(manifest.contains("joints = 7\n"), "{manifest}");
    assert!(
        manifest.contains("arm_file = \"panda.toml\"\n"),
        "{manifest}"
    );
    let doc = entry(&a, "documentation/index.html");
    assert!(
        doc.contains("<code>panda</code>, 7 movable joints"),
        "{doc}"
    );
    assert_eq!(doc.matches("joint <code>").count(), 7, "{doc}");
    assert!(doc.contains("own-arm-panda.toml"), "{doc}");
    for file in ["panda.toml", "panda.urdf"] {
        assert_eq!(
            entry(&a, &format!("resources/{file}")),
            std::fs::read_to_string(repo().join("models/arms").join(file)).unwrap()
        );
    }
    assert_eq!(
        entry(&a, "binaries/linux64/exo_arm_plant.so"),
        "stand-in binary"
    );
    // The FMI 3.0 archive beside it.
    let (_, doc3) = assert_fmi3_archive_beside(
        dir.path(),
        "exo_arm_plant",
        13,
        &["exo_arm_plant.toml", "panda.toml", "panda.urdf"],
    );
    assert!(doc3.contains("fmi3InstantiateCoSimulation"), "{doc3}");
}

#[test]
fn without_a_scenario_the_table_defaults_are_the_start_values() {
    let dir = tempfile::tempdir().unwrap();
    let (manifest, doc) = pack_without_scenario(dir.path(), "arm-plant", "exo_arm_plant.toml");
    // Scenario 4.1's interaction stiffness, per joint.
    assert!(manifest.contains("\"k_s[2]\" = 50.0\n"), "{manifest}");
    assert!(doc.contains("the variable table's defaults"));
}

#[test]
fn a_scenario_for_another_joint_count_is_refused_with_the_rule() {
    assert_other_joint_count_refused("arm-plant");
}

/// A copy of the 2-link scenario with `[reference]` (or another table) edited by `edit`.
fn edited_scenario(dir: &Path, edit: impl FnOnce(&mut toml::Table)) -> std::path::PathBuf {
    let mut table: toml::Table = std::fs::read_to_string(own_arm("planar-2link"))
        .unwrap()
        .parse()
        .unwrap();
    let model = table["model"].as_table_mut().unwrap();
    for key in ["nominal_arm_file", "plant_arm_file"] {
        model.insert(
            key.into(),
            example("planar-2link").display().to_string().into(),
        );
    }
    edit(&mut table);
    let path = dir.join("edited.toml");
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    path
}

#[test]
fn what_the_plant_fmu_cannot_express_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let phases = edited_scenario(dir.path(), |t| {
        let r = t["reference"].as_table_mut().unwrap();
        r.remove("phase_step_rad");
        r.insert(
            "phase_rad".into(),
            toml::Value::Array(vec![0.1.into(), 0.2.into()]),
        );
    });
    let (code, err) = pack(dir.path(), &example("planar-2link"), Some(&phases), "p.fmu");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`reference.phase_rad` is given"), "{err}");
    let disturbance = edited_scenario(dir.path(), |t| {
        let d = t["disturbance"].as_table_mut().unwrap();
        d.insert(
            "phase_rad".into(),
            toml::Value::Array(vec![0.0.into(), 0.5.into()]),
        );
    });
    let (code, err) = pack(
        dir.path(),
        &example("planar-2link"),
        Some(&disturbance),
        "p.fmu",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`disturbance.phase_rad` is given"), "{err}");
    assert!(!dir.path().join("p.fmu").exists());
}

#[test]
fn per_joint_loads_are_start_values_per_joint() {
    let dir = tempfile::tempdir().unwrap();
    let gains = edited_scenario(dir.path(), |t| {
        let h = t["interaction"].as_table_mut().unwrap();
        h.insert(
            "stiffness_nm_per_rad".into(),
            toml::Value::Array(vec![3.0.into(), 4.5.into()]),
        );
    });
    let (code, err) = pack(dir.path(), &example("planar-2link"), Some(&gains), "g.fmu");
    assert_eq!(code, Some(0), "{err}");
    let manifest = entry(&dir.path().join("g.fmu"), "resources/exo_arm_plant.toml");
    assert!(manifest.contains("\"k_s[1]\" = 3.0\n"), "{manifest}");
    assert!(manifest.contains("\"k_s[2]\" = 4.5\n"), "{manifest}");
}

#[test]
fn a_urdf_outside_the_arm_files_folder_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let arms = repo().join("models/arms");
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    std::fs::copy(
        arms.join("planar-2link.urdf"),
        dir.path().join("sub/arm.urdf"),
    )
    .unwrap();
    let text = std::fs::read_to_string(arms.join("planar-2link.toml")).unwrap();
    let arm = dir.path().join("arm.toml");
    std::fs::write(
        &arm,
        text.replace("\"planar-2link.urdf\"", "\"sub/arm.urdf\""),
    )
    .unwrap();
    assert_ne!(
        std::fs::read_to_string(&arm).unwrap(),
        text,
        "the arm file names its URDF"
    );
    let (code, err) = pack(dir.path(), &arm, None, "u.fmu");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("names the URDF `sub/arm.urdf`"), "{err}");
}

#[test]
fn a_bad_binary_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let arm = example("planar-2link").display().to_string();
    for (binary, expected) in [
        (
            "linux64=/no/such/libexo_arm_plant.so",
            "/no/such/libexo_arm_plant.so",
        ),
        (
            "mars64=x.so",
            "unknown FMI 2.0 or 3.0 platform or target `mars64`",
        ),
        ("linux64", "--binary `linux64` is not PLATFORM=LIBRARY"),
    ] {
        let args = [
            "fmu",
            "arm-plant",
            "--arm",
            &arm,
            "--binary",
            binary,
            "--out",
            "m.fmu",
        ];
        let o = exofmu_in(dir.path(), &args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{binary}: {err}");
        assert!(err.contains(expected), "{binary}: {err}");
    }
    assert!(!dir.path().join("m.fmu").exists());
}
