//! The baselines fed by the FTDO against independent truth: with a zero estimate they are the
//! plain baselines bit for bit; on an exact model under a constant disturbance torque, computed
//! torque alone keeps the closed-form steady error e_ss = −M(q_ss)⁻¹ τ_d / kp while the
//! observer-fed law drives it to ~0 and its estimate to the lumped disturbance d = −M⁻¹ τ_d.

#![allow(clippy::unwrap_used)]

use exo_control::{
    BaselineController, BaselineFtdoController, BaselineGains, BaselineKind, ControllerData,
    DisturbanceObserver, JointController, ReferenceSample,
};
use exo_model::{ArmDynamics, ArmState, JointVector, PaperArm};

mod common;

use common::{ftdo_41, paper_arm};

/// `gains` fed by the FTDO of scenario 4.1.
fn with_ftdo(arm: PaperArm, gains: BaselineGains) -> BaselineFtdoController<PaperArm> {
    BaselineFtdoController::new(
        BaselineController::new(arm, gains).unwrap(),
        DisturbanceObserver::FixedTime(ftdo_41()),
    )
}

fn gains(kind: BaselineKind, omega: f64) -> BaselineGains {
    BaselineGains {
        kind,
        kp: [omega * omega; 5],
        kd: [2.0 * omega; 5],
    }
}

/// With s_o = e2 − w = 0 and z = 0 the FTDO's estimate is exactly 0, and so is the fed-forward
/// term: the same τ, bit for bit, as the baseline without observer (and the same with no observer).
#[test]
fn with_a_zero_estimate_the_observer_fed_laws_are_the_plain_baselines() {
    let arm = paper_arm();
    let state = ArmState {
        q: JointVector::from([0.1, -0.4, 0.7, 0.2, -0.3]),
        qd: JointVector::from([0.5, -0.2, 0.1, -0.9, 0.3]),
    };
    let reference = ReferenceSample {
        q: JointVector::from([0.3, 0.1, 0.2, -0.1, 0.4]),
        qd: JointVector::from([-0.1, 0.6, 0.0, 0.2, 0.1]),
        qdd: JointVector::from([1.0, -2.0, 0.5, 0.3, -0.7]),
    };
    let e2 = state.qd - reference.qd;
    for kind in [BaselineKind::ComputedTorque, BaselineKind::PdGravity] {
        let plain = BaselineController::new(arm, gains(kind, 20.0)).unwrap();
        let mut plain_data = ControllerData::default();
        let tau_plain = plain.evaluate(&mut plain_data, &state, &reference).unwrap();
        for observer in [
            DisturbanceObserver::FixedTime(ftdo_41()),
            DisturbanceObserver::None,
        ] {
            let fed = BaselineFtdoController::new(
                BaselineController::new(arm, gains(kind, 20.0)).unwrap(),
                observer,
            );
            let mut data = ControllerData::new(e2, JointVector::zeros());
            let tau = fed.evaluate(&mut data, &state, &reference).unwrap();
            assert_eq!(data.v_o, JointVector::zeros());
            assert_eq!(
                tau.map(f64::to_bits),
                tau_plain.map(f64::to_bits),
                "{kind:?}, {observer:?}"
            );
        }
    }
}

/// A nonzero estimate enters as −M̂ v_o in τ, for both laws (the sign the NTSMC uses).
#[test]
fn the_estimate_enters_as_minus_m_v_o() {
    let arm = paper_arm();
    let state = ArmState {
        q: JointVector::from([0.2, 0.3, -0.2, 0.5, 0.1]),
        qd: JointVector::zeros(),
    };
    let reference = ReferenceSample {
        q: state.q,
        qd: JointVector::zeros(),
        qdd: JointVector::zeros(),
    };
    let z = JointVector::from([0.4, -1.0, 2.0, 0.3, -0.5]);
    let mass = arm.mass_matrix(&state.q);
    for kind in [BaselineKind::ComputedTorque, BaselineKind::PdGravity] {
        let fed = with_ftdo(arm, gains(kind, 5.0));
        // s_o = 0, so v_o = z exactly.
        let mut data = ControllerData::new(JointVector::zeros(), z);
        let tau = fed.evaluate(&mut data, &state, &reference).unwrap();
        assert_eq!(data.v_o, z);
        let expected = arm.gravity(&state.q) - mass * z;
        assert!(
            (tau - expected).amax() < 1e-12,
            "{kind:?}: {tau} vs {expected}"
        );
    }
}

