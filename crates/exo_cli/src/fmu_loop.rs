//! Scenario 4.1 again, with the controller inside the FMU (loaded by `fmi_import`, stepped by
//! `cosim_master`), compared with the native run.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cosim_master::FmuController;
use exo_sim::run_sampled_loop;
use serde::Serialize;

use crate::run::RunOutcome;

/// The controller FMU built by `build.rs` from `fmu/exo_controller` (the nested release build and
/// the crate's own packager, as `bash fmu/exo_controller/build.sh` makes it).
pub const CONTROLLER_FMU: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/exo_controller.fmu"));

/// The file name the embedded controller FMU is written under.
pub const CONTROLLER_FMU_NAME: &str = "exo_controller.fmu";

/// Writes the embedded controller FMU into `dir` and returns its path.
pub fn write_controller_fmu(dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(CONTROLLER_FMU_NAME);
    std::fs::write(&path, CONTROLLER_FMU)
        .with_context(|| format!("writing the controller FMU {}", path.display()))?;
    Ok(path)
}

/// The FMU-in-the-loop run against the native one.
#[derive(Debug, Clone, Serialize)]
pub struct FmuComparison {
    /// The FMU file.
    pub fmu: String,
    /// Control periods compared.
    pub samples: usize,
    /// Every recorded q, q̇, τ, v_o, s, s_o equal bit for bit.
    pub bit_identical: bool,
    /// max |τ_fmu − τ_native| (N·m).
    pub max_abs_tau_diff_nm: f64,
    /// max |q_fmu − q_native| (rad).
    pub max_abs_q_diff_rad: f64,
    /// Wall time of the FMU-in-the-loop run (s).
    pub loop_wall_time_s: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
}

/// Runs `native`'s scenario with the controller FMU at `fmu_path` (shown as `shown` in the
/// results) and compares.
pub fn compare(native: &RunOutcome, fmu_path: &Path, shown: &str) -> Result<FmuComparison> {
    let sc = &native.loaded.scenario;
    let fmu = fmi_import::Fmu::from_file(fmu_path)
        .with_context(|| format!("loading the controller FMU {}", fmu_path.display()))?;
    let mut controller =
        FmuController::for_scenario(&fmu, sc, &native.loaded.nominal_constants.name)?;
    let mut setup = sc.build(
        &native.loaded.plant_constants,
        &native.loaded.nominal_constants,
    )?;
    let nominal = *setup.controller.nominal();
    let started = Instant::now();
    let recording = run_sampled_loop(
        &mut controller,
        &nominal,
        &mut setup.plant,
        &setup.reference,
        &setup.settings,
    )
    .with_context(|| format!("scenario {} with the controller FMU in the loop", sc.id))?;
    let loop_wall_time_s = started.elapsed().as_secs_f64();
    let pairs = native.recording.samples.iter().zip(&recording.samples);
    let bit_identical = native.recording.samples.len() == recording.samples.len()
        && pairs.clone().all(|(a, b)| {
            (a.q, a.qd, a.tau, a.v_o, a.s, a.s_o) == (b.q, b.qd, b.tau, b.v_o, b.s, b.s_o)
        });
    let max_abs_tau_diff_nm = pairs
        .clone()
        .map(|(a, b)| (a.tau - b.tau).amax())
        .fold(0.0, f64::max);
    let max_abs_q_diff_rad = pairs.map(|(a, b)| (a.q - b.q).amax()).fold(0.0, f64::max);
    Ok(FmuComparison {
        fmu: shown.to_owned(),
        samples: recording.samples.len(),
        bit_identical,
        max_abs_tau_diff_nm,
        max_abs_q_diff_rad,
        loop_wall_time_s,
        real_time_factor: sc.duration_s / loop_wall_time_s,
    })
}

/// The summary section.
pub fn markdown(c: Option<&FmuComparison>) -> String {
    let mut md = String::from("\n## Controller FMU in the loop (scenario 4.1)\n\n");
    match c {
        None => md.push_str("Not run: no scenario with id `4.1` among the scenarios run.\n"),
        Some(c) => md.push_str(&format!(
            "`{}` loaded by `fmi_import`, stepped by `cosim_master` against the same analytic plant: {} samples, \
             {}; max |Δτ| = {:e} N·m, max |Δq| = {:e} rad; loop wall time {:.3} s ({:.0}x real time; \
             the native run's time is in the Runs table).\n",
            c.fmu,
            c.samples,
            if c.bit_identical { "**bit-identical** to the native run" } else { "**differs** from the native run" },
            c.max_abs_tau_diff_nm,
            c.max_abs_q_diff_rad,
            c.loop_wall_time_s,
            c.real_time_factor
        )),
    }
    md
}
