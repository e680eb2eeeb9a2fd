//! `exofmu compare`: baseline controllers against the paper's design under model mismatch, sensor
//! noise, torque limits, measurement delay and control rates (`models/campaigns/robustness.toml`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use exo_campaign::ControllerSpec;
use exo_model::{ClosedFormArm, N_JOINTS};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{merge_toml, AnalyticPlant, Plant, Recording, RunMetrics, Sample, Scenario};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::load::{load_merged_table, load_scenario, LoadedScenario};
use crate::plots::{self, Panel, Series};
use crate::sweep::write_atomically;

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
    /// Base scenario, relative to this file.
    pub base_scenario: String,
    /// Arm file of the rigid and Rapier plants, relative to this file.
    pub rigid_arm: String,
    /// Rapier substeps per control period.
    pub rapier_solver_iterations: usize,
    /// The controllers (columns).
    pub controllers: Vec<ControllerSpec>,
    /// The conditions (rows).
    pub conditions: Vec<Condition>,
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

fn load(path: &Path) -> Result<Prepared> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read comparison file {}", path.display()))?;
    let comparison: Comparison =
        toml::from_str(&text).with_context(|| format!("comparison file {}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let base_path = dir.join(&comparison.base_scenario);
    let base = load_scenario(&base_path)
        .with_context(|| format!("comparison file {}: key `base_scenario`", path.display()))?;
    let base_table = load_merged_table(&base_path)?;
    let arm_path = dir.join(&comparison.rigid_arm);
    let arm = ArmDescription::load(&arm_path)
        .with_context(|| format!("comparison file {}: key `rigid_arm`", path.display()))?;
    let rigid = RigidBodyModel::<N_JOINTS>::new(&arm)?;
    if comparison.controllers.is_empty() || comparison.conditions.is_empty() {
        bail!(
            "comparison file {}: needs at least one [[controllers]] and one [[conditions]]",
            path.display()
        );
    }
    for (i, c) in comparison.conditions.iter().enumerate() {
        if let Some(f) = c.plant_inertia_scale {
            if !(f.is_finite() && f > 0.0) {
                bail!(
                    "comparison file {}: key `conditions[{i}].plant_inertia_scale` must be finite and > 0 (got {f})",
                    path.display()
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

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

fn run_on<P: Plant>(
    scenario: &Scenario,
    nominal: &exo_model::PaperConstants,
    plant: P,
) -> Result<Recording> {
    let mut setup = scenario.build_with_plant(nominal, plant)?;
    Ok(setup.run()?)
}

fn cell(
    prep: &Prepared,
    condition: &Condition,
    spec: &ControllerSpec,
) -> (Cell, Option<Recording>) {
    let started = Instant::now();
    let result = (|| -> Result<Recording> {
        let mut table = prep.base_table.clone();
        merge_toml(&mut table, condition.overlay.clone());
        merge_toml(&mut table, spec.scenario_overlay());
        let scenario = Scenario::from_table(table)?;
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
    })();
    let tolerances = &prep.base.scenario.metrics.tracking_tolerances_rad;
    let wall_time_s = started.elapsed().as_secs_f64();
    let base = Cell {
        condition: condition.label.clone(),
        controller: spec.label.clone(),
        rms_e1_rad: None,
        settle_s: Vec::new(),
        peak_abs_tau_nm: None,
        chattering_nm_per_s: None,
        wall_time_s,
        error: None,
    };
    match result {
        Ok(rec) => {
            let m = RunMetrics::compute(&rec.samples, tolerances, 1.0);
            let end = rec.samples.last().map_or(0.0, |s| s.t_s);
            let late: Vec<&Sample> = rec.samples.iter().filter(|s| s.t_s >= 0.5 * end).collect();
            let rms_e1 = (0..N_JOINTS)
                .map(|i| rms(late.iter().map(|s| s.e1[i])))
                .fold(0.0, f64::max);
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

fn markdown(prep: &Prepared, cells: &[Cell], file: &Path) -> String {
    let c = &prep.comparison;
    let mut md = format!(
        "# Baselines and robustness\n\nWritten by `exofmu compare {}`. Each cell is one 10-s run of \
         scenario 4.1 (`{}`) with one thing changed; the controllers' nominal model is the paper's \
         in every run. RMS: max over joints of the RMS of e1 over the second half of the run. \
         Settle: the slowest joint's settling time into each band |e1| < {:?} rad (— never). Peak τ: \
         max |τ_i|. Chattering: total variation of τ per second over the second half, summed over \
         joints.\n\n",
        file.display(),
        c.base_scenario,
        prep.base.scenario.metrics.tracking_tolerances_rad,
    );
    for (title, get) in [
        ("Tracking RMS of e1, second half (rad)", 0),
        ("Settling time into each band (s)", 1),
        ("Peak |τ| (N·m)", 2),
        ("Chattering index (N·m/s)", 3),
    ] {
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
                    Some(x) => match get {
                        0 => fmt_opt(x.rms_e1_rad, |v| format!("{v:.2e}")),
                        1 => x
                            .settle_s
                            .iter()
                            .map(|(_, t)| fmt_opt(*t, |v| format!("{v:.3}")))
                            .collect::<Vec<_>>()
                            .join(" / "),
                        2 => fmt_opt(x.peak_abs_tau_nm, |v| format!("{v:.3e}")),
                        _ => fmt_opt(x.chattering_nm_per_s, |v| format!("{v:.3e}")),
                    },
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
    md.push_str(
        "![tracking error on the paper scenario](tracking.png)\n\n![RMS by condition](rms.png)\n",
    );
    md
}

/// Runs every (condition, controller) pair in parallel and writes `README.md`, `cells.json` and
/// the plots into `out`.
pub fn run(file: &Path, out: &Path, force: bool) -> Result<()> {
    let prep = load(file)?;
    let target = out.join("README.md");
    if target.exists() && !force {
        bail!("{} exists: pass --force to overwrite it", target.display());
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let c = &prep.comparison;
    let pairs: Vec<(usize, usize)> = (0..c.conditions.len())
        .flat_map(|i| (0..c.controllers.len()).map(move |j| (i, j)))
        .collect();
    let started = Instant::now();
    let results: Vec<(Cell, Option<Recording>)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (cell, rec) = cell(&prep, &c.conditions[i], &c.controllers[j]);
            // Keep only the first condition's recordings (the tracking figure).
            (cell, if i == 0 { rec } else { None })
        })
        .collect();
    eprintln!(
        "{} runs in {:.1} s on {} threads",
        results.len(),
        started.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    let (cells, recordings): (Vec<Cell>, Vec<Option<Recording>>) = results.into_iter().unzip();
    let series = |f: &dyn Fn(&Sample) -> f64| -> Vec<Series> {
        c.controllers
            .iter()
            .zip(&recordings)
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
        &[Panel {
            title: format!("{}: {}", c.name, c.conditions[0].label),
            x_label: "t (s)".into(),
            y_label: "log10 max_i |e1_i| (rad)".into(),
            series: series(&|s| s.e1.amax().max(1e-12).log10()),
        }],
    )?;
    let by_condition: Vec<Series> = c
        .controllers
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
                        .and_then(|x| x.rms_e1_rad)
                        .map(|v| (i as f64, v.max(1e-12).log10()))
                })
                .collect(),
            dashed: false,
        })
        .collect();
    plots::draw(
        &out.join("rms.png"),
        &[Panel {
            title: format!(
                "RMS of e1 by condition (0 = {}, ..., {} = {})",
                c.conditions[0].label,
                c.conditions.len() - 1,
                c.conditions[c.conditions.len() - 1].label
            ),
            x_label: "condition (row of the table)".into(),
            y_label: "log10 RMS e1 (rad)".into(),
            series: by_condition,
        }],
    )?;
    write_atomically(
        &out.join("cells.json"),
        serde_json::to_string_pretty(&cells)?.as_bytes(),
    )?;
    let md = markdown(&prep, &cells, file);
    write_atomically(&target, md.as_bytes())?;
    print!("{md}");
    Ok(())
}

/// The default output folder of `exofmu compare`.
pub fn default_out() -> PathBuf {
    PathBuf::from("out/robustness")
}
