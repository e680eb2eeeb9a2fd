//! The practical variants of the law against their closed forms, and their configuration rules.

#![allow(clippy::unwrap_used)]

use exo_control::{
    phi_over_argument, ControllerData, DisturbanceObserver, FixedTimeController, JointController,
    LawVariant, PhiForm, ReferenceSample, SwitchingKind, SwitchingTerm, VariantConfig,
};
use exo_model::{ArmState, JointVector, PaperArm, PaperConstants};

mod common;

use common::table1;

fn controller(variant: LawVariant) -> FixedTimeController<PaperArm> {
    let path = format!(
        "{}/../../models/constants/paper.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let arm = PaperArm::new(
        &PaperConstants::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap(),
    );
    FixedTimeController::new(arm, table1(), DisturbanceObserver::None)
        .unwrap()
        .with_variant(variant)
}

fn odd(x: f64, p: f64) -> f64 {
    x.signum() * x.abs().powf(p)
}

/// The paper's feedback for one joint, written out from eq (21) with a given φ(x)/x and switching.
fn feedback(e1: f64, e2: f64, phi: impl Fn(f64) -> f64, switching: impl Fn(f64) -> f64) -> f64 {
    let (a, b) = (20.0, 20.0);
    let s = odd(e2, 5.0 / 3.0) + a * odd(e1, 7.0 / 5.0) + b * odd(e1, 9.0 / 5.0);
    // e1^(2/5) and e1^(4/5) have even numerators: real odd-root powers, so ≥ 0.
    let cancel =
        0.6 * (a * 1.4 * e1.abs().powf(0.4) + b * 1.8 * e1.abs().powf(0.8)) * odd(e2, 1.0 / 3.0);
    let bracket = a * odd(s, 1.4) + b * odd(s, 1.8);
    let reach = 0.6 * phi(e2.abs().powf(2.0 / 3.0)) * odd(bracket, 0.6);
    -cancel - reach + switching(s)
}

fn errors() -> (JointVector, JointVector) {
    (
        JointVector::from([-0.3, 1e-4, 0.02, 0.5, -2e-3]),
        JointVector::from([0.4, -1e-3, 2e-2, -0.05, 3e-3]),
    )
}

