//! `exofmu`: reproduces the simulations of section 4 of Zhang et al. (2020) and runs scenarios.
//!
//! `exofmu reproduce` runs every scenario of `models/scenarios/` (compiled into the binary), and
//! writes per scenario a CSV time series, PNG figures equivalent to the paper's Figs 4-12 and the
//! metrics, then a summary that puts each claim of the paper beside the measured value, a
//! step-size convergence study, and scenario 4.1 with the controller FMU (also compiled in) on
//! three plants.

mod compare;
mod convergence;
mod cost;
mod csv_out;
mod errors;
mod figures;
mod fmu_loop;
mod load;
mod models;
mod plants;
mod plots;
mod progress;
mod run;
mod simulate;
mod summary;
mod sweep;
mod system;
mod view;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use serde_json::json;

use crate::models::ModelFile;

const AFTER_HELP: &str = "\
Files: a path on the command line is relative to the current folder; a path inside a file (`base`, \
the constant files, `urdf`, a campaign's `base_scenario`) is relative to that file. \
`embedded:models/...` names a file compiled into exofmu (`exofmu scenarios list`).

Budgets: before anything runs, each command estimates its steps (control periods x plant \
sub-steps, of every run), the recordings it holds in memory, the CSV it writes and the runs of a \
campaign, and refuses to start beyond --max-steps, --max-memory-mib, --max-csv-mib or --max-runs, \
naming the keys, the estimate and the limit.

Exit status: 0 success; 1 a run failed (divergence, an FMU error); 2 bad usage or bad input (a \
file, a key, a value, a budget).";

#[derive(Parser)]
#[command(
    name = "exofmu",
    version,
    about = "Fixed-time exoskeleton control: reproduce the paper, run scenarios",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    budget: BudgetArgs,
}

/// The limits of one command (see `exo_sim::Budget`).
#[derive(clap::Args)]
struct BudgetArgs {
    /// Most integration steps of the whole command (control periods x plant sub-steps, summed
    /// over its runs).
    #[arg(long, global = true, default_value_t = exo_sim::Budget::default().max_steps)]
    max_steps: f64,
    /// Most MiB of recordings held in memory at once.
    #[arg(long, global = true, default_value_t = exo_sim::Budget::default().max_memory_bytes / MIB)]
    max_memory_mib: f64,
    /// Most MiB of CSV written.
    #[arg(long, global = true, default_value_t = exo_sim::Budget::default().max_csv_bytes / MIB)]
    max_csv_mib: f64,
    /// Most closed-loop runs of a campaign or comparison (step refinements included).
    #[arg(long, global = true, default_value_t = exo_sim::Budget::default().max_runs)]
    max_runs: f64,
}

const MIB: f64 = 1024.0 * 1024.0;

/// Most worker threads of `sweep run --threads`.
const MAX_THREADS: usize = 1024;

