//! Runs one Co-Simulation FMU (FMI 2.0 or 3.0) alone through the generic master and writes
//! every output at every communication point, `start + k·step`, as CSV (`time,<model>.<output>`,
//! FMI 3.0 arrays one column per element, `<model>.y[1]` …). The Reference-FMU comparison
//! (tests/reference/compare.py) runs it next to fmpy.
//!
//! ```text
//! cargo run --release -p cosim_master --example run_fmu -- FMU STEP_S STOP_S OUT_CSV [START_S]
//! ```

use std::error::Error;
use std::path::Path;

use cosim_master::system::{Component, SystemSpec};

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [fmu, step, stop, out, rest @ ..] = args.as_slice() else {
        return Err("usage: run_fmu FMU STEP_S STOP_S OUT_CSV [START_S]".into());
    };
    let fmu = Path::new(fmu);
    let number = |what: &str, text: &str| {
        text.parse::<f64>()
            .map_err(|e| format!("{what} `{text}`: {e}"))
    };
    let name = fmu
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or("the FMU path has no file name")?;
    let spec = SystemSpec {
        name: name.to_owned(),
        components: vec![Component {
            name: name.to_owned(),
            source: fmu
                .file_name()
                .and_then(|s| s.to_str())
                .ok_or("the FMU path has no file name")?
                .to_owned(),
            start_values: Vec::new(),
        }],
        connections: Vec::new(),
        step_s: number("STEP_S", step)?,
        start_s: rest.first().map_or(Ok(0.0), |s| number("START_S", s))?,
        stop_s: number("STOP_S", stop)?,
    };
    let dir = fmu.parent().unwrap_or(Path::new("."));
    let summary = cosim_master::master::run(&spec, dir, Path::new(out))?;
    eprintln!(
        "{}: {} steps, {} columns",
        name,
        summary.steps,
        summary.columns.len()
    );
    Ok(())
}
