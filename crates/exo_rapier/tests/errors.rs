//! Bad input is an error that names the field or joint, never a panic; a rejected step moves
//! nothing.

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, load, ARM_FILES};
use exo_model::{ArmState, JointVector};
use exo_rapier::{RapierArm, RapierError, RapierSettings};
use exo_sim::{Plant, PlantLoad, SimError};

fn settings(num_solver_iterations: usize) -> RapierSettings {
    RapierSettings {
        num_solver_iterations,
    }
}

#[test]
fn zero_iterations_is_rejected_naming_the_field() {
    let desc = load(ARM_FILES[0]);
    let e = RapierArm::new(&desc, settings(0), PlantLoad::none(), ArmState::default()).unwrap_err();
    assert!(
        matches!(
            e,
            RapierError::InvalidSetting {
                field: "num_solver_iterations",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("num_solver_iterations"), "{e}");
    println!("{e}");
}

#[test]
fn settings_parse_from_toml_and_reject_unknown_keys() {
    let s: RapierSettings = toml::from_str("num_solver_iterations = 2").unwrap();
    assert_eq!(s, settings(2));
    let e = toml::from_str::<RapierSettings>("num_solver_iterations = 2\ndt = 1e-3").unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
}

#[test]
fn nan_torque_is_rejected_naming_the_joint_and_moves_nothing() {
    let desc = load(ARM_FILES[0]);
    let initial = ArmState {
        q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
        qd: JointVector::new(0.5, -0.4, 0.3, -0.2, 0.1),
    };
    let mut plant = arm(&desc, 1, initial);
    let mut tau = JointVector::zeros();
    tau[2] = f64::NAN;

    let e = plant.try_step(&tau, 1e-3).unwrap_err();
    match &e {
        RapierError::NonFiniteTorque {
            joint,
            name,
            source_name,
            ..
        } => {
            assert_eq!(
                (*joint, name.as_str(), *source_name),
                (3, "joint3", "commanded torque")
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("joint 3 (`joint3`)"), "{e}");
    println!("{e}");

    // Through the Plant trait: the plant's own message, same joint.
    let e = plant.step(&tau, 1e-3).unwrap_err();
    assert!(
        matches!(&e, SimError::PlantEngine { message, .. } if message.contains("joint 3 (`joint3`)")),
        "{e:?}"
    );
    assert_eq!((plant.state(), plant.time_s()), (initial, 0.0));

    // The arm is still usable.
    plant.step(&JointVector::zeros(), 1e-3).unwrap();
    assert!(plant.time_s() > 0.0 && plant.state() != initial);
}

#[test]
fn non_finite_load_is_rejected_naming_the_load() {
    let desc = load(ARM_FILES[0]);
    let mut load = PlantLoad::none();
    load.disturbance.amplitude_nm[4] = f64::INFINITY;
    load.disturbance.angular_frequency_rad_per_s = 1.0;
    let mut plant = RapierArm::new(&desc, settings(1), load, ArmState::default()).unwrap();
    // τ_d = ∞·sin(ω t) is already NaN at t = 0 (0·∞).
    let e = plant.try_step(&JointVector::zeros(), 1e-3);
    assert!(
        matches!(
            &e,
            Err(RapierError::NonFiniteTorque {
                joint: 5,
                source_name: "plant load",
                ..
            })
        ),
        "{e:?}"
    );
}

#[test]
fn bad_step_size_and_state_are_rejected() {
    let desc = load(ARM_FILES[0]);
    let mut plant = arm(&desc, 1, ArmState::default());
    for dt_s in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = plant.try_step(&JointVector::zeros(), dt_s).unwrap_err();
        assert!(matches!(e, RapierError::InvalidStep { .. }), "{e:?}");
    }
    let mut bad = ArmState::default();
    bad.qd[1] = f64::NAN;
    let e = RapierArm::new(&desc, settings(1), PlantLoad::none(), bad).unwrap_err();
    assert!(
        matches!(&e, RapierError::InvalidState { quantity: "qd", joint: 2, name, .. } if name == "joint2"),
        "{e:?}"
    );
    assert!(matches!(
        plant.set_state(&bad),
        Err(RapierError::InvalidState { .. })
    ));
}

#[test]
fn wrong_joint_count_is_rejected() {
    let mut desc = load(ARM_FILES[0]);
    desc.bodies.pop();
    let e = RapierArm::new(&desc, settings(1), PlantLoad::none(), ArmState::default()).unwrap_err();
    assert!(matches!(e, RapierError::Description(_)), "{e:?}");
    println!("{e}");
}

#[test]
fn overflowing_state_is_an_error_not_a_panic() {
    let desc = load(ARM_FILES[0]);
    let mut plant = arm(&desc, 1, ArmState::default());
    // Finite, but M⁻¹τ overflows: Rapier's state becomes NaN within the step.
    let e = plant
        .try_step(&JointVector::repeat(f64::MAX), 1e-3)
        .unwrap_err();
    assert!(
        matches!(&e, RapierError::NonFiniteState { time_s, joint: 1, name, .. } if *time_s == 1e-3 && name == "joint1"),
        "{e:?}"
    );
    println!("{e}");
    // The plant keeps reporting the last finite state and time.
    assert_eq!((plant.state(), plant.time_s()), (ArmState::default(), 0.0));
}
