//! The controller and observers checked against closed-form values, the paper's published bounds
//! and the paper's own derivation (eq 24).

#![allow(clippy::unwrap_used)]

use exo_control::{
    phi_over_argument, sgn, ControlError, ControllerData, DisturbanceObserver, FixedTimeBounds,
    FixedTimeController, FtdoGains, FtoGains, JointController, NtsmcGains, OddRootPower,
    ReferenceSample,
};
use exo_model::{ArmDynamics, ArmState, JointVector};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

mod common;

use common::{ftdo_41, paper_arm, table1};

#[test]
fn odd_root_powers_are_real_roots() {
    let cube_root = OddRootPower::new(1, 3).unwrap();
    assert_eq!(cube_root.apply(-8.0), -2.0);
    assert_eq!(cube_root.apply(8.0), 2.0);
    let two_fifths = OddRootPower::new(2, 5).unwrap();
    assert!((two_fifths.apply(-32.0) - 4.0).abs() < 1e-12, "e^(2/5) ≥ 0");
    let minus_two_thirds = OddRootPower::new(-2, 3).unwrap();
    assert!(
        (minus_two_thirds.apply(-8.0) - 0.25).abs() < 1e-15,
        "e^(−2/3) > 0"
    );
    let seven_fifths = OddRootPower::new(7, 5).unwrap();
    assert!(
        (seven_fifths.apply(-32.0) + 128.0).abs() < 1e-9,
        "e^(7/5) keeps the sign"
    );
    assert_eq!(two_fifths.apply(0.0), 0.0);
    assert!(
        OddRootPower::new(1, 2).is_err(),
        "even root of a negative number has no real value"
    );
}

#[test]
fn phi_factor_has_no_singularity_at_zero_velocity_error() {
    let eta = 0.01;
    assert_eq!(phi_over_argument(0.0, eta), 0.0);
    // x = |e2|^(2/3) for e2 = ±1e-300: finite and tending to 0, as φ(x)/x ≈ π x / (2 η²).
    let x = OddRootPower::new(2, 3).unwrap().apply(-1e-300);
    let f = phi_over_argument(x, eta);
    assert!(f.is_finite() && (0.0..1e-190).contains(&f), "φ(x)/x = {f}");
    // Continuous at x = η, where φ = 1.
    assert!((phi_over_argument(eta * (1.0 - 1e-12), eta) - 1.0 / eta).abs() < 1e-6);

    let controller = FixedTimeController::new(
        paper_arm(),
        table1(),
        DisturbanceObserver::FixedTime(ftdo_41()),
    )
    .unwrap();
    for e2 in [0.0, 1e-300, -1e-300] {
        let e1 = JointVector::new(0.3, -0.2, 1e-3, -1e-6, 0.0);
        let e2v = JointVector::repeat(e2);
        let (_, fb) = controller.sliding_law(&e1, &e2v);
        assert!(
            fb.iter().all(|v| v.is_finite()),
            "feedback {fb} at e2 = {e2:e}"
        );
        let measured = ArmState {
            q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5) + e1,
            qd: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5) + e2v,
        };
        let reference = ReferenceSample {
            q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
            qd: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
            qdd: JointVector::zeros(),
        };
        let mut data = ControllerData::default();
        let tau = controller
            .step(&mut data, &measured, &reference, 1e-3)
            .unwrap();
        assert!(
            tau.iter().all(|v| v.is_finite()),
            "τ = {tau} at e2 = {e2:e}"
        );
    }
}

