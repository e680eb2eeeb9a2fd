//! The corrected paper model (`shared/design/model.md` §3 and §8).
//!
//! Corrections to the printed appendix:
//! 1. M11: the constant term is I1 + I2 (the printed I19 belongs to M22);
//! 2. M11: I4 sin(q2+q3) → I4 sin²(q2+q3);
//! 3. M11: "+ 2 +" → "+ 2[ … ]" over the five terms I8 … I12;
//! 4. M22: 2[I8 sin q3 + I9 cos q3 + I10 + I11 sin q3] (bracket, and cos q2 → cos q3);
//! 5. M33: I3 → Im3 (0.827, missing from Table A1);
//! 6. C is the Christoffel matrix of M, so that Ṁ − 2C is skew and energy is conserved;
//! 7. G as printed.

use crate::constants::{GravityConstants, InertiaConstants, PaperConstants};
use crate::trig::Trig;
use crate::{
    ArmDynamics, ConfigurationAnchor, DynamicsTerms, JointMatrix, JointVector, ModelError,
};

/// The corrected closed-form 5-DOF model (the "paper model").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperArm {
    inertia: InertiaConstants,
    gravity: GravityConstants,
    fixed: FixedEntries,
}

/// The entries of M that do not depend on q, computed once by the same expressions as before
/// (so bit-identical), and 1/√M44, the pivot of joint 4 that nothing couples to.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FixedEntries {
    m33: f64,
    m35: f64,
    m44: f64,
    m55: f64,
    inv_sqrt_m44: f64,
}

/// The nine entries of M that can be non-zero (1-based names; M is symmetric, M14 = M15 = M24 =
/// M25 = M34 = M45 = 0).
#[derive(Debug, Clone, Copy)]
struct MassEntries {
    m11: f64,
    m12: f64,
    m13: f64,
    m22: f64,
    m23: f64,
    m33: f64,
    m35: f64,
    m44: f64,
    m55: f64,
}

/// The partial derivatives of M that make up C (paper names):
/// c1 = ∂M11/∂q2, c4 = ∂M11/∂q3, c3 = ∂M12/∂q2, c5 = ∂M12/∂q3 = ∂M13/∂q2 = ∂M13/∂q3 (= c2/2),
/// c7 = ∂M22/∂q3 = 2 ∂M23/∂q3.
struct Partials {
    c1: f64,
    c3: f64,
    c4: f64,
    c5: f64,
    c7: f64,
}

impl PaperArm {
    /// The model with a validated constant set.
    pub fn new(constants: &PaperConstants) -> Self {
        let k = &constants.inertia_kg_m2;
        let m44 = k.i22 + k.i23;
        Self {
            inertia: *k,
            gravity: constants.gravity_nm,
            fixed: FixedEntries {
                m33: k.im3 + 2.0 * k.i10 + k.i20,
                m35: k.i10 + k.i21,
                m44,
                m55: k.i24 + k.i21,
                inv_sqrt_m44: 1.0 / m44.sqrt(),
            },
        }
    }

    #[inline(always)]
    fn mass_entries(&self, t: &Trig) -> MassEntries {
        let (k, f) = (&self.inertia, &self.fixed);
        let m11 = k.i1
            + k.i2
            + k.i3 * t.c2 * t.c2
            + k.i4 * t.s23 * t.s23
            + k.i5 * t.s23 * t.c23
            + k.i6 * t.s2 * t.c2
            + k.i7 * t.s23 * t.s23
            + 2.0
                * (k.i8 * t.c2 * t.s23
                    + k.i9 * t.c2 * t.c23
                    + k.i10 * t.s23 * t.s23
                    + k.i11 * t.c2 * t.s23
                    + k.i12 * t.s23 * t.c23);
        let m13 = k.i14 * t.c23 + k.i16 * t.s23 - k.i17 * t.c23;
        let m12 = k.i13 * t.s2 + k.i15 * t.c2 + m13;
        let m22 = k.i18 + k.i19 + k.i20 + 2.0 * (k.i8 * t.s3 + k.i9 * t.c3 + k.i10 + k.i11 * t.s3);
        let m23 = k.i20 + k.i8 * t.s3 + k.i9 * t.c3 + 2.0 * k.i10 + k.i11 * t.s3;
        MassEntries {
            m11,
            m12,
            m13,
            m22,
            m23,
            m33: f.m33,
            m35: f.m35,
            m44: f.m44,
            m55: f.m55,
        }
    }

