//! The gains of the tuned baselines (`[tuning]` and `[[tuned]]` of a comparison file): a search
//! over ω_n on a geometric grid, each point one run of the base scenario under the rule's overlay
//! on the paper plant, judged by a stated criterion. The result is the top of the grid's first
//! band of passing points: the highest ω_n such that it and every grid point down to the lowest
//! passing one pass.
//!
//! - `bandwidth`: the run completes (no divergence), the overshoot max_i max_t (−sgn e1_i(0) e1_i(t))
//!   / |e1_i(0)| stays ≤ `max_overshoot`, and the chattering index (as in the tables) stays ≤ the
//!   paper law's (NTSMC + FTDO) under the same overlay: the baseline may move its torque as much
//!   as the paper's law does, and no more.
//! - `torque_budget`: the run completes, the overshoot as above, and max_k max_i |τ_i| /
//!   `torque_budget_nm`_i ≤ 1: the gain never asks for more than the drive gives, so no clipping.
//!
//! Gains from ω_n (ζ = 1): computed torque kp = ω_n², kd = 2 ω_n (1/s², 1/s); PD + gravity
//! kp = ω_n² M̂_ii, kd = 2 ω_n M̂_ii with M̂ at x_d(0) (N·m/rad, N·m·s/rad).

use anyhow::{bail, Result};
use exo_campaign::ControllerSpec;
use exo_control::{LawKind, ObserverKind};
use exo_model::{ArmDynamics, ClosedFormArm, N_JOINTS};
use exo_sim::{metrics, Recording, RunMetrics};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{cell_cost, run_cell, Condition, PlantChoice, Prepared};

/// The search grid and the criterion shared by every rule (`[tuning]`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuningGrid {
    /// Lowest ω_n tried (rad/s).
    pub omega_min_rad_per_s: f64,
    /// Highest ω_n tried (rad/s).
    pub omega_max_rad_per_s: f64,
    /// Grid points per doubling of ω_n.
    pub points_per_octave: u32,
    /// Largest overshoot allowed, as a fraction of each joint's |e1(0)|.
    pub max_overshoot: f64,
}

/// Which budget a gain is tuned to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TuneRule {
    /// Highest ω_n with the paper law's chattering and no overshoot (see the module doc).
    Bandwidth,
    /// Highest ω_n whose torque stays under `torque_budget_nm` (see the module doc).
    TorqueBudget,
}

/// One tuned controller (a column before the `[[controllers]]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedController {
    /// Name in tables and plots.
    pub label: String,
    /// A baseline law (`pd_gravity`, `computed_torque`, `pd_gravity_ftdo`, `computed_torque_ftdo`).
    pub law: LawKind,
    /// The observer of an observer-fed baseline.
    #[serde(default = "fixed_time")]
    pub observer: ObserverKind,
    /// The budget.
    pub rule: TuneRule,
    /// Scenario keys of the tuning runs (the condition the gain is tuned under).
    #[serde(default)]
    pub overlay: toml::Table,
}

fn fixed_time() -> ObserverKind {
    ObserverKind::FixedTime
}

/// One grid point of a search.
#[derive(Debug, Clone, Serialize)]
pub struct TuningPoint {
    /// ω_n (rad/s).
    pub omega_rad_per_s: f64,
    /// Whether the point meets the rule's criterion.
    pub passes: bool,
    /// max_i overshoot / |e1_i(0)|.
    pub overshoot: Option<f64>,
    /// Chattering index (N·m/s).
    pub chattering_nm_per_s: Option<f64>,
    /// max_k max_i |τ_i| / budget_i.
    pub peak_over_budget: Option<f64>,
    /// RMS of e1 over the second half, worst joint (rad).
    pub rms_e1_rad: Option<f64>,
    /// Why the run failed.
    pub error: Option<String>,
}

/// The result of one rule.
#[derive(Debug, Clone, Serialize)]
pub struct Tuning {
    /// The controller's label.
    pub label: String,
    /// The rule.
    pub rule: TuneRule,
    /// The overlay of the tuning runs, as TOML.
    pub overlay: String,
    /// The chattering bound of a bandwidth rule: the paper law's under the overlay (N·m/s).
    pub chattering_bound_nm_per_s: Option<f64>,
    /// The ω_n found (rad/s).
    pub omega_rad_per_s: f64,
    /// Whether it is the top of the grid (the criterion did not bind).
    pub at_grid_top: bool,
    /// The top of the same band judged by stability alone (no divergence, the overshoot bound;
    /// no chattering or torque bound) (rad/s).
    pub stable_omega_rad_per_s: f64,
    /// Whether that is the top of the grid (no instability found on it).
    pub stable_at_grid_top: bool,
    /// The gains of that ω_n.
    pub kp: [f64; N_JOINTS],
    /// The gains of that ω_n.
    pub kd: [f64; N_JOINTS],
    /// Every grid point.
    pub points: Vec<TuningPoint>,
}