/// With v_o = d and the exact model, eq (21) must turn the sliding dynamics into eq (24):
/// ṡ = (m1/n1) e2^(m1/n1−1) (−k1 sgn s) − φ(e2^(m1/n1−1)) (a s^(m2/n2) + b s^(m3/n3))^(n1/m1).
/// ṡ is computed here from eq (23) with ė2 = u_feedback (the terms that cancel the model, ẍ_d and
/// d are removed), independently of how the controller groups its terms.
#[test]
fn control_law_produces_the_reaching_law_of_eq_24() {
    let c = FixedTimeController::new(paper_arm(), table1(), DisturbanceObserver::None).unwrap();
    let g = table1();
    let pw = |n, d| OddRootPower::new(n, d).unwrap();
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..2000 {
        let mag = 10f64.powf(rng.random_range(-4.0..1.0));
        let e1 = JointVector::from_fn(|_, _| rng.random_range(-1.0..1.0) * mag);
        let e2 = JointVector::from_fn(|_, _| rng.random_range(-1.0..1.0) * mag);
        let (s, e2_dot) = c.sliding_law(&e1, &e2);
        assert_eq!(s, c.sliding_variable(&e1, &e2));
        for i in 0..5 {
            // eq (23)
            let s_dot = 5.0 / 3.0 * pw(2, 3).apply(e2[i]) * e2_dot[i]
                + g.a * 1.4 * pw(2, 5).apply(e1[i]) * e2[i]
                + g.b * 1.8 * pw(4, 5).apply(e1[i]) * e2[i];
            // eq (24)
            let x = pw(2, 3).apply(e2[i]);
            let phi = if x <= g.eta {
                (std::f64::consts::PI * x * x / (2.0 * g.eta * g.eta)).sin()
            } else {
                1.0
            };
            let expected = 5.0 / 3.0 * x * (-g.k1 * sgn(s[i]))
                - phi * pw(3, 5).apply(g.a * pw(7, 5).apply(s[i]) + g.b * pw(9, 5).apply(s[i]));
            let scale = 1.0 + expected.abs() + (5.0 / 3.0 * x * e2_dot[i]).abs();
            assert!(
                (s_dot - expected).abs() < 1e-9 * scale,
                "joint {i}: ṡ = {s_dot}, eq 24 gives {expected} (e1 = {}, e2 = {})",
                e1[i],
                e2[i]
            );
        }
    }
}

#[test]
fn bounds_reproduce_the_published_values() {
    let b = FixedTimeBounds::compute(&table1(), &ftdo_41(), 3.0, 5).unwrap();
    assert!((b.epsilon - 0.998).abs() < 5e-4, "ε = {}", b.epsilon);
    assert!(
        (b.t_observer - 0.644).abs() < 5e-4,
        "T_o = {}",
        b.t_observer
    );
    assert!((b.t_reach - 3.109).abs() < 5e-4, "T_r = {}", b.t_reach);
    assert!((b.t_sliding - 3.107).abs() < 5e-4, "T_s = {}", b.t_sliding);
    assert!(
        (b.t_total_paper - 6.216).abs() < 1e-3,
        "T_r + T_s = {}",
        b.t_total_paper
    );
    assert!(
        (b.t_total_eq48 - 6.860).abs() < 1e-3,
        "T (eq 48) = {}",
        b.t_total_eq48
    );
    assert!((b.t_reach_inner - 0.002).abs() < 1e-12);
}

fn expect_invalid(result: Result<(), ControlError>, field: &str, rule_part: &str) {
    match result {
        Err(ControlError::InvalidGain { field: f, rule, .. }) => {
            assert_eq!(f, field);
            assert!(
                rule.contains(rule_part),
                "rule `{rule}` should mention `{rule_part}`"
            );
        }
        other => panic!("expected an invalid `{field}`, got {other:?}"),
    }
}

