//! `exofmu compare`: baseline controllers against the paper's design under model mismatch, sensor
//! noise, torque limits, measurement delay and control rates (`models/campaigns/robustness.toml`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use exo_campaign::ControllerSpec;
use exo_model::{ClosedFormArm, N_JOINTS};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::metrics::{self, second_half};
use exo_sim::{
    merge_toml, AnalyticPlant, Budget, Limit, Plant, Recording, RunMetrics, Sample, Scenario,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::files::write_atomically;
use crate::load::{load_merged_table, load_scenario, LoadedScenario};
use crate::models::{load_arm, ModelFile};
use crate::plots::{self, Panel, Series};

mod trade;
mod tune;

/// Which plant a condition runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantChoice {
    /// The scenario's closed-form plant.
    #[default]
    Paper,
    /// The URDF arm's rigid-body model, RK4.
    Rigid,
    /// The URDF arm in Rapier.
    Rapier,
}

/// One condition: an overlay on the base scenario and the plant.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Row name.
    pub label: String,
    /// Scenario keys to change.
    #[serde(default)]
    pub overlay: toml::Table,
    /// Which plant.
    #[serde(default)]
    pub plant: PlantChoice,
    /// Factor on the plant's inertia constants (the nominal model keeps the base ones).
    pub plant_inertia_scale: Option<f64>,
}

/// The comparison file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// Identifier.
    pub name: String,
    /// Title of the written README.
    pub title: String,
    /// What the comparison shows (Markdown, printed under the title).
    #[serde(default)]
    pub description: String,
    /// What the tables mean (Markdown, printed after the figures); its numbers carry the docs
    /// check's `<!-- from: ... -->` markers, so a regenerated table that disagrees fails the check.
    #[serde(default)]
    pub closing_note: String,
    /// Base scenario, relative to this file.
    pub base_scenario: String,
    /// Arm file of the rigid and Rapier plants, relative to this file.
    pub rigid_arm: String,
    /// Rapier substeps per control period.
    pub rapier_solver_iterations: usize,
    /// Band of the observer's settling time, max |d − v_o| (rad/s²).
    #[serde(default = "default_observer_tolerance")]
    pub observer_tolerance: f64,
    /// The joint whose torque the figure shows (1-based).
    #[serde(default = "default_figure_joint")]
    pub figure_joint: usize,
    /// A drive's torque limits (N·m): every cell reports max |τ_i| / budget_i against them, and
    /// the `torque_budget` rule tunes to them.
    pub torque_budget_nm: Option<[f64; N_JOINTS]>,
    /// The search of the tuned controllers.
    pub tuning: Option<tune::TuningGrid>,
    /// Controllers whose gains a search finds (the first columns).
    #[serde(default)]
    pub tuned: Vec<tune::TunedController>,
    /// The controllers (columns, after the tuned ones).
    pub controllers: Vec<ControllerSpec>,
    /// The conditions (rows).
    pub conditions: Vec<Condition>,
}

fn default_observer_tolerance() -> f64 {
    0.1
}

fn default_figure_joint() -> usize {
    2
}

