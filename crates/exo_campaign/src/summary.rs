//! The campaign's verdict: per controller, the worst settling times against the paper's bounds.

use std::fmt::Write;

use exo_control::FixedTimeBounds;
use serde::Serialize;

use crate::campaign::Campaign;
use crate::job::JobResult;

/// The worst value of one settling time over a controller's runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// The largest settling time among runs that settled (s).
    pub max_s: Option<f64>,
    /// Its run.
    pub run: Option<usize>,
    /// Runs that did not settle (or failed).
    pub unsettled: usize,
}

fn worst(rows: &[&JobResult], f: impl Fn(&JobResult) -> Option<f64>) -> Worst {
    let mut w = Worst {
        max_s: None,
        run: None,
        unsettled: 0,
    };
    for r in rows {
        // A failed run has no settling time, whatever its row says.
        match r.error.is_none().then(|| f(r)).flatten() {
            Some(t) if w.max_s.is_none_or(|m| t > m) => {
                w.max_s = Some(t);
                w.run = Some(r.run);
            }
            Some(_) => {}
            None => w.unsettled += 1,
        }
    }
    w
}

/// The runs of one controller that a report reproduces as scenario files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstRuns<'a> {
    /// The run that settled last: the largest tracking settling time among runs that settled
    /// (the run of [`ControllerSummary::tracking`]). Failed and unsettled runs are never it.
    pub slowest_settled: Option<&'a JobResult>,
    /// The run with the smallest |e1(0)| among those that failed or never settled, if any.
    pub first_unsettled: Option<&'a JobResult>,
}

impl<'a> WorstRuns<'a> {
    /// Picks them among the rows of the controller `label`.
    pub fn pick(rows: &'a [JobResult], label: &str) -> Self {
        let mine: Vec<&JobResult> = rows.iter().filter(|r| r.controller == label).collect();
        let slowest = worst(&mine, |r| r.tracking_settle_s);
        let settled = |r: &JobResult| r.error.is_none() && r.tracking_settle_s.is_some();
        Self {
            slowest_settled: slowest
                .run
                .and_then(|run| mine.iter().copied().find(|r| r.run == run)),
            first_unsettled: mine
                .iter()
                .copied()
                .filter(|r| !settled(r))
                .min_by(|a, b| a.e1_norm_rad.total_cmp(&b.e1_norm_rad)),
        }
    }
}

/// One controller's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerSummary {
    /// Label.
    pub label: String,
    /// Whether it is the paper's design (the one the claim is about).
    pub paper_design: bool,
    /// Rows.
    pub runs: usize,
    /// Rows that failed (divergence, controller error).
    pub failed: usize,
    /// Rows whose step refinement did not converge.
    pub not_converged: usize,
    /// Tracking settling.
    pub tracking: Worst,
    /// Sliding-surface settling.
    pub surface: Worst,
    /// Observer settling (absent for laws without an observer).
    pub observer: Worst,
    /// Runs whose tracking settled after the bound T (eq 48), or never.
    pub over_bound: Vec<usize>,
    /// Every run with |e1(0)| below this settled within T (or, without a bound, by the end): the
    /// largest |e1(0)| of an unbroken run of good results from the smallest error up (rad).
    pub bounded_up_to_rad: Option<f64>,
    /// The smallest |e1(0)| of a run that did not settle within T (or at all) (rad).
    pub first_failure_rad: Option<f64>,
    /// Largest |ḋ| seen (rad/s³), against the L the bound assumes.
    pub max_abs_d_rate: f64,
    /// Runs whose |ḋ| exceeded L, so T_o's assumption did not hold.
    pub runs_over_rate_bound: usize,
}

/// The verdict over all controllers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignSummary {
    /// Campaign name.
    pub campaign: String,
    /// Draws.
    pub runs: usize,
    /// T_o, T_r, T_s and T (eq 48) of the base scenario's gains, if it has L.
    pub bounds: Option<[f64; 4]>,
    /// L (rad/s³).
    pub disturbance_rate_bound: Option<f64>,
    /// Per controller, in campaign order.
    pub controllers: Vec<ControllerSummary>,
    /// Whether every run of the paper's design settled within T.
    pub claim_held: Option<bool>,
}