impl BudgetArgs {
    fn budget(&self) -> Result<exo_sim::Budget> {
        for (flag, v) in [
            ("--max-steps", self.max_steps),
            ("--max-memory-mib", self.max_memory_mib),
            ("--max-csv-mib", self.max_csv_mib),
            ("--max-runs", self.max_runs),
        ] {
            if v.is_nan() || v < 0.0 {
                anyhow::bail!("{flag} must be a number ≥ 0 (inf for no limit), got {v}");
            }
        }
        Ok(exo_sim::Budget {
            max_steps: self.max_steps,
            max_memory_bytes: self.max_memory_mib * MIB,
            max_csv_bytes: self.max_csv_mib * MIB,
            max_runs: self.max_runs,
        })
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's scenarios: CSV, figures, metrics, claims summary, convergence study, the
    /// controller FMU in the loop and scenario 4.1 on three plants.
    Reproduce {
        /// Folder of scenario files (every *.toml in it is run) [default: the embedded
        /// models/scenarios].
        #[arg(long)]
        scenarios: Option<PathBuf>,
        /// Run only these scenario files instead of the folder (repeatable; a path or
        /// `embedded:models/scenarios/NAME.toml`).
        #[arg(long = "scenario")]
        scenario_files: Vec<String>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        options: ReproduceOptions,
        /// Also write a 3D viewer page (`view.html`) into every scenario folder.
        #[arg(long)]
        view: bool,
    },
    /// A self-contained 3D viewer page of one run folder (`out/<scenario id>`): RUN/view.html.
    View {
        /// The run folder (with `timeseries.csv`).
        run: PathBuf,
        /// Arm file that poses the recorded q(t) (a path, or `embedded:models/...`).
        #[arg(long, default_value = models::DEFAULT_ARM)]
        arm: String,
        /// Page to write [default: RUN/view.html].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The model files compiled into exofmu (scenarios, constants, arms, campaigns): list them,
    /// print one, or write one with the files it names, to edit.
    #[command(subcommand)]
    Scenarios(ScenariosCommand),
    /// The controller FMU compiled into exofmu.
    #[command(subcommand)]
    Fmu(FmuCommand),
    /// Run any FMI 2.0 or 3.0 Co-Simulation FMU with inputs from CSV and outputs to CSV (like `fmpy simulate`).
    Simulate {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// Stop time (s).
        #[arg(long)]
        stop_time: f64,
        /// Communication step (s).
        #[arg(long)]
        step: f64,
        /// Start time (s).
        #[arg(long, default_value_t = 0.0)]
        start_time: f64,
        /// Input CSV: header `time,<input names>`; each row holds until the next (zero-order hold).
        #[arg(long)]
        input: Option<PathBuf>,
        /// Output CSV (default: standard output).
        #[arg(long)]
        output: Option<PathBuf>,
        /// A start value NAME=VALUE, set before initialization (repeatable).
        #[arg(long = "start", value_parser = parse_start)]
        start: Vec<(String, String)>,
        /// Variables to record, comma separated (default: every output).
        #[arg(long, value_delimiter = ',')]
        outputs: Vec<String>,
    },
    /// Co-simulation systems of the controller FMU and a plant FMU, for other FMI hosts or our master.
    #[command(subcommand)]
    System(SystemCommand),
    /// Baselines and robustness: every controller of a comparison file under every condition;
    /// writes README.md (the tables), cells.json and plots.
    Compare {
        /// The comparison file (`models/campaigns/robustness.toml`, or
        /// `embedded:models/campaigns/robustness.toml`).
        file: String,
        /// Output folder.
        #[arg(long, default_value_os_t = compare::default_out())]
        out: PathBuf,
        /// Overwrite earlier results.
        #[arg(long)]
        force: bool,
    },
    /// Monte Carlo campaigns (the fixed-time sweep): run a shard, or merge shards.
    #[command(subcommand)]
    Sweep(SweepCommand),
    /// Only the step-size convergence study of one scenario.
    Convergence {
        /// The scenario file (a path or `embedded:models/scenarios/NAME.toml`).
        #[arg(long)]
        scenario: String,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Run a campaign (or one shard of it) in parallel; the whole campaign also writes
    /// summary.md, summary.json, settling.png and the slowest runs as scenario files.
    Run {
        /// The campaign file (`models/campaigns/*.toml`, or `embedded:models/campaigns/NAME.toml`).
        campaign: String,
        /// Output folder.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Run only shard k of n (runs r with r mod n = k − 1), writing shard-k-of-n.csv.
        #[arg(long, default_value = "1/1")]
        shard: String,
        /// Continue an interrupted run from its .partial file.
        #[arg(long)]
        resume: bool,
        /// Overwrite earlier results in the output folder.
        #[arg(long)]
        force: bool,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Merge shard CSVs into runs.csv and write the summary and the plot.
    Merge {
        /// The campaign file the shards ran.
        campaign: String,
        /// The shard CSVs.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Overwrite an earlier runs.csv.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Subcommand)]
enum ScenariosCommand {
    /// Every embedded file, with the id and title of each scenario.
    List,
    /// Print one embedded file (by path, file name, name without `.toml`, or scenario id).
    Show {
        /// e.g. `4.1`, `4.1-torque-limited`, `models/constants/paper.toml`.
        name: String,
    },
    /// Write one embedded file and every file it names (its `base` chain, constant files, arm
    /// file, URDF) into a folder, in the layout of `models/`, so that it can be edited and run.
    Write {
        /// e.g. `4.1`, `4.1-torque-limited`, `robustness`.
        name: String,
        /// Output folder (gets `scenarios/`, `constants/`, ... below it).
        #[arg(long, default_value = "models")]
        out: PathBuf,
        /// Overwrite files that exist.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Subcommand)]
enum FmuCommand {
    /// Write the controller FMU (exo_controller.fmu, the one `reproduce` runs) into a folder.
    Export {
        /// Output folder.
        #[arg(long, default_value = ".")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum SystemCommand {
    /// Write OspSystemStructure.xml (libcosim), SystemStructure.ssd and closed_loop.ssp (SSP hosts)
    /// with the FMUs: controller.tau → plant.tau, plant.q, plant.qd → controller.
    Export {
        /// Output folder.
        #[arg(long, default_value = "out/system")]
        out: PathBuf,
        /// The plant FMU.
        #[arg(long, value_enum, default_value = "paper")]
        plant: system::PlantChoice,
        /// Where the built FMUs are.
        #[arg(long, default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Communication step (s); scenario 4.1's control period by default.
        #[arg(long, default_value_t = 1.25e-4)]
        step: f64,
        /// Stop time (s).
        #[arg(long, default_value_t = 10.0)]
        stop_time: f64,
    },
    /// Run a .ssp (or a SystemStructure.ssd with its FMUs) with the project's fixed-step master.
    Run {
        /// The .ssp archive or .ssd file.
        file: PathBuf,
        /// Output CSV: every output of every component at every step.
        #[arg(long, default_value = "out/system/run.csv")]
        output: PathBuf,
        /// Step every FMU on the previous step's values (libcosim's scheme) instead of the
        /// ordered plant → controller → plant exchange.
        #[arg(long)]
        jacobi: bool,
    },
}

fn parse_start(text: &str) -> std::result::Result<(String, String), String> {
    text.split_once('=')
        .map(|(k, v)| (k.trim().to_owned(), v.trim().to_owned()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| format!("`{text}`: expected NAME=VALUE"))
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value).context("serialising JSON")?;
    write_text(path, &text)
}

fn convergence_outputs(
    loaded: &load::LoadedScenario,
    out: &Path,
) -> Result<convergence::ConvergenceStudy> {
    let study = convergence::study(loaded)?;
    write_text(&out.join("convergence.md"), &convergence::markdown(&study))?;
    write_json(&out.join("convergence.json"), &json!(study))?;
    Ok(study)
}

/// What `exofmu reproduce` does beyond running the scenario files.
#[derive(clap::Args)]
struct ReproduceOptions {
    /// Time between CSV rows (s); 0 writes every control period.
    #[arg(long, default_value_t = 1e-3)]
    csv_period_s: f64,
    /// Skip the step-size convergence study.
    #[arg(long)]
    skip_convergence: bool,
    /// Controller FMU for the FMU-in-the-loop runs of scenario 4.1 [default: the embedded one,
    /// written to OUT/fmu/exo_controller.fmu].
    #[arg(long)]
    controller_fmu: Option<PathBuf>,
    /// Arm file of the rigid-body and Rapier plants that scenario 4.1 is also run on.
    #[arg(long, default_value = models::DEFAULT_ARM)]
    rigid_arm: String,
    /// Rapier substeps (`num_solver_iterations`) per control period.
    #[arg(long, default_value_t = 4)]
    rapier_iterations: usize,
    /// Skip running scenario 4.1 on the rigid-body and Rapier plants.
    #[arg(long)]
    skip_plants: bool,
}

/// Runs the main job into `OUT.partial`, then swaps it in: an interrupted run never leaves a
/// half-written `OUT` that looks complete, and the results of the previous run are kept (one
/// generation) in `OUT.previous` instead of being overwritten.
fn reproduce(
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

/// The main job, writing into `out` (the staging folder).
fn reproduce_into(
    files: &[ModelFile],
    out: &Path,
    options: ReproduceOptions,
    budget: &exo_sim::Budget,
) -> Result<()> {
    let ReproduceOptions {
        csv_period_s,
        skip_convergence,
        controller_fmu,
        ..
    } = options;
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
        skip_convergence,
        (!options.skip_plants).then_some(options.rapier_iterations),
        budget,
    )?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    // The embedded controller FMU goes into the output folder: the results name a file that is
    // there (`fmu/exo_controller.fmu`), whichever folder the command ran from.
    let (fmu_path, fmu_shown) = match controller_fmu {
        Some(p) => {
            let shown = p.display().to_string();
            (p, shown)
        }
        None => {
            let dir = out.join("fmu");
            let path = fmu_loop::write_controller_fmu(&dir)?;
            let shown = format!("fmu/{}", fmu_loop::CONTROLLER_FMU_NAME);
            (path, shown)
        }
    };
    println!(
        "{} scenarios: {:.3e} integration steps, {:.0} MiB of recordings at most, {:.0} MiB of CSV (estimated)",
        loaded.len(),
        plan.steps(),
        plan.memory_bytes / MIB,
        plan.csv_bytes / MIB
    );
    let progress = progress::Progress::new(progress::units(plan.steps()), "steps");
    let stage = |label: &str| {
        progress.stage(label);
    };
    let done = |label: &str| progress.advance(progress::units(plan.steps_of(label)));
    let mut outcomes = Vec::new();
    let mut runs_json = Vec::new();
    for l in loaded {
        let sc = l.scenario.clone();
        let label = cost::run_label(&sc.id);
        stage(&label);
        let outcome = run::run(l)?;
        done(&label);
        let dir = out.join(&sc.id);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let stride = ((csv_period_s / sc.simulation.control_period_s).round() as usize).max(1);
        csv_out::write(&dir.join("timeseries.csv"), &outcome.recording, stride)?;
        let figures = figures::write_all(&dir, &outcome)?;
        let real_time_factor = sc.duration_s / outcome.loop_wall_time_s;
        let run_json = json!({
            "id": sc.id,
            "title": sc.title,
            "file": outcome.loaded.path.to_string(),
            "control_period_s": sc.simulation.control_period_s,
            "plant_substeps": sc.simulation.plant_substeps,
            "duration_s": sc.duration_s,
            "loop_wall_time_s": outcome.loop_wall_time_s,
            "real_time_factor": real_time_factor,
            "metrics": outcome.metrics,
            "passive_observers": outcome.passive,
            "ideal_tau_variation_nm_per_s": outcome.ideal_tau_variation_nm_per_s,
            "bounds": outcome.bounds.map(|b| json!({
                "epsilon": b.epsilon, "t_observer_s": b.t_observer, "t_reach_outer_s": b.t_reach_outer,
                "t_reach_inner_s": b.t_reach_inner, "t_reach_s": b.t_reach, "t_sliding_s": b.t_sliding,
                "t_total_eq48_s": b.t_total_eq48, "t_total_paper_s": b.t_total_paper,
            })),
        });
        write_json(&dir.join("metrics.json"), &run_json)?;
        progress.println(&format!(
            "scenario {:<4} {:>7} steps in {:.3} s ({:.0}x real time) -> {} ({} figures)",
            sc.id,
            outcome.recording.samples.len() - 1,
            outcome.loop_wall_time_s,
            real_time_factor,
            dir.display(),
            figures.len()
        ));
        runs_json.push(run_json);
        outcomes.push(outcome);
    }

    let claims = summary::claims(&outcomes);
    let scenario_4_1 = outcomes.iter().find(|o| o.loaded.scenario.id == "4.1");
    let fmu_comparison = match scenario_4_1 {
        Some(native) => {
            stage(cost::FMU_LABEL);
            let c = fmu_loop::compare(native, &fmu_path, &fmu_shown)?;
            done(cost::FMU_LABEL);
            progress.println(&format!(
                "scenario 4.1 with the controller FMU in the loop: {} ({:.3} s, {:.0}x real time)",
                if c.bit_identical {
                    "bit-identical to the native run".to_owned()
                } else {
                    format!("max |Δτ| = {:e} N·m", c.max_abs_tau_diff_nm)
                },
                c.loop_wall_time_s,
                c.real_time_factor
            ));
            Some(c)
        }
        None => None,
    };
    let plant_runs = match scenario_4_1 {
        Some(o) if !options.skip_plants => {
            let dir = out.join("plants");
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let plant_options = plants::PlantOptions {
                arm_file: &rigid_arm,
                rapier,
                controller_fmu: Some(&fmu_path),
                csv_stride: ((options.csv_period_s / o.loaded.scenario.simulation.control_period_s)
                    .round() as usize)
                    .max(1),
            };
            stage(cost::PLANTS_LABEL);
            let runs = plants::compare(&o.loaded, &plant_options, &dir)?;
            done(cost::PLANTS_LABEL);
            for r in &runs {
                progress.println(&format!(
                    "scenario 4.1 on the {:<24} settles (1e-3 rad) at {}, RMS e1 {:.2e} rad, mismatch share {:.1} %, {:.0}x real time{}",
                    r.plant,
                    r.tracking_settle_s
                        .last()
                        .and_then(|(_, t)| *t)
                        .map_or_else(|| "never".to_owned(), |t| format!("{t:.3} s")),
                    r.rms_e1_second_half_rad,
                    100.0 * r.mismatch_share,
                    r.real_time_factor,
                    r.fmu.as_ref().map_or_else(String::new, |f| format!(
                        ", FMU {}",
                        if f.bit_identical { "bit-identical".to_owned() } else { format!("max Δτ {:e}", f.max_abs_tau_diff_nm) }
                    ))
                ));
            }
            Some(runs)
        }
        _ => None,
    };
    let actuator_scenarios: Vec<&load::LoadedScenario> = plants::ACTUATOR_SCENARIOS
        .iter()
        .filter_map(|id| {
            outcomes
                .iter()
                .find(|o| o.loaded.scenario.id == *id)
                .map(|o| &o.loaded)
        })
        .collect();
    let actuator_runs = if options.skip_plants || actuator_scenarios.is_empty() {
        None
    } else {
        stage(cost::ACTUATORS_LABEL);
        let runs = plants::actuator_modes(&actuator_scenarios, &rigid_arm, &out.join("plants"))?;
        done(cost::ACTUATORS_LABEL);
        for run in &runs {
            let what = run.metrics.as_ref().map_or_else(
                || run.failure.clone().unwrap_or_default(),
                |r| {
                    format!(
                        "settles (1e-3 rad) at {}, peak τ applied {:.1} N·m, max |q − q_torque| {:.2e} rad",
                        r.tracking_settle_s
                            .last()
                            .and_then(|(_, t)| *t)
                            .map_or_else(|| "never".to_owned(), |t| format!("{t:.3} s")),
                        r.peak_abs_tau_applied_nm,
                        r.max_abs_q_diff_from_torque_rad
                    )
                },
            );
            progress.println(&format!(
                "scenario {:<18} on the Rapier arm, {:<18} {what}",
                run.scenario, run.actuator
            ));
        }
        Some(runs)
    };
    let mut convergence = Vec::new();
    if !skip_convergence {
        for o in &outcomes {
            let label = cost::study_label(&o.loaded.scenario.id);
            stage(&label);
            let study = convergence_outputs(&o.loaded, &out.join(&o.loaded.scenario.id))?;
            done(&label);
            progress.println(&format!(
                "convergence {:<4} default T = {:e} s, largest converged T = {}",
                study.scenario,
                study.default_period_s,
                study
                    .largest_converged_period_s
                    .map_or_else(|| "none".to_owned(), |t| format!("{t:e} s"))
            ));
            convergence.push(study);
        }
    }
    progress.finish();
    let mut md = String::from(
        "# Reproduction of Zhang et al. (2020), section 4\n\nEach claim of the paper beside the value measured \
         by `exofmu reproduce`. Per-scenario CSV, figures and metrics are in the folders named after the \
         scenario ids.\n\n## Claims\n\n",
    );
    md.push_str(&summary::markdown_table(&claims));
    md.push_str("\n## Runs\n\n| scenario | title | T (s) | sub-steps | loop wall time (s) | real-time factor |\n|---|---|---|---|---|---|\n");
    for r in &runs_json {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.0} |\n",
            r["id"].as_str().unwrap_or("?"),
            r["title"].as_str().unwrap_or("?"),
            r["control_period_s"],
            r["plant_substeps"],
            r["loop_wall_time_s"].as_f64().unwrap_or(f64::NAN),
            r["real_time_factor"].as_f64().unwrap_or(f64::NAN)
        ));
    }
    if !convergence.is_empty() {
        md.push_str("\n## Step-size convergence\n\n| scenario | default T (s) | largest converged T (s) | details |\n|---|---|---|---|\n");
        for c in &convergence {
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
    md.push_str(&fmu_loop::markdown(fmu_comparison.as_ref()));
    if let (Some(runs), Some(o)) = (&plant_runs, scenario_4_1) {
        md.push_str(&plants::markdown(runs, o.loaded.scenario.duration_s));
        md.push_str("\nFigure and data: `plants/tracking.png`, `plants/plants.json`.\n");
    }
    if let Some(runs) = &actuator_runs {
        md.push_str(&plants::actuator_markdown(runs));
        md.push_str("\nData: `plants/actuators.json`.\n");
    }
    write_text(&out.join("summary.md"), &md)?;
    write_json(
        &out.join("summary.json"),
        &json!({
            "claims": claims,
            "runs": runs_json,
            "convergence": convergence,
            "fmu_in_the_loop": fmu_comparison,
            "plants": plant_runs,
            "rapier_actuators": actuator_runs,
        }),
    )?;
    println!("summary -> {}", out.join("summary.md").display());
    for c in &claims {
        println!("  [{:?}] {} — {}", c.verdict, c.claim, c.measured);
    }
    Ok(())
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = cli
        .budget
        .budget()
        .and_then(|budget| run_command(cli.command, &budget));
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", errors::one_line(&e));
            std::process::ExitCode::from(errors::exit_code(&e))
        }
    }
}

fn run_command(command: Command, budget: &exo_sim::Budget) -> Result<()> {
    match command {
        Command::Compare { file, out, force } => {
            compare::run(&ModelFile::parse(&file)?, &out, force, budget)
        }
        Command::Sweep(SweepCommand::Run {
            campaign,
            out,
            shard,
            resume,
            force,
            threads,
        }) => {
            let shard = exo_campaign::Shard::parse(&shard)?;
            if let Some(n) = threads {
                // Each worker is an OS thread with its own stack: a typo must not spawn millions.
                if !(1..=MAX_THREADS).contains(&n) {
                    anyhow::bail!("--threads must be 1..={MAX_THREADS}, got {n}");
                }
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build_global()
                    .context("cannot start the worker threads")?;
            }
            let loaded = sweep::load_campaign(&ModelFile::parse(&campaign)?)?;
            sweep::run(
                &loaded,
                &sweep::SweepArgs {
                    out,
                    shard,
                    resume,
                    force,
                },
                budget,
            )
        }
        Command::Sweep(SweepCommand::Merge {
            campaign,
            shards,
            out,
            force,
        }) => {
            let loaded = sweep::load_campaign(&ModelFile::parse(&campaign)?)?;
            sweep::merge_files(&loaded, &shards, &out, force)
        }
        Command::Reproduce {
            scenarios,
            scenario_files,
            out,
            options,
            view,
        } => {
            let files = match (scenario_files.is_empty(), scenarios) {
                (false, _) => scenario_files
                    .iter()
                    .map(|f| ModelFile::parse(f))
                    .collect::<Result<_>>()?,
                (true, Some(dir)) => load::scenario_files(&dir)?,
                (true, None) => models::default_scenarios(),
            };
            let arm = ModelFile::parse(&options.rigid_arm).context("--rigid-arm")?;
            reproduce(&files, &out, options, budget)?;
            if view {
                view::write_pages(&out, &arm)?;
            }
            Ok(())
        }
        Command::Scenarios(ScenariosCommand::List) => {
            print!("{}", models::listing());
            Ok(())
        }
        Command::Scenarios(ScenariosCommand::Show { name }) => {
            print!("{}", models::find(&name)?.read()?);
            Ok(())
        }
        Command::Scenarios(ScenariosCommand::Write { name, out, force }) => {
            for path in models::write_out(&models::find(&name)?, &out, force)? {
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Fmu(FmuCommand::Export { out }) => {
            println!("{}", fmu_loop::write_controller_fmu(&out)?.display());
            Ok(())
        }
        Command::View { run, arm, out } => {
            let arm = ModelFile::parse(&arm).context("--arm")?;
            let page = view::write_page(&run, &arm, out.as_deref())?;
            println!("page {}", page.display());
            Ok(())
        }
        Command::Simulate {
            fmu,
            stop_time,
            step,
            start_time,
            input,
            output,
            start,
            outputs,
        } => simulate::simulate(&simulate::SimulateArgs {
            fmu,
            start_time_s: start_time,
            stop_time_s: stop_time,
            step_s: step,
            input,
            output,
            start_values: start,
            outputs,
            budget: *budget,
        }),
        Command::System(SystemCommand::Export {
            out,
            plant,
            fmu_dir,
            step,
            stop_time,
        }) => system::export(&out, &fmu_dir, plant, step, stop_time, budget),
        Command::System(SystemCommand::Run {
            file,
            output,
            jacobi,
        }) => {
            if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
            }
            system::run(&file, &output, jacobi, budget)
        }
        Command::Convergence { scenario, out } => {
            let loaded = load::load_scenario(&ModelFile::parse(&scenario)?)?;
            let (steps, memory) = cost::study_cost(&loaded.scenario);
            let (keys, values) = (
                "duration_s, simulation.control_period_s",
                format!(
                    "{} s, {} s",
                    exo_sim::show(loaded.scenario.duration_s),
                    exo_sim::show(loaded.scenario.simulation.control_period_s)
                ),
            );
            budget.check(exo_sim::Limit::Steps, steps, keys, &values)?;
            budget.check(exo_sim::Limit::Memory, memory, keys, &values)?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            let study = convergence_outputs(&loaded, &out)?;
            print!("{}", convergence::markdown(&study));
            Ok(())
        }
    }
}
