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
use crate::{ArmDynamics, DynamicsTerms, JointMatrix, JointVector};

/// The corrected closed-form 5-DOF model (the "paper model").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperArm {
    inertia: InertiaConstants,
    gravity: GravityConstants,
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
        Self {
            inertia: constants.inertia_kg_m2,
            gravity: constants.gravity_nm,
        }
    }

    fn mass_from_trig(&self, t: &Trig) -> JointMatrix {
        let k = &self.inertia;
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
        let m33 = k.im3 + 2.0 * k.i10 + k.i20;
        let m35 = k.i10 + k.i21;
        let m44 = k.i22 + k.i23;
        let m55 = k.i24 + k.i21;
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

    fn gravity_from_trig(&self, t: &Trig) -> JointVector {
        let g = &self.gravity;
        let g3 = g.g2 * t.s23 + g.g4 * t.c23 + g.g5 * t.s23;
        let g2 = g.g1 * t.c2 + g.g3 * t.s2 + g3;
        JointVector::new(0.0, g2, g3, 0.0, g.g5 * t.s23)
    }

    /// h = C q̇ from the partials, without forming C.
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

    fn terms(&self, q: &JointVector, qd: &JointVector) -> DynamicsTerms {
        let t = Trig::new(q);
        DynamicsTerms {
            mass: self.mass_from_trig(&t),
            velocity_torque: Self::velocity_torque_from(&self.partials(&t), qd),
            gravity: self.gravity_from_trig(&t),
        }
    }
}
