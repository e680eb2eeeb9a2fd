//! The closed loop and its parts against independent truth: RK4's order, the definition of the
//! lumped disturbance (eq 3), analytic metric values, and the paper's section-4.1 behaviour.

#![allow(clippy::unwrap_used)]

mod common;

use common::{paper_constants, scenario_41_with};
use exo_control::{DisturbanceObserver, ObserverState, SinusoidReference};
use exo_model::{ArmDynamics, ArmState, JointVector, PaperArm};
use exo_sim::{
    ideal_torque_variation, run_closed_loop, settling_time, AnalyticPlant, InteractionTorque,
    ObserverConvergence, PassiveObserver, Plant, PlantLoad, RunMetrics, SimError,
    SinusoidDisturbance,
};

fn paper_load() -> PlantLoad {
    PlantLoad {
        disturbance: SinusoidDisturbance::uniform([0.5; 5], 1.0),
        interaction: InteractionTorque::uniform(50.0, 9.47),
        human_intent: SinusoidReference::paper(),
    }
}

fn start() -> ArmState {
    ArmState {
        q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
        qd: JointVector::new(1.0, -1.5, 2.0, 1.0, -1.0),
    }
}

fn integrate(dt: f64, substeps: u32, duration: f64) -> ArmState {
    let mut plant = AnalyticPlant::new(
        PaperArm::new(&paper_constants()),
        paper_load(),
        substeps,
        start(),
    );
    let tau = JointVector::new(3.0, -20.0, -2.0, 0.1, 0.0);
    for _ in 0..(duration / dt).round() as usize {
        plant.step(&tau, dt).unwrap();
    }
    plant.state()
}

/// Classical RK4 is fourth order: halving the step divides the error by about 16.
#[test]
fn plant_integrator_converges_at_fourth_order() {
    let reference = integrate(1e-4, 1, 1.0);
    let err = |dt: f64| {
        let s = integrate(dt, 1, 1.0);
        (s.q - reference.q).amax().max((s.qd - reference.qd).amax())
    };
    let (e1, e2, e3) = (err(2e-2), err(1e-2), err(5e-3));
    let (r1, r2) = (e1 / e2, e2 / e3);
    eprintln!("RK4 errors {e1:e}, {e2:e}, {e3:e}; ratios {r1:.2}, {r2:.2}");
    assert!(
        (12.0..20.0).contains(&r1) && (12.0..20.0).contains(&r2),
        "ratios {r1}, {r2}"
    );
    // Sub-steps are the same integrator at a finer step.
    let a = integrate(1e-2, 4, 1.0);
    let b = integrate(2.5e-3, 1, 1.0);
    assert!((a.q - b.q).amax() < 1e-12);
}

/// With identical plant and nominal models, the recorded d is the paper's eq (3) d = −M⁻¹(τ_d + τ_h),
/// computed here directly.
#[test]
fn recorded_disturbance_is_eq_3() {
    let scenario = scenario_41_with("duration_s = 0.5").unwrap();
    let k = paper_constants();
    let mut setup = scenario.build(&k, &k).unwrap();
    let recording = setup.run().unwrap();
    let arm = PaperArm::new(&k);
    let load = paper_load();
    for s in recording.samples.iter().step_by(97) {
        let m = arm.mass_matrix(&s.q);
        let d = -m
            .cholesky()
            .unwrap()
            .solve(&load.torque(s.t_s, &s.q, &s.qd));
        assert!(
            (d - s.d).amax() < 1e-9 * (1.0 + d.amax()),
            "t = {}: {} vs {}",
            s.t_s,
            d,
            s.d
        );
    }
}

/// A passive observer with the loop observer's gains and initial state reproduces its estimate
/// exactly: the two code paths integrate the same equations.
#[test]
fn passive_observer_matches_the_loop_observer() {
    let scenario = scenario_41_with("duration_s = 1.0").unwrap();
    let k = paper_constants();
    let mut setup = scenario.build(&k, &k).unwrap();
    let observer = *setup.controller.observer();
    assert!(matches!(observer, DisturbanceObserver::FixedTime(_)));
    let state = ObserverState {
        w: setup.data.observer.w,
        z: setup.data.observer.z,
    };
    let mut passive = vec![PassiveObserver::new("copy", observer, state)];
    let recording = run_closed_loop(
        &setup.controller,
        &mut setup.data,
        &mut setup.plant,
        &setup.reference,
        &mut passive,
        &setup.settings,
    )
    .unwrap();
    for (s, v) in recording.samples.iter().zip(&recording.passive[0].v_o) {
        assert_eq!(s.v_o, *v, "t = {}", s.t_s);
    }
}

