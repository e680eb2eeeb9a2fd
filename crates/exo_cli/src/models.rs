//! The files of `models/` compiled into the binary, and where a model file comes from.
//!
//! `exofmu` runs from any folder and after `cargo install`: its default scenarios, constant sets,
//! arm files, URDF and campaigns are these copies. A file is either on disk (a path given on the
//! command line, relative to the current folder) or embedded (`embedded:models/...`); a path written
//! inside a file (`base = ...`, the constant files, the URDF, a campaign's scenario) is relative to
//! the folder of that file, on disk or in the embedded tree.

use std::path::{Component, Path, PathBuf};

use anyhow::{bail, Context, Result};

/// What an embedded file's name starts with on the command line and inside files.
pub const EMBEDDED_PREFIX: &str = "embedded:";

macro_rules! embed {
    ($($path:literal),* $(,)?) => {
        &[$(($path, include_str!(concat!("../../../", $path)))),*]
    };
}

/// Every embedded file: (path below the repository root, text). `tests` checks that this is
/// exactly the `models/` folder, byte for byte.
pub const FILES: &[(&str, &str)] = embed!(
    "models/arms/panda.toml",
    "models/arms/panda.urdf",
    "models/arms/planar-2link.toml",
    "models/arms/planar-2link.urdf",
    "models/arms/puma560-5dof-armstrong.toml",
    "models/arms/puma560-5dof-paper.toml",
    "models/arms/puma560-5dof.urdf",
    "models/campaigns/ci-small.toml",
    "models/campaigns/fixed-time-sweep.toml",
    "models/campaigns/practical-sweep.toml",
    "models/campaigns/practical.toml",
    "models/campaigns/robustness.toml",
    "models/campaigns/throughput-10k.toml",
    "models/constants/armstrong.toml",
    "models/constants/paper.toml",
    "models/scenarios/4.1-fixed-time-tracking.toml",
    "models/scenarios/4.1-torque-limited.toml",
    "models/scenarios/4.2-observer-comparison.toml",
    "models/scenarios/4.2b-ftdo-in-the-loop.toml",
    "models/scenarios/own-arm-panda.toml",
    "models/scenarios/own-arm-planar-2link.toml",
    "models/scenarios/urdf-puma560-4.1.toml",
);

/// The folder of the scenarios `reproduce` runs by default.
pub const SCENARIO_DIR: &str = "models/scenarios";

/// The arm file of the rigid-body and Rapier plants by default.
pub const DEFAULT_ARM: &str = "embedded:models/arms/puma560-5dof-paper.toml";

/// A model file: on disk, or one of [`FILES`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelFile {
    /// A file on disk.
    Disk(PathBuf),
    /// An embedded file, by its path below the repository root (`models/...`).
    Embedded(&'static str),
}

impl std::fmt::Display for ModelFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Disk(p) => write!(f, "{}", p.display()),
            Self::Embedded(p) => write!(f, "{EMBEDDED_PREFIX}{p}"),
        }
    }
}

/// `a/b/../c` → `a/c`, without touching the file system; `None` if it climbs above its root.
fn normalize(path: &Path) -> Option<String> {
    let mut parts: Vec<&str> = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(p) => parts.push(p.to_str()?),
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::CurDir => {}
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.join("/"))
}

impl ModelFile {
    /// A command-line argument: `embedded:models/...` or a path (relative to the current folder).
    pub fn parse(text: &str) -> Result<Self> {
        match text.strip_prefix(EMBEDDED_PREFIX) {
            Some(name) => Self::embedded(name),
            None => Ok(Self::Disk(PathBuf::from(text))),
        }
    }

    /// The embedded file `name` (`models/...`, `./` and `..` allowed).
    pub fn embedded(name: &str) -> Result<Self> {
        let normal = normalize(Path::new(name));
        match FILES
            .iter()
            .find(|(path, _)| normal.as_deref() == Some(*path))
        {
            Some((path, _)) => Ok(Self::Embedded(path)),
            None => bail!(
                "`{EMBEDDED_PREFIX}{name}` is not an embedded file (`exofmu scenarios list` lists them)"
            ),
        }
    }

