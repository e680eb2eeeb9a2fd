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

/// A validated arm: bodies in depth-first order from the fixed base, and gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmDescription {
    /// URDF robot name.
    pub name: String,
    /// The moving bodies, one per movable joint, parents first.
    pub bodies: Vec<BodyDescription>,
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

    /// Builds the description from URDF text and the arm file's options; `urdf_path` is only used in
    /// messages.
    pub fn from_urdf_str(
        urdf: &str,
        urdf_path: &str,
        options: &ArmFile,
    ) -> Result<Self, RigidError> {
        crate::urdf::build(urdf, urdf_path, options)
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// The joint names in coordinate order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.joint.as_str())
    }
}
