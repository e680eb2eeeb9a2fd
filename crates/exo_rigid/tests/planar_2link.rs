//! The example arm `models/arms/planar-2link.toml` against the textbook closed form of the planar
//! elbow manipulator: Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control* (Wiley, 2006),
//! section 7.4.2, written out below with the link data of the URDF. Also the invariants the
//! controller's proof leans on, on this arm: M symmetric positive definite, Ṁ − 2C skew-symmetric,
//! and the energy balance dE/dt = q̇ᵀτ along a simulated motion; and Pinocchio's golden
//! (`tests/golden/pinocchio-planar-2link.json`, `EXO_PINOCCHIO_GOLDEN_PLANAR_2LINK` in CI).

#![allow(clippy::unwrap_used)]

mod common;

use exo_rigid::{ArmDescription, RigidBodyModel};
use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

type V2 = SVector<f64, 2>;
type M2 = SMatrix<f64, 2, 2>;

/// The link data of `models/arms/planar-2link.urdf` (its header table): masses (kg), length of
/// link 1 (m), COM distances along the links (m), inertias about the COM normal to the plane
/// (kg·m²), and g (m/s²).
const M: [f64; 2] = [2.0, 1.0];
const L1: f64 = 1.0;
const LC: [f64; 2] = [0.5, 0.4];
const I: [f64; 2] = [0.2, 0.05];
const G: f64 = 9.81;

/// Every closed-form quantity agrees with the rigid-body model to this (absolute; |M| ≤ 3.2 kg·m²,
/// |G| ≤ 23.6 N·m, so it is ~1e-13 relative).
const TOL: f64 = 1e-12;

fn model() -> RigidBodyModel<2> {
    let path = common::repo("models/arms/planar-2link.toml");
    RigidBodyModel::new(&ArmDescription::load(&path).unwrap()).unwrap()
}

/// Spong et al. eq. for the planar elbow: d11, d12 = d21, d22.
fn mass(q: &V2) -> M2 {
    let c2 = q[1].cos();
    let d11 = M[0] * LC[0].powi(2)
        + M[1] * (L1 * L1 + LC[1].powi(2) + 2.0 * L1 * LC[1] * c2)
        + I[0]
        + I[1];
    let d12 = M[1] * (LC[1].powi(2) + L1 * LC[1] * c2) + I[1];
    let d22 = M[1] * LC[1].powi(2) + I[1];
    M2::new(d11, d12, d12, d22)
}

/// h = −m2 l1 lc2 sin q2; the Christoffel symbols c121 = c211 = c221 = h, c112 = −h, the rest 0,
/// so c_kj = Σ_i c_ijk q̇_i gives C = [[h q̇2, h (q̇1 + q̇2)], [−h q̇1, 0]].
fn coriolis(q: &V2, qd: &V2) -> M2 {
    let h = -M[1] * L1 * LC[1] * q[1].sin();
    M2::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0)
}

/// G = ∂V/∂q with V = g (m1 lc1 sin q1 + m2 (l1 sin q1 + lc2 sin(q1 + q2))).
fn gravity(q: &V2) -> V2 {
    let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
    V2::new(
        (M[0] * LC[0] + M[1] * L1) * G * c1 + M[1] * LC[1] * G * c12,
        M[1] * LC[1] * G * c12,
    )
}

fn potential(q: &V2) -> f64 {
    G * (M[0] * LC[0] * q[0].sin() + M[1] * (L1 * q[0].sin() + LC[1] * (q[0] + q[1]).sin()))
}

/// Ṁ = ∂M/∂q2 q̇2 by hand: d11' = 2 h q̇2, d12' = h q̇2, d22' = 0.
fn mass_rate(q: &V2, qd: &V2) -> M2 {
    let h = -M[1] * L1 * LC[1] * q[1].sin();
    M2::new(2.0 * h * qd[1], h * qd[1], h * qd[1], 0.0)
}

fn random_state(rng: &mut Pcg64) -> (V2, V2, V2) {
    let pi = std::f64::consts::PI;
    let q = V2::from_fn(|_, _| rng.random_range(-pi..pi));
    let qd = V2::from_fn(|_, _| rng.random_range(-4.0..4.0));
    let qdd = V2::from_fn(|_, _| rng.random_range(-10.0..10.0));
    (q, qd, qdd)
}

