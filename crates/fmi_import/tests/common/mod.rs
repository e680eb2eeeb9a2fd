//! Shared by the integration tests: the controller FMU, archive rewriting, the native loop.

#![allow(dead_code, clippy::unwrap_used)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

/// The controller's communication step = its control period (scenario 4.1).
pub const DT: f64 = 1.25e-4;

/// `target/fmu/exo_controller.fmu`; a missing file fails the test with the command to run.
pub fn controller_fmu() -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu/exo_controller.fmu");
    assert!(
        path.is_file(),
        "{} is missing: run `bash fmu/exo_controller/build.sh` before `cargo test -p fmi_import` \
         (the project's test command does)",
        path.display()
    );
    path
}

/// The entries of a zip archive, in order: (name, bytes).
pub fn entries(archive: &Path) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut entry = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            (entry.name().to_owned(), bytes)
        })
        .collect()
}

/// Writes `entries` as a new zip archive at `path` (deflated).
pub fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = SimpleFileOptions::default();
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// A copy of the controller FMU at `dir/name`, with `edit` applied to the entry list.
pub fn edited_controller(
    dir: &Path,
    name: &str,
    edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>),
) -> PathBuf {
    let mut list = entries(&controller_fmu());
    edit(&mut list);
    let path = dir.join(name);
    write_zip(&path, &list);
    path
}

/// The entry named `name` in `list`.
pub fn entry_mut<'a>(list: &'a mut [(String, Vec<u8>)], name: &str) -> &'a mut Vec<u8> {
    &mut list
        .iter_mut()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no entry {name}"))
        .1
}

/// The native closed loop of scenario 4.1 (what the FMU's defaults equal) for `duration_s`.
pub fn native_run(duration_s: f64) -> exo_sim::Recording {
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(format!(
        "{root}/models/scenarios/4.1-fixed-time-tracking.toml"
    ))
    .unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(duration_s));
    let scenario = exo_sim::Scenario::from_table(table).unwrap();
    assert_eq!(scenario.simulation.control_period_s, DT);
    let k = exo_model::PaperConstants::from_toml_str(
        &std::fs::read_to_string(format!("{root}/models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    scenario.build(&k, &k).unwrap().run().unwrap()
}
