//! The campaign file (`models/campaigns/*.toml`): what to vary, how to judge settling, which
//! controllers to compare.

use exo_model::{JointVector, N_JOINTS};
use exo_sim::{Budget, LawKind, Limit};
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;
use serde::Deserialize;

use crate::CampaignError;

/// How a magnitude is drawn between `min` and `max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Uniform in the logarithm (each decade equally likely); needs min > 0.
    Log,
    /// Uniform.
    #[default]
    Linear,
}

/// A magnitude range.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Distribution between them.
    #[serde(default)]
    pub scale: Scale,
}

impl Range {
    fn validate(&self, key: &str) -> Result<(), CampaignError> {
        let bad = |rule: String| CampaignError::Invalid {
            key: key.to_owned(),
            rule,
        };
        if !(self.min.is_finite() && self.max.is_finite() && self.min >= 0.0) {
            return Err(bad(format!(
                "min and max must be finite and ≥ 0 (got {}, {})",
                self.min, self.max
            )));
        }
        if self.min > self.max {
            return Err(bad(format!("min {} > max {}", self.min, self.max)));
        }
        if self.scale == Scale::Log && self.min <= 0.0 {
            return Err(bad("scale = \"log\" needs min > 0".to_owned()));
        }
        Ok(())
    }

    fn draw(&self, rng: &mut Pcg64Mcg) -> f64 {
        if self.min == self.max {
            return self.min;
        }
        let u: f64 = rng.random();
        match self.scale {
            Scale::Linear => self.min + u * (self.max - self.min),
            Scale::Log => (self.min.ln() + u * (self.max.ln() - self.min.ln())).exp(),
        }
    }
}

/// The bands and the hold window that define "settled".
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettlingConfig {
    /// max_i |e1_i| below this (rad).
    pub tracking_tolerance_rad: f64,
    /// max_i |s_i| below this (the sliding variable of eq 19).
    pub surface_tolerance: f64,
    /// max_i |d_i − v_o,i| below this (rad/s²).
    pub observer_tolerance: f64,
    /// A run stops once every criterion has held for this long (s); a signal that leaves its band
    /// later would be missed, so the test suite re-runs runs in full to check.
    pub hold_s: f64,
}

/// The control period and its refinement.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepConfig {
    /// First control period tried (s).
    pub initial_period_s: f64,
    /// Settling times of two successive halvings agreeing within this fraction (or two periods)
    /// is convergence.
    pub relative_tolerance: f64,
    /// How many times the period may be halved (0: one run at the initial period, unchecked).
    pub max_refinements: u32,
}

/// One controller of the comparison.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Name in tables and plots.
    pub label: String,
    /// The law (`ntsmc`, `finite_time_ntsm`, `pd_gravity`, `computed_torque`, `pd_gravity_ftdo`,
    /// `computed_torque_ftdo`).
    pub law: LawKind,
    /// The observer of an NTSMC or observer-fed baseline law (`fixed_time`, `finite_time`, `none`).
    #[serde(default = "default_observer")]
    pub observer: exo_control::ObserverKind,
    /// Baseline gains.
    pub kp: Option<[f64; N_JOINTS]>,
    /// Baseline gains.
    pub kd: Option<[f64; N_JOINTS]>,
    /// Further scenario keys for this controller only, e.g. `{ variant = { switching =
    /// "boundary_layer", boundary_layer_width = 0.05 } }`.
    #[serde(default)]
    pub overlay: toml::Table,
}

fn default_observer() -> exo_control::ObserverKind {
    exo_control::ObserverKind::FixedTime
}

impl ControllerSpec {
    /// Whether this is the paper's design (NTSMC + FTDO), the one the fixed-time claim is about.
    pub fn is_paper_design(&self) -> bool {
        self.law == LawKind::Ntsmc
            && self.observer == exo_control::ObserverKind::FixedTime
            && !self.overlay.contains_key("variant")
    }

