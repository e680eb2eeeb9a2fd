//! The appendix exactly as printed, typos included (`shared/design/model.md` §4).
//!
//! Kept only to show what the corrections change: its C is not the Christoffel matrix of its M, so
//! the unforced arm gains energy (see the `printed_model_creates_energy` test). Read literally:
//! "+ 2 +" in M11 adds the constant 2, c4 contains sin(2 q2) and sin(11 q2 + q3), and the wrist rows
//! of C use the paper's I19, I20 and I23.

use crate::constants::{InertiaConstants, PaperConstants};
use crate::trig::Trig;
use crate::{ArmDynamics, JointMatrix, JointVector, PaperArm};

/// The printed appendix model (printed M, printed C, printed G). Not physically consistent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedAppendixArm {
    inertia: InertiaConstants,
    /// The parts that were printed correctly (G, and the M entries without typos).
    corrected: PaperArm,
}

impl PrintedAppendixArm {
    /// The printed model with a validated constant set.
    pub fn new(constants: &PaperConstants) -> Self {
        Self {
            inertia: constants.inertia_kg_m2,
            corrected: PaperArm::new(constants),
        }
    }
}

impl ArmDynamics for PrintedAppendixArm {
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix {
        let k = &self.inertia;
        let t = Trig::new(q);
        let mut m = self.corrected.mass_matrix(q);
        m[(0, 0)] = k.i2
            + k.i19
            + k.i3 * t.c2 * t.c2
            + k.i4 * t.s23
            + k.i5 * t.s23 * t.c23
            + k.i6 * t.s2 * t.c2
            + k.i7 * t.s23 * t.s23
            + 2.0
            + k.i8 * t.c2 * t.s23
            + k.i9 * t.c2 * t.c23
            + k.i10 * t.s23 * t.s23
            + k.i11 * t.c2 * t.s23
            + k.i12 * t.s23 * t.c23;
        m[(1, 1)] = k.i18 + k.i19 + k.i20 + 2.0 * k.i8 * t.s3 + k.i9 * t.c2 + k.i10 + k.i11 * t.s3;
        m[(2, 2)] = k.i3 + 2.0 * k.i10 + k.i20;
        m
    }

    fn coriolis_matrix(&self, q: &JointVector, qd: &JointVector) -> JointMatrix {
        let k = &self.inertia;
        let t = Trig::new(q);
        let sc23 = t.s23 * t.c23;
        let cos2_23 = 1.0 - 2.0 * t.s23 * t.s23;
        let c1 = -2.0
            * (k.i3 * t.s2 * t.c2 + k.i8 * t.c223 + k.i4 * t.s23 * t.c2
                - k.i9 * t.s223
                - 2.0 * k.i10 * t.s23
                + k.i11 * t.c223
                + k.i7 * sc23
                + k.i12 * cos2_23)
            + k.i5 * cos2_23
            + k.i6 * (1.0 - 2.0 * t.s2 * t.s2);
        let c2 = 2.0 * (-k.i14 * t.s23 + k.i16 * t.c23 + k.i17 * t.s23);
        let c3 = k.i13 * t.c2 - k.i14 * t.s23 - k.i15 * t.s2 + k.i16 * t.c23 + k.i17 * t.s23;
        let c4 = 2.0
            * (k.i8 * t.c2 * t.c23 + k.i4 * sc23 - k.i9 * t.c2 * (2.0 * q[1]).sin()
                + 2.0 * k.i10 * (11.0 * q[1] + q[2]).sin() * t.c23
                + k.i11 * t.c2 * t.c23
                + k.i7 * sc23
                + k.i12 * cos2_23)
            + k.i5 * cos2_23;
        let c5 = 0.5 * c2;
        let c6 = -0.5 * c1;
        let c7 = 2.0 * (-2.0 * k.i9 * t.s3 + k.i8 * t.c3 + k.i11 * t.c3);
        let c8 = -0.5 * c4;
        let c9 = sc23 - 2.0 * k.i10 * sc23 - k.i11 * t.c2 * t.c23 - k.i12 * t.c23 * t.c23;
        let c10 = -(k.i23 + k.i19 + k.i20) * t.s23;
        let c11 = (-k.i20 + k.i23 + k.i19) * t.s23;
        let c12 = -k.i11 * t.c3 - k.i12;
        let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
        #[rustfmt::skip]
        let c = JointMatrix::new(
            c1 * qd2, c2 * qd3 + c3 * qd2, c4 * qd2 + c5 * qd3, 0.0, 0.0,
            c6 * qd1, c7 * qd3,            c8 * qd3,            0.0, 0.0,
            c5 * qd1, c9 * qd2,            0.0,                 0.0, 0.0,
            c10 * qd2, 0.0,                c11 * qd1,           0.0, 0.0,
            0.0,      c12 * qd2,           0.0,                 0.0, 0.0,
        );
        c
    }

    fn gravity(&self, q: &JointVector) -> JointVector {
        self.corrected.gravity(q)
    }
}
