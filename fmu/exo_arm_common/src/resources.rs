//! What an arm FMU reads from its `resources/` at instantiation ([`Resources`]: the manifest, the
//! arm file and the URDF it names) and the check of the host's token against the description
//! they give ([`HostToken`]).

use std::path::Path;

use exo_rigid::{ArmDescription, RigidBodyModel};
use fmi_export::description::{ModelDescription, Starts};
use fmi_export::{FmiVersion, InstantiationContext};

use crate::{ArmFmuError, ArmFmuKind, Manifest};

/// The manifest and the arm of `resources/`, read and checked against each other.
#[derive(Debug, Clone)]
pub struct Resources {
    /// `resources/<model identifier>.toml`.
    pub manifest: Manifest,
    /// The arm file and its URDF (fixed joints merged), with `manifest.joints` movable joints.
    pub arm: ArmDescription,
}

fn read(folder: &Path, file: &str) -> Result<String, ArmFmuError> {
    std::fs::read_to_string(folder.join(file)).map_err(|e| ArmFmuError::Read {
        file: file.to_owned(),
        message: e.to_string(),
    })
}

impl Resources {
    /// Reads the manifest of `kind` and the arm it names from `folder` (the FMU's
    /// `resources/`); the arm must have the manifest's joint count.
    pub fn read(folder: &Path, kind: &ArmFmuKind) -> Result<Self, ArmFmuError> {
        let manifest = Manifest::from_toml_str(kind, &read(folder, kind.manifest_file)?)?;
        // A missing arm file is named as in resources/, not by exo_rigid's full path.
        read(folder, &manifest.arm_file)?;
        let file = &manifest.arm_file;
        let arm = ArmDescription::load(&folder.join(file)).map_err(|source| ArmFmuError::Arm {
            file: file.clone(),
            source,
        })?;
        if arm.dof() != manifest.joints {
            let n = manifest.joints;
            return Err(ArmFmuError::JointCount {
                file: file.clone(),
                robot: arm.name.clone(),
                arm: arm.dof(),
                declared: format!(
                    "the modelDescription declares {n} (q[1]..q[{n}], `joints` in resources/{})",
                    kind.manifest_file
                ),
                command: kind.command,
            });
        }
        Ok(Self { manifest, arm })
    }

    /// The arm's rigid-body model for N joints (N = `manifest.joints`).
    pub fn model<const N: usize>(&self) -> Result<RigidBodyModel<N>, ArmFmuError> {
        RigidBodyModel::<N>::new(&self.arm).map_err(|source| ArmFmuError::Arm {
            file: self.manifest.arm_file.clone(),
            source,
        })
    }
}

/// The host's token and the version whose description it must be: the FMI 2.0 `fmuGUID` or the
/// FMI 3.0 `instantiationToken`.
#[derive(Debug, Clone, Copy)]
pub struct HostToken<'a> {
    /// What the host passed.
    pub token: Option<&'a str>,
    /// Through which version's instantiate function.
    pub version: FmiVersion,
    /// The FMU's packing command, for the message.
    pub command: &'static str,
}

impl<'a> HostToken<'a> {
    /// The token of `context` for the FMU `kind`.
    pub fn of(context: &'a InstantiationContext, kind: &ArmFmuKind) -> Self {
        Self {
            token: context.guid.as_deref(),
            version: context.fmi_version,
            command: kind.command,
        }
    }

    /// Refuses the host's token unless it is the one `description` with the start values
    /// `starts` has in the host's version (the GUID, or the FMI 3.0 instantiation token).
    pub fn check<S: 'static>(
        &self,
        description: &ModelDescription<S>,
        starts: Starts<'_, S>,
    ) -> Result<(), ArmFmuError> {
        let (attribute, expected) = match self.version {
            FmiVersion::Fmi2 => ("GUID", description.guid_with_starts(starts)),
            FmiVersion::Fmi3 => (
                "instantiationToken",
                description.instantiation_token_with_starts(starts),
            ),
        };
        if self.token == Some(expected.as_str()) {
            return Ok(());
        }
        Err(ArmFmuError::Guid {
            attribute,
            host: self.token.unwrap_or_default().to_owned(),
            expected,
            command: self.command,
        })
    }
}
