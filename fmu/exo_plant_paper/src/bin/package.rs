//! Packs `target/fmu/exo_plant_paper.fmu` (FMI 2.0) and `-fmi3.fmu` (FMI 3.0) from the built cdylib:
//! `package-exo-plant-paper OUT_DIR PLATFORM=LIBRARY...`.

use std::process::ExitCode;

fn main() -> ExitCode {
    fmi_export::package::packager_main(
        exo_plant_paper::MODEL_IDENTIFIER,
        fmi_export::package::Descriptions {
            fmi2: exo_plant_paper::model_description(),
            fmi3: exo_plant_paper::model_description_fmi3(),
        },
        exo_plant_paper::documentation(),
        &[],
    )
}
