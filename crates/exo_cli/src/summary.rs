//! The paper's claims of section 4, each beside the value measured here.

use serde::Serialize;

use exo_control::FixedTimeBounds;
use exo_sim::RunMetrics;

use crate::run::{PassiveMetrics, RunOutcome};

/// How a claim fared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Reproduced.
    Holds,
    /// Reproduced in part; the note says which part.
    Partly,
    /// Not reproduced.
    DoesNotHold,
}

impl Verdict {
    fn text(self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::Partly => "partly",
            Self::DoesNotHold => "does not hold",
        }
    }
}

/// One claim of the paper.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// Scenario id the claim was measured on.
    pub scenario: String,
    /// Where the paper makes it.
    pub source: &'static str,
    /// The claim.
    pub claim: &'static str,
    /// The paper's figure.
    pub paper: String,
    /// What was measured here.
    pub measured: String,
    /// Verdict.
    pub verdict: Verdict,
    /// Why, or what differs.
    pub note: String,
}

fn worst(values: &[Option<f64>]) -> Option<f64> {
    values
        .iter()
        .try_fold(0.0_f64, |acc, v| v.map(|v| acc.max(v)))
}

fn fmt_time(t: Option<f64>) -> String {
    t.map_or_else(|| "not settled".to_owned(), |t| format!("{t:.3} s"))
}

fn argmax(values: &[f64]) -> usize {
    values
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &v)| {
            if v > bv {
                (i, v)
            } else {
                (bi, bv)
            }
        })
        .0
}

/// The claims of one scenario, each pushed with the scenario's id.
struct ScenarioClaims<'a> {
    scenario: String,
    out: &'a mut Vec<Claim>,
}

impl ScenarioClaims<'_> {
    fn push(
        &mut self,
        source: &'static str,
        claim: &'static str,
        paper: String,
        measured: String,
        verdict: Verdict,
        note: String,
    ) {
        self.out.push(Claim {
            scenario: self.scenario.clone(),
            source,
            claim,
            paper,
            measured,
            verdict,
            note,
        });
    }
}

/// The tracking band `k` of the metrics (NaN when absent).
fn tracking_tolerance(m: &RunMetrics, k: usize) -> f64 {
    m.tracking.get(k).map_or(f64::NAN, |t| t.tolerance)
}

fn claims_41(run: &RunOutcome, out: &mut Vec<Claim>) {
    let mut claims = ScenarioClaims {
        scenario: run.loaded.scenario.id.clone(),
        out,
    };
    let m = &run.metrics;
    let coarse = m.tracking.first().and_then(|t| t.worst_s());
    let fine = m.tracking.get(1).and_then(|t| t.worst_s());
    tracking_claim(&mut claims, m, coarse, fine);
    observer_claim(&mut claims, m);
    torque_claim(&mut claims, run);
    if let Some(b) = &run.bounds {
        bound_claims(&mut claims, m, b, fine);
    }
}

/// §4.1: the tracking errors settle within 1 s (`coarse`, `fine`: the slowest joint's settling
/// time in the two bands).
fn tracking_claim(
    claims: &mut ScenarioClaims<'_>,
    m: &RunMetrics,
    coarse: Option<f64>,
    fine: Option<f64>,
) {
    let verdict = match (coarse, fine) {
        (_, Some(f)) if f <= 1.0 => Verdict::Holds,
        (Some(c), _) if c <= 1.0 => Verdict::Partly,
        _ => Verdict::DoesNotHold,
    };
    claims.push(
        "§4.1, Figs 4-8 and 11",
        "tracking errors reach the origin and stay there within 1.0 s",
        "< 1.0 s".into(),
        format!(
            "slowest joint: |e1| < {:e} rad from {}, < {:e} rad from {}",
            tracking_tolerance(m, 0),
            fmt_time(coarse),
            tracking_tolerance(m, 1),
            fmt_time(fine)
        ),
        verdict,
        "settling = first time after which |e1| stays inside the band".into(),
    );
}

/// §4.1, Fig 10: the FTDO's estimate error converges within 0.12 s.
fn observer_claim(claims: &mut ScenarioClaims<'_>, m: &RunMetrics) {
    let obs = &m.observer;
    let entry = worst(&obs.first_entry_s);
    let settle = worst(&obs.settle_s);
    let j = argmax(&obs.max_after_entry);
    let verdict = match (entry, settle) {
        (_, Some(s)) if s <= 0.12 => Verdict::Holds,
        (Some(e), _) if e <= 0.12 => Verdict::Partly,
        _ => Verdict::DoesNotHold,
    };
    claims.push(
        "§4.1, Fig 10",
        "the FTDO estimate error converges to the origin within 0.12 s",
        "0.12 s".into(),
        format!(
            "|d − v_o| < {} rad/s² first at {} (slowest joint), for good from {}; after first entry it \
             returns to {:.3} rad/s² (joint {})",
            obs.tolerance,
            fmt_time(entry),
            fmt_time(settle),
            obs.max_after_entry[j],
            j + 1
        ),
        verdict,
        format!(
            "the error re-grows while the tracking transient makes d change fast: max |ḋ| = {:.0} rad/s³ \
             against the L = 3 behind T_o; the explicit-Euler observer also leaves an O(T) floor in v_o",
            m.max_abs_d_rate.iter().copied().fold(0.0, f64::max)
        ),
    );
}

