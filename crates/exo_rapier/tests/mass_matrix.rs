//! Rapier's own M(q) equals the closed-form CRBA of the same description: this is what says the
//! joint frames (non-zero rpy, reversed joint 1), the COM offsets, the products of inertia and the
//! armature all reached Rapier correctly.

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, prismatic_variant, random_q, relative_max, rng, variants};
use exo_model::{ArmState, JointVector};
use exo_rigid::RigidBodyModel;

#[test]
fn rapier_mass_matrix_matches_crba() {
    let mut worst = 0.0_f64;
    for (name, desc) in variants().into_iter().chain([prismatic_variant()]) {
        let model = RigidBodyModel::<5>::new(&desc).unwrap();
        let mut plant = arm(&desc, 1, ArmState::default());
        let mut rng = rng(20);
        let mut worst_here = 0.0_f64;
        for _ in 0..25 {
            let q = random_q(&mut rng);
            plant
                .set_state(&ArmState {
                    q,
                    qd: JointVector::zeros(),
                })
                .unwrap();
            let m_rapier = plant.mass_matrix().unwrap();
            let m_crba = model.mass_matrix(&q);
            let e = relative_max(&m_rapier, &m_crba);
            assert!(
                e <= 1e-12,
                "{name}: |ΔM|/|M| = {e:e} at q = {q:?}\nRapier {m_rapier}\nCRBA {m_crba}"
            );
            worst_here = worst_here.max(e);
        }
        println!("{name}: max |ΔM| / max |M| over 25 q = {worst_here:.2e}");
        worst = worst.max(worst_here);
    }
    println!("all variants: {worst:.2e}");
}
