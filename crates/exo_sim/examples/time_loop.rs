//! Wall time of the section-4.1 closed loop without recording, for `bench/run.sh`.
//!
//! ```text
//! cargo run --release -p exo_sim --example time_loop -- loop [--runs N] [--duration S]
//! cargo run --release -p exo_sim --example time_loop -- mc [--runs N] [--threads K] [--duration S]
//!     [--seed SEED] [--spread RAD]
//! ```
//!
//! `loop` runs scenario 4.1 (`models/scenarios/4.1-fixed-time-tracking.toml`, paper plant and
//! paper controller, T = 1.25e-4 s) `N` times (default 5) and prints one JSON line
//! `{"loop_s": [...], "steps": n, "duration_s": d, "q_final_rad": [...]}`: the wall time of each
//! run's loop only (the setup is built before the clock starts, nothing is recorded), the number of
//! control periods, and q at the end of the last run (17 significant digits).
//!
//! `mc` is a Monte Carlo throughput test: `N` runs (default 200) of `--duration` s (default 1) of
//! 4.1, each from the scenario's q(0) plus a uniform perturbation in ±`--spread` rad per joint
//! (default 0.05; seeded splitmix64, default seed 1), spread over `K` threads (default 2) with
//! `std::thread::scope`. It prints `{"runs": N, "threads": K, "wall_s": w, "runs_per_s": r,
//! "failed": f}`.

#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Instant;

use exo_model::{ArmState, JointVector, PaperConstants};
use exo_sim::{AnalyticPlant, Plant, Scenario};

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn scenario(duration_s: f64) -> (Scenario, PaperConstants) {
    let mut scenario = Scenario::from_toml_str(
        &std::fs::read_to_string(repo("models/scenarios/4.1-fixed-time-tracking.toml")).unwrap(),
    )
    .unwrap();
    scenario.duration_s = duration_s;
    let constants = PaperConstants::from_toml_str(
        &std::fs::read_to_string(repo("models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    (scenario, constants)
}

#[path = "common/args.rs"]
mod args;
use args::option;

fn json_list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:.17e}")).collect();
    format!("[{}]", items.join(", "))
}

fn time_loops(args: &[String]) {
    let runs: usize = option(args, "--runs", 5);
    let duration_s: f64 = option(args, "--duration", 10.0);
    let (scenario, constants) = scenario(duration_s);
    let mut times = Vec::with_capacity(runs);
    let mut q_final = JointVector::zeros();
    for _ in 0..runs {
        let mut setup = scenario.build(&constants, &constants).unwrap();
        let start = Instant::now();
        black_box(setup.run_unrecorded().unwrap());
        times.push(start.elapsed().as_secs_f64());
        q_final = setup.plant.state().q;
    }
    let steps = scenario
        .build(&constants, &constants)
        .unwrap()
        .settings
        .steps();
    println!(
        "{{\"loop_s\": {}, \"steps\": {steps}, \"duration_s\": {duration_s}, \"q_final_rad\": {}}}",
        json_list(&times),
        json_list(q_final.as_slice())
    );
}

/// splitmix64: a seeded, dependency-free stream of uniform numbers in [0, 1).
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn monte_carlo(args: &[String]) {
    let runs: usize = option(args, "--runs", 200);
    let threads: usize = option(args, "--threads", 2).max(1);
    let duration_s: f64 = option(args, "--duration", 1.0);
    let seed: u64 = option(args, "--seed", 1);
    let spread_rad: f64 = option(args, "--spread", 0.05);
    let (scenario, constants) = scenario(duration_s);
    let q0 = JointVector::from(scenario.initial_state.q_rad);
    let mut rng = SplitMix64(seed);
    // Every initial state is drawn up front, so the set of runs does not depend on the threads.
    let initial: Vec<ArmState> = (0..runs)
        .map(|_| ArmState {
            q: q0 + JointVector::from_fn(|_, _| spread_rad * (2.0 * rng.next_unit() - 1.0)),
            qd: JointVector::from(scenario.initial_state.qd_rad_per_s),
        })
        .collect();
    let chunk = runs.div_ceil(threads).max(1);
    let start = Instant::now();
    let failed: usize = std::thread::scope(|scope| {
        let handles: Vec<_> = initial
            .chunks(chunk)
            .map(|states| {
                let (scenario, constants) = (&scenario, &constants);
                scope.spawn(move || {
                    let mut failed = 0;
                    for state in states {
                        let plant = AnalyticPlant::new(
                            exo_model::ClosedFormArm::new(scenario.model.plant_variant, constants),
                            scenario.plant_load(),
                            scenario.simulation.plant_substeps,
                            *state,
                        );
                        let mut setup = scenario.build_with_plant(constants, plant).unwrap();
                        if setup.run_unrecorded().is_err() {
                            failed += 1;
                        }
                    }
                    failed
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).sum()
    });
    let wall_s = start.elapsed().as_secs_f64();
    println!(
        "{{\"runs\": {runs}, \"threads\": {threads}, \"duration_s\": {duration_s}, \
         \"wall_s\": {wall_s:.6e}, \"runs_per_s\": {:.6e}, \"failed\": {failed}}}",
        runs as f64 / wall_s
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("loop") => time_loops(&args),
        Some("mc") => monte_carlo(&args),
        _ => {
            eprintln!("usage: time_loop loop [--runs N] [--duration S] | mc [--runs N] [--threads K] [--duration S] [--seed SEED] [--spread RAD]");
            std::process::exit(2);
        }
    }
}
