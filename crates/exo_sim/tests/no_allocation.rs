//! The hot paths allocate nothing: the controller step, the model evaluation, the plant step and the
//! whole closed-loop step (with a sink that keeps nothing).

#![allow(clippy::unwrap_used)]

mod common;

use common::{paper_constants, scenario_41_with};
use exo_control::JointController;
use exo_model::{forward_dynamics, ArmDynamics, ArmState, JointVector, PaperArm};
use exo_sim::{run_closed_loop_with, Plant};

#[test]
fn hot_paths_do_not_allocate() {
    let scenario = scenario_41_with("duration_s = 1.0").unwrap();
    let k = paper_constants();
    let mut setup = scenario.build(&k, &k).unwrap();
    let arm = PaperArm::new(&k);
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let qd = JointVector::new(0.3, -0.2, 0.1, 0.0, 0.4);
    let reference = setup.reference.sample(0.1);
    let measured = ArmState { q, qd };

    let model = allocation_counter::measure(|| {
        for _ in 0..100 {
            std::hint::black_box(arm.terms(&q, &qd));
            std::hint::black_box(forward_dynamics(&arm, &q, &qd, &qd).unwrap());
        }
    });
    assert_eq!(model.count_total, 0, "model evaluation allocated");

    let mut data = setup.data;
    let controller = allocation_counter::measure(|| {
        for _ in 0..100 {
            std::hint::black_box(
                setup
                    .controller
                    .step(&mut data, &measured, &reference, 1e-4)
                    .unwrap(),
            );
        }
    });
    assert_eq!(controller.count_total, 0, "controller step allocated");

    let mut plant = setup.plant.clone();
    let tau = JointVector::repeat(1.0);
    let plant_step = allocation_counter::measure(|| {
        for _ in 0..100 {
            plant.step(&tau, 1e-4).unwrap();
        }
    });
    assert_eq!(plant_step.count_total, 0, "plant step allocated");

    let mut samples = 0usize;
    let whole = allocation_counter::measure(|| {
        run_closed_loop_with(
            &setup.controller,
            &mut setup.data,
            &mut setup.plant,
            &setup.reference,
            &mut setup.passive,
            &setup.settings,
            |_, _| samples += 1,
        )
        .unwrap();
    });
    assert_eq!(samples, setup.settings.steps() + 1);
    assert_eq!(whole.count_total, 0, "closed-loop run allocated");
}

/// The counter itself sees allocations, so the test above can fail.
#[test]
fn the_counter_sees_an_allocation() {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(Vec::<f64>::with_capacity(10));
    });
    assert!(info.count_total >= 1);
}
