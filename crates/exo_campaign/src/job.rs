//! One run of one controller: the scenario overlay it simulates, the streaming settling tracker,
//! and the step refinement.

use std::ops::ControlFlow;
use std::time::Instant;

use exo_model::PaperConstants;
use exo_sim::{merge_toml, Sample, Scenario};
use serde::{Deserialize, Serialize};

use crate::campaign::{Campaign, ControllerSpec, RunDraw};
use crate::CampaignError;

/// The start of the final in-band stretch of one signal, tracked sample by sample; this is what
/// [`exo_sim::settling_time`] computes from a whole recording.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Band {
    tolerance: f64,
    entered_at_s: Option<f64>,
}

impl Band {
    fn new(tolerance: f64) -> Self {
        Self {
            tolerance,
            entered_at_s: None,
        }
    }

    #[inline]
    fn update(&mut self, t_s: f64, value: f64) {
        if value.is_nan() || value.abs() >= self.tolerance {
            self.entered_at_s = None;
        } else if self.entered_at_s.is_none() {
            self.entered_at_s = Some(t_s);
        }
    }

    fn held_for(&self, t_s: f64, hold_s: f64) -> bool {
        self.entered_at_s.is_some_and(|t0| t_s - t0 >= hold_s)
    }
}

/// What one simulation at one control period measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Settling time of max |e1| (s).
    pub tracking_s: Option<f64>,
    /// Settling time of max |s| (s).
    pub surface_s: Option<f64>,
    /// Settling time of max |d − v_o| (s); `None` also when the law has no observer.
    pub observer_s: Option<f64>,
    /// Time of the last sample (the run stops once everything held for the hold window).
    pub stopped_at_s: f64,
    /// max |τ| (N·m).
    pub peak_abs_tau_nm: f64,
    /// max |q̇| (rad/s).
    pub peak_abs_qd: f64,
    /// max |ḋ| by differences (rad/s³): the paper's T_o assumes ≤ L.
    pub max_abs_d_rate: f64,
}

/// One row of a campaign's CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobResult {
    /// The campaign's fingerprint.
    pub campaign: String,
    /// Run index.
    pub run: usize,
    /// Controller label.
    pub controller: String,
    /// |e1(0)| (rad).
    pub e1_norm_rad: f64,
    /// |e2(0)| (rad/s).
    pub e2_norm_rad_per_s: f64,
    /// |s_o(0)| (rad/s).
    pub observer_error_norm: f64,
    /// Factor on τ_d.
    pub disturbance_scale: f64,
    /// The control period of the reported result (s).
    pub control_period_s: f64,
    /// Halvings made.
    pub refinements: u32,
    /// Whether the last two periods agreed (false also when no refinement was allowed).
    pub converged: bool,
    /// Settling time of max |e1| (s), empty if not settled.
    pub tracking_settle_s: Option<f64>,
    /// Settling time of max |s| (s).
    pub surface_settle_s: Option<f64>,
    /// Settling time of max |d − v_o| (s).
    pub observer_settle_s: Option<f64>,
    /// Time of the last simulated sample (s).
    pub stopped_at_s: Option<f64>,
    /// max |τ| (N·m).
    pub peak_abs_tau_nm: Option<f64>,
    /// max |q̇| (rad/s).
    pub peak_abs_qd_rad_per_s: Option<f64>,
    /// max |ḋ| (rad/s³).
    pub max_abs_d_rate: Option<f64>,
    /// Wall-clock time of all the job's simulations (s).
    pub wall_time_s: f64,
    /// Why the run failed, if it did (divergence, controller error).
    pub error: Option<String>,
}

fn array(v: &exo_model::JointVector) -> toml::Value {
    toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect())
}

fn table(entries: Vec<(&str, toml::Value)>) -> toml::Value {
    toml::Value::Table(
        entries
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect(),
    )
}

