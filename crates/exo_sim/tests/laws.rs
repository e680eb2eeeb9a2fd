//! The baseline laws and the sensor model in the closed loop, against closed-form behaviour.

#![allow(clippy::unwrap_used)]

mod common;

use common::{paper_constants, scenario_41_with};
use exo_model::ArmDynamics;

/// No load on the plant: no disturbance torque and no human interaction.
const UNLOADED: &str = "
    [disturbance]
    amplitude_nm = [0.0, 0.0, 0.0, 0.0, 0.0]
    [interaction]
    stiffness_nm_per_rad = 0.0
    damping_nm_s_per_rad = 0.0
";

/// Computed torque on an exact model without load makes each joint error a critically damped
/// second-order system: with Kp = ω², Kd = 2ω, e(t) = (e0 + (ė0 + ω e0) t) e^(−ωt).
#[test]
fn computed_torque_on_the_exact_model_follows_the_closed_form_error_dynamics() {
    let omega = 8.0;
    let scenario = scenario_41_with(&format!(
        r#"
        duration_s = 1.0
        [law]
        kind = "computed_torque"
        kp = [{k}, {k}, {k}, {k}, {k}]
        kd = [{d}, {d}, {d}, {d}, {d}]
        {UNLOADED}
        [simulation]
        control_period_s = 1e-4
        plant_substeps = 1
        "#,
        k = omega * omega,
        d = 2.0 * omega
    ))
    .unwrap();
    let constants = paper_constants();
    let mut setup = scenario.build(&constants, &constants).unwrap();
    let rec = setup.run().unwrap();
    let first = rec.samples[0];
    let mut worst = 0.0_f64;
    for s in &rec.samples {
        for i in 0..5 {
            let (e0, ed0) = (first.e1[i], first.e2[i]);
            let exact = (e0 + (ed0 + omega * e0) * s.t_s) * (-omega * s.t_s).exp();
            worst = worst.max((s.e1[i] - exact).abs());
        }
    }
    // Zero-order hold over T = 1e-4 s delays the law by T/2: an O(ω T |e0|) error.
    let scale = first.e1.amax() + first.e2.amax() / omega;
    assert!(
        worst < 2.0 * omega * 1e-4 * scale,
        "max |e1 − closed form| = {worst:.3e} rad"
    );
    // The error did decay as the closed form says: e(1 s) is e^(−8)-small.
    assert!(rec.samples.last().unwrap().e1.amax() < 1e-2 * first.e1.amax());
}

/// PD + gravity compensation holds a constant reference with zero steady-state error when the
/// nominal gravity is exact and nothing else acts (LaSalle: the equilibrium is q = x_d).
#[test]
fn pd_gravity_regulates_a_constant_reference_to_zero_error() {
    let scenario = scenario_41_with(&format!(
        r#"
        duration_s = 6.0
        [law]
        kind = "pd_gravity"
        kp = [400.0, 400.0, 200.0, 50.0, 50.0]
        kd = [40.0, 40.0, 20.0, 5.0, 5.0]
        [reference]
        amplitude_rad = 0.0
        offset_rad = 0.3
        {UNLOADED}
        [simulation]
        control_period_s = 1e-3
        plant_substeps = 2
        "#
    ))
    .unwrap();
    let constants = paper_constants();
    let mut setup = scenario.build(&constants, &constants).unwrap();
    let rec = setup.run().unwrap();
    let last = rec.samples.last().unwrap();
    assert!(last.e1.amax() < 1e-6, "e1(6 s) = {:?}", last.e1);
    // The true disturbance is zero here (plant = nominal, no load) whatever the law.
    assert!(rec.samples.iter().all(|s| s.d.amax() < 1e-9));
}

/// A one-sample delay: at sample k the controller sees the state of sample k − 1 (at k = 0 the
/// current one) against the reference of sample k.
#[test]
fn a_delayed_sensor_shows_the_controller_the_previous_sample() {
    let base = "duration_s = 0.05\n";
    let delayed = scenario_41_with(&format!("{base}[sensor]\ndelay_samples = 1\n")).unwrap();
    let constants = paper_constants();
    let mut setup = delayed.build(&constants, &constants).unwrap();
    let ntsmc = setup.controller.as_ntsmc().unwrap().clone();
    let rec = setup.run().unwrap();
    let s0 = ntsmc.sliding_variable(&rec.samples[0].e1, &rec.samples[0].e2);
    assert_eq!(rec.samples[0].s, s0);
    for w in rec.samples.windows(2) {
        let seen = ntsmc.sliding_variable(&(w[0].q - w[1].q_ref), &(w[0].qd - w[1].qd_ref));
        assert_eq!(w[1].s, seen, "at t = {}", w[1].t_s);
        // ... and not the current one (the arm moves between samples).
        assert_ne!(w[1].s, ntsmc.sliding_variable(&w[1].e1, &w[1].e2));
    }
}

