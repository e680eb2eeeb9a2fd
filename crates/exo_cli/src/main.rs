//! `exofmu`: reproduces the simulations of section 4 of Zhang et al. (2020) and runs scenarios.
//!
//! `exofmu reproduce` runs every scenario of `models/scenarios/` (compiled into the binary), and
//! writes per scenario a CSV time series, PNG figures equivalent to the paper's Figs 4-12 and the
//! metrics, then a summary that puts each claim of the paper beside the measured value, a
//! step-size convergence study, and scenario 4.1 with the controller FMU (also compiled in) on
//! three plants.

mod arm_figures;
mod arm_run;
mod compare;
mod convergence;
mod cost;
mod csv_out;
mod errors;
mod figures;
mod files;
mod fmu_arm;
mod fmu_loop;
mod load;
mod models;
mod plants;
mod plots;
mod progress;
mod reproduce;
mod run;
mod simulate;
mod slurm;
mod summary;
mod sweep;
mod system;
mod view;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

use crate::models::ModelFile;
use crate::reproduce::{convergence_outputs, reproduce, ReproduceOptions};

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
    /// Run one scenario with the native controller: a URDF arm (`[model] nominal_arm_file`,
    /// `plant_arm_file`; 1 to 7 joints) on the rigid-body and Rapier plants, or the paper's
    /// closed-form plant (`plant_constants`, 5 joints): `OUT/<scenario id>/<plant>/timeseries.csv`
    /// and `metrics.json`.
    Run {
        /// The scenario file (a path or `embedded:models/scenarios/NAME.toml`).
        scenario: String,
        /// Which plants [default: `all` for a URDF plant, `analytic` for the closed form].
        #[arg(long, value_enum)]
        plant: Option<arm_run::PlantChoice>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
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
    /// Write (and with --submit, submit) a Slurm array job, one shard per task, and a merge job
    /// that runs after them.
    Slurm(slurm::SlurmArgs),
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
    /// Pack the controller FMUs for an arm (exo_arm_controller), FMI 2.0 (--out X.fmu) and FMI 3.0
    /// (X-fmi3.fmu beside it): the arm file and the URDF it names into resources/, the variables
    /// sized to its joints (`q[1]..q[N]`; in FMI 3.0 arrays of N), the parameters from a scenario
    /// (or the documented defaults; docs/own-arm.md).
    Arm(fmu_arm::ArmFmuArgs),
    /// Pack the plant FMUs for an arm (exo_arm_plant, the rigid-body plant with RK4), FMI 2.0
    /// (--out X.fmu) and FMI 3.0 (X-fmi3.fmu beside it): the arm file and the URDF it names into
    /// resources/, the variables sized to its joints, the start values from a scenario's plant
    /// (or the table's defaults; docs/own-arm.md).
    ArmPlant(fmu_arm::ArmFmuArgs),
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
        #[arg(long, default_value_t = exo_sim::PAPER_CONTROL_PERIOD_S)]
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
            start_threads(threads)?;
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
        Command::Sweep(SweepCommand::Slurm(args)) => slurm::run(&args, budget),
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
        } => reproduce_command(&scenario_files, scenarios, &out, options, view, budget),
        Command::Run {
            scenario,
            plant,
            out,
        } => arm_run::run(&ModelFile::parse(&scenario)?, plant, &out, budget),
        Command::Scenarios(command) => scenarios_command(command),
        Command::Fmu(FmuCommand::Export { out }) => {
            println!("{}", fmu_loop::write_controller_fmu(&out)?.display());
            Ok(())
        }
        Command::Fmu(FmuCommand::Arm(args)) => fmu_arm::run(fmu_arm::ArmFmu::Controller, &args),
        Command::Fmu(FmuCommand::ArmPlant(args)) => fmu_arm::run(fmu_arm::ArmFmu::Plant, &args),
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
        Command::Convergence { scenario, out } => convergence_command(&scenario, &out, budget),
    }
}

/// `exofmu scenarios list|show|write`: the embedded scenarios, listed, printed or written out.
fn scenarios_command(command: ScenariosCommand) -> Result<()> {
    match command {
        ScenariosCommand::List => print!("{}", models::listing()),
        ScenariosCommand::Show { name } => print!("{}", models::find(&name)?.read()?),
        ScenariosCommand::Write { name, out, force } => {
            for path in models::write_out(&models::find(&name)?, &out, force)? {
                println!("{}", path.display());
            }
        }
    }
    Ok(())
}

/// `sweep run --threads N`: the global worker pool of N threads (rayon's default without it).
fn start_threads(threads: Option<usize>) -> Result<()> {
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
    Ok(())
}

/// `exofmu reproduce`: the scenarios named (files, a folder, or the embedded defaults), then the
/// pages with `--view`.
fn reproduce_command(
    scenario_files: &[String],
    scenarios: Option<PathBuf>,
    out: &Path,
    options: ReproduceOptions,
    view: bool,
    budget: &exo_sim::Budget,
) -> Result<()> {
    let files = match (scenario_files.is_empty(), scenarios) {
        (false, _) => scenario_files
            .iter()
            .map(|f| ModelFile::parse(f))
            .collect::<Result<_>>()?,
        (true, Some(dir)) => load::scenario_files(&dir)?,
        (true, None) => models::default_scenarios(),
    };
    let arm = ModelFile::parse(&options.rigid_arm).context("--rigid-arm")?;
    reproduce(&files, out, options, budget)?;
    if view {
        view::write_pages(out, &arm)?;
    }
    Ok(())
}

/// `exofmu convergence`: the study's cost against the budget, then the study into `out`.
fn convergence_command(scenario: &str, out: &Path, budget: &exo_sim::Budget) -> Result<()> {
    let loaded = load::load_scenario(&ModelFile::parse(scenario)?)?;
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
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let study = convergence_outputs(&loaded, out)?;
    print!("{}", convergence::markdown(&study));
    Ok(())
}