impl CampaignSummary {
    /// Summarises merged rows.
    pub fn compute(
        campaign: &Campaign,
        rows: &[JobResult],
        bounds: Option<&FixedTimeBounds>,
        disturbance_rate_bound: Option<f64>,
    ) -> Self {
        let t_bound = bounds.map(|b| b.t_total_eq48);
        let controllers: Vec<ControllerSummary> = campaign
            .controllers
            .iter()
            .map(|spec| {
                let mine: Vec<&JobResult> =
                    rows.iter().filter(|r| r.controller == spec.label).collect();
                let good = |r: &JobResult| match (r.tracking_settle_s, t_bound) {
                    (Some(s), Some(t)) => s <= t,
                    (Some(_), None) => true,
                    (None, _) => false,
                };
                let mut by_error: Vec<&JobResult> = mine.clone();
                by_error.sort_by(|a, b| a.e1_norm_rad.total_cmp(&b.e1_norm_rad));
                let first_bad = by_error.iter().position(|r| !good(r));
                let bounded_up_to_rad = match first_bad {
                    Some(0) => None,
                    Some(k) => Some(by_error[k - 1].e1_norm_rad),
                    None => by_error.last().map(|r| r.e1_norm_rad),
                };
                let first_failure_rad = first_bad.map(|k| by_error[k].e1_norm_rad);
                ControllerSummary {
                    label: spec.label.clone(),
                    bounded_up_to_rad,
                    first_failure_rad,
                    paper_design: spec.is_paper_design(),
                    runs: mine.len(),
                    failed: mine.iter().filter(|r| r.error.is_some()).count(),
                    not_converged: mine.iter().filter(|r| !r.converged).count(),
                    tracking: worst(&mine, |r| r.tracking_settle_s),
                    surface: worst(&mine, |r| r.surface_settle_s),
                    observer: worst(&mine, |r| r.observer_settle_s),
                    over_bound: t_bound.map_or_else(Vec::new, |t| {
                        mine.iter()
                            .filter(|r| r.tracking_settle_s.is_none_or(|s| s > t))
                            .map(|r| r.run)
                            .collect()
                    }),
                    max_abs_d_rate: mine
                        .iter()
                        .filter_map(|r| r.max_abs_d_rate)
                        .fold(0.0, f64::max),
                    runs_over_rate_bound: disturbance_rate_bound.map_or(0, |l| {
                        mine.iter()
                            .filter(|r| r.max_abs_d_rate.is_some_and(|d| d > l))
                            .count()
                    }),
                }
            })
            .collect();
        let claim_held = t_bound.and_then(|_| {
            let paper: Vec<&ControllerSummary> =
                controllers.iter().filter(|c| c.paper_design).collect();
            (!paper.is_empty()).then(|| paper.iter().all(|c| c.over_bound.is_empty() && c.runs > 0))
        });
        Self {
            campaign: campaign.name.clone(),
            runs: campaign.runs,
            bounds: bounds.map(|b| [b.t_observer, b.t_reach, b.t_sliding, b.t_total_eq48]),
            disturbance_rate_bound,
            controllers,
            claim_held,
        }
    }

