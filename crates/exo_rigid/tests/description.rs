//! Loading the arm files, and every validation rule refusing bad input with the link/joint named.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use exo_rigid::{ArmDescription, ArmFile, JointKind, RigidError};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn urdf_text() -> String {
    std::fs::read_to_string(repo("models/arms/puma560-5dof.urdf")).unwrap()
}

fn plain_options() -> ArmFile {
    ArmFile::from_toml_str(
        "urdf = \"x.urdf\"\ngravity_m_s2 = [0.0, 0.0, -9.81]\n",
        "test",
    )
    .unwrap()
}

fn build(urdf: &str, options: &ArmFile) -> Result<ArmDescription, RigidError> {
    ArmDescription::from_urdf_str(urdf, "test.urdf", options)
}

/// The URDF with one substring replaced (the edit must apply).
fn edited(from: &str, to: &str) -> String {
    let text = urdf_text();
    assert!(text.contains(from), "test edit `{from}` not found");
    text.replacen(from, to, 1)
}

#[test]
fn paper_arm_file_loads_the_five_joint_chain() {
    let arm = ArmDescription::load(&repo("models/arms/puma560-5dof-paper.toml")).unwrap();
    let names: Vec<&str> = arm.joint_names().collect();
    assert_eq!(names, ["joint1", "joint2", "joint3", "joint4", "joint5"]);
    for (i, body) in arm.bodies.iter().enumerate() {
        assert_eq!(body.parent, i.checked_sub(1), "a serial chain");
        assert_eq!(body.kind, JointKind::Revolute);
    }
    let armature: Vec<f64> = arm.bodies.iter().map(|b| b.armature).collect();
    assert_eq!(armature, [1.14, 4.71, 0.827, 0.2, 0.179]);
    assert_eq!(
        arm.bodies[0].axis.into_inner(),
        -nalgebra::Vector3::z(),
        "joint 1 reversed"
    );
    assert_eq!(arm.bodies[1].axis.into_inner(), nalgebra::Vector3::z());
    assert_eq!(arm.gravity_m_s2, nalgebra::Vector3::new(0.0, 0.0, -9.81));

    let armstrong = ArmDescription::load(&repo("models/arms/puma560-5dof-armstrong.toml")).unwrap();
    assert_eq!(
        armstrong.bodies[0].axis.into_inner(),
        nalgebra::Vector3::z()
    );
}

#[test]
fn welded_link6_is_merged_into_link5() {
    let arm = ArmDescription::load(&repo("models/arms/puma560-5dof-armstrong.toml")).unwrap();
    let link5 = &arm.bodies[4].inertia;
    assert!((link5.mass_kg - (0.34 + 0.09)).abs() < 1e-15);
    // Link 6's COM (0, 0, 0.032) in frame 6 = Rx(π/2) of frame 5 is (0, -0.032, 0) in frame 5.
    let com = link5.com_m * link5.mass_kg;
    assert!((com - nalgebra::Vector3::new(0.0, -0.032 * 0.09, 0.0)).amax() < 1e-15);
    // Parallel axes: link 6 adds 0.15e-3 (x), 0.04e-3 (y, its z axis), 0.15e-3 (z) plus m d² terms.
    let d_sq_5 = (0.032 * 0.09 / 0.43_f64).powi(2);
    let d_sq_6 = (0.032 - 0.032 * 0.09 / 0.43_f64).powi(2);
    let ixx = 0.3e-3 + 0.15e-3 + 0.34 * d_sq_5 + 0.09 * d_sq_6;
    let i = link5.inertia_about_com_kg_m2;
    assert!((i[(0, 0)] - ixx).abs() < 1e-15, "{} vs {ixx}", i[(0, 0)]);
    assert!((i[(1, 1)] - (0.3e-3 + 0.04e-3)).abs() < 1e-15);
}

fn assert_link_error(result: Result<ArmDescription, RigidError>, link: &str, rule: &str) {
    match result {
        Err(RigidError::InvalidLink { link: l, rule: r }) => {
            assert_eq!(l, link);
            assert!(r.contains(rule), "rule `{r}` lacks `{rule}`");
        }
        other => panic!("expected an error on link {link}, got {other:?}"),
    }
}

fn assert_joint_error(result: Result<ArmDescription, RigidError>, joint: &str, rule: &str) {
    match result {
        Err(RigidError::InvalidJoint { joint: j, rule: r }) => {
            assert_eq!(j, joint);
            assert!(r.contains(rule), "rule `{r}` lacks `{rule}`");
        }
        other => panic!("expected an error on joint {joint}, got {other:?}"),
    }
}

