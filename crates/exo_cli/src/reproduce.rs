//! `exofmu reproduce`: every scenario's run, CSV, figures and metrics; scenario 4.1 with the
//! controller FMU and on the three plants; the actuator modes; the step-size studies; the claims
//! summary. Each stage is one function; the records it writes are typed (`RunRecord`,
//! `SummaryRecord`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;

use crate::models::{self, ModelFile};
use crate::MIB;
use crate::{convergence, cost, csv_out, figures, fmu_loop, load, plants, progress, run, summary};

pub(crate) fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

/// Writes `value` as pretty JSON; through `serde_json::Value`, whose maps keep their keys sorted,
/// so a typed record writes the same text as the `json!` map it replaced.
pub(crate) fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let value = serde_json::to_value(value).context("serialising JSON")?;
    let text = serde_json::to_string_pretty(&value).context("serialising JSON")?;
    write_text(path, &text)
}

pub(crate) fn convergence_outputs(
    loaded: &load::LoadedScenario,
    out: &Path,
) -> Result<convergence::ConvergenceStudy> {
    let study = convergence::study(loaded)?;
    write_text(&out.join("convergence.md"), &convergence::markdown(&study))?;
    write_json(&out.join("convergence.json"), &study)?;
    Ok(study)
}

/// What `exofmu reproduce` does beyond running the scenario files.
#[derive(clap::Args)]
pub(crate) struct ReproduceOptions {
    /// Time between CSV rows (s); 0 writes every control period.
    #[arg(long, default_value_t = 1e-3)]
    pub(crate) csv_period_s: f64,
    /// Skip the step-size convergence study.
    #[arg(long)]
    pub(crate) skip_convergence: bool,
    /// Controller FMU for the FMU-in-the-loop runs of scenario 4.1 [default: the embedded one,
    /// written to OUT/fmu/exo_controller.fmu].
    #[arg(long)]
    pub(crate) controller_fmu: Option<PathBuf>,
    /// Arm file of the rigid-body and Rapier plants that scenario 4.1 is also run on.
    #[arg(long, default_value = models::DEFAULT_ARM)]
    pub(crate) rigid_arm: String,
    /// Rapier substeps (`num_solver_iterations`) per control period.
    #[arg(long, default_value_t = 4)]
    pub(crate) rapier_iterations: usize,
    /// Skip running scenario 4.1 on the rigid-body and Rapier plants.
    #[arg(long)]
    pub(crate) skip_plants: bool,
}

/// Runs the main job into `OUT.partial`, then swaps it in: an interrupted run never leaves a
/// half-written `OUT` that looks complete, and the results of the previous run are kept (one
/// generation) in `OUT.previous` instead of being overwritten.
pub(crate) fn reproduce(
    files: &[ModelFile],
    out: &Path,
    options: ReproduceOptions,
    budget: &exo_sim::Budget,
) -> Result<()> {
    let Some(name) = out.file_name() else {
        anyhow::bail!(
            "--out {}: needs a folder name (not `.` or `/`)",
            out.display()
        );
    };
    let sibling = |suffix: &str| {
        let mut n = name.to_owned();
        n.push(suffix);
        out.with_file_name(n)
    };
    let (staging, previous) = (sibling(".partial"), sibling(".previous"));
    if staging.exists() {
        std::fs::remove_dir_all(&staging)
            .with_context(|| format!("removing the unfinished {}", staging.display()))?;
    }
    reproduce_into(files, &staging, options, budget)?;
    if out.exists() {
        if previous.exists() {
            std::fs::remove_dir_all(&previous)
                .with_context(|| format!("removing {}", previous.display()))?;
        }
        std::fs::rename(out, &previous).with_context(|| {
            format!(
                "moving the earlier {} to {}",
                out.display(),
                previous.display()
            )
        })?;
        println!("earlier results moved to {}", previous.display());
    }
    std::fs::rename(&staging, out)
        .with_context(|| format!("renaming {} to {}", staging.display(), out.display()))?;
    println!("results in {}", out.display());
    Ok(())
}

