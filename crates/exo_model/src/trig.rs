//! The handful of sines and cosines every term of the closed form uses, computed once per call.

use crate::JointVector;

/// Trigonometric functions of q2, q3, q2 + q3 and 2 q2 + q3 (two `sincos` calls, the rest by
/// angle-sum identities). `libm::sincos` rather than std's: the musl port needs 94 instructions a
/// call on the joints' range where glibc needs 129 (callgrind), and does not vary with the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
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

/// The largest |δ| for which [`Trig::near`] rotates the anchor's sine and cosine by δ instead of
/// calling `sincos`: 2⁻⁵, for which the series of [`sin_and_cos_minus_one`] are exact to
/// round-off (their first omitted terms are below 2.5·10⁻¹⁸ of the result, under 1/40 ulp). An
/// RK4 stage moves a joint by |q̇|·h, under 10⁻³ rad in the paper's scenarios; the bound leaves
/// room for 250 rad/s at their 1.25·10⁻⁴ s.
pub(crate) const MAX_ROTATION_RAD: f64 = 1.0 / 32.0;

impl Trig {
    #[inline(always)]
    pub fn new(q: &JointVector) -> Self {
        Self::from_sin_cos(libm::sincos(q[1]), libm::sincos(q[2]))
    }

    /// The functions at `q` from those at a nearby `anchor` (`self`), without `sincos` where a
    /// joint moved by at most [`MAX_ROTATION_RAD`]: sin(q₀ + δ) = sin q₀ cos δ + cos q₀ sin δ.
    /// The same bits as [`Trig::new`] for a joint at the anchor's angle; within a few ulp
    /// otherwise.
    #[inline(always)]
    pub fn near(&self, anchor: &JointVector, q: &JointVector) -> Self {
        Self::from_sin_cos(
            rotated((self.s2, self.c2), anchor[1], q[1]),
            rotated((self.s3, self.c3), anchor[2], q[2]),
        )
    }

