//! `exofmu`: reproduces the simulations of section 4 of Zhang et al. (2020) and runs scenarios.
//!
//! `exofmu reproduce` runs every scenario in `models/scenarios/`, and writes per scenario a CSV time
//! series, PNG figures equivalent to the paper's Figs 4-12 and the metrics, then a summary that
//! puts each claim of the paper beside the measured value, and a step-size convergence study.

mod compare;
mod convergence;
mod csv_out;
mod figures;
mod fmu_loop;
mod load;
mod plants;
mod plots;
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

#[derive(Parser)]
#[command(
    name = "exofmu",
    version,
    about = "Fixed-time exoskeleton control: reproduce the paper, run scenarios"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's scenarios: CSV, figures, metrics, claims summary and convergence study.
    Reproduce {
        /// Folder of scenario files (every *.toml in it is run).
        #[arg(long, default_value = "models/scenarios")]
        scenarios: PathBuf,
        /// Run only these scenario files instead of the folder (repeatable).
        #[arg(long = "scenario")]
        scenario_files: Vec<PathBuf>,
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
        /// Arm file that poses the recorded q(t).
        #[arg(long, default_value = "models/arms/puma560-5dof-paper.toml")]
        arm: PathBuf,
        /// Page to write [default: RUN/view.html].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run any FMI 2.0 Co-Simulation FMU with inputs from CSV and outputs to CSV (like `fmpy simulate`).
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
        /// The comparison file (`models/campaigns/robustness.toml`).
        file: PathBuf,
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
        /// The scenario file.
        #[arg(long)]
        scenario: PathBuf,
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
        /// The campaign file (`models/campaigns/*.toml`).
        campaign: PathBuf,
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
        campaign: PathBuf,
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
    /// Controller FMU for the FMU-in-the-loop run of scenario 4.1 [default:
    /// target/fmu/exo_controller.fmu when it exists; build it with `bash fmu/exo_controller/build.sh`].
    #[arg(long)]
    controller_fmu: Option<PathBuf>,
    /// Arm file of the rigid-body and Rapier plants that scenario 4.1 is also run on.
    #[arg(long, default_value = "models/arms/puma560-5dof-paper.toml")]
    rigid_arm: PathBuf,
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
fn reproduce(files: &[PathBuf], out: &Path, options: ReproduceOptions) -> Result<()> {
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
    reproduce_into(files, &staging, options)?;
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
fn reproduce_into(files: &[PathBuf], out: &Path, options: ReproduceOptions) -> Result<()> {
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
    if !options.skip_plants {
        rapier.validate().context("--rapier-iterations")?;
        exo_rigid::ArmDescription::load(&options.rigid_arm)
            .with_context(|| format!("--rigid-arm {}", options.rigid_arm.display()))?;
    }
    let loaded: Vec<load::LoadedScenario> = files
        .iter()
        .map(|f| load::load_scenario(f))
        .collect::<Result<_>>()?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut outcomes = Vec::new();
    let mut runs_json = Vec::new();
    for l in loaded {
        let sc = l.scenario.clone();
        let outcome = run::run(l)?;
        let dir = out.join(&sc.id);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let stride = ((csv_period_s / sc.simulation.control_period_s).round() as usize).max(1);
        csv_out::write(&dir.join("timeseries.csv"), &outcome.recording, stride)?;
        let figures = figures::write_all(&dir, &outcome)?;
        let real_time_factor = sc.duration_s / outcome.loop_wall_time_s;
        let run_json = json!({
            "id": sc.id,
            "title": sc.title,
            "file": outcome.loaded.path,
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
        println!(
            "scenario {:<4} {:>7} steps in {:.3} s ({:.0}x real time) -> {} ({} figures)",
            sc.id,
            outcome.recording.samples.len() - 1,
            outcome.loop_wall_time_s,
            real_time_factor,
            dir.display(),
            figures.len()
        );
        runs_json.push(run_json);
        outcomes.push(outcome);
    }

    let claims = summary::claims(&outcomes);
    let fmu_path = controller_fmu.or_else(|| {
        let default = PathBuf::from(fmu_loop::DEFAULT_FMU);
        default.is_file().then_some(default)
    });
    let scenario_4_1 = outcomes.iter().find(|o| o.loaded.scenario.id == "4.1");
    let fmu_comparison = match (scenario_4_1, &fmu_path) {
        (Some(native), Some(path)) => {
            let c = fmu_loop::compare(native, path)?;
            println!(
                "scenario 4.1 with the controller FMU in the loop: {} ({:.3} s, {:.0}x real time)",
                if c.bit_identical {
                    "bit-identical to the native run".to_owned()
                } else {
                    format!("max |Δτ| = {:e} N·m", c.max_abs_tau_diff_nm)
                },
                c.loop_wall_time_s,
                c.real_time_factor
            );
            Some(c)
        }
        _ => None,
    };
    let plant_runs = match scenario_4_1 {
        Some(o) if !options.skip_plants => {
            let dir = out.join("plants");
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let plant_options = plants::PlantOptions {
                arm_file: &options.rigid_arm,
                rapier,
                controller_fmu: fmu_path.as_deref(),
            };
            let runs = plants::compare(&o.loaded, &plant_options, &dir)?;
            for r in &runs {
                println!(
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
                );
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
        let runs =
            plants::actuator_modes(&actuator_scenarios, &options.rigid_arm, &out.join("plants"))?;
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
            println!(
                "scenario {:<18} on the Rapier arm, {:<18} {what}",
                run.scenario, run.actuator
            );
        }
        Some(runs)
    };
    let mut convergence = Vec::new();
    if !skip_convergence {
        for o in &outcomes {
            let study = convergence_outputs(&o.loaded, &out.join(&o.loaded.scenario.id))?;
            println!(
                "convergence {:<4} default T = {:e} s, largest converged T = {}",
                study.scenario,
                study.default_period_s,
                study
                    .largest_converged_period_s
                    .map_or_else(|| "none".to_owned(), |t| format!("{t:e} s"))
            );
            convergence.push(study);
        }
    }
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
    match run_command(Cli::parse().command) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run_command(command: Command) -> Result<()> {
    match command {
        Command::Compare { file, out, force } => compare::run(&file, &out, force),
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
                if n == 0 {
                    anyhow::bail!("--threads must be ≥ 1");
                }
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build_global()
                    .context("cannot start the worker threads")?;
            }
            let loaded = sweep::load_campaign(&campaign)?;
            sweep::run(
                &loaded,
                &sweep::SweepArgs {
                    out,
                    shard,
                    resume,
                    force,
                },
            )
        }
        Command::Sweep(SweepCommand::Merge {
            campaign,
            shards,
            out,
            force,
        }) => {
            let loaded = sweep::load_campaign(&campaign)?;
            sweep::merge_files(&loaded, &shards, &out, force)
        }
        Command::Reproduce {
            scenarios,
            scenario_files,
            out,
            options,
            view,
        } => {
            let files = if scenario_files.is_empty() {
                load::scenario_files(&scenarios)?
            } else {
                scenario_files
            };
            let arm = options.rigid_arm.clone();
            reproduce(&files, &out, options)?;
            if view {
                view::write_pages(&out, &arm)?;
            }
            Ok(())
        }
        Command::View { run, arm, out } => {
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
        }),
        Command::System(SystemCommand::Export {
            out,
            plant,
            fmu_dir,
            step,
            stop_time,
        }) => system::export(&out, &fmu_dir, plant, step, stop_time),
        Command::System(SystemCommand::Run {
            file,
            output,
            jacobi,
        }) => {
            if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
            }
            system::run(&file, &output, jacobi)
        }
        Command::Convergence { scenario, out } => {
            let loaded = load::load_scenario(&scenario)?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            let study = convergence_outputs(&loaded, &out)?;
            print!("{}", convergence::markdown(&study));
            Ok(())
        }
    }
}
