//! Where the Modelica Reference FMUs are: `$EXO_REFERENCE_FMUS`, else `../shared/reference-fmus`
//! beside the repository, else `/work/shared/reference-fmus`. A missing folder fails the test
//! (it is never skipped silently).

use std::path::PathBuf;

/// The Reference FMUs that support Co-Simulation in both versions (StateSpace is 3.0 only as
/// an array model but exists in both).
#[allow(dead_code)]
pub const CO_SIMULATION_MODELS: &[&str] = &[
    "BouncingBall",
    "Dahlquist",
    "Feedthrough",
    "Stair",
    "VanDerPol",
    "StateSpace",
];

/// The folder holding `fmi2/`, `fmi3/`, ….
pub fn folder() -> PathBuf {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let candidates = [
        std::env::var_os("EXO_REFERENCE_FMUS").map(PathBuf::from),
        Some(repo.join("../shared/reference-fmus")),
        Some(PathBuf::from("/work/shared/reference-fmus")),
    ];
    candidates
        .into_iter()
        .flatten()
        .find(|p| p.join("fmi3").is_dir())
        .unwrap_or_else(|| {
            panic!("no Reference FMUs: set EXO_REFERENCE_FMUS to the folder with fmi2/ and fmi3/")
        })
}

/// `<folder>/<version>/<model>.fmu`.
pub fn fmu(version: &str, model: &str) -> PathBuf {
    folder().join(version).join(format!("{model}.fmu"))
}
