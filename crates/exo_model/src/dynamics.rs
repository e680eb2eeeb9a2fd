//! The interface every arm model offers, and the model-independent algorithms on top of it.

use crate::{JointMatrix, JointVector, ModelError};

/// The three terms of the equation of motion at one state, evaluated together so that the
/// trigonometric work is shared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTerms {
    /// Inertia matrix M(q) (kg·m²).
    pub mass: JointMatrix,
    /// Velocity torque h = C(q, q̇) q̇ (N·m).
    pub velocity_torque: JointVector,
    /// Gravity torque G(q) (N·m): the torque that holds the arm still.
    pub gravity: JointVector,
}

/// Joint-space rigid-body dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ_net`.
///
/// Implementations are pure and allocation-free.
pub trait ArmDynamics {
    /// Inertia matrix M(q), symmetric positive definite (kg·m²).
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix;

    /// Coriolis/centrifugal matrix C(q, q̇) (kg·m²/s).
    fn coriolis_matrix(&self, q: &JointVector, qd: &JointVector) -> JointMatrix;

    /// Gravity torque G(q) (N·m).
    fn gravity(&self, q: &JointVector) -> JointVector;

    /// Velocity torque h = C(q, q̇) q̇ (N·m).
    fn velocity_torque(&self, q: &JointVector, qd: &JointVector) -> JointVector {
        self.coriolis_matrix(q, qd) * qd
    }

    /// M, C q̇ and G at once.
    fn terms(&self, q: &JointVector, qd: &JointVector) -> DynamicsTerms {
        DynamicsTerms {
            mass: self.mass_matrix(q),
            velocity_torque: self.velocity_torque(q, qd),
            gravity: self.gravity(q),
        }
    }
}

/// Joint acceleration q̈ = M⁻¹ (τ_net − C q̇ − G), solved by Cholesky.
///
/// `tau_net` is the sum of every torque acting on the joints: for the paper's plant (eq. 1) it is
/// τ − τ_d − τ_h.
pub fn forward_dynamics<A: ArmDynamics + ?Sized>(
    arm: &A,
    q: &JointVector,
    qd: &JointVector,
    tau_net: &JointVector,
) -> Result<JointVector, ModelError> {
    let terms = arm.terms(q, qd);
    solve_mass(
        &terms.mass,
        q,
        &(tau_net - terms.velocity_torque - terms.gravity),
    )
}

/// Solves M x = rhs by Cholesky; an error names the configuration if M is not positive definite.
pub(crate) fn solve_mass(
    mass: &JointMatrix,
    q: &JointVector,
    rhs: &JointVector,
) -> Result<JointVector, ModelError> {
    match mass.cholesky() {
        Some(chol) => Ok(chol.solve(rhs)),
        None => Err(ModelError::MassMatrixNotPositiveDefinite { q: (*q).into() }),
    }
}

/// Kinetic energy ½ q̇ᵀ M(q) q̇ (J).
pub fn kinetic_energy<A: ArmDynamics + ?Sized>(arm: &A, q: &JointVector, qd: &JointVector) -> f64 {
    0.5 * qd.dot(&(arm.mass_matrix(q) * qd))
}