#[test]
fn bad_masses_and_inertias_name_the_link_and_rule() {
    let o = plain_options();
    assert_link_error(
        build(
            &edited("<mass value=\"4.8\"/>", "<mass value=\"-4.8\"/>"),
            &o,
        ),
        "link3",
        "mass must be positive",
    );
    assert_link_error(
        build(
            &edited("<mass value=\"17.4\"/>", "<mass value=\"NaN\"/>"),
            &o,
        ),
        "link2",
        "mass must be positive and finite",
    );
    // The standard-DH "consensus" link-3 inertia {0.066, 0.086, 0.0125}: no rigid body has it.
    assert_link_error(
        build(
            &edited(
                "ixx=\"0.06988\" ixy=\"0\" ixz=\"0\" iyy=\"0.01638\" iyz=\"0\" izz=\"0.08526\"",
                "ixx=\"0.066\" ixy=\"0\" ixz=\"0\" iyy=\"0.0125\" iyz=\"0\" izz=\"0.086\"",
            ),
            &o,
        ),
        "link3",
        "triangle inequality",
    );
    assert_link_error(
        build(
            &edited(
                "ixx=\"1.8e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1.8e-3\"",
                "ixx=\"1.8e-3\" ixy=\"5e-3\" ixz=\"0\" iyy=\"1.8e-3\"",
            ),
            &o,
        ),
        "link4",
        "positive definite",
    );
    // A massless link on a movable joint is no rigid body either.
    assert_link_error(
        build(&edited("<mass value=\"0.34\"/>", "<mass value=\"0\"/>"), &o),
        "link5",
        "mass must be positive",
    );
    // Link 6 (welded) is checked on its own before it is merged.
    assert_link_error(
        build(
            &edited("<mass value=\"0.09\"/>", "<mass value=\"-0.09\"/>"),
            &o,
        ),
        "link6",
        "mass must be positive",
    );
}

#[test]
fn bad_joints_name_the_joint_and_rule() {
    let o = plain_options();
    assert_joint_error(
        build(
            &edited(
                "<joint name=\"joint3\" type=\"revolute\">",
                "<joint name=\"joint3\" type=\"floating\">",
            ),
            &o,
        ),
        "joint3",
        "not supported",
    );
    assert_joint_error(
        build(
            &edited(
                "<origin xyz=\"0.4318 0 -0.0934\"",
                "<origin xyz=\"0.4318 inf -0.0934\"",
            ),
            &o,
        ),
        "joint3",
        "origin must be finite",
    );
    let text = urdf_text();
    let zero_axis = text.replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", 2);
    assert_joint_error(
        build(&zero_axis, &o),
        "joint1",
        "axis must be a finite, non-zero vector",
    );
    assert_joint_error(
        build(
            &edited(
                "<child link=\"link4\"/>",
                "<child link=\"link4\"/>\n    <dynamics damping=\"0.5\" friction=\"0\"/>",
            ),
            &o,
        ),
        "joint4",
        "damping and friction are not modelled",
    );
}