    #[inline(always)]
    fn from_sin_cos((s2, c2): (f64, f64), (s3, c3): (f64, f64)) -> Self {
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

/// (sin x, cos x) from (sin x₀, cos x₀).
#[inline(always)]
fn rotated((s0, c0): (f64, f64), x0: f64, x: f64) -> (f64, f64) {
    if x.to_bits() == x0.to_bits() {
        return (s0, c0);
    }
    let delta = x - x0;
    if delta.abs() <= MAX_ROTATION_RAD {
        let (sin_delta, cos_delta_minus_one) = sin_and_cos_minus_one(delta);
        // cos δ − 1 rather than cos δ: the corrections stay small next to s₀ and c₀, so they
        // add no more than the final rounding.
        (
            s0 + (s0 * cos_delta_minus_one + c0 * sin_delta),
            c0 + (c0 * cos_delta_minus_one - s0 * sin_delta),
        )
    } else {
        // Also the way for NaN and infinities.
        libm::sincos(x)
    }
}

/// (sin δ, cos δ − 1) for |δ| ≤ [`MAX_ROTATION_RAD`] by their Taylor series to δ⁷ and δ⁸. The
/// first omitted terms, δ⁹/9! and δ¹⁰/10!, are at most (2⁻⁵)⁸/9! ≈ 2.5·10⁻¹⁸ of sin δ and
/// 2 (2⁻⁵)⁸/10! ≈ 5·10⁻¹⁹ of cos δ − 1.
#[inline(always)]
fn sin_and_cos_minus_one(delta: f64) -> (f64, f64) {
    let d2 = delta * delta;
    let sin = delta + delta * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0)));
    let cos_minus_one =
        d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0))));
    (sin, cos_minus_one)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;

    fn bits(t: &Trig) -> [u64; 8] {
        [t.s2, t.c2, t.s3, t.c3, t.s23, t.c23, t.s223, t.c223].map(f64::to_bits)
    }

    /// |δ| log-uniform from 10⁻¹⁵ to the bound, either sign, and the bound itself.
    fn small_angle(rng: &mut Pcg64) -> f64 {
        let magnitude = match rng.random_range(0..20) {
            0 => MAX_ROTATION_RAD,
            _ => MAX_ROTATION_RAD * 10f64.powf(rng.random_range(-13.5..0.0)),
        };
        if rng.random::<bool>() {
            magnitude
        } else {
            -magnitude
        }
    }

    /// The series against `sin` and against cos δ − 1 = −2 sin²(δ/2) (no cancellation), relative
    /// to the value: a missing term would show at the larger angles.
    #[test]
    fn small_angle_series_are_sin_and_cos_minus_one_to_an_ulp() {
        let mut rng = Pcg64::seed_from_u64(31);
        for _ in 0..100_000 {
            let delta = small_angle(&mut rng);
            let (sin, cos_minus_one) = sin_and_cos_minus_one(delta);
            let expected_sin = delta.sin();
            assert!(
                (sin - expected_sin).abs() <= f64::EPSILON * expected_sin.abs(),
                "sin {delta}: {sin} vs {expected_sin}"
            );
            let half_sin = (delta / 2.0).sin();
            let expected = -2.0 * half_sin * half_sin;
            assert!(
                (cos_minus_one - expected).abs() <= 2.0 * f64::EPSILON * expected.abs(),
                "cos - 1 {delta}: {cos_minus_one} vs {expected}"
            );
        }
    }

    /// Rotated sines and cosines against `sin_cos` at the moved angle, over more than the joints'
    /// range: within half an ε, i.e. an ulp of the values above ½ (the compound angles, formed
    /// from these by the same identities either way, within 3 ε); sin² + cos² = 1 to round-off.
    #[test]
    fn rotation_gives_sin_cos_of_the_moved_angle_to_an_ulp() {
        let mut rng = Pcg64::seed_from_u64(32);
        for _ in 0..100_000 {
            let anchor = JointVector::from_fn(|_, _| rng.random_range(-7.0..7.0));
            let q = anchor + JointVector::from_fn(|_, _| small_angle(&mut rng));
            let near = Trig::new(&anchor).near(&anchor, &q);
            let plain = Trig::new(&q);
            for (got, expected) in [(near.s2, plain.s2), (near.c2, plain.c2)]
                .into_iter()
                .chain([(near.s3, plain.s3), (near.c3, plain.c3)])
            {
                assert!(
                    (got - expected).abs() <= 0.5 * f64::EPSILON,
                    "{anchor} -> {q}: {got} vs {expected}"
                );
            }
            for (got, expected) in [
                (near.s23, plain.s23),
                (near.c23, plain.c23),
                (near.s223, plain.s223),
                (near.c223, plain.c223),
            ] {
                assert!((got - expected).abs() <= 3.0 * f64::EPSILON);
            }
            for (s, c) in [(near.s2, near.c2), (near.s3, near.c3)] {
                assert!((s * s + c * c - 1.0).abs() <= 2.0 * f64::EPSILON);
            }
        }
    }

    #[test]
    fn at_the_anchor_or_beyond_the_bound_the_plain_bits_come_back() {
        let mut rng = Pcg64::seed_from_u64(33);
        for _ in 0..10_000 {
            let anchor = JointVector::from_fn(|_, _| rng.random_range(-4.0..4.0));
            let trig = Trig::new(&anchor);
            assert_eq!(bits(&trig.near(&anchor, &anchor)), bits(&trig));
            // Joint 2 beyond the bound (sin_cos), joint 3 at the anchor: both exactly plain.
            let step = MAX_ROTATION_RAD * rng.random_range(1.000_001..100.0);
            let mut q = anchor;
            q[1] += if rng.random::<bool>() { step } else { -step };
            assert_eq!(bits(&trig.near(&anchor, &q)), bits(&Trig::new(&q)), "{q}");
        }
    }

    /// libm's sincos against std's (glibc on Linux), both within an ulp of the truth: they may
    /// differ by one ulp, no more, over the joints' range and the reference's phases.
    #[test]
    fn libm_sincos_is_std_sin_cos_to_an_ulp() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut rng = Pcg64::seed_from_u64(34);
        for _ in 0..200_000 {
            let x = if rng.random::<bool>() {
                rng.random_range(-7.0..7.0)
            } else {
                rng.random_range(0.0..1000.0)
            };
            let ((s, c), (std_s, std_c)) = (libm::sincos(x), x.sin_cos());
            assert!(ulps(s, std_s) <= 1 && ulps(c, std_c) <= 1, "{x}");
        }
    }

    #[test]
    fn non_finite_angles_give_nan_as_sin_cos_does() {
        let anchor = JointVector::repeat(0.3);
        let trig = Trig::new(&anchor);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut q = anchor;
            q[2] = bad;
            let near = trig.near(&anchor, &q);
            assert!(near.s3.is_nan() && near.c3.is_nan() && near.s23.is_nan());
            assert_eq!(near.s2, trig.s2);
        }
    }
}