/// One scenario's record: its `metrics.json`, and its row in `summary.json`'s `runs`.
#[derive(Serialize)]
struct RunRecord<'a> {
    id: &'a str,
    title: &'a str,
    file: String,
    control_period_s: f64,
    plant_substeps: u32,
    duration_s: f64,
    loop_wall_time_s: f64,
    real_time_factor: f64,
    metrics: &'a exo_sim::RunMetrics,
    passive_observers: &'a [run::PassiveMetrics],
    ideal_tau_variation_nm_per_s: [f64; exo_model::N_JOINTS],
    bounds: Option<BoundsRecord>,
}

/// The paper's fixed-time bounds, with units in the names (s).
#[derive(Serialize)]
struct BoundsRecord {
    epsilon: f64,
    t_observer_s: f64,
    t_reach_outer_s: f64,
    t_reach_inner_s: f64,
    t_reach_s: f64,
    t_sliding_s: f64,
    t_total_eq48_s: f64,
    t_total_paper_s: f64,
}

impl<'a> RunRecord<'a> {
    fn of(outcome: &'a run::RunOutcome) -> Self {
        let sc = &outcome.loaded.scenario;
        Self {
            id: &sc.id,
            title: &sc.title,
            file: outcome.loaded.path.to_string(),
            control_period_s: sc.simulation.control_period_s,
            plant_substeps: sc.simulation.plant_substeps,
            duration_s: sc.duration_s,
            loop_wall_time_s: outcome.loop_wall_time_s,
            real_time_factor: sc.duration_s / outcome.loop_wall_time_s,
            metrics: &outcome.metrics,
            passive_observers: &outcome.passive,
            ideal_tau_variation_nm_per_s: outcome.ideal_tau_variation_nm_per_s,
            bounds: outcome.bounds.map(|b| BoundsRecord {
                epsilon: b.epsilon,
                t_observer_s: b.t_observer,
                t_reach_outer_s: b.t_reach_outer,
                t_reach_inner_s: b.t_reach_inner,
                t_reach_s: b.t_reach,
                t_sliding_s: b.t_sliding,
                t_total_eq48_s: b.t_total_eq48,
                t_total_paper_s: b.t_total_paper,
            }),
        }
    }
}

/// `summary.json`.
#[derive(Serialize)]
struct SummaryRecord<'a> {
    claims: &'a [summary::Claim],
    runs: Vec<RunRecord<'a>>,
    convergence: &'a [convergence::ConvergenceStudy],
    fmu_in_the_loop: Option<&'a fmu_loop::FmuComparison>,
    plants: Option<&'a [plants::PlantRun]>,
    rapier_actuators: Option<&'a [plants::ActuatorRun]>,
}

/// The progress bar with the plan's step counts per stage.
struct Stages<'a> {
    progress: progress::Progress,
    plan: &'a cost::Plan,
}

impl Stages<'_> {
    fn start(&self, label: &str) {
        self.progress.stage(label);
    }

    fn done(&self, label: &str) {
        self.progress
            .advance(progress::units(self.plan.steps_of(label)));
    }

    fn println(&self, line: &str) {
        self.progress.println(line);
    }
}

/// Settled time of the last tracking band, as the progress lines print it.
fn settle_text(settle: &[(f64, Option<f64>)]) -> String {
    settle
        .last()
        .and_then(|(_, t)| *t)
        .map_or_else(|| "never".to_owned(), |t| format!("{t:.3} s"))
}

/// Everything `reproduce` reads, loaded and checked (with its cost) before anything runs.
struct Inputs {
    loaded: Vec<load::LoadedScenario>,
    plan: cost::Plan,
    rapier: exo_rapier::RapierSettings,
    rigid_arm: ModelFile,
}

