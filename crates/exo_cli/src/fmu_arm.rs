//! `exofmu fmu arm`: the controller FMU for a user's arm (`exo_arm_controller`): the arm file and
//! its URDF into `resources/`, the modelDescription written for the arm's N, the parameters from a
//! scenario or the documented defaults, and the binaries given (by default the one built beside
//! this executable). The archive is deterministic (`fmi_export::package::write_fmu`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_arm_controller::package::{entries, ArmFiles, Source};
use exo_arm_controller::MODEL_IDENTIFIER;
use fmi_export::package::{write_fmu, Entry, Platform};

use crate::load::load_merged_table;
use crate::models::ModelFile;

/// The FMI 2.0 platform of this executable and the file name cargo gives the cdylib there.
fn host_binary() -> Result<(Platform, String)> {
    use std::env::consts::{ARCH, OS};
    let (folder, file) = match (ARCH, OS) {
        ("x86_64", "linux") => ("linux64", format!("lib{MODEL_IDENTIFIER}.so")),
        ("aarch64", "linux") => ("aarch64-linux", format!("lib{MODEL_IDENTIFIER}.so")),
        ("x86_64" | "aarch64", "macos") => ("darwin64", format!("lib{MODEL_IDENTIFIER}.dylib")),
        ("x86_64", "windows") => ("win64", format!("{MODEL_IDENTIFIER}.dll")),
        _ => bail!("no FMU platform for {ARCH}-{OS}: give --binary PLATFORM=LIBRARY"),
    };
    let platform = Platform::of_folder(folder).context("the platform table lists the host")?;
    Ok((platform, file))
}

/// `--binary PLATFORM=LIBRARY` (an FMI 2.0 folder or a Rust target triple), or the host's
/// library beside this executable (`target/release/` after `cargo build --release -p
/// exo_arm_controller`).
fn binaries(given: &[String]) -> Result<Vec<(Platform, PathBuf)>> {
    if given.is_empty() {
        let (platform, file) = host_binary()?;
        let exe = std::env::current_exe().context("locating the exofmu executable")?;
        let path = exe.parent().unwrap_or(Path::new(".")).join(file);
        if !path.is_file() {
            bail!(
                "--binary not given and {} does not exist: build it with `cargo build --release -p exo_arm_controller` (or `bash fmu/exo_arm_controller/build.sh`), or give --binary PLATFORM=LIBRARY",
                path.display()
            );
        }
        return Ok(vec![(platform, path)]);
    }
    let mut out: Vec<(Platform, PathBuf)> = Vec::new();
    for pair in given {
        let Some((name, library)) = pair.split_once('=') else {
            bail!("--binary `{pair}` is not PLATFORM=LIBRARY");
        };
        let platform = Platform::of_folder(name)
            .or_else(|| Platform::of_target(name))
            .with_context(|| {
                format!("--binary `{pair}`: unknown FMI 2.0 platform or target `{name}`")
            })?;
        if out.iter().any(|(p, _)| *p == platform) {
            bail!(
                "--binary `{pair}`: platform `{}` given twice",
                platform.folder
            );
        }
        out.push((platform, PathBuf::from(library)));
    }
    Ok(out)
}

/// Packs the FMU for the arm file `arm` (and the URDF it names) into `out`.
pub fn pack(
    arm: &ModelFile,
    scenario: Option<&ModelFile>,
    binary: &[String],
    out: &Path,
) -> Result<()> {
    let arm_text = arm.read()?;
    let options = exo_rigid::ArmFile::from_toml_str(&arm_text, &arm.to_string())?;
    let urdf = arm.resolve(&options.urdf)?;
    let urdf_text = urdf
        .read()
        .with_context(|| format!("the URDF of the arm file {arm}"))?;
    let arm_name = arm.file_name();
    let scenario_name = scenario.map(ToString::to_string);
    let source = match (scenario, &scenario_name) {
        (Some(file), Some(name)) => Source::Scenario {
            name,
            table: load_merged_table(file)?,
        },
        _ => Source::Defaults,
    };
    let files = ArmFiles {
        arm_file_name: &arm_name,
        arm_file_text: &arm_text,
        urdf_text: &urdf_text,
    };
    let mut archive = entries(&files, &source).with_context(|| format!("arm file {arm}"))?;
    for (platform, library) in binaries(binary)? {
        let bytes = std::fs::read(&library)
            .with_context(|| format!("cannot read the FMU binary {}", library.display()))?;
        archive.push(Entry {
            path: platform.binary_path(MODEL_IDENTIFIER),
            bytes,
            mode: 0o755,
        });
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    write_fmu(out, archive).with_context(|| format!("writing {}", out.display()))?;
    Ok(())
}