    /// The `[law]` and `[observer]` tables that select this controller in a scenario.
    pub fn scenario_overlay(&self) -> toml::Table {
        let law = match self.law {
            LawKind::Ntsmc => "ntsmc",
            LawKind::FiniteTimeNtsm => "finite_time_ntsm",
            LawKind::PdGravity => "pd_gravity",
            LawKind::ComputedTorque => "computed_torque",
            LawKind::PdGravityFtdo => "pd_gravity_ftdo",
            LawKind::ComputedTorqueFtdo => "computed_torque_ftdo",
        };
        let observer = match self.observer {
            exo_control::ObserverKind::FixedTime => "fixed_time",
            exo_control::ObserverKind::FiniteTime => "finite_time",
            exo_control::ObserverKind::None => "none",
        };
        let array =
            |v: &[f64; N_JOINTS]| toml::Value::Array(v.iter().map(|x| (*x).into()).collect());
        let mut law_table = toml::Table::new();
        law_table.insert("kind".into(), law.into());
        if let Some(kp) = &self.kp {
            law_table.insert("kp".into(), array(kp));
        }
        if let Some(kd) = &self.kd {
            law_table.insert("kd".into(), array(kd));
        }
        let mut observer_table = toml::Table::new();
        observer_table.insert("kind".into(), observer.into());
        let mut t = toml::Table::new();
        t.insert("law".into(), law_table.into());
        t.insert("observer".into(), observer_table.into());
        exo_sim::merge_toml(&mut t, self.overlay.clone());
        t
    }

    /// Whether the law has an observer whose settling is judged.
    pub fn has_observer(&self) -> bool {
        !matches!(self.law, LawKind::PdGravity | LawKind::ComputedTorque)
            && self.observer != exo_control::ObserverKind::None
    }
}

fn default_max_abs_q() -> f64 {
    1e9
}

fn default_max_abs_qd() -> f64 {
    1e12
}

/// A whole campaign.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    /// Identifier, written into every result row.
    pub name: String,
    /// What it tests.
    #[serde(default)]
    pub description: String,
    /// The scenario every run starts from, relative to the campaign file.
    pub base_scenario: String,
    /// Number of draws (each run is one draw, simulated with every controller).
    pub runs: usize,
    /// Seed of the draws; run k's draw depends only on (seed, k).
    pub seed: u64,
    /// Length of each run (s).
    pub duration_s: f64,
    /// |e1(0)| (rad), in a uniformly random direction.
    pub initial_error: Range,
    /// |e2(0)| (rad/s), in a uniformly random direction.
    pub initial_velocity_error: Range,
    /// |s_o(0)| = |e2(0) − w(0)| (rad/s), in a uniformly random direction; z(0) = 0.
    pub observer_error: Range,
    /// Factor on the base scenario's τ_d amplitude.
    pub disturbance_scale: Range,
    /// What "settled" means.
    pub settling: SettlingConfig,
    /// Control period and refinement.
    pub step: StepConfig,
    /// |q_i| beyond this is divergence (rad); the sweep's errors reach 10³ rad.
    #[serde(default = "default_max_abs_q")]
    pub max_abs_q_rad: f64,
    /// |q̇_i| beyond this is divergence (rad/s).
    #[serde(default = "default_max_abs_qd")]
    pub max_abs_qd_rad_per_s: f64,
    /// The controllers compared (at least one).
    pub controllers: Vec<ControllerSpec>,
    /// FNV-1a of the file's keys and values, set by [`Campaign::from_toml_str`].
    #[serde(skip)]
    fingerprint: String,
}

/// The random part of one run, shared by every controller (a paired comparison).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunDraw {
    /// Run index (0-based).
    pub run: usize,
    /// e1(0) (rad).
    pub e1: JointVector,
    /// e2(0) (rad/s).
    pub e2: JointVector,
    /// s_o(0) (rad/s).
    pub s_o: JointVector,
    /// Factor on τ_d.
    pub disturbance_scale: f64,
}

fn random_direction(rng: &mut Pcg64Mcg) -> JointVector {
    loop {
        let v = JointVector::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal));
        let n = v.norm();
        if n > 1e-12 {
            return v / n;
        }
    }
}

impl Campaign {
    /// Parses and validates a campaign file's text.
    pub fn from_toml_str(text: &str) -> Result<Self, CampaignError> {
        let parse = |e: toml::de::Error| CampaignError::Parse {
            message: e.to_string(),
        };
        let mut c: Self = toml::from_str(text).map_err(parse)?;
        c.validate()?;
        // The parsed table, written back: comments and layout do not change the fingerprint,
        // any key or value does.
        let table: toml::Table = toml::from_str(text).map_err(parse)?;
        let canonical = toml::to_string(&table).unwrap_or_else(|_| text.to_owned());
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in canonical.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        c.fingerprint = format!("{h:016x}");
        Ok(c)
    }

