//! What the FMU reads from its `resources/` at `fmi2Instantiate` (`fmi3InstantiateCoSimulation`):
//! the manifest ([`Manifest`]), the arm file and the URDF it names; the checks that they agree
//! with each other and with the host's modelDescription (its GUID, or FMI 3.0 instantiation
//! token).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use exo_controller_core::variables::{arm_table_for, Role};
use exo_controller_core::Parameters;
use exo_model::MAX_JOINTS;
use exo_rigid::{ArmDescription, RigidBodyModel};
use fmi_export::{FmiVersion, InstantiationContext};

use crate::{ArmController, ArmControllerFmu, ArmNominal, MANIFEST_FILE};

/// Why an instantiation (or a packaging) was refused: the file, the key or the rule.
#[derive(Debug, thiserror::Error)]
pub enum ArmFmuError {
    /// The host passed no local resources folder.
    #[error("no resources folder (FMI 2.0: fmuResourceLocation is NULL or not a file: URI; FMI 3.0: resourcePath is NULL or empty): this FMU reads its arm from resources/{MANIFEST_FILE}")]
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
    /// The arm file or URDF is refused by `exo_rigid` (its message names the link or joint and
    /// the rule).
    #[error("resources/{file}: {source}")]
    Arm {
        /// The arm file inside `resources/`.
        file: String,
        /// What `exo_rigid` refused.
        source: exo_rigid::RigidError,
    },
    /// The arm has another joint count than the modelDescription.
    #[error("resources/{file}: the arm `{robot}` has {arm} movable joints, the modelDescription declares {declared} (q[1]..q[{declared}], `joints` in resources/{MANIFEST_FILE}): repack the FMU for this arm with `exofmu fmu arm`")]
    JointCount {
        /// The arm file.
        file: String,
        /// The URDF's robot name.
        robot: String,
        /// Its movable joints.
        arm: usize,
        /// What the manifest (and the modelDescription written with it) declares.
        declared: usize,
    },
    /// The host's GUID (FMI 3.0: instantiation token) is not the one of the description these
    /// resources give.
    #[error("wrong {attribute} {host:?}: the arm and parameters in resources/ give the modelDescription {expected}; the modelDescription.xml and resources/ do not belong together (repack with `exofmu fmu arm`)")]
    Guid {
        /// `GUID` (FMI 2.0) or `instantiationToken` (FMI 3.0).
        attribute: &'static str,
        /// The host's.
        host: String,
        /// The one the resources give.
        expected: String,
    },
    /// A parameter value is refused (the FMU's own rules).
    #[error("{0}")]
    Parameter(String),
}

/// `resources/exo_arm_controller.toml`: what the packaging command wrote beside the arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// N of the modelDescription.
    pub joints: usize,
    /// The arm file in `resources/` (it names its URDF, beside it).
    pub arm_file: String,
    /// Every parameter's start value by variable name (`a`, `w0[2]`), as the XML writes it.
    pub start: BTreeMap<String, f64>,
}

impl Manifest {
    /// Parses the manifest (the keys `joints`, `arm_file`, `[start]`; nothing else).
    pub fn from_toml_str(text: &str) -> Result<Self, ArmFmuError> {
        let bad = |m: String| ArmFmuError::Manifest(m);
        let mut table: toml::Table = text.parse().map_err(|e| bad(format!("{e}")))?;
        let joints = match table.remove("joints") {
            Some(toml::Value::Integer(n)) if (1..=MAX_JOINTS as i64).contains(&n) => n as usize,
            Some(other) => {
                return Err(bad(format!(
                    "`joints` must be an integer from 1 to {MAX_JOINTS} (got {other})"
                )))
            }
            None => return Err(bad("missing key `joints`".into())),
        };
        let arm_file = match table.remove("arm_file") {
            Some(toml::Value::String(s)) if is_plain_file_name(&s) => s,
            Some(other) => {
                return Err(bad(format!(
                    "`arm_file` must be a file name in resources/ (got {other})"
                )))
            }
            None => return Err(bad("missing key `arm_file`".into())),
        };
        let mut start = BTreeMap::new();
        match table.remove("start") {
            Some(toml::Value::Table(t)) => {
                for (name, value) in t {
                    let x = match value {
                        toml::Value::Float(x) => x,
                        toml::Value::Integer(i) => i as f64,
                        toml::Value::Boolean(b) => f64::from(u8::from(b)),
                        other => {
                            return Err(bad(format!(
                                "`start.{name}` must be a number or a boolean (got {other})"
                            )))
                        }
                    };
                    start.insert(name, x);
                }
            }
            Some(_) => return Err(bad("`start` must be a table".into())),
            None => return Err(bad("missing table `[start]`".into())),
        }
        if let Some(key) = table.keys().next() {
            return Err(bad(format!(
                "unknown key `{key}` (the keys are joints, arm_file, [start])"
            )));
        }
        Ok(Self {
            joints,
            arm_file,
            start,
        })
    }

    /// The manifest as TOML (what [`Self::from_toml_str`] reads back).
    pub fn to_toml(&self) -> String {
        let mut out = format!(
            "# Written by `exofmu fmu arm`: the arm controller FMU reads it at fmi2Instantiate.\n\
             joints = {}\narm_file = {:?}\n\n[start]\n",
            self.joints, self.arm_file
        );
        for (name, value) in &self.start {
            out.push_str(&format!("{:?} = {value:?}\n", name));
        }
        out
    }