#[test]
fn settling_time_of_an_exponential_is_its_closed_form() {
    let dt = 1e-3;
    let times: Vec<f64> = (0..=10_000).map(|k| k as f64 * dt).collect();
    let t = settling_time(&times, times.iter().map(|t| (-t).exp()), 1e-2).unwrap();
    assert!((t - 100f64.ln()).abs() <= dt, "settling {t} vs ln 100");
    // Never inside, or leaving the band at the end: not settled.
    assert_eq!(settling_time(&times, times.iter().map(|_| 1.0), 0.5), None);
    assert_eq!(settling_time(&times, times.iter().copied(), 5.0), None);
    assert_eq!(
        settling_time(&times, times.iter().map(|_| 0.0), 0.5),
        Some(0.0)
    );
}

#[test]
fn observer_convergence_detects_overshoot_and_reentry() {
    // δ(t) = 10 e^{−10t} cos(20t): crosses zero at t = π/40, overshoots to the opposite sign.
    let dt = 1e-4;
    let times: Vec<f64> = (0..=20_000).map(|k| k as f64 * dt).collect();
    let c = ObserverConvergence::compute(
        &times,
        |k| JointVector::repeat(10.0 * (-10.0 * times[k]).exp() * (20.0 * times[k]).cos()),
        0.1,
    );
    let crossing = c.first_crossing_s[0].unwrap();
    assert!(
        (crossing - std::f64::consts::PI / 40.0).abs() <= dt,
        "{crossing}"
    );
    // Largest opposite excursion at the first minimum of the damped cosine, t ≈ (π − atan(1/2))/20.
    let t_min = (std::f64::consts::PI - 0.5_f64.atan()) / 20.0;
    let expected = 10.0 * (-10.0 * t_min).exp() * (20.0 * t_min).cos().abs();
    assert!(
        (c.overshoot_abs[0] - expected).abs() < 1e-3,
        "{} vs {expected}",
        c.overshoot_abs[0]
    );
    assert!((c.overshoot_fraction[0] - expected / 10.0).abs() < 1e-4);
    assert!(
        c.first_entry_s[0].unwrap() < c.settle_s[0].unwrap(),
        "it re-enters the band later"
    );
    assert!(c.max_after_entry[0] > 0.1);
}

#[test]
fn ideal_torque_variation_of_a_sinusoid_is_four_amplitudes_per_period() {
    // With a zero-inertia, zero-gravity arm τ* = τ_d = A sin t; TV over one period is 4A.
    let names = paper_constants().named_values().map(|(name, _)| name);
    let zeros = |prefix: char| {
        names
            .iter()
            .filter(|n| n.starts_with(prefix))
            .map(|n| format!("{n} = 0.0\n"))
            .collect::<String>()
    };
    let text = format!(
        "name = \"zero\"\n[inertia_kg_m2]\n{}[gravity_nm]\n{}",
        zeros('I'),
        zeros('g')
    );
    let zero = exo_model::PaperConstants::from_toml_str(&text).unwrap();
    let arm = PaperArm::new(&zero);
    let disturbance = SinusoidDisturbance::uniform([0.5, 1.0, 2.0, 0.0, 3.0], 1.0);
    let period = 2.0 * std::f64::consts::PI;
    let tv = ideal_torque_variation(
        &arm,
        &SinusoidReference::paper(),
        &disturbance,
        (0.0, period),
        1e-4,
    );
    for (i, a) in disturbance.amplitude_nm.iter().enumerate() {
        assert!(
            (tv[i] - 4.0 * a / period).abs() < 1e-5 * (1.0 + a),
            "joint {i}: {} vs {}",
            tv[i],
            4.0 * a / period
        );
    }
}

/// Section 4.1 as run by the repository's scenario: every joint settles well inside 1 s (the paper's
/// claim) and inside the fixed-time bound.
#[test]
fn scenario_41_tracks_within_one_second() {
    let scenario = scenario_41_with("duration_s = 3.0").unwrap();
    let k = paper_constants();
    let mut setup = scenario.build(&k, &k).unwrap();
    let bound = setup.bounds.unwrap().t_total_eq48;
    let recording = setup.run().unwrap();
    let m = RunMetrics::compute(&recording.samples, &[1e-2, 1e-3], 0.1);
    let fine = m.tracking[1].worst_s().unwrap();
    assert!(fine < 1.0 && fine < bound, "settling {fine} s");
    let last = recording.samples.last().unwrap();
    assert!(
        last.e1.amax() < 1e-6,
        "steady-state error {}",
        last.e1.amax()
    );
}

#[test]
fn divergence_is_an_error_naming_time_joint_and_value() {
    let scenario = scenario_41_with("[simulation]\nmax_abs_qd_rad_per_s = 1.5").unwrap();
    let k = paper_constants();
    let err = scenario.build(&k, &k).unwrap().run().unwrap_err();
    match &err {
        SimError::Diverged {
            time_s,
            joint,
            quantity,
            value,
            limit,
        } => {
            assert!(*time_s > 0.0 && *time_s < 1.0);
            assert_eq!(*quantity, "qd");
            assert!((1..=5).contains(joint) && value.abs() > *limit);
        }
        other => panic!("expected divergence, got {other}"),
    }
    let text = err.to_string();
    assert!(
        text.contains("diverged at t =") && text.contains("qd["),
        "{text}"
    );
}

