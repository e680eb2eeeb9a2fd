//! `resources/<model identifier>.toml` ([`Manifest`]): an arm FMU's joint count, arm file and
//! start values, written by the packing command beside the arm and read by the binary.

use std::collections::BTreeMap;
use std::path::Path;

use exo_model::MAX_JOINTS;
use serde::{Deserialize, Serialize};

use crate::{ArmFmuError, ArmFmuKind};

/// The manifest: what the packing command wrote beside the arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// N of the modelDescription (`q[1]`..`q[N]`; FMI 3.0: arrays of N).
    pub joints: usize,
    /// The arm file in `resources/` (it names its URDF, beside it).
    pub arm_file: String,
    /// Every parameter's start value by variable name (`g`, `w0[2]`, `k_s[2]`, `rk4_substeps`),
    /// as the XML writes it.
    pub start: BTreeMap<String, f64>,
}

impl Manifest {
    /// Parses the manifest of `kind`: the keys `joints`, `arm_file` and `[start]`, nothing else.
    pub fn from_toml_str(kind: &ArmFmuKind, text: &str) -> Result<Self, ArmFmuError> {
        let bad = |message: String| manifest_error(kind, message);
        let m: Self = toml::from_str(text).map_err(|e| bad(e.message().to_owned()))?;
        if !(1..=MAX_JOINTS).contains(&m.joints) {
            return Err(bad(format!(
                "`joints` = {} must be from 1 to {MAX_JOINTS}",
                m.joints
            )));
        }
        if !is_file_name(&m.arm_file) || m.arm_file == kind.manifest_file {
            return Err(bad(format!(
                "`arm_file` = {:?} must be the name of a file beside it in resources/",
                m.arm_file
            )));
        }
        Ok(m)
    }

    /// The manifest as TOML (what [`Self::from_toml_str`] reads back; f64 values in their
    /// shortest round-trip form).
    pub fn to_toml(&self, kind: &ArmFmuKind) -> Result<String, ArmFmuError> {
        let body = toml::to_string(self).map_err(|e| manifest_error(kind, e.to_string()))?;
        Ok(format!(
            "# Written by `{}`: the arm {} FMU reads it at instantiation.\n{body}",
            kind.command, kind.what
        ))
    }

    /// The start value of the parameter `name`: every parameter must have one.
    pub fn start_value(&self, kind: &ArmFmuKind, name: &str) -> Result<f64, ArmFmuError> {
        self.start
            .get(name)
            .copied()
            .ok_or_else(|| manifest_error(kind, format!("`start` has no value for `{name}`")))
    }

    /// Refuses a start value that names no parameter of the N-joint FMU (`is_parameter`).
    pub fn refuse_unknown(
        &self,
        kind: &ArmFmuKind,
        n: usize,
        is_parameter: impl Fn(&str) -> bool,
    ) -> Result<(), ArmFmuError> {
        match self.start.keys().find(|k| !is_parameter(k)) {
            None => Ok(()),
            Some(extra) => Err(manifest_error(
                kind,
                format!(
                    "`start.{extra:?}` is not a parameter of the {n}-joint {}",
                    kind.what
                ),
            )),
        }
    }
}

/// [`ArmFmuError::Manifest`] of `kind`.
pub fn manifest_error(kind: &ArmFmuKind, message: String) -> ArmFmuError {
    ArmFmuError::Manifest {
        manifest: kind.manifest_file,
        message,
    }
}

/// A file name without a folder: every file of an arm FMU is at the top of `resources/`.
pub fn is_file_name(name: &str) -> bool {
    name != ".." && Path::new(name).file_name().and_then(|f| f.to_str()) == Some(name)
}
