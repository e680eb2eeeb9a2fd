//! The example arms end to end through the `exofmu` binary: `models/scenarios/own-arm-planar-2link.toml`
//! (2 joints) and `own-arm-panda.toml` (7 joints) run on the rigid-body and the Rapier plants, at
//! their full duration (the claim is that e1 settles before T and stays settled until the end).
//!
//! Checked from the written time series, not from `metrics.json`'s own settling figures: every
//! value finite; |e1| within the scenario's tightest band (1e-3 rad) on every joint from some
//! time t_s on, and t_s < T, where T = T_o + T_r + T_s (eq. 48) is computed here from the scenario
//! by `ControllerConfig::bounds()`; the two plants' q agree to [`PLANT_AGREEMENT_RAD`] at every
//! sample. On the 2-link the observer error also enters its band (0.1) before T_o and stays.
//! On the Panda it does not at the 0.125 ms period (g = 1450: |v_o − d| keeps chattering up to
//! about 1.4 rad/s² after entry; docs/own-arm.md gives the numbers), so that claim is not asserted
//! there.
//!
//! Gains the paper's conditions refuse for an arm (the paper's g = 20 on the Panda, where
//! L = 290, and on the 2-link, where L = 8.2; λ1 below √(2g) on the 2-link) are refused through
//! the scenario path, the rule named.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::Path;

use common::{exofmu, repo, stderr};
use exo_sim::Scenario;

/// The rigid-body (RK4) and Rapier plants integrate the same arm by different methods; measured
/// worst |q_rigid − q_rapier| is 1.8e-5 rad (2-link) and 1.7e-5 rad (Panda) over 8 s.
const PLANT_AGREEMENT_RAD: f64 = 1e-4;

struct Series {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Series {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        Self { header, rows }
    }

