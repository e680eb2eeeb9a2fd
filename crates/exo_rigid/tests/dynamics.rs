//! The rigid-body dynamics against independent truth: textbook closed forms, physical invariants
//! (symmetric PD M, Ṁ − 2C skew, G = ∂V/∂q, energy conservation), the Christoffel symbols by finite
//! differences, the paper's closed form (model.md §7 bounds), and allocation-freedom.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use exo_model::{ArmDynamics, ArmState, JointMatrix, JointVector, PaperArm, PaperConstants};
use exo_rigid::{ArmDescription, ArmFile, RigidBodyModel};
use exo_sim::{AnalyticPlant, Plant, PlantLoad};
use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn arm(name: &str) -> RigidBodyModel<5> {
    RigidBodyModel::new(&ArmDescription::load(&repo(&format!("models/arms/{name}.toml"))).unwrap())
        .unwrap()
}

fn closed_form(constants: &str) -> PaperArm {
    let text =
        std::fs::read_to_string(repo(&format!("models/constants/{constants}.toml"))).unwrap();
    PaperArm::new(&PaperConstants::from_toml_str(&text).unwrap())
}

fn random_state(rng: &mut Pcg64) -> (JointVector, JointVector) {
    let q =
        JointVector::from_fn(|_, _| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
    let qd = JointVector::from_fn(|_, _| rng.random_range(-2.0..2.0));
    (q, qd)
}

fn options(gravity_z: f64) -> ArmFile {
    ArmFile::from_toml_str(
        &format!("urdf = \"x\"\ngravity_m_s2 = [0.0, 0.0, {gravity_z}]\n"),
        "test",
    )
    .unwrap()
}

/// A planar two-link arm in the x-z plane (joints about y), links of length l1, COMs at lc_i on the
/// link axis, inertia `i_c` about the COM axis parallel to y.
fn two_link_urdf(m: [f64; 2], l1: f64, lc: [f64; 2], i_c: [f64; 2]) -> String {
    let link = |name: &str, m: f64, lc: f64, i: f64| {
        format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{lc} 0 0\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"{i}\" ixy=\"0\" ixz=\"0\" iyy=\"{i}\" iyz=\"0\" izz=\"{}\"/></inertial></link>",
            2.0 * i
        )
    };
    format!(
        "<robot name=\"two\"><link name=\"base\"/>{}{}\
         <joint name=\"a\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/><axis xyz=\"0 1 0\"/></joint>\
         <joint name=\"b\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>\
         <origin xyz=\"{l1} 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint></robot>",
        link("l1", m[0], lc[0], i_c[0]),
        link("l2", m[1], lc[1], i_c[1]),
    )
}

#[test]
fn two_link_arm_matches_the_textbook_closed_form() {
    let (m, l1, lc, ic, g) = ([2.0, 1.5], 0.8, [0.35, 0.3], [0.05, 0.03], 9.81);
    let desc =
        ArmDescription::from_urdf_str(&two_link_urdf(m, l1, lc, ic), "two", &options(-g)).unwrap();
    let model = RigidBodyModel::<2>::new(&desc).unwrap();
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..50 {
        let q = SVector::<f64, 2>::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let qd = SVector::<f64, 2>::from_fn(|_, _| rng.random_range(-3.0..3.0));
        // Rotation about +y by q takes +x towards −z: link angle below the horizontal.
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = ic[0]
            + ic[1]
            + m[0] * lc[0].powi(2)
            + m[1] * (l1 * l1 + lc[1].powi(2) + 2.0 * l1 * lc[1] * c2);
        let m12 = ic[1] + m[1] * (lc[1].powi(2) + l1 * lc[1] * c2);
        let m22 = ic[1] + m[1] * lc[1].powi(2);
        let expected_m = SMatrix::<f64, 2, 2>::new(m11, m12, m12, m22);
        let hh = -m[1] * l1 * lc[1] * s2;
        let expected_h = SVector::<f64, 2>::new(
            hh * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            -hh * qd[0] * qd[0],
        );
        // COM heights are −l sin(angle), so G_i = ∂V/∂q_i carries −g cos terms.
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        let expected_g = SVector::<f64, 2>::new(
            -g * ((m[0] * lc[0] + m[1] * l1) * c1 + m[1] * lc[1] * c12),
            -g * m[1] * lc[1] * c12,
        );
        assert!((model.mass_matrix(&q) - expected_m).amax() < 1e-14);
        assert!((model.velocity_torque(&q, &qd) - expected_h).amax() < 1e-13);
        assert!(
            (model.gravity(&q) - expected_g).amax() < 1e-13,
            "{} vs {}",
            model.gravity(&q),
            expected_g
        );
    }
}