impl TuningGrid {
    /// ω_min · 2^(k / points_per_octave) up to ω_max.
    pub fn omegas(&self) -> Result<Vec<f64>> {
        let (lo, hi, n) = (
            self.omega_min_rad_per_s,
            self.omega_max_rad_per_s,
            self.points_per_octave,
        );
        if !(lo.is_finite() && lo > 0.0 && hi.is_finite() && hi >= lo) {
            bail!("[tuning]: omega_min_rad_per_s and omega_max_rad_per_s must be finite with 0 < min ≤ max (got {lo}, {hi})");
        }
        if !(1..=64).contains(&n) {
            bail!("[tuning]: points_per_octave must be 1..=64 (got {n})");
        }
        if !(self.max_overshoot.is_finite() && self.max_overshoot >= 0.0) {
            bail!(
                "[tuning]: max_overshoot must be finite and ≥ 0 (got {})",
                self.max_overshoot
            );
        }
        let count = (n as f64 * (hi / lo).log2()).floor() as usize + 1;
        if count > 1000 {
            bail!("[tuning]: the grid has {count} points, more than 1000");
        }
        Ok((0..count)
            .map(|k| lo * 2f64.powf(k as f64 / n as f64))
            .collect())
    }
}

/// The gains of `law` at ω_n (see the module doc).
pub fn gains(prep: &Prepared, law: LawKind, omega: f64) -> Result<([f64; 5], [f64; 5])> {
    match law {
        LawKind::ComputedTorque | LawKind::ComputedTorqueFtdo => {
            Ok(([omega * omega; N_JOINTS], [2.0 * omega; N_JOINTS]))
        }
        LawKind::PdGravity | LawKind::PdGravityFtdo => {
            let s = &prep.base.scenario;
            let arm = ClosedFormArm::new(s.model.nominal_variant, &prep.base.nominal_constants);
            let m = arm.mass_matrix(&s.reference.sample(0.0).q);
            Ok((
                std::array::from_fn(|i| omega * omega * m[(i, i)]),
                std::array::from_fn(|i| 2.0 * omega * m[(i, i)]),
            ))
        }
        LawKind::Ntsmc | LawKind::FiniteTimeNtsm => {
            bail!("[[tuned]]: law {law:?} has no ω_n; tune a baseline")
        }
    }
}

/// The paper's law, the chattering reference of a bandwidth rule.
fn paper_law() -> ControllerSpec {
    ControllerSpec {
        label: "NTSMC + FTDO".into(),
        law: LawKind::Ntsmc,
        observer: ObserverKind::FixedTime,
        kp: None,
        kd: None,
        overlay: toml::Table::new(),
    }
}

fn spec_at(prep: &Prepared, t: &TunedController, omega: f64) -> Result<ControllerSpec> {
    let (kp, kd) = gains(prep, t.law, omega)?;
    Ok(spec(t, kp, kd))
}

fn condition(t: &TunedController) -> Condition {
    Condition {
        label: format!("tuning of {}", t.label),
        overlay: t.overlay.clone(),
        plant: PlantChoice::Paper,
        plant_inertia_scale: None,
    }
}

/// max_i max_t (−sgn e1_i(0) e1_i(t))⁺ / |e1_i(0)| over the joints that start off the reference.
pub fn overshoot(rec: &Recording) -> f64 {
    let Some(first) = rec.samples.first() else {
        return 0.0;
    };
    (0..N_JOINTS)
        .filter(|&i| first.e1[i].abs() > 1e-9)
        .map(|i| {
            let e0 = first.e1[i];
            let beyond = rec
                .samples
                .iter()
                .map(|s| -e0.signum() * s.e1[i])
                .fold(0.0, f64::max);
            beyond / e0.abs()
        })
        .fold(0.0, f64::max)
}

/// The figures a criterion reads from one run.
fn measure(prep: &Prepared, rec: &Recording) -> (f64, f64, Option<f64>, f64) {
    let tolerances = &prep.base.scenario.metrics.tracking_tolerances_rad;
    let m = RunMetrics::compute(&rec.samples, tolerances, prep.comparison.observer_tolerance);
    let budget = prep
        .comparison
        .torque_budget_nm
        .map(|b| metrics::peak_over_limit(rec.samples.iter().map(|s| &s.tau), &b));
    let rms = metrics::max_joint_rms(metrics::second_half(&rec.samples), |s| s.e1);
    (
        overshoot(rec),
        m.chattering_nm_per_s.iter().sum(),
        budget,
        rms,
    )
}