#[test]
fn arm_file_rules() {
    let urdf = urdf_text();
    let with = |toml_tail: &str| {
        let text = format!("urdf = \"x.urdf\"\ngravity_m_s2 = [0.0, 0.0, -9.81]\n{toml_tail}");
        ArmFile::from_toml_str(&text, "arm.toml")
    };
    assert_joint_error(
        build(
            &urdf,
            &with("[joints.joint7]\narmature_kg_m2 = 1.0\n").unwrap(),
        ),
        "joint7",
        "not in the URDF",
    );
    assert_joint_error(
        build(
            &urdf,
            &with("[joints.joint2]\narmature_kg_m2 = -1.0\n").unwrap(),
        ),
        "joint2",
        "armature_kg_m2 must be finite and >= 0",
    );
    assert_joint_error(
        build(
            &urdf,
            &with("[joints.joint6_welded]\nreversed = true\n").unwrap(),
        ),
        "joint6_welded",
        "is fixed",
    );
    // Misspelt keys are refused by name.
    let err = with("[joints.joint2]\narmature = 1.0\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("armature"), "{err}");
    let err = ArmFile::from_toml_str("urdf = \"x.urdf\"\n", "arm.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("gravity_m_s2"), "{err}");
    let nan_gravity = with("").map(|mut o| {
        o.gravity_m_s2[2] = f64::NAN;
        o
    });
    assert!(matches!(
        build(&urdf, &nan_gravity.unwrap()),
        Err(RigidError::Gravity(_))
    ));
}

#[test]
fn the_links_must_form_one_tree() {
    let o = plain_options();
    let structure = |r: Result<ArmDescription, RigidError>, needle: &str| match r {
        Err(RigidError::Structure(m)) => assert!(m.contains(needle), "`{m}` lacks `{needle}`"),
        Err(RigidError::InvalidJoint { rule, .. }) => {
            assert!(rule.contains(needle), "`{rule}` lacks `{needle}`")
        }
        other => panic!("expected a structure error, got {other:?}"),
    };
    structure(
        build(
            &edited("<parent link=\"link2\"/>", "<parent link=\"link9\"/>"),
            &o,
        ),
        "parent link `link9` is not defined",
    );
    // Two roots: link3 loses its parent joint.
    let two_roots = edited("<child link=\"link3\"/>", "<child link=\"link2\"/>");
    structure(build(&two_roots, &o), "is the child of both");
    let extra_root = edited(
        "<link name=\"base_link\">",
        "<link name=\"loose\"/>\n  <link name=\"base_link\">",
    );
    structure(build(&extra_root, &o), "exactly one root link");
    // Two links joined both ways: each has one parent, base_link stays the only root.
    let cycle = edited(
        "<link name=\"base_link\">",
        "<link name=\"a\"/>\n  <link name=\"b\"/>\n  \
         <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n  \
         <link name=\"base_link\">",
    );
    structure(build(&cycle, &o), "cycle");
    let duplicate = edited("<link name=\"link6\">", "<link name=\"link5\">");
    structure(build(&duplicate, &o), "defined twice");
    match build("<robot name=\"x\"><link name=", &o) {
        Err(RigidError::Urdf { path, .. }) => assert_eq!(path, "test.urdf"),
        other => panic!("expected a URDF parse error, got {other:?}"),
    }
}

#[test]
fn missing_files_are_named() {
    let err = ArmDescription::load(Path::new("/nonexistent/arm.toml")).unwrap_err();
    assert!(
        matches!(&err, RigidError::Io { path, .. } if path == "/nonexistent/arm.toml"),
        "{err}"
    );
}

#[test]
fn links_place_every_urdf_link_with_its_visuals() {
    use exo_rigid::{RigidBodyModel, VisualShape};
    use nalgebra::{SVector, Vector3};
    let arm = build(&urdf_text(), &plain_options()).unwrap();
    let names: Vec<&str> = arm.links.iter().map(|l| l.link.as_str()).collect();
    assert_eq!(
        names,
        [
            "base_link",
            "link1",
            "link2",
            "link3",
            "link4",
            "link5",
            "link6"
        ]
    );
    // The base is fixed; link6 is welded into body 4 (link5) by the fixed joint, rotated +pi/2 about x.
    assert_eq!(arm.links[0].body, None);
    assert_eq!(arm.links[6].body, Some(4));
    let welded = arm.links[6].pose_in_body;
    assert!((welded.rotation * Vector3::z() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    // The upper arm's visual cylinder spans a2 = 0.4318 m along link2's x.
    let upper_arm = &arm.links[2].visuals[1];
    assert_eq!(
        upper_arm.shape,
        VisualShape::Cylinder {
            radius_m: 0.065,
            length_m: 0.4318
        }
    );
    assert!((upper_arm.origin.translation.vector - Vector3::new(0.2159, 0.0, 0.0)).norm() < 1e-15);
    assert!(upper_arm.rgba.is_some());
    assert!(arm.links.iter().all(|l| !l.visuals.is_empty()));
    // At q = 0 the wrist (link6's origin) is at (a2 + a3, d2 + d3, -d4) for this chain: the
    // forearm hangs along -z... composed from the joint origins, independent of link_poses.
    let model = RigidBodyModel::<5>::new(&arm).unwrap();
    let poses = arm
        .link_poses(&model.body_poses(&SVector::zeros()))
        .unwrap();
    let wrist = poses[6].translation.vector;
    let expected = Vector3::new(0.4318 - 0.0203, 0.2435 - 0.0934, 0.4331);
    assert!(
        (wrist - expected).norm() < 1e-12,
        "wrist at q = 0: {wrist:?}, expected {expected:?}"
    );
    assert!(arm.link_poses(&[]).is_none());
}

#[test]
fn visuals_with_bad_sizes_are_refused_and_named() {
    let text = edited(
        r#"<cylinder radius="0.065" length="0.4318"/>"#,
        r#"<cylinder radius="0.065" length="-1"/>"#,
    );
    let err = build(&text, &plain_options()).unwrap_err();
    assert!(
        matches!(&err, RigidError::InvalidLink { link, rule } if link == "link2" && rule.contains("visual sizes")),
        "{err}"
    );
}
