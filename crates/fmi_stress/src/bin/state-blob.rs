//! `state-blob save FMU_NAME BLOB TRACE`: runs `target/fmu/FMU_NAME.fmu` to the split, writes
//! its serialized FMU state to BLOB, runs on and writes the outputs' bits to TRACE.
//! `state-blob restore FMU_NAME BLOB TRACE`: a fresh instance restored from BLOB, run over the
//! same steps; writes TRACE. `tests/fmu_states.rs` runs both in separate processes and compares.

use std::process::ExitCode;

use fmi_import::Fmu;
use fmi_stress::{built_fmu, states};

fn run(mode: &str, name: &str, blob: &str, trace: &str) -> Result<(), String> {
    let fmu = Fmu::from_file(built_fmu(name)).map_err(|e| fmi_stress::error_chain(&e))?;
    let steps = match mode {
        "save" => {
            let (bytes, steps) = states::save(&fmu).map_err(|e| fmi_stress::error_chain(&e))?;
            std::fs::write(blob, bytes).map_err(|e| format!("writing {blob}: {e}"))?;
            steps
        }
        "restore" => {
            let bytes = std::fs::read(blob).map_err(|e| format!("reading {blob}: {e}"))?;
            states::restore(&fmu, &bytes).map_err(|e| fmi_stress::error_chain(&e))?
        }
        other => return Err(format!("mode {other:?} is neither save nor restore")),
    };
    std::fs::write(trace, states::trace_bytes(&steps)).map_err(|e| format!("writing {trace}: {e}"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mode, name, blob, trace] = args.as_slice() else {
        eprintln!("usage: state-blob save|restore FMU_NAME BLOB TRACE");
        return ExitCode::from(2);
    };
    match run(mode, name, blob, trace) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("state-blob {mode} {name}: {e}");
            ExitCode::FAILURE
        }
    }
}