    #[inline]
    fn mass_from_trig(&self, t: &Trig) -> JointMatrix {
        let MassEntries {
            m11,
            m12,
            m13,
            m22,
            m23,
            m33,
            m35,
            m44,
            m55,
        } = self.mass_entries(t);
        #[rustfmt::skip]
        let m = JointMatrix::new(
            m11, m12, m13, 0.0, 0.0,
            m12, m22, m23, 0.0, 0.0,
            m13, m23, m33, 0.0, m35,
            0.0, 0.0, 0.0, m44, 0.0,
            0.0, 0.0, m35, 0.0, m55,
        );
        m
    }

    /// Solves M x = rhs with the Cholesky factor of M restricted to its non-zeros: the steps of
    /// a dense row-by-row Cholesky in the same order with the products by structural zeros left
    /// out, so the result is that of the dense one to the last bit (up to the sign of a zero; the
    /// test oracle is `dynamics::MassCholesky`). Joint 4 is decoupled
    /// (its pivot is fixed), and L51 = L52 = 0 because M15 = M25 = 0 (no fill-in).
    #[inline(always)]
    fn solve_sparse(
        &self,
        m: &MassEntries,
        q: &JointVector,
        rhs: &JointVector,
    ) -> Result<JointVector, ModelError> {
        // Finite and > 0, written as two float compares: LLVM turns `p > 0.0 && p.is_finite()`
        // into a 22-instruction integer classification of the bits (440 of a 4.1 period's
        // instructions, callgrind); `p <= f64::MAX` is false for +∞ and NaN alike.
        let pivot = |p: f64| {
            if p > 0.0 && p <= f64::MAX {
                Ok(p)
            } else {
                Err(ModelError::MassMatrixNotPositiveDefinite {
                    q: q.iter().copied().collect(),
                })
            }
        };
        // 0-based: l10 = L21, l42 = L53, ...; inv_k = 1 / L_kk.
        let inv0 = 1.0 / pivot(m.m11)?.sqrt();
        let (l10, l20) = (m.m12 * inv0, m.m13 * inv0);
        let inv1 = 1.0 / pivot(m.m22 - l10 * l10)?.sqrt();
        let l21 = (m.m23 - l20 * l10) * inv1;
        let inv2 = 1.0 / pivot(m.m33 - l20 * l20 - l21 * l21)?.sqrt();
        let l42 = m.m35 * inv2;
        pivot(m.m44)?;
        let inv3 = self.fixed.inv_sqrt_m44;
        let inv4 = 1.0 / pivot(m.m55 - l42 * l42)?.sqrt();

        let y0 = rhs[0] * inv0;
        let y1 = (rhs[1] - l10 * y0) * inv1;
        let y2 = (rhs[2] - l20 * y0 - l21 * y1) * inv2;
        let y4 = (rhs[4] - l42 * y2) * inv4;
        let x4 = y4 * inv4;
        let x3 = rhs[3] * inv3 * inv3;
        let x2 = (y2 - l42 * x4) * inv2;
        let x1 = (y1 - l21 * x2) * inv1;
        let x0 = (y0 - l10 * x1 - l20 * x2) * inv0;
        Ok(JointVector::new(x0, x1, x2, x3, x4))
    }

    #[inline(always)]
    fn partials(&self, t: &Trig) -> Partials {
        let k = &self.inertia;
        let sc23 = t.s23 * t.c23;
        let cos2_23 = 1.0 - 2.0 * t.s23 * t.s23;
        let c1 = 2.0
            * (-k.i3 * t.s2 * t.c2 + k.i8 * t.c223 + k.i4 * sc23 - k.i9 * t.s223
                + 2.0 * k.i10 * sc23
                + k.i11 * t.c223
                + k.i7 * sc23
                + k.i12 * cos2_23)
            + k.i5 * cos2_23
            + k.i6 * (1.0 - 2.0 * t.s2 * t.s2);
        let c4 = 2.0
            * (k.i8 * t.c2 * t.c23 + k.i4 * sc23 - k.i9 * t.c2 * t.s23
                + 2.0 * k.i10 * sc23
                + k.i11 * t.c2 * t.c23
                + k.i7 * sc23
                + k.i12 * cos2_23)
            + k.i5 * cos2_23;
        let c5 = -k.i14 * t.s23 + k.i16 * t.c23 + k.i17 * t.s23;
        let c3 = k.i13 * t.c2 - k.i15 * t.s2 + c5;
        let c7 = 2.0 * (-k.i9 * t.s3 + k.i8 * t.c3 + k.i11 * t.c3);
        Partials { c1, c3, c4, c5, c7 }
    }