#[test]
fn coriolis_matrix_is_the_christoffel_one_and_makes_mdot_minus_2c_skew() {
    for name in ["puma560-5dof-paper", "puma560-5dof-armstrong"] {
        let model = arm(name);
        let mut rng = Pcg64::seed_from_u64(11);
        let mut worst = [0.0_f64; 3];
        for _ in 0..30 {
            let (q, qd) = random_state(&mut rng);
            let (christoffel, skew) = common::christoffel_and_skew_defects(&model, &q, &qd);
            worst[0] = worst[0].max(christoffel);
            worst[1] = worst[1].max(skew);
            let c = model.coriolis_matrix(&q, &qd);
            let scale = model.mass_matrix(&q).amax() * qd.amax();
            worst[2] = worst[2].max((c * qd - model.velocity_torque(&q, &qd)).amax() / scale);
        }
        // Finite differences limit the first two to ~1e-10; C q̇ against RNEA is exact.
        assert!(worst[0] < 1e-9, "{name}: C vs Christoffel {}", worst[0]);
        assert!(worst[1] < 1e-9, "{name}: skew defect {}", worst[1]);
        assert!(worst[2] < 1e-14, "{name}: C q̇ vs RNEA {}", worst[2]);
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_with_armature_on_the_diagonal() {
    let model = arm("puma560-5dof-paper");
    let bare = model.without_armature();
    let armature = JointMatrix::from_diagonal(&model.armature());
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..200 {
        let (q, _) = random_state(&mut rng);
        let m = model.mass_matrix(&q);
        assert_eq!(m, m.transpose());
        assert!(m.cholesky().is_some());
        assert!(bare.mass_matrix(&q).cholesky().is_some());
        assert!((m - bare.mass_matrix(&q) - armature).amax() < 1e-15);
        // RNEA with q̇ = 0 and gravity off is M q̈.
        let qdd = JointVector::from_fn(|_, _| rng.random_range(-5.0..5.0));
        let tau = model.inverse_dynamics(&q, &JointVector::zeros(), &qdd) - model.gravity(&q);
        assert!((tau - m * qdd).amax() < 1e-12 * m.amax() * qdd.amax());
    }
}

#[test]
fn gravity_is_the_gradient_of_the_potential_energy() {
    let model = arm("puma560-5dof-armstrong");
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..50 {
        let (q, _) = random_state(&mut rng);
        let h = 1e-4;
        let grad = JointVector::from_fn(|k, _| {
            let mut up = q;
            let mut down = q;
            up[k] += h;
            down[k] -= h;
            (model.potential_energy(&up) - model.potential_energy(&down)) / (2.0 * h)
        });
        assert!(
            (grad - model.gravity(&q)).amax() < 1e-7,
            "{} vs {}",
            grad,
            model.gravity(&q)
        );
    }
}

#[test]
fn reversing_joint_1_is_the_map_d_m_d() {
    let (paper, armstrong) = (arm("puma560-5dof-paper"), arm("puma560-5dof-armstrong"));
    let d = JointMatrix::from_diagonal(&JointVector::new(-1.0, 1.0, 1.0, 1.0, 1.0));
    let mut rng = Pcg64::seed_from_u64(9);
    for _ in 0..50 {
        let (q, qd) = random_state(&mut rng);
        let (dq, dqd) = (d * q, d * qd);
        assert!((paper.mass_matrix(&q) - d * armstrong.mass_matrix(&dq) * d).amax() < 1e-13);
        assert!((paper.gravity(&q) - d * armstrong.gravity(&dq)).amax() < 1e-12);
        assert!(
            (paper.velocity_torque(&q, &qd) - d * armstrong.velocity_torque(&dq, &dqd)).amax()
                < 1e-12
        );
    }
}

/// Extreme generalized eigenvalues of (M_rb, M_cf) and the worst |ΔG| over random q.
fn agreement(rigid: &RigidBodyModel<5>, cf: &PaperArm, samples: usize) -> (f64, f64, f64) {
    let mut rng = Pcg64::seed_from_u64(2020);
    let (mut lo, mut hi, mut dg) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    for _ in 0..samples {
        let (q, _) = random_state(&mut rng);
        let l = cf.mass_matrix(&q).cholesky().unwrap().l();
        let l_inv = l.try_inverse().unwrap();
        let ratio = (l_inv * rigid.mass_matrix(&q) * l_inv.transpose()).symmetric_eigenvalues();
        lo = lo.min(ratio.min());
        hi = hi.max(ratio.max());
        dg = dg.max((rigid.gravity(&q) - cf.gravity(&q)).amax());
    }
    (lo, hi, dg)
}

/// The ranges ARCHITECTURE.md quotes (tests/docs/check_docs.py reads these lines), checked to
/// their printed digit.
const ARMSTRONG_EIG: [f64; 2] = [0.9917, 1.0083];
const PAPER_EIG: [f64; 2] = [0.9391, 1.0560];

fn same_to_4_digits(measured: [f64; 2], documented: [f64; 2]) -> bool {
    measured
        .iter()
        .zip(documented)
        .all(|(m, d)| format!("{m:.4}") == format!("{d:.4}"))
}

/// Bounds from shared/design/model.md §7 (2000 random q ∈ [−π, π]⁵): case B (calibrated table vs
/// Armstrong constants) eig ∈ [0.992, 1.008], max ΔG 0.076 N·m; case D (joint 1 reversed vs the
/// paper constants) eig ∈ [0.939, 1.056], max ΔG 0.084 N·m.
#[test]
fn rigid_arm_agrees_with_the_closed_form_as_model_md_says() {
    let (lo, hi, dg) = agreement(
        &arm("puma560-5dof-armstrong"),
        &closed_form("armstrong"),
        2000,
    );
    println!("Armstrong: eig(M_cf^-1 M_rb) in [{lo:.4}, {hi:.4}], max |dG| = {dg:.4} N m");
    assert!(lo >= 0.99 && hi <= 1.01, "[{lo}, {hi}]");
    assert!(same_to_4_digits([lo, hi], ARMSTRONG_EIG), "[{lo}, {hi}]");
    assert!(dg <= 0.08, "{dg}");

    let (lo, hi, dg) = agreement(&arm("puma560-5dof-paper"), &closed_form("paper"), 2000);
    println!("paper (joint 1 reversed): eig in [{lo:.4}, {hi:.4}], max |dG| = {dg:.4} N m");
    assert!(lo >= 0.93 && hi <= 1.06, "[{lo}, {hi}]");
    assert!(same_to_4_digits([lo, hi], PAPER_EIG), "[{lo}, {hi}]");
    assert!(dg <= 0.09, "{dg}");
    // Not reversing joint 1 breaks the agreement (model.md case C: [0.680, 1.479]).
    let (lo, hi, _) = agreement(&arm("puma560-5dof-armstrong"), &closed_form("paper"), 500);
    assert!(lo < 0.8 && hi > 1.3, "[{lo}, {hi}]");
}

#[test]
fn free_swing_conserves_energy() {
    let model = arm("puma560-5dof-paper");
    let energy = |s: &ArmState| model.kinetic_energy(&s.q, &s.qd) + model.potential_energy(&s.q);
    let start = ArmState {
        q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
        qd: JointVector::new(1.0, -1.5, 2.0, 1.0, -1.0),
    };
    let mut plant = AnalyticPlant::new(model, PlantLoad::none(), 4, start);
    let e0 = energy(&start);
    let mut drift = 0.0_f64;
    for _ in 0..5000 {
        plant.step(&JointVector::zeros(), 1e-3).unwrap();
        drift = drift.max((energy(&plant.state()) - e0).abs());
    }
    let ke0 = model.kinetic_energy(&start.q, &start.qd);
    println!("RK4 h = 0.25 ms, 5 s: max |E - E0| = {drift:.3e} J (KE0 = {ke0:.3} J)");
    assert!(drift < 1e-8 * ke0, "{drift}");
}

#[test]
fn no_call_allocates() {
    let model = arm("puma560-5dof-paper");
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let qd = JointVector::new(0.3, -0.2, 0.1, 0.05, 0.4);
    let info = allocation_counter::measure(|| {
        std::hint::black_box(model.terms(&q, &qd));
        std::hint::black_box(model.coriolis_matrix(&q, &qd));
        std::hint::black_box(model.inverse_dynamics(&q, &qd, &qd));
        std::hint::black_box(model.potential_energy(&q));
    });
    assert_eq!(info.count_total, 0);
}
