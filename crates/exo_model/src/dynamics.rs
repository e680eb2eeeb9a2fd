//! The interface every arm model offers, and the model-independent algorithms on top of it.

use crate::trig::Trig;
#[cfg(test)]
use crate::JointMatrix;
#[cfg(test)]
use crate::N_JOINTS;
use crate::{JointMatrixN, JointVector, JointVectorN, ModelError};

/// The three terms of the equation of motion at one state, evaluated together so that the
/// trigonometric work is shared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTerms<const N: usize = 5> {
    /// Inertia matrix M(q) (kg·m²).
    pub mass: JointMatrixN<N>,
    /// Velocity torque h = C(q, q̇) q̇ (N·m).
    pub velocity_torque: JointVectorN<N>,
    /// Gravity torque G(q) (N·m): the torque that holds the arm still.
    pub gravity: JointVectorN<N>,
}

/// What a model precomputes at one configuration q₀ to evaluate its dynamics at nearby
/// configurations for less (an RK4 step's later stages are within |q̇|·h of its first): made by
/// [`ArmDynamics::anchor`], used by [`ArmDynamics::joint_acceleration_near`]. For the corrected
/// closed-form arm it holds the sines and cosines at q₀; for other models, only q₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfigurationAnchor<const N: usize = 5> {
    q: JointVectorN<N>,
    /// Only the 5-joint closed form has these (`with_trig` exists for N = 5 alone).
    trig: Option<Trig>,
}

impl<const N: usize> ConfigurationAnchor<N> {
    /// An anchor at `q` with nothing precomputed (what [`ArmDynamics::anchor`] gives by default).
    pub fn bare(q: &JointVectorN<N>) -> Self {
        Self { q: *q, trig: None }
    }

    /// The configuration q₀ it was made at (rad).
    pub fn configuration(&self) -> &JointVectorN<N> {
        &self.q
    }
}

impl ConfigurationAnchor<5> {
    /// An anchor at `q` with the closed form's sines and cosines.
    #[inline(always)]
    pub(crate) fn with_trig(q: &JointVector) -> Self {
        Self {
            q: *q,
            trig: Some(Trig::new(q)),
        }
    }

    /// The closed form's sines and cosines at `q`: rotated from the anchor's where it has them.
    #[inline(always)]
    pub(crate) fn trig_at(&self, q: &JointVector) -> Trig {
        match &self.trig {
            Some(trig) => trig.near(&self.q, q),
            None => Trig::new(q),
        }
    }
}

/// Joint-space rigid-body dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ_net`.
///
/// Implementations are pure and allocation-free.
pub trait ArmDynamics<const N: usize = 5> {
    /// Inertia matrix M(q), symmetric positive definite (kg·m²).
    fn mass_matrix(&self, q: &JointVectorN<N>) -> JointMatrixN<N>;