    #[inline(always)]
    fn gravity_from_trig(&self, t: &Trig) -> JointVector {
        let g = &self.gravity;
        let g3 = g.g2 * t.s23 + g.g4 * t.c23 + g.g5 * t.s23;
        let g2 = g.g1 * t.c2 + g.g3 * t.s2 + g3;
        JointVector::new(0.0, g2, g3, 0.0, g.g5 * t.s23)
    }

    /// q̈ = M⁻¹ (τ_net − C q̇ − G) from the sines and cosines at `q`. Always inlined, as the
    /// functions it calls: the plant's RK4 stage compiles it into its AVX2 copy (exo_sim's `qdd`),
    /// which a call to the baseline copy would leave.
    #[inline(always)]
    fn acceleration_from_trig(
        &self,
        t: &Trig,
        q: &JointVector,
        qd: &JointVector,
        tau_net: &JointVector,
    ) -> Result<JointVector, ModelError> {
        let velocity_torque = Self::velocity_torque_from(&self.partials(t), qd);
        let rhs = tau_net - velocity_torque - self.gravity_from_trig(t);
        self.solve_sparse(&self.mass_entries(t), q, &rhs)
    }

    /// h = C q̇ from the partials, without forming C.
    #[inline(always)]
    fn velocity_torque_from(p: &Partials, qd: &JointVector) -> JointVector {
        let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
        JointVector::new(
            p.c1 * qd1 * qd2
                + p.c4 * qd1 * qd3
                + 2.0 * p.c5 * qd2 * qd3
                + p.c3 * qd2 * qd2
                + p.c5 * qd3 * qd3,
            -0.5 * p.c1 * qd1 * qd1 + p.c7 * qd2 * qd3 + 0.5 * p.c7 * qd3 * qd3,
            -0.5 * p.c4 * qd1 * qd1 - 0.5 * p.c7 * qd2 * qd2,
            0.0,
            0.0,
        )
    }
}

impl ArmDynamics for PaperArm {
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix {
        self.mass_from_trig(&Trig::new(q))
    }

    fn coriolis_matrix(&self, q: &JointVector, qd: &JointVector) -> JointMatrix {
        let p = self.partials(&Trig::new(q));
        let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
        let mut c = JointMatrix::zeros();
        c[(0, 0)] = 0.5 * (p.c1 * qd2 + p.c4 * qd3);
        c[(0, 1)] = 0.5 * p.c1 * qd1 + p.c3 * qd2 + p.c5 * qd3;
        c[(0, 2)] = 0.5 * p.c4 * qd1 + p.c5 * (qd2 + qd3);
        c[(1, 0)] = -0.5 * p.c1 * qd1;
        c[(1, 1)] = 0.5 * p.c7 * qd3;
        c[(1, 2)] = 0.5 * p.c7 * (qd2 + qd3);
        c[(2, 0)] = -0.5 * p.c4 * qd1;
        c[(2, 1)] = -0.5 * p.c7 * qd2;
        c
    }

    fn gravity(&self, q: &JointVector) -> JointVector {
        self.gravity_from_trig(&Trig::new(q))
    }

    fn velocity_torque(&self, q: &JointVector, qd: &JointVector) -> JointVector {
        Self::velocity_torque_from(&self.partials(&Trig::new(q)), qd)
    }

