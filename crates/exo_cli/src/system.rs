//! `exofmu system export` writes the controller + plant closed loop for other FMI hosts (OSP for
//! libcosim, SSD and `.ssp` for SSP tools); `exofmu system run` runs such a system with the
//! project's own fixed-step master.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use cosim_master::master::{self, Scheme};
use cosim_master::system::{closed_loop, SystemSpec};

/// Which plant FMU closes the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantChoice {
    /// `exo_plant_paper.fmu`: the paper's closed-form arm (RK4).
    Paper,
    /// `exo_plant_rapier.fmu`: the rigid-body arm in Rapier.
    Rapier,
}

impl PlantChoice {
    fn fmu(self) -> &'static str {
        match self {
            Self::Paper => "exo_plant_paper.fmu",
            Self::Rapier => "exo_plant_rapier.fmu",
        }
    }
}

/// Writes the bundle and says what is where.
pub fn export(
    out: &Path,
    fmu_dir: &Path,
    plant: PlantChoice,
    step_s: f64,
    stop_s: f64,
    budget: &exo_sim::Budget,
) -> Result<()> {
    let spec = closed_loop("exo_controller.fmu", plant.fmu(), step_s, stop_s);
    // The run the files describe, checked now rather than in another host.
    let steps = spec.grid_steps().context("--step, --stop-time")?;
    budget.check(
        exo_sim::Limit::Steps,
        steps as f64 * spec.components.len() as f64,
        "--stop-time, --step",
        &format!("{} s, {} s", exo_sim::show(stop_s), exo_sim::show(step_s)),
    )?;
    for c in &spec.components {
        let path = fmu_dir.join(&c.source);
        if !path.is_file() {
            bail!(
                "{} not found: build it with `bash fmu/{}/build.sh` (or pass --fmu-dir)",
                path.display(),
                c.source.trim_end_matches(".fmu")
            );
        }
    }
    let ssp = spec
        .write_bundle(fmu_dir, out, "closed_loop")
        .with_context(|| format!("writing the system to {}", out.display()))?;
    println!(
        "wrote {}: OspSystemStructure.xml (libcosim), SystemStructure.ssd + the FMUs (SSP hosts), {} \
         (one archive); step {step_s} s, stop {stop_s} s",
        out.display(),
        ssp.display()
    );
    Ok(())
}

/// Runs a `.ssp` archive or a `SystemStructure.ssd` (FMUs beside it) and writes every output at
/// every step to `out_csv`.
pub fn run(file: &Path, out_csv: &Path, jacobi: bool, budget: &exo_sim::Budget) -> Result<()> {
    let scheme = if jacobi {
        Scheme::Jacobi
    } else {
        Scheme::Ordered
    };
    let context = || format!("running the system {}", file.display());
    let progress = crate::progress::Progress::new(0, "steps");
    progress.stage(file.display().to_string());
    let mut on_step = |k: u64, n: u64| {
        // Every 1024th point: the bar costs nothing beside the FMUs.
        if k % 1024 == 0 || k == n {
            progress.set_length(n);
            progress.set(k);
        }
    };
    let summary = match file.extension().and_then(|e| e.to_str()) {
        Some("ssp") => {
            let ssp = SystemSpec::from_ssp_file(file).with_context(context)?;
            master::run_budgeted(&ssp.spec, ssp.dir(), out_csv, scheme, budget, &mut on_step)
                .with_context(context)?
        }
        Some("ssd") => {
            let spec = SystemSpec::from_ssd_file(file).with_context(context)?;
            let dir: PathBuf = file.parent().unwrap_or(Path::new(".")).to_owned();
            master::run_budgeted(&spec, &dir, out_csv, scheme, budget, &mut on_step)
                .with_context(context)?
        }
        _ => bail!(
            "{}: expected a .ssp archive or a .ssd file (OSP files are for libcosim)",
            file.display()
        ),
    };
    progress.finish();
    println!(
        "{} steps, {} columns -> {}",
        summary.steps,
        summary.columns.len(),
        out_csv.display()
    );
    Ok(())
}
