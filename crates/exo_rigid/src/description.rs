//! The validated kinematic tree that every rigid-body consumer (analytic model, Rapier plant) builds
//! from.

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

use crate::{ArmFile, RigidError};

/// How a body moves relative to its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (URDF `revolute` or `continuous`); q in rad.
    Revolute,
    /// Translation along the axis (URDF `prismatic`); q in m.
    Prismatic,
}

/// Mass properties of a body in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass in the body frame (m).
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes (kg·m²).
    pub inertia_about_com_kg_m2: Matrix3<f64>,
}

/// One moving body of the tree and the joint that attaches it to its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDescription {
    /// URDF name of the body's link (the link the joint moves; welded links are merged into it).
    pub link: String,
    /// URDF name of the joint.
    pub joint: String,
    /// Index of the parent body in [`ArmDescription::bodies`]; `None` for the fixed base.
    /// Parents always come before their children.
    pub parent: Option<usize>,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Pose of this body's frame in the parent body's frame at q = 0 (the URDF joint origin, with any
    /// fixed joints on the way folded in).
    pub joint_origin: Isometry3<f64>,
    /// Joint axis in this body's frame (unit), after any reversal from the arm file.
    pub axis: Unit<Vector3<f64>>,
    /// Mass properties, with every link welded to this one by fixed joints merged in.
    pub inertia: LinkInertia,
    /// Reflected motor inertia on this joint (kg·m² or kg).
    pub armature: f64,
}

/// A shape of a link's `<visual>`: drawing only, no part of the dynamics.
#[derive(Debug, Clone, PartialEq)]
pub enum VisualShape {
    /// A box centred on its origin, edge lengths (m).
    Box {
        /// Edge lengths along x, y, z (m).
        size_m: [f64; 3],
    },
    /// A cylinder centred on its origin, axis along z.
    Cylinder {
        /// Radius (m).
        radius_m: f64,
        /// Length along z (m).
        length_m: f64,
    },
    /// A sphere centred on its origin.
    Sphere {
        /// Radius (m).
        radius_m: f64,
    },
    /// A capsule centred on its origin, axis along z (length of the cylindrical part).
    Capsule {
        /// Radius (m).
        radius_m: f64,
        /// Length of the cylindrical part along z (m).
        length_m: f64,
    },
    /// A mesh file, named but not read (the viewer draws primitives only and says so).
    Mesh {
        /// The URDF's `filename`.
        filename: String,
    },
}

/// One `<visual>` of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkVisual {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: VisualShape,
    /// Colour (red, green, blue, alpha in 0..1) if the visual has a `<material><color>`.
    pub rgba: Option<[f64; 4]>,
}

/// Where a URDF link sits: in which moving body (fixed joints fold links into bodies) and where.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkPlacement {
    /// URDF link name.
    pub link: String,
    /// Index of the body it moves with in [`ArmDescription::bodies`]; `None` for the fixed base.
    pub body: Option<usize>,
    /// Pose of the link frame in that body's frame (in the world frame when `body` is `None`).
    pub pose_in_body: Isometry3<f64>,
    /// Its `<visual>` shapes.
    pub visuals: Vec<LinkVisual>,
}

/// A validated arm: bodies in depth-first order from the fixed base, and gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmDescription {
    /// URDF robot name.
    pub name: String,
    /// The moving bodies, one per movable joint, parents first.
    pub bodies: Vec<BodyDescription>,
    /// Every URDF link, in the order the tree is walked from the root: its body and its visuals.
    pub links: Vec<LinkPlacement>,
    /// World gravity (m/s²).
    pub gravity_m_s2: Vector3<f64>,
}

impl ArmDescription {
    /// Reads an arm file and the URDF it names (relative to the arm file).
    pub fn load(arm_file: &Path) -> Result<Self, RigidError> {
        let read = |path: &Path| {
            std::fs::read_to_string(path).map_err(|e| RigidError::Io {
                path: path.display().to_string(),
                message: e.to_string(),
            })
        };
        let options = ArmFile::from_toml_str(&read(arm_file)?, &arm_file.display().to_string())?;
        let urdf_path = arm_file
            .parent()
            .unwrap_or(Path::new("."))
            .join(&options.urdf);
        let urdf = read(&urdf_path)?;
        Self::from_urdf_str(&urdf, &urdf_path.display().to_string(), &options)
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// World pose of every link in [`Self::links`], given the world pose of every body (from
    /// [`crate::RigidBodyModel::body_poses`]); `None` if `body_poses` does not have one per body.
    pub fn link_poses(&self, body_poses: &[Isometry3<f64>]) -> Option<Vec<Isometry3<f64>>> {
        if body_poses.len() != self.bodies.len() {
            return None;
        }
        Some(
            self.links
                .iter()
                .map(|l| {
                    l.body
                        .map_or(l.pose_in_body, |b| body_poses[b] * l.pose_in_body)
                })
                .collect(),
        )
    }

    /// The joint names in coordinate order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.joint.as_str())
    }
}
