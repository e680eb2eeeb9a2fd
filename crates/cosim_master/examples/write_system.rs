//! Writes the controller + paper plant system files for other hosts (libcosim in
//! tests/python/test_libcosim.py), and optionally runs the project's own master and the native
//! closed loop of scenario 4.1 for comparison.
//!
//! ```text
//! cargo run --release -p cosim_master --example write_system -- OUT_DIR \
//!     [--stop S] [--fmu-dir DIR] [--run MASTER_CSV] [--run-jacobi JACOBI_CSV] [--native NATIVE_CSV]
//! ```
//!
//! OUT_DIR receives `OspSystemStructure.xml`, `SystemStructure.ssd`, `closed_loop.ssp` and
//! copies of the two FMUs (from `--fmu-dir`, default `target/fmu`). Step: scenario 4.1's
//! control period, 1.25e-4 s; stop time (SSD) 1 s unless `--stop`. `--run` writes the generic
//! master's CSV (every output), `--run-jacobi` the same master with libcosim's Jacobi
//! scheme ([`cosim_master::master::Scheme::Jacobi`]); `--native` writes the native 4.1 loop's q, q̇, τ under the same
//! column names (`plant.q[i]`, `plant.qd[i]`, `controller.tau[i]`).

use std::error::Error;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use cosim_master::system::{closed_loop, CONTROLLER, OSP_FILE, PLANT, SSD_FILE};
use exo_model::{PaperConstants, N_JOINTS};

const CONTROLLER_FMU: &str = "exo_controller.fmu";
const PLANT_FMU: &str = "exo_plant_paper.fmu";
/// Scenario 4.1's control period (s).
const STEP_S: f64 = 1.25e-4;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn native(stop_s: f64, out: &Path) -> Result<(), Box<dyn Error>> {
    let text =
        std::fs::read_to_string(root().join("models/scenarios/4.1-fixed-time-tracking.toml"))?;
    let mut table: toml::Table = toml::from_str(&text)?;
    exo_sim::merge_toml(
        &mut table,
        toml::from_str(&format!("duration_s = {stop_s}"))?,
    );
    let k = PaperConstants::from_toml_str(&std::fs::read_to_string(
        root().join("models/constants/paper.toml"),
    )?)?;
    let sc = exo_sim::Scenario::from_table(table)?;
    let rec = sc.build(&k, &k)?.run()?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(out)?);
    let mut header = vec!["time".to_owned()];
    for (component, base) in [(PLANT, "q"), (PLANT, "qd"), (CONTROLLER, "tau")] {
        header.extend((1..=N_JOINTS).map(|i| format!("{component}.{base}[{i}]")));
    }
    writeln!(w, "{}", header.join(","))?;
    for s in &rec.samples {
        write!(w, "{}", s.t_s)?;
        for v in s.q.iter().chain(s.qd.iter()).chain(s.tau.iter()) {
            write!(w, ",{v}")?;
        }
        writeln!(w)?;
    }
    w.flush()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let mut out_dir = None;
    let mut fmu_dir = root().join("target/fmu");
    let mut stop_s = 1.0;
    let mut run_csv = None;
    let mut jacobi_csv = None;
    let mut native_csv = None;
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--stop" => stop_s = value()?.parse()?,
            "--fmu-dir" => fmu_dir = PathBuf::from(value()?),
            "--run" => run_csv = Some(PathBuf::from(value()?)),
            "--run-jacobi" => jacobi_csv = Some(PathBuf::from(value()?)),
            "--native" => native_csv = Some(PathBuf::from(value()?)),
            _ if a.starts_with("--") => return Err(format!("unknown option {a}").into()),
            _ => out_dir = Some(PathBuf::from(a)),
        }
    }
    let out_dir = out_dir.ok_or(
        "usage: write_system OUT_DIR [--stop S] [--fmu-dir DIR] [--run CSV] [--run-jacobi CSV] [--native CSV]",
    )?;
    let spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, STEP_S, stop_s);
    spec.write_bundle(&fmu_dir, &out_dir, "closed_loop")?;
    println!(
        "wrote {OSP_FILE}, {SSD_FILE}, closed_loop.ssp and the FMUs to {}",
        out_dir.display()
    );
    if let Some(csv) = run_csv {
        let summary = cosim_master::master::run(&spec, &out_dir, &csv)?;
        println!(
            "master: {} steps, {} columns -> {}",
            summary.steps,
            summary.columns.len(),
            csv.display()
        );
    }
    if let Some(csv) = jacobi_csv {
        let summary = cosim_master::master::run_with(
            &spec,
            &out_dir,
            &csv,
            cosim_master::master::Scheme::Jacobi,
        )?;
        println!(
            "master (Jacobi): {} steps -> {}",
            summary.steps,
            csv.display()
        );
    }
    if let Some(csv) = native_csv {
        native(stop_s, &csv)?;
        println!("native 4.1 ({stop_s} s) -> {}", csv.display());
    }
    Ok(())
}