#[test]
fn each_variant_matches_its_closed_form() {
    let (e1, e2) = errors();
    let width = 0.05;
    let eps = 0.2;
    type Scalar = Box<dyn Fn(f64) -> f64>;
    let cases: [(LawVariant, Scalar, Scalar); 3] = [
        (
            LawVariant::default(),
            Box::new(|x| phi_over_argument(x, 0.01)),
            Box::new(|s: f64| -s.signum()),
        ),
        (
            LawVariant {
                switching: SwitchingTerm::BoundaryLayer { width },
                phi: PhiForm::Paper,
                observer_layer: 0.0,
                ..LawVariant::default()
            },
            Box::new(|x| phi_over_argument(x, 0.01)),
            Box::new(move |s: f64| -(s / width).clamp(-1.0, 1.0)),
        ),
        (
            LawVariant {
                switching: SwitchingTerm::Sign,
                phi: PhiForm::Smoothed { epsilon: eps },
                observer_layer: 0.0,
                ..LawVariant::default()
            },
            Box::new(move |x| x / (x * x + eps * eps)),
            Box::new(|s: f64| -s.signum()),
        ),
    ];
    for (variant, phi, switching) in cases {
        let (_, got) = controller(variant).sliding_law(&e1, &e2);
        for i in 0..5 {
            let expected = feedback(e1[i], e2[i], &phi, &switching);
            assert!(
                (got[i] - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
                "{variant:?} joint {i}: {} vs {expected}",
                got[i]
            );
        }
    }
    // The boundary layer changes nothing outside the layer and something inside it.
    let paper = controller(LawVariant::default()).sliding_law(&e1, &e2);
    let layer = controller(LawVariant {
        switching: SwitchingTerm::BoundaryLayer { width },
        phi: PhiForm::Paper,
        observer_layer: 0.0,
        ..LawVariant::default()
    })
    .sliding_law(&e1, &e2);
    for i in 0..5 {
        if paper.0[i].abs() >= width {
            assert_eq!(paper.1[i], layer.1[i]);
        } else {
            assert_ne!(paper.1[i], layer.1[i]);
        }
    }
}

#[test]
fn the_smoothed_phi_is_bounded_by_one_over_two_epsilon() {
    let form = PhiForm::Smoothed { epsilon: 0.25 };
    let max = (0..100_000)
        .map(|k| form.over_argument(k as f64 * 1e-5, 0.01))
        .fold(0.0, f64::max);
    assert!((max - 2.0).abs() < 1e-6, "max {max}");
    // The paper's factor reaches about 1.2/η.
    let paper = (0..100_000)
        .map(|k| phi_over_argument(k as f64 * 1e-6, 0.01))
        .fold(0.0, f64::max);
    assert!(paper > 100.0, "paper max {paper}");
}

/// Super-twisting: ν integrates −k_b sgn(s) at each advance, and the output is −k_a √|s| sgn s + ν.
#[test]
fn super_twisting_integrates_the_sign_of_s() {
    let (k_sqrt, k_int) = (1.5, 1.1);
    let c = controller(LawVariant {
        switching: SwitchingTerm::SuperTwisting { k_sqrt, k_int },
        phi: PhiForm::Paper,
        observer_layer: 0.0,
        ..LawVariant::default()
    });
    let paper = controller(LawVariant::default());
    let (e1, e2) = errors();
    let measured = ArmState {
        q: e1 + JointVector::repeat(0.2),
        qd: e2,
    };
    let reference = ReferenceSample {
        q: JointVector::repeat(0.2),
        qd: JointVector::zeros(),
        qdd: JointVector::zeros(),
    };
    let mut data = ControllerData::default();
    let mut reference_data = ControllerData::default();
    let dt = 1e-3;
    for k in 0..5 {
        c.step(&mut data, &measured, &reference, dt).unwrap();
        paper
            .step(&mut reference_data, &measured, &reference, dt)
            .unwrap();
        for i in 0..5 {
            let s = data.s[i];
            // ν before this step's advance: −k_b sgn(s) · k · dt.
            let nu = -k_int * s.signum() * k as f64 * dt;
            let expected_switch = -k_sqrt * s.abs().sqrt() * s.signum() + nu;
            let paper_switch = -s.signum();
            // u differs from the paper's by exactly the switching terms' difference.
            let du = data.u[i] - reference_data.u[i];
            assert!(
                (du - (expected_switch - paper_switch)).abs() < 1e-9,
                "step {k} joint {i}: {du}"
            );
        }
    }
    for i in 0..5 {
        assert!((data.twisting[i] + k_int * data.s[i].signum() * 5.0 * dt).abs() < 1e-15);
    }
}

#[test]
fn variant_settings_follow_their_rules() {
    let ok = VariantConfig {
        switching: SwitchingKind::BoundaryLayer,
        boundary_layer_width: Some(0.1),
        ..VariantConfig::default()
    };
    assert_eq!(
        ok.build().unwrap().switching,
        SwitchingTerm::BoundaryLayer { width: 0.1 }
    );
    assert_eq!(
        VariantConfig::default().build().unwrap(),
        LawVariant::default()
    );
    for (config, field) in [
        (
            VariantConfig {
                switching: SwitchingKind::BoundaryLayer,
                ..VariantConfig::default()
            },
            "boundary_layer_width",
        ),
        (
            VariantConfig {
                switching: SwitchingKind::SuperTwisting,
                super_twisting_k_sqrt: Some(1.0),
                super_twisting_k_int: Some(-1.0),
                ..VariantConfig::default()
            },
            "super_twisting_k_int",
        ),
        (
            VariantConfig {
                phi_epsilon: Some(0.3),
                ..VariantConfig::default()
            },
            "phi_epsilon",
        ),
        (
            VariantConfig {
                boundary_layer_width: Some(f64::NAN),
                switching: SwitchingKind::BoundaryLayer,
                ..VariantConfig::default()
            },
            "boundary_layer_width",
        ),
    ] {
        let err = config.build().unwrap_err().to_string();
        assert!(err.contains(field), "{config:?}: {err}");
    }
}

/// The observer's boundary layer: s/max(‖s‖, δ)^α, so linear inside the layer and the paper's
/// factors outside it.
#[test]
fn the_observer_layer_is_linear_inside_and_exact_outside() {
    let gains = exo_control::FtdoGains {
        lambda1: 20.0,
        lambda2: 30.0,
        p: 1.5,
        g: 20.0,
    };
    let observer = DisturbanceObserver::FixedTime(gains);
    let delta = 0.01;
    let z = JointVector::from([0.1, -0.2, 0.0, 0.3, 0.05]);
    let direction = JointVector::from([1.0, -2.0, 0.5, 0.0, 1.5]).normalize();
    for scale in [1e-4, 5e-3, 2e-2, 1.0] {
        let s = direction * scale;
        let n = s.norm();
        let layered_rate = observer.integral_rate_layered(&s, delta);
        let layered_v = observer.estimate_layered(&s, &z, delta);
        if n >= delta {
            assert_eq!(layered_rate, observer.integral_rate(&s));
            assert_eq!(layered_v, observer.estimate(&s, &z));
        } else {
            let rate = s * (gains.g / delta);
            let v = s * (gains.lambda1 / delta.sqrt()) + s * (gains.lambda2 * n.powf(0.5)) + z;
            assert!((layered_rate - rate).amax() < 1e-12, "rate at {scale}");
            assert!((layered_v - v).amax() < 1e-12, "v at {scale}");
            assert!(layered_rate.norm() < gains.g);
        }
    }
    let v = VariantConfig {
        observer_boundary_layer: Some(0.02),
        ..VariantConfig::default()
    };
    assert_eq!(v.build().unwrap().observer_layer, 0.02);
    let bad = VariantConfig {
        observer_boundary_layer: Some(0.0),
        ..VariantConfig::default()
    };
    assert!(bad
        .build()
        .unwrap_err()
        .to_string()
        .contains("observer_boundary_layer"));
}
