//! The rigid-body dynamics against Pinocchio 4.1 (an independent implementation), through the golden
//! file that `tests/python/pinocchio_golden.py` writes from the same URDF and arm files.
//!
//! CI regenerates the file with Pinocchio and points `EXO_PINOCCHIO_GOLDEN` at it; without the
//! variable the committed `tests/golden/pinocchio-puma560-5dof.json` is used.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use exo_model::{forward_dynamics, JointMatrix, JointVector};
use exo_rigid::{ArmDescription, RigidBodyModel};
use serde::Deserialize;

#[derive(Deserialize)]
struct Golden {
    joint_names: Vec<String>,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    arm: String,
    armature: bool,
    armature_kg_m2: Vec<f64>,
    states: Vec<State>,
}

#[allow(non_snake_case)]
#[derive(Deserialize)]
struct State {
    q: [f64; 5],
    v: [f64; 5],
    a: [f64; 5],
    tau_test: [f64; 5],
    M: [[f64; 5]; 5],
    G: [f64; 5],
    Cv: [f64; 5],
    C: [[f64; 5]; 5],
    tau: [f64; 5],
    qdd: [f64; 5],
}

/// The agreement ARCHITECTURE.md and README.md quote (tests/docs/check_docs.py reads this line),
/// asserted for M, G, C q̇, RNEA and C.
const DOCUMENTED_REL_AGREEMENT: f64 = 1e-13;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn golden() -> (Golden, PathBuf) {
    let path = std::env::var_os("EXO_PINOCCHIO_GOLDEN")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo("tests/golden/pinocchio-puma560-5dof.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (serde_json::from_str(&text).unwrap(), path)
}

fn matrix(rows: &[[f64; 5]; 5]) -> JointMatrix {
    JointMatrix::from_fn(|i, j| rows[i][j])
}

/// max |ours − theirs| / max |theirs|.
fn relative<const R: usize, const C: usize>(
    ours: &nalgebra::SMatrix<f64, R, C>,
    theirs: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (ours - theirs).amax() / theirs.amax().max(f64::MIN_POSITIVE)
}

#[test]
fn crba_rnea_gravity_and_coriolis_agree_with_pinocchio() {
    let (golden, path) = golden();
    println!("golden: {}", path.display());
    assert_eq!(
        golden.joint_names,
        ["joint1", "joint2", "joint3", "joint4", "joint5"]
    );
    assert_eq!(golden.cases.len(), 4, "two arms, with and without armature");
    for case in &golden.cases {
        let desc = ArmDescription::load(&repo(&format!("models/arms/{}.toml", case.arm))).unwrap();
        let mut model = RigidBodyModel::<5>::new(&desc).unwrap();
        if !case.armature {
            model = model.without_armature();
        }
        assert_eq!(
            model.armature().as_slice(),
            case.armature_kg_m2.as_slice(),
            "{}",
            case.arm
        );
        assert!(case.states.len() >= 20);
        let mut worst = [0.0_f64; 6];
        for s in &case.states {
            let (q, v, a) = (
                JointVector::from(s.q),
                JointVector::from(s.v),
                JointVector::from(s.a),
            );
            let m = model.mass_matrix(&q);
            worst[0] = worst[0].max(relative(&m, &matrix(&s.M)));
            worst[1] = worst[1].max(relative(&model.gravity(&q), &JointVector::from(s.G)));
            worst[2] = worst[2].max(relative(
                &model.velocity_torque(&q, &v),
                &JointVector::from(s.Cv),
            ));
            worst[3] = worst[3].max(relative(
                &model.inverse_dynamics(&q, &v, &a),
                &JointVector::from(s.tau),
            ));
            worst[4] = worst[4].max(relative(&model.coriolis_matrix(&q, &v), &matrix(&s.C)));
            let qdd = forward_dynamics(&model, &q, &v, &JointVector::from(s.tau_test)).unwrap();
            worst[5] = worst[5].max(relative(&qdd, &JointVector::from(s.qdd)));
        }
        println!(
            "{} armature={}: M {:.1e}, G {:.1e}, C q̇ {:.1e}, RNEA {:.1e}, C {:.1e}, ABA {:.1e}",
            case.arm, case.armature, worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
        );
        let names = ["M", "G", "C q̇", "RNEA", "C", "forward dynamics vs ABA"];
        for (w, name) in worst.iter().zip(names) {
            // ABA goes through a solve with cond(M) ~ 40 (~1e3 without armature): looser.
            let tol = if name.starts_with("forward") {
                1e-10
            } else {
                DOCUMENTED_REL_AGREEMENT
            };
            assert!(
                *w <= tol,
                "{} armature={}: {name} differs by {w:e} (relative)",
                case.arm,
                case.armature
            );
        }
    }
}
