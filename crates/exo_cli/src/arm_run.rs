//! `exofmu run`: one scenario whose plant is a URDF arm (`[model] plant_arm_file`), with any joint
//! count N from 1 to 7, on the rigid-body plant (RK4 of `RigidBodyModel<N>`) and the Rapier plant;
//! or the paper's closed-form plant (`plant_constants`, N = 5; `--plant analytic`, the plant of
//! `exofmu reproduce`, bit for bit). The controller's nominal model is a URDF arm too
//! (`nominal_arm_file`), or the paper's closed form (`nominal_constants`, then N = 5). Writes `OUT/<scenario id>/<plant>/timeseries.csv` and
//! `metrics.json`, and the figures `e1_log.png`, `tau.png` (`arm_figures.rs`).
//!
//! The joint count is known only once the arm files are read, so this is where a run's N goes
//! from a run-time number to a type: [`dispatch`] monomorphises the run for N = 1..=7 (kept here so
//! that the rest of the CLI compiles for the paper's 5 only; the arm controller FMU has its own
//! dispatch, at instantiation).

use std::path::Path;

use anyhow::{bail, Context, Result};
use exo_model::{ArmDynamics, ClosedFormArm, PaperConstants, MAX_JOINTS, N_JOINTS};
use exo_rapier::RapierArm;
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Budget, Limit, ModelSource, Plant, RunMetrics, Scenario};
use serde::Serialize;

use crate::load::{load_constants, load_merged_table};
use crate::models::{load_arm, ModelFile};

/// Which plants `exofmu run` drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantChoice {
    /// The rigid-body arm integrated by RK4 (`simulation.plant_substeps` per period).
    Rigid,
    /// The Rapier multibody (the scenario's `[rapier]` table).
    Rapier,
    /// Both URDF plants, one after the other.
    All,
    /// The paper's closed-form arm integrated by RK4 (`model.plant_constants`, 5 joints): the
    /// plant of `exofmu reproduce`.
    #[value(alias = "paper")]
    Analytic,
}

impl PlantChoice {
    fn name(self) -> &'static str {
        match self {
            Self::Rigid => "rigid",
            Self::Rapier => "rapier",
            Self::All => "all",
            Self::Analytic => "analytic",
        }
    }
}

/// One of the scenario's two models, read.
enum Model {
    /// A URDF arm (`*_arm_file`).
    Arm(ArmDescription),
    /// The paper's closed form (`*_constants`, 5 joints).
    ClosedForm(PaperConstants),
}

impl Model {
    fn joints(&self) -> usize {
        match self {
            Self::Arm(desc) => desc.dof(),
            Self::ClosedForm(_) => N_JOINTS,
        }
    }

    /// The `[model]` key that named it.
    fn key(&self, role: &str) -> String {
        match self {
            Self::Arm(_) => format!("model.{role}_arm_file"),
            Self::ClosedForm(_) => format!("model.{role}_constants"),
        }
    }
}

/// The models a scenario names, read, with the files as written.
struct Arms {
    nominal: Model,
    nominal_file: String,
    plant: Model,
    plant_file: String,
}

/// One plant's run as `metrics.json` records it.
#[derive(Serialize)]
struct RunRecord<'a, const N: usize> {
    scenario: &'a str,
    plant: &'a str,
    joints: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal_arm_file: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal_constants: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plant_arm_file: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plant_constants: Option<&'a str>,
    /// The paper's T = T_o + T_r + T_s of eq (48) for N joints (s), when the scenario gives the
    /// FTDO and L.
    fixed_time_bound_s: Option<f64>,
    wall_time_s: f64,
    metrics: RunMetrics<N>,
}