    /// The columns `PREFIX_1`, `PREFIX_2`, ...
    fn columns(&self, prefix: &str) -> Vec<usize> {
        let p = format!("{prefix}_");
        self.header
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.strip_prefix(&p)
                    .is_some_and(|i| i.parse::<usize>().is_ok())
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The first time from which |column| ≤ tol for every listed column until the end.
    fn settled_from(&self, columns: &[usize], tol: f64) -> Option<f64> {
        let last_out = self
            .rows
            .iter()
            .rposition(|r| columns.iter().any(|&c| r[c].abs() > tol));
        match last_out {
            None => Some(self.rows[0][0]),
            Some(k) => self.rows.get(k + 1).map(|r| r[0]),
        }
    }
}

/// The scenario's T (eq. 48) and T_o, computed from the file by the library's bounds.
fn bounds<const N: usize>(scenario: &str) -> (f64, f64) {
    let text = std::fs::read_to_string(repo().join(scenario)).unwrap();
    let sc = Scenario::<N>::parse_table(toml::from_str(&text).unwrap()).unwrap();
    let b = sc.control.bounds().unwrap().unwrap();
    (b.t_total_eq48, b.t_observer)
}

/// Runs `scenario` on both plants and checks the claims; returns the settling time per plant.
fn check_arm<const N: usize>(scenario: &str, id: &str, observer_claim: bool) -> [f64; 2] {
    let (t_bound_s, t_observer_s) = bounds::<N>(scenario);
    let dir = tempfile::tempdir().unwrap();
    let started = std::time::Instant::now();
    let o = exofmu(&[
        "run",
        scenario,
        "--plant",
        "all",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    eprintln!(
        "{id}: both plants in {:.2} s",
        started.elapsed().as_secs_f64()
    );
    let series = ["rigid", "rapier"]
        .map(|p| Series::read(&dir.path().join(id).join(p).join("timeseries.csv")));
    let mut settled = [0.0; 2];
    for (s, plant) in series.iter().zip(["rigid", "rapier"]) {
        let e1 = s.columns("e1_rad");
        assert_eq!(e1.len(), N, "{id} {plant}: {:?}", s.header);
        assert!(
            s.rows.iter().flatten().all(|v| v.is_finite()),
            "{id} {plant}: a non-finite value in the time series"
        );
        let t_s = s
            .settled_from(&e1, 1e-3)
            .unwrap_or_else(|| panic!("{id} {plant}: |e1| ≤ 1e-3 rad is not reached"));
        eprintln!("{id} {plant}: |e1| ≤ 1e-3 rad from {t_s} s on; T = {t_bound_s} s");
        assert!(
            t_s < t_bound_s,
            "{id} {plant}: settles at {t_s} s, after T = {t_bound_s} s"
        );
        // The band must be held for a while after T, or "settled" would mean nothing.
        let end_s = s.rows.last().unwrap()[0];
        assert!(end_s > t_bound_s + 1.0, "{id}: the run ends at {end_s} s");
        if observer_claim {
            let (v_o, d) = (s.columns("v_o_rad_per_s2"), s.columns("d_rad_per_s2"));
            let t_o = s
                .rows
                .iter()
                .rposition(|r| v_o.iter().zip(&d).any(|(&a, &b)| (r[a] - r[b]).abs() > 0.1))
                .map_or(0.0, |k| s.rows[k + 1][0]);
            assert!(
                t_o < t_observer_s,
                "{id} {plant}: observer settles at {t_o} s, T_o = {t_observer_s} s"
            );
        }
        settled[usize::from(plant == "rapier")] = t_s;
    }
    let q = series[0].columns("q_rad");
    assert_eq!(series[0].rows.len(), series[1].rows.len());
    let worst = series[0]
        .rows
        .iter()
        .zip(&series[1].rows)
        .flat_map(|(a, b)| q.iter().map(move |&c| (a[c] - b[c]).abs()))
        .fold(0.0, f64::max);
    eprintln!("{id}: worst |q_rigid − q_rapier| = {worst:e} rad");
    assert!(
        worst <= PLANT_AGREEMENT_RAD,
        "{id}: the plants differ by {worst} rad"
    );
    settled
}

#[test]
fn the_planar_2link_settles_before_t_on_both_plants() {
    let [rigid, rapier] = check_arm::<2>(
        "models/scenarios/own-arm-planar-2link.toml",
        "own-arm-planar-2link",
        true,
    );
    assert!((rigid - rapier).abs() <= 1e-3, "{rigid} s vs {rapier} s");
}

#[test]
fn the_panda_settles_before_t_on_both_plants() {
    let [rigid, rapier] = check_arm::<7>(
        "models/scenarios/own-arm-panda.toml",
        "own-arm-panda",
        false,
    );
    assert!((rigid - rapier).abs() <= 1e-3, "{rigid} s vs {rapier} s");
}

/// `base` = the arm's scenario, with `overlay` on top; returns exofmu's stderr (it must fail with
/// exit status 2, bad input).
fn refused(base: &str, overlay: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("refused.toml");
    let base = repo().join(base);
    std::fs::write(
        &file,
        format!("base = {:?}\n{overlay}", base.display().to_string()),
    )
    .unwrap();
    let o = exofmu(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    stderr(&o)
}

#[test]
fn gains_the_papers_conditions_refuse_are_refused_with_the_rule_named() {
    const G_RULE: &str =
        "invalid gain `observer.fixed_time.g`: need g > 4 L (L = observer.disturbance_rate_bound)";
    // The paper's observer gains g = 20, λ1 = 20 (λ1 > √40 holds) with each arm's own L.
    let paper_gains = "[observer.fixed_time]\ng = 20.0\nlambda1 = 20.0\n";
    let cases = [
        ("own-arm-panda", paper_gains, format!("{G_RULE} (got g = 20, 4 L = 1160)")),
        ("own-arm-planar-2link", paper_gains, format!("{G_RULE} (got g = 20, 4 L = 32.8)")),
        (
            "own-arm-planar-2link",
            "[observer.fixed_time]\nlambda1 = 5.0\n",
            "invalid gain `observer.fixed_time.lambda1`: need lambda1 > sqrt(2 g) (got lambda1 = 5, sqrt(2 g) = 9.0554)".to_owned(),
        ),
    ];
    for (scenario, overlay, expected) in cases {
        let err = refused(&format!("models/scenarios/{scenario}.toml"), overlay);
        assert!(err.contains(&expected), "{scenario} + {overlay:?}: {err}");
    }
}