#[test]
fn urdf_model_equals_the_textbook_closed_form() {
    let model = model();
    let mut rng = Pcg64::seed_from_u64(26);
    let mut worst = [0.0_f64; 6];
    for _ in 0..2000 {
        let (q, qd, qdd) = random_state(&mut rng);
        let (m, c, g) = (mass(&q), coriolis(&q, &qd), gravity(&q));
        worst[0] = worst[0].max((model.mass_matrix(&q) - m).amax());
        worst[1] = worst[1].max((model.coriolis_matrix(&q, &qd) - c).amax());
        worst[2] = worst[2].max((model.gravity(&q) - g).amax());
        worst[3] = worst[3].max((model.velocity_torque(&q, &qd) - c * qd).amax());
        let tau = m * qdd + c * qd + g;
        worst[4] = worst[4].max((model.inverse_dynamics(&q, &qd, &qdd) - tau).amax());
        worst[5] = worst[5].max((model.potential_energy(&q) - potential(&q)).abs());
    }
    println!(
        "2000 states: |dM| {:.1e}, |dC| {:.1e}, |dG| {:.1e}, |dC qd| {:.1e}, |dRNEA| {:.1e}, |dV| {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
    let names = ["M", "C", "G", "C q̇", "RNEA", "V"];
    for (w, name) in worst.iter().zip(names) {
        assert!(*w <= TOL, "{name} differs from the closed form by {w:e}");
    }
    // Not vacuous: the closed form moves with q2 and q1, and C is not symmetric.
    let q = V2::new(0.3, 1.1);
    assert!((mass(&q) - mass(&V2::new(0.3, 0.0))).amax() > 0.4);
    assert!((gravity(&q) - gravity(&V2::new(1.3, 1.1))).amax() > 5.0);
}

#[test]
fn mass_matrix_is_spd_and_mdot_minus_2c_is_skew() {
    let model = model();
    let mut rng = Pcg64::seed_from_u64(27);
    let (mut smallest, mut skew, mut rate) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    for _ in 0..2000 {
        let (q, qd, _) = random_state(&mut rng);
        let m = model.mass_matrix(&q);
        assert_eq!(m, m.transpose(), "M symmetric at q = {q}");
        smallest = smallest.min(m.symmetric_eigenvalues().min());
        let n = mass_rate(&q, &qd) - model.coriolis_matrix(&q, &qd) * 2.0;
        skew = skew.max((n + n.transpose()).amax());
        // The hand-written Ṁ is itself checked: a central difference of the model's M along q̇.
        let step = 1e-6;
        let fd = (model.mass_matrix(&(q + qd * step)) - model.mass_matrix(&(q - qd * step)))
            / (2.0 * step);
        rate = rate.max((fd - mass_rate(&q, &qd)).amax());
    }
    // det M = d11 d22 − d12² is smallest at cos q2 = ±1; its eigenvalues stay away from zero.
    println!("min eig(M) {smallest:.4} kg m^2, |N + N^T| {skew:.1e}, |dM/dt - FD| {rate:.1e}");
    assert!(smallest > 0.05, "{smallest}");
    assert!(skew <= TOL, "{skew}");
    assert!(rate < 1e-8, "{rate}");
}

/// RK4 on (q, q̇, W) with W' = q̇ᵀτ, the work done by the joint torques: the worst
/// |E − E0 − W| over the run, and the largest |W|.
fn simulate(
    model: &RigidBodyModel<2>,
    torque: impl Fn(f64) -> V2,
    steps: usize,
    h: f64,
) -> (f64, f64) {
    type S = SVector<f64, 5>;
    let f = |t: f64, s: &S| -> S {
        let (q, qd) = (V2::new(s[0], s[1]), V2::new(s[2], s[3]));
        let tau = torque(t);
        let rhs = tau - model.velocity_torque(&q, &qd) - model.gravity(&q);
        let qdd = model.mass_matrix(&q).cholesky().unwrap().solve(&rhs);
        S::new(qd[0], qd[1], qdd[0], qdd[1], qd.dot(&tau))
    };
    let energy = |s: &S| {
        let (q, qd) = (V2::new(s[0], s[1]), V2::new(s[2], s[3]));
        model.kinetic_energy(&q, &qd) + model.potential_energy(&q)
    };
    let mut s = S::new(0.4, -0.7, 1.5, -2.0, 0.0);
    let e0 = energy(&s);
    let (mut worst, mut work) = (0.0_f64, 0.0_f64);
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = f(t, &s);
        let k2 = f(t + h / 2.0, &(s + k1 * (h / 2.0)));
        let k3 = f(t + h / 2.0, &(s + k2 * (h / 2.0)));
        let k4 = f(t + h, &(s + k3 * h));
        s += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        worst = worst.max((energy(&s) - e0 - s[4]).abs());
        work = work.max(s[4].abs());
    }
    (worst, work)
}

#[test]
fn energy_changes_by_the_work_of_the_joint_torques() {
    let model = model();
    let (free, _) = simulate(&model, |_| V2::zeros(), 20_000, 2.5e-4);
    let (driven, work) = simulate(
        &model,
        |t| V2::new(15.0 * (2.0 * t).sin(), -4.0 * (3.0 * t).cos()),
        20_000,
        2.5e-4,
    );
    println!(
        "RK4 h = 0.25 ms, 5 s: max |E - E0 - W| free {free:.2e} J, driven {driven:.2e} J (max |W| {work:.2} J)"
    );
    assert!(free < 1e-9, "{free}");
    assert!(driven < 1e-9 * work, "{driven}");
    // Not vacuous: the torques do joules of work, so leaving W out would fail by far.
    assert!(work > 1.0, "{work}");
}

#[test]
fn no_call_allocates() {
    common::assert_no_allocation(&model(), &V2::new(0.1, 0.2), &V2::new(0.3, -0.4));
}

#[test]
fn urdf_model_agrees_with_pinocchio() {
    let (golden, path) = common::load(
        "EXO_PINOCCHIO_GOLDEN_PLANAR_2LINK",
        "pinocchio-planar-2link.json",
    );
    println!("golden: {}", path.display());
    assert_eq!(golden.joint_names, ["joint1", "joint2"]);
    assert_eq!(golden.cases.len(), 1);
    let case = &golden.cases[0];
    assert_eq!(case.arm, "planar-2link");
    assert!(case.states.len() >= 20);
    let model = model();
    let worst = common::worst_errors(&model, case, |q, v, tau| {
        common::forward_dynamics(&model, q, v, tau)
    });
    // Relative to each state's largest component: where C q̇ nearly vanishes (7e-3 N·m at one
    // state) both codes carry ~1.5e-15 N·m of rounding, 2e-13 of it; hence 1e-12, not 1e-13.
    common::assert_within("planar-2link", &worst, 1e-12, 1e-12);
    // Pinocchio's M equals the closed form too: the three agree with each other.
    for s in &case.states {
        let q = common::vector::<2>(&s.q);
        assert!((mass(&q) - common::matrix::<2>(&s.M)).amax() <= TOL);
        assert!((gravity(&q) - common::vector::<2>(&s.G)).amax() <= TOL);
    }
}