    // Always: the controller's `evaluate` compiles it into its AVX2 copy.
    #[inline(always)]
    fn terms(&self, q: &JointVector, qd: &JointVector) -> DynamicsTerms {
        let t = Trig::new(q);
        DynamicsTerms {
            mass: self.mass_from_trig(&t),
            velocity_torque: Self::velocity_torque_from(&self.partials(&t), qd),
            gravity: self.gravity_from_trig(&t),
        }
    }

    /// The terms without forming the 5×5 M, then a Cholesky solve that skips its structural zeros
    /// (joint 4 is decoupled, M15 = M25 = 0 and L has no fill-in): the same numbers as
    /// [`crate::dense_forward_dynamics`] (up to the sign of a zero; tested) for less work.
    #[inline]
    fn joint_acceleration(
        &self,
        q: &JointVector,
        qd: &JointVector,
        tau_net: &JointVector,
    ) -> Result<JointVector, ModelError> {
        self.acceleration_from_trig(&Trig::new(q), q, qd, tau_net)
    }

    /// The sines and cosines precomputed, for [`ArmDynamics::joint_acceleration_near`].
    #[inline(always)]
    fn anchor(&self, q: &JointVector) -> ConfigurationAnchor {
        ConfigurationAnchor::with_trig(q)
    }