/// §4.1, Fig 9: the torques are smooth, measured against the ideal tracking torque's variation.
fn torque_claim(claims: &mut ScenarioClaims<'_>, run: &RunOutcome) {
    let m = &run.metrics;
    let peak_j = argmax(&m.peak_abs_tau_nm);
    let ratio: Vec<f64> = m
        .chattering_nm_per_s
        .iter()
        .zip(&run.ideal_tau_variation_nm_per_s)
        .map(|(c, i)| c / i.max(1e-12))
        .collect();
    let rj = argmax(&ratio);
    let smooth = ratio.iter().all(|r| *r <= 2.0);
    claims.push(
        "§4.1, Fig 9",
        "all control torques are smooth and bounded, without chattering",
        "smooth, no chattering".into(),
        format!(
            "peak |τ{}| = {:.1} N·m at t = {:.4} s; chattering index (TV of τ per second, second half) \
             up to {:.0} N·m/s (joint {}) = {:.0}× that of the smooth ideal tracking torque",
            peak_j + 1,
            m.peak_abs_tau_nm[peak_j],
            m.peak_tau_time_s[peak_j],
            m.chattering_nm_per_s[rj],
            rj + 1,
            ratio[rj]
        ),
        if smooth { Verdict::Holds } else { Verdict::DoesNotHold },
        "k1·sgn(s) switches every control period once s ≈ 0, and φ(x)/x reaches 1/η near e2 = 0, which \
         makes a short torque spike in the reaching phase; both depend on the step (see convergence.md)"
            .into(),
    );
}