/// The figures of merit of one (condition, controller) run.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// Condition label.
    pub condition: String,
    /// Controller label.
    pub controller: String,
    /// max over joints of the RMS of e1 over the second half of the run (rad).
    pub rms_e1_rad: Option<f64>,
    /// Slowest joint's settling time into each of the base scenario's tracking bands:
    /// (band in rad, time in s or `None` if a joint never settles).
    pub settle_s: Vec<(f64, Option<f64>)>,
    /// max |τ| (N·m).
    pub peak_abs_tau_nm: Option<f64>,
    /// Total variation of τ per second over the second half, summed over joints (N·m/s).
    pub chattering_nm_per_s: Option<f64>,
    /// When max |τ_i| happened (s).
    pub peak_tau_time_s: Option<f64>,
    /// max over joints of the RMS sample-to-sample change |τ_i(k+1) − τ_i(k)| over the second half
    /// (N·m): the amplitude of the switching.
    pub switching_amplitude_nm: Option<f64>,
    /// The chattering index of each part of τ (reach, switching, observer compensation), same
    /// definition as `chattering_nm_per_s` (N·m/s).
    pub chattering_by_term_nm_per_s: Option<[f64; 3]>,
    /// max |τ_i| of each part (reach, switching, observer) over the run (N·m).
    pub peak_by_term_nm: Option<[f64; 3]>,
    /// Slowest joint's settling time of |d − v_o| into the comparison's observer band (s), for laws
    /// with an observer.
    pub observer_settle_s: Option<f64>,
    /// max over the run of max_i |τ_i| / limit_i, if the scenario has torque limits.
    pub max_torque_over_limit: Option<f64>,
    /// max over the run of max_i |τ_i| / budget_i against the comparison's `torque_budget_nm`.
    pub peak_over_budget: Option<f64>,
    /// max over joints of the RMS of τ_i over the run (N·m).
    pub rms_tau_nm: Option<f64>,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// Why the run failed.
    pub error: Option<String>,
}

struct Prepared {
    comparison: Comparison,
    base: LoadedScenario,
    base_table: toml::Table,
    arm: ArmDescription,
    rigid: RigidBodyModel<N_JOINTS>,
}

fn load(path: &ModelFile) -> Result<Prepared> {
    let text = path.read()?;
    let comparison: Comparison =
        toml::from_str(&text).with_context(|| format!("comparison file {path}"))?;
    let context = |key: &str| format!("comparison file {path}: key `{key}`");
    let base_path = path
        .resolve(&comparison.base_scenario)
        .with_context(|| context("base_scenario"))?;
    let base = load_scenario(&base_path).with_context(|| context("base_scenario"))?;
    let base_table = load_merged_table(&base_path)?;
    let arm_path = path
        .resolve(&comparison.rigid_arm)
        .with_context(|| context("rigid_arm"))?;
    let arm = load_arm(&arm_path).with_context(|| context("rigid_arm"))?;
    let rigid = RigidBodyModel::<N_JOINTS>::new(&arm)?;
    if !(comparison.observer_tolerance.is_finite() && comparison.observer_tolerance > 0.0) {
        bail!(
            "comparison file {}: key `observer_tolerance` must be finite and > 0",
            path
        );
    }
    if !(1..=N_JOINTS).contains(&comparison.figure_joint) {
        bail!(
            "comparison file {}: key `figure_joint` must be 1..={N_JOINTS}",
            path
        );
    }
    if comparison.controllers.is_empty() || comparison.conditions.is_empty() {
        bail!(
            "comparison file {}: needs at least one [[controllers]] and one [[conditions]]",
            path
        );
    }
    if let Some(b) = comparison.torque_budget_nm {
        if let Some(j) = b.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            bail!(
                "comparison file {path}: key `torque_budget_nm`: each entry must be finite and > 0 (joint {}: {})",
                j + 1,
                b[j]
            );
        }
    }
    let mut labels: Vec<&str> = comparison.tuned.iter().map(|t| t.label.as_str()).collect();
    labels.extend(comparison.controllers.iter().map(|c| c.label.as_str()));
    labels.sort_unstable();
    if let Some(w) = labels.windows(2).find(|w| w[0] == w[1]) {
        bail!(
            "comparison file {path}: two controllers are labelled `{}`",
            w[0]
        );
    }
    for (i, c) in comparison.conditions.iter().enumerate() {
        if let Some(f) = c.plant_inertia_scale {
            if !(f.is_finite() && f > 0.0) {
                bail!(
                    "comparison file {}: key `conditions[{i}].plant_inertia_scale` must be finite and > 0 (got {f})",
                    path
                );
            }
        }
    }
    Ok(Prepared {
        comparison,
        base,
        base_table,
        arm,
        rigid,
    })
}