fn read_model(source: ModelSource<'_>, role: &str, file: &ModelFile) -> Result<(Model, String)> {
    Ok(match source {
        ModelSource::ArmFile(f) => {
            let desc = load_arm(&ModelFile::parse(f)?)
                .with_context(|| format!("scenario file {file}: key `model.{role}_arm_file`"))?;
            (Model::Arm(desc), f.to_owned())
        }
        ModelSource::ClosedForm(c) => (
            Model::ClosedForm(load_constants(c, &format!("{role}_constants"), file)?),
            c.to_owned(),
        ),
    })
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
    let (nominal, nominal_file) = read_model(model.nominal()?, "nominal", file)?;
    let (plant, plant_file) = read_model(model.plant()?, "plant", file)?;
    Ok(Arms {
        nominal,
        nominal_file,
        plant,
        plant_file,
    })
}

/// The plants asked for, or the scenario's own (`all` for a URDF plant, `analytic` for the
/// closed form); a plant the scenario's `[model]` cannot give is refused by key.
fn plants_of(choice: Option<PlantChoice>, arms: &Arms, file: &ModelFile) -> Result<PlantChoice> {
    match (&arms.plant, choice) {
        (Model::Arm(_), None) => Ok(PlantChoice::All),
        (Model::ClosedForm(_), None) => Ok(PlantChoice::Analytic),
        (Model::ClosedForm(_), Some(c @ PlantChoice::Analytic))
        | (
            Model::Arm(_),
            Some(c @ (PlantChoice::Rigid | PlantChoice::Rapier | PlantChoice::All)),
        ) => Ok(c),
        (Model::ClosedForm(_), Some(c)) => bail!(
            "scenario file {file}: --plant {}: the rigid-body and Rapier plants are URDF arms \
             (model.plant_arm_file); this scenario's plant is the paper's closed form \
             (model.plant_constants = {}): run it with --plant analytic",
            c.name(),
            arms.plant_file
        ),
        (Model::Arm(desc), Some(PlantChoice::Analytic)) => bail!(
            "scenario file {file}: --plant analytic: the closed-form plant is the paper's \
             {N_JOINTS}-joint arm of model.plant_constants; this scenario's plant is the URDF arm \
             {} (model.plant_arm_file, {} joints): run it with --plant rigid, rapier or all",
            arms.plant_file,
            desc.dof()
        ),
    }
}

/// Runs the scenario `file` on `plants` (default: the scenario's own, [`plants_of`]) and writes
/// its outputs into `out`.
pub fn run(
    file: &ModelFile,
    plants: Option<PlantChoice>,
    out: &Path,
    budget: &Budget,
) -> Result<()> {
    let table = load_merged_table(file)?;
    let arms = read_arms(&table, file)?;
    let n = arms.nominal.joints();
    if arms.plant.joints() != n {
        bail!(
            "scenario file {file}: {} ({}) has {n} joints, {} ({}) has {}: the controller and \
             the plant must have the same joints",
            arms.nominal.key("nominal"),
            arms.nominal_file,
            arms.plant.key("plant"),
            arms.plant_file,
            arms.plant.joints()
        );
    }
    let plants = plants_of(plants, &arms, file)?;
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
    let (nominal, plant) = (&job.arms.nominal, &job.arms.plant);
    if let Model::ClosedForm(plant_constants) = plant {
        // The closed-form plant: N = 5, checked against the nominal model's joints in `run`.
        let sc = parse::<N_JOINTS>(job)?;
        return match nominal {
            Model::ClosedForm(k) => {
                let arm = ClosedFormArm::new(sc.model.nominal_variant, k);
                run_analytic(job, &sc, arm, plant_constants)
            }
            Model::Arm(desc) => run_analytic(job, &sc, RigidBodyModel::new(desc)?, plant_constants),
        };
    }
    let Model::Arm(plant) = plant else {
        unreachable!("the closed-form plant returned above")
    };
    let desc = match nominal {
        Model::Arm(desc) => desc,
        Model::ClosedForm(constants) => {
            let sc = parse::<N_JOINTS>(job)?;
            let arm = ClosedFormArm::new(sc.model.nominal_variant, constants);
            return run_plants(job, &sc, arm, plant);
        }
    };
    macro_rules! joints {
        ($($n:literal)*) => {
            match n {
                $($n => run_plants(job, &parse::<$n>(job)?, RigidBodyModel::<$n>::new(desc)?, plant),)*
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
            "scenario file {} (the plant {} has {N} joints: every per-joint list needs {N} entries)",
            job.file, job.arms.plant_file
        )
    })
}