fn point(
    prep: &Prepared,
    grid: &TuningGrid,
    t: &TunedController,
    omega: f64,
    bound: Option<f64>,
) -> TuningPoint {
    let mut limits = None;
    let run =
        spec_at(prep, t, omega).and_then(|spec| run_cell(prep, &condition(t), &spec, &mut limits));
    match run {
        Ok(rec) => {
            let (over, chatter, budget, rms) = measure(prep, &rec);
            let ok = over <= grid.max_overshoot
                && match t.rule {
                    TuneRule::Bandwidth => bound.is_some_and(|b| chatter <= b),
                    TuneRule::TorqueBudget => budget.is_some_and(|b| b <= 1.0),
                };
            TuningPoint {
                omega_rad_per_s: omega,
                passes: ok,
                overshoot: Some(over),
                chattering_nm_per_s: Some(chatter),
                peak_over_budget: budget,
                rms_e1_rad: Some(rms),
                error: None,
            }
        }
        Err(e) => TuningPoint {
            omega_rad_per_s: omega,
            passes: false,
            overshoot: None,
            chattering_nm_per_s: None,
            peak_over_budget: None,
            rms_e1_rad: None,
            error: Some(format!("{e:#}")),
        },
    }
}

/// The `[tuning]` table, which `[[tuned]]` needs.
pub fn grid(prep: &Prepared) -> Result<TuningGrid> {
    prep.comparison.tuning.ok_or_else(|| {
        anyhow::anyhow!("[[tuned]] needs a [tuning] table (the grid and the overshoot bound)")
    })
}

/// Steps and runs of every tuning run (for the comparison's budget check).
pub fn cost(prep: &Prepared) -> Result<(f64, f64)> {
    let c = &prep.comparison;
    if c.tuned.is_empty() {
        return Ok((0.0, 0.0));
    }
    let points = grid(prep)?.omegas()?.len() as f64;
    let (mut runs, mut steps) = (0.0, 0.0);
    for t in &c.tuned {
        let n = points + f64::from(u8::from(t.rule == TuneRule::Bandwidth));
        let per_run = cell_cost(prep, &condition(t), &paper_law()).map_or(0.0, |(s, _)| s);
        runs += n;
        steps += n * per_run;
    }
    Ok((runs, steps))
}

/// Runs every rule's search (all grid points in parallel) and returns the gains found.
pub fn tune(prep: &Prepared) -> Result<Vec<Tuning>> {
    let c = &prep.comparison;
    if c.tuned.is_empty() {
        return Ok(Vec::new());
    }
    let grid = grid(prep)?;
    let omegas = grid.omegas()?;
    for t in &c.tuned {
        gains(prep, t.law, 1.0)?;
        if t.rule == TuneRule::TorqueBudget && c.torque_budget_nm.is_none() {
            bail!(
                "[[tuned]] `{}`: rule = \"torque_budget\" needs the comparison's torque_budget_nm",
                t.label
            );
        }
    }
    // The paper law's chattering under each bandwidth rule's overlay.
    let bounds: Vec<Option<f64>> = c
        .tuned
        .par_iter()
        .map(|t| {
            let mut limits = None;
            (t.rule == TuneRule::Bandwidth)
                .then(|| run_cell(prep, &condition(t), &paper_law(), &mut limits))
                .transpose()
                .map(|rec| rec.map(|r| measure(prep, &r).1))
        })
        .collect::<Result<_>>()?;
    let jobs: Vec<(usize, f64)> = (0..c.tuned.len())
        .flat_map(|i| omegas.iter().map(move |w| (i, *w)))
        .collect();
    let points: Vec<TuningPoint> = jobs
        .par_iter()
        .map(|&(i, w)| point(prep, &grid, &c.tuned[i], w, bounds[i]))
        .collect();
    let mut out = Vec::new();
    for (i, t) in c.tuned.iter().enumerate() {
        let mine: Vec<TuningPoint> = points[i * omegas.len()..(i + 1) * omegas.len()].to_vec();
        // The top of the first band of passing points (a low ω_n may fail the overshoot bound by
        // its initial velocity error alone, which a higher one removes).
        let Some(first) = mine.iter().position(|p| p.passes) else {
            bail!(
                "[[tuned]] `{}`: no ω_n of the grid passes the {:?} criterion",
                t.label,
                t.rule
            );
        };
        let top = first + mine[first..].iter().take_while(|p| p.passes).count() - 1;
        let omega = omegas[top];
        let stable = |p: &TuningPoint| {
            p.error.is_none() && p.overshoot.is_some_and(|o| o <= grid.max_overshoot)
        };
        let stable_top = first + mine[first..].iter().take_while(|p| stable(p)).count() - 1;
        let (kp, kd) = gains(prep, t.law, omega)?;
        out.push(Tuning {
            label: t.label.clone(),
            rule: t.rule,
            overlay: toml::to_string(&t.overlay)?.trim().replace('\n', "; "),
            chattering_bound_nm_per_s: bounds[i],
            omega_rad_per_s: omega,
            at_grid_top: top + 1 == omegas.len(),
            stable_omega_rad_per_s: omegas[stable_top],
            stable_at_grid_top: stable_top + 1 == omegas.len(),
            kp,
            kd,
            points: mine,
        });
    }
    Ok(out)
}

