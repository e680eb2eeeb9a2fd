//! The per-joint keys of `[reference]`, `[disturbance]` and `[interaction]`: refused at parse
//! time with the key, the length and N when a list has another length; absent, the loads are the
//! one-number formulas of section 4.1 bit for bit; given, each joint follows its own closed form.

#![allow(clippy::unwrap_used)]

mod common;

use common::scenario_41_with;
use exo_model::JointVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Every new per-joint key, as a list of 3 entries for the 5-joint arm.
const PER_JOINT_KEYS: [(&str, &str); 7] = [
    ("reference", "amplitude_rad"),
    ("reference", "offset_rad"),
    ("reference", "phase_rad"),
    ("disturbance", "angular_frequency_rad_per_s"),
    ("disturbance", "phase_rad"),
    ("interaction", "stiffness_nm_per_rad"),
    ("interaction", "damping_nm_s_per_rad"),
];

#[test]
fn a_per_joint_list_of_another_length_names_the_key_the_length_and_n() {
    for (table, key) in PER_JOINT_KEYS {
        // `phase_rad` replaces `phase_step_rad`, which 4.1 gives.
        let drop_step = if (table, key) == ("reference", "phase_rad") {
            "phase_step_rad = 0.1\n"
        } else {
            ""
        };
        let e = scenario_41_with(&format!("[{table}]\n{key} = [1.0, 2.0, 3.0]\n{drop_step}"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("`{table}.{key}`"))
                && e.contains("has 3 entries, the arm has 5 joints"),
            "{table}.{key}: {e}"
        );
    }
}

#[test]
fn both_phase_keys_of_the_reference_are_refused() {
    let e = scenario_41_with("[reference]\nphase_rad = [0.0, 0.1, 0.2, 0.3, 0.4]\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("reference") && e.contains("`phase_step_rad` and `phase_rad` both given"),
        "{e}"
    );
}

/// Section 4.1's loads as they were computed before the per-joint keys, written out:
/// x_d,i = o + A sin(ωt + iφ) by the joint-by-joint rotation, τ_d = A_d sin(ω_d t),
/// τ_h = k_s (q − x_d) + k_d (q̇ − ẋ_d).
fn one_number_load(t: f64, q: &JointVector, qd: &JointVector) -> JointVector {
    let (a, w, phi, offset) = (1.0, 1.0, 0.6283185307179586_f64, 0.0);
    let (mut s, mut c) = libm::sincos(w * t);
    let (sp, cp) = libm::sincos(phi);
    let (mut xd, mut xd_dot) = (JointVector::zeros(), JointVector::zeros());
    for i in 0..5 {
        (s, c) = (s * cp + c * sp, c * cp - s * sp);
        xd[i] = offset + a * s;
        xd_dot[i] = a * w * c;
    }
    let tau_d = JointVector::repeat(0.5) * libm::sin(1.0 * t);
    tau_d + ((q - xd) * 50.0 + (qd - xd_dot) * 9.47)
}

fn bits(v: &JointVector) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn without_per_joint_keys_the_loads_are_the_one_number_formulas_bit_for_bit() {
    let sc = scenario_41_with("").unwrap();
    // The same values written as lists of equal entries: the per-joint arithmetic gives the
    // same bits too.
    let listed = scenario_41_with(
        "[disturbance]\nangular_frequency_rad_per_s = [1.0, 1.0, 1.0, 1.0, 1.0]\n\
         [interaction]\nstiffness_nm_per_rad = [50.0, 50.0, 50.0, 50.0, 50.0]\n\
         damping_nm_s_per_rad = [9.47, 9.47, 9.47, 9.47, 9.47]\n\
         [reference]\namplitude_rad = [1.0, 1.0, 1.0, 1.0, 1.0]\n\
         offset_rad = [0.0, 0.0, 0.0, 0.0, 0.0]\n",
    )
    .unwrap();
    assert!(listed.reference.parameters().is_none());
    let mut rng = Pcg64::seed_from_u64(26);
    for k in 0..500 {
        let t = if k == 0 {
            0.0
        } else {
            rng.random_range(0.0..20.0)
        };
        let q = JointVector::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let qd = JointVector::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let expected = bits(&one_number_load(t, &q, &qd));
        assert_eq!(
            bits(&sc.plant_load().torque(t, &q, &qd)),
            expected,
            "t = {t}"
        );
        assert_eq!(
            bits(&listed.plant_load().torque(t, &q, &qd)),
            expected,
            "t = {t}"
        );
    }
}

#[test]
fn per_joint_loads_follow_each_joints_closed_form() {
    let sc = scenario_41_with(
        "[disturbance]\namplitude_nm = [0.5, 1.0, 0.0, 2.0, 0.1]\n\
         angular_frequency_rad_per_s = [1.0, 2.0, 3.0, 0.5, 7.0]\n\
         phase_rad = [0.0, 1.0, 2.0, -1.0, 0.3]\n\
         [interaction]\nstiffness_nm_per_rad = [50.0, 0.0, 10.0, 5.0, 1.0]\n\
         damping_nm_s_per_rad = 2.0\n\
         [reference]\namplitude_rad = [1.0, 0.5, 0.2, 0.0, 2.0]\n\
         offset_rad = [0.0, -1.5, 0.3, 1.0, 0.0]\n",
    )
    .unwrap();
    let (a_d, w_d, psi) = (
        [0.5, 1.0, 0.0, 2.0, 0.1],
        [1.0, 2.0, 3.0, 0.5, 7.0],
        [0.0, 1.0, 2.0, -1.0, 0.3],
    );
    let (ks, kd) = ([50.0, 0.0, 10.0, 5.0, 1.0], 2.0);
    let (a_r, o_r) = ([1.0, 0.5, 0.2, 0.0, 2.0], [0.0, -1.5, 0.3, 1.0, 0.0]);
    let phi = std::f64::consts::PI / 5.0;
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..200 {
        let t = rng.random_range(0.0..20.0);
        let q = JointVector::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let qd = JointVector::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let tau = sc.plant_load().torque(t, &q, &qd);
        for i in 0..5 {
            let angle = t + (i + 1) as f64 * phi;
            let (xd, xd_dot) = (o_r[i] + a_r[i] * angle.sin(), a_r[i] * angle.cos());
            let expected =
                a_d[i] * (w_d[i] * t + psi[i]).sin() + ks[i] * (q[i] - xd) + kd * (qd[i] - xd_dot);
            assert!(
                (tau[i] - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "joint {i} at t = {t}: {} vs {expected}",
                tau[i]
            );
        }
    }
}
