//! `exofmu fmu arm` and `exofmu fmu arm-plant`: the controller FMUs (`exo_arm_controller`) and
//! the plant FMUs (`exo_arm_plant`) of a user's arm, each in FMI 2.0 (`--out X.fmu`) and FMI 3.0
//! (`X-fmi3.fmu`): the arm file and its URDF into `resources/`, the modelDescriptions written for
//! the arm's N, the start values from a scenario or the documented defaults, and the binaries
//! given (by default the one built beside this executable). The archives are deterministic
//! (`fmi_export::package::write_fmu`). The entries come from each FMU's packing code
//! (`exo_arm_controller::package`, `exo_plant_common::arm::package`, both on
//! `exo_arm_common::package`); the plant FMU's crate itself is not linked here, its `fmi2*` and
//! `fmi3*` symbols would clash with the arm controller FMU's.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_arm_common::package::{Archives, ArmFiles, Source};
use exo_arm_common::ArmFmuError;
use fmi_export::package::{platforms_of, write_fmu, Entry, Platform};

use crate::load::load_merged_table;
use crate::models::ModelFile;

/// Which arm FMU a command packs.
#[derive(Debug, Clone, Copy)]
pub enum ArmFmu {
    /// `exofmu fmu arm`: the controller.
    Controller,
    /// `exofmu fmu arm-plant`: the rigid-body plant.
    Plant,
}

impl ArmFmu {
    fn model_identifier(self) -> &'static str {
        match self {
            Self::Controller => exo_arm_controller::MODEL_IDENTIFIER,
            Self::Plant => exo_plant_common::arm::MODEL_IDENTIFIER,
        }
    }

    fn entries(self, files: &ArmFiles<'_>, source: &Source<'_>) -> Result<Archives, ArmFmuError> {
        match self {
            Self::Controller => exo_arm_controller::package::entries(files, source),
            Self::Plant => exo_plant_common::arm::package::entries(files, source),
        }
    }
}

/// The arguments of `exofmu fmu arm` and `exofmu fmu arm-plant`.
#[derive(clap::Args)]
pub struct ArmFmuArgs {
    /// The arm file (`models/arms/*.toml` style; it names its URDF, which must lie beside it).
    #[arg(long)]
    arm: String,
    /// A scenario whose controller (`fmu arm`: gains, observer, variant, torque limits, observer
    /// start) or plant (`fmu arm-plant`: initial state, disturbance, interaction, reference as the
    /// human intent, divergence bounds, plant substeps) the FMU's start values take, so that the
    /// FMU steps as `exofmu run` does.
    #[arg(long)]
    scenario: Option<String>,
    /// PLATFORM=LIBRARY, repeatable: a Rust target triple or an FMI 2.0 folder (linux64, win64,
    /// aarch64-linux: both archives; darwin64, a universal binary: the FMI 2.0 one) or an FMI
    /// 3.0 tuple (x86_64-darwin, ...: the FMI 3.0 one); by default the host's
    /// libexo_arm_controller (libexo_arm_plant) beside this executable (both archives).
    #[arg(long)]
    binary: Vec<String>,
    /// The FMI 2.0 .fmu to write; the FMI 3.0 archive goes beside it as X-fmi3.fmu (each
    /// archive only if a binary has a platform of its version).
    #[arg(long)]
    out: PathBuf,
}

/// Runs `exofmu fmu arm` (`arm-plant`): packs the FMUs and prints their paths.
pub fn run(fmu: ArmFmu, args: &ArmFmuArgs) -> Result<()> {
    let arm = ModelFile::parse(&args.arm).context("--arm")?;
    let scenario = args
        .scenario
        .as_deref()
        .map(ModelFile::parse)
        .transpose()
        .context("--scenario")?;
    for path in pack(fmu, &arm, scenario.as_ref(), &args.binary, &args.out)? {
        println!("{}", path.display());
    }
    Ok(())
}

/// The Rust target of this executable (whose platforms `platforms_of` knows in both versions)
/// and the file name cargo gives the cdylib `id` there.
fn host_binary(id: &str) -> Result<(&'static str, String)> {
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
        "macos" => format!("lib{id}.dylib"),
        "windows" => format!("{id}.dll"),
        _ => format!("lib{id}.so"),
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
/// triple), or the host's library of the FMU `id` beside this executable (`target/release/` after
/// `cargo build --release -p ID`).
fn binaries(id: &str, given: &[String]) -> Result<Binaries> {
    let mut out = Binaries::default();
    if given.is_empty() {
        let (platform, file) = host_binary(id)?;
        let exe = std::env::current_exe().context("locating the exofmu executable")?;
        let path = exe.parent().unwrap_or(Path::new(".")).join(file);
        if !path.is_file() {
            bail!(
                "--binary not given and {} does not exist: build it with `cargo build --release -p {id}` (or `bash fmu/{id}/build.sh`), or give --binary PLATFORM=LIBRARY",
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
fn fmi3_path(out: &Path) -> PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let extension = out
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    out.with_file_name(format!("{stem}-fmi3{extension}"))
}

/// Packs the FMUs `fmu` for the arm file `arm` (and the URDF it names): the FMI 2.0 archive into
/// `out` and the FMI 3.0 one into [`fmi3_path`]`(out)`, each when a binary has a platform of that
/// version; the paths written.
pub fn pack(
    fmu: ArmFmu,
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
    let archives = fmu
        .entries(&files, &source)
        .with_context(|| format!("arm file {arm}"))?;
    let id = fmu.model_identifier();
    let binaries = binaries(id, binary)?;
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
                path: platform.binary_path(id),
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
