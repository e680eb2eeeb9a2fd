//! What a packing command (`exofmu fmu arm`, `exofmu fmu arm-plant`) puts into an arm FMU's two
//! archives besides the binaries: each version's modelDescription and documentation (the FMU's
//! own, [`Described`]) and the same `resources/` in both (the manifest, the arm file, the URDF).
//! No I/O: the caller reads the files and writes the zips.

use exo_model::MAX_JOINTS;
use exo_rigid::{ArmDescription, ArmFile};
use fmi_export::description::escape;
use fmi_export::package::Entry;

use crate::manifest::{is_file_name, manifest_error};
use crate::{ArmFmuError, ArmFmuKind, Manifest};

/// Where the FMU's start values come from.
pub enum Source<'a> {
    /// A scenario file (its name, for messages and the documentation, and its merged table).
    Scenario {
        /// As the user wrote it.
        name: &'a str,
        /// The scenario, `base` resolved.
        table: toml::Table,
    },
    /// The FMU's documented defaults.
    Defaults,
}

/// The arm's files as the user gave them.
pub struct ArmFiles<'a> {
    /// The arm file's name (its last path component goes into `resources/`).
    pub arm_file_name: &'a str,
    /// Its text.
    pub arm_file_text: &'a str,
    /// The text of the URDF it names (which goes beside it into `resources/`).
    pub urdf_text: &'a str,
}

/// The arm to pack, checked as the FMU will read it.
pub struct PackedArm {
    /// The arm (fixed joints merged).
    pub description: ArmDescription,
    /// The arm file's name in `resources/`.
    pub arm_file: String,
    /// The URDF's name in `resources/` (beside the arm file).
    pub urdf: String,
}

impl PackedArm {
    /// The arm's joints as HTML list items: `q[i]` and the URDF joint's name.
    pub fn joints_html(&self) -> String {
        let joints: Vec<String> = self
            .description
            .joint_names()
            .enumerate()
            .map(|(i, j)| {
                format!(
                    "<li><code>q[{}]</code>: joint <code>{}</code></li>",
                    i + 1,
                    escape(j)
                )
            })
            .collect();
        joints.join("\n")
    }

    /// The refusal of an arm of `n` joints, more than the FMU has.
    pub fn too_many_joints(&self, kind: &ArmFmuKind, n: usize) -> ArmFmuError {
        ArmFmuError::JointCount {
            file: self.arm_file.clone(),
            robot: self.description.name.clone(),
            arm: n,
            declared: format!("the {} FMU takes 1 to {MAX_JOINTS}", kind.what),
            command: kind.command,
        }
    }
}

/// What an FMU writes for the arm's N.
pub struct Described {
    /// The FMI 2.0 modelDescription and documentation.
    pub fmi2: [String; 2],
    /// The FMI 3.0 modelDescription and documentation.
    pub fmi3: [String; 2],
    /// The manifest (the start values of both descriptions).
    pub manifest: Manifest,
}

/// The entries of each version's archive but the binaries.
pub struct Archives {
    /// The FMI 2.0 archive's.
    pub fmi2: Vec<Entry>,
    /// The FMI 3.0 archive's (the same `resources/`).
    pub fmi3: Vec<Entry>,
}

fn text_entry(path: String, text: &str) -> Entry {
    Entry {
        path,
        bytes: text.as_bytes().to_vec(),
        mode: 0o644,
    }
}

/// Every entry of the two archives of `kind` but the binaries: the arm of `files` checked as the
/// FMU will read it, `describe` the FMU's descriptions and manifest for it (its N:
/// [`crate::for_joints!`]`(arm.description.dof(), ..)`), and the manifest, arm file and URDF
/// in `resources/`.
pub fn entries(
    kind: &ArmFmuKind,
    files: &ArmFiles<'_>,
    describe: impl FnOnce(&PackedArm) -> Result<Described, ArmFmuError>,
) -> Result<Archives, ArmFmuError> {
    let arm_file = std::path::Path::new(files.arm_file_name)
        .file_name()
        .and_then(|f| f.to_str())
        .unwrap_or(files.arm_file_name)
        .to_owned();
    let arm_error = |source| ArmFmuError::Arm {
        file: arm_file.clone(),
        source,
    };
    let options =
        ArmFile::from_toml_str(files.arm_file_text, files.arm_file_name).map_err(arm_error)?;
    let urdf = options.urdf.clone();
    if !is_file_name(&urdf) || urdf == kind.manifest_file || urdf == arm_file {
        return Err(manifest_error(
            kind,
            format!(
                "the arm file {} names the URDF `{urdf}`: to be packed it must be a file name beside the arm file (not {} or the arm file itself)",
                files.arm_file_name, kind.manifest_file
            ),
        ));
    }
    let description =
        ArmDescription::from_urdf_str(files.urdf_text, &urdf, &options).map_err(arm_error)?;
    let arm = PackedArm {
        description,
        arm_file,
        urdf,
    };
    let d = describe(&arm)?;
    let manifest = d.manifest.to_toml(kind)?;
    let archive = |[xml, html]: &[String; 2]| {
        vec![
            text_entry("modelDescription.xml".into(), xml),
            text_entry("documentation/index.html".into(), html),
            text_entry(format!("resources/{}", kind.manifest_file), &manifest),
            text_entry(format!("resources/{}", arm.arm_file), files.arm_file_text),
            text_entry(format!("resources/{}", arm.urdf), files.urdf_text),
        ]
    };
    Ok(Archives {
        fmi2: archive(&d.fmi2),
        fmi3: archive(&d.fmi3),
    })
}
