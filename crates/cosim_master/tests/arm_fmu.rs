//! The arm controller FMU (`exofmu fmu arm`, built by `bash fmu/exo_arm_controller/build.sh`) in
//! our master against `exofmu run --plant rigid`'s native loop, for the planar 2-link (N = 2) and
//! the Panda (N = 7): the same scheme, so q, q̇, τ, v_o, s, s_o equal bit for bit; in FMI 2.0
//! (`FmuController::for_arm_scenario`) and in FMI 3.0 (`FmuController::for_fmi3_arm_archive`: the
//! `-fmi3.fmu` archive, its joint vectors as arrays of N, with the start values the archive was
//! packed with). And the bad
//! inputs at instantiation, in both versions: a URDF joint with a missing parent link, an arm of
//! another N than the modelDescription, a missing resources file, a changed start value: each is
//! refused with the named error, no instance.

#![allow(clippy::unwrap_used)]

mod arm;
mod common;

use arm::{archive, controller, root, scenario, Version};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Scenario};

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

fn compare<const N: usize>(arm: &str, duration_s: f64, version: Version) {
    let sc = scenario::<N>(arm, duration_s);
    let desc =
        ArmDescription::load(format!("{}/models/arms/{arm}.toml", root().display()).as_ref())
            .unwrap();
    let native = rigid_setup(&sc, &desc).run().unwrap();
    let mut controller = controller::<N>(arm, &sc, version);
    let mut setup = rigid_setup(&sc, &desc);
    let cosim = common::run_with(&mut controller, &mut setup);
    assert!(native.samples.len() > 1000, "{}", native.samples.len());
    if version == Version::Fmi2 {
        write_replay(arm, &native, &setup.reference);
    }
    common::assert_same_run(&format!("{arm} {version:?}"), &native, &cosim);
    // The run tracks: a loop whose controller never acted would equal a native run only by
    // both doing nothing.
    let last = native.samples.last().unwrap();
    assert!(last.tau.iter().any(|t| *t != 0.0), "{arm}: τ = 0");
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
    let dir = format!("{}/target/arm-fmu-replay", root().display());
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(format!("{dir}/{arm}.csv"), text).unwrap();
}

#[test]
fn the_planar_2link_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<2>("planar-2link", 1.0, Version::Fmi2);
}

#[test]
fn the_panda_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<7>("panda", 1.0, Version::Fmi2);
}

#[test]
fn the_planar_2link_fmi3_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<2>("planar-2link", 1.0, Version::Fmi3);
}

#[test]
fn the_panda_fmi3_fmu_in_the_loop_equals_the_native_rigid_run_bit_for_bit() {
    compare::<7>("panda", 1.0, Version::Fmi3);
}

#[test]
fn the_fmi3_description_sizes_every_joint_vector_to_n() {
    use fmi_import::fmi3::Dimension;
    for (arm, n) in [("planar-2link", 2), ("panda", 7)] {
        let fmu =
            fmi_import::fmi3::Fmu3::from_file(archive("exo_arm_controller", arm, Version::Fmi3))
                .unwrap();
        let md = fmu.description();
        for name in [
            "q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "v_o", "s", "s_o", "e1", "e2", "w0",
            "z0", "tau_max",
        ] {
            let v = md
                .variable(name)
                .unwrap_or_else(|| panic!("{arm}: no `{name}`"));
            assert_eq!(v.dimensions, [Dimension::Fixed(n)], "{arm}: `{name}`");
        }
        // The parameter arrays carry one start value per joint (the scenario's).
        assert_eq!(md.variable("w0").unwrap().start.len(), n as usize, "{arm}");
        assert!(md.variable("q[1]").is_none() && md.variable("constant_set").is_none());
    }
}

#[test]
fn an_fmi3_archive_of_another_joint_count_is_refused_naming_the_array() {
    let fmu =
        fmi_import::fmi3::Fmu3::from_file(archive("exo_arm_controller", "panda", Version::Fmi3))
            .unwrap();
    let error = cosim_master::FmuController::<2>::for_fmi3_arm_archive(&fmu, 1.0)
        .err()
        .expect("a 7-joint archive driven as 2 joints")
        .to_string();
    assert!(
        error.contains("variable `q`")
            && error.contains("has 7 elements; a controller of 2 joints"),
        "{error}"
    );
}

/// The arm controller FMU's refusals in both versions ([`arm::refused`]).
fn refused(arm: &str, tamper: impl Fn(&std::path::Path)) -> [String; 2] {
    arm::refused("exo_arm_controller", arm, tamper)
}

#[test]
fn a_urdf_joint_without_its_parent_link_is_refused_naming_the_joint() {
    let errors = refused("planar-2link", |res| {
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
    for err in errors {
        assert!(err.contains("no_such_link"), "{err}");
        assert!(err.contains("resources/planar-2link.toml"), "{err}");
    }
}

#[test]
fn an_arm_of_another_joint_count_than_the_model_description_is_refused() {
    let errors = refused("planar-2link", |res| {
        let arms = format!("{}/models/arms", root().display());
        for f in ["panda.toml", "panda.urdf"] {
            std::fs::copy(format!("{arms}/{f}"), res.join(f)).unwrap();
        }
        let manifest = res.join("exo_arm_controller.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        std::fs::write(&manifest, text.replace("planar-2link.toml", "panda.toml")).unwrap();
    });
    for err in errors {
        assert!(
            err.contains("has 7 movable joints, but the modelDescription declares 2"),
            "{err}"
        );
    }
}

#[test]
fn a_missing_resources_file_is_refused_naming_it() {
    for file in ["panda.toml", "exo_arm_controller.toml"] {
        let errors = refused("panda", |res| {
            std::fs::remove_file(res.join(file)).unwrap();
        });
        for err in errors {
            assert!(
                err.contains(&format!("cannot read resources/{file}")),
                "{err}"
            );
        }
    }
}

#[test]
fn a_changed_start_value_in_resources_is_a_guid_mismatch() {
    let [fmi2, fmi3] = refused("planar-2link", |res| {
        let manifest = res.join("exo_arm_controller.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        let changed = text.replace("g = 41.0", "g = 42.0");
        assert_ne!(
            changed, text,
            "the manifest has the start value this test changes"
        );
        std::fs::write(&manifest, changed).unwrap();
    });
    assert!(fmi2.contains("wrong GUID"), "{fmi2}");
    assert!(fmi3.contains("wrong instantiationToken"), "{fmi3}");
}
