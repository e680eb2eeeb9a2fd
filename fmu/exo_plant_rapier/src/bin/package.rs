//! Packs `target/fmu/exo_plant_rapier.fmu` (FMI 2.0) and `-fmi3.fmu` (FMI 3.0) from the built cdylib, with the arm files of
//! `models/arms/` in `resources/`:
//! `package-exo-plant-rapier OUT_DIR PLATFORM=LIBRARY...`.

use std::path::PathBuf;
use std::process::ExitCode;

use exo_plant_rapier::{ARM_FILE, URDF_FILE};

fn main() -> ExitCode {
    let arms = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/arms"));
    let (arm, urdf) = (arms.join(ARM_FILE), arms.join(URDF_FILE));
    fmi_export::package::packager_main(
        exo_plant_rapier::MODEL_IDENTIFIER,
        fmi_export::package::Descriptions {
            fmi2: exo_plant_rapier::model_description(),
            fmi3: exo_plant_rapier::model_description_fmi3(),
        },
        exo_plant_rapier::documentation(),
        &[
            (&format!("resources/{ARM_FILE}"), &arm),
            (&format!("resources/{URDF_FILE}"), &urdf),
        ],
    )
}
