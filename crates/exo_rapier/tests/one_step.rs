//! One very short Rapier step reproduces the closed-form forward dynamics: with dt = 1e-7 and one
//! substep, (q̇₁ − q̇₀)/dt is Rapier's q̈ (gravity, Coriolis and the applied torques through its
//! own Jacobians), off only by the O(h) of its linearly-implicit terms (the residual scales with
//! dt: 2e-6 at 1e-6, 2e-8 at 1e-8).

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, prismatic_variant, random_q, random_vector, rng, variants};
use exo_model::{forward_dynamics, ArmState};
use exo_rigid::RigidBodyModel;
use exo_sim::Plant;

#[test]
fn one_short_step_matches_forward_dynamics() {
    let dt_s = 1e-7;
    let mut worst = 0.0_f64;
    for (name, desc) in variants().into_iter().chain([prismatic_variant()]) {
        let model = RigidBodyModel::<5>::new(&desc).unwrap();
        let mut rng = rng(21);
        let mut worst_here = 0.0_f64;
        for _ in 0..20 {
            let state = ArmState {
                q: random_q(&mut rng),
                qd: random_vector(&mut rng, 2.0),
            };
            let tau = random_vector(&mut rng, 20.0);
            let mut plant = arm(&desc, 1, state);
            plant.step(&tau, dt_s).unwrap();
            let qdd_rapier = (plant.state().qd - state.qd) / dt_s;
            let qdd = forward_dynamics(&model, &state.q, &state.qd, &tau).unwrap();
            let e = (qdd_rapier - qdd).amax() / qdd.amax();
            assert!(
                e <= 1e-5,
                "{name}: |Δq̈|/|q̈| = {e:e}\nRapier {qdd_rapier}\nforward_dynamics {qdd}"
            );
            // The acceleration query is the closed-form one by construction.
            let qdd_query = arm(&desc, 1, state).acceleration(&tau).unwrap();
            assert_eq!(qdd_query, qdd);
            worst_here = worst_here.max(e);
        }
        println!("{name}: max |Δq̈| / max |q̈| over 20 states = {worst_here:.2e}");
        worst = worst.max(worst_here);
    }
    println!("all variants: {worst:.2e}");
}
