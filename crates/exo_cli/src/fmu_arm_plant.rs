//! `exofmu fmu arm-plant`: the plant FMU of a user's arm (`exo_arm_plant`): the arm file and its
//! URDF into `resources/`, the modelDescription written for the arm's N, the start values from a
//! scenario's plant (or the table's defaults), and the binaries given (by default the one built
//! beside this executable). The archive is deterministic (`fmi_export::package::write_fmu`). The
//! entries come from `exo_plant_common::arm::package`: the FMU crate itself cannot be linked
//! here, its `fmi2*` symbols would clash with the arm controller FMU's.
//!
//! The binary lookup is written for any model identifier ([`binaries_of`]); `fmu_arm.rs` has its
//! own for the controller, to fold into this one.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_plant_common::arm::package::{entries, ArmFiles, Source};
use exo_plant_common::arm::MODEL_IDENTIFIER;
use fmi_export::package::{write_fmu, Entry, Platform};

use crate::load::load_merged_table;
use crate::models::ModelFile;

/// The arguments of `exofmu fmu arm-plant`.
#[derive(clap::Args)]
pub struct ArmPlantArgs {
    /// The arm file (`models/arms/*.toml` style; it names its URDF, which must lie beside it).
    #[arg(long)]
    arm: String,
    /// A scenario whose plant (initial state, disturbance, interaction, reference as the human
    /// intent, divergence bounds, plant substeps) the FMU's start values take, so that the FMU
    /// steps as `exofmu run --plant rigid`'s plant.
    #[arg(long)]
    scenario: Option<String>,
    /// PLATFORM=LIBRARY (an FMI 2.0 folder or a Rust target triple), repeatable; by default the
    /// host's libexo_arm_plant beside this executable.
    #[arg(long)]
    binary: Vec<String>,
    /// The .fmu to write.
    #[arg(long)]
    out: PathBuf,
}

/// Runs the command: packs the FMU and prints its path.
pub fn run(args: &ArmPlantArgs) -> Result<()> {
    let arm = ModelFile::parse(&args.arm).context("--arm")?;
    let scenario = args
        .scenario
        .as_deref()
        .map(ModelFile::parse)
        .transpose()
        .context("--scenario")?;
    pack(&arm, scenario.as_ref(), &args.binary, &args.out)?;
    println!("{}", args.out.display());
    Ok(())
}

/// The library file name cargo gives the cdylib `id` on this executable's platform, and the FMI
/// 2.0 platform.
fn host_library(id: &str) -> Result<(Platform, String)> {
    use std::env::consts::{ARCH, OS};
    let (folder, prefix, suffix) = match (ARCH, OS) {
        ("x86_64", "linux") => ("linux64", "lib", "so"),
        ("aarch64", "linux") => ("aarch64-linux", "lib", "so"),
        ("x86_64" | "aarch64", "macos") => ("darwin64", "lib", "dylib"),
        ("x86_64", "windows") => ("win64", "", "dll"),
        _ => bail!("no FMU platform for {ARCH}-{OS}: give --binary PLATFORM=LIBRARY"),
    };
    let platform = Platform::of_folder(folder).context("the platform table lists the host")?;
    Ok((platform, format!("{prefix}{id}.{suffix}")))
}

/// The binaries of the FMU `id`: each `PLATFORM=LIBRARY` of `given` (an FMI 2.0 folder or a Rust
/// target triple, each platform once), or none given: the host's library beside this executable.
pub fn binaries_of(id: &str, given: &[String]) -> Result<Vec<(Platform, PathBuf)>> {
    if given.is_empty() {
        let (platform, file) = host_library(id)?;
        let exe = std::env::current_exe().context("locating the exofmu executable")?;
        let library = exe.parent().unwrap_or(Path::new(".")).join(file);
        if !library.is_file() {
            bail!(
                "--binary not given and {} does not exist: build it with `cargo build --release -p {id}` (or `bash fmu/{id}/build.sh`), or give --binary PLATFORM=LIBRARY",
                library.display()
            );
        }
        return Ok(vec![(platform, library)]);
    }
    let mut chosen: Vec<(Platform, PathBuf)> = Vec::with_capacity(given.len());
    for pair in given {
        let (name, library) = pair
            .split_once('=')
            .with_context(|| format!("--binary `{pair}` is not PLATFORM=LIBRARY"))?;
        let Some(platform) = Platform::of_folder(name).or_else(|| Platform::of_target(name)) else {
            bail!("--binary `{pair}`: unknown FMI 2.0 platform or target `{name}`");
        };
        if chosen.iter().any(|(p, _)| *p == platform) {
            bail!(
                "--binary `{pair}`: platform `{}` given twice",
                platform.folder
            );
        }
        chosen.push((platform, PathBuf::from(library)));
    }
    Ok(chosen)
}

/// Packs the plant FMU for the arm file `arm` (and the URDF it names) into `out`.
pub fn pack(
    arm: &ModelFile,
    scenario: Option<&ModelFile>,
    binary: &[String],
    out: &Path,
) -> Result<()> {
    let arm_text = arm.read()?;
    let options = exo_rigid::ArmFile::from_toml_str(&arm_text, &arm.to_string())?;
    let urdf_text = arm
        .resolve(&options.urdf)?
        .read()
        .with_context(|| format!("the URDF of the arm file {arm}"))?;
    let scenario_name = scenario.map(ToString::to_string);
    let source = match (scenario, scenario_name.as_deref()) {
        (Some(file), Some(name)) => Source::Scenario {
            name,
            table: load_merged_table(file)?,
        },
        _ => Source::Defaults,
    };
    let arm_name = arm.file_name();
    let files = ArmFiles {
        arm_file_name: &arm_name,
        arm_file_text: &arm_text,
        urdf_text: &urdf_text,
    };
    let mut archive = entries(&files, &source).with_context(|| format!("arm file {arm}"))?;
    for (platform, library) in binaries_of(MODEL_IDENTIFIER, binary)? {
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
    write_fmu(out, archive).with_context(|| format!("writing {}", out.display()))
}
