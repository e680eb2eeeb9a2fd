//! The corrected paper model checked against independent truth: the values printed in
//! `shared/design/model.md` §3/§6, finite-difference derivatives of M (not the hand-derived c's),
//! and energy conservation.

#![allow(clippy::unwrap_used)]

use exo_model::{
    forward_dynamics, kinetic_energy, ArmDynamics, JointMatrix, JointVector, ModelError, PaperArm,
    PaperConstants, PrintedAppendixArm,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn constants(name: &str) -> PaperConstants {
    let path = format!(
        "{}/../../models/constants/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("constant file");
    PaperConstants::from_toml_str(&text).expect("valid constants")
}

fn paper() -> PaperArm {
    PaperArm::new(&constants("paper"))
}

fn random_state(rng: &mut Pcg64, q_max: f64, qd_max: f64) -> (JointVector, JointVector) {
    let q = JointVector::from_fn(|_, _| rng.random_range(-q_max..q_max));
    let qd = JointVector::from_fn(|_, _| rng.random_range(-1.0..1.0) * qd_max);
    (q, qd)
}

/// ∂M/∂q_k by the 5-point central difference (truncation O(h⁴) ≈ 1e-12 at h = 1e-3).
fn dmass_dq<A: ArmDynamics>(arm: &A, q: &JointVector, k: usize) -> JointMatrix {
    let h = 1e-3;
    let at = |delta: f64| {
        let mut qq = *q;
        qq[k] += delta;
        arm.mass_matrix(&qq)
    };
    (at(-2.0 * h) - at(2.0 * h) + (at(h) - at(-h)) * 8.0) / (12.0 * h)
}

/// The Christoffel matrix built from finite-difference partials of M.
fn christoffel_fd<A: ArmDynamics>(arm: &A, q: &JointVector, qd: &JointVector) -> JointMatrix {
    let dm: Vec<JointMatrix> = (0..5).map(|k| dmass_dq(arm, q, k)).collect();
    JointMatrix::from_fn(|i, j| {
        (0..5)
            .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
            .sum()
    })
}

#[test]
fn mass_matrix_at_zero_matches_model_md() {
    #[rustfmt::skip]
    let expected = JointMatrix::new(
        3.928, 0.3714, 0.1334, 0.0, 0.0,
        0.3714, 6.7735, 0.3245, 0.0, 0.0,
        0.1334, 0.3245, 1.1625, 0.0, 0.0019,
        0.0, 0.0, 0.0, 0.2016, 0.0,
        0.0, 0.0, 0.0019, 0.0, 0.1796,
    );
    let m = paper().mass_matrix(&JointVector::zeros());
    for (got, want) in m.iter().zip(expected.iter()) {
        assert!((got - want).abs() < 6e-5, "M(0) = {m}, expected {expected}");
    }
}

#[test]
fn gravity_at_initial_pose_matches_model_md() {
    let q0 = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let g = paper().gravity(&q0);
    let expected = JointVector::new(0.0, -40.080, -3.824, 0.0, -0.0014);
    for (got, want) in g.iter().zip(expected.iter()) {
        assert!(
            (got - want).abs() < 6e-4,
            "G(q0) = {g}, expected {expected}"
        );
    }
}

/// model.md §6: eig(M) ∈ [0.1796, 7.745] and cond ∈ [33.8, 43.1] over q ∈ [−π, π]⁵ (paper constants).
#[test]
fn mass_matrix_is_symmetric_positive_definite_with_model_md_eigenvalue_range() {
    let arm = paper();
    let mut rng = Pcg64::seed_from_u64(1);
    let (mut eig_min, mut eig_max) = (f64::INFINITY, 0.0_f64);
    let (mut cond_min, mut cond_max) = (f64::INFINITY, 0.0_f64);
    for _ in 0..10_000 {
        let (q, _) = random_state(&mut rng, std::f64::consts::PI, 0.0);
        let m = arm.mass_matrix(&q);
        assert_eq!(m, m.transpose(), "M not symmetric at {q}");
        assert!(m.cholesky().is_some(), "M not positive definite at {q}");
        let eig = m.symmetric_eigenvalues();
        let (lo, hi) = (eig.min(), eig.max());
        eig_min = eig_min.min(lo);
        eig_max = eig_max.max(hi);
        cond_min = cond_min.min(hi / lo);
        cond_max = cond_max.max(hi / lo);
    }
    eprintln!("eig ∈ [{eig_min:.4}, {eig_max:.4}], cond ∈ [{cond_min:.2}, {cond_max:.2}]");
    assert!((eig_min - 0.1796).abs() < 5e-4, "min eigenvalue {eig_min}");
    assert!(
        eig_max <= 7.745 + 5e-4 && eig_max > 7.70,
        "max eigenvalue {eig_max}"
    );
    assert!(
        cond_min >= 33.8 - 0.05 && cond_max <= 43.1 + 0.05,
        "cond [{cond_min}, {cond_max}]"
    );
}

#[test]
fn printed_mass_matrix_eigenvalue_range_matches_model_md() {
    let arm = PrintedAppendixArm::new(&constants("paper"));
    let mut rng = Pcg64::seed_from_u64(2);
    let mut eig_max = 0.0_f64;
    for _ in 0..10_000 {
        let (q, _) = random_state(&mut rng, std::f64::consts::PI, 0.0);
        let eig = arm.mass_matrix(&q).symmetric_eigenvalues();
        assert!(eig.min() > 0.179, "printed M not PD at {q}");
        eig_max = eig_max.max(eig.max());
    }
    assert!(
        eig_max <= 7.942 + 5e-4 && eig_max > 7.85,
        "printed max eigenvalue {eig_max}"
    );
}

#[test]
fn coriolis_matrix_is_the_christoffel_matrix_of_mass_matrix() {
    for set in ["paper", "armstrong"] {
        let arm = PaperArm::new(&constants(set));
        let mut rng = Pcg64::seed_from_u64(3);
        for _ in 0..500 {
            let (q, qd) = random_state(&mut rng, std::f64::consts::PI, 2.0);
            let c = arm.coriolis_matrix(&q, &qd);
            let diff = (c - christoffel_fd(&arm, &q, &qd)).amax();
            assert!(
                diff < 1e-9,
                "{set}: |C − Christoffel| = {diff:e} at q = {q}"
            );
            let h = arm.velocity_torque(&q, &qd);
            assert!((h - c * qd).amax() < 1e-12, "h ≠ C q̇ at {q}");
            let terms = arm.terms(&q, &qd);
            assert_eq!(terms.mass, arm.mass_matrix(&q));
            assert_eq!(terms.gravity, arm.gravity(&q));
            assert_eq!(terms.velocity_torque, h);
        }
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    let arm = paper();
    let mut rng = Pcg64::seed_from_u64(4);
    for _ in 0..1000 {
        let (q, qd) = random_state(&mut rng, std::f64::consts::PI, 2.0);
        let mdot: JointMatrix = (0..5).map(|k| dmass_dq(&arm, &q, k) * qd[k]).sum();
        let n = mdot - 2.0 * arm.coriolis_matrix(&q, &qd);
        let defect = (n + n.transpose()).amax();
        assert!(
            defect < 1e-9,
            "Ṁ − 2C not skew: {defect:e} at q = {q}, q̇ = {qd}"
        );
    }
}

#[test]
fn printed_coriolis_matrix_is_not_skew() {
    let arm = PrintedAppendixArm::new(&constants("paper"));
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let qd = JointVector::new(1.0, -1.5, 2.0, 1.0, -1.0);
    let mdot: JointMatrix = (0..5).map(|k| dmass_dq(&arm, &q, k) * qd[k]).sum();
    let n = mdot - 2.0 * arm.coriolis_matrix(&q, &qd);
    assert!((n + n.transpose()).amax() > 0.1);
}

/// The figures ARCHITECTURE.md quotes (tests/docs/check_docs.py reads them from these lines): a
/// bound on the corrected model's drift, and the printed model's growth to its printed digit.
const CORRECTED_DRIFT_BOUND: f64 = 5e-14;
const PRINTED_GROWTH: f64 = 22.6;

/// Relative kinetic-energy drift of the unforced, gravity-free arm over 10 s, RK4 at 1e-4 s,
/// from model.md's state q0 = [.1 .2 .3 .4 .5], q̇0 = [1 −1.5 2 1 −1].
fn energy_drift<A: ArmDynamics>(arm: &A) -> f64 {
    let dt = 1e-4;
    let mut q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let mut qd = JointVector::new(1.0, -1.5, 2.0, 1.0, -1.0);
    // τ_net = G cancels gravity, leaving M q̈ + C q̇ = 0.
    let accel = |q: &JointVector, qd: &JointVector| {
        forward_dynamics(arm, q, qd, &arm.gravity(q)).expect("M positive definite")
    };
    let ke0 = kinetic_energy(arm, &q, &qd);
    let mut worst = 0.0_f64;
    for _ in 0..100_000 {
        let a1 = accel(&q, &qd);
        let (q2, v2) = (q + qd * (dt / 2.0), qd + a1 * (dt / 2.0));
        let a2 = accel(&q2, &v2);
        let (q3, v3) = (q + v2 * (dt / 2.0), qd + a2 * (dt / 2.0));
        let a3 = accel(&q3, &v3);
        let (q4, v4) = (q + v3 * dt, qd + a3 * dt);
        let a4 = accel(&q4, &v4);
        q += (qd + 2.0 * v2 + 2.0 * v3 + v4) * (dt / 6.0);
        qd += (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt / 6.0);
        worst = worst.max((kinetic_energy(arm, &q, &qd) - ke0).abs() / ke0);
    }
    worst
}

#[test]
fn corrected_model_conserves_kinetic_energy() {
    let drift = energy_drift(&paper());
    eprintln!("corrected model: max |KE − KE0| / KE0 = {drift:e}");
    assert!(drift < CORRECTED_DRIFT_BOUND, "energy drift {drift:e}");
}

/// model.md §6 reports that the printed M and C let the kinetic energy grow ~23-fold in 10 s; the
/// documented figure is checked to its printed digit.
#[test]
fn printed_model_creates_energy() {
    let drift = energy_drift(&PrintedAppendixArm::new(&constants("paper")));
    eprintln!("printed model: max |KE − KE0| / KE0 = {drift:.3}");
    assert!(
        drift > 1.0,
        "the printed model should visibly violate energy conservation"
    );
    assert!(
        (drift - PRINTED_GROWTH).abs() <= 0.05,
        "max |KE − KE0| / KE0 = {drift:.3}, documented as {PRINTED_GROWTH}"
    );
}

#[test]
fn forward_dynamics_inverts_the_equation_of_motion() {
    let arm = paper();
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..1000 {
        let (q, qd) = random_state(&mut rng, 2.0, 3.0);
        let tau = JointVector::from_fn(|_, _| rng.random_range(-50.0..50.0));
        let qdd = forward_dynamics(&arm, &q, &qd, &tau).expect("PD");
        let t = arm.terms(&q, &qd);
        let residual = t.mass * qdd + t.velocity_torque + t.gravity - tau;
        assert!(residual.amax() < 1e-10, "residual {residual}");
    }
}

#[test]
fn a_missing_constant_is_named() {
    let text = std::fs::read_to_string(format!(
        "{}/../../models/constants/paper.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("file");
    let without = text.replace("I13 = -0.69\n", "");
    let err = PaperConstants::from_toml_str(&without).unwrap_err();
    assert!(err.to_string().contains("I13"), "{err}");

    let typo = text.replace("I13 = -0.69", "I31 = -0.69");
    let err = PaperConstants::from_toml_str(&typo).unwrap_err();
    assert!(err.to_string().contains("I31"), "{err}");

    let nan = text.replace("g4 = 0.249", "g4 = nan");
    let err = PaperConstants::from_toml_str(&nan).unwrap_err();
    assert!(
        matches!(err, ModelError::NonFiniteConstant { name: "g4", .. }),
        "{err}"
    );
}

#[test]
fn non_positive_definite_mass_is_an_error_not_a_nan() {
    let mut k = constants("paper");
    k.inertia_kg_m2.i24 = -1.0; // M55 < 0
    let arm = PaperArm::new(&k);
    let z = JointVector::zeros();
    let err = forward_dynamics(&arm, &z, &z, &z).unwrap_err();
    assert!(matches!(
        err,
        ModelError::MassMatrixNotPositiveDefinite { .. }
    ));
}