/// Noise on q̇ reaches the controller: its e2 differs from the true e2 with the configured spread.
#[test]
fn sensor_noise_has_the_configured_spread() {
    let sigma = 1e-3;
    let scenario = scenario_41_with(&format!(
        "duration_s = 0.5\n[law]\nkind = \"pd_gravity\"\nkp = [1.0, 1.0, 1.0, 1.0, 1.0]\nkd = [1.0, 1.0, 1.0, 1.0, 1.0]\n[sensor]\nnoise_qd_rad_per_s = {sigma}\nseed = 7\n"
    ))
    .unwrap();
    let constants = paper_constants();
    let mut deviations = Vec::new();
    let mut setup = scenario.build(&constants, &constants).unwrap();
    let mut data = setup.data;
    let controller = setup.controller.clone();
    let mut errs = Vec::new();
    exo_sim::run_closed_loop_with(
        &controller,
        &mut data,
        &mut setup.plant,
        &setup.reference,
        &mut [],
        &setup.settings,
        |s, _| errs.push((s.tau, s.q, s.e1, s.e2)),
    )
    .unwrap();
    let arm = *controller.nominal();
    for (tau, q, e1, e2) in errs {
        // τ = G(q) − e1 − e2_measured (Kp = Kd = 1; no noise on q, and G does not depend on q̇).
        let g = arm.terms(&q, &exo_model::JointVector::zeros()).gravity;
        let e2_measured = g - e1 - tau;
        deviations.extend((e2_measured - e2).iter().copied());
    }
    let n = deviations.len() as f64;
    let mean = deviations.iter().sum::<f64>() / n;
    let std = (deviations.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(mean.abs() < 4.0 * sigma / n.sqrt(), "mean {mean:.3e}");
    assert!(
        (std / sigma - 1.0).abs() < 0.05,
        "std {std:.4e} vs {sigma:.1e}"
    );
}

#[test]
fn bad_law_and_sensor_settings_are_errors_naming_the_key() {
    let cases = [
        (
            "[law]\nkind = \"pd_gravity\"\nkd = [1.0, 1.0, 1.0, 1.0, 1.0]\n",
            "law.kp",
        ),
        ("[law]\nkp = [1.0, 1.0, 1.0, 1.0, 1.0]\n", "law.kp"),
        ("[sensor]\nnoise_q_rad = -1.0\n", "sensor.noise_q_rad"),
        ("[sensor]\ndelay_samples = 99\n", "sensor.delay_samples"),
    ];
    let constants = paper_constants();
    for (toml, key) in cases {
        let err = scenario_41_with(toml)
            .and_then(|s| s.build(&constants, &constants).map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(err.contains(key), "{toml}: {err}");
    }
    let err = scenario_41_with(
        "[law]\nkind = \"computed_torque\"\nkp = [1.0, 1.0, 0.0, 1.0, 1.0]\nkd = [1.0, 1.0, 1.0, 1.0, 1.0]\n",
    )
    .and_then(|s| s.build(&constants, &constants).map(|_| ()))
    .unwrap_err()
    .to_string();
    assert!(err.contains("`law.kp`") && err.contains("joint 3"), "{err}");
}

/// Skipping the true disturbance (run_unrecorded) changes nothing in the trajectory: d is only
/// recorded, never fed back.
#[test]
fn an_unrecorded_run_ends_in_the_same_state_as_a_recorded_one() {
    let scenario = scenario_41_with("duration_s = 0.3\n").unwrap();
    let constants = paper_constants();
    let mut recorded = scenario.build(&constants, &constants).unwrap();
    let rec = recorded.run().unwrap();
    let mut unrecorded = scenario.build(&constants, &constants).unwrap();
    let n = unrecorded.run_unrecorded().unwrap();
    assert_eq!(n, rec.samples.len());
    use exo_sim::Plant;
    assert_eq!(unrecorded.plant.state(), recorded.plant.state());
    assert_eq!(unrecorded.data, recorded.data);
    assert!(rec
        .samples
        .iter()
        .all(|s| s.d.iter().all(|x| x.is_finite())));
}
