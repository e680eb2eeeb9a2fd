//! The start of the Rapier bench (`benches/rapier.rs`) and of `examples/step_rapier.rs`, which
//! profiles what the bench times, written once so that the two stay the same.

use exo_model::{ArmState, JointVector};
use exo_rigid::{ArmDescription, RigidBodyModel};

/// The paper arm, its start state q = (0.1, 0.2, 0.3, 0.4, 0.5) rad, q̇ = (0.3, −0.2, 0.1, 0.05,
/// 0.4) rad/s, and the gravity-holding torque G(q₀) (N·m): the arm drifts slowly from there.
pub fn paper_arm_start() -> (ArmDescription, ArmState, JointVector) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/arms/puma560-5dof-paper.toml");
    let desc = ArmDescription::load(&path).unwrap();
    let initial = ArmState {
        q: JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5),
        qd: JointVector::new(0.3, -0.2, 0.1, 0.05, 0.4),
    };
    let model = RigidBodyModel::<5>::new(&desc).unwrap();
    let tau = exo_model::ArmDynamics::gravity(&model, &initial.q);
    (desc, initial, tau)
}