/// The column of `t` with these gains.
fn spec(t: &TunedController, kp: [f64; N_JOINTS], kd: [f64; N_JOINTS]) -> ControllerSpec {
    ControllerSpec {
        label: t.label.clone(),
        law: t.law,
        observer: t.observer,
        kp: Some(kp),
        kd: Some(kd),
        overlay: toml::Table::new(),
    }
}

/// The tuned columns with unit gains, for cost estimates before the search.
pub fn placeholders(tuned: &[TunedController]) -> Vec<ControllerSpec> {
    tuned
        .iter()
        .map(|t| spec(t, [1.0; N_JOINTS], [1.0; N_JOINTS]))
        .collect()
}

/// The controllers the tunings found (the first columns).
pub fn specs(tunings: &[Tuning], tuned: &[TunedController]) -> Vec<ControllerSpec> {
    tunings
        .iter()
        .zip(tuned)
        .map(|(r, t)| spec(t, r.kp, r.kd))
        .collect()
}

/// The README section: the rules, what each found, and the first point that failed.
pub fn markdown(grid: &TuningGrid, tunings: &[Tuning]) -> String {
    let mut md = format!(
        "## Tuned gains\n\nEach tuned column's ω_n is the top of the first band of passing points of the grid {}·2^(k/{}) rad/s up to {} rad/s (it and every grid point down to the lowest passing one pass) (one 10-s run of the base scenario under the rule's overlay, paper plant). `bandwidth`: no divergence, overshoot ≤ {} of |e1_i(0)|, and a chattering index ≤ the paper law's under the same overlay. `torque_budget`: no divergence, the same overshoot, and max |τ_i| / budget_i ≤ 1 (no clipping). Computed torque: kp = ω_n², kd = 2 ω_n; PD + gravity: kp = ω_n² M̂_ii(x_d(0)), kd = 2 ω_n M̂_ii(x_d(0)).\n\nThe stability limit is the top of the same band judged by no divergence and the overshoot bound alone (≥: the top of the grid, no instability found).\n\n| controller | rule | tuning overlay | chattering bound (N·m/s) | ω_n (rad/s) | next ω_n: why it fails | stability limit (rad/s) | kp | kd |\n|---|---|---|---|---|---|---|---|---|\n",
        grid.omega_min_rad_per_s, grid.points_per_octave, grid.omega_max_rad_per_s, grid.max_overshoot
    );
    let list = |v: &[f64; N_JOINTS]| {
        v.iter()
            .map(|x| format!("{x:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for t in tunings {
        let next = t
            .points
            .iter()
            .find(|p| p.omega_rad_per_s > t.omega_rad_per_s)
            .map_or_else(
                || "— (top of the grid)".to_owned(),
                |p| match (
                    &p.error,
                    p.overshoot,
                    p.chattering_nm_per_s,
                    p.peak_over_budget,
                ) {
                    (Some(e), ..) => format!(
                        "{:.1}: failed ({})",
                        p.omega_rad_per_s,
                        e.chars().take(80).collect::<String>()
                    ),
                    (None, o, ch, b) => format!(
                        "{:.1}: overshoot {:.3}, chattering {:.3e}, peak/budget {}",
                        p.omega_rad_per_s,
                        o.unwrap_or(f64::NAN),
                        ch.unwrap_or(f64::NAN),
                        b.map_or_else(|| "—".into(), |b| format!("{b:.3}"))
                    ),
                },
            );
        md.push_str(&format!(
            "| {} | {:?} | `{}` | {} | {:.1} | {} | {}{:.1} | {} | {} |\n",
            t.label,
            t.rule,
            if t.overlay.is_empty() {
                "(base scenario)"
            } else {
                &t.overlay
            },
            t.chattering_bound_nm_per_s
                .map_or_else(|| "—".into(), |b| format!("{b:.3e}")),
            t.omega_rad_per_s,
            next,
            if t.stable_at_grid_top { "≥ " } else { "" },
            t.stable_omega_rad_per_s,
            list(&t.kp),
            list(&t.kd),
        ));
    }
    md.push('\n');
    md
}
