//! Reading scenario and constant files: the only place where paths are resolved.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_model::PaperConstants;
use exo_sim::{merge_toml, Scenario};

/// A parsed scenario with its constant sets.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The scenario.
    pub scenario: Scenario,
    /// Constants of the simulated arm.
    pub plant_constants: PaperConstants,
    /// Constants of the controller's nominal model.
    pub nominal_constants: PaperConstants,
}

const MAX_BASE_DEPTH: usize = 8;

/// Makes the constant paths of one file absolute, so that they stay relative to the file that
/// wrote them when tables are merged.
fn anchor_paths(table: &mut toml::Table, dir: &Path) {
    if let Some(toml::Value::Table(model)) = table.get_mut("model") {
        for key in ["plant_constants", "nominal_constants"] {
            if let Some(toml::Value::String(p)) = model.get_mut(key) {
                *p = dir.join(&*p).to_string_lossy().into_owned();
            }
        }
    }
}

fn load_table(path: &Path, depth: usize) -> Result<toml::Table> {
    if depth > MAX_BASE_DEPTH {
        bail!(
            "{}: `base` chain deeper than {MAX_BASE_DEPTH} files (a cycle?)",
            path.display()
        );
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scenario file {}", path.display()))?;
    let mut table: toml::Table = toml::from_str(&text)
        .with_context(|| format!("scenario file {}: invalid TOML", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    anchor_paths(&mut table, dir);
    match table.get("base") {
        None => Ok(table),
        Some(toml::Value::String(base)) => {
            let base_path = dir.join(base);
            let mut merged = load_table(&base_path, depth + 1)
                .with_context(|| format!("scenario file {}: key `base`", path.display()))?;
            merge_toml(&mut merged, table);
            Ok(merged)
        }
        Some(other) => bail!(
            "scenario file {}: key `base` must be a file name (string), found {}",
            path.display(),
            other.type_str()
        ),
    }
}

fn load_constants(path: &str, key: &str, scenario: &Path) -> Result<PaperConstants> {
    let text = std::fs::read_to_string(path).with_context(|| {
        format!(
            "scenario file {}: key `model.{key}`: cannot read {path}",
            scenario.display()
        )
    })?;
    PaperConstants::from_toml_str(&text).with_context(|| format!("constant file {path}"))
}

/// A scenario file as one TOML table: its `base` chain merged, constant paths made absolute.
pub fn load_merged_table(path: &Path) -> Result<toml::Table> {
    load_table(path, 0)
}

/// Reads a scenario file (following `base`), validates it and loads its constant sets.
pub fn load_scenario(path: &Path) -> Result<LoadedScenario> {
    let table = load_table(path, 0)?;
    let scenario =
        Scenario::from_table(table).with_context(|| format!("scenario file {}", path.display()))?;
    let plant_constants = load_constants(&scenario.model.plant_constants, "plant_constants", path)?;
    let nominal_constants =
        load_constants(&scenario.model.nominal_constants, "nominal_constants", path)?;
    // Build once to check the gains and observer tables, so that a bad file fails before any run.
    scenario
        .build(&plant_constants, &nominal_constants)
        .with_context(|| format!("scenario file {}", path.display()))?;
    Ok(LoadedScenario {
        path: path.to_owned(),
        scenario,
        plant_constants,
        nominal_constants,
    })
}

/// Every `*.toml` scenario in `dir`, sorted by file name.
pub fn scenario_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list scenario folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("no *.toml scenario files in {}", dir.display());
    }
    Ok(files)
}
