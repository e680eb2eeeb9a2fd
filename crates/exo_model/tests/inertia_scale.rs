//! Scaling the inertia constants scales M(q) and C(q, q̇) q̇ and leaves G(q): the model is linear
//! in Table A1.

#![allow(clippy::unwrap_used)]

use exo_model::{ArmDynamics, ClosedFormArm, JointVector, ModelVariant, PaperConstants};

#[test]
fn inertia_scaling_scales_mass_and_velocity_terms_only() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/constants/paper.toml"
    ))
    .unwrap();
    let c = PaperConstants::from_toml_str(&text).unwrap();
    let scaled = c.with_inertia_scaled(1.2);
    let (a, b) = (
        ClosedFormArm::new(ModelVariant::default(), &c),
        ClosedFormArm::new(ModelVariant::default(), &scaled),
    );
    let q = JointVector::from([0.3, -1.1, 0.7, 2.0, -0.4]);
    let qd = JointVector::from([1.0, -0.5, 0.25, -2.0, 0.8]);
    let (ta, tb) = (a.terms(&q, &qd), b.terms(&q, &qd));
    assert!((tb.mass - ta.mass * 1.2).amax() < 1e-12 * ta.mass.amax());
    assert!(
        (tb.velocity_torque - ta.velocity_torque * 1.2).amax() < 1e-12 * ta.velocity_torque.amax()
    );
    assert_eq!(tb.gravity, ta.gravity);
    assert!(ta.mass != tb.mass);
}
