//! What a step allocates. This crate's own code on the step path (load, checks, body torques,
//! reading the state) allocates nothing itself, but Rapier does: `PhysicsWorld::step` builds LU
//! factorisations and solver buffers (and energy-guard copies), and every mutable access to a body
//! (here, setting the link torques) records it in Rapier's modified-bodies list, which the step
//! takes, so the list regrows each step (2 allocations for 5 bodies). So the count is not zero; it
//! must stay bounded per substep and be freed within the step (nothing grows), and
//! `acceleration` / `state` must not allocate at all.
//!
//! Measured: 5 + 4·iterations allocations per step (9 / 13 / 21; 800 / 1360 / 2480 B) while
//! Rapier's energy guard is off (h·max|q̇| < 1e-3), 18 (iters 1) / 31 (iters 2) when it is on; the
//! same counts with the joint motors (`motor`, `servo`) as with body torques.

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, load, ARM_FILES};
use exo_model::{ArmState, JointVector};
use exo_rapier::{Actuator, ServoSetpoint, ServoSettings};
use exo_sim::Plant;

#[test]
fn allocations_per_step_are_bounded_and_freed() {
    let desc = load(ARM_FILES[0]);
    let tau = JointVector::new(1.0, -30.0, -3.0, 0.1, 0.2);
    let q = JointVector::new(0.1, 0.8, -0.3, 0.4, 0.5);
    // Slow: h·max|q̇| < 1e-3, Rapier's energy guard is off. Fast: at 3 rad/s and h = 1 ms it is on.
    for (speed, qd_max) in [("slow", 0.5), ("fast", 3.0)] {
        let initial = ArmState {
            q,
            qd: JointVector::new(1.0, -0.8, 0.6, -0.4, 0.2) * qd_max,
        };
        let servo = Actuator::Servo(ServoSettings {
            stiffness_nm_per_rad: JointVector::repeat(100.0),
            damping_nm_s_per_rad: JointVector::repeat(10.0),
            torque_limits_nm: Some(JointVector::repeat(50.0)),
            setpoint: ServoSetpoint::Controller,
        });
        let motor = Actuator::Motor {
            torque_limits_nm: Some(JointVector::repeat(20.0)),
        };
        for (iterations, actuator) in [1, 2, 4]
            .into_iter()
            .flat_map(|i| [(i, Actuator::Torque), (i, motor), (i, servo)])
        {
            let name = actuator.name();
            let mut plant = arm(&desc, iterations, initial)
                .with_actuator(actuator)
                .unwrap();
            for _ in 0..10 {
                plant.step(&tau, 1e-3).unwrap(); // warm up Rapier's workspaces
            }
            let per_step: Vec<_> = (0..50)
                .map(|_| allocation_counter::measure(|| plant.step(&tau, 1e-3).unwrap()))
                .collect();
            let first = per_step[0];
            println!(
                "{speed}, {name}, iters {iterations}: {} allocations, {} bytes per step (max held {})",
                first.count_total, first.bytes_total, first.count_max
            );
            for info in &per_step {
                // Bounded per substep, and everything allocated is freed within the step.
                assert!(
                    info.count_total <= 10 + 15 * iterations as u64 && info.count_current == 0,
                    "{speed}, {name}, iters {iterations}: {info:?}"
                );
            }
            let queries = allocation_counter::measure(|| {
                std::hint::black_box(plant.acceleration(&tau).unwrap());
                std::hint::black_box(plant.state());
                std::hint::black_box(plant.applied_torque_estimate_nm());
            });
            assert_eq!(
                queries.count_total, 0,
                "acceleration/state/applied torque allocated"
            );
        }
    }
}