    /// Checks every rule.
    pub fn validate(&self) -> Result<(), CampaignError> {
        let bad = |key: &str, rule: String| CampaignError::Invalid {
            key: key.to_owned(),
            rule,
        };
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(
                    key,
                    format!("must be finite and > 0 (got {})", exo_sim::show(v)),
                ))
            }
        };
        if self.runs == 0 {
            return Err(bad("runs", "must be ≥ 1".to_owned()));
        }
        positive("duration_s", self.duration_s)?;
        self.initial_error.validate("initial_error")?;
        self.initial_velocity_error
            .validate("initial_velocity_error")?;
        self.observer_error.validate("observer_error")?;
        self.disturbance_scale.validate("disturbance_scale")?;
        let s = &self.settling;
        positive("settling.tracking_tolerance_rad", s.tracking_tolerance_rad)?;
        positive("settling.surface_tolerance", s.surface_tolerance)?;
        positive("settling.observer_tolerance", s.observer_tolerance)?;
        positive("settling.hold_s", s.hold_s)?;
        positive("step.initial_period_s", self.step.initial_period_s)?;
        if (self.duration_s / self.step.initial_period_s).round() < 1.0 {
            return Err(bad(
                "step.initial_period_s",
                format!(
                    "must not be longer than duration_s = {} (got {})",
                    self.duration_s, self.step.initial_period_s
                ),
            ));
        }
        positive("step.relative_tolerance", self.step.relative_tolerance)?;
        if self.step.max_refinements > 10 {
            return Err(bad(
                "step.max_refinements",
                format!("at most 10 (got {})", self.step.max_refinements),
            ));
        }
        positive("max_abs_q_rad", self.max_abs_q_rad)?;
        positive("max_abs_qd_rad_per_s", self.max_abs_qd_rad_per_s)?;
        if self.controllers.is_empty() {
            return Err(bad(
                "controllers",
                "needs at least one [[controllers]]".to_owned(),
            ));
        }
        for (i, c) in self.controllers.iter().enumerate() {
            if c.label.trim().is_empty() {
                return Err(bad(
                    &format!("controllers[{i}].label"),
                    "must not be empty".into(),
                ));
            }
            if self.controllers[..i].iter().any(|o| o.label == c.label) {
                return Err(bad(
                    &format!("controllers[{i}].label"),
                    format!("`{}` is used twice", c.label),
                ));
            }
        }
        Ok(())
    }

    /// Refuses a campaign over `budget`, naming the keys: its runs (draws × controllers ×
    /// attempts, the whole campaign) against the run limit, and the most steps `jobs` jobs (one
    /// shard's draws × controllers) can take against the step limit: every job refined to the last
    /// halving (jobs stop once settled, so this is an upper bound), each period stepping the base
    /// scenario's `plant_substeps`.
    pub fn check_budget(
        &self,
        jobs: usize,
        plant_substeps: u32,
        budget: &Budget,
    ) -> Result<(), CampaignError> {
        let attempts = f64::from(self.step.max_refinements) + 1.0;
        // The whole campaign's runs, whatever the shard: listing a shard's jobs goes over every
        // draw.
        let runs = self.runs as f64 * self.controllers.len() as f64 * attempts;
        let over = CampaignError::OverBudget;
        budget
            .check(
                Limit::Runs,
                runs,
                "runs × controllers × (step.max_refinements + 1)",
                &format!("{} × {} × {attempts}", self.runs, self.controllers.len()),
            )
            .map_err(over)?;
        let periods = (self.duration_s / self.step.initial_period_s).round();
        // Periods of the halvings: P (1 + 2 + ... + 2^R) = P (2^(R+1) − 1).
        let refined = periods * (2f64.powf(attempts) - 1.0);
        let steps = jobs as f64 * refined * f64::from(plant_substeps);
        budget
            .check(
                Limit::Steps,
                steps,
                "runs, duration_s, step.initial_period_s, step.max_refinements (jobs of this shard)",
                &format!(
                    "{} runs ({jobs} jobs), {} s, {} s, {}",
                    self.runs,
                    exo_sim::show(self.duration_s),
                    exo_sim::show(self.step.initial_period_s),
                    self.step.max_refinements
                ),
            )
            .map_err(over)
    }

    /// The draw of run `run`: reproducible from (seed, run) alone, so shards need no coordination.
    pub fn draw(&self, run: usize) -> RunDraw {
        let stream = self.seed ^ (run as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let mut rng = Pcg64Mcg::seed_from_u64(stream);
        let e1 = random_direction(&mut rng) * self.initial_error.draw(&mut rng);
        let e2 = random_direction(&mut rng) * self.initial_velocity_error.draw(&mut rng);
        let s_o = random_direction(&mut rng) * self.observer_error.draw(&mut rng);
        RunDraw {
            run,
            e1,
            e2,
            s_o,
            disturbance_scale: self.disturbance_scale.draw(&mut rng),
        }
    }

    /// A fingerprint of the campaign file's keys and values, written into every row so that
    /// merging and resuming refuse rows of a different or edited campaign.
    pub fn fingerprint(&self) -> String {
        self.fingerprint.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn campaign(runs: usize, refinements: u32) -> Campaign {
        let text = include_str!("../../../models/campaigns/ci-small.toml")
            .replace("runs = 6", &format!("runs = {runs}"))
            .replace(
                "max_refinements = 1",
                &format!("max_refinements = {refinements}"),
            );
        Campaign::from_toml_str(&text).expect("valid campaign")
    }

    fn budget(max_runs: f64, max_steps: f64) -> Budget {
        Budget {
            max_runs,
            max_steps,
            ..Budget::default()
        }
    }

    /// ci-small: 3 controllers, 10 s at 5e-4 s (2e4 periods), one sub-step.
    #[test]
    fn runs_and_steps_are_held_to_the_limit_and_refused_one_beyond() {
        let c = campaign(6, 1);
        let jobs = 6 * 3;
        // 6 × 3 × 2 attempts = 36 runs.
        assert!(c
            .check_budget(jobs, 1, &budget(36.0, f64::INFINITY))
            .is_ok());
        let e = c
            .check_budget(jobs, 1, &budget(35.0, f64::INFINITY))
            .expect_err("over");
        assert_eq!(
            e.to_string(),
            "runs × controllers × (step.max_refinements + 1) = 6 × 3 × 2: 3.600e1 runs, over the \
             budget of 3.500e1 (raise it with --max-runs)"
        );
        // 18 jobs × 2e4 × (1 + 2) periods = 1.08e6 steps; with 4 sub-steps 4.32e6.
        assert!(c.check_budget(jobs, 1, &budget(1e6, 1.08e6)).is_ok());
        assert!(c.check_budget(jobs, 1, &budget(1e6, 1.08e6 - 1.0)).is_err());
        assert!(c.check_budget(jobs, 4, &budget(1e6, 4.32e6)).is_ok());
        assert!(c.check_budget(jobs, 4, &budget(1e6, 4.32e6 - 1.0)).is_err());
        // The largest count and refinement still refuse cleanly.
        let huge = campaign(i64::MAX as usize, 10);
        assert!(huge
            .check_budget(usize::MAX, u32::MAX, &Budget::default())
            .is_err());
    }

    #[test]
    fn the_period_must_fit_the_run_and_refinements_are_at_most_ten() {
        let text = include_str!("../../../models/campaigns/ci-small.toml");
        assert!(Campaign::from_toml_str(
            &text.replace("max_refinements = 1", "max_refinements = 10")
        )
        .is_ok());
        let e =
            Campaign::from_toml_str(&text.replace("max_refinements = 1", "max_refinements = 11"))
                .expect_err("11");
        assert!(e.to_string().contains("step.max_refinements"), "{e}");
        let e = Campaign::from_toml_str(&text.replace("duration_s = 10.0", "duration_s = 1e-4"))
            .expect_err("shorter than a period");
        assert!(e.to_string().contains("step.initial_period_s"), "{e}");
        assert!(
            Campaign::from_toml_str(&text.replace("duration_s = 10.0", "duration_s = 5e-4"))
                .is_ok()
        );
        let e = Campaign::from_toml_str(&text.replace("runs = 6", "runs = 0")).expect_err("0");
        assert!(e.to_string().contains("`runs`"), "{e}");
    }
}
