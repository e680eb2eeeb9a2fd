//! What the FMU reads from its `resources/` at `fmi2Instantiate`: the manifest
//! ([`exo_plant_common::arm::Manifest`]), the arm file and the URDF it names; the checks that they
//! agree with each other and with the host's modelDescription (its GUID).

use std::path::Path;

use exo_model::MAX_JOINTS;
use exo_plant_common::arm::{ArmPlant, ArmPlantError, ArmResources, Manifest, MANIFEST_FILE};
use exo_rigid::{ArmDescription, RigidBodyModel};
use fmi_export::InstantiationContext;

use crate::ArmPlantFmu;

fn read(folder: &Path, file: &str) -> Result<String, ArmPlantError> {
    std::fs::read_to_string(folder.join(file)).map_err(|e| ArmPlantError::Read {
        file: file.to_owned(),
        message: e.to_string(),
    })
}

/// Reads the manifest and the arm from `folder` (the FMU's `resources/`), checks them against
/// each other and against `host_guid` (the host's `fmuGUID`), and builds the instance.
pub fn load(folder: &Path, host_guid: Option<&str>) -> Result<ArmPlantFmu, ArmPlantError> {
    let manifest = Manifest::from_toml_str(&read(folder, MANIFEST_FILE)?)?;
    // A missing arm file is named as in resources/, not by exo_rigid's full path.
    read(folder, &manifest.arm_file)?;
    let file = manifest.arm_file.clone();
    let arm = ArmDescription::load(&folder.join(&file)).map_err(|source| ArmPlantError::Arm {
        file: file.clone(),
        source,
    })?;
    if arm.dof() != manifest.joints {
        return Err(ArmPlantError::JointCount {
            file,
            robot: arm.name.clone(),
            arm: arm.dof(),
            declared: format!(
                "the modelDescription declares {} (`joints` in resources/{MANIFEST_FILE})",
                manifest.joints
            ),
        });
    }
    let instance =
        |build: fn(
            &ArmDescription,
            &Manifest,
            Option<&str>,
        ) -> Result<ArmPlantFmu, ArmPlantError>| { build(&arm, &manifest, host_guid) };
    match manifest.joints {
        1 => instance(instance_for::<1>),
        2 => instance(instance_for::<2>),
        3 => instance(instance_for::<3>),
        4 => instance(instance_for::<4>),
        5 => instance(instance_for::<5>),
        6 => instance(instance_for::<6>),
        7 => instance(instance_for::<7>),
        other => Err(ArmPlantError::Manifest(format!(
            "`joints` = {other} must be from 1 to {MAX_JOINTS}"
        ))),
    }
}

fn instance_for<const N: usize>(
    arm: &ArmDescription,
    manifest: &Manifest,
    host_guid: Option<&str>,
) -> Result<ArmPlantFmu, ArmPlantError> {
    let model = RigidBodyModel::<N>::new(arm).map_err(|source| ArmPlantError::Arm {
        file: manifest.arm_file.clone(),
        source,
    })?;
    let start = manifest.parameters::<N>()?;
    let expected = exo_plant_common::arm::guid::<N>(&start);
    if host_guid != Some(expected.as_str()) {
        return Err(ArmPlantError::Guid {
            host: host_guid.unwrap_or_default().to_owned(),
            expected,
        });
    }
    Ok(ArmPlantFmu::new(ArmPlant::<N>::fresh(ArmResources {
        model,
        start,
    })))
}

/// `fmi2Instantiate`'s part: the context's resources folder, read and checked.
pub fn instantiate(context: &InstantiationContext) -> Result<ArmPlantFmu, ArmPlantError> {
    let folder = context
        .resource_folder
        .as_deref()
        .ok_or(ArmPlantError::NoResources)?;
    load(folder, context.guid.as_deref())
}
