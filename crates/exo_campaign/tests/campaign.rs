//! exo_campaign's own tests: draws reproducible from (seed, run) alone, the shard arithmetic,
//! merge refusals and the streaming settling bookkeeping against `exo_sim::settling_time`.

use std::collections::BTreeSet;
use std::ops::ControlFlow;

use exo_campaign::{
    job_scenario, measure, merge, overlay, shard_jobs, Campaign, CampaignError, JobResult, Shard,
};
use exo_model::PaperConstants;
use exo_sim::{settling_time, Sample, Scenario};

fn root(rel: &str) -> String {
    format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn campaign() -> Campaign {
    Campaign::from_toml_str(&read("models/campaigns/fixed-time-sweep.toml")).expect("campaign")
}

/// The campaign's base scenario (4.1) as a table and parsed, and the paper's constants.
fn base() -> (toml::Table, Scenario, PaperConstants) {
    let table: toml::Table =
        toml::from_str(&read("models/scenarios/4.1-fixed-time-tracking.toml")).expect("TOML");
    let scenario = Scenario::from_table(table.clone()).expect("4.1 parses");
    let constants =
        PaperConstants::from_toml_str(&read("models/constants/paper.toml")).expect("constants");
    (table, scenario, constants)
}

#[test]
fn a_draw_depends_on_the_seed_and_the_run_alone() {
    let c = campaign();
    let later = c.draw(17);
    for run in 0..17 {
        let _ = c.draw(run);
    }
    assert_eq!(
        c.draw(17),
        later,
        "drawing other runs first changes nothing"
    );
    assert_eq!(campaign().draw(17), later, "a fresh parse draws the same");
    assert_ne!(c.draw(18), later, "runs differ");
    assert_eq!(later.run, 17);
    // Another seed, another draw.
    let text = read("models/campaigns/fixed-time-sweep.toml").replace("seed = 20201", "seed = 7");
    let other = Campaign::from_toml_str(&text).expect("campaign");
    assert_ne!(other.draw(17), later);
    // Each magnitude lies in its range: |e1(0)| in [1e-3, 1e3], the τ_d scale in [0, 2].
    for run in 0..200 {
        let d = c.draw(run);
        let e1 = d.e1.norm();
        assert!(
            (1e-3 * (1.0 - 1e-12)..=1e3 * (1.0 + 1e-12)).contains(&e1),
            "run {run}: {e1}"
        );
        assert!((0.0..=2.0).contains(&d.disturbance_scale), "run {run}");
    }
}

#[test]
fn shards_split_the_runs_without_overlap_or_gap() {
    assert_eq!(Shard::parse("2/3").ok(), Some(Shard { index: 2, count: 3 }));
    assert_eq!(Shard::parse(" 1 / 1 ").ok(), Some(Shard::ALL));
    for bad in ["0/3", "4/3", "3", "a/3", "1/0", "1/-2"] {
        match Shard::parse(bad) {
            Err(CampaignError::Invalid { key, rule }) => {
                assert_eq!(key, "--shard");
                assert!(rule.contains(bad), "the rule quotes the input: {rule}");
            }
            other => panic!("`{bad}` must be refused, got {other:?}"),
        }
    }
    let c = campaign();
    let none = BTreeSet::new();
    let all = shard_jobs(&c, Shard::ALL, &none);
    assert_eq!(all.len(), c.runs * c.controllers.len());
    for n in [1, 2, 3, 7] {
        let mut union: Vec<(usize, usize)> = (1..=n)
            .flat_map(|k| {
                shard_jobs(&c, Shard { index: k, count: n }, &none)
                    .into_iter()
                    .inspect(move |(run, _)| assert_eq!(run % n, k - 1))
            })
            .collect();
        union.sort_unstable();
        assert_eq!(union, all, "the {n} shards are the campaign, each job once");
    }
    // Resuming skips the jobs already done, and only those.
    let label = c.controllers[0].label.clone();
    let done: BTreeSet<(usize, String)> = [(0, label.clone()), (5, label)].into_iter().collect();
    let rest = shard_jobs(&c, Shard::ALL, &done);
    assert_eq!(rest.len(), all.len() - 2);
    assert!(!rest.contains(&(0, 0)) && !rest.contains(&(5, 0)) && rest.contains(&(0, 1)));
}

fn row(c: &Campaign, run: usize, controller: usize) -> JobResult {
    JobResult {
        campaign: c.fingerprint(),
        run,
        controller: c.controllers[controller].label.clone(),
        e1_norm_rad: 1.0,
        e2_norm_rad_per_s: 0.0,
        observer_error_norm: 0.0,
        disturbance_scale: 1.0,
        control_period_s: 1.25e-4,
        refinements: 0,
        converged: true,
        tracking_settle_s: Some(1.0),
        surface_settle_s: Some(1.0),
        observer_settle_s: None,
        stopped_at_s: Some(2.0),
        peak_abs_tau_nm: Some(1.0),
        peak_abs_qd_rad_per_s: Some(1.0),
        max_abs_d_rate: Some(1.0),
        wall_time_s: 0.0,
        error: None,
    }
}

fn merge_error(c: &Campaign, rows: Vec<JobResult>) -> String {
    match merge(c, vec![rows]) {
        Err(CampaignError::Merge(message)) => message,
        other => panic!("the merge must be refused, got {other:?}"),
    }
}

#[test]
fn merge_sorts_reports_missing_runs_and_refuses_foreign_or_repeated_rows() {
    let c = campaign();
    let n = c.controllers.len();
    // Two shards in any order come back sorted by run and controller order.
    let (rows, missing) = merge(
        &c,
        vec![vec![row(&c, 3, 1), row(&c, 0, 0)], vec![row(&c, 3, 0)]],
    )
    .expect("merges");
    let keys: Vec<(usize, &str)> = rows
        .iter()
        .map(|r| (r.run, r.controller.as_str()))
        .collect();
    let label = |i: usize| c.controllers[i].label.as_str();
    assert_eq!(keys, [(0, label(0)), (3, label(0)), (3, label(1))]);
    assert_eq!(
        missing,
        (0..c.runs).collect::<Vec<_>>(),
        "no run has all {n} controllers"
    );

    let mut foreign = row(&c, 1, 0);
    foreign.campaign = "0123".into();
    assert!(merge_error(&c, vec![foreign]).contains("belongs to campaign 0123"));
    assert!(merge_error(&c, vec![row(&c, 2, 0), row(&c, 2, 0)]).contains("run 2"));
    assert!(merge_error(&c, vec![row(&c, 2, 0), row(&c, 2, 0)]).contains("appears twice"));
    let mut unknown = row(&c, 1, 0);
    unknown.controller = "nobody".into();
    assert!(merge_error(&c, vec![unknown]).contains("unknown controller `nobody`"));
    assert!(merge_error(&c, vec![row(&c, c.runs, 0)]).contains("outside the campaign"));
}

/// The streaming bands of `measure` (which stop the run once settled) give the settling times
/// `exo_sim::settling_time` finds on the full recording of the same run up to the same stop.
#[test]
fn streaming_settling_times_agree_with_the_recorded_ones() {
    let c = campaign();
    let (table, base, k) = base();
    let spec = &c.controllers[0];
    let period = c.step.initial_period_s * 8.0;
    let draw = c.draw(4);
    let scenario = job_scenario(&table, overlay(&c, &base, &draw, spec, period)).expect("job");
    let m = measure(&scenario, (&k, &k), &c, spec.has_observer()).expect("runs");
    assert!(m.tracking_s.is_some(), "run 4 settles: {m:?}");

    let mut setup = scenario.build(&k, &k).expect("builds");
    let mut samples: Vec<Sample> = Vec::new();
    setup
        .run_until(|s, _| {
            samples.push(*s);
            if s.t_s >= m.stopped_at_s {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .expect("runs");
    let times: Vec<f64> = samples.iter().map(|s| s.t_s).collect();
    let s = &c.settling;
    let tracking = settling_time(
        &times,
        samples.iter().map(|x| x.e1.amax()),
        s.tracking_tolerance_rad,
    );
    let surface = settling_time(
        &times,
        samples.iter().map(|x| x.s.amax()),
        s.surface_tolerance,
    );
    assert_eq!(m.tracking_s, tracking);
    assert_eq!(m.surface_s, surface);
    if spec.has_observer() {
        let observer = settling_time(
            &times,
            samples.iter().map(|x| (x.d - x.v_o).amax()),
            s.observer_tolerance,
        );
        assert_eq!(m.observer_s, observer);
    }
}