/// §4.1 and Theorem 1: the paper's fixed-time bounds, and the settling (`fine`) against them.
fn bound_claims(
    claims: &mut ScenarioClaims<'_>,
    m: &RunMetrics,
    b: &FixedTimeBounds,
    fine: Option<f64>,
) {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-3;
    claims.push(
        "§4.1, eqs 18, 43, 44, 47",
        "ε = 0.998, T_o = 0.644 s, T_r = 3.109 s, T_s = 3.107 s",
        "0.998, 0.644, 3.109, 3.107".into(),
        format!(
            "ε = {:.4}, T_o = {:.4} s, T_r = {:.4} s (T_r1 = {:.4}, T_r2 = {:.4}), T_s = {:.4} s",
            b.epsilon, b.t_observer, b.t_reach, b.t_reach_outer, b.t_reach_inner, b.t_sliding
        ),
        if close(b.epsilon, 0.998)
            && close(b.t_observer, 0.644)
            && close(b.t_reach, 3.109)
            && close(b.t_sliding, 3.107)
        {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "T_o needs L = 3 and the factor read as 1 − √(2g)/λ1; printed as 1 − √(2g/λ1) it is negative".into(),
    );
    claims.push(
        "§4.1, eq 48",
        "the fixed-time bound is T = 6.216 s",
        "6.216 s".into(),
        format!(
            "T_r + T_s = {:.4} s; eq (48) T_o + T_r + T_s = {:.4} s",
            b.t_total_paper, b.t_total_eq48
        ),
        Verdict::Partly,
        "the paper's 6.216 s is T_r + T_s: it leaves out the T_o that its own eq (48) adds".into(),
    );
    claims.push(
        "§3, Theorem 1",
        "e1 reaches 0 within the fixed time T",
        format!("T = {:.3} s", b.t_total_eq48),
        format!(
            "slowest joint below {:e} rad from {}",
            tracking_tolerance(m, 1),
            fmt_time(fine)
        ),
        if fine.is_some_and(|f| f <= b.t_total_eq48) {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "one initial condition only; a bound is only tested by a sweep over initial conditions"
            .into(),
    );
}

/// An observer's convergence as the claims of §4.2 quote it.
fn describe_convergence(p: &PassiveMetrics) -> String {
    format!(
        "max|δ| = {:.3e} at 0 s, {:.3} at 0.1 s, {:.3} at 0.2 s; |δ| < {} rad/s² for good from {}",
        p.initial_error_max,
        p.error_at_0_1s_max,
        p.error_at_0_2s_max,
        p.convergence.tolerance,
        fmt_time(worst(&p.convergence.settle_s))
    )
}

fn claims_42(run: &RunOutcome, out: &mut Vec<Claim>) {
    let find = |label: &str| run.passive.iter().find(|p| p.label == label);
    let (Some(ftdo), Some(fto)) = (find("FTDO"), find("FTO")) else {
        return;
    };
    let mut claims = ScenarioClaims {
        scenario: run.loaded.scenario.id.clone(),
        out,
    };
    ftdo_claims(&mut claims, ftdo);
    fto_claims(&mut claims, fto);
    claims.push(
        "§4.2, Fig 12",
        "far from the origin the FTDO converges faster than the FTO",
        "FTDO faster".into(),
        format!(
            "max|δ| at 0.1 s: FTDO {:.3}, FTO {:.3} rad/s²",
            ftdo.error_at_0_1s_max, fto.error_at_0_1s_max
        ),
        if ftdo.error_at_0_1s_max < fto.error_at_0_1s_max {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "from larger initial errors for the FTDO (its λ2 s‖s‖^(p−1) term makes v(0) larger)".into(),
    );
}

/// §4.2, Fig 12: the FTDO converges in under 0.1 s and does not over-estimate.
fn ftdo_claims(claims: &mut ScenarioClaims<'_>, ftdo: &PassiveMetrics) {
    let ftdo_settle = worst(&ftdo.convergence.settle_s);
    claims.push(
        "§4.2, Fig 12",
        "the FTDO estimates the disturbance in less than 0.1 s",
        "< 0.1 s".into(),
        describe_convergence(ftdo),
        if ftdo_settle.is_some_and(|t| t < 0.1) {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "δ = d − v; from w(0) = ±200 the initial estimate error is of order 1e4 rad/s²".into(),
    );
    let over = ftdo
        .convergence
        .overshoot_fraction
        .iter()
        .copied()
        .fold(0.0, f64::max);
    claims.push(
        "§4.2, Fig 12",
        "the FTDO does not over-estimate",
        "no overshoot".into(),
        format!(
            "largest opposite-sign excursion = {:.2} % of |δ(0)|",
            100.0 * over
        ),
        if over < 0.01 {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "overshoot = max of −sign(δ(0))·δ over the run, relative to |δ(0)|, per joint".into(),
    );
}

/// §4.2, Fig 12: the FTO crosses the origin after about 0.07 s, overshoots, and takes about
/// 0.2 s in total.
fn fto_claims(claims: &mut ScenarioClaims<'_>, fto: &PassiveMetrics) {
    let crossings = &fto.convergence.first_crossing_s;
    // The joint with the largest initial error speaks for the figure's large-error curves.
    let lead = argmax(&fto.convergence.initial_abs);
    let per_joint: Vec<String> = crossings.iter().map(|t| fmt_time(*t)).collect();
    let over_abs = fto
        .convergence
        .overshoot_abs
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let crosses = crossings.iter().any(Option::is_some) && over_abs > fto.convergence.tolerance;
    let lead_crossing = crossings[lead];
    claims.push(
        "§4.2, Fig 12",
        "the FTO reaches the origin after about 0.07 s, then leaves it (over-estimation)",
        "≈ 0.07 s, then overshoot".into(),
        format!(
            "first crossing of δ = 0 per joint: {}; largest overshoot {over_abs:.3} rad/s²",
            per_joint.join(", ")
        ),
        if crosses && lead_crossing.is_some_and(|t| (t - 0.07).abs() <= 0.035) {
            Verdict::Holds
        } else if crosses {
            Verdict::Partly
        } else {
            Verdict::DoesNotHold
        },
        format!(
            "verdict on joint {} (largest initial error); the overshoot is reproduced, its timing depends \
             on the initial error",
            lead + 1
        ),
    );
    let fto_settle = worst(&fto.convergence.settle_s);
    claims.push(
        "§4.2, Fig 12",
        "the FTO takes about 0.2 s in total",
        "≈ 0.2 s".into(),
        describe_convergence(fto),
        if fto_settle.is_some_and(|t| t <= 0.3) {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "after its overshoot the FTO error decays slowly (see fig12b)".into(),
    );
}

/// Every claim the runs can check, in the paper's order.
pub fn claims(runs: &[RunOutcome]) -> Vec<Claim> {
    let mut out = Vec::new();
    for run in runs {
        match run.loaded.scenario.id.as_str() {
            "4.1" => claims_41(run, &mut out),
            "4.2" => claims_42(run, &mut out),
            _ => {}
        }
    }
    out
}

/// The claims as a Markdown table.
pub fn markdown_table(claims: &[Claim]) -> String {
    let mut md = String::from("| scenario | source | claim | paper | measured | verdict | note |\n|---|---|---|---|---|---|---|\n");
    // A `|` inside a cell would end it.
    let cell = |text: &str| text.replace('|', "\\|");
    for c in claims {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | **{}** | {} |\n",
            cell(&c.scenario),
            cell(c.source),
            cell(c.claim),
            cell(&c.paper),
            cell(&c.measured),
            c.verdict.text(),
            cell(&c.note)
        ));
    }
    md
}