/// The scenario overlay of one job: merged onto the base scenario it is the exact run simulated,
/// and written to a file (with `base = ...`) it reproduces the run.
pub fn overlay(
    campaign: &Campaign,
    base: &Scenario,
    draw: &RunDraw,
    controller: &ControllerSpec,
    control_period_s: f64,
) -> toml::Table {
    let reference = base.reference.sample(0.0);
    let q0 = reference.q + draw.e1;
    let qd0 = reference.qd + draw.e2;
    let w0 = draw.e2 - draw.s_o;
    let amplitude =
        exo_model::JointVector::from(base.disturbance.amplitude_nm) * draw.disturbance_scale;
    let t = campaign.settling.tracking_tolerance_rad;
    [
        ("duration_s", toml::Value::Float(campaign.duration_s)),
        (
            "initial_state",
            table(vec![
                ("q_rad", array(&q0)),
                ("qd_rad_per_s", array(&qd0)),
                ("observer_w", array(&w0)),
                ("observer_z", array(&exo_model::JointVector::zeros())),
            ]),
        ),
        (
            "disturbance",
            table(vec![("amplitude_nm", array(&amplitude))]),
        ),
        (
            "simulation",
            table(vec![
                ("control_period_s", toml::Value::Float(control_period_s)),
                ("max_abs_q_rad", toml::Value::Float(campaign.max_abs_q_rad)),
                (
                    "max_abs_qd_rad_per_s",
                    toml::Value::Float(campaign.max_abs_qd_rad_per_s),
                ),
            ]),
        ),
        (
            "metrics",
            table(vec![
                (
                    "tracking_tolerances_rad",
                    toml::Value::Array(vec![toml::Value::Float(t)]),
                ),
                (
                    "observer_tolerance",
                    toml::Value::Float(campaign.settling.observer_tolerance),
                ),
            ]),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .chain(controller.scenario_overlay())
    .collect()
}

/// The base scenario with a job's overlay merged in.
pub fn job_scenario(
    base_table: &toml::Table,
    overlay: toml::Table,
) -> Result<Scenario, CampaignError> {
    let mut merged = base_table.clone();
    merge_toml(&mut merged, overlay);
    Scenario::from_table(merged).map_err(CampaignError::Scenario)
}

/// Simulates one scenario, stopping once every judged signal has held its band for the hold
/// window.
pub fn measure(
    scenario: &Scenario,
    constants: (&PaperConstants, &PaperConstants),
    campaign: &Campaign,
    judge_observer: bool,
) -> Result<Measured, exo_sim::SimError> {
    let mut setup = scenario.build(constants.0, constants.1)?;
    let s = &campaign.settling;
    let mut bands = [
        Band::new(s.tracking_tolerance_rad),
        Band::new(s.surface_tolerance),
        Band::new(s.observer_tolerance),
    ];
    let mut peak_tau = 0.0_f64;
    let mut peak_qd = 0.0_f64;
    let mut max_d_rate = 0.0_f64;
    let mut previous: Option<(f64, exo_model::JointVector)> = None;
    let hold = s.hold_s;
    let stopped_at_s = setup.run_until(|sample: &Sample, _| {
        let t = sample.t_s;
        bands[0].update(t, sample.e1.amax());
        bands[1].update(t, sample.s.amax());
        bands[2].update(t, (sample.d - sample.v_o).amax());
        peak_tau = peak_tau.max(sample.tau.amax());
        peak_qd = peak_qd.max(sample.qd.amax());
        if let Some((t0, d0)) = previous {
            max_d_rate = max_d_rate.max((sample.d - d0).amax() / (t - t0));
        }
        previous = Some((t, sample.d));
        let done = bands[0].held_for(t, hold)
            && bands[1].held_for(t, hold)
            && (!judge_observer || bands[2].held_for(t, hold));
        if done {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })?;
    Ok(Measured {
        tracking_s: bands[0].entered_at_s,
        surface_s: bands[1].entered_at_s,
        observer_s: if judge_observer {
            bands[2].entered_at_s
        } else {
            None
        },
        stopped_at_s,
        peak_abs_tau_nm: peak_tau,
        peak_abs_qd: peak_qd,
        max_abs_d_rate: max_d_rate,
    })
}

fn agree(a: Option<f64>, b: Option<f64>, rel: f64, abs: f64) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= (rel * b.abs()).max(abs),
        _ => false,
    }
}

/// Runs one job: the campaign's initial period, then halvings until two successive periods
/// agree on all three settling times (within the relative tolerance or two coarse periods).
pub fn run_job(
    campaign: &Campaign,
    base: &Scenario,
    base_table: &toml::Table,
    constants: (&PaperConstants, &PaperConstants),
    draw: &RunDraw,
    controller: &ControllerSpec,
) -> JobResult {
    let start = Instant::now();
    let judge_observer = controller.has_observer();
    let mut period = campaign.step.initial_period_s;
    let mut previous: Option<Measured> = None;
    let mut refinements = 0;
    let mut converged = false;
    let mut last: Result<Measured, String>;
    loop {
        let result = job_scenario(
            base_table,
            overlay(campaign, base, draw, controller, period),
        )
        .map_err(|e| e.to_string())
        .and_then(|sc| {
            measure(&sc, constants, campaign, judge_observer).map_err(|e| e.to_string())
        });
        if let (Ok(now), Some(before)) = (&result, &previous) {
            let (rel, abs) = (campaign.step.relative_tolerance, 4.0 * period);
            converged = agree(before.tracking_s, now.tracking_s, rel, abs)
                && agree(before.surface_s, now.surface_s, rel, abs)
                && agree(before.observer_s, now.observer_s, rel, abs);
        }
        last = result;
        if converged || refinements >= campaign.step.max_refinements {
            break;
        }
        // A failed run (divergence) is also refined: a finer period may cure it.
        previous = last.as_ref().ok().copied();
        period /= 2.0;
        refinements += 1;
    }
    let m = last.as_ref().ok();
    JobResult {
        campaign: campaign.fingerprint(),
        run: draw.run,
        controller: controller.label.clone(),
        e1_norm_rad: draw.e1.norm(),
        e2_norm_rad_per_s: draw.e2.norm(),
        observer_error_norm: draw.s_o.norm(),
        disturbance_scale: draw.disturbance_scale,
        control_period_s: period,
        refinements,
        converged,
        tracking_settle_s: m.and_then(|m| m.tracking_s),
        surface_settle_s: m.and_then(|m| m.surface_s),
        observer_settle_s: m.and_then(|m| m.observer_s),
        stopped_at_s: m.map(|m| m.stopped_at_s),
        peak_abs_tau_nm: m.map(|m| m.peak_abs_tau_nm),
        peak_abs_qd_rad_per_s: m.map(|m| m.peak_abs_qd),
        max_abs_d_rate: m.map(|m| m.max_abs_d_rate),
        wall_time_s: start.elapsed().as_secs_f64(),
        error: last.err(),
    }
}
