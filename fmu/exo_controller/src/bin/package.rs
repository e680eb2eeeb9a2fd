//! Packs `target/fmu/exo_controller.fmu` from the built cdylib:
//! `package-exo-controller OUT_DIR PLATFORM=LIBRARY...`.

use std::process::ExitCode;

use exo_controller::{description, MODEL_IDENTIFIER};

fn main() -> ExitCode {
    fmi_export::package::packager_main(
        MODEL_IDENTIFIER,
        description::model_description(),
        description::documentation(),
        &[],
    )
}
