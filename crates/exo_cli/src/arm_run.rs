//! `exofmu run`: one scenario whose plant is a URDF arm (`[model] plant_arm_file`), with any joint
//! count N from 1 to 7, on the rigid-body plant (RK4 of `RigidBodyModel<N>`) and the Rapier plant.
//! The controller's nominal model is a URDF arm too (`nominal_arm_file`), or the paper's closed
//! form (`nominal_constants`, then N = 5). Writes `OUT/<scenario id>/<plant>/timeseries.csv` and
//! `metrics.json`, and the figures `e1_log.png`, `tau.png` (`arm_figures.rs`).
//!
//! The joint count is known only once the arm files are read, so this is the one place where it
//! goes from a run-time number to a type: [`dispatch`] monomorphises the run for N = 1..=7 (kept
//! here alone so that the rest of the workspace compiles for the paper's 5 only).

use std::path::Path;

use anyhow::{bail, Context, Result};
use exo_model::{ArmDynamics, ClosedFormArm, PaperConstants, MAX_JOINTS, N_JOINTS};
use exo_rapier::RapierArm;
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Budget, Limit, ModelSource, Plant, RunMetrics, Scenario};
use serde::Serialize;

use crate::load::load_merged_table;
use crate::models::{load_arm, ModelFile};

/// Which plants `exofmu run` drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantChoice {
    /// The rigid-body arm integrated by RK4 (`simulation.plant_substeps` per period).
    Rigid,
    /// The Rapier multibody (the scenario's `[rapier]` table).
    Rapier,
    /// Both, one after the other.
    All,
}

/// The controller's nominal model as a scenario names it.
enum Nominal {
    /// A URDF arm.
    Arm(ArmDescription),
    /// The paper's closed form (5 joints).
    ClosedForm(PaperConstants),
}

/// The models a URDF scenario names, read.
struct Arms {
    nominal: Nominal,
    nominal_file: String,
    plant: ArmDescription,
    plant_file: String,
}

/// One plant's run as `metrics.json` records it.
#[derive(Serialize)]
struct RunRecord<'a, const N: usize> {
    scenario: &'a str,
    plant: &'a str,
    joints: usize,
    nominal_arm_file: &'a str,
    plant_arm_file: &'a str,
    /// The paper's T = T_o + T_r + T_s of eq (48) for N joints (s), when the scenario gives the
    /// FTDO and L.
    fixed_time_bound_s: Option<f64>,
    wall_time_s: f64,
    metrics: RunMetrics<N>,
}

fn arm_file_of(source: ModelSource<'_>, key: &str) -> Result<String> {
    match source {
        ModelSource::ArmFile(f) => Ok(f.to_owned()),
        ModelSource::ClosedForm(_) => bail!(
            "`exofmu run` takes URDF arms: set model.{key}_arm_file (the paper's closed form \
             runs with `exofmu reproduce`)"
        ),
    }
}

fn read_arms(table: &toml::Table, file: &ModelFile) -> Result<Arms> {
    // The `[model]` table alone first: the joint count, which the rest of the file is checked
    // against, comes from the arm files.
    let model: exo_sim::ModelConfig = table
        .get("model")
        .cloned()
        .context("missing table `[model]`")?
        .try_into()
        .context("table `[model]`")?;
    let plant_file = arm_file_of(model.plant()?, "plant")?;
    let read = |written: &str, key: &str| {
        load_arm(&ModelFile::parse(written)?)
            .with_context(|| format!("scenario file {file}: key `model.{key}_arm_file`"))
    };
    let (nominal, nominal_file) = match model.nominal()? {
        ModelSource::ArmFile(f) => (Nominal::Arm(read(f, "nominal")?), f.to_owned()),
        ModelSource::ClosedForm(c) => {
            let text = ModelFile::parse(c)?
                .read()
                .with_context(|| format!("scenario file {file}: key `model.nominal_constants`"))?;
            let constants = PaperConstants::from_toml_str(&text)
                .with_context(|| format!("constant file {c}"))?;
            (Nominal::ClosedForm(constants), c.to_owned())
        }
    };
    Ok(Arms {
        nominal,
        nominal_file,
        plant: read(&plant_file, "plant")?,
        plant_file,
    })
}

/// Runs the URDF scenario `file` on `plants` and writes its outputs into `out`.
pub fn run(file: &ModelFile, plants: PlantChoice, out: &Path, budget: &Budget) -> Result<()> {
    let table = load_merged_table(file)?;
    let arms = read_arms(&table, file)?;
    let (n, key) = match &arms.nominal {
        Nominal::Arm(desc) => (desc.dof(), "nominal_arm_file"),
        Nominal::ClosedForm(_) => (N_JOINTS, "nominal_constants (the closed form)"),
    };
    if arms.plant.dof() != n {
        bail!(
            "scenario file {file}: model.{key} ({}) has {n} joints, model.plant_arm_file ({}) \
             has {}: the controller and the plant must have the same joints",
            arms.nominal_file,
            arms.plant_file,
            arms.plant.dof()
        );
    }
    dispatch(
        n,
        &Job {
            file,
            table,
            arms: &arms,
            plants,
            out,
            budget,
        },
    )
}

/// What [`dispatch`] needs.
struct Job<'a> {
    file: &'a ModelFile,
    table: toml::Table,
    arms: &'a Arms,
    plants: PlantChoice,
    out: &'a Path,
    budget: &'a Budget,
}

