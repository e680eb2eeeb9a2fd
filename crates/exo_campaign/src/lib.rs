//! Verification campaigns: Monte Carlo sweeps of the closed loop over initial conditions and
//! disturbances, judging the paper's fixed-time claim (settling within T for every initial
//! condition) and comparing controllers on the same draws.
//!
//! ```text
//!   campaign file ──► draw(run k) = e1(0), e2(0), s_o(0), τ_d scale   (from (seed, k) alone)
//!        │                   │
//!        │      per controller: overlay on the base scenario ──► closed loop at T, T/2, ...
//!        │                   │          (until the settling times agree; stops once settled)
//!        ▼                   ▼
//!   shard k/n ──► rows (CSV) ──► merge ──► summary (max settling against T_o, T_r, T_s, T)
//! ```
//!
//! Principal items:
//! - [`Campaign`]: the TOML file (distributions, settling bands, step refinement, controllers);
//! - [`run_job`] and [`JobResult`]: one run of one controller, one CSV row;
//! - [`Shard`], [`shard_jobs`], [`run_jobs`] (rayon) and [`merge`];
//! - [`CampaignSummary`]: the verdict.
//!
//! The step size is refined, not adapted: each job runs at the campaign's period, then at halves
//! of it, until two successive periods give the same settling times (within a relative tolerance
//! or four periods), up to `step.max_refinements` halvings; the finer result is reported, with
//! whether it converged.

mod campaign;
mod job;
mod summary;
mod sweep;

pub use campaign::{Campaign, ControllerSpec, Range, RunDraw, Scale, SettlingConfig, StepConfig};
pub use job::{job_scenario, measure, overlay, run_job, JobResult, Measured};
pub use summary::{CampaignSummary, ControllerSummary, Worst, WorstRuns};
pub use sweep::{describe_runs, merge, run_jobs, shard_jobs, Shard};

/// Everything that can go wrong in a campaign.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The campaign file is not valid TOML or has a missing or unknown key.
    #[error("campaign: {message}")]
    Parse {
        /// The parser's message with key, line and column.
        message: String,
    },
    /// A campaign value breaks a rule.
    #[error("campaign key `{key}`: {rule}")]
    Invalid {
        /// The key.
        key: String,
        /// The rule.
        rule: String,
    },
    /// A job's scenario is invalid. The cause is part of the message and not also a `source()`
    /// (a chain printer would repeat it), so a row's `error` text from `to_string()` is complete.
    #[error("job scenario: {0}")]
    Scenario(exo_sim::SimError),
    /// The campaign would cost more than the caller's budget.
    #[error(transparent)]
    OverBudget(exo_sim::SimError),
    /// Shards do not fit together.
    #[error("merge: {0}")]
    Merge(String),
    /// A result file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
}

impl From<exo_sim::SimError> for CampaignError {
    fn from(e: exo_sim::SimError) -> Self {
        Self::Scenario(e)
    }
}

/// Writes rows as CSV (a header, then one line per row).
pub fn write_csv(writer: impl std::io::Write, rows: &[JobResult]) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(writer);
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

/// Reads rows from CSV text. With `tolerate_truncated_tail`, an unparsable last line (a shard
/// interrupted mid-write) is dropped instead of failing; any other bad line is an error naming it.
pub fn read_csv(
    text: &str,
    path: &str,
    tolerate_truncated_tail: bool,
) -> Result<Vec<JobResult>, CampaignError> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let records: Vec<_> = reader.deserialize::<JobResult>().collect();
    let n = records.len();
    let mut rows = Vec::with_capacity(n);
    for (i, r) in records.into_iter().enumerate() {
        match r {
            Ok(row) => rows.push(row),
            Err(_) if tolerate_truncated_tail && i + 1 == n && !text.ends_with('\n') => {}
            Err(e) => {
                return Err(CampaignError::Io {
                    path: path.to_owned(),
                    message: format!("row {}: {e}", i + 1),
                })
            }
        }
    }
    Ok(rows)
}
