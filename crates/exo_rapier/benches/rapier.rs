//! µs per 1 ms plant step: the Rapier multibody at 1, 2 and 4 substeps, and the RK4 analytic plant
//! (`AnalyticPlant<RigidBodyModel<5>>`, 1 substep) for comparison. Run with
//! `cargo bench -p exo_rapier --bench rapier`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::RigidBodyModel;
use exo_sim::{AnalyticPlant, Plant, PlantLoad};

mod common;

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let (desc, initial, tau) = common::paper_arm_start();
    let model = RigidBodyModel::<5>::new(&desc).unwrap();

    let mut g = c.benchmark_group("plant_step_1ms");
    for iterations in [1, 2, 4] {
        let settings = RapierSettings {
            num_solver_iterations: iterations,
        };
        let mut plant = RapierArm::new(&desc, settings, PlantLoad::none(), initial).unwrap();
        g.bench_function(format!("rapier_iters_{iterations}"), |b| {
            b.iter_custom(|n| {
                timed_chunks(n, |k| {
                    if k == 0 {
                        plant.set_state(&initial).unwrap();
                    }
                    plant.step(black_box(&tau), 1e-3).unwrap();
                })
            })
        });
    }
    let mut plant = AnalyticPlant::new(model, PlantLoad::none(), 1, initial);
    g.bench_function("analytic_rk4_1_substep", |b| {
        b.iter_custom(|n| {
            timed_chunks(n, |k| {
                if k == 0 {
                    plant = AnalyticPlant::new(model, PlantLoad::none(), 1, initial);
                }
                plant.step(black_box(&tau), 1e-3).unwrap();
            })
        })
    });
    g.finish();
    c.final_summary();
}

/// Runs `n` steps in runs of 1 s of simulated time from the initial state (the step's index `k`
/// within its run is passed; the reset at k = 0 is timed too, and is negligible), so that the
/// free-swinging arm never wanders into a fast chaotic motion over millions of steps.
fn timed_chunks(n: u64, mut step: impl FnMut(u64)) -> Duration {
    let start = Instant::now();
    for i in 0..n {
        step(i % 1000);
    }
    start.elapsed()
}
