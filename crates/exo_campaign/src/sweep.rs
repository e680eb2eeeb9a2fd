//! Running a shard of a campaign in parallel, and merging shards.

use std::collections::{BTreeMap, BTreeSet};

use exo_model::PaperConstants;
use exo_sim::Scenario;
use rayon::prelude::*;

use crate::campaign::Campaign;
use crate::job::{run_job, JobResult};
use crate::CampaignError;

/// Shard k of n (1-based): the runs r with r mod n = k − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// k, 1..=n.
    pub index: usize,
    /// n ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Self = Self { index: 1, count: 1 };

    /// Parses `k/n` with 1 ≤ k ≤ n.
    pub fn parse(text: &str) -> Result<Self, CampaignError> {
        let bad = |rule: &str| CampaignError::Invalid {
            key: "--shard".into(),
            rule: format!("{rule} (got `{text}`)"),
        };
        let (k, n) = text.split_once('/').ok_or_else(|| bad("expected k/n"))?;
        let index: usize = k.trim().parse().map_err(|_| bad("k must be an integer"))?;
        let count: usize = n.trim().parse().map_err(|_| bad("n must be an integer"))?;
        if count == 0 || index == 0 || index > count {
            return Err(bad("need 1 ≤ k ≤ n"));
        }
        Ok(Self { index, count })
    }

    /// Whether run `run` belongs to this shard.
    pub fn contains(&self, run: usize) -> bool {
        run % self.count == self.index - 1
    }
}

/// The jobs (run, controller index) of a shard, minus those already done (resume).
pub fn shard_jobs(
    campaign: &Campaign,
    shard: Shard,
    done: &BTreeSet<(usize, String)>,
) -> Vec<(usize, usize)> {
    (0..campaign.runs)
        .filter(|r| shard.contains(*r))
        .flat_map(|r| (0..campaign.controllers.len()).map(move |c| (r, c)))
        .filter(|(r, c)| !done.contains(&(*r, campaign.controllers[*c].label.clone())))
        .collect()
}

/// Runs `jobs` on rayon's pool; `on_result` sees each result as it completes (in any order), and
/// the results come back sorted by (run, controller order).
pub fn run_jobs(
    campaign: &Campaign,
    base: &Scenario,
    base_table: &toml::Table,
    constants: (&PaperConstants, &PaperConstants),
    jobs: &[(usize, usize)],
    on_result: impl Fn(&JobResult) + Sync,
) -> Vec<JobResult> {
    let mut results: Vec<((usize, usize), JobResult)> = jobs
        .par_iter()
        .map(|&(run, c)| {
            let draw = campaign.draw(run);
            let result = run_job(
                campaign,
                base,
                base_table,
                constants,
                &draw,
                &campaign.controllers[c],
            );
            on_result(&result);
            ((run, c), result)
        })
        .collect();
    results.sort_by_key(|(key, _)| *key);
    results.into_iter().map(|(_, r)| r).collect()
}

/// Combines shards: one campaign fingerprint, no (run, controller) twice, sorted by run and the
/// campaign's controller order. Returns the rows and the runs missing from the campaign.
pub fn merge(
    campaign: &Campaign,
    shards: Vec<Vec<JobResult>>,
) -> Result<(Vec<JobResult>, Vec<usize>), CampaignError> {
    let fingerprint = campaign.fingerprint();
    let order: BTreeMap<&str, usize> = campaign
        .controllers
        .iter()
        .enumerate()
        .map(|(i, c)| (c.label.as_str(), i))
        .collect();
    let mut rows: BTreeMap<(usize, usize), JobResult> = BTreeMap::new();
    for row in shards.into_iter().flatten() {
        if row.campaign != fingerprint {
            return Err(CampaignError::Merge(format!(
                "run {} ({}) belongs to campaign {}, not {fingerprint} (a shard of another campaign or an edited campaign file)",
                row.run, row.controller, row.campaign
            )));
        }
        let c = *order.get(row.controller.as_str()).ok_or_else(|| {
            CampaignError::Merge(format!("unknown controller `{}`", row.controller))
        })?;
        if row.run >= campaign.runs {
            return Err(CampaignError::Merge(format!(
                "run {} is outside the campaign's {} runs",
                row.run, campaign.runs
            )));
        }
        if let Some(previous) = rows.insert((row.run, c), row) {
            return Err(CampaignError::Merge(format!(
                "run {} ({}) appears twice",
                previous.run, previous.controller
            )));
        }
    }
    let missing = (0..campaign.runs)
        .filter(|r| (0..campaign.controllers.len()).any(|c| !rows.contains_key(&(*r, c))))
        .collect();
    Ok((rows.into_values().collect(), missing))
}

/// Names a sorted list of runs for a message: up to 10 of them, and when they are exactly the runs
/// of one shard k/n (every run r with r mod n = k − 1), that shard, so that a merge refusal says
/// which shard to run again.
pub fn describe_runs(runs: &[usize], campaign_runs: usize) -> String {
    let shown: Vec<String> = runs.iter().take(10).map(ToString::to_string).collect();
    let mut text = format!(
        "run{} {}{}",
        if runs.len() == 1 { "" } else { "s" },
        shown.join(", "),
        if runs.len() > 10 {
            format!(", ... {} (sorted)", runs[runs.len() - 1])
        } else {
            String::new()
        }
    );
    // A single shard's runs: an arithmetic progression of step n from k − 1 < n that covers the
    // campaign; the step is only known from two runs.
    if let [first, second, ..] = runs {
        let n = second - first;
        let is_shard = *first < n
            && runs.windows(2).all(|w| w[1] - w[0] == n)
            && runs.len() == (campaign_runs - first).div_ceil(n);
        if is_shard {
            text.push_str(&format!(
                " = every run r with r mod {n} = {first}: shard {}/{n}",
                first + 1
            ));
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::describe_runs;

    #[test]
    fn a_missing_shard_is_named() {
        // Shard 3/8 of 50 runs: 2, 10, ..., 50 - 8 = 42.
        let runs: Vec<usize> = (2..50).step_by(8).collect();
        let text = describe_runs(&runs, 50);
        assert!(text.ends_with("shard 3/8"), "{text}");
        assert!(text.starts_with("runs 2, 10, 18"), "{text}");
        // One run short of the shard, or a gap: no shard named.
        assert!(!describe_runs(&runs[..runs.len() - 1], 50).contains("shard"));
        assert!(!describe_runs(&[2, 10, 26], 50).contains("shard"));
        assert_eq!(describe_runs(&[7], 50), "run 7");
        let many: Vec<usize> = (0..40).collect();
        assert!(describe_runs(&many, 50).contains("... 39"));
    }
}