/// The record of one plant's run, before it ran.
fn record<'a, const N: usize>(
    job: &'a Job<'_>,
    sc: &'a Scenario<N>,
    plant: &'static str,
) -> RunRecord<'a, N> {
    let files = |model: &Model, file: &'a str| match model {
        Model::Arm(_) => (Some(file), None),
        Model::ClosedForm(_) => (None, Some(file)),
    };
    let arms = job.arms;
    let (nominal_arm_file, nominal_constants) = files(&arms.nominal, &arms.nominal_file);
    let (plant_arm_file, plant_constants) = files(&arms.plant, &arms.plant_file);
    RunRecord::<N> {
        scenario: &sc.id,
        plant,
        joints: N,
        nominal_arm_file,
        nominal_constants,
        plant_arm_file,
        plant_constants,
        fixed_time_bound_s: None,
        wall_time_s: 0.0,
        metrics: RunMetrics::compute(&[], &[], 1.0),
    }
}

/// The whole command's steps and CSV bytes against the budget, before anything runs.
fn check_budget<const N: usize>(job: &Job<'_>, sc: &Scenario<N>) -> Result<()> {
    let file = job.file;
    sc.cost()
        .check(sc, job.budget)
        .with_context(|| format!("scenario {file}"))?;
    // Every sample is written, one timeseries.csv per plant.
    let plant_count = match job.plants {
        PlantChoice::All => 2.0,
        PlantChoice::Rigid | PlantChoice::Rapier | PlantChoice::Analytic => 1.0,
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
        .with_context(|| format!("scenario {file}"))
}

/// The paper's closed-form plant, as `exofmu reproduce` builds it (`Scenario::build`).
fn run_analytic<A: ArmDynamics<N_JOINTS>>(
    job: &Job<'_>,
    sc: &Scenario,
    nominal: A,
    plant_constants: &PaperConstants,
) -> Result<()> {
    check_budget(job, sc)?;
    let plant = AnalyticPlant::new(
        ClosedFormArm::new(sc.model.plant_variant, plant_constants),
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    );
    run_one(sc, nominal, plant, record(job, sc, "analytic"), job.out)
}

/// The URDF plants: the rigid-body arm by RK4 and the Rapier multibody.
fn run_plants<const N: usize, A: ArmDynamics<N> + Clone>(
    job: &Job<'_>,
    sc: &Scenario<N>,
    nominal: A,
    plant_desc: &ArmDescription,
) -> Result<()> {
    let file = job.file;
    let plant_model = RigidBodyModel::<N>::new(plant_desc)?;
    check_budget(job, sc)?;
    if matches!(job.plants, PlantChoice::Rigid | PlantChoice::All) {
        let plant = AnalyticPlant::new(
            plant_model,
            sc.plant_load(),
            sc.simulation.plant_substeps,
            sc.initial_arm_state(),
        );
        run_one(
            sc,
            nominal.clone(),
            plant,
            record(job, sc, "rigid"),
            job.out,
        )?;
    }
    if matches!(job.plants, PlantChoice::Rapier | PlantChoice::All) {
        let iterations = sc.rapier.as_ref().map_or(4, |r| r.solver_iterations);
        sc.cost_at(sc.simulation.control_period_s, iterations as f64)
            .check(sc, job.budget)
            .with_context(|| format!("scenario {file} on the Rapier plant"))?;
        let plant = RapierArm::<N>::for_scenario(plant_desc, sc)
            .with_context(|| format!("scenario {file}: the Rapier arm"))?;
        run_one(sc, nominal, plant, record(job, sc, "rapier"), job.out)?;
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
