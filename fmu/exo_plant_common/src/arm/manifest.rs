//! `resources/exo_arm_plant.toml` ([`Manifest`]): the arm plant FMU's joint count, arm file and
//! start values, and [`ArmPlantError`], why an instantiation or a packing was refused.

use std::collections::BTreeMap;
use std::path::Path;

use exo_model::MAX_JOINTS;
use fmi_export::description::Type;
use serde::{Deserialize, Serialize};

use super::{table_for, RigidArm, MANIFEST_FILE};
use crate::variables::Slot;
use crate::{parameters_of, Parameters, PlantKind};

/// Why an instantiation (or a packing) was refused: the file, the key or the rule.
#[derive(Debug, thiserror::Error)]
pub enum ArmPlantError {
    /// The host passed no local resources folder.
    #[error("no resources folder (fmuResourceLocation is NULL or not a file: URI): this FMU reads its arm from resources/{MANIFEST_FILE}")]
    NoResources,
    /// A file of `resources/` could not be read.
    #[error("cannot read resources/{file}: {message}")]
    Read {
        /// The file inside `resources/`.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The manifest breaks a rule.
    #[error("resources/{MANIFEST_FILE}: {0}")]
    Manifest(String),
    /// The arm file or URDF is refused by `exo_rigid` (its message names the link or joint).
    #[error("resources/{file}: {source}")]
    Arm {
        /// The arm file.
        file: String,
        /// What `exo_rigid` refused.
        source: exo_rigid::RigidError,
    },
    /// The arm's joint count is not the manifest's (or none the FMU has).
    #[error("resources/{file}: the arm `{robot}` has {arm} movable joints, but {declared}: repack the FMU for this arm with `exofmu fmu arm-plant`")]
    JointCount {
        /// The arm file.
        file: String,
        /// The URDF's robot name.
        robot: String,
        /// Its movable joints.
        arm: usize,
        /// What it should have.
        declared: String,
    },
    /// The host's GUID is not the one of the description these resources give.
    #[error("wrong GUID {host:?}: the arm and start values in resources/ give the modelDescription {expected}; modelDescription.xml and resources/ do not belong together (repack with `exofmu fmu arm-plant`)")]
    Guid {
        /// The host's.
        host: String,
        /// The one the resources give.
        expected: String,
    },
    /// A start value breaks the FMU's rule for its variable.
    #[error("{0}")]
    Parameter(String),
}

/// `resources/exo_arm_plant.toml`, written by the packing command beside the arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// N of the modelDescription (`q[1]`..`q[N]`).
    pub joints: usize,
    /// The arm file in `resources/` (it names its URDF, beside it).
    pub arm_file: String,
    /// Every parameter's start value by variable name (`k_s[2]`, `rk4_substeps`).
    pub start: BTreeMap<String, f64>,
}

impl Manifest {
    /// Parses the manifest: the keys `joints`, `arm_file` and `[start]`, nothing else.
    pub fn from_toml_str(text: &str) -> Result<Self, ArmPlantError> {
        let m: Self =
            toml::from_str(text).map_err(|e| ArmPlantError::Manifest(e.message().to_owned()))?;
        if !(1..=MAX_JOINTS).contains(&m.joints) {
            return Err(ArmPlantError::Manifest(format!(
                "`joints` = {} must be from 1 to {MAX_JOINTS}",
                m.joints
            )));
        }
        if !is_file_name(&m.arm_file) || m.arm_file == MANIFEST_FILE {
            return Err(ArmPlantError::Manifest(format!(
                "`arm_file` = {:?} must be the name of a file beside it in resources/",
                m.arm_file
            )));
        }
        Ok(m)
    }

    /// The manifest as TOML (what [`Self::from_toml_str`] reads back).
    pub fn to_toml(&self) -> Result<String, ArmPlantError> {
        let body = toml::to_string(self).map_err(|e| ArmPlantError::Manifest(e.to_string()))?;
        Ok(format!(
            "# Written by `exofmu fmu arm-plant`: the arm plant FMU reads it at fmi2Instantiate.\n{body}"
        ))
    }

    /// The start values as the N-joint plant's parameters: every parameter of the table once, each
    /// value under the FMU's rule for it (the rule a host's fmi2Set meets).
    pub fn parameters<const N: usize>(&self) -> Result<Parameters<N>, ArmPlantError> {
        let table = table_for::<N>();
        let mut p = Parameters::<N>::start_values(table);
        for v in parameters_of(table) {
            let name = v.name();
            let value = *self.start.get(&name).ok_or_else(|| {
                ArmPlantError::Manifest(format!("`start` has no value for `{name}`"))
            })?;
            let rule = |m: String| {
                ArmPlantError::Parameter(format!("resources/{MANIFEST_FILE}: start value of {m}"))
            };
            if v.group.ty == Type::Integer {
                let Some(i) = as_i32(value) else {
                    return Err(rule(format!("`{name}` = {value}: must be an integer")));
                };
                if let Slot::Engine(k) = v.group.slot {
                    RigidArm::<N>::check_engine_parameter(k, i)
                        .map_err(|r| rule(format!("`{name}` {r}")))?;
                }
            }
            p.set(&v, value).map_err(|e| rule(e.message))?;
        }
        if let Some(extra) = self
            .start
            .keys()
            .find(|k| table.by_name(k).is_none_or(|v| p.value(&v).is_none()))
        {
            return Err(ArmPlantError::Manifest(format!(
                "`start.{extra:?}` is not a parameter of the {N}-joint plant"
            )));
        }
        Ok(p)
    }
}

fn as_i32(x: f64) -> Option<i32> {
    (x.fract() == 0.0 && x >= f64::from(i32::MIN) && x <= f64::from(i32::MAX)).then_some(x as i32)
}

/// A file name without a folder: every file of the FMU is at the top of `resources/`.
pub fn is_file_name(name: &str) -> bool {
    name != ".." && Path::new(name).file_name().and_then(|f| f.to_str()) == Some(name)
}
