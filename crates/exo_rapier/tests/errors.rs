//! Bad input is an error that names the field or joint, never a panic; a rejected step moves
//! nothing.

#![allow(clippy::unwrap_used)]

mod common;

use common::{arm, load, ARM_FILES};
use exo_model::{ArmState, JointVector};
use exo_rapier::{Actuator, RapierArm, RapierError, RapierSettings, ServoSetpoint, ServoSettings};
use exo_sim::{Plant, PlantLoad, SimError};

fn settings(num_solver_iterations: usize) -> RapierSettings {
    RapierSettings {
        num_solver_iterations,
    }
}

#[test]
fn zero_iterations_is_rejected_naming_the_field() {
    let desc = load(ARM_FILES[0]);
    let e = RapierArm::<5>::new(&desc, settings(0), PlantLoad::none(), ArmState::default())
        .unwrap_err();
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
    load.disturbance.angular_frequency_rad_per_s = exo_model::per_joint::PerJoint::All(1.0);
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
    let e = RapierArm::<5>::new(&desc, settings(1), PlantLoad::none(), ArmState::default())
        .unwrap_err();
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

/// Scenario 4.1 with `extra` appended (a `[rapier]` table), parsed and validated.
fn scenario_with(extra: &str) -> Result<exo_sim::Scenario, SimError> {
    let text = std::fs::read_to_string(common::repo(
        "models/scenarios/4.1-fixed-time-tracking.toml",
    ))
    .unwrap();
    exo_sim::Scenario::from_toml_str(&format!("{text}\n{extra}"))
}

const SERVO: &str = "[rapier.servo]\nstiffness_nm_per_rad = [400.0, 400.0, 400.0, 40.0, 40.0]\n\
                     damping_nm_s_per_rad = [40.0, 40.0, 40.0, 4.0, 4.0]\nsetpoint = \"reference\"\n";

#[test]
fn bad_rapier_tables_are_rejected_naming_the_key() {
    let cases = [
        (
            "[rapier]\njoint_limits_rad = [[-1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], \
             [-1.0, 1.0]]\n"
                .to_owned(),
            "rapier.joint_limits_rad[2]",
        ),
        (
            "[rapier]\nsolver_iterations = 0\n".to_owned(),
            "rapier.solver_iterations",
        ),
        (
            "[rapier]\nactuator = \"servo\"\n".to_owned(),
            "rapier.servo",
        ),
        (
            format!(
                "[rapier]\nactuator = \"servo\"\n{}",
                SERVO.replace("400.0, 400.0, 400.0, 40.0", "400.0, -1.0, 400.0, 40.0")
            ),
            "rapier.servo.stiffness_nm_per_rad[1]",
        ),
        (
            format!(
                "[rapier]\n{}",
                SERVO.replace(
                    "[40.0, 40.0, 40.0, 4.0, 4.0]",
                    "[40.0, 40.0, 40.0, 4.0, nan]"
                )
            ),
            "rapier.servo.damping_nm_s_per_rad[4]",
        ),
        (
            format!(
                "[rapier]\n{}",
                SERVO
                    .replace(
                        "400.0, 400.0, 400.0, 40.0, 40.0",
                        "400.0, 400.0, 0.0, 40.0, 40.0"
                    )
                    .replace("40.0, 40.0, 40.0, 4.0, 4.0", "40.0, 40.0, 0.0, 4.0, 4.0")
            ),
            "rapier.servo[2]",
        ),
    ];
    for (extra, key) in cases {
        let e = scenario_with(&extra).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidScenario { key: k, .. } if k == key),
            "{extra}: {e:?}"
        );
        println!("{e}");
    }
    for (extra, word) in [
        ("[rapier]\nactuator = \"hydraulic\"\n", "hydraulic"),
        ("[rapier]\nsubsteps = 4\n", "substeps"),
        (
            "[rapier]\nactuator = \"servo\"\n[rapier.servo]\nsetpoint = \"reference\"\n",
            "stiffness_nm_per_rad",
        ),
    ] {
        let e = scenario_with(extra).unwrap_err();
        assert!(
            matches!(&e, SimError::Parse { message } if message.contains(word)),
            "{extra}: {e:?}"
        );
    }
    // The defaults: the torque path, 4 substeps.
    let sc = scenario_with("[rapier]\n").unwrap();
    assert_eq!(
        exo_rapier::scenario_actuator(&sc).unwrap(),
        (settings(4), exo_rapier::Actuator::Torque)
    );
    let sc = scenario_with(&format!(
        "[rapier]\nactuator = \"servo\"\nsolver_iterations = 2\n{SERVO}"
    ))
    .unwrap();
    let (s, a) = exo_rapier::scenario_actuator(&sc).unwrap();
    assert_eq!((s, a.name()), (settings(2), "servo"));
}

#[test]
fn bad_joint_limits_are_rejected_naming_the_joint() {
    let desc = load(ARM_FILES[0]);
    let mut limits = [[-1.0, 1.0]; 5];
    limits[1] = [0.5, f64::NAN];
    let e = arm(&desc, 1, ArmState::default())
        .with_joint_limits(limits)
        .unwrap_err();
    assert!(e.to_string().contains("joint 2 (`joint2`)"), "{e}");
    limits[1] = [0.5, 1.0]; // q = 0 is outside
    let e = arm(&desc, 1, ArmState::default())
        .with_joint_limits(limits)
        .unwrap_err();
    assert!(
        matches!(&e, RapierError::InvalidSetting { field: "joint_limits_rad", rule } if rule.contains("joint 2") && rule.contains("outside")),
        "{e:?}"
    );
    println!("{e}");
}

#[test]
fn bad_actuators_are_rejected_naming_the_field_and_joint() {
    let desc = load(ARM_FILES[0]);
    let mut limits = JointVector::repeat(10.0);
    limits[3] = 0.0;
    let servo = |k: f64, c: f64| {
        Actuator::Servo(ServoSettings {
            stiffness_nm_per_rad: JointVector::repeat(k),
            damping_nm_s_per_rad: JointVector::repeat(c),
            torque_limits_nm: None,
            setpoint: ServoSetpoint::Controller,
        })
    };
    for (actuator, field, joint) in [
        (
            Actuator::Motor {
                torque_limits_nm: Some(limits),
            },
            "motor.torque_limits_nm",
            "joint 4",
        ),
        (
            servo(f64::INFINITY, 1.0),
            "servo.stiffness_nm_per_rad",
            "joint 1",
        ),
        (servo(1.0, -1.0), "servo.damping_nm_s_per_rad", "joint 1"),
        (servo(0.0, 0.0), "servo", "joint 1"),
    ] {
        let e = arm(&desc, 1, ArmState::default())
            .with_actuator(actuator)
            .unwrap_err();
        assert!(
            matches!(&e, RapierError::InvalidSetting { field: f, rule } if *f == field && rule.contains(joint)),
            "{e:?}"
        );
        println!("{e}");
    }
}
