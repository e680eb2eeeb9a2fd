//! The arm file: what URDF cannot say (armature, joint direction, gravity), beside the URDF.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::RigidError;

/// Per-joint options of an arm file (`[joints.<name>]`).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointOptions {
    /// Reflected motor inertia added to the joint's diagonal of M, no rotor gyroscopic terms
    /// (kg·m² for revolute joints, kg for prismatic ones).
    #[serde(default)]
    pub armature_kg_m2: f64,
    /// Count the joint the other way: its URDF axis is negated.
    #[serde(default)]
    pub reversed: bool,
}

/// An arm file (`models/arms/*.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmFile {
    /// The URDF, relative to the arm file.
    pub urdf: String,
    /// World gravity (m/s²); z up gives `[0, 0, -9.81]`.
    pub gravity_m_s2: [f64; 3],
    /// Options by joint name; joints not listed have no armature and keep their direction.
    #[serde(default)]
    pub joints: BTreeMap<String, JointOptions>,
}

impl ArmFile {
    /// Parses an arm file; `path` is only used in messages.
    pub fn from_toml_str(text: &str, path: &str) -> Result<Self, RigidError> {
        toml::from_str(text).map_err(|e| RigidError::ArmFile {
            path: path.to_owned(),
            message: e.to_string(),
        })
    }
}
