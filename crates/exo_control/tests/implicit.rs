//! The implicit (Acary–Brogliato) switching term and observer: the projection's edges, the
//! inclusion the solver must satisfy, finite-time landing on the nominal model, and the FTDO's
//! exact estimate of a constant disturbance.

#![allow(clippy::unwrap_used)]

use exo_control::implicit::{implicit_sign, SurfacePredictor};
use exo_control::{
    ControlError, ControllerData, DisturbanceObserver, FixedTimeController, JointController,
    LawVariant, ObserverDiscretization, ReferenceSample, SwitchingTerm, VariantConfig,
};
use exo_model::{ArmDynamics, ArmState, JointVector, PaperArm};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

mod common;

use common::{ftdo_41, paper_arm as arm, table1};

#[test]
fn the_projection_has_its_edges_where_the_band_ends() {
    let (h, k) = (1e-3, 2.0);
    let band = h * k;
    // On the edge: the full gain, and the predicted s lands exactly on 0 (both readings agree).
    assert_eq!(implicit_sign(band, h, k).unwrap(), -k);
    assert_eq!(implicit_sign(-band, h, k).unwrap(), k);
    // Just inside: the linear branch, strictly inside the gain, putting s̃ + h u at 0.
    let inside = band * (1.0 - 1e-12);
    let u = implicit_sign(inside, h, k).unwrap();
    assert!(u > -k && u < 0.0, "u = {u}");
    assert!((inside + h * u).abs() < 1e-18);
    let u = implicit_sign(-inside, h, k).unwrap();
    assert!(u < k && u > 0.0);
    // Just outside: the full gain (s_{k+1} keeps the sign of s̃).
    let outside = band * (1.0 + 1e-12);
    assert_eq!(implicit_sign(outside, h, k).unwrap(), -k);
    assert_eq!(implicit_sign(-outside, h, k).unwrap(), k);
    assert_eq!(implicit_sign(0.0, h, k).unwrap(), 0.0);
    // Refused, each with the input named.
    for (s, h, k, name) in [
        (0.1, h, 0.0, "k"),
        (0.1, h, -1.0, "k"),
        (0.1, 0.0, k, "h_s"),
        (0.1, f64::INFINITY, k, "h_s"),
        (f64::NAN, h, k, "s_pred"),
        (0.1, f64::NAN, k, "h_s"),
        (0.1, h, f64::NAN, "k"),
    ] {
        match implicit_sign(s, h, k) {
            Err(ControlError::InvalidImplicitInput { quantity, .. }) => {
                assert_eq!(quantity, name, "s = {s}, h = {h}, k = {k}");
            }
            other => panic!("s = {s}, h = {h}, k = {k}: {other:?}"),
        }
    }
    let message = implicit_sign(0.1, 0.0, k).unwrap_err().to_string();
    assert!(
        message.contains("h_s") && message.contains("> 0"),
        "{message}"
    );
}