fn load_inputs(
    files: &[ModelFile],
    options: &ReproduceOptions,
    budget: &exo_sim::Budget,
) -> Result<Inputs> {
    let csv_period_s = options.csv_period_s;
    if !(csv_period_s.is_finite() && csv_period_s >= 0.0) {
        anyhow::bail!("--csv-period-s must be a finite number ≥ 0, got {csv_period_s}");
    }
    // Load everything first, so that a bad file fails before any output is written.
    let rapier = exo_rapier::RapierSettings {
        num_solver_iterations: options.rapier_iterations,
    };
    let rigid_arm = ModelFile::parse(&options.rigid_arm).context("--rigid-arm")?;
    if !options.skip_plants {
        rapier.validate().context("--rapier-iterations")?;
        models::load_arm(&rigid_arm).with_context(|| format!("--rigid-arm {rigid_arm}"))?;
    }
    let loaded: Vec<load::LoadedScenario> = files
        .iter()
        .map(load::load_scenario)
        .collect::<Result<_>>()?;
    // Everything is estimated before anything runs or is written.
    let plan = cost::reproduce_plan(
        &loaded,
        csv_period_s,
        options.skip_convergence,
        (!options.skip_plants).then_some(options.rapier_iterations),
        budget,
    )?;
    Ok(Inputs {
        loaded,
        plan,
        rapier,
        rigid_arm,
    })
}

/// The controller FMU of the FMU-in-the-loop runs and how the results name it. The embedded one
/// goes into the output folder: the results name a file that is there
/// (`fmu/exo_controller.fmu`), whichever folder the command ran from.
fn controller_fmu(out: &Path, given: Option<PathBuf>) -> Result<(PathBuf, String)> {
    Ok(match given {
        Some(p) => {
            let shown = p.display().to_string();
            (p, shown)
        }
        None => {
            let path = fmu_loop::write_controller_fmu(&out.join("fmu"))?;
            (path, format!("fmu/{}", fmu_loop::CONTROLLER_FMU_NAME))
        }
    })
}

/// Runs every scenario and writes its CSV, figures and `metrics.json`.
fn run_scenarios(
    loaded: Vec<load::LoadedScenario>,
    out: &Path,
    csv_period_s: f64,
    stages: &Stages<'_>,
) -> Result<Vec<run::RunOutcome>> {
    let mut outcomes = Vec::new();
    for l in loaded {
        let sc = l.scenario.clone();
        let label = cost::run_label(&sc.id);
        stages.start(&label);
        let outcome = run::run(l)?;
        stages.done(&label);
        let dir = out.join(&sc.id);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let stride = ((csv_period_s / sc.simulation.control_period_s).round() as usize).max(1);
        csv_out::write(&dir.join("timeseries.csv"), &outcome.recording, stride)?;
        let figures = figures::write_all(&dir, &outcome)?;
        let record = RunRecord::of(&outcome);
        write_json(&dir.join("metrics.json"), &record)?;
        stages.println(&format!(
            "scenario {:<4} {:>7} steps in {:.3} s ({:.0}x real time) -> {} ({} figures)",
            sc.id,
            outcome.recording.samples.len() - 1,
            outcome.loop_wall_time_s,
            record.real_time_factor,
            dir.display(),
            figures.len()
        ));
        outcomes.push(outcome);
    }
    Ok(outcomes)
}

/// Scenario 4.1 with the controller FMU in the loop.
fn run_fmu(
    native: &run::RunOutcome,
    fmu: &(PathBuf, String),
    stages: &Stages<'_>,
) -> Result<fmu_loop::FmuComparison> {
    stages.start(cost::FMU_LABEL);
    let c = fmu_loop::compare(native, &fmu.0, &fmu.1)?;
    stages.done(cost::FMU_LABEL);
    stages.println(&format!(
        "scenario 4.1 with the controller FMU in the loop: {} ({:.3} s, {:.0}x real time)",
        if c.bit_identical {
            "bit-identical to the native run".to_owned()
        } else {
            format!("max |Δτ| = {:e} N·m", c.max_abs_tau_diff_nm)
        },
        c.loop_wall_time_s,
        c.real_time_factor
    ));
    Ok(c)
}

