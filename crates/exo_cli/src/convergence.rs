//! Step-size convergence study: halve the control period until the metrics stop moving.

use anyhow::Result;
use serde::Serialize;

use crate::load::LoadedScenario;
use crate::run::run;

/// The metrics of one discretisation.
#[derive(Debug, Clone, Serialize)]
pub struct ConvergenceRow {
    /// Control period T (s).
    pub control_period_s: f64,
    /// RK4 sub-steps per period.
    pub plant_substeps: u32,
    /// Slowest joint's settling time of |e1|, per tracking tolerance (s).
    pub tracking_settle_s: Vec<Option<f64>>,
    /// Slowest joint's settling time of |d − v_o| (s).
    pub observer_settle_s: Option<f64>,
    /// Largest RMS of e1 after settling (rad).
    pub rms_e1_rad: Option<f64>,
    /// Largest peak |τ| (N·m).
    pub peak_abs_tau_nm: f64,
    /// Largest chattering index (N·m/s).
    pub chattering_nm_per_s: f64,
    /// Passive observers: (label, slowest joint's settling time of |d − v|).
    pub passive_settle_s: Vec<(String, Option<f64>)>,
    /// Passive observers: max |d − v| at t = 0.1 s.
    pub passive_error_at_0_1s: Vec<f64>,
    /// Loop wall-clock time (s).
    pub wall_time_s: f64,
    /// Why the run failed, if it did.
    pub error: Option<String>,
}

fn worst(values: &[Option<f64>]) -> Option<f64> {
    values
        .iter()
        .try_fold(0.0_f64, |acc, v| v.map(|v| acc.max(v)))
}

fn row(loaded: &LoadedScenario, period: f64, substeps: u32) -> ConvergenceRow {
    let mut variant = loaded.clone();
    variant.scenario.simulation.control_period_s = period;
    variant.scenario.simulation.plant_substeps = substeps;
    match run(variant) {
        Ok(o) => ConvergenceRow {
            control_period_s: period,
            plant_substeps: substeps,
            tracking_settle_s: o.metrics.tracking.iter().map(|t| t.worst_s()).collect(),
            observer_settle_s: worst(&o.metrics.observer.settle_s),
            rms_e1_rad: o
                .metrics
                .rms_e1_after_settling_rad
                .iter()
                .try_fold(0.0_f64, |acc, v| v.map(|v| acc.max(v))),
            peak_abs_tau_nm: o
                .metrics
                .peak_abs_tau_nm
                .iter()
                .copied()
                .fold(0.0, f64::max),
            chattering_nm_per_s: o
                .metrics
                .chattering_nm_per_s
                .iter()
                .copied()
                .fold(0.0, f64::max),
            passive_settle_s: o
                .passive
                .iter()
                .map(|p| (p.label.clone(), worst(&p.convergence.settle_s)))
                .collect(),
            passive_error_at_0_1s: o.passive.iter().map(|p| p.error_at_0_1s_max).collect(),
            wall_time_s: o.loop_wall_time_s,
            error: None,
        },
        Err(e) => ConvergenceRow {
            control_period_s: period,
            plant_substeps: substeps,
            tracking_settle_s: vec![],
            observer_settle_s: None,
            rms_e1_rad: None,
            peak_abs_tau_nm: f64::NAN,
            chattering_nm_per_s: f64::NAN,
            passive_settle_s: vec![],
            passive_error_at_0_1s: vec![],
            wall_time_s: f64::NAN,
            error: Some(format!("{e:#}")),
        },
    }
}

/// The study's runs and its conclusion.
#[derive(Debug, Clone, Serialize)]
pub struct ConvergenceStudy {
    /// The scenario studied.
    pub scenario: String,
    /// The scenario's own control period (s).
    pub default_period_s: f64,
    /// Control period halved from 8 T down to T/4, one RK4 sub-step.
    pub period_rows: Vec<ConvergenceRow>,
    /// Sub-steps 1, 2, 4 at the default period.
    pub substep_rows: Vec<ConvergenceRow>,
    /// Largest period from which every finer run agrees with the finest: settling times within 2 ms,
    /// RMS and passive-observer errors at 0.1 s within 2 %.
    pub largest_converged_period_s: Option<f64>,
}

