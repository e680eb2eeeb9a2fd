//! Packs `target/fmu/exo_controller.fmu` from the built cdylib:
//! `package-exo-controller <path to libexo_controller.so> <output folder>`.

use std::path::PathBuf;
use std::process::ExitCode;

use exo_controller::{description, MODEL_IDENTIFIER};
use fmi2_export::package::{write_fmu, Entry};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let (Some(library), Some(out_dir)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: package-exo-controller <libexo_controller.so> <output folder>");
        return ExitCode::FAILURE;
    };
    let binary = match std::fs::read(library) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: cannot read the FMU binary {library}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let out = PathBuf::from(out_dir).join(format!("{MODEL_IDENTIFIER}.fmu"));
    let entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            bytes: description::model_description().into_bytes(),
            mode: 0o644,
        },
        Entry {
            path: format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
            bytes: binary,
            mode: 0o755,
        },
        Entry {
            path: "documentation/index.html".into(),
            bytes: description::documentation().into_bytes(),
            mode: 0o644,
        },
    ];
    if let Err(e) = std::fs::create_dir_all(out_dir).and_then(|()| write_fmu(&out, entries)) {
        eprintln!("error: writing {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    println!("{}", out.display());
    ExitCode::SUCCESS
}
