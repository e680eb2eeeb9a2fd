//! URDF (parsed by `urdf-rs`) + arm file → [`ArmDescription`], with every rule checked.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::{Geometry, JointType, Pose, Robot};

use crate::{
    ArmDescription, ArmFile, BodyDescription, JointKind, LinkInertia, LinkPlacement, LinkVisual,
    RigidError, VisualShape,
};

impl ArmDescription {
    /// Builds the description from URDF text and the arm file's options; `urdf_path` is only used in
    /// messages.
    pub fn from_urdf_str(
        urdf: &str,
        urdf_path: &str,
        options: &ArmFile,
    ) -> Result<Self, RigidError> {
        build(urdf, urdf_path, options)
    }
}

fn build(text: &str, path: &str, options: &ArmFile) -> Result<ArmDescription, RigidError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| RigidError::Urdf {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    let gravity = Vector3::from(options.gravity_m_s2);
    if !gravity.iter().all(|g| g.is_finite()) {
        return Err(RigidError::Gravity(options.gravity_m_s2));
    }
    let tree = Tree::new(&robot)?;
    check_arm_file_joints(&robot, options)?;

    let mut bodies: Vec<BodyDescription> = Vec::new();
    let mut links: Vec<LinkPlacement> = Vec::new();
    // (link, body it is welded into, pose of the link frame in that body's frame)
    let mut stack = vec![(tree.root, None::<usize>, Isometry3::identity())];
    while let Some((link, body, link_pose)) = stack.pop() {
        if let Some(own) = link_inertia(&robot.links[link])? {
            if let Some(b) = body {
                let merged = bodies[b].inertia.welded(&own, &link_pose);
                bodies[b].inertia = merged;
            }
        }
        links.push(LinkPlacement {
            link: robot.links[link].name.clone(),
            body,
            pose_in_body: link_pose,
            visuals: link_visuals(&robot.links[link])?,
        });
        // Reverse so that the stack pops children in document order.
        for &j in tree.children[link].iter().rev() {
            let joint = &robot.joints[j];
            let origin =
                isometry(&joint.origin, "origin").map_err(|r| joint_error(&joint.name, r))?;
            let pose = link_pose * origin;
            let child = tree.link_index[joint.child.link.as_str()];
            let kind = match joint.joint_type {
                JointType::Fixed => {
                    stack.push((child, body, pose));
                    continue;
                }
                JointType::Revolute | JointType::Continuous => JointKind::Revolute,
                JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(joint_error(
                        &joint.name,
                        format!("type {other:?} is not supported (revolute, continuous, prismatic, fixed are)"),
                    ))
                }
            };
            check_movable(joint)?;
            let joint_options = options.joints.get(&joint.name).cloned().unwrap_or_default();
            let axis = axis(joint, joint_options.reversed)?;
            bodies.push(BodyDescription {
                link: joint.child.link.clone(),
                joint: joint.name.clone(),
                parent: body,
                kind,
                joint_origin: pose,
                axis,
                inertia: LinkInertia {
                    mass_kg: 0.0,
                    com_m: Vector3::zeros(),
                    inertia_about_com_kg_m2: Matrix3::zeros(),
                },
                armature: joint_options.armature_kg_m2,
            });
            stack.push((child, Some(bodies.len() - 1), Isometry3::identity()));
        }
    }
    for body in &bodies {
        body.inertia
            .check_physical()
            .map_err(|rule| link_error(&body.link, format!("{rule} (with welded links merged)")))?;
    }
    Ok(ArmDescription {
        name: robot.name.clone(),
        bodies,
        links,
        gravity_m_s2: gravity,
    })
}

/// Link and joint indices, and the tree they must form.
struct Tree<'a> {
    link_index: BTreeMap<&'a str, usize>,
    /// Joint indices by parent link, in document order.
    children: Vec<Vec<usize>>,
    root: usize,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a Robot) -> Result<Self, RigidError> {
        let mut link_index = BTreeMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(RigidError::Structure(format!(
                    "link `{}` is defined twice",
                    link.name
                )));
            }
        }
        let find = |name: &str, joint: &str, role: &str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| joint_error(joint, format!("{role} link `{name}` is not defined")))
        };
        let mut children = vec![Vec::new(); robot.links.len()];
        let mut parent_joint: Vec<Option<&str>> = vec![None; robot.links.len()];
        let mut joint_names = BTreeSet::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(RigidError::Structure(format!(
                    "joint `{}` is defined twice",
                    joint.name
                )));
            }
            let parent = find(&joint.parent.link, &joint.name, "parent")?;
            let child = find(&joint.child.link, &joint.name, "child")?;
            if let Some(other) = parent_joint[child].replace(&joint.name) {
                return Err(RigidError::Structure(format!(
                    "link `{}` is the child of both `{other}` and `{}`",
                    joint.child.link, joint.name
                )));
            }
            children[parent].push(j);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let &[root] = roots.as_slice() else {
            let names: Vec<&str> = roots
                .iter()
                .map(|&l| robot.links[l].name.as_str())
                .collect();
            return Err(RigidError::Structure(format!(
                "there must be exactly one root link (a link that is no joint's child), found {names:?}"
            )));
        };
        // One root and at most one parent per link: any link not reached from the root is on a cycle.
        let mut reached = vec![false; robot.links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            reached[l] = true;
            stack.extend(
                children[l]
                    .iter()
                    .map(|&j| link_index[robot.joints[j].child.link.as_str()]),
            );
        }
        if let Some(l) = reached.iter().position(|r| !r) {
            return Err(RigidError::Structure(format!(
                "link `{}` is on a cycle of joints, not connected to the root `{}`",
                robot.links[l].name, robot.links[root].name
            )));
        }
        Ok(Self {
            link_index,
            children,
            root,
        })
    }
}