/// The solver's answer w must satisfy w ∈ −k1 Sgn(s̃(w)) on the non-linear surface, over random
/// states with either sign and scales from 1e-9 to 10 (and exact zeros, where e2^(2/3) vanishes).
#[test]
fn the_switching_term_solves_the_inclusion_on_the_non_linear_surface() {
    let gains = table1();
    let p = SurfacePredictor::new(&gains).unwrap();
    let mut rng = Pcg64::seed_from_u64(24);
    let random = |rng: &mut Pcg64| {
        if rng.random_bool(0.05) {
            0.0
        } else {
            let m = 10f64.powf(rng.random_range(-9.0..1.0));
            if rng.random_bool(0.5) {
                m
            } else {
                -m
            }
        }
    };
    let (mut inside, mut saturated) = (0, 0);
    for _ in 0..20_000 {
        let (e1, e2, beta) = (random(&mut rng), random(&mut rng), random(&mut rng));
        let h = [1e-3, 5e-4, 1e-4][rng.random_range(0..3)];
        let k1 = [1.0, 0.1, 10.0][rng.random_range(0..3)];
        let w = p.switching(e1, e2, beta, h, k1);
        assert!((-k1..=k1).contains(&w), "w = {w}");
        let y = e2 + h * (beta + w);
        let s_next = p.surface(e1 + 0.5 * h * (e2 + y), y);
        if w == -k1 {
            saturated += 1;
            assert!(s_next >= -1e-15, "w = −k1 needs s̃ ≥ 0, got {s_next}");
        } else if w == k1 {
            saturated += 1;
            assert!(s_next <= 1e-15, "w = k1 needs s̃ ≤ 0, got {s_next}");
        } else {
            inside += 1;
            // The root to round-off: s̃ changes sign within a few ulps of the terms that make y
            // (y is recomputed from w here, which rounds at the scale of e2 and h β).
            let ulps = 8.0 * f64::EPSILON * y.abs().max(e2.abs()).max(h * beta.abs()).max(h * k1);
            let s_at = |y: f64| p.surface(e1 + 0.5 * h * (e2 + y), y);
            assert!(
                s_at(y - ulps) <= 0.0 && s_at(y + ulps) >= 0.0,
                "e1 = {e1}, e2 = {e2}, β = {beta}, h = {h}: s̃ = {s_next}, w = {w}"
            );
        }
    }
    // Both branches were exercised.
    assert!(
        inside > 1000 && saturated > 1000,
        "{inside} inside, {saturated} saturated"
    );
}

/// The nominal model under the held acceleration, as the prediction assumes: a constant q̈ over the
/// period (the trapezoid in q is then exact).
fn nominal_step(arm: &PaperArm, state: &ArmState, tau: &JointVector, h: f64) -> ArmState {
    let t = arm.terms(&state.q, &state.qd);
    let qdd = t
        .mass
        .cholesky()
        .unwrap()
        .solve(&(tau - t.velocity_torque - t.gravity));
    let qd = state.qd + qdd * h;
    ArmState {
        q: state.q + (state.qd + qd) * (0.5 * h),
        qd,
    }
}

/// Runs `steps` periods of the controller on the nominal model from a set-point error; returns s
/// and the switching term at each sample.
fn run_nominal(variant: LawVariant, h: f64, steps: usize) -> Vec<(JointVector, JointVector)> {
    let arm = arm();
    let c = FixedTimeController::new(arm, table1(), DisturbanceObserver::None)
        .unwrap()
        .with_variant(variant);
    let reference = ReferenceSample {
        q: JointVector::zeros(),
        qd: JointVector::zeros(),
        qdd: JointVector::zeros(),
    };
    let mut state = ArmState {
        q: JointVector::from([0.05, -0.02, 0.03, 0.01, -0.04]),
        qd: JointVector::from([0.0, 0.1, -0.05, 0.0, 0.02]),
    };
    let mut data = ControllerData::default();
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let tau = c.step(&mut data, &state, &reference, h).unwrap();
        out.push((data.s, data.u_switching));
        state = nominal_step(&arm, &state, &tau, h);
    }
    out
}