    /// [`ArmDynamics::joint_acceleration`] with the sines and cosines rotated from the anchor's
    /// by the few-term series of a small angle instead of `sin_cos`, where a joint moved by at
    /// most 2⁻⁵ rad (tested against the plain path).
    #[inline(always)]
    fn joint_acceleration_near(
        &self,
        anchor: &ConfigurationAnchor,
        q: &JointVector,
        qd: &JointVector,
        tau_net: &JointVector,
    ) -> Result<JointVector, ModelError> {
        self.acceleration_from_trig(&anchor.trig_at(q), q, qd, tau_net)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;
    use crate::dynamics::MassCholesky;
    use crate::{dense_forward_dynamics, forward_dynamics, ClosedFormArm, ModelVariant};

    /// Table A1/A2 (models/constants/paper.toml).
    fn constants() -> PaperConstants {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/constants/paper.toml"
        );
        PaperConstants::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    fn paper() -> PaperArm {
        PaperArm::new(&constants())
    }

    /// The sparse solve skips only products by structural zeros, so it must give the dense
    /// Cholesky's numbers exactly, not just to a tolerance.
    #[test]
    fn sparse_forward_dynamics_equals_the_dense_solve_exactly() {
        let arm = paper();
        let mut rng = Pcg64::seed_from_u64(5);
        for _ in 0..2000 {
            let q = JointVector::from_fn(|_, _| rng.random_range(-3.2..3.2));
            let qd = JointVector::from_fn(|_, _| rng.random_range(-5.0..5.0));
            let tau = JointVector::from_fn(|_, _| rng.random_range(-50.0..50.0));
            let sparse = forward_dynamics(&arm, &q, &qd, &tau).unwrap();
            let terms = arm.terms(&q, &qd);
            let rhs = tau - terms.velocity_torque - terms.gravity;
            let dense = MassCholesky::new(&terms.mass).unwrap().solve(&rhs);
            assert_eq!(sparse, dense, "q = {q}, qd = {qd}, tau = {tau}");
            // And nalgebra's dense solve (another operation order) to round-off.
            let nalgebra = dense_forward_dynamics(&arm, &q, &qd, &tau).unwrap();
            assert!((sparse - nalgebra).amax() <= 1e-12 * nalgebra.amax().max(1.0));
        }
    }

    fn bits(v: &JointVector) -> [u64; 5] {
        [v[0], v[1], v[2], v[3], v[4]].map(f64::to_bits)
    }

    /// The anchored path against the plain one over random states and moves: within 4 ε of the
    /// largest component (nalgebra's dense solve, another order of the same operations, differs
    /// from the sparse one by 2.5 ε on these states); the plain bits at the anchor itself and when
    /// every moved joint went beyond the rotation bound (its `sin_cos` fallback).
    #[test]
    fn forward_dynamics_near_an_anchor_is_the_plain_one_to_round_off() {
        let arm = ClosedFormArm::Corrected(paper());
        let mut rng = Pcg64::seed_from_u64(6);
        let bound = crate::trig::MAX_ROTATION_RAD;
        for i in 0..20_000 {
            let anchor_q = JointVector::from_fn(|_, _| rng.random_range(-3.2..3.2));
            let qd = JointVector::from_fn(|_, _| rng.random_range(-5.0..5.0));
            let tau = JointVector::from_fn(|_, _| rng.random_range(-50.0..50.0));
            let anchor = arm.anchor(&anchor_q);
            let at_anchor = arm.joint_acceleration_near(&anchor, &anchor_q, &qd, &tau);
            let plain = forward_dynamics(&arm, &anchor_q, &qd, &tau);
            assert_eq!(bits(&at_anchor.unwrap()), bits(&plain.unwrap()));

            // Moves from 10⁻¹² rad to twice the bound: rotated, or sin_cos past the bound.
            let scale = 2.0 * bound * 10f64.powf(rng.random_range(-11.0..0.0));
            let q = anchor_q + JointVector::from_fn(|_, _| rng.random_range(-scale..scale));
            let near = arm.joint_acceleration_near(&anchor, &q, &qd, &tau).unwrap();
            let plain = forward_dynamics(&arm, &q, &qd, &tau).unwrap();
            let beyond = |j: usize| (q[j] - anchor_q[j]).abs() > bound;
            if beyond(1) && beyond(2) {
                assert_eq!(bits(&near), bits(&plain), "{anchor_q} -> {q}");
            }
            assert!(
                (near - plain).amax() <= 4.0 * f64::EPSILON * plain.amax(),
                "{i}: {anchor_q} -> {q}: {near} vs {plain}"
            );
        }
    }

    /// Models without an anchored path (the printed one) ignore the anchor: plain bits anywhere.
    #[test]
    fn the_default_anchor_changes_nothing() {
        let k = constants();
        let arm = ClosedFormArm::new(ModelVariant::AsPrinted, &k);
        let mut rng = Pcg64::seed_from_u64(7);
        for _ in 0..1000 {
            let anchor_q = JointVector::from_fn(|_, _| rng.random_range(-3.2..3.2));
            let q = anchor_q + JointVector::from_fn(|_, _| rng.random_range(-1e-3..1e-3));
            let (qd, tau) = (JointVector::repeat(0.5), JointVector::repeat(3.0));
            let near = arm.joint_acceleration_near(&arm.anchor(&anchor_q), &q, &qd, &tau);
            let plain = forward_dynamics(&arm, &q, &qd, &tau);
            assert_eq!(bits(&near.unwrap()), bits(&plain.unwrap()));
        }
    }

    /// The pivot test's two compares refuse +∞ and NaN pivots as `is_finite` did (a first pivot
    /// M11 = +∞ from a constant, NaN from a NaN joint angle), and take the largest finite one.
    #[test]
    fn infinite_and_nan_pivots_are_refused() {
        let good = constants();
        let z = JointVector::zeros();
        let mut k = good.clone();
        k.inertia_kg_m2.i1 = f64::INFINITY;
        assert!(forward_dynamics(&PaperArm::new(&k), &z, &z, &z).is_err());
        let arm = PaperArm::new(&good);
        let mut q = z;
        q[1] = f64::NAN;
        assert!(forward_dynamics(&arm, &q, &z, &z).is_err());
        k.inertia_kg_m2.i1 = f64::MAX / 4.0;
        assert!(forward_dynamics(&PaperArm::new(&k), &z, &z, &z).is_ok());
    }

    #[test]
    fn sparse_solve_refuses_what_the_dense_solve_refuses() {
        let good = constants();
        let z = JointVector::zeros();
        // One pivot of each kind made non-positive: M11 (first), M44 (the fixed one), M55 (last).
        for spoil in [
            (|k: &mut PaperConstants| k.inertia_kg_m2.i1 = -10.0) as fn(&mut PaperConstants),
            |k| k.inertia_kg_m2.i22 = -10.0,
            |k| k.inertia_kg_m2.i24 = -10.0,
        ] {
            let mut k = good.clone();
            spoil(&mut k);
            let arm = PaperArm::new(&k);
            let dense = dense_forward_dynamics(&arm, &z, &z, &z).unwrap_err();
            assert_eq!(forward_dynamics(&arm, &z, &z, &z).unwrap_err(), dense);
        }
    }
}