/// Every joint the arm file names must exist, and options only make sense on movable joints.
fn check_arm_file_joints(robot: &Robot, options: &ArmFile) -> Result<(), RigidError> {
    for (name, joint_options) in &options.joints {
        let Some(joint) = robot.joints.iter().find(|j| &j.name == name) else {
            return Err(joint_error(
                name,
                "is named in the arm file but not in the URDF".to_owned(),
            ));
        };
        let a = joint_options.armature_kg_m2;
        if !(a.is_finite() && a >= 0.0) {
            return Err(joint_error(
                name,
                format!("armature_kg_m2 must be finite and >= 0, found {a}"),
            ));
        }
        if joint.joint_type == JointType::Fixed && (a != 0.0 || joint_options.reversed) {
            return Err(joint_error(
                name,
                "is fixed: armature and reversal apply to movable joints only".to_owned(),
            ));
        }
    }
    Ok(())
}

/// What this project's dynamics do not model is refused rather than silently dropped.
fn check_movable(joint: &urdf_rs::Joint) -> Result<(), RigidError> {
    if joint.mimic.is_some() {
        return Err(joint_error(
            &joint.name,
            "mimic joints are not supported".to_owned(),
        ));
    }
    if let Some(d) = &joint.dynamics {
        if d.damping != 0.0 || d.friction != 0.0 {
            return Err(joint_error(
                &joint.name,
                format!(
                    "<dynamics damping={} friction={}>: joint damping and friction are not modelled, set them to 0",
                    d.damping, d.friction
                ),
            ));
        }
    }
    Ok(())
}

fn axis(joint: &urdf_rs::Joint, reversed: bool) -> Result<Unit<Vector3<f64>>, RigidError> {
    let xyz = Vector3::from(joint.axis.xyz.0);
    let sign = if reversed { -1.0 } else { 1.0 };
    match Unit::try_new(xyz * sign, 1e-9) {
        Some(axis) if xyz.iter().all(|x| x.is_finite()) => Ok(axis),
        _ => Err(joint_error(
            &joint.name,
            format!(
                "axis must be a finite, non-zero vector, found {:?}",
                joint.axis.xyz.0
            ),
        )),
    }
}

/// URDF pose: translation `xyz`, then fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
fn isometry(pose: &Pose, what: &str) -> Result<Isometry3<f64>, String> {
    let (xyz, rpy) = (pose.xyz.0, pose.rpy.0);
    if !xyz.iter().chain(rpy.iter()).all(|x| x.is_finite()) {
        return Err(format!(
            "{what} must be finite, found xyz {xyz:?} rpy {rpy:?}"
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::from(Vector3::from(xyz)),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

/// The link's `<inertial>` in the link frame; `None` for a massless link.
fn link_inertia(link: &urdf_rs::Link) -> Result<Option<LinkInertia>, RigidError> {
    let inertial = &link.inertial;
    let frame =
        isometry(&inertial.origin, "inertial origin").map_err(|r| link_error(&link.name, r))?;
    let i = &inertial.inertia;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let rotation = frame.rotation.to_rotation_matrix();
    let inertia = LinkInertia {
        mass_kg: inertial.mass.value,
        com_m: frame.translation.vector,
        inertia_about_com_kg_m2: rotation * tensor * rotation.transpose(),
    };
    match inertia.non_empty() {
        None => Ok(None),
        Some(inertia) => {
            inertia
                .check_physical()
                .map_err(|rule| link_error(&link.name, rule))?;
            Ok(Some(inertia))
        }
    }
}

/// The link's `<visual>` shapes in the link frame (drawing only: never part of the dynamics).
fn link_visuals(link: &urdf_rs::Link) -> Result<Vec<LinkVisual>, RigidError> {
    link.visual
        .iter()
        .map(|v| {
            let origin =
                isometry(&v.origin, "visual origin").map_err(|r| link_error(&link.name, r))?;
            let shape = match &v.geometry {
                Geometry::Box { size } => VisualShape::Box { size_m: size.0 },
                Geometry::Cylinder { radius, length } => VisualShape::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
                Geometry::Sphere { radius } => VisualShape::Sphere { radius_m: *radius },
                Geometry::Capsule { radius, length } => VisualShape::Capsule {
                    radius_m: *radius,
                    length_m: *length,
                },
                Geometry::Mesh { filename, .. } => VisualShape::Mesh {
                    filename: filename.clone(),
                },
            };
            let sizes: Vec<f64> = match &shape {
                VisualShape::Box { size_m } => size_m.to_vec(),
                VisualShape::Cylinder { radius_m, length_m }
                | VisualShape::Capsule { radius_m, length_m } => vec![*radius_m, *length_m],
                VisualShape::Sphere { radius_m } => vec![*radius_m],
                VisualShape::Mesh { .. } => Vec::new(),
            };
            if !sizes.iter().all(|x| x.is_finite() && *x > 0.0) {
                return Err(link_error(
                    &link.name,
                    format!("visual sizes must be finite and > 0, found {sizes:?}"),
                ));
            }
            let rgba = v
                .material
                .as_ref()
                .and_then(|m| m.color.as_ref())
                .map(|c| c.rgba.0);
            Ok(LinkVisual {
                origin,
                shape,
                rgba,
            })
        })
        .collect()
}

fn link_error(link: &str, rule: String) -> RigidError {
    RigidError::InvalidLink {
        link: link.to_owned(),
        rule,
    }
}

fn joint_error(joint: &str, rule: String) -> RigidError {
    RigidError::InvalidJoint {
        joint: joint.to_owned(),
        rule,
    }
}