#[test]
fn on_the_nominal_model_s_reaches_zero_in_finite_steps_and_u_stops_switching() {
    let h = 1e-3;
    let k1 = table1().k1;
    let implicit = LawVariant {
        switching: SwitchingTerm::Implicit,
        ..LawVariant::default()
    };
    let run = run_nominal(implicit, h, 3000);
    // s at round-off: its terms are e2^(5/3) and e1^(7/5), ≥ 1e-10 here, so 1e-15 is far below.
    let at_zero = |s: &JointVector| s.amax() <= 1e-15;
    let landed = run.iter().position(|(s, _)| at_zero(s)).unwrap();
    assert!(landed < 2000, "landed at sample {landed}");
    for (k, (s, w)) in run.iter().enumerate().skip(landed) {
        assert!(at_zero(s), "sample {k}: s = {s}");
        // The equivalent control: inside the gain (no switching) and, since the law's cancel term
        // is the continuous-time equivalent control (w_eq = 0 there), of order h only.
        assert!(w.amax() < 0.05 * k1, "sample {k}: w = {w}");
    }
    let variation = |run: &[(JointVector, JointVector)]| -> f64 {
        run.windows(2).map(|p| (p[1].1 - p[0].1).abs().sum()).sum()
    };
    let after = &run[landed..];
    // The explicit law on the same loop switches by 2 k1 every sample.
    let explicit = run_nominal(LawVariant::default(), h, 3000);
    let explicit_variation = variation(&explicit[landed..]);
    assert!(explicit_variation > k1 * (after.len() as f64));
    assert!(
        variation(after) < 1e-3 * explicit_variation,
        "{} against {explicit_variation}",
        variation(after)
    );
}

/// With a constant disturbance d the implicit FTDO reaches s_o = 0 and v_o = d in finitely many
/// samples and stays; the explicit one keeps switching around them.
#[test]
fn the_implicit_observer_estimates_a_constant_disturbance_exactly() {
    let observer = DisturbanceObserver::FixedTime(ftdo_41());
    let d = JointVector::from([0.7, -0.3, 0.1, 1.2, -0.05]);
    let h = 1e-3;
    let mut e2 = JointVector::from([0.2, -0.1, 0.0, 0.05, 0.3]);
    let (mut w, mut z) = (JointVector::zeros(), JointVector::zeros());
    let mut exact_from = None;
    for k in 0..5000 {
        let step = observer.implicit_output(&w, &z, &e2, h);
        let exact = step.s_o.amax() == 0.0 && (step.v_o - d).amax() < 1e-12;
        match (exact, exact_from) {
            (true, None) => exact_from = Some(k),
            (false, Some(k0)) => panic!("left the estimate at {k} after reaching it at {k0}"),
            _ => {}
        }
        // The error dynamics with ė2_model = 0: e2 moves by d, w by v_o.
        w += step.v_o * h;
        z = step.z_next;
        e2 += d * h;
    }
    let k0 = exact_from.unwrap();
    assert!(k0 < 3000, "exact from sample {k0}");
    // The explicit observer on the same signal does not settle to 1e-12.
    let (mut w, mut z, mut e2) = (
        JointVector::zeros(),
        JointVector::zeros(),
        JointVector::from([0.2, -0.1, 0.0, 0.05, 0.3]),
    );
    let mut worst_late: f64 = 0.0;
    for k in 0..5000 {
        let (s_o, v_o) = observer.output(&observer_state(w, z), &e2);
        if k > 4000 {
            worst_late = worst_late.max((v_o - d).amax());
        }
        w += v_o * h;
        z += observer.integral_rate(&s_o) * h;
        e2 += d * h;
    }
    assert!(worst_late > 1e-3, "explicit late error {worst_late}");
}

fn observer_state(w: JointVector, z: JointVector) -> exo_control::ObserverState {
    exo_control::ObserverState { w, z }
}

#[test]
fn the_scenario_keys_select_the_implicit_forms() {
    let v: VariantConfig =
        toml::from_str("switching = \"implicit\"\nobserver_discretization = \"implicit\"").unwrap();
    let built = v.build().unwrap();
    assert_eq!(built.switching, SwitchingTerm::Implicit);
    assert_eq!(
        built.observer_discretization,
        ObserverDiscretization::Implicit
    );
    // The implicit observer needs no layer: a layer would be silently unused.
    let bad = VariantConfig {
        observer_boundary_layer: Some(0.01),
        ..v
    };
    let e = bad.build().unwrap_err();
    assert_eq!(e.field(), Some("observer_boundary_layer"));
    assert!(e.to_string().contains("implicit"), "{e}");
    assert!(toml::from_str::<VariantConfig>("observer_discretization = \"backward\"").is_err());
}