fn agrees(a: &ConvergenceRow, finest: &ConvergenceRow) -> bool {
    let time_ok = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => (x - y).abs() <= 2e-3,
        _ => false,
    };
    a.error.is_none()
        && a.tracking_settle_s.len() == finest.tracking_settle_s.len()
        && a.tracking_settle_s
            .iter()
            .zip(&finest.tracking_settle_s)
            .all(|(x, y)| time_ok(*x, *y))
        && time_ok(a.observer_settle_s, finest.observer_settle_s)
        && match (a.rms_e1_rad, finest.rms_e1_rad) {
            (Some(x), Some(y)) => (x - y).abs() <= 0.02 * y,
            _ => false,
        }
        && a.passive_settle_s.len() == finest.passive_settle_s.len()
        && a.passive_settle_s
            .iter()
            .zip(&finest.passive_settle_s)
            .all(|(x, y)| time_ok(x.1, y.1))
        && a.passive_error_at_0_1s
            .iter()
            .zip(&finest.passive_error_at_0_1s)
            .all(|(x, y)| (x - y).abs() <= 0.02 * y.abs())
}

/// Runs the study around the scenario's own period.
pub fn study(loaded: &LoadedScenario) -> Result<ConvergenceStudy> {
    let t0 = loaded.scenario.simulation.control_period_s;
    let period_rows: Vec<ConvergenceRow> = crate::cost::STUDY_PERIOD_FACTORS
        .iter()
        .map(|f| row(loaded, t0 * f, 1))
        .collect();
    let substep_rows = crate::cost::STUDY_SUBSTEPS
        .iter()
        .map(|&n| row(loaded, t0, n))
        .collect();
    let largest_converged_period_s = period_rows.last().and_then(|finest| {
        // Largest period from which every finer period also agrees with the finest one.
        let mut best = None;
        for r in period_rows.iter().rev() {
            if agrees(r, finest) {
                best = Some(r.control_period_s);
            } else {
                break;
            }
        }
        best
    });
    Ok(ConvergenceStudy {
        scenario: loaded.scenario.id.clone(),
        default_period_s: t0,
        period_rows,
        substep_rows,
        largest_converged_period_s,
    })
}

fn opt(t: Option<f64>, digits: usize) -> String {
    t.map_or_else(|| "—".into(), |t| format!("{t:.digits$}"))
}

/// The study as Markdown.
pub fn markdown(s: &ConvergenceStudy) -> String {
    let mut md = format!(
        "# Step-size convergence, scenario {}\n\nControl period T halved from 8·T₀ to T₀/4 (T₀ = {} s, the \
         scenario's default), then RK4 sub-steps 1, 2, 4 at T₀. A metric has converged when halving T no \
         longer moves it: settling times within 2 ms and RMS within 2 % of the finest run.\n\n",
        s.scenario, s.default_period_s
    );
    let table = |rows: &[ConvergenceRow]| {
        let mut t = String::from(
            "| T (s) | sub-steps | settle, coarse tol (s) | settle, fine tol (s) | observer settle (s) | RMS e1 (rad) | peak abs τ (N·m) | chattering (N·m/s) | passive observers: settle, max abs δ at 0.1 s | wall (s) |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in rows {
            if let Some(e) = &r.error {
                t.push_str(&format!(
                    "| {:e} | {} | failed: {e} ||||||||\n",
                    r.control_period_s, r.plant_substeps
                ));
                continue;
            }
            let passive: Vec<String> = r
                .passive_settle_s
                .iter()
                .zip(&r.passive_error_at_0_1s)
                .map(|((label, t), e)| format!("{label}: {} s, {e:.3}", opt(*t, 4)))
                .collect();
            t.push_str(&format!(
                "| {:e} | {} | {} | {} | {} | {} | {:.1} | {:.0} | {} | {:.3} |\n",
                r.control_period_s,
                r.plant_substeps,
                opt(r.tracking_settle_s.first().copied().flatten(), 4),
                opt(r.tracking_settle_s.get(1).copied().flatten(), 4),
                opt(r.observer_settle_s, 4),
                opt(r.rms_e1_rad, 6),
                r.peak_abs_tau_nm,
                r.chattering_nm_per_s,
                if passive.is_empty() {
                    "—".to_owned()
                } else {
                    passive.join("; ")
                },
                r.wall_time_s
            ));
        }
        t
    };
    md.push_str("## Control period\n\n");
    md.push_str(&table(&s.period_rows));
    md.push_str("\n## Plant sub-steps at T₀\n\n");
    md.push_str(&table(&s.substep_rows));
    md.push_str(&format!(
        "\n**Largest converged period: {}.** Peak |τ| and the chattering index do not converge: the law's \
         k1·sgn(s) switches once per period (total variation ∝ 1/T) and its torque spike near e2 = 0 is \
         narrower than any period here, so the sampled peak depends on where the samples fall.\n",
        s.largest_converged_period_s
            .map_or_else(|| "none".to_owned(), |t| format!("{t:e} s"))
    ));
    md
}