/// Scenario 4.1 on the paper, rigid-body and Rapier plants (natively and with the FMU).
fn run_plants(
    o: &run::RunOutcome,
    inputs: (&ModelFile, exo_rapier::RapierSettings, &Path),
    csv_period_s: f64,
    out: &Path,
    stages: &Stages<'_>,
) -> Result<Vec<plants::PlantRun>> {
    let (rigid_arm, rapier, fmu_path) = inputs;
    let dir = out.join("plants");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let plant_options = plants::PlantOptions {
        arm_file: rigid_arm,
        rapier,
        controller_fmu: Some(fmu_path),
        csv_stride: ((csv_period_s / o.loaded.scenario.simulation.control_period_s).round()
            as usize)
            .max(1),
    };
    stages.start(cost::PLANTS_LABEL);
    let runs = plants::compare(&o.loaded, &plant_options, &dir)?;
    stages.done(cost::PLANTS_LABEL);
    for r in &runs {
        let fmu = r.fmu.as_ref().map_or_else(String::new, |f| {
            if f.bit_identical {
                ", FMU bit-identical".to_owned()
            } else {
                format!(", FMU max Δτ {:e}", f.max_abs_tau_diff_nm)
            }
        });
        stages.println(&format!(
            "scenario 4.1 on the {:<24} settles (1e-3 rad) at {}, RMS e1 {:.2e} rad, mismatch share {:.1} %, {:.0}x real time{fmu}",
            r.plant,
            settle_text(&r.tracking_settle_s),
            r.rms_e1_second_half_rad,
            100.0 * r.mismatch_share,
            r.real_time_factor,
        ));
    }
    Ok(runs)
}

/// The torque-limited scenarios on the Rapier arm in each actuator mode.
fn run_actuators(
    outcomes: &[run::RunOutcome],
    rigid_arm: &ModelFile,
    out: &Path,
    stages: &Stages<'_>,
) -> Result<Option<Vec<plants::ActuatorRun>>> {
    let scenarios: Vec<&load::LoadedScenario> = plants::ACTUATOR_SCENARIOS
        .iter()
        .filter_map(|id| {
            outcomes
                .iter()
                .find(|o| o.loaded.scenario.id == *id)
                .map(|o| &o.loaded)
        })
        .collect();
    if scenarios.is_empty() {
        return Ok(None);
    }
    stages.start(cost::ACTUATORS_LABEL);
    let runs = plants::actuator_modes(&scenarios, rigid_arm, &out.join("plants"))?;
    stages.done(cost::ACTUATORS_LABEL);
    for run in &runs {
        let what = run.metrics.as_ref().map_or_else(
            || run.failure.clone().unwrap_or_default(),
            |r| {
                format!(
                    "settles (1e-3 rad) at {}, peak τ applied {:.1} N·m, max |q − q_torque| {:.2e} rad",
                    settle_text(&r.tracking_settle_s),
                    r.peak_abs_tau_applied_nm,
                    r.max_abs_q_diff_from_torque_rad
                )
            },
        );
        stages.println(&format!(
            "scenario {:<18} on the Rapier arm, {:<18} {what}",
            run.scenario, run.actuator
        ));
    }
    Ok(Some(runs))
}

/// The step-size study of every scenario.
fn run_convergence(
    outcomes: &[run::RunOutcome],
    out: &Path,
    stages: &Stages<'_>,
) -> Result<Vec<convergence::ConvergenceStudy>> {
    let mut studies = Vec::new();
    for o in outcomes {
        let label = cost::study_label(&o.loaded.scenario.id);
        stages.start(&label);
        let study = convergence_outputs(&o.loaded, &out.join(&o.loaded.scenario.id))?;
        stages.done(&label);
        stages.println(&format!(
            "convergence {:<4} default T = {:e} s, largest converged T = {}",
            study.scenario,
            study.default_period_s,
            study
                .largest_converged_period_s
                .map_or_else(|| "none".to_owned(), |t| format!("{t:e} s"))
        ));
        studies.push(study);
    }
    Ok(studies)
}

