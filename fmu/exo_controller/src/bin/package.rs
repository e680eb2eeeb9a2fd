//! Packs `target/fmu/exo_controller.fmu` (FMI 2.0) and `-fmi3.fmu` (FMI 3.0) from the built cdylib:
//! `package-exo-controller OUT_DIR PLATFORM=LIBRARY...`.

use std::process::ExitCode;

use exo_controller::{description, MODEL_IDENTIFIER};

fn main() -> ExitCode {
    fmi_export::package::packager_main(
        MODEL_IDENTIFIER,
        fmi_export::package::Descriptions {
            fmi2: description::model_description(),
            fmi3: description::model_description_fmi3(),
        },
        description::documentation(),
        &[],
    )
}
