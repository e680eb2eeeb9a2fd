//! Steps the Rapier plant as the criterion bench does, for profiling (`bench/rapier_profile.sh`).
//!
//! ```text
//! cargo run --release -p exo_rapier --example step_rapier -- [--iterations N] [--steps S]
//! ```
//!
//! The paper arm (`models/arms/puma560-5dof-paper.toml`) from q = (0.1, 0.2, 0.3, 0.4, 0.5) rad,
//! q̇ = (0.3, −0.2, 0.1, 0.05, 0.4) rad/s under the gravity-holding torque G(q₀), 1 ms steps with
//! `N` Rapier solver iterations (substeps, default 4), reset to the start state every 1000 steps
//! (`benches/rapier.rs`), `S` steps in all (default 2000). It prints one JSON line with the final
//! state and the wall time per step (noisy; callgrind's instruction counts are what to compare).
//!
//! Each step goes through [`step`], which is never inlined, so that callgrind can collect it alone
//! (`--toggle-collect=step_rapier::step`) and leave out the set-up and the resets.

#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Instant;

use exo_model::{ArmState, JointVector};
use exo_rapier::{RapierArm, RapierSettings};
use exo_sim::{Plant, PlantLoad};

#[path = "../benches/common/mod.rs"]
mod common;

#[path = "../../exo_sim/examples/common/args.rs"]
mod args;
use args::option;

/// One 1 ms plant step: the unit callgrind collects.
#[inline(never)]
fn step(plant: &mut RapierArm, tau: &JointVector) {
    plant.step(black_box(tau), 1e-3).unwrap();
}

/// A reset to the start state, as the bench does every 1000 steps (not collected).
#[inline(never)]
fn reset(plant: &mut RapierArm, initial: &ArmState) {
    plant.set_state(initial).unwrap();
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let iterations: usize = option(&args, "--iterations", 4);
    let steps: u64 = option(&args, "--steps", 2000);
    let (desc, initial, tau) = common::paper_arm_start();
    let settings = RapierSettings {
        num_solver_iterations: iterations,
    };
    let mut plant = RapierArm::new(&desc, settings, PlantLoad::none(), initial).unwrap();

    let start = Instant::now();
    for k in 0..steps {
        if k % 1000 == 0 {
            reset(&mut plant, &initial);
        }
        step(&mut plant, &tau);
    }
    let elapsed = start.elapsed();
    let state = plant.state();
    let list = |v: &JointVector| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:.17e}")).collect();
        format!("[{}]", items.join(", "))
    };
    println!(
        "{{\"iterations\": {iterations}, \"steps\": {steps}, \"us_per_step\": {:.3}, \
         \"q_final_rad\": {}, \"qd_final_rad_s\": {}}}",
        elapsed.as_secs_f64() * 1e6 / steps as f64,
        list(&state.q),
        list(&state.qd)
    );
}
