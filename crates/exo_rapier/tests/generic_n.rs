//! `RigidBodyModel<N>: ArmDynamics<N>` for joint counts other than the paper's 5: a pendulum
//! (N = 1) against its closed form, and the paper's controller on serial chains of 2 and 7 joints
//! (nominal model = plant) that tracks and allocates nothing in its loop.

#![allow(clippy::unwrap_used)]

use exo_control::{
    ControllerConfig, ControllerData, JointController, LawConfig, SinusoidReference,
};
use exo_model::{forward_dynamics, ArmDynamics, ArmStateN, JointVectorN};
use exo_rigid::{ArmDescription, ArmFile, RigidBodyModel};
#[path = "common/chain.rs"]
mod chain_urdf;
use chain_urdf::chain_urdf;
use exo_sim::{
    run_closed_loop_with, AnalyticPlant, LoopSettings, Plant, PlantLoad, Scenario, SensorConfig,
};

fn options() -> ArmFile {
    ArmFile::from_toml_str(
        "urdf = \"chain.urdf\"\ngravity_m_s2 = [0.0, 0.0, -9.81]\n",
        "test",
    )
    .unwrap()
}

fn chain<const N: usize>() -> RigidBodyModel<N> {
    let desc = ArmDescription::from_urdf_str(&chain_urdf(N), "chain.urdf", &options()).unwrap();
    RigidBodyModel::new(&desc).unwrap()
}

/// One link about y: M = I_yy + m c², G = −m g c sin q (q = 0 stands the COM straight up along
/// z), C = 0.
#[test]
fn a_pendulum_is_its_closed_form() {
    let model = chain::<1>();
    let (m, c, iyy) = (2.0, 0.15, 2.0 * 0.09 / 12.0);
    for q in [-2.0, -0.3, 0.0, 0.7, 2.5] {
        let q = JointVectorN::<1>::new(q);
        let qd = JointVectorN::<1>::new(1.3);
        let terms = ArmDynamics::terms(&model, &q, &qd);
        let mass = iyy + m * c * c;
        assert!((terms.mass[(0, 0)] - mass).abs() < 1e-12 * mass);
        let gravity = -m * 9.81 * c * q[0].sin();
        assert!(
            (terms.gravity[0] - gravity).abs() < 1e-12,
            "{}",
            terms.gravity[0]
        );
        assert!(terms.velocity_torque[0].abs() < 1e-12);
        let qdd = forward_dynamics(&model, &q, &qd, &JointVectorN::<1>::new(0.0)).unwrap();
        assert!((qdd[0] + gravity / mass).abs() < 1e-12);
    }
}

/// The paper's law (4.1's gains and observer) on an `N`-joint chain that is its own nominal
/// model, from 0.1 rad off the reference: the loop allocates nothing and e1 ends below 1e-3 rad.
fn tracks_without_allocating<const N: usize>() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/scenarios/4.1-fixed-time-tracking.toml"
    ))
    .unwrap();
    let paper = Scenario::from_toml_str(&text).unwrap();
    let config = ControllerConfig::<N> {
        law: LawConfig::default(),
        gains: paper.control.gains,
        variant: paper.control.variant,
        observer: paper.control.observer.clone(),
        actuator: None,
    };
    let model = chain::<N>();
    let controller = config.build(model).unwrap();
    // The paper's reference formula, on N joints.
    let reference = SinusoidReference::<N>::new(*paper.reference.parameters().unwrap());
    let start = reference.sample(0.0);
    let initial = ArmStateN {
        q: start.q.add_scalar(0.1),
        qd: JointVectorN::zeros(),
    };
    // The observer starts on its surface, s_o(0) = 0, as in 4.1.
    let mut data = ControllerData::<N>::default();
    data.observer.w = initial.qd - start.qd;
    let mut plant = AnalyticPlant::new(model, PlantLoad::none(), 1, initial);
    let settings = LoopSettings {
        duration_s: 2.0,
        control_period_s: paper.simulation.control_period_s,
        max_abs_q_rad: paper.simulation.max_abs_q_rad,
        max_abs_qd_rad_per_s: paper.simulation.max_abs_qd_rad_per_s,
        sensor: SensorConfig::default(),
        record_disturbance: true,
    };
    let mut last_e1 = f64::NAN;
    let mut first_e1 = f64::NAN;
    let counted = allocation_counter::measure(|| {
        run_closed_loop_with(
            &controller,
            &mut data,
            &mut plant,
            &reference,
            &mut [],
            &settings,
            |s, _| {
                if first_e1.is_nan() {
                    first_e1 = s.e1.amax();
                }
                last_e1 = s.e1.amax();
            },
        )
        .unwrap();
    });
    assert_eq!(counted.count_total, 0, "the {N}-joint loop allocated");
    assert!((first_e1 - 0.1).abs() < 1e-12, "{first_e1}");
    assert!(
        last_e1 < 1e-3,
        "{N} joints: max |e1| = {last_e1} at the end"
    );
    // The controller is the generic JointController<N>.
    let measured = plant.state();
    let tau = controller
        .evaluate(&mut data, &measured, &reference.sample(2.0))
        .unwrap();
    assert!(tau.iter().all(|t| t.is_finite()));
}

#[test]
fn the_law_tracks_on_2_and_7_joints_without_allocating() {
    tracks_without_allocating::<2>();
    tracks_without_allocating::<7>();
}