#[test]
fn scenario_errors_name_the_key_and_the_rule() {
    let err = scenario_41_with("[simulation]\ncontrol_period_s = -1.0").unwrap_err();
    assert!(
        err.to_string().contains("simulation.control_period_s"),
        "{err}"
    );
    let err = scenario_41_with("[simulation]\ncontrol_period_s = 3e-4").unwrap_err();
    assert!(err.to_string().contains("whole periods"), "{err}");
    let err = scenario_41_with("[initial_state]\nq_rad = [0.1, 0.2, nan, 0.4, 0.5]").unwrap_err();
    assert!(err.to_string().contains("initial_state.q_rad[2]"), "{err}");
    let err = scenario_41_with("[controller]\nk2 = 1.0").unwrap_err();
    assert!(err.to_string().contains("k2"), "unknown key named: {err}");
    let err = scenario_41_with("[observer]\nkind = \"sliding\"").unwrap_err();
    assert!(err.to_string().contains("sliding"), "{err}");
    // Gains are checked when building.
    let s = scenario_41_with("[controller]\nm1 = 6").unwrap();
    let k = paper_constants();
    let err = s.build(&k, &k).unwrap_err();
    assert!(
        err.to_string().contains("controller.m1") && err.to_string().contains("odd"),
        "{err}"
    );
    let s = scenario_41_with("[observer]\ndisturbance_rate_bound = 6.0").unwrap();
    let err = s.build(&k, &k).unwrap_err();
    assert!(err.to_string().contains("g > 4 L"), "{err}");
}

/// With the PUMA-class limits of issue 10 the applied torque never exceeds them, the limits are hit,
/// and the observer, fed the applied torque, still estimates d: saturation is not read as
/// disturbance.
#[test]
fn torque_limits_bound_the_torque_and_keep_the_observer_honest() {
    let limits = exo_model::PUMA_TORQUE_LIMITS_NM;
    let scenario = scenario_41_with(&format!(
        "duration_s = 4.0\n[actuator]\ntorque_limits_nm = {limits:?}"
    ))
    .unwrap();
    let k = paper_constants();
    let recording = scenario.build(&k, &k).unwrap().run().unwrap();
    let mut clipped = 0;
    for s in &recording.samples {
        for (i, (tau, limit)) in s.tau.iter().zip(limits).enumerate() {
            assert!(tau.abs() <= limit, "t = {}: τ{} = {tau}", s.t_s, i + 1);
            if tau.abs() == limit {
                clipped += 1;
            }
        }
    }
    assert!(clipped > 0, "the limits are reached in this scenario");
    let m = RunMetrics::compute(&recording.samples, &[1e-2, 1e-3], 0.1);
    let settle = m
        .observer
        .settle_s
        .iter()
        .map(|t| t.unwrap())
        .fold(0.0, f64::max);
    eprintln!("with torque limits: {clipped} clipped samples, observer settles at {settle:.3} s, tracking {:?}", m.tracking[1].per_joint_s);
    assert!(
        settle < 2.0,
        "observer error |d − v_o| < 0.1 only from {settle} s"
    );
    let err = scenario_41_with("[actuator]\ntorque_limits_nm = [1.0, 0.0, 1.0, 1.0, 1.0]")
        .unwrap()
        .build(&k, &k)
        .unwrap_err();
    assert!(err.to_string().contains("torque_limits_nm"), "{err}");
}

/// The generic loop with the native controller behind `SampledController` gives the same trajectory
/// and torques as the native loop, bit for bit (the FMU-in-the-loop run relies on this).
#[test]
fn sampled_loop_equals_the_native_loop() {
    let scenario = scenario_41_with("duration_s = 1.0").unwrap();
    let k = paper_constants();
    let native = scenario.build(&k, &k).unwrap().run().unwrap();
    let mut setup = scenario.build(&k, &k).unwrap();
    let nominal = *setup.controller.nominal();
    let mut adapter = exo_sim::NativeController {
        controller: &setup.controller,
        data: &mut setup.data,
    };
    let generic = exo_sim::run_sampled_loop(
        &mut adapter,
        &nominal,
        &mut setup.plant,
        &setup.reference,
        &setup.settings,
    )
    .unwrap();
    assert_eq!(native.samples.len(), generic.samples.len());
    for (a, b) in native.samples.iter().zip(&generic.samples) {
        assert_eq!(
            (a.q, a.qd, a.tau, a.v_o),
            (b.q, b.qd, b.tau, b.v_o),
            "t = {}",
            a.t_s
        );
        assert!(
            (a.d - b.d).amax() < 1e-9 * (1.0 + a.d.amax()),
            "d differs at t = {}",
            a.t_s
        );
    }
}
