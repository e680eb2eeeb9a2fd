//! The arm controller FMU (`exofmu fmu arm`, built by `bash fmu/exo_arm_controller/build.sh`) in
//! our master against `exofmu run --plant rigid`'s native loop, for the planar 2-link (N = 2) and
//! the Panda (N = 7): the same scheme, so q, q̇, τ, v_o, s, s_o equal bit for bit. And the bad
//! inputs at instantiation: a URDF joint with a missing parent link, an arm of another N than the
//! modelDescription, a missing resources file: each is refused with the named error, no instance.

#![allow(clippy::unwrap_used)]

use cosim_master::FmuController;
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{run_sampled_loop, AnalyticPlant, Scenario};

fn root() -> String {
    format!("{}/../..", env!("CARGO_MANIFEST_DIR"))
}

fn arm_fmu(arm: &str) -> fmi_import::Fmu {
    let path = format!("{}/target/fmu/exo_arm_controller-{arm}.fmu", root());
    assert!(
        std::path::Path::new(&path).is_file(),
        "{path} is missing: build it with `bash fmu/exo_arm_controller/build.sh` (the test command does)"
    );
    fmi_import::Fmu::from_file(&path).unwrap()
}

/// The example scenario of `arm`, shortened to `duration_s` (the FMU's start values come from the
/// full file; the duration is not one of them).
fn scenario<const N: usize>(arm: &str, duration_s: f64) -> Scenario<N> {
    let path = format!("{}/models/scenarios/own-arm-{arm}.toml", root());
    let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(duration_s));
    Scenario::<N>::parse_table(table).unwrap()
}

/// The rigid-body plant `exofmu run --plant rigid` builds (crates/exo_cli/src/arm_run.rs).
fn rigid_setup<const N: usize>(
    sc: &Scenario<N>,
    arm: &ArmDescription,
) -> exo_sim::ClosedLoopSetup<AnalyticPlant<RigidBodyModel<N>, N>, RigidBodyModel<N>, N> {
    let model = RigidBodyModel::<N>::new(arm).unwrap();
    let plant = AnalyticPlant::new(
        model,
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    );
    sc.build_with_models(model, plant).unwrap()
}

fn compare<const N: usize>(arm: &str, duration_s: f64) {
    let sc = scenario::<N>(arm, duration_s);
    let desc = ArmDescription::load(format!("{}/models/arms/{arm}.toml", root()).as_ref()).unwrap();
    let native = rigid_setup(&sc, &desc).run().unwrap();
    let fmu = arm_fmu(arm);
    let mut controller = FmuController::<N>::for_arm_scenario(&fmu, &sc).unwrap();
    let mut setup = rigid_setup(&sc, &desc);
    let nominal = *setup.controller.nominal();
    let cosim = run_sampled_loop(
        &mut controller,
        &nominal,
        &mut setup.plant,
        &setup.reference,
        &setup.settings,
    )
    .unwrap();
    assert_eq!(native.samples.len(), cosim.samples.len());
    assert!(native.samples.len() > 1000, "{}", native.samples.len());
    write_replay(arm, &native, &setup.reference);
    for (a, b) in native.samples.iter().zip(&cosim.samples) {
        assert_eq!(
            (a.q, a.qd, a.tau, a.v_o, a.s, a.s_o),
            (b.q, b.qd, b.tau, b.v_o, b.s, b.s_o),
            "{arm}: t = {}",
            a.t_s
        );
    }
}

/// `target/arm-fmu-replay/ARM.csv`: each period's inputs and native τ, every value as Rust's
/// shortest round-trip decimal, for `tests/python/test_arm_fmu.py` (fmpy) to replay; ẍ_d, which
/// the recording does not keep, from the loop's own reference at the sample's time (checked
/// against the recorded x_d, ẋ_d).
fn write_replay<const N: usize>(
    arm: &str,
    native: &exo_sim::Recording<N>,
    reference: &exo_control::SinusoidReference<N>,
) {
    let mut header = vec!["t_s".to_owned()];
    for base in ["q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau"] {
        header.extend((1..=N).map(|i| format!("{base}[{i}]")));
    }
    let mut text = header.join(",") + "\n";
    for a in &native.samples {
        let r = reference.sample(a.t_s);
        assert_eq!((r.q, r.qd), (a.q_ref, a.qd_ref), "{arm}: t = {}", a.t_s);
        let mut row = vec![format!("{:?}", a.t_s)];
        for v in [a.q, a.qd, r.q, r.qd, r.qdd, a.tau] {
            row.extend(v.iter().map(|x| format!("{x:?}")));
        }
        text += &(row.join(",") + "\n");
    }
    let dir = format!("{}/target/arm-fmu-replay", root());
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(format!("{dir}/{arm}.csv"), text).unwrap();
}

#[test]
fn the_planar_2link_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<2>("planar-2link", 1.0);
}

#[test]
fn the_panda_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<7>("panda", 1.0);
}

/// Instantiates `arm`'s FMU after `tamper` has changed its unpacked `resources/`; the error.
fn refused(arm: &str, tamper: impl FnOnce(&std::path::Path)) -> String {
    let fmu = arm_fmu(arm);
    tamper(&fmu.unpacked_folder().join("resources"));
    match fmu.instantiate("tampered") {
        Ok(_) => panic!("{arm}: the tampered FMU was instantiated"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_urdf_joint_without_its_parent_link_is_refused_naming_the_joint() {
    let err = refused("planar-2link", |res| {
        let urdf = res.join("planar-2link.urdf");
        let text = std::fs::read_to_string(&urdf).unwrap();
        let bad = text.replacen(
            r#"<parent link="link1"/>"#,
            r#"<parent link="no_such_link"/>"#,
            1,
        );
        assert_ne!(bad, text, "the URDF has the parent this test removes");
        std::fs::write(&urdf, bad).unwrap();
    });
    assert!(err.contains("no_such_link"), "{err}");
    assert!(err.contains("resources/planar-2link.toml"), "{err}");
}

#[test]
fn an_arm_of_another_joint_count_than_the_model_description_is_refused() {
    let err = refused("planar-2link", |res| {
        let arms = format!("{}/models/arms", root());
        for f in ["panda.toml", "panda.urdf"] {
            std::fs::copy(format!("{arms}/{f}"), res.join(f)).unwrap();
        }
        let manifest = res.join("exo_arm_controller.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        std::fs::write(&manifest, text.replace("planar-2link.toml", "panda.toml")).unwrap();
    });
    assert!(
        err.contains("has 7 movable joints, the modelDescription declares 2"),
        "{err}"
    );
}

#[test]
fn a_missing_resources_file_is_refused_naming_it() {
    let err = refused("panda", |res| {
        std::fs::remove_file(res.join("panda.toml")).unwrap();
    });
    assert!(err.contains("cannot read resources/panda.toml"), "{err}");
    let err = refused("panda", |res| {
        std::fs::remove_file(res.join("exo_arm_controller.toml")).unwrap();
    });
    assert!(
        err.contains("cannot read resources/exo_arm_controller.toml"),
        "{err}"
    );
}

#[test]
fn a_changed_start_value_in_resources_is_a_guid_mismatch() {
    let err = refused("planar-2link", |res| {
        let manifest = res.join("exo_arm_controller.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        std::fs::write(&manifest, text.replace("\"g\" = 41.0", "\"g\" = 42.0")).unwrap();
    });
    assert!(err.contains("wrong GUID"), "{err}");
}