fn run_on<P: Plant>(
    scenario: &Scenario,
    nominal: &exo_model::PaperConstants,
    plant: P,
) -> Result<Recording> {
    let mut setup = scenario.build_with_plant(nominal, plant)?;
    Ok(setup.run()?)
}

/// The scenario of one (condition, controller) cell: the base, the condition's overlay, the
/// controller's.
fn cell_scenario(
    prep: &Prepared,
    condition: &Condition,
    spec: &ControllerSpec,
) -> Result<Scenario> {
    let mut table = prep.base_table.clone();
    merge_toml(&mut table, condition.overlay.clone());
    merge_toml(&mut table, spec.scenario_overlay());
    Ok(Scenario::from_table(table)?)
}

/// Steps of one cell's run (Rapier conditions step the comparison's iterations per period) and
/// the bytes of its recording; `None` when its scenario is invalid (the cell reports that).
fn cell_cost(prep: &Prepared, condition: &Condition, spec: &ControllerSpec) -> Option<(f64, f64)> {
    let sc = cell_scenario(prep, condition, spec).ok()?;
    let per_period = match condition.plant {
        PlantChoice::Rapier => prep.comparison.rapier_solver_iterations as f64,
        PlantChoice::Paper | PlantChoice::Rigid => f64::from(sc.simulation.plant_substeps),
    };
    let c = sc.cost_at(sc.simulation.control_period_s, per_period);
    Some((c.steps, c.memory_bytes))
}

/// Refuses a comparison over `budget`: its runs, the steps of every cell together (the error
/// names the costliest cell), and the recordings held at once (the first condition's are kept for
/// the figure, one more per worker thread).
fn check_budget(prep: &Prepared, path: &ModelFile, budget: &Budget) -> Result<()> {
    let c = &prep.comparison;
    // The tuned columns cost what any law does on the same scenario: gains change no step count.
    let columns: Vec<ControllerSpec> = tune::placeholders(&c.tuned)
        .into_iter()
        .chain(c.controllers.iter().cloned())
        .collect();
    let (tuning_runs, tuning_steps) = tune::cost(prep)?;
    let runs = c.conditions.len() as f64 * columns.len() as f64 + tuning_runs;
    budget.check(
        Limit::Runs,
        runs,
        &format!(
            "comparison file {path}: [[conditions]] × ([[tuned]] + [[controllers]]) + tuning runs"
        ),
        &format!("{} × {} + {tuning_runs}", c.conditions.len(), columns.len()),
    )?;
    let (mut steps, mut kept, mut largest) = (tuning_steps, 0.0, 0.0_f64);
    let mut costliest = (0.0, "", "");
    for (i, condition) in c.conditions.iter().enumerate() {
        for spec in &columns {
            let Some((s, m)) = cell_cost(prep, condition, spec) else {
                continue;
            };
            steps += s;
            largest = largest.max(m);
            if i == 0 {
                kept += m;
            }
            if s > costliest.0 {
                costliest = (s, condition.label.as_str(), spec.label.as_str());
            }
        }
    }
    let keys = format!(
        "comparison file {path}: duration_s, simulation.control_period_s, plant sub-steps of every cell"
    );
    let values = format!(
        "costliest cell `{}` × `{}` with {:.3e} steps",
        costliest.1, costliest.2, costliest.0
    );
    budget.check(Limit::Steps, steps, &keys, &values)?;
    let memory = kept + rayon::current_num_threads() as f64 * largest;
    budget.check(Limit::Memory, memory, &keys, &values)?;
    Ok(())
}