    /// The file's text.
    pub fn read(&self) -> Result<String> {
        match self {
            Self::Disk(p) => {
                std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))
            }
            Self::Embedded(name) => Ok(FILES
                .iter()
                .find(|(path, _)| path == name)
                .map(|(_, text)| (*text).to_owned())
                .unwrap_or_default()),
        }
    }

    /// A path written inside this file, resolved against this file's folder (an absolute path and
    /// an `embedded:` name stand for themselves).
    pub fn resolve(&self, written: &str) -> Result<Self> {
        if written.starts_with(EMBEDDED_PREFIX) {
            return Self::parse(written);
        }
        match self {
            Self::Disk(p) => Ok(Self::Disk(
                p.parent().unwrap_or(Path::new(".")).join(written),
            )),
            Self::Embedded(name) => {
                let dir = Path::new(name).parent().unwrap_or(Path::new(""));
                Self::embedded(&dir.join(written).to_string_lossy())
            }
        }
    }

    /// The file name without its folder.
    pub fn file_name(&self) -> String {
        match self {
            Self::Disk(p) => p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            Self::Embedded(name) => name.rsplit('/').next().unwrap_or(name).to_owned(),
        }
    }
}

/// The embedded scenarios, sorted by name (what `reproduce` runs without `--scenario`).
pub fn default_scenarios() -> Vec<ModelFile> {
    FILES
        .iter()
        .filter(|(path, text)| {
            path.strip_prefix(SCENARIO_DIR)
                .is_some_and(|rest| rest.starts_with('/') && rest.ends_with(".toml"))
                && !names_an_arm_file(text)
        })
        .map(|(path, _)| ModelFile::Embedded(path))
        .collect()
}

/// Whether a scenario's `[model]` names an arm file (a URDF scenario, run by `exofmu run`, not by
/// `reproduce`). Text that is not TOML counts as not naming one (its loader reports the error).
pub fn names_an_arm_file(text: &str) -> bool {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return false;
    };
    table
        .get("model")
        .and_then(|m| m.as_table())
        .is_some_and(|m| m.contains_key("nominal_arm_file") || m.contains_key("plant_arm_file"))
}

/// The embedded file `name` names: its path (`models/...`, with or without `embedded:` and
/// `models/`), its file name, its file name without `.toml`, or a scenario's id.
pub fn find(name: &str) -> Result<ModelFile> {
    let bare = name.strip_prefix(EMBEDDED_PREFIX).unwrap_or(name);
    let matches: Vec<&'static str> = FILES
        .iter()
        .map(|(path, _)| *path)
        .filter(|path| {
            let file = path.rsplit('/').next().unwrap_or(path);
            *path == bare
                || path.strip_prefix("models/") == Some(bare)
                || file == bare
                || file.strip_suffix(".toml") == Some(bare)
        })
        .collect();
    let by_id: Vec<&'static str> = default_scenarios()
        .iter()
        .filter_map(|f| match f {
            ModelFile::Embedded(path) => {
                (scenario_header(f).map(|(id, _)| id) == Some(bare.to_owned())).then_some(*path)
            }
            ModelFile::Disk(_) => None,
        })
        .collect();
    match (matches.as_slice(), by_id.as_slice()) {
        ([one], _) | ([], [one]) => Ok(ModelFile::Embedded(one)),
        ([], []) => bail!("`{name}` names no embedded file (`exofmu scenarios list` lists them)"),
        (many, _) if !many.is_empty() => {
            bail!("`{name}` names several embedded files: {}", many.join(", "))
        }
        (_, many) => bail!("`{name}` names several embedded files: {}", many.join(", ")),
    }
}

/// A scenario file's `id` and `title` (without following `base`: both are set in every file).
fn scenario_header(file: &ModelFile) -> Option<(String, String)> {
    let table: toml::Table = toml::from_str(&file.read().ok()?).ok()?;
    let get = |k: &str| {
        table
            .get(k)
            .and_then(toml::Value::as_str)
            .map(str::to_owned)
    };
    Some((get("id")?, get("title").unwrap_or_default()))
}

/// `exofmu scenarios list`: every embedded file, scenarios with their id and title.
pub fn listing() -> String {
    let mut text = String::new();
    for (path, _) in FILES {
        let file = ModelFile::Embedded(path);
        match path
            .starts_with(SCENARIO_DIR)
            .then(|| scenario_header(&file))
            .flatten()
        {
            Some((id, title)) => text.push_str(&format!("{file}  (scenario {id}: {title})\n")),
            None => text.push_str(&format!("{file}\n")),
        }
    }
    text
}

