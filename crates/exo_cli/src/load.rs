//! Reading scenario and constant files: the only place where paths are resolved.

use anyhow::{bail, Context, Result};
use exo_model::PaperConstants;
use exo_sim::{merge_toml, Scenario};

use crate::models::ModelFile;

/// A parsed scenario with its constant sets.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The file it came from.
    pub path: ModelFile,
    /// The scenario.
    pub scenario: Scenario,
    /// Constants of the simulated arm.
    pub plant_constants: PaperConstants,
    /// Constants of the controller's nominal model.
    pub nominal_constants: PaperConstants,
}

const MAX_BASE_DEPTH: usize = 8;

/// Makes the model paths (constant and arm files) of one file independent of it (resolved against its folder, written
/// as a path or an `embedded:` name), so that they stay relative to the file that wrote them when
/// tables are merged.
fn anchor_paths(table: &mut toml::Table, file: &ModelFile) -> Result<()> {
    if let Some(toml::Value::Table(model)) = table.get_mut("model") {
        for key in [
            "plant_constants",
            "nominal_constants",
            "plant_arm_file",
            "nominal_arm_file",
        ] {
            if let Some(toml::Value::String(p)) = model.get_mut(key) {
                let resolved = file
                    .resolve(p)
                    .with_context(|| format!("scenario file {file}: key `model.{key}`"))?;
                *p = resolved.to_string();
            }
        }
    }
    Ok(())
}

fn load_table(file: &ModelFile, depth: usize) -> Result<toml::Table> {
    if depth > MAX_BASE_DEPTH {
        bail!("{file}: `base` chain deeper than {MAX_BASE_DEPTH} files (a cycle?)");
    }
    let text = file.read()?;
    let mut table: toml::Table =
        toml::from_str(&text).with_context(|| format!("scenario file {file}: invalid TOML"))?;
    anchor_paths(&mut table, file)?;
    match table.get("base") {
        None => Ok(table),
        Some(toml::Value::String(base)) => {
            let context = || format!("scenario file {file}: key `base`");
            let base_file = file.resolve(base).with_context(context)?;
            let mut merged = load_table(&base_file, depth + 1).with_context(context)?;
            merge_toml(&mut merged, table);
            Ok(merged)
        }
        Some(other) => bail!(
            "scenario file {file}: key `base` must be a file name (string), found {}",
            other.type_str()
        ),
    }
}

pub(crate) fn load_constants(
    path: &str,
    key: &str,
    scenario: &ModelFile,
) -> Result<PaperConstants> {
    let file = ModelFile::parse(path)?;
    let text = file
        .read()
        .with_context(|| format!("scenario file {scenario}: key `model.{key}`"))?;
    PaperConstants::from_toml_str(&text).with_context(|| format!("constant file {file}"))
}

/// A scenario file as one TOML table: its `base` chain merged, constant paths made absolute.
pub fn load_merged_table(file: &ModelFile) -> Result<toml::Table> {
    load_table(file, 0)
}

/// Reads a scenario file (following `base`), validates it and loads its constant sets.
pub fn load_scenario(file: &ModelFile) -> Result<LoadedScenario> {
    let table = load_table(file, 0)?;
    let scenario = Scenario::from_table(table).with_context(|| format!("scenario file {file}"))?;
    let context = || format!("scenario file {file}");
    let plant_file = scenario
        .model
        .plant_constants_file()
        .with_context(context)?;
    let nominal_file = scenario
        .model
        .nominal_constants_file()
        .with_context(context)?;
    let plant_constants = load_constants(plant_file, "plant_constants", file)?;
    let nominal_constants = load_constants(nominal_file, "nominal_constants", file)?;
    // Build once to check the gains and observer tables, so that a bad file fails before any run.
    scenario
        .build(&plant_constants, &nominal_constants)
        .with_context(|| format!("scenario file {file}"))?;
    Ok(LoadedScenario {
        path: file.clone(),
        scenario,
        plant_constants,
        nominal_constants,
    })
}

/// Every `*.toml` scenario in `dir`, sorted by file name.
pub fn scenario_files(dir: &std::path::Path) -> Result<Vec<ModelFile>> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list scenario folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        // URDF scenarios run with `exofmu run`; a file that cannot be read is kept for its error.
        .filter(|p| {
            std::fs::read_to_string(p).map_or(true, |t| !crate::models::names_an_arm_file(&t))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("no *.toml scenario files in {}", dir.display());
    }
    Ok(files.into_iter().map(ModelFile::Disk).collect())
}
