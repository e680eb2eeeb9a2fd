//! Loading the repository's scenario and constant files for the tests.

#![allow(dead_code, clippy::unwrap_used)]

use exo_model::PaperConstants;
use exo_sim::{merge_toml, Scenario};

pub fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

pub fn paper_constants() -> PaperConstants {
    PaperConstants::from_toml_str(
        &std::fs::read_to_string(repo("models/constants/paper.toml")).unwrap(),
    )
    .unwrap()
}

/// The 4.1 scenario as a TOML table, with `overrides` (TOML text) merged on top.
pub fn scenario_41_with(overrides: &str) -> Result<Scenario, exo_sim::SimError> {
    let text =
        std::fs::read_to_string(repo("models/scenarios/4.1-fixed-time-tracking.toml")).unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    merge_toml(&mut table, toml::from_str(overrides).unwrap());
    Scenario::from_table(table)
}