/// Runs one cell's scenario on its plant; `limits` gets the scenario's torque limits (for the
/// cell's torque-over-limit figure, also when the run fails).
fn run_cell(
    prep: &Prepared,
    condition: &Condition,
    spec: &ControllerSpec,
    limits: &mut Option<[f64; N_JOINTS]>,
) -> Result<Recording> {
    let scenario = cell_scenario(prep, condition, spec)?;
    *limits = scenario
        .control
        .actuator
        .as_ref()
        .map(|a| a.torque_limits_nm);
    let b = &prep.base;
    let plant_constants = match condition.plant_inertia_scale {
        Some(f) => b.plant_constants.with_inertia_scaled(f),
        None => b.plant_constants.clone(),
    };
    let (load, initial, substeps) = (
        scenario.plant_load(),
        scenario.initial_arm_state(),
        scenario.simulation.plant_substeps,
    );
    match condition.plant {
        PlantChoice::Paper => {
            let arm = ClosedFormArm::new(scenario.model.plant_variant, &plant_constants);
            run_on(
                &scenario,
                &b.nominal_constants,
                AnalyticPlant::new(arm, load, substeps, initial),
            )
        }
        PlantChoice::Rigid => run_on(
            &scenario,
            &b.nominal_constants,
            AnalyticPlant::new(prep.rigid, load, substeps, initial),
        ),
        PlantChoice::Rapier => {
            let settings = RapierSettings {
                num_solver_iterations: prep.comparison.rapier_solver_iterations,
            };
            let plant = RapierArm::new(&prep.arm, settings, load, initial)?;
            run_on(&scenario, &b.nominal_constants, plant)
        }
    }
}

fn cell(
    prep: &Prepared,
    condition: &Condition,
    spec: &ControllerSpec,
) -> (Cell, Option<Recording>) {
    let started = Instant::now();
    let mut limits: Option<[f64; N_JOINTS]> = None;
    let result = run_cell(prep, condition, spec, &mut limits);
    let tolerances = &prep.base.scenario.metrics.tracking_tolerances_rad;
    let wall_time_s = started.elapsed().as_secs_f64();
    let base = Cell {
        condition: condition.label.clone(),
        controller: spec.label.clone(),
        rms_e1_rad: None,
        settle_s: Vec::new(),
        peak_abs_tau_nm: None,
        chattering_nm_per_s: None,
        peak_tau_time_s: None,
        switching_amplitude_nm: None,
        chattering_by_term_nm_per_s: None,
        peak_by_term_nm: None,
        observer_settle_s: None,
        max_torque_over_limit: None,
        peak_over_budget: None,
        rms_tau_nm: None,
        wall_time_s,
        error: None,
    };
    match result {
        Ok(rec) => {
            let m =
                RunMetrics::compute(&rec.samples, tolerances, prep.comparison.observer_tolerance);
            let end = rec.samples.last().map_or(0.0, |s| s.t_s);
            let late = second_half(&rec.samples);
            let span = (end - late.first().map_or(end, |s| s.t_s)).max(f64::MIN_POSITIVE);
            let (i_peak, _) = m
                .peak_abs_tau_nm
                .iter()
                .enumerate()
                .fold(
                    (0, 0.0),
                    |acc, (i, v)| if *v > acc.1 { (i, *v) } else { acc },
                );
            let over_limit =
                limits.map(|l| metrics::peak_over_limit(rec.samples.iter().map(|s| &s.tau), &l));
            let has_observer = spec.has_observer();
            let rms_e1 = metrics::max_joint_rms(late, |s| s.e1);
            (
                Cell {
                    rms_e1_rad: Some(rms_e1),
                    settle_s: m
                        .tracking
                        .iter()
                        .map(|t| (t.tolerance, t.worst_s()))
                        .collect(),
                    peak_abs_tau_nm: Some(m.peak_abs_tau_nm.iter().copied().fold(0.0, f64::max)),
                    chattering_nm_per_s: Some(m.chattering_nm_per_s.iter().sum()),
                    peak_tau_time_s: Some(m.peak_tau_time_s[i_peak]),
                    switching_amplitude_nm: Some(metrics::max_joint_step_rms(late, |s| s.tau)),
                    chattering_by_term_nm_per_s: Some([
                        metrics::variation_rate(late, span, |s| s.tau_terms.reach),
                        metrics::variation_rate(late, span, |s| s.tau_terms.switching),
                        metrics::variation_rate(late, span, |s| s.tau_terms.observer),
                    ]),
                    peak_by_term_nm: Some([
                        metrics::peak(&rec.samples, |s| s.tau_terms.reach),
                        metrics::peak(&rec.samples, |s| s.tau_terms.switching),
                        metrics::peak(&rec.samples, |s| s.tau_terms.observer),
                    ]),
                    observer_settle_s: if has_observer {
                        m.observer
                            .settle_s
                            .iter()
                            .try_fold(0.0_f64, |acc, t| t.map(|t| acc.max(t)))
                    } else {
                        None
                    },
                    max_torque_over_limit: over_limit,
                    peak_over_budget: prep
                        .comparison
                        .torque_budget_nm
                        .map(|b| metrics::peak_over_limit(rec.samples.iter().map(|s| &s.tau), &b)),
                    rms_tau_nm: Some(metrics::max_joint_rms(&rec.samples, |s| s.tau)),
                    ..base
                },
                Some(rec),
            )
        }
        Err(e) => (
            Cell {
                error: Some(format!("{e:#}")),
                ..base
            },
            None,
        ),
    }
}