    /// The summary as Markdown.
    pub fn to_markdown(&self, campaign: &Campaign) -> String {
        let fmt = |w: &Worst| match (w.max_s, w.run) {
            (Some(t), Some(r)) => format!("{t:.4} (run {r})"),
            _ => "—".to_owned(),
        };
        let mut md = String::new();
        let _ = writeln!(md, "# Campaign `{}`\n", self.campaign);
        if !campaign.description.is_empty() {
            let _ = writeln!(md, "{}\n", campaign.description.trim());
        }
        let e = &campaign.initial_error;
        let _ = writeln!(
            md,
            "{} draws × {} controllers. |e1(0)| from {:e} to {:e} rad ({:?}), random directions; \
             settled means max|e1| < {:e} rad, max|s| < {:e}, max|d − v_o| < {:e} rad/s², each \
             held to the end of the run (a run stops once all have held {} s).\n",
            self.runs,
            campaign.controllers.len(),
            e.min,
            e.max,
            e.scale,
            campaign.settling.tracking_tolerance_rad,
            campaign.settling.surface_tolerance,
            campaign.settling.observer_tolerance,
            campaign.settling.hold_s,
        );
        if let Some([to, tr, ts, t]) = self.bounds {
            let _ = writeln!(
                md,
                "Bounds of the base scenario's gains: T_o = {to:.4} s, T_r = {tr:.4} s, T_s = {ts:.4} s, T = T_o + T_r + T_s = {t:.4} s (eq 48), with L = {} rad/s³.\n",
                self.disturbance_rate_bound.unwrap_or(f64::NAN)
            );
        }
        let _ = writeln!(
            md,
            "| controller | runs | failed | step not converged | max tracking settle (s) | not settled | max surface settle (s) | max observer settle (s) | tracking > T | all good up to abs e1(0) (rad) | first bad abs e1(0) (rad) | max abs d-rate (rad/s³) | runs with abs d-rate > L |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for c in &self.controllers {
            let _ = writeln!(
                md,
                "| {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3e} | {} |",
                c.label,
                if c.paper_design { " (paper)" } else { "" },
                c.runs,
                c.failed,
                c.not_converged,
                fmt(&c.tracking),
                c.tracking.unsettled,
                fmt(&c.surface),
                fmt(&c.observer),
                if self.bounds.is_some() {
                    c.over_bound.len().to_string()
                } else {
                    "—".into()
                },
                c.bounded_up_to_rad
                    .map_or("—".into(), |v| format!("{v:.3e}")),
                c.first_failure_rad
                    .map_or("none".into(), |v| format!("{v:.3e}")),
                c.max_abs_d_rate,
                c.runs_over_rate_bound,
            );
        }
        let _ = writeln!(md);
        match self.claim_held {
            Some(true) => {
                let _ = writeln!(md, "**The fixed-time claim held in every run**: every run of the paper's design settled within T.");
            }
            Some(false) => {
                let _ = writeln!(md, "**The fixed-time claim failed** in some runs of the paper's design (settled after T, or never); the worst are written as scenario files under `worst/`.");
            }
            None => {
                let _ = writeln!(md, "No verdict: the base scenario gives no bound (it needs the FTDO and `observer.disturbance_rate_bound`), or no controller is the paper's design.");
            }
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: usize, e1: f64, settle: Option<f64>, error: Option<&str>) -> JobResult {
        JobResult {
            campaign: "c".into(),
            run,
            controller: "law".into(),
            e1_norm_rad: e1,
            e2_norm_rad_per_s: 0.0,
            observer_error_norm: 0.0,
            disturbance_scale: 1.0,
            control_period_s: 1e-3,
            refinements: 0,
            converged: true,
            tracking_settle_s: settle,
            surface_settle_s: settle,
            observer_settle_s: settle,
            stopped_at_s: Some(1.0),
            peak_abs_tau_nm: None,
            peak_abs_qd_rad_per_s: None,
            max_abs_d_rate: None,
            wall_time_s: 0.0,
            error: error.map(str::to_owned),
        }
    }

    // practical-sweep's case: run 192 diverged early; the slowest settled run is 128. The old
    // writer ranked an unsettled run as infinitely slow and named the failed run "the slowest".
    #[test]
    fn the_slowest_run_is_a_settled_one_and_failures_are_named_as_such() {
        let rows = vec![
            row(0, 1.0, Some(2.0), None),
            row(128, 900.0, Some(7.918), None),
            row(192, 5000.0, None, Some("diverged at t = 0.083 s")),
            row(7, 3000.0, None, None),
            row(16, 1100.0, Some(7.5), None),
            JobResult {
                controller: "other".into(),
                ..row(3, 1.0, Some(9.0), None)
            },
        ];
        let picked = WorstRuns::pick(&rows, "law");
        assert_eq!(picked.slowest_settled.map(|r| r.run), Some(128));
        assert_eq!(picked.first_unsettled.map(|r| r.run), Some(7));
        let w = worst(
            &rows
                .iter()
                .filter(|r| r.controller == "law")
                .collect::<Vec<_>>(),
            |r| r.tracking_settle_s,
        );
        assert_eq!((w.max_s, w.run, w.unsettled), (Some(7.918), Some(128), 2));
        // A failed row that still carries a settling time (a hand-edited CSV) is not "settled".
        let odd = vec![
            row(1, 1.0, Some(1.0), None),
            row(2, 2.0, Some(9.0), Some("failed")),
        ];
        let picked = WorstRuns::pick(&odd, "law");
        assert_eq!(picked.slowest_settled.map(|r| r.run), Some(1));
        assert_eq!(picked.first_unsettled.map(|r| r.run), Some(2));
        // Nothing settled: no slowest run, and the first failure is the smallest error's.
        let none = vec![row(5, 9.0, None, Some("a")), row(6, 2.0, None, Some("b"))];
        let picked = WorstRuns::pick(&none, "law");
        assert!(picked.slowest_settled.is_none());
        assert_eq!(picked.first_unsettled.map(|r| r.run), Some(6));
    }
}
