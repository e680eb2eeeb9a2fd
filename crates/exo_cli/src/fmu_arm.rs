//! `exofmu fmu arm`: the controller FMUs for a user's arm (`exo_arm_controller`), FMI 2.0 (`--out
//! X.fmu`) and FMI 3.0 (`X-fmi3.fmu`): the arm file and its URDF into `resources/`, the
//! modelDescription written for the arm's N, the parameters from a scenario or the documented
//! defaults, and the binaries given (by default the one built beside this executable). The
//! archives are deterministic (`fmi_export::package::write_fmu`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_arm_controller::package::{entries, ArmFiles, Source};
use exo_arm_controller::MODEL_IDENTIFIER;
use fmi_export::package::{platforms_of, write_fmu, Entry, Platform};

use crate::load::load_merged_table;
use crate::models::ModelFile;

/// The Rust target of this executable (whose platforms `platforms_of` knows in both versions)
/// and the file name cargo gives the cdylib there.
fn host_binary() -> Result<(&'static str, String)> {
    use std::env::consts::{ARCH, OS};
    let target = match (ARCH, OS) {
        ("x86_64", "linux") => "x86_64-unknown-linux-gnu",
        ("aarch64", "linux") => "aarch64-unknown-linux-gnu",
        ("x86_64", "macos") => "x86_64-apple-darwin",
        ("aarch64", "macos") => "aarch64-apple-darwin",
        ("x86_64", "windows") => "x86_64-pc-windows-msvc",
        _ => bail!("no FMU platform for {ARCH}-{OS}: give --binary PLATFORM=LIBRARY"),
    };
    let file = match OS {
        "macos" => format!("lib{MODEL_IDENTIFIER}.dylib"),
        "windows" => format!("{MODEL_IDENTIFIER}.dll"),
        _ => format!("lib{MODEL_IDENTIFIER}.so"),
    };
    Ok((target, file))
}

/// The binaries of each version's archive.
#[derive(Default)]
struct Binaries {
    fmi2: Vec<(Platform, PathBuf)>,
    fmi3: Vec<(Platform, PathBuf)>,
}

impl Binaries {
    /// Adds `library` to the archives of the platform `name` (`fmi_export::package::platforms_of`).
    fn add(&mut self, name: &str, library: PathBuf, pair: &str) -> Result<()> {
        let (fmi2, fmi3) = platforms_of(name);
        if fmi2.is_none() && fmi3.is_none() {
            bail!("--binary `{pair}`: unknown FMI 2.0 or 3.0 platform or target `{name}`");
        }
        for (list, platform) in [(&mut self.fmi2, fmi2), (&mut self.fmi3, fmi3)] {
            let Some(platform) = platform else { continue };
            if list.iter().any(|(p, _)| *p == platform) {
                bail!(
                    "--binary `{pair}`: platform `{}` given twice",
                    platform.folder
                );
            }
            list.push((platform, library.clone()));
        }
        Ok(())
    }
}

/// `--binary PLATFORM=LIBRARY` (an FMI 2.0 folder, an FMI 3.0 platform tuple or a Rust target
/// triple), or the host's library beside this executable (`target/release/` after `cargo build
/// --release -p exo_arm_controller`).
fn binaries(given: &[String]) -> Result<Binaries> {
    let mut out = Binaries::default();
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
        out.add(platform, path, platform)?;
        return Ok(out);
    }
    for pair in given {
        let Some((name, library)) = pair.split_once('=') else {
            bail!("--binary `{pair}` is not PLATFORM=LIBRARY");
        };
        out.add(name, PathBuf::from(library), pair)?;
    }
    Ok(out)
}

/// Where the FMI 3.0 archive of `--out X.fmu` goes: `X-fmi3.fmu` beside it (the paper FMU's
/// packager names its two archives so too).
pub fn fmi3_path(out: &Path) -> PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let extension = out
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    out.with_file_name(format!("{stem}-fmi3{extension}"))
}

/// Packs the FMUs for the arm file `arm` (and the URDF it names): the FMI 2.0 archive into `out`
/// and the FMI 3.0 one into [`fmi3_path`]`(out)`, each when a binary has a platform of that
/// version; the paths written.
pub fn pack(
    arm: &ModelFile,
    scenario: Option<&ModelFile>,
    binary: &[String],
    out: &Path,
) -> Result<Vec<PathBuf>> {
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
    let archives = entries(&files, &source).with_context(|| format!("arm file {arm}"))?;
    let binaries = binaries(binary)?;
    let mut written = Vec::new();
    for (path, mut archive, list) in [
        (out.to_owned(), archives.fmi2, binaries.fmi2),
        (fmi3_path(out), archives.fmi3, binaries.fmi3),
    ] {
        if list.is_empty() {
            continue;
        }
        for (platform, library) in list {
            let bytes = std::fs::read(&library)
                .with_context(|| format!("cannot read the FMU binary {}", library.display()))?;
            archive.push(Entry {
                path: platform.binary_path(MODEL_IDENTIFIER),
                bytes,
                mode: 0o755,
            });
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        write_fmu(&path, archive).with_context(|| format!("writing {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