/// The one run-time dispatch over the joint count (module documentation).
fn dispatch(n: usize, job: &Job<'_>) -> Result<()> {
    if let Nominal::ClosedForm(constants) = &job.arms.nominal {
        let sc = parse::<N_JOINTS>(job)?;
        let arm = ClosedFormArm::new(sc.model.nominal_variant, constants);
        return run_plants(job, &sc, arm);
    }
    let Nominal::Arm(desc) = &job.arms.nominal else {
        unreachable!("the closed form returned above")
    };
    macro_rules! joints {
        ($($n:literal)*) => {
            match n {
                $($n => run_plants(job, &parse::<$n>(job)?, RigidBodyModel::<$n>::new(desc)?),)*
                _ => bail!(
                    "scenario file {}: the arm {} has {n} movable joints; exofmu takes 1 to {MAX_JOINTS}",
                    job.file,
                    job.arms.plant_file
                ),
            }
        };
    }
    joints!(1 2 3 4 5 6 7)
}

/// The scenario read for `N` joints; the error names the arm and the rule.
fn parse<const N: usize>(job: &Job<'_>) -> Result<Scenario<N>> {
    Scenario::<N>::parse_table(job.table.clone()).with_context(|| {
        format!(
            "scenario file {} (the arm {} has {N} joints: every per-joint list needs {N} entries)",
            job.file, job.arms.plant_file
        )
    })
}

fn run_plants<const N: usize, A: ArmDynamics<N> + Clone>(
    job: &Job<'_>,
    sc: &Scenario<N>,
    nominal: A,
) -> Result<()> {
    let file = job.file;
    let arms = job.arms;
    let plant_model = RigidBodyModel::<N>::new(&arms.plant)?;
    let record = |plant: &'static str| RunRecord::<N> {
        scenario: &sc.id,
        plant,
        joints: N,
        nominal_arm_file: &arms.nominal_file,
        plant_arm_file: &arms.plant_file,
        fixed_time_bound_s: None,
        wall_time_s: 0.0,
        metrics: RunMetrics::compute(&[], &[], 1.0),
    };
    let cost = sc.cost();
    cost.check(sc, job.budget)
        .with_context(|| format!("scenario {file}"))?;
    // Every sample is written, one timeseries.csv per plant.
    let plant_count = match job.plants {
        PlantChoice::All => 2.0,
        PlantChoice::Rigid | PlantChoice::Rapier => 1.0,
    };
    job.budget
        .check(
            Limit::Csv,
            plant_count * sc.csv_bytes(1.0),
            "duration_s, simulation.control_period_s",
            &format!(
                "{} s, {:e} s, every sample of {plant_count} plant run(s)",
                sc.duration_s, sc.simulation.control_period_s
            ),
        )
        .with_context(|| format!("scenario {file}"))?;
    if matches!(job.plants, PlantChoice::Rigid | PlantChoice::All) {
        let plant = AnalyticPlant::new(
            plant_model,
            sc.plant_load(),
            sc.simulation.plant_substeps,
            sc.initial_arm_state(),
        );
        run_one(sc, nominal.clone(), plant, record("rigid"), job.out)?;
    }
    if matches!(job.plants, PlantChoice::Rapier | PlantChoice::All) {
        let iterations = sc.rapier.as_ref().map_or(4, |r| r.solver_iterations);
        sc.cost_at(sc.simulation.control_period_s, iterations as f64)
            .check(sc, job.budget)
            .with_context(|| format!("scenario {file} on the Rapier plant"))?;
        let plant = RapierArm::<N>::for_scenario(&arms.plant, sc)
            .with_context(|| format!("scenario {file}: the Rapier arm"))?;
        run_one(sc, nominal, plant, record("rapier"), job.out)?;
    }
    Ok(())
}

fn run_one<const N: usize, A: ArmDynamics<N>, P: Plant<N>>(
    sc: &Scenario<N>,
    nominal: A,
    plant: P,
    mut record: RunRecord<'_, N>,
    out: &Path,
) -> Result<()> {
    let context = || format!("scenario {} on the {} plant", sc.id, record.plant);
    let mut setup = sc.build_with_models(nominal, plant).with_context(context)?;
    let started = std::time::Instant::now();
    let recording = setup.run().with_context(context)?;
    record.wall_time_s = started.elapsed().as_secs_f64();
    record.metrics = RunMetrics::compute(
        &recording.samples,
        &sc.metrics.tracking_tolerances_rad,
        sc.metrics.observer_tolerance,
    );
    record.fixed_time_bound_s = setup.bounds.map(|b| b.t_total_eq48);
    let dir = out.join(&sc.id).join(record.plant);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    crate::csv_out::write(&dir.join("timeseries.csv"), &recording, 1)?;
    let json = serde_json::to_string_pretty(&record).context("serialising metrics.json")?;
    crate::files::write_atomically(&dir.join("metrics.json"), json.as_bytes())?;
    crate::arm_figures::write(
        &dir,
        &format!("{} on the {} plant", sc.id, record.plant),
        &recording.samples,
        &sc.metrics.tracking_tolerances_rad,
        record.fixed_time_bound_s,
    )?;
    let settle = record
        .metrics
        .tracking
        .iter()
        .map(|t| {
            t.worst_s()
                .map_or_else(|| "never".to_owned(), |s| format!("{s:.3} s"))
        })
        .collect::<Vec<_>>()
        .join(" / ");
    println!(
        "{} ({N} joints) on the {} plant: settles {settle} (bands {:?} rad), {}",
        sc.id,
        record.plant,
        sc.metrics.tracking_tolerances_rad,
        dir.display()
    );
    Ok(())
}
