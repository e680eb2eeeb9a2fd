//! Packs `target/fmu/exo_plant_paper.fmu` from the built cdylib:
//! `package-exo-plant-paper OUT_DIR PLATFORM=LIBRARY...`.

use std::process::ExitCode;

fn main() -> ExitCode {
    fmi_export::package::packager_main(
        exo_plant_paper::MODEL_IDENTIFIER,
        exo_plant_paper::model_description(),
        exo_plant_paper::documentation(),
        &[],
    )
}
