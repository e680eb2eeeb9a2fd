//! Plant in the loop: PD + gravity compensation tracking a 0.5 rad sine, sampled and held at
//! dt = 1 ms for 5 s, on Rapier and on the RK4 analytic plant (the truth). Rapier's error must stay
//! within 3·h rad (h = dt / iterations, in s) and be first order: halving h halves it.
//!
//! Two starts per arm: on the reference (pure tracking) and at rest at q = 0 (0.29–0.48 rad off the
//! reference, so a start transient with large accelerations).

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, bare, load, max_diff, run_pd, Pd, ARM_FILES, PD_DT_S as DT_S};
use exo_model::ArmState;
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, PlantLoad};

/// RK4 substeps of the truth (h = 0.2 ms); checked against twice as many.
const TRUTH_SUBSTEPS: u32 = 5;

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
            let truth = run_pd(&mut analytic(TRUTH_SUBSTEPS), &pd);
            let truth_error = max_diff(&truth, &run_pd(&mut analytic(2 * TRUTH_SUBSTEPS), &pd));

            let errors: Vec<f64> = [1, 2, 4]
                .iter()
                .map(|&iterations| {
                    max_diff(&run_pd(&mut arm(desc, iterations, initial), &pd), &truth)
                })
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
