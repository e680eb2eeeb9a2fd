//! The handful of sines and cosines every term of the closed form uses, computed once per call.

use crate::JointVector;

/// Trigonometric functions of q2, q3, q2 + q3 and 2 q2 + q3 (two `sin_cos` calls, the rest by
/// angle-sum identities).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig {
    pub s2: f64,
    pub c2: f64,
    pub s3: f64,
    pub c3: f64,
    pub s23: f64,
    pub c23: f64,
    pub s223: f64,
    pub c223: f64,
}

impl Trig {
    #[inline]
    pub fn new(q: &JointVector) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let s23 = s2 * c3 + c2 * s3;
        let c23 = c2 * c3 - s2 * s3;
        Self {
            s2,
            c2,
            s3,
            c3,
            s23,
            c23,
            s223: s2 * c23 + c2 * s23,
            c223: c2 * c23 - s2 * s23,
        }
    }
}