fn fmt_opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or_else(|| "—".to_owned(), f)
}

/// One table of the README: its title and how a cell prints.
type Table = (&'static str, Box<dyn Fn(&Cell) -> String>);

/// The README's tables, one per figure of merit.
fn tables() -> Vec<Table> {
    let sci = |v: f64| format!("{v:.3e}");
    let three = |v: [f64; 3]| format!("{:.2e} / {:.2e} / {:.2e}", v[0], v[1], v[2]);
    vec![
        (
            "Tracking RMS of e1, second half (rad)",
            Box::new(|x: &Cell| fmt_opt(x.rms_e1_rad, |v| format!("{v:.2e}"))),
        ),
        (
            "Settling time into each band (s)",
            Box::new(|x: &Cell| {
                x.settle_s
                    .iter()
                    .map(|(_, t)| fmt_opt(*t, |v| format!("{v:.3}")))
                    .collect::<Vec<_>>()
                    .join(" / ")
            }),
        ),
        (
            "Peak |τ| (N·m)",
            Box::new(move |x: &Cell| fmt_opt(x.peak_abs_tau_nm, sci)),
        ),
        (
            "When the peak happens (s)",
            Box::new(|x: &Cell| fmt_opt(x.peak_tau_time_s, |v| format!("{v:.4}"))),
        ),
        (
            "RMS of τ_i over the run, worst joint (N·m)",
            Box::new(move |x: &Cell| fmt_opt(x.rms_tau_nm, sci)),
        ),
        (
            "Torque budget: max_k max_i |τ_i| / budget_i (budget: the comparison's torque_budget_nm)",
            Box::new(|x: &Cell| fmt_opt(x.peak_over_budget, |v| format!("{v:.3}"))),
        ),
        (
            "Chattering index (N·m/s)",
            Box::new(move |x: &Cell| fmt_opt(x.chattering_nm_per_s, sci)),
        ),
        (
            "Switching amplitude: RMS of τ_i(k+1) − τ_i(k), second half, worst joint (N·m)",
            Box::new(move |x: &Cell| fmt_opt(x.switching_amplitude_nm, sci)),
        ),
        (
            "Chattering index by part of τ: reaching / switching / observer compensation (N·m/s)",
            Box::new(move |x: &Cell| {
                x.chattering_by_term_nm_per_s
                    .map_or_else(|| "—".into(), three)
            }),
        ),
        (
            "Peak |τ_i| by part of τ: reaching / switching / observer compensation (N·m)",
            Box::new(move |x: &Cell| x.peak_by_term_nm.map_or_else(|| "—".into(), three)),
        ),
        (
            "Observer settling, max |d − v_o| below the observer band (s)",
            Box::new(|x: &Cell| fmt_opt(x.observer_settle_s, |v| format!("{v:.3}"))),
        ),
        (
            "max_k max_i |τ_i| / limit_i (torque-limited conditions)",
            Box::new(|x: &Cell| fmt_opt(x.max_torque_over_limit, |v| format!("{v:.6}"))),
        ),
    ]
}

fn markdown(prep: &Prepared, cells: &[Cell], file: &ModelFile, tunings: &[tune::Tuning]) -> String {
    let c = &prep.comparison;
    let mut md = format!(
        "# {}\n\n{}\n\nWritten by `exofmu compare {}`. Each cell is one run of the base scenario \
         (`{}`) with one thing changed; the controllers' nominal model is the paper's in every run. RMS: max over joints of the RMS of e1 over the second half of the run. \
         Settle: the slowest joint's settling time into each band |e1| < {:?} rad (— never). Peak τ: \
         max |τ_i|. Chattering: total variation of τ per second over the second half, summed over \
         joints.\n\n",
        c.title,
        c.description.trim(),
        file,
        c.base_scenario,
        prep.base.scenario.metrics.tracking_tolerances_rad,
    );
    if let (Some(grid), false) = (&c.tuning, tunings.is_empty()) {
        md.push_str(&tune::markdown(grid, tunings));
    }
    for (title, get) in &tables() {
        md.push_str(&format!("## {title}\n\n| condition |"));
        for s in &c.controllers {
            md.push_str(&format!(" {} |", s.label));
        }
        md.push_str("\n|---|");
        md.push_str(&"---|".repeat(c.controllers.len()));
        md.push('\n');
        for cond in &c.conditions {
            md.push_str(&format!("| {} |", cond.label));
            for s in &c.controllers {
                let cell = cells
                    .iter()
                    .find(|x| x.condition == cond.label && x.controller == s.label);
                let text = match cell {
                    Some(x) if x.error.is_some() => "failed".to_owned(),
                    Some(x) => get(x),
                    None => "—".to_owned(),
                };
                md.push_str(&format!(" {text} |"));
            }
            md.push('\n');
        }
        md.push('\n');
    }
    let failed: Vec<&Cell> = cells.iter().filter(|x| x.error.is_some()).collect();
    if !failed.is_empty() {
        md.push_str("## Failed runs\n\n");
        for x in failed {
            md.push_str(&format!(
                "- {} / {}: {}\n",
                x.condition,
                x.controller,
                x.error.as_deref().unwrap_or("")
            ));
        }
        md.push('\n');
    }
    md.push_str(&format!(
        "![tracking error and torque, {}](tracking.png)\n\n![RMS and chattering by condition](by_condition.png)\n\n![RMS against peak torque and chattering, one point per law and condition](trade.png)\n",
        c.conditions[0].label
    ));
    if !c.closing_note.trim().is_empty() {
        md.push_str(&format!("\n{}\n", c.closing_note.trim()));
    }
    md
}

/// Runs every (condition, controller) pair in parallel and writes `README.md`, `cells.json` and
/// the plots into `out`.
pub fn run(file: &ModelFile, out: &Path, force: bool, budget: &Budget) -> Result<()> {
    let mut prep = load(file)?;
    check_budget(&prep, file, budget)?;
    let target = out.join("README.md");
    if target.exists() && !force {
        bail!("{} exists: pass --force to overwrite it", target.display());
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let tunings = tune::tune(&prep)?;
    let mut columns = tune::specs(&tunings, &prep.comparison.tuned);
    columns.append(&mut prep.comparison.controllers);
    prep.comparison.controllers = columns;
    let c = &prep.comparison;
    let pairs: Vec<(usize, usize)> = (0..c.conditions.len())
        .flat_map(|i| (0..c.controllers.len()).map(move |j| (i, j)))
        .collect();
    let started = Instant::now();
    let progress = crate::progress::Progress::new(pairs.len() as u64, "runs");
    progress.stage(c.name.clone());
    let results: Vec<(Cell, Option<Recording>)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (cell, rec) = cell(&prep, &c.conditions[i], &c.controllers[j]);
            progress.advance(1);
            // Keep only the first condition's recordings (the tracking figure).
            (cell, if i == 0 { rec } else { None })
        })
        .collect();
    progress.finish();
    eprintln!(
        "{} runs in {:.1} s on {} threads",
        results.len(),
        started.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    let (cells, recordings): (Vec<Cell>, Vec<Option<Recording>>) = results.into_iter().unzip();
    figures(c, &cells, &recordings, out)?;
    write_atomically(
        &out.join("tuning.json"),
        serde_json::to_string_pretty(&tunings)?.as_bytes(),
    )?;
    write_atomically(
        &out.join("cells.json"),
        serde_json::to_string_pretty(&cells)?.as_bytes(),
    )?;
    let md = markdown(&prep, &cells, file, &tunings);
    write_atomically(&target, md.as_bytes())?;
    print!("{md}");
    Ok(())
}

/// `tracking.png` (condition 0's runs), `by_condition.png` and `trade.png`.
fn figures(
    c: &Comparison,
    cells: &[Cell],
    recordings: &[Option<Recording>],
    out: &Path,
) -> Result<()> {
    let series = |f: &dyn Fn(&Sample) -> f64| -> Vec<Series> {
        c.controllers
            .iter()
            .zip(recordings)
            .filter_map(|(s, rec)| {
                rec.as_ref().map(|rec| Series {
                    label: s.label.clone(),
                    points: rec.samples.iter().map(|x| (x.t_s, f(x))).collect(),
                    dashed: false,
                })
            })
            .collect()
    };
    plots::draw(
        &out.join("tracking.png"),
        &[
            Panel {
                title: format!("{}: {}", c.name, c.conditions[0].label),
                x_label: "t (s)".into(),
                y_label: "log10 max_i |e1_i| (rad)".into(),
                series: series(&|s| s.e1.amax().max(1e-12).log10()),
            },
            Panel {
                title: format!(
                    "torque of joint {} (the band is the sample-to-sample switching)",
                    c.figure_joint
                ),
                x_label: "t (s)".into(),
                y_label: format!("tau_{} (N.m)", c.figure_joint),
                series: series(&|s| s.tau[c.figure_joint - 1]),
            },
        ],
    )?;
    let by_condition = |get: &dyn Fn(&Cell) -> Option<f64>| -> Vec<Series> {
        c.controllers
            .iter()
            .map(|s| Series {
                label: s.label.clone(),
                points: c
                    .conditions
                    .iter()
                    .enumerate()
                    .filter_map(|(i, cond)| {
                        cells
                            .iter()
                            .find(|x| x.condition == cond.label && x.controller == s.label)
                            .and_then(get)
                            .map(|v| (i as f64, v.max(1e-12).log10()))
                    })
                    .collect(),
                dashed: false,
            })
            .collect()
    };
    let rows = format!(
        "0 = {}, ..., {} = {}",
        c.conditions[0].label,
        c.conditions.len() - 1,
        c.conditions[c.conditions.len() - 1].label
    );
    plots::draw(
        &out.join("by_condition.png"),
        &[
            Panel {
                title: format!("RMS of e1 by condition ({rows})"),
                x_label: "condition (row of the tables)".into(),
                y_label: "log10 RMS e1 (rad)".into(),
                series: by_condition(&|x| x.rms_e1_rad),
            },
            Panel {
                title: "chattering index by condition".into(),
                x_label: "condition (row of the tables)".into(),
                y_label: "log10 chattering (N.m/s)".into(),
                series: by_condition(&|x| x.chattering_nm_per_s),
            },
        ],
    )?;
    trade::draw(&out.join("trade.png"), c, cells)
}

/// The default output folder of `exofmu compare`.
pub fn default_out() -> PathBuf {
    PathBuf::from("out/robustness")
}
