//! The 7-joint example arm `models/arms/panda.toml` (Franka Emika Panda, the link parameters of
//! Gaz et al., IEEE RA-L 2019) against independent truth: Pinocchio's golden
//! (`tests/golden/pinocchio-panda.json`, `EXO_PINOCCHIO_GOLDEN_PANDA` in CI), the authors' own
//! closed-form gravity vector, Franka's published zero pose, and the invariants (M symmetric
//! positive definite, Ṁ − 2C skew, G = ∂V/∂q).

#![allow(clippy::unwrap_used)]

mod common;

use exo_rigid::{ArmDescription, RigidBodyModel};
use nalgebra::{SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

type V7 = SVector<f64, 7>;

/// Franka's joint position limits (rad), as in the URDF.
const LOWER: [f64; 7] = [
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
];
const UPPER: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];

fn arm() -> ArmDescription {
    ArmDescription::load(&common::repo("models/arms/panda.toml")).unwrap()
}

fn model() -> RigidBodyModel<7> {
    RigidBodyModel::new(&arm()).unwrap()
}

fn random_q(rng: &mut Pcg64) -> V7 {
    V7::from_fn(|i, _| rng.random_range(LOWER[i]..UPPER[i]))
}

#[test]
fn loads_seven_joints_with_the_published_masses_and_zero_pose() {
    let arm = arm();
    let names: Vec<&str> = arm.joint_names().collect();
    let expected: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(names, expected);
    // DynPars2VREP.m's m, summed: 16.062132 kg; the flange (panda_link8) is massless and welded.
    let total: f64 = arm.bodies.iter().map(|b| b.inertia.mass_kg).sum();
    assert!((total - 16.062132).abs() < 1e-12, "{total}");
    assert!(arm.bodies.iter().all(|b| b.armature == 0.0));
    assert_eq!(arm.links.last().unwrap().link, "panda_link8");
    assert_eq!(arm.links.last().unwrap().body, Some(6));
    // Franka's zero pose: the flange 0.088 m forward, 0.333 + 0.316 + 0.384 − 0.107 = 0.926 m up,
    // pointing down.
    let model = RigidBodyModel::<7>::new(&arm).unwrap();
    let poses = arm.link_poses(&model.body_poses(&V7::zeros())).unwrap();
    let flange = poses.last().unwrap();
    assert!((flange.translation.vector - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-12);
    assert!((flange.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
}

#[test]
fn crba_rnea_gravity_and_coriolis_agree_with_pinocchio() {
    let (golden, path) = common::load("EXO_PINOCCHIO_GOLDEN_PANDA", "pinocchio-panda.json");
    println!("golden: {}", path.display());
    let model = model();
    assert_eq!(golden.joint_names, arm().joint_names().collect::<Vec<_>>());
    assert_eq!(golden.cases.len(), 1);
    let case = &golden.cases[0];
    assert_eq!(case.arm, "panda");
    assert_eq!(case.armature_kg_m2, [0.0; 7]);
    assert!(case.states.len() >= 20);
    let worst = common::worst_errors(&model, case, |q, v, tau| {
        common::forward_dynamics(&model, q, v, tau)
    });
    // Without armature the wrist makes cond(M) ~ 1e3: the solve loses that much more.
    common::assert_within("panda", &worst, 1e-13, 1e-10);
}

/// The authors' gravity vector: cpp/panda_dyn_model_example/src/GravityVector.cpp of
/// marcocognetti/FrankaEmikaPandaDynModel (commit 3e33f5b), its closed-form expressions evaluated at
/// three configurations (in Python, outside this repository; the expressions are not copied here).
/// Their code's coefficients are not exactly the published feasible parameters that panda.urdf
/// carries: over 5000 random configurations within the joint limits the two differ by at most
/// 0.22 N·m (|G| up to 50 N·m). A frame or sign error in the URDF would show as newton-metres.
const AUTHORS_GRAVITY: [([f64; 7], [f64; 7]); 3] = [
    (
        [0.0; 7],
        [
            0.0,
            -3.4819126374097307,
            0.0,
            -3.2060709146455815,
            0.0,
            1.6858781446913744,
            0.0,
        ],
    ),
    (
        // Franka's "ready" pose.
        [
            0.0,
            -std::f64::consts::FRAC_PI_4,
            0.0,
            -3.0 * std::f64::consts::FRAC_PI_4,
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_4,
        ],
        [
            0.0,
            -1.7387568372173934,
            -0.6682579274440589,
            18.52397994004719,
            0.7158143236433727,
            1.6713679315295404,
            1.2191313455148116e-18,
        ],
    ),
    (
        [0.3, 0.5, -0.4, -1.8, 0.6, 1.9, -0.7],
        [
            0.0,
            -36.354488134605305,
            -4.481355390285515,
            17.370757991749386,
            0.5789220616136138,
            1.2496096586965602,
            -0.027366172251188366,
        ],
    ),
];

#[test]
fn gravity_agrees_with_the_authors_closed_form() {
    let model = model();
    let mut worst = 0.0_f64;
    for (q, theirs) in AUTHORS_GRAVITY {
        let (q, theirs) = (V7::from(q), V7::from(theirs));
        let diff = (model.gravity(&q) - theirs).amax();
        println!("q = {:?}: |G - G_authors| = {diff:.3} N m", q.as_slice());
        worst = worst.max(diff);
    }
    // Measured at these three: 0.082 N·m (joint 5, ready pose).
    assert!(worst <= 0.1, "{worst}");
    // Not vacuous: the configurations load the shoulder and elbow.
    assert!(AUTHORS_GRAVITY[2].1[1].abs() > 30.0 && AUTHORS_GRAVITY[1].1[3].abs() > 15.0);
}

#[test]
fn invariants_hold_within_the_joint_limits() {
    let model = model();
    let mut rng = Pcg64::seed_from_u64(7);
    let (mut smallest, mut largest) = (f64::INFINITY, 0.0_f64);
    let (mut skew, mut christoffel, mut gradient) = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..200 {
        let q = random_q(&mut rng);
        let qd = V7::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let m = model.mass_matrix(&q);
        assert_eq!(m, m.transpose());
        let eig = m.symmetric_eigenvalues();
        smallest = smallest.min(eig.min());
        largest = largest.max(eig.max());
        let (c, n) = common::christoffel_and_skew_defects(&model, &q, &qd);
        christoffel = christoffel.max(c);
        skew = skew.max(n);
        let h = 1e-5;
        let grad = V7::from_fn(|k, _| {
            let (mut up, mut down) = (q, q);
            up[k] += h;
            down[k] -= h;
            (model.potential_energy(&up) - model.potential_energy(&down)) / (2.0 * h)
        });
        gradient = gradient.max((grad - model.gravity(&q)).amax());
    }
    println!(
        "eig(M) in [{smallest:.2e}, {largest:.3}] kg m^2; skew {skew:.1e}, C vs Christoffel {christoffel:.1e}, |dV/dq - G| {gradient:.1e} N m"
    );
    assert!(smallest > 0.0);
    // Finite differences limit these to ~1e-10.
    assert!(skew < 1e-8, "{skew}");
    assert!(christoffel < 1e-8, "{christoffel}");
    assert!(gradient < 1e-7, "{gradient}");
}

#[test]
fn no_call_allocates() {
    let q = V7::from_fn(|i, _| 0.5 * (LOWER[i] + UPPER[i]));
    common::assert_no_allocation(&model(), &q, &V7::from_element(0.3));
}

/// The paper's gains (Table 1, section 4.1's FTDO) as the 4.1 scenario states them.
fn paper_gains() -> (exo_control::NtsmcGains, exo_control::FtdoGains) {
    let path = common::repo("models/scenarios/4.1-fixed-time-tracking.toml");
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let controller = table["controller"].clone().try_into().unwrap();
    let observer = table["observer"]["fixed_time"].clone().try_into().unwrap();
    (controller, observer)
}

/// The paper's FTDO gains cannot follow the paper's 0.5 N·m disturbance on the Panda: already at
/// Franka's ready pose ω ‖M⁻¹ A‖ is far above g / 4, and the bound refuses them naming g and the
/// rule; the gains docs/own-arm.md proposes pass, with the NTSMC bounds the paper prints.
#[test]
fn paper_observer_gains_are_refused_on_the_panda_by_rule() {
    use exo_control::{ControlError, FixedTimeBounds, FtdoGains};
    let (controller, observer) = paper_gains();
    let ready = V7::from(AUTHORS_GRAVITY[1].0);
    let m = model().mass_matrix(&ready);
    // τ_d = 0.5 sin t on every joint: ḋ ∋ −cos t M⁻¹ A.
    let rate = m.cholesky().unwrap().solve(&V7::from_element(0.5)).norm();
    println!(
        "ready pose: |M^-1 A| = {rate:.1} rad/s^3 (paper: g = {})",
        observer.g
    );
    assert!(4.0 * rate > observer.g);
    match FixedTimeBounds::compute(&controller, &observer, rate, 7) {
        Err(ControlError::InvalidGain { field, rule, .. }) => {
            assert_eq!(field, "g");
            assert!(rule.contains("g > 4 L"), "{rule}");
        }
        other => panic!("expected g > 4 L to refuse the paper's gains, got {other:?}"),
    }
    // docs/own-arm.md's Panda proposal, from the data the page prints.
    let figures: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(common::repo("docs/own-arm/gain-figures.json")).unwrap(),
    )
    .unwrap();
    let panda = figures["arms"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == "panda")
        .unwrap();
    let l = panda["gains"]["proposed"]["disturbance_rate_bound"]
        .as_f64()
        .unwrap();
    let proposed: FtdoGains =
        serde_json::from_value(panda["gains"]["proposed"]["ftdo"].clone()).unwrap();
    // Its L covers 1.5 × the grid's maximum rate, so 1.5 × this one configuration's too.
    assert!(l >= 1.5 * rate, "{l} vs {rate}");
    let b = FixedTimeBounds::compute(&controller, &proposed, l, 7).unwrap();
    println!(
        "proposed: T_o {:.3} s, T_r {:.3} s, T_s {:.3} s, T {:.3} s",
        b.t_observer, b.t_reach, b.t_sliding, b.t_total_eq48
    );
    // T_r and T_s are the paper's 3.109 s and 3.107 s whatever the arm.
    assert_eq!(
        format!("{:.3} {:.3}", b.t_reach, b.t_sliding),
        "3.109 3.107"
    );
}
