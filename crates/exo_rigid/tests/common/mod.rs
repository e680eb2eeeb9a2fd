//! The Pinocchio goldens (`tests/python/pinocchio_golden.py`), shared by the tests of each arm: the
//! loader, and the comparison of a [`RigidBodyModel`] with one golden case.
//!
//! CI regenerates each golden with Pinocchio into `target/golden/` and points an environment
//! variable at it (`EXO_PINOCCHIO_GOLDEN` for the PUMA, `EXO_PINOCCHIO_GOLDEN_<ARM>` for the
//! others); without the variable the committed copy in `tests/golden/` is used.

#![allow(clippy::unwrap_used, dead_code)]

use std::path::{Path, PathBuf};

use exo_rigid::RigidBodyModel;
use nalgebra::{SMatrix, SVector};
use serde::Deserialize;

#[derive(Deserialize)]
pub struct Golden {
    pub joint_names: Vec<String>,
    pub cases: Vec<Case>,
}

#[derive(Deserialize)]
pub struct Case {
    pub arm: String,
    pub armature: bool,
    pub armature_kg_m2: Vec<f64>,
    pub states: Vec<State>,
}

#[allow(non_snake_case)]
#[derive(Deserialize)]
pub struct State {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub tau_test: Vec<f64>,
    pub M: Vec<Vec<f64>>,
    pub G: Vec<f64>,
    pub Cv: Vec<f64>,
    pub C: Vec<Vec<f64>>,
    pub tau: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// What [`worst_errors`] reports, in its order.
pub const QUANTITIES: [&str; 6] = ["M", "G", "C q̇", "RNEA", "C", "forward dynamics vs ABA"];

pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// The golden `env_var` names, else the committed `tests/golden/<committed>`.
pub fn load(env_var: &str, committed: &str) -> (Golden, PathBuf) {
    let path = std::env::var_os(env_var)
        .map(PathBuf::from)
        .unwrap_or_else(|| repo(&format!("tests/golden/{committed}")));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (serde_json::from_str(&text).unwrap(), path)
}

pub fn vector<const N: usize>(x: &[f64]) -> SVector<f64, N> {
    assert_eq!(x.len(), N, "golden vector length");
    SVector::from_column_slice(x)
}

pub fn matrix<const N: usize>(rows: &[Vec<f64>]) -> SMatrix<f64, N, N> {
    assert_eq!(rows.len(), N, "golden matrix rows");
    SMatrix::from_fn(|i, j| rows[i][j])
}

/// max |ours − theirs| / max |theirs|.
pub fn relative<const R: usize, const C: usize>(
    ours: &SMatrix<f64, R, C>,
    theirs: &SMatrix<f64, R, C>,
) -> f64 {
    (ours - theirs).amax() / theirs.amax().max(f64::MIN_POSITIVE)
}

/// The worst relative difference over the case's states of each of [`QUANTITIES`]; the forward
/// dynamics is `forward(q, v, tau_test)` (the model's own, for Pinocchio's ABA).
pub fn worst_errors<const N: usize>(
    model: &RigidBodyModel<N>,
    case: &Case,
    forward: impl Fn(&SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
) -> [f64; 6] {
    let mut worst = [0.0_f64; 6];
    for s in &case.states {
        let (q, v, a) = (vector::<N>(&s.q), vector::<N>(&s.v), vector::<N>(&s.a));
        let errors = [
            relative(&model.mass_matrix(&q), &matrix(&s.M)),
            relative(&model.gravity(&q), &vector(&s.G)),
            relative(&model.velocity_torque(&q, &v), &vector(&s.Cv)),
            relative(&model.inverse_dynamics(&q, &v, &a), &vector(&s.tau)),
            relative(&model.coriolis_matrix(&q, &v), &matrix(&s.C)),
            relative(&forward(&q, &v, &vector(&s.tau_test)), &vector(&s.qdd)),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    worst
}

/// q̈ = M⁻¹ (τ − C q̇ − G) from the model's CRBA and RNEA, by Cholesky (M is SPD).
pub fn forward_dynamics<const N: usize>(
    model: &RigidBodyModel<N>,
    q: &SVector<f64, N>,
    v: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> SVector<f64, N> {
    let rhs = tau - model.velocity_torque(q, v) - model.gravity(q);
    model.mass_matrix(q).cholesky().unwrap().solve(&rhs)
}

/// Asserts every worst error of [`worst_errors`] within `tol` (`tol_forward` for the forward
/// dynamics, a linear solve), naming the arm and the quantity.
pub fn assert_within(label: &str, worst: &[f64; 6], tol: f64, tol_forward: f64) {
    println!(
        "{label}: M {:.1e}, G {:.1e}, C q̇ {:.1e}, RNEA {:.1e}, C {:.1e}, ABA {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
    for (i, (w, name)) in worst.iter().zip(QUANTITIES).enumerate() {
        let t = if i == 5 { tol_forward } else { tol };
        assert!(
            *w <= t,
            "{label}: {name} differs by {w:e} (relative), more than {t:e}"
        );
    }
}

/// ∂M/∂q_k by a 5-point central difference.
fn dmass_dq<const N: usize>(
    model: &RigidBodyModel<N>,
    q: &SVector<f64, N>,
    k: usize,
) -> SMatrix<f64, N, N> {
    let h = 1e-3;
    let at = |d: f64| {
        let mut qq = *q;
        qq[k] += d;
        model.mass_matrix(&qq)
    };
    (at(-2.0 * h) - at(-h) * 8.0 + at(h) * 8.0 - at(2.0 * h)) / (12.0 * h)
}

/// The model's C against the Christoffel symbols of finite-difference ∂M/∂q, and the defect of
/// skew-symmetry of Ṁ − 2C, both as max |·| / (max |M| max |q̇|). Finite differences limit both to
/// ~1e-10.
pub fn christoffel_and_skew_defects<const N: usize>(
    model: &RigidBodyModel<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> (f64, f64) {
    let c = model.coriolis_matrix(q, qd);
    let dm: Vec<SMatrix<f64, N, N>> = (0..N).map(|k| dmass_dq(model, q, k)).collect();
    let christoffel = SMatrix::<f64, N, N>::from_fn(|i, j| {
        (0..N)
            .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
            .sum()
    });
    let mdot: SMatrix<f64, N, N> = (0..N).map(|k| dm[k] * qd[k]).sum();
    let n = mdot - c * 2.0;
    let scale = model.mass_matrix(q).amax() * qd.amax();
    (
        (c - christoffel).amax() / scale,
        (n + n.transpose()).amax() / scale,
    )
}

/// No dynamics call of the model allocates.
pub fn assert_no_allocation<const N: usize>(
    model: &RigidBodyModel<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(model.mass_matrix(q));
        std::hint::black_box(model.coriolis_matrix(q, qd));
        std::hint::black_box(model.inverse_dynamics(q, qd, qd));
        std::hint::black_box(model.gravity(q));
        std::hint::black_box(model.potential_energy(q));
    });
    assert_eq!(info.count_total, 0);
}