#[test]
fn gain_conditions_are_enforced_with_named_fields() {
    assert!(table1().validate().is_ok());
    expect_invalid(NtsmcGains { m1: 4, ..table1() }.validate(), "m1", "odd");
    expect_invalid(NtsmcGains { n3: -5, ..table1() }.validate(), "n3", "odd");
    // m2/n2 = 9/5 > m1/n1 = 5/3
    expect_invalid(
        NtsmcGains { m2: 9, ..table1() }.validate(),
        "m1..n3",
        "1 < m2/n2",
    );
    // m3/n3 = 11/5 > 2
    expect_invalid(
        NtsmcGains { m3: 11, ..table1() }.validate(),
        "m1..n3",
        "< 2",
    );
    // m2/n2 = 13/11 < m1/n1 = 11/9 < m3/n3 = 15/9 < 2 is ordered, but m3/n3 > (m1/n1)², so
    // n1² m3 / (m1² n3) = 1215/1089 > 1.
    expect_invalid(
        NtsmcGains {
            m1: 11,
            n1: 9,
            m2: 13,
            n2: 11,
            m3: 15,
            n3: 9,
            ..table1()
        }
        .validate(),
        "m1..n3",
        "n1² m3",
    );
    expect_invalid(NtsmcGains { a: 0.0, ..table1() }.validate(), "a", "> 0");
    expect_invalid(
        NtsmcGains {
            eta: f64::NAN,
            ..table1()
        }
        .validate(),
        "eta",
        "> 0",
    );
    expect_invalid(
        NtsmcGains {
            k1: -1.0,
            ..table1()
        }
        .validate(),
        "k1",
        "> 0",
    );
    expect_invalid(
        FtdoGains {
            p: 1.0,
            ..ftdo_41()
        }
        .validate(),
        "p",
        "> 1",
    );
    expect_invalid(
        FtdoGains {
            lambda1: 6.0,
            ..ftdo_41()
        }
        .validate(),
        "lambda1",
        "sqrt(2 g)",
    );
    match FixedTimeBounds::compute(&table1(), &ftdo_41(), 5.0, 5) {
        Err(ControlError::InvalidGain {
            table, field, rule, ..
        }) => {
            assert_eq!((table.as_str(), field), ("observer.fixed_time", "g"));
            assert!(rule.contains("g > 4 L"));
        }
        other => panic!("g = 20 with L = 5 must be rejected, got {other:?}"),
    }
    let fto = FtoGains {
        kf1: 60.0,
        kf2: 30.0,
        kf3: 40.0,
        kf4: 0.0,
    };
    expect_invalid(fto.validate(), "kf4", "> 0");
}

/// Lemma 2 in isolation: ṡ = d(t) − v(s, z), ż = g s/‖s‖ with |ḋ| ≤ L. From initial errors spread
/// over six decades the estimate error |d − v| must fall below 1e-2 before T_o = 0.644 s and stay
/// there. (Explicit Euler leaves an O(dt) chattering floor in v: 1.2e-3 at dt = 1e-5, measured.)
#[test]
fn ftdo_estimate_error_settles_before_its_fixed_time_bound() {
    let observer = DisturbanceObserver::FixedTime(ftdo_41());
    let t_o = FixedTimeBounds::compute(&table1(), &ftdo_41(), 3.0, 5)
        .unwrap()
        .t_observer;
    let d = |t: f64| JointVector::from_fn(|i, _| 2.0 * (t + i as f64).sin() + 1.0); // |ḋ| ≤ 2 < L
    let dt = 1e-5;
    let mut rng = Pcg64::seed_from_u64(11);
    for decade in -3..=3 {
        let dir = JointVector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let mut s = dir * 10f64.powi(decade);
        let mut z = JointVector::zeros();
        let mut last_large = 0.0;
        let steps = (1.5 / dt) as usize;
        for k in 0..steps {
            let t = k as f64 * dt;
            let v = observer.estimate(&s, &z);
            let err = d(t) - v;
            if err.amax() > 1e-2 {
                last_large = t;
            }
            z += observer.integral_rate(&s) * dt;
            s += err * dt;
        }
        assert!(
            last_large < t_o,
            "‖s(0)‖ = 1e{decade}: error above 1e-2 until {last_large:.3} s > T_o = {t_o:.3} s"
        );
    }
}

#[test]
fn controller_rejects_bad_measurements_and_steps() {
    let c = FixedTimeController::new(paper_arm(), table1(), DisturbanceObserver::None).unwrap();
    let mut data = ControllerData::default();
    let mut measured = ArmState::default();
    measured.qd[3] = f64::NAN;
    let err = c
        .step(&mut data, &measured, &ReferenceSample::default(), 1e-3)
        .unwrap_err();
    assert_eq!(err.to_string(), "non-finite qd[4] = NaN");
    let err = c
        .step(
            &mut data,
            &ArmState::default(),
            &ReferenceSample::default(),
            0.0,
        )
        .unwrap_err();
    assert!(matches!(err, ControlError::InvalidStep { .. }));
    assert_eq!(data.steps, 0, "a rejected step changes nothing");
}

