//! Free swing (τ = 0, gravity on) for 5 s at dt = 1 ms. Rapier's semi-implicit Euler is first-order
//! and dissipative: the energy E = KE + PE (closed-form model evaluated on Rapier's state) trends
//! down at a rate ∝ h = dt / iterations.
//!
//! Sampled E of a semi-implicit (symplectic-style) Euler step also *oscillates* by O(h) about its
//! trend: q and q̇ are staggered by half a step, so E(q_k, q̇_k) is off by ~h·(power flow). With
//! the armature this oscillation is larger than the dissipation, so E does rise above E₀, by up
//! to 4e-4·KE_max at h = 1 ms (halving with h). The bound asserted is therefore
//! E − E₀ ≤ (h / 1 s)·KE_max; a 1e-6·KE_max bound would fail at any h ≥ 1e-6 s. The decay is the
//! mean of E₀ − E over the last second, which averages the oscillation out.
//!
//! The Armstrong arm file differs from the paper one only by the sign of joint 1, which gravity
//! does not see: its energy figures are the same, so only the paper file runs here.

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, bare, load, ARM_FILES};
use exo_model::{ArmState, JointVector};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::Plant;

const DT_S: f64 = 1e-3;
const STEPS: usize = 5000;
const STEPS_PER_S: usize = 1000;

struct Swing {
    /// max over samples of E − E₀ (J).
    max_rise_j: f64,
    /// E₀ − mean E over the first second (J).
    early_decay_j: f64,
    /// E₀ − mean E over the last second (J).
    decay_j: f64,
    /// max KE over the run (J).
    ke_max_j: f64,
}

fn swing(desc: &ArmDescription, iterations: usize, initial: ArmState) -> Swing {
    let model = RigidBodyModel::<5>::new(desc).unwrap();
    let energy = |s: &ArmState| model.kinetic_energy(&s.q, &s.qd) + model.potential_energy(&s.q);
    let mut plant = arm(desc, iterations, initial);
    let e0 = energy(&initial);
    let mut out = Swing {
        max_rise_j: f64::NEG_INFINITY,
        early_decay_j: 0.0,
        decay_j: 0.0,
        ke_max_j: 0.0,
    };
    for k in 0..STEPS {
        plant.step(&JointVector::zeros(), DT_S).unwrap();
        let s = plant.state();
        let de = energy(&s) - e0;
        out.max_rise_j = out.max_rise_j.max(de);
        out.ke_max_j = out.ke_max_j.max(model.kinetic_energy(&s.q, &s.qd));
        if k < STEPS_PER_S {
            out.early_decay_j -= de / STEPS_PER_S as f64;
        }
        if k >= STEPS - STEPS_PER_S {
            out.decay_j -= de / STEPS_PER_S as f64;
        }
    }
    out
}

#[test]
fn free_swing_energy_decays_at_first_order() {
    let initial = ArmState {
        q: JointVector::new(0.5, 0.8, -0.6, 0.7, 1.0),
        qd: JointVector::zeros(),
    };
    let desc = load(ARM_FILES[0]);
    for (name, desc, check_ratio) in [
        ("paper+arm", desc.clone(), true),
        ("paper bare", bare(&desc), false),
    ] {
        let runs: Vec<Swing> = [1, 2, 4]
            .iter()
            .map(|&n| swing(&desc, n, initial))
            .collect();
        for (s, n) in runs.iter().zip([1.0, 2.0, 4.0]) {
            let h_s = DT_S / n;
            println!(
                "{name}, iters {n}: KE_max {:.2} J; max(E − E0) {:+.2e} J ({:+.1e}·KE_max); \
                 E0 − mean E: first s {:.2e} J, last s {:.2e} J ({:.2} % of KE_max)",
                s.ke_max_j,
                s.max_rise_j,
                s.max_rise_j / s.ke_max_j,
                s.early_decay_j,
                s.decay_j,
                100.0 * s.decay_j / s.ke_max_j
            );
            let rise_tolerance_j = h_s * s.ke_max_j; // (h / 1 s)·KE_max
            assert!(
                s.max_rise_j <= rise_tolerance_j,
                "{name}, iters {n}: E rose by {:e} J",
                s.max_rise_j
            );
            assert!(
                s.decay_j > 0.0 && s.decay_j > s.early_decay_j,
                "{name}, iters {n}: E does not decay"
            );
        }
        let ratios = [
            runs[0].decay_j / runs[1].decay_j,
            runs[1].decay_j / runs[2].decay_j,
        ];
        println!(
            "{name}: decay ratios 1→2 {:.3}, 2→4 {:.3}",
            ratios[0], ratios[1]
        );
        if check_ratio {
            assert!(
                (1.6..=2.4).contains(&ratios[0]),
                "{name}: decay ratio 1→2 {} is not ≈ 2",
                ratios[0]
            );
        }
    }
}
