//! What `reproduce` and `convergence` will cost, estimated from the loaded scenarios before any
//! run, and checked against the command's budget.

use anyhow::Result;
use exo_sim::{show, Budget, Limit, Scenario};

use crate::load::LoadedScenario;
use crate::plants;

/// Control-period factors of the step-size study (8 T₀ down to T₀/4, one sub-step).
pub const STUDY_PERIOD_FACTORS: [f64; 6] = [8.0, 4.0, 2.0, 1.0, 0.5, 0.25];

/// Plant sub-steps of the study at T₀.
pub const STUDY_SUBSTEPS: [u32; 3] = [1, 2, 4];

/// The work of one stage of a command, for the budget and the progress bar.
#[derive(Debug, Clone)]
pub struct Stage {
    /// What runs (shown beside the bar).
    pub label: String,
    /// Integration steps.
    pub steps: f64,
}

/// The estimate of a whole command.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    /// The stages in the order they run.
    pub stages: Vec<Stage>,
    /// Peak bytes of recordings held at once.
    pub memory_bytes: f64,
    /// Bytes of CSV written.
    pub csv_bytes: f64,
}

impl Plan {
    /// Steps of every stage.
    pub fn steps(&self) -> f64 {
        self.stages.iter().map(|s| s.steps).sum()
    }

    /// The steps of the stage labelled `label` (0 if none).
    pub fn steps_of(&self, label: &str) -> f64 {
        self.stages
            .iter()
            .filter(|s| s.label == label)
            .map(|s| s.steps)
            .sum()
    }
}

fn keys(loaded: &LoadedScenario) -> (String, String) {
    let sc = &loaded.scenario;
    (
        format!(
            "scenario {}: duration_s, simulation.control_period_s, simulation.plant_substeps",
            loaded.path
        ),
        format!(
            "{} s, {} s, {}",
            show(sc.duration_s),
            show(sc.simulation.control_period_s),
            sc.simulation.plant_substeps
        ),
    )
}

/// The step-size study of one scenario: (steps, peak memory).
pub fn study_cost(sc: &Scenario) -> (f64, f64) {
    let t0 = sc.simulation.control_period_s;
    let periods = STUDY_PERIOD_FACTORS.iter().map(|f| sc.cost_at(t0 * f, 1.0));
    let substeps = STUDY_SUBSTEPS.iter().map(|&n| sc.cost_at(t0, f64::from(n)));
    periods.chain(substeps).fold((0.0, 0.0), |(s, m), c| {
        (s + c.steps, f64::max(m, c.memory_bytes))
    })
}

/// Stage labels, shared with the progress messages of `reproduce`.
pub fn run_label(id: &str) -> String {
    format!("scenario {id}")
}
/// The FMU-in-the-loop stage.
pub const FMU_LABEL: &str = "scenario 4.1, controller FMU";
/// The three-plant stage.
pub const PLANTS_LABEL: &str = "scenario 4.1 on three plants";
/// The Rapier actuator stage.
pub const ACTUATORS_LABEL: &str = "Rapier actuator modes";
/// A step-size study stage.
pub fn study_label(id: &str) -> String {
    format!("step-size study {id}")
}

/// What `exofmu reproduce` does with `loaded`, and refuses it if over `budget`: each scenario's
/// share first (the error names its file and keys), then the whole command.
pub fn reproduce_plan(
    loaded: &[LoadedScenario],
    csv_period_s: f64,
    skip_convergence: bool,
    plants_iterations: Option<usize>,
    budget: &Budget,
) -> Result<Plan> {
    let mut plan = Plan::default();
    let mut held = 0.0;
    let mut peak_extra: f64 = 0.0;
    let mut studies = Vec::new();
    let mut later = Vec::new();
    for l in loaded {
        let sc = &l.scenario;
        let run = sc.cost();
        let stride = (csv_period_s / sc.simulation.control_period_s)
            .round()
            .max(1.0);
        let mut csv = sc.csv_bytes(stride);
        let mut steps = run.steps;
        let mut extra: f64 = 0.0;
        let mut stages = vec![Stage {
            label: run_label(&sc.id),
            steps: run.steps,
        }];
        if sc.id == "4.1" {
            // The FMU run, then the paper, rigid-body and Rapier plants, each native and with the
            // FMU (the Rapier arm steps `--rapier-iterations` times per period).
            later.push(Stage {
                label: FMU_LABEL.to_owned(),
                steps: run.steps,
            });
            steps += run.steps;
            extra = extra.max(run.memory_bytes);
            if let Some(iterations) = plants_iterations {
                let plant_steps = 2.0 * (2.0 * run.steps + run.periods * iterations as f64);
                later.push(Stage {
                    label: PLANTS_LABEL.to_owned(),
                    steps: plant_steps,
                });
                steps += plant_steps;
                extra = extra.max(6.0 * run.memory_bytes);
                // Each plant's time series, at the scenario's CSV rows.
                csv += plants::PLANT_FOLDERS.len() as f64 * sc.csv_bytes(stride);
            }
        }
        if plants_iterations.is_some() && plants::ACTUATOR_SCENARIOS.contains(&sc.id.as_str()) {
            let iterations = loaded
                .iter()
                .find_map(|o| o.scenario.rapier.as_ref())
                .map_or(4, |r| r.solver_iterations);
            let modes = plants::MODES.len() as f64 * run.periods * iterations as f64;
            later.push(Stage {
                label: ACTUATORS_LABEL.to_owned(),
                steps: modes,
            });
            steps += modes;
            extra = extra.max(2.0 * run.memory_bytes);
        }
        if !skip_convergence {
            let (study_steps, study_memory) = study_cost(sc);
            studies.push(Stage {
                label: study_label(&sc.id),
                steps: study_steps,
            });
            steps += study_steps;
            extra = extra.max(study_memory);
        }
        let (k, v) = keys(l);
        budget.check(Limit::Steps, steps, &k, &v)?;
        budget.check(Limit::Memory, run.memory_bytes + extra, &k, &v)?;
        budget.check(
            Limit::Csv,
            csv,
            &format!("{k}, --csv-period-s"),
            &format!("{v}, {} s", show(csv_period_s)),
        )?;
        plan.stages.append(&mut stages);
        held += run.memory_bytes;
        peak_extra = peak_extra.max(extra);
        plan.csv_bytes += csv;
    }
    // Same order as `reproduce` runs them, actuator stages merged into one.
    let actuator_steps: f64 = later
        .iter()
        .filter(|s| s.label == ACTUATORS_LABEL)
        .map(|s| s.steps)
        .sum();
    plan.stages
        .extend(later.into_iter().filter(|s| s.label != ACTUATORS_LABEL));
    if actuator_steps > 0.0 {
        plan.stages.push(Stage {
            label: ACTUATORS_LABEL.to_owned(),
            steps: actuator_steps,
        });
    }
    plan.stages.append(&mut studies);
    plan.memory_bytes = held + peak_extra;
    let what = "duration_s, simulation.control_period_s of every scenario";
    let all = format!("{} scenarios together", loaded.len());
    budget.check(Limit::Steps, plan.steps(), what, &all)?;
    budget.check(Limit::Memory, plan.memory_bytes, what, &all)?;
    budget.check(Limit::Csv, plan.csv_bytes, what, &all)?;
    Ok(plan)
}