    /// The parameters of the N-joint table with the manifest's start values; every parameter of
    /// the table must have one, and every value must name a parameter.
    pub fn parameters<const N: usize>(&self) -> Result<Parameters<N>, ArmFmuError> {
        let table = arm_table_for::<N>();
        let mut p = Parameters::<N>::start_values(table).map_err(parameter)?;
        let mut used = 0;
        for v in table.all() {
            if !matches!(v.group.role, Role::Parameter | Role::Tunable) {
                continue;
            }
            let name = v.name();
            let value = self.start.get(&name).ok_or_else(|| {
                ArmFmuError::Manifest(format!("missing start value `start.\"{name}\"`"))
            })?;
            p.set(&v, *value).map_err(parameter)?;
            used += 1;
        }
        if used != self.start.len() {
            let unknown = self
                .start
                .keys()
                .find(|k| table.by_name(k).is_none_or(|v| !is_parameter(v.group.role)));
            return Err(ArmFmuError::Manifest(format!(
                "`start.{}` is not a parameter of the {N}-joint controller",
                unknown.map_or("?", String::as_str)
            )));
        }
        Ok(p)
    }
}

fn is_parameter(role: Role) -> bool {
    matches!(role, Role::Parameter | Role::Tunable)
}

fn parameter(e: fmi_export::FmuError) -> ArmFmuError {
    ArmFmuError::Parameter(e.message)
}

/// A file name without a folder (the packaging command puts every file at the top of
/// `resources/`).
pub fn is_plain_file_name(name: &str) -> bool {
    !name.is_empty()
        && Path::new(name).file_name().and_then(|f| f.to_str()) == Some(name)
        && name != ".."
}

fn read(folder: &Path, file: &str) -> Result<String, ArmFmuError> {
    std::fs::read_to_string(folder.join(file)).map_err(|e| ArmFmuError::Read {
        file: file.to_owned(),
        message: e.to_string(),
    })
}

/// The host's token and the version whose description it must be: the FMI 2.0 `fmuGUID` or the
/// FMI 3.0 `instantiationToken`.
#[derive(Debug, Clone, Copy)]
pub struct HostToken<'a> {
    /// What the host passed.
    pub token: Option<&'a str>,
    /// Through which version's instantiate function.
    pub version: FmiVersion,
}

impl HostToken<'_> {
    /// Refuses the host's token unless it is the one the N-joint description with the start
    /// values `p` has in this version.
    fn check<const N: usize>(&self, p: &Parameters<N>) -> Result<(), ArmFmuError> {
        let (attribute, expected) = match self.version {
            FmiVersion::Fmi2 => ("GUID", crate::description::guid::<N>(p)),
            FmiVersion::Fmi3 => (
                "instantiationToken",
                crate::description::instantiation_token::<N>(p),
            ),
        };
        if self.token == Some(expected.as_str()) {
            return Ok(());
        }
        Err(ArmFmuError::Guid {
            attribute,
            host: self.token.unwrap_or_default().to_owned(),
            expected,
        })
    }
}

/// Reads the manifest and the arm from `folder` (the FMU's `resources/`), checks them, and
/// builds the instance; `host` is the host's token.
pub fn load(folder: &Path, host: HostToken<'_>) -> Result<ArmControllerFmu, ArmFmuError> {
    let manifest = Manifest::from_toml_str(&read(folder, MANIFEST_FILE)?)?;
    let arm_path: PathBuf = folder.join(&manifest.arm_file);
    // A missing arm file is the manifest's `Read`, not exo_rigid's message with the full path.
    read(folder, &manifest.arm_file)?;
    let arm = ArmDescription::load(&arm_path).map_err(|source| ArmFmuError::Arm {
        file: manifest.arm_file.clone(),
        source,
    })?;
    if arm.dof() != manifest.joints {
        return Err(ArmFmuError::JointCount {
            file: manifest.arm_file.clone(),
            robot: arm.name.clone(),
            arm: arm.dof(),
            declared: manifest.joints,
        });
    }
    macro_rules! joints {
        ($($n:literal => $variant:ident),*) => {
            match manifest.joints {
                $($n => ArmControllerFmu::$variant(build::<$n>(&arm, &manifest, host)?),)*
                other => Err(ArmFmuError::Manifest(format!(
                    "`joints` must be from 1 to {MAX_JOINTS} (got {other})"
                )))?,
            }
        };
    }
    Ok(joints!(1 => J1, 2 => J2, 3 => J3, 4 => J4, 5 => J5, 6 => J6, 7 => J7))
}

fn build<const N: usize>(
    arm: &ArmDescription,
    manifest: &Manifest,
    host: HostToken<'_>,
) -> Result<ArmController<N>, ArmFmuError> {
    let model = RigidBodyModel::<N>::new(arm).map_err(|source| ArmFmuError::Arm {
        file: manifest.arm_file.clone(),
        source,
    })?;
    let parameters = manifest.parameters::<N>()?;
    host.check(&parameters)?;
    ArmController::<N>::with_parameters(ArmNominal(model), parameters).map_err(parameter)
}

/// `fmi2Instantiate`'s (and `fmi3InstantiateCoSimulation`'s) part: the resources folder of the
/// context, read and checked against the host's token of that version.
pub fn instantiate(context: &InstantiationContext) -> Result<ArmControllerFmu, ArmFmuError> {
    let folder = context
        .resource_folder
        .as_deref()
        .ok_or(ArmFmuError::NoResources)?;
    let host = HostToken {
        token: context.guid.as_deref(),
        version: context.fmi_version,
    };
    load(folder, host)
}