/// The exact plant q̈ = M⁻¹(τ − τ_d − C q̇ − G) under the sampled law (zero-order hold, RK4) for
/// 10 s: the final state and data, and the mean of v_o over the last second (the super-twisting
/// estimate chatters at the sampling rate around its value).
fn regulate(
    law: &impl JointController,
    arm: &PaperArm,
    tau_d: JointVector,
) -> (ArmState, ControllerData, JointVector) {
    let target = JointVector::from([0.3, 0.5, -0.2, 0.6, 0.1]);
    let reference = ReferenceSample {
        q: target,
        qd: JointVector::zeros(),
        qdd: JointVector::zeros(),
    };
    let mut x = ArmState {
        q: target + JointVector::from([0.05, -0.05, 0.04, 0.03, -0.02]),
        qd: JointVector::zeros(),
    };
    let (period_s, substeps) = (1e-3, 4);
    let h = period_s / substeps as f64;
    // The observer starts on its surface: w(0) = e2(0) = 0.
    let mut data = ControllerData::new(JointVector::zeros(), JointVector::zeros());
    let f = |q: &JointVector, qd: &JointVector, tau: &JointVector| {
        exo_model::forward_dynamics(arm, q, qd, &(tau - tau_d)).unwrap()
    };
    let mut v_o_sum = JointVector::zeros();
    for k in 0..10_000 {
        let tau = law.step(&mut data, &x, &reference, period_s).unwrap();
        if k >= 9_000 {
            v_o_sum += data.v_o;
        }
        for _ in 0..substeps {
            let (q, v) = (x.q, x.qd);
            let a1 = f(&q, &v, &tau);
            let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
            let a2 = f(&q2, &v2, &tau);
            let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
            let a3 = f(&q3, &v3, &tau);
            let (q4, v4) = (q + v3 * h, v + a3 * h);
            let a4 = f(&q4, &v4, &tau);
            x.q = q + (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
            x.qd = v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        }
    }
    (x, data, v_o_sum / 1000.0)
}

#[test]
fn the_observer_removes_the_steady_error_that_computed_torque_keeps() {
    let arm = paper_arm();
    let omega = 10.0;
    let tau_d = JointVector::from([0.5, 0.5, 0.5, 0.5, 0.5]);
    let ct = BaselineController::new(arm, gains(BaselineKind::ComputedTorque, omega)).unwrap();
    let (x_ct, data_ct, _) = regulate(&ct, &arm, tau_d);
    // Closed form: at rest M(q)(−kp e1) − τ_d = 0, so e1 = −M(q_ss)⁻¹ τ_d / kp at q_ss = x_d + e1
    // (solved by fixed-point iteration, independent of the simulation).
    let target = x_ct.q - data_ct.e1;
    let mut e_ss = JointVector::zeros();
    for _ in 0..50 {
        let m = arm.mass_matrix(&(target + e_ss));
        e_ss = -m.cholesky().unwrap().solve(&tau_d) / (omega * omega);
    }
    assert!(e_ss.amax() > 1e-3, "the disturbance matters: e_ss = {e_ss}");
    assert!(
        (data_ct.e1 - e_ss).amax() < 1e-6 * e_ss.amax().max(1.0),
        "CT: e1(10 s) = {} vs closed form {e_ss}",
        data_ct.e1
    );

    let fed = with_ftdo(arm, gains(BaselineKind::ComputedTorque, omega));
    let (x, data, v_o_mean) = regulate(&fed, &arm, tau_d);
    let d = -arm.mass_matrix(&x.q).cholesky().unwrap().solve(&tau_d);
    assert!(
        data.e1.amax() < 1e-2 * e_ss.amax(),
        "CT + FTDO: e1(10 s) = {} vs CT's {e_ss}",
        data.e1
    );
    assert!(
        (v_o_mean - d).amax() < 1e-2 * d.amax(),
        "mean v_o = {v_o_mean} vs d = {d}"
    );

    // PD + gravity + FTDO on the same task: the same removal.
    let pd_kp: [f64; 5] = std::array::from_fn(|i| omega * omega * arm.mass_matrix(&x.q)[(i, i)]);
    let pd = with_ftdo(
        arm,
        BaselineGains {
            kind: BaselineKind::PdGravity,
            kp: pd_kp,
            kd: std::array::from_fn(|i| 2.0 * pd_kp[i] / omega),
        },
    );
    let (_, data_pd, _) = regulate(&pd, &arm, tau_d);
    assert!(
        data_pd.e1.amax() < 1e-2 * e_ss.amax(),
        "PD + gravity + FTDO: e1(10 s) = {}",
        data_pd.e1
    );
}

#[test]
fn advancing_before_evaluating_and_bad_periods_are_errors() {
    let fed = with_ftdo(paper_arm(), gains(BaselineKind::ComputedTorque, 10.0));
    let mut data = ControllerData::default();
    assert!(fed.advance(&mut data, 1e-3).is_err());
    let state = ArmState {
        q: JointVector::zeros(),
        qd: JointVector::zeros(),
    };
    let reference = ReferenceSample {
        q: JointVector::zeros(),
        qd: JointVector::zeros(),
        qdd: JointVector::zeros(),
    };
    assert!(fed.step(&mut data, &state, &reference, f64::NAN).is_err());
    assert!(fed.step(&mut data, &state, &reference, 1e-3).is_ok());
}

/// `[law] kind = "computed_torque_ftdo"` builds the fed law with the `[observer]` table; a
/// `[variant]` that changes the observer's discretization is refused by name, not ignored.
#[test]
fn the_fed_laws_come_from_the_law_and_observer_tables() {
    // Section 4.1's `[controller]` and `[observer]` tables (the FTDO), under the fed law.
    let path = format!(
        "{}/../../models/scenarios/4.1-fixed-time-tracking.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let scenario: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let text = |variant: &str| {
        let law = r#"
            [law]
            kind = "computed_torque_ftdo"
            kp = [100.0, 100.0, 100.0, 100.0, 100.0]
            kd = [20.0, 20.0, 20.0, 20.0, 20.0]
        "#;
        let mut table: toml::Table = toml::from_str(&format!("{law}\n{variant}")).unwrap();
        for key in ["controller", "observer"] {
            table.insert(key.into(), scenario[key].clone());
        }
        toml::to_string(&table).unwrap()
    };
    let config: exo_control::ControllerConfig = toml::from_str(&text("")).unwrap();
    let law = config.build(paper_arm()).unwrap();
    assert_eq!(law.observer(), &DisturbanceObserver::FixedTime(ftdo_41()));
    assert!(matches!(law, exo_control::ControlLaw::BaselineFtdo(_)));
    let layered: exo_control::ControllerConfig =
        toml::from_str(&text("[variant]\nobserver_boundary_layer = 0.01")).unwrap();
    let err = layered.build(paper_arm()).unwrap_err().to_string();
    assert!(err.contains("variant.observer_discretization"), "{err}");
}