    /// Coriolis/centrifugal matrix C(q, q̇) (kg·m²/s).
    fn coriolis_matrix(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointMatrixN<N>;

    /// Gravity torque G(q) (N·m).
    fn gravity(&self, q: &JointVectorN<N>) -> JointVectorN<N>;

    /// Velocity torque h = C(q, q̇) q̇ (N·m).
    fn velocity_torque(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointVectorN<N> {
        self.coriolis_matrix(q, qd) * qd
    }

    /// M, C q̇ and G at once.
    fn terms(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> DynamicsTerms<N> {
        DynamicsTerms {
            mass: self.mass_matrix(q),
            velocity_torque: self.velocity_torque(q, qd),
            gravity: self.gravity(q),
        }
    }

    /// q̈ = M⁻¹ (τ_net − C q̇ − G) (see [`forward_dynamics`], which calls it). The default is
    /// [`dense_forward_dynamics`]; a model that knows the zeros of its M overrides it with a solve
    /// that skips them.
    fn joint_acceleration(
        &self,
        q: &JointVectorN<N>,
        qd: &JointVectorN<N>,
        tau_net: &JointVectorN<N>,
    ) -> Result<JointVectorN<N>, ModelError> {
        dense_forward_dynamics(self, q, qd, tau_net)
    }

    /// The [`ConfigurationAnchor`] at `q` for [`ArmDynamics::joint_acceleration_near`]. The
    /// default precomputes nothing.
    fn anchor(&self, q: &JointVectorN<N>) -> ConfigurationAnchor<N> {
        ConfigurationAnchor::bare(q)
    }

    /// [`ArmDynamics::joint_acceleration`] at a `q` near the configuration of `anchor` (any `q`
    /// is allowed; far from the anchor it only saves nothing). A model that overrides it gives the
    /// same bits at the anchor itself and agrees to within a few ulp elsewhere; the default
    /// ignores the anchor.
    fn joint_acceleration_near(
        &self,
        anchor: &ConfigurationAnchor<N>,
        q: &JointVectorN<N>,
        qd: &JointVectorN<N>,
        tau_net: &JointVectorN<N>,
    ) -> Result<JointVectorN<N>, ModelError> {
        let _ = anchor;
        self.joint_acceleration(q, qd, tau_net)
    }
}

/// Joint acceleration q̈ = M⁻¹ (τ_net − C q̇ − G), solved by Cholesky
/// ([`ArmDynamics::joint_acceleration`]: the model's own solve if it has one, else nalgebra's
/// dense one).
///
/// `tau_net` is the sum of every torque acting on the joints: for the paper's plant (eq. 1) it is
/// τ − τ_d − τ_h.
#[inline]
pub fn forward_dynamics<const N: usize, A: ArmDynamics<N> + ?Sized>(
    arm: &A,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    tau_net: &JointVectorN<N>,
) -> Result<JointVectorN<N>, ModelError> {
    arm.joint_acceleration(q, qd, tau_net)
}

/// [`forward_dynamics`] from the terms and a dense Cholesky factorisation: the default of
/// [`ArmDynamics::joint_acceleration`].
#[inline]
pub fn dense_forward_dynamics<const N: usize, A: ArmDynamics<N> + ?Sized>(
    arm: &A,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    tau_net: &JointVectorN<N>,
) -> Result<JointVectorN<N>, ModelError> {
    let terms = arm.terms(q, qd);
    solve_mass(
        &terms.mass,
        q,
        &(tau_net - terms.velocity_torque - terms.gravity),
    )
}

/// Solves M x = rhs by Cholesky; an error names the configuration if M is not positive definite.
#[inline]
pub(crate) fn solve_mass<const N: usize>(
    mass: &JointMatrixN<N>,
    q: &JointVectorN<N>,
    rhs: &JointVectorN<N>,
) -> Result<JointVectorN<N>, ModelError> {
    match mass.cholesky() {
        Some(chol) => Ok(chol.solve(rhs)),
        None => Err(ModelError::MassMatrixNotPositiveDefinite {
            q: q.iter().copied().collect(),
        }),
    }
}

/// The Cholesky factor L of a joint-space matrix M = L Lᵀ, written out for the fixed size 5: the
/// test oracle of the paper arm's sparse solve, which takes the same steps in the same order
/// without the products by structural zeros (so the two agree to the last bit). Not used for
/// solving: nalgebra's `Cholesky` measured faster (`core` bench: 36 ns against 64 ns for factor and
/// solve).
#[cfg(test)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MassCholesky {
    /// L below the diagonal, row by row: `lower[i][j]` for j < i (the rest stays 0).
    lower: [[f64; N_JOINTS]; N_JOINTS],
    /// 1 / L_ii.
    inv_diagonal: [f64; N_JOINTS],
}

#[cfg(test)]
impl MassCholesky {
    /// Factors `mass` from its lower triangle (the upper one is not read). `None` unless every
    /// pivot is finite and > 0, i.e. M is positive definite and finite (a NaN anywhere in the
    /// lower triangle reaches a pivot).
    #[inline]
    pub(crate) fn new(mass: &JointMatrix) -> Option<Self> {
        let mut lower = [[0.0; N_JOINTS]; N_JOINTS];
        let mut inv_diagonal = [0.0; N_JOINTS];
        for j in 0..N_JOINTS {
            let mut pivot = mass[(j, j)];
            for l in &lower[j][..j] {
                pivot -= l * l;
            }
            if !(pivot > 0.0 && pivot.is_finite()) {
                return None;
            }
            inv_diagonal[j] = 1.0 / pivot.sqrt();
            for i in j + 1..N_JOINTS {
                let mut sum = mass[(i, j)];
                for (a, b) in lower[i][..j].iter().zip(&lower[j][..j]) {
                    sum -= a * b;
                }
                lower[i][j] = sum * inv_diagonal[j];
            }
        }
        Some(Self {
            lower,
            inv_diagonal,
        })
    }

    /// x = M⁻¹ rhs: forward substitution with L, then back substitution with Lᵀ.
    #[inline]
    pub(crate) fn solve(&self, rhs: &JointVector) -> JointVector {
        let (l, inv) = (&self.lower, &self.inv_diagonal);
        let mut y = [0.0; N_JOINTS];
        for i in 0..N_JOINTS {
            let mut sum = rhs[i];
            for k in 0..i {
                sum -= l[i][k] * y[k];
            }
            y[i] = sum * inv[i];
        }
        let mut x = JointVector::zeros();
        for i in (0..N_JOINTS).rev() {
            let mut sum = y[i];
            for k in i + 1..N_JOINTS {
                sum -= l[k][i] * x[k];
            }
            x[i] = sum * inv[i];
        }
        x
    }
}

/// Kinetic energy ½ q̇ᵀ M(q) q̇ (J).
pub fn kinetic_energy<const N: usize, A: ArmDynamics<N> + ?Sized>(
    arm: &A,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
) -> f64 {
    0.5 * qd.dot(&(arm.mass_matrix(q) * qd))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;

    /// A Aᵀ + δ I for a random A: symmetric positive definite, condition number up to ~1e4.
    fn random_spd(rng: &mut Pcg64) -> JointMatrix {
        let a = JointMatrix::from_fn(|_, _| rng.random_range(-1.0..1.0));
        a * a.transpose() + JointMatrix::identity() * 1e-3
    }

    #[test]
    fn factor_and_solve_agree_with_nalgebra_cholesky() {
        let mut rng = Pcg64::seed_from_u64(8);
        for _ in 0..500 {
            let m = random_spd(&mut rng);
            let b = JointVector::from_fn(|_, _| rng.random_range(-10.0..10.0));
            let ours = MassCholesky::new(&m).unwrap();
            let theirs = m.cholesky().unwrap();
            let l = theirs.l();
            for i in 0..N_JOINTS {
                assert!((1.0 / ours.inv_diagonal[i] - l[(i, i)]).abs() <= 1e-12 * l[(i, i)]);
                for j in 0..i {
                    assert!((ours.lower[i][j] - l[(i, j)]).abs() <= 1e-11 * l.amax());
                }
            }
            let (x, x_nalgebra) = (ours.solve(&b), theirs.solve(&b));
            // Both solve the same system; each matches the other to the conditioning of M.
            let scale = x_nalgebra.amax() * m.norm() * m.try_inverse().unwrap().norm();
            assert!(
                (x - x_nalgebra).amax() <= 1e-13 * scale,
                "{x} vs {x_nalgebra}"
            );
            assert!((m * x - b).amax() <= 1e-12 * (m.amax() * x.amax() + b.amax()));
        }
    }

    #[test]
    fn indefinite_or_non_finite_matrices_are_refused() {
        let mut rng = Pcg64::seed_from_u64(9);
        let m = random_spd(&mut rng);
        assert!(MassCholesky::new(&m).is_some());
        for (i, j, value) in [
            (2, 2, -1.0),
            (4, 4, 0.0),
            (3, 1, f64::NAN),
            (0, 0, f64::INFINITY),
            (4, 0, 1e3), // |M51| > sqrt(M11 M55): indefinite
        ] {
            let mut bad = m;
            bad[(i, j)] = value;
            assert!(MassCholesky::new(&bad).is_none(), "M[{i}][{j}] = {value}");
        }
    }
}