/// `summary.md`.
fn summary_markdown(s: &SummaryRecord<'_>, duration_4_1_s: Option<f64>) -> String {
    let mut md = String::from(
        "# Reproduction of Zhang et al. (2020), section 4\n\nEach claim of the paper beside the value measured \
         by `exofmu reproduce`. Per-scenario CSV, figures and metrics are in the folders named after the \
         scenario ids.\n\n## Claims\n\n",
    );
    md.push_str(&summary::markdown_table(s.claims));
    md.push_str("\n## Runs\n\n| scenario | title | T (s) | sub-steps | loop wall time (s) | real-time factor |\n|---|---|---|---|---|---|\n");
    for r in &s.runs {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.0} |\n",
            r.id,
            r.title,
            serde_json::Value::from(r.control_period_s),
            r.plant_substeps,
            r.loop_wall_time_s,
            r.real_time_factor
        ));
    }
    if !s.convergence.is_empty() {
        md.push_str("\n## Step-size convergence\n\n| scenario | default T (s) | largest converged T (s) | details |\n|---|---|---|---|\n");
        for c in s.convergence {
            md.push_str(&format!(
                "| {} | {:e} | {} | `{}/convergence.md` |\n",
                c.scenario,
                c.default_period_s,
                c.largest_converged_period_s
                    .map_or_else(|| "none".to_owned(), |t| format!("{t:e}")),
                c.scenario
            ));
        }
    }
    md.push_str(&fmu_loop::markdown(s.fmu_in_the_loop));
    if let (Some(runs), Some(duration_s)) = (s.plants, duration_4_1_s) {
        md.push_str(&plants::markdown(runs, duration_s));
        md.push_str("\nFigure and data: `plants/tracking.png`, `plants/plants.json`.\n");
    }
    if let Some(runs) = s.rapier_actuators {
        md.push_str(&plants::actuator_markdown(runs));
        md.push_str("\nData: `plants/actuators.json`.\n");
    }
    md
}

/// The main job, writing into `out` (the staging folder).
fn reproduce_into(
    files: &[ModelFile],
    out: &Path,
    options: ReproduceOptions,
    budget: &exo_sim::Budget,
) -> Result<()> {
    let inputs = load_inputs(files, &options, budget)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let fmu = controller_fmu(out, options.controller_fmu)?;
    let plan = &inputs.plan;
    println!(
        "{} scenarios: {:.3e} integration steps, {:.0} MiB of recordings at most, {:.0} MiB of CSV (estimated)",
        inputs.loaded.len(),
        plan.steps(),
        plan.memory_bytes / MIB,
        plan.csv_bytes / MIB
    );
    let stages = Stages {
        progress: progress::Progress::new(progress::units(plan.steps()), "steps"),
        plan,
    };
    let outcomes = run_scenarios(inputs.loaded, out, options.csv_period_s, &stages)?;
    let claims = summary::claims(&outcomes);
    let scenario_4_1 = outcomes.iter().find(|o| o.loaded.scenario.id == "4.1");
    let fmu_comparison = scenario_4_1
        .map(|native| run_fmu(native, &fmu, &stages))
        .transpose()?;
    let plant_runs = match scenario_4_1 {
        Some(o) if !options.skip_plants => Some(run_plants(
            o,
            (&inputs.rigid_arm, inputs.rapier, &fmu.0),
            options.csv_period_s,
            out,
            &stages,
        )?),
        _ => None,
    };
    let actuator_runs = if options.skip_plants {
        None
    } else {
        run_actuators(&outcomes, &inputs.rigid_arm, out, &stages)?
    };
    let convergence = if options.skip_convergence {
        Vec::new()
    } else {
        run_convergence(&outcomes, out, &stages)?
    };
    stages.progress.finish();
    let summary = SummaryRecord {
        claims: &claims,
        runs: outcomes.iter().map(RunRecord::of).collect(),
        convergence: &convergence,
        fmu_in_the_loop: fmu_comparison.as_ref(),
        plants: plant_runs.as_deref(),
        rapier_actuators: actuator_runs.as_deref(),
    };
    let duration_4_1_s = scenario_4_1.map(|o| o.loaded.scenario.duration_s);
    write_text(
        &out.join("summary.md"),
        &summary_markdown(&summary, duration_4_1_s),
    )?;
    write_json(&out.join("summary.json"), &summary)?;
    println!("summary -> {}", out.join("summary.md").display());
    for c in &claims {
        println!("  [{:?}] {} — {}", c.verdict, c.claim, c.measured);
    }
    Ok(())
}