/// Every file a model file needs (itself, its `base` chain, constant files, URDF, a campaign's
/// scenario and arm), each once, in the order found.
pub fn closure(file: &ModelFile) -> Result<Vec<ModelFile>> {
    let mut found = vec![file.clone()];
    let mut next = 0;
    while next < found.len() {
        let current = found[next].clone();
        next += 1;
        let name = current.file_name();
        if !name.ends_with(".toml") {
            continue;
        }
        let table: toml::Table =
            toml::from_str(&current.read()?).with_context(|| format!("{current}: invalid TOML"))?;
        let mut written = Vec::new();
        for key in ["base", "base_scenario", "rigid_arm", "urdf"] {
            if let Some(toml::Value::String(p)) = table.get(key) {
                written.push(p.clone());
            }
        }
        if let Some(toml::Value::Table(model)) = table.get("model") {
            for key in ["plant_constants", "nominal_constants"] {
                if let Some(toml::Value::String(p)) = model.get(key) {
                    written.push(p.clone());
                }
            }
        }
        for w in written {
            let f = current
                .resolve(&w)
                .with_context(|| format!("{current}: `{w}`"))?;
            if !found.contains(&f) {
                found.push(f);
            }
        }
    }
    Ok(found)
}

/// Writes the embedded `file` and everything it needs into `out`, keeping the layout below
/// `models/` (so the relative paths inside still hold); returns the paths written. Refuses to
/// overwrite unless `force`.
pub fn write_out(file: &ModelFile, out: &Path, force: bool) -> Result<Vec<PathBuf>> {
    let files = closure(file)?;
    let mut targets = Vec::new();
    for f in &files {
        let ModelFile::Embedded(name) = f else {
            bail!("{f} is not an embedded file");
        };
        let below = name.strip_prefix("models/").unwrap_or(name);
        let target = out.join(below);
        if target.exists() && !force {
            bail!("{} exists (pass --force to overwrite it)", target.display());
        }
        targets.push((target, f.read()?));
    }
    let mut written = Vec::new();
    for (target, text) in targets {
        if let Some(dir) = target.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(&target, text).with_context(|| format!("writing {}", target.display()))?;
        written.push(target);
    }
    Ok(written)
}

/// The arm file and the URDF it names, as one description.
pub fn load_arm(file: &ModelFile) -> Result<exo_rigid::ArmDescription> {
    let shown = file.to_string();
    let options = exo_rigid::ArmFile::from_toml_str(&file.read()?, &shown)?;
    let urdf = file
        .resolve(&options.urdf)
        .with_context(|| format!("arm file {shown}: key `urdf`"))?;
    let text = urdf
        .read()
        .with_context(|| format!("arm file {shown}: key `urdf`"))?;
    Ok(exo_rigid::ArmDescription::from_urdf_str(
        &text,
        &urdf.to_string(),
        &options,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded table is the `models/` folder: every file, byte for byte.
    #[test]
    fn embedded_files_are_the_models_folder() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut on_disk = Vec::new();
        for dir in ["arms", "campaigns", "constants", "scenarios"] {
            for e in std::fs::read_dir(root.join("models").join(dir)).expect("models folder") {
                let name = e.expect("entry").file_name().to_string_lossy().into_owned();
                on_disk.push(format!("models/{dir}/{name}"));
            }
        }
        on_disk.sort();
        let embedded: Vec<String> = FILES.iter().map(|(p, _)| (*p).to_owned()).collect();
        assert_eq!(embedded, on_disk);
        for (path, text) in FILES {
            assert_eq!(
                std::fs::read_to_string(root.join(path)).expect("readable"),
                *text,
                "{path}"
            );
        }
    }

    #[test]
    fn paths_resolve_against_the_file_that_writes_them() {
        let sc = ModelFile::parse("embedded:models/scenarios/4.1-torque-limited.toml")
            .expect("embedded");
        assert_eq!(
            sc.resolve("../constants/paper.toml").expect("resolves"),
            ModelFile::Embedded("models/constants/paper.toml")
        );
        assert!(sc.resolve("../../../etc/passwd").is_err());
        let disk = ModelFile::parse("some/dir/x.toml").expect("disk");
        assert_eq!(
            disk.resolve("../c.toml").expect("disk"),
            ModelFile::Disk(PathBuf::from("some/dir/../c.toml"))
        );
        assert_eq!(
            disk.resolve("embedded:models/constants/paper.toml")
                .expect("embedded"),
            ModelFile::Embedded("models/constants/paper.toml")
        );
        let names: Vec<String> = closure(&sc)
            .expect("closure")
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            names,
            [
                "embedded:models/scenarios/4.1-torque-limited.toml",
                "embedded:models/scenarios/4.1-fixed-time-tracking.toml",
                "embedded:models/constants/paper.toml",
            ]
        );
    }
}
