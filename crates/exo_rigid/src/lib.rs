//! The exoskeleton arm as a rigid-body chain, from link parameters rather than closed-form constants.
//!
//! ```text
//!   models/arms/*.toml ──► ArmFile ─┐
//!   models/arms/*.urdf ──► urdf-rs ─┴─► ArmDescription ──► RigidBodyModel<N> (CRBA, RNEA, C)
//!                          (validated, fixed joints merged)         └─► the Rapier plant (exo_rapier)
//! ```
//!
//! - [`ArmDescription`]: a validated kinematic tree of bodies, each attached to its parent by one
//!   revolute or prismatic joint, with the mass properties of every link welded to it by fixed joints
//!   merged in, the armature (reflected motor inertia) of each joint, and gravity. Built by
//!   [`ArmDescription::load`] from an arm file (TOML: the URDF's path, armature, reversed joints) and
//!   its URDF, or [`ArmDescription::from_urdf_str`]. Every problem is a [`RigidError`] that names the
//!   link or joint and the rule it breaks.
//! - [`RigidBodyModel`]: joint-space dynamics of the description, `N` joints, computed with spatial
//!   vectors in the world frame: the composite-rigid-body algorithm for M(q), recursive Newton-Euler
//!   for τ = M q̈ + C q̇ + G, and a Coriolis matrix C(q, q̇) with Ṁ − 2C skew. Everything lives on the
//!   stack: no allocation per call. `RigidBodyModel<N>` implements [`exo_model::ArmDynamics<N>`], so
//!   the analytic plant, the controller and every tool that takes a model of N joints take it too.
//!
//! Conventions: SI units; spatial vectors are (angular; linear) as in Featherstone, expressed in the
//! world frame with the linear part taken at the world origin; world gravity comes from the arm file.

mod arm_file;
mod description;
mod inertia;
mod model;
mod spatial;
mod urdf;

pub use arm_file::{ArmFile, JointOptions};
pub use description::{
    ArmDescription, BodyDescription, JointKind, LinkInertia, LinkPlacement, LinkVisual, VisualShape,
};
pub use model::RigidBodyModel;

/// Everything that can go wrong in this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigidError {
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The arm file is not valid TOML or misses/misnames a key (the message names it).
    #[error("arm file {path}: {message}")]
    ArmFile {
        /// The arm file.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// The URDF is not well-formed XML or misses a required element.
    #[error("URDF {path}: {message}")]
    Urdf {
        /// The URDF file (or `<string>`).
        path: String,
        /// The parser's message.
        message: String,
    },
    /// A link's mass properties break a rule.
    #[error("link `{link}`: {rule}")]
    InvalidLink {
        /// The link's name.
        link: String,
        /// The rule and the offending value.
        rule: String,
    },
    /// A joint breaks a rule (type, axis, origin, armature, ...).
    #[error("joint `{joint}`: {rule}")]
    InvalidJoint {
        /// The joint's name.
        joint: String,
        /// The rule and the offending value.
        rule: String,
    },
    /// The links and joints do not form one tree.
    #[error("kinematic tree: {0}")]
    Structure(String),
    /// The description has a different number of movable joints than the model type.
    #[error("the arm has {found} movable joints, this model takes {expected}")]
    JointCount {
        /// Joints the model type is built for.
        expected: usize,
        /// Movable joints in the description.
        found: usize,
    },
    /// Gravity is not a finite vector.
    #[error("gravity_m_s2 must be finite, found {0:?}")]
    Gravity([f64; 3]),
}
