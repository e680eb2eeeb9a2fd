//! Plant in the loop: PD + gravity compensation tracking a 0.5 rad sine, sampled and held at
//! dt = 1 ms for 5 s, on Rapier and on the RK4 analytic plant (the truth). Rapier's error must stay
//! within 3·h rad (h = dt / iterations, in s) and be first order: halving h halves it.
//!
//! Two starts per arm: on the reference (pure tracking) and at rest at q = 0 (0.29–0.48 rad off the
//! reference, so a start transient with large accelerations).

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, bare, load, ARM_FILES};
use exo_control::SinusoidReference;
use exo_model::{ArmState, JointVector};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Plant, PlantLoad};

const DT_S: f64 = 1e-3;
const STEPS: usize = 5000;
/// RK4 substeps of the truth (h = 0.2 ms); checked against twice as many.
const TRUTH_SUBSTEPS: u32 = 5;

struct Pd {
    model: RigidBodyModel<5>,
    kp: JointVector,
    kd: JointVector,
    reference: SinusoidReference,
}

impl Pd {
    /// Kp = 100·M_ii, Kd = 20·M_ii with M = M(0): ω_n ≈ 10 rad/s and ζ ≈ 1 on every joint, so the
    /// low-inertia wrist is as well damped as the shoulder (and stable at 1 kHz).
    fn new(desc: &ArmDescription) -> Self {
        let model = RigidBodyModel::<5>::new(desc).unwrap();
        let m = model.mass_matrix(&JointVector::zeros());
        Self {
            model,
            kp: JointVector::from_fn(|i, _| 100.0 * m[(i, i)]),
            kd: JointVector::from_fn(|i, _| 20.0 * m[(i, i)]),
            // q_ref,i = 0.5 sin(t + iπ/5): the paper's reference at half its amplitude.
            reference: SinusoidReference {
                amplitude_rad: 0.5,
                ..SinusoidReference::paper()
            },
        }
    }

    /// τ = G(q) + Kp (q_ref − q) + Kd (q̇_ref − q̇).
    fn torque(&self, t_s: f64, s: &ArmState) -> JointVector {
        let r = self.reference.sample(t_s);
        self.model.gravity(&s.q)
            + self.kp.component_mul(&(r.q - s.q))
            + self.kd.component_mul(&(r.qd - s.qd))
    }
}

/// q at every sample t_k = k·dt, k = 0..=STEPS.
fn run(plant: &mut impl Plant, pd: &Pd) -> Vec<JointVector> {
    let mut out = Vec::with_capacity(STEPS + 1);
    out.push(plant.state().q);
    for _ in 0..STEPS {
        let tau = pd.torque(plant.time_s(), &plant.state());
        plant.step(&tau, DT_S).unwrap();
        out.push(plant.state().q);
    }
    out
}

fn max_diff(a: &[JointVector], b: &[JointVector]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max)
}

#[test]
fn closed_loop_error_is_first_order_in_substep() {
    let mut variants: Vec<(String, ArmDescription)> = Vec::new();
    for file in ARM_FILES {
        let desc = load(file);
        let name = file.rsplit('/').next().unwrap().trim_end_matches(".toml");
        variants.push((format!("{name}+arm"), desc.clone()));
        variants.push((name.to_owned(), bare(&desc)));
    }
    println!("max |Δq| over 5 s (rad), dt = 1 ms; columns iters 1 / 2 / 4; ratios 1→2, 2→4");
    for (name, desc) in &variants {
        let pd = Pd::new(desc);
        let model = RigidBodyModel::<5>::new(desc).unwrap();
        let r0 = pd.reference.sample(0.0);
        for (start, initial) in [
            ("on reference", ArmState { q: r0.q, qd: r0.qd }),
            ("from rest", ArmState::default()),
        ] {
            let analytic =
                |substeps| AnalyticPlant::new(model, PlantLoad::none(), substeps, initial);
            let truth = run(&mut analytic(TRUTH_SUBSTEPS), &pd);
            let truth_error = max_diff(&truth, &run(&mut analytic(2 * TRUTH_SUBSTEPS), &pd));

            let errors: Vec<f64> = [1, 2, 4]
                .iter()
                .map(|&iterations| max_diff(&run(&mut arm(desc, iterations, initial), &pd), &truth))
                .collect();
            let ratios = [errors[0] / errors[1], errors[1] / errors[2]];
            println!(
                "{name:>28}, {start:>12}: {:.3e} / {:.3e} / {:.3e}  (= {:.2}·h)  ratios {:.3}, {:.3}  truth ±{truth_error:.0e}",
                errors[0], errors[1], errors[2], errors[0] / DT_S, ratios[0], ratios[1]
            );
            assert!(
                truth_error < 1e-6 * errors[2],
                "{name}, {start}: the RK4 truth is not converged"
            );
            for (e, iterations) in errors.iter().zip([1.0, 2.0, 4.0]) {
                let h_s = DT_S / iterations;
                assert!(
                    *e <= 3.0 * h_s,
                    "{name}, {start}, iters {iterations}: max |Δq| = {e:e} > 3·h"
                );
            }
            for r in ratios {
                assert!(
                    (1.6..=2.4).contains(&r),
                    "{name}, {start}: error ratio {r} is not ≈ 2"
                );
            }
        }
    }
}
