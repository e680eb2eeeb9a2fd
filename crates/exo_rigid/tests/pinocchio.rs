//! The rigid-body dynamics against Pinocchio 4.1 (an independent implementation), through the golden
//! file that `tests/python/pinocchio_golden.py` writes from the same URDF and arm files.
//!
//! CI regenerates the file with Pinocchio and points `EXO_PINOCCHIO_GOLDEN` at it; without the
//! variable the committed `tests/golden/pinocchio-puma560-5dof.json` is used.

#![allow(clippy::unwrap_used)]

mod common;

use exo_model::forward_dynamics;
use exo_rigid::{ArmDescription, RigidBodyModel};

/// The agreement ARCHITECTURE.md and README.md quote (tests/docs/check_docs.py reads this line),
/// asserted for M, G, C q̇, RNEA and C.
const DOCUMENTED_REL_AGREEMENT: f64 = 1e-13;

#[test]
fn crba_rnea_gravity_and_coriolis_agree_with_pinocchio() {
    let (golden, path) = common::load("EXO_PINOCCHIO_GOLDEN", "pinocchio-puma560-5dof.json");
    println!("golden: {}", path.display());
    assert_eq!(
        golden.joint_names,
        ["joint1", "joint2", "joint3", "joint4", "joint5"]
    );
    assert_eq!(golden.cases.len(), 4, "two arms, with and without armature");
    for case in &golden.cases {
        let desc =
            ArmDescription::load(&common::repo(&format!("models/arms/{}.toml", case.arm))).unwrap();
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
        let worst = common::worst_errors(&model, case, |q, v, tau| {
            forward_dynamics(&model, q, v, tau).unwrap()
        });
        // ABA goes through a solve with cond(M) ~ 40 (~1e3 without armature): looser.
        common::assert_within(
            &format!("{} armature={}", case.arm, case.armature),
            &worst,
            DOCUMENTED_REL_AGREEMENT,
            1e-10,
        );
    }
}
