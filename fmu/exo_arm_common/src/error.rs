//! [`ArmFmuError`]: why a packing or an instantiation of an arm FMU was refused.

/// Why a packing or an instantiation was refused: the file, the key or the rule. The messages
/// name the FMU's own manifest and packing command ([`crate::ArmFmuKind`]).
#[derive(Debug, thiserror::Error)]
pub enum ArmFmuError {
    /// The host passed no local resources folder.
    #[error("no resources folder (FMI 2.0: fmuResourceLocation is NULL or not a file: URI; FMI 3.0: resourcePath is NULL or empty): this FMU reads its arm from resources/{manifest}")]
    NoResources {
        /// The manifest the FMU would have read.
        manifest: &'static str,
    },
    /// A file of `resources/` could not be read.
    #[error("cannot read resources/{file}: {message}")]
    Read {
        /// The file inside `resources/`.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The manifest breaks a rule (or the arm file cannot be packed beside it).
    #[error("resources/{manifest}: {message}")]
    Manifest {
        /// The manifest's name in `resources/`.
        manifest: &'static str,
        /// The key and the rule.
        message: String,
    },
    /// The arm file or URDF is refused by `exo_rigid` (its message names the link or joint and
    /// the rule).
    #[error("resources/{file}: {source}")]
    Arm {
        /// The arm file inside `resources/`.
        file: String,
        /// What `exo_rigid` refused.
        source: exo_rigid::RigidError,
    },
    /// The arm's joint count is not the manifest's (or none the FMU has).
    #[error("resources/{file}: the arm `{robot}` has {arm} movable joints, but {declared}: repack the FMU for this arm with `{command}`")]
    JointCount {
        /// The arm file.
        file: String,
        /// The URDF's robot name.
        robot: String,
        /// Its movable joints.
        arm: usize,
        /// What it should have.
        declared: String,
        /// The packing command.
        command: &'static str,
    },
    /// The host's GUID (FMI 3.0: instantiation token) is not the one of the description these
    /// resources give.
    #[error("wrong {attribute} {host:?}: the arm and start values in resources/ give the modelDescription {expected}; modelDescription.xml and resources/ do not belong together (repack with `{command}`)")]
    Guid {
        /// `GUID` (FMI 2.0) or `instantiationToken` (FMI 3.0).
        attribute: &'static str,
        /// The host's.
        host: String,
        /// The one the resources give.
        expected: String,
        /// The packing command.
        command: &'static str,
    },
    /// A parameter's start value breaks the FMU's rule for it.
    #[error("{0}")]
    Parameter(String),
}