/// The nominal model is inverted: τ = M(q) u with u containing M⁻¹(C x2 + G).
#[test]
fn torque_is_mass_matrix_times_control_acceleration() {
    let arm = paper_arm();
    let c =
        FixedTimeController::new(arm, table1(), DisturbanceObserver::FixedTime(ftdo_41())).unwrap();
    let measured = ArmState {
        q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
        qd: JointVector::new(0.5, -0.2, 0.1, 0.0, 0.3),
    };
    let mut data = ControllerData::default();
    let reference = ReferenceSample::default();
    let tau = c.step(&mut data, &measured, &reference, 1e-3).unwrap();
    let t = arm.terms(&measured.q, &measured.qd);
    assert!((tau - t.mass * data.u).amax() < 1e-12);
    // With the errors zeroed out, u reduces to M⁻¹(C x2 + G) + ẍ_d − v_o, i.e. τ = C x2 + G − M v_o.
    let at_ref = ReferenceSample {
        q: measured.q,
        qd: measured.qd,
        qdd: JointVector::zeros(),
    };
    let mut data = ControllerData::default();
    let tau = c.step(&mut data, &measured, &at_ref, 1e-3).unwrap();
    assert!(
        (tau - (t.velocity_torque + t.gravity)).amax() < 1e-10,
        "τ = {tau}"
    );
}

#[test]
fn reference_matches_its_closed_form() {
    let r = exo_control::SinusoidReference::paper();
    for t in [0.0, 0.3, 7.9, 123.4] {
        let x: ReferenceSample = r.sample(t);
        for i in 0..5 {
            let phase = t + (i + 1) as f64 * std::f64::consts::PI / 5.0;
            assert!((x.q[i] - phase.sin()).abs() < 1e-12);
            assert!((x.qd[i] - phase.cos()).abs() < 1e-12);
            assert!((x.qdd[i] + phase.sin()).abs() < 1e-12);
        }
    }
}

#[test]
fn shared_roots_give_the_same_powers_as_the_direct_form() {
    let mut rng = Pcg64::seed_from_u64(13);
    for den in [1, 3, 5, 7, 9] {
        let root = exo_control::OddRoot::new(den).unwrap();
        for _ in 0..1000 {
            let x = rng.random_range(-1.0..1.0) * 10f64.powf(rng.random_range(-12.0..4.0));
            let r = root.root(x);
            for k in 0..=10 {
                let direct = OddRootPower::new(k, den).unwrap().apply(x);
                let shared = exo_control::OddRoot::power(x, r, k);
                assert!(
                    (direct - shared).abs() <= 1e-13 * direct.abs().max(1e-300),
                    "x = {x:e}, {k}/{den}: {direct:e} vs {shared:e}"
                );
            }
        }
        assert_eq!(root.root(0.0), 0.0);
    }
}

/// Without its fixed-time terms (b = 0) the surface is s = e2^(m1/n1) + a e1^(m2/n2).
#[test]
fn the_finite_time_form_drops_the_b_terms() {
    let c = FixedTimeController::new(paper_arm(), table1(), DisturbanceObserver::None)
        .unwrap()
        .with_finite_time_surface();
    assert!(c.is_finite_time_surface());
    let e1 = exo_model::JointVector::from([-2.0, -0.3, 0.0, 0.4, 3.0]);
    let e2 = exo_model::JointVector::from([0.5, -1.5, 0.2, 0.0, -0.7]);
    let s = c.sliding_variable(&e1, &e2);
    let odd = |x: f64, p: f64| x.signum() * x.abs().powf(p);
    for i in 0..5 {
        let expected = odd(e2[i], 5.0 / 3.0) + 20.0 * odd(e1[i], 7.0 / 5.0);
        assert!(
            (s[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()),
            "joint {i}"
        );
    }
    // The fixed-time form differs by b e1^(9/5).
    let full = FixedTimeController::new(paper_arm(), table1(), DisturbanceObserver::None).unwrap();
    let diff = full.sliding_variable(&e1, &e2) - s;
    assert!((diff[4] - 20.0 * odd(3.0, 9.0 / 5.0)).abs() < 1e-9);
}
