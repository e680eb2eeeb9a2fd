//! `libm::sincos` of several arguments at once, with libm's bits: the plant's load sinusoids as
//! lane code (its sine is also `libm::sin`'s, tested below).
//!
//! libm (FreeBSD's msun) branches on the argument's size: |x| ≤ π/4 takes the polynomials
//! directly; up to 9π/4 the reduction subtracts a small multiple of π/2 picked by thresholds; up
//! to 2²⁰·π/2 it rounds x·2/π; beyond, it runs the multi-word reduction. Here every lane runs the
//! same operations: the multiple k is chosen per lane (0, the thresholds' ±1..±4, or the rounding),
//! after which libm's three branches are one formula (k·PIO2_1 is exact for every such k, and
//! x − 0·PIO2_1 = x). Both of k_sin's forms are computed and the lane's picked, as is the
//! quadrant's swap of sin and cos. The rare lanes libm reduces further (a second Cody-Waite round
//! after cancellation, or |x| ≥ 2²⁰·π/2) take libm itself, one at a time. Every operation is an
//! IEEE add, mul or select, so each lane has libm's bits (tested against libm over every branch
//! and its edges).

// libm 0.2's constants (rem_pio2.rs, k_sin.rs, k_cos.rs), written as libm writes them.
#![allow(clippy::excessive_precision, clippy::unreadable_literal)]

/// 1.5 / ε: adding it rounds to an integer (round to nearest), and its low mantissa bits hold it.
const TO_INT: f64 = 1.5 / f64::EPSILON;
/// 53 bits of 2/π: libm's INV_PIO2, 0x3FE45F30_6DC9C883 (tested).
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2.
const PIO2_1: f64 = 1.57079632673412561417e+00;
/// π/2 − PIO2_1.
const PIO2_1T: f64 = 6.07710050650619224932e-11;

/// libm's S1..S6 (k_sin) and C1..C6 (k_cos).
const S: [f64; 6] = [
    -1.66666666666666324348e-01,
    8.33333333332248946124e-03,
    -1.98412698298579493134e-04,
    2.75573137070700676789e-06,
    -2.50507602534068634195e-08,
    1.58969099521155010221e-10,
];

const C: [f64; 6] = [
    4.16666666666666019037e-02,
    -1.38888888888741095749e-03,
    2.48015872894767294178e-05,
    -2.75573143513906633035e-07,
    2.08757232129817482790e-09,
    -1.13596475577881948265e-11,
];

// libm's thresholds on the high word of |x|.
/// |x| ≲ π/4: no reduction.
const PIO4_HIGH: u32 = 0x3fe921fb;
/// Up to these, the small multiples 1, 2, 3 and 4 of π/2 (3π/4, 5π/4, 7π/4, 9π/4).
const SMALL_MULTIPLE_HIGH: [u32; 4] = [0x4002d97c, 0x400f6a7a, 0x4015fdbc, 0x401c463b];
/// |x| ≲ 2²⁰·π/2: one rounding of x·2/π (beyond: the multi-word reduction).
const MEDIUM_HIGH: u32 = 0x413921fb;
/// ∞ and NaN.
const NON_FINITE_HIGH: u32 = 0x7ff00000;
/// sincos returns (x, 1) below this (|x| < 2⁻²⁷·√2).
const SINCOS_TINY_HIGH: u32 = 0x3e46a09e;

/// The high word of |x|, on which libm branches.
#[inline(always)]
fn high_word(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32 & 0x7fff_ffff
}

/// All ones where `condition` holds, else 0 (a vector comparison's mask).
#[inline(always)]
fn mask(condition: bool) -> u64 {
    u64::from(condition).wrapping_neg()
}

/// a where `mask` is all ones, b where it is 0, by bits (a vector blend, no branch).
#[inline(always)]
fn select(mask: u64, a: f64, b: f64) -> f64 {
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

/// (sin, cos) of every lane before libm's tiny and non-finite cases, and whether some lane needs
/// libm's own reduction. Written as straight lane arithmetic on masks, so that the compiler keeps
/// it in vectors.
#[inline(always)]
fn sin_cos_reduced<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L], bool) {
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    let mut beyond = 0u64;
    for i in 0..L {
        let x = x[i];
        let ix = u64::from(high_word(x));
        // The multiple k of π/2 that libm subtracts: 0 up to π/4; beyond, the rounding of x·2/π
        // (the medium path's), which is also the thresholds' choice up to 9π/4 except in narrow
        // bands at their edges (the thresholds compare high words only): there, and where libm
        // sends an argument near a multiple of π/2 to the medium path, the lane takes libm.
        let no_reduction = mask(ix <= u64::from(PIO4_HIGH));
        let rounded = x * INV_PIO2 + TO_INT;
        let k = select(no_reduction, 0.0, rounded - TO_INT);
        let by_thresholds = mask(ix <= u64::from(SMALL_MULTIPLE_HIGH[3])) & !no_reduction;
        let small = 1
            + u64::from(ix > u64::from(SMALL_MULTIPLE_HIGH[0]))
            + u64::from(ix > u64::from(SMALL_MULTIPLE_HIGH[1]))
            + u64::from(ix > u64::from(SMALL_MULTIPLE_HIGH[2]));
        // |k| from the low bits of |x|·2/π + 1.5·2⁵² (rounding is symmetric).
        let rounded_abs = (x.abs() * INV_PIO2 + TO_INT).to_bits() & 7;
        let near_multiple = mask(
            (ix <= u64::from(SMALL_MULTIPLE_HIGH[1])) & ((ix & 0xfffff) == 0x921fb)
                | (ix == 0x4012d97c)
                | (ix == 0x401921fb),
        );
        let r = x - k * PIO2_1;
        let w = k * PIO2_1T;
        let y0 = r - w;
        let y1 = (r - y0) - w;
        // The medium path reduces once more where the first round cancelled more than 16 bits.
        let exponent_drop = (ix >> 20).wrapping_sub((y0.to_bits() >> 52) & 0x7ff) as i64;
        let medium = mask(ix < u64::from(NON_FINITE_HIGH)) & !no_reduction & !by_thresholds;
        beyond |= by_thresholds & (near_multiple | mask(rounded_abs != small))
            | medium & mask(exponent_drop > 16 || ix >= u64::from(MEDIUM_HIGH));

        // k_sin (both forms: y = 0 without reduction, y1 with) and k_cos.
        let z = y0 * y0;
        let w = z * z;
        let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
        let v = z * y0;
        let s = select(
            no_reduction,
            y0 + v * (S[0] + z * r),
            y0 - ((z * (0.5 * y1 - v * r) - y1) - v * S[0]),
        );
        let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        let c = w + (((1.0 - w) - hz) + (z * r - y0 * y1));

        // The quadrant k mod 4, from the low bits of k + 1.5·2⁵² (exact for |k| < 2⁵¹): odd
        // swaps sin and cos, 2 and 3 negate the sine, 1 and 2 the cosine.
        let quadrant = (k + TO_INT).to_bits() & 3;
        let swap = (quadrant & 1).wrapping_neg();
        let (s, c) = (select(swap, c, s), select(swap, s, c));
        sin[i] = f64::from_bits(s.to_bits() ^ ((quadrant & 2) << 62));
        cos[i] = f64::from_bits(c.to_bits() ^ (((quadrant ^ (quadrant >> 1)) & 1) << 63));
    }
    (sin, cos, beyond != 0)
}

/// `libm::sincos` of every lane, with its bits.
// x − x as libm writes it: NaN for ∞, a NaN argument's own NaN.
#[allow(clippy::eq_op)]
#[inline(always)]
pub fn sin_cos<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    let (mut sin, mut cos, any_beyond) = sin_cos_reduced(x);
    for i in 0..L {
        let ix = high_word(x[i]);
        if ix < SINCOS_TINY_HIGH {
            (sin[i], cos[i]) = (x[i], 1.0);
        }
        if ix >= NON_FINITE_HIGH {
            (sin[i], cos[i]) = (x[i] - x[i], x[i] - x[i]);
        }
    }
    if any_beyond {
        sin_cos_beyond(x, &mut sin, &mut cos);
    }
    (sin, cos)
}

/// libm for the lanes it reduces further.
#[cold]
#[inline(never)]
fn sin_cos_beyond<const L: usize>(x: &[f64; L], sin: &mut [f64; L], cos: &mut [f64; L]) {
    for i in 0..L {
        let ix = high_word(x[i]);
        if ix > PIO4_HIGH && ix < NON_FINITE_HIGH {
            (sin[i], cos[i]) = libm::sincos(x[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Checks every value in blocks of 4 and 2 lanes (each value in every lane position,
    /// beside others of every kind) against libm.
    fn check(values: &[f64]) {
        for start in 0..values.len() {
            let x4: [f64; 4] = std::array::from_fn(|i| values[(start + 5 * i) % values.len()]);
            let (s4, c4) = sin_cos(&x4);
            for i in 0..4 {
                let (s, c) = libm::sincos(x4[i]);
                assert!(
                    same(s4[i], s) && same(c4[i], c),
                    "sincos({:e}) = ({:e}, {:e}), libm ({s:e}, {c:e})",
                    x4[i],
                    s4[i],
                    c4[i]
                );
                // sincos's sine is sin's (below 2⁻²⁶ its polynomial rounds to x, sin's answer).
                assert!(
                    same(s, libm::sin(x4[i])),
                    "libm sincos vs sin at {:e}",
                    x4[i]
                );
            }
            let x2 = [x4[0], x4[1]];
            let (s2, c2) = sin_cos(&x2);
            for i in 0..2 {
                let (s, c) = libm::sincos(x2[i]);
                assert!(same(s2[i], s) && same(c2[i], c), "{:e}", x2[i]);
            }
        }
    }

    #[test]
    fn two_over_pi_is_libms() {
        assert_eq!(INV_PIO2.to_bits(), 0x3FE4_5F30_6DC9_C883);
    }

    /// Every threshold of libm's branches, the multiples of π/4 and their neighbours a few ulps
    /// and a few high-word steps away, both signs, and the special values.
    #[test]
    fn every_branch_edge_has_libm_bits() {
        let mut edges = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NAN,
            f64::MAX,
            1e300,
        ];
        let highs = [
            SINCOS_TINY_HIGH,
            0x3e500000, // libm's sin returns x below it
            PIO4_HIGH,
            SMALL_MULTIPLE_HIGH[0],
            SMALL_MULTIPLE_HIGH[1],
            SMALL_MULTIPLE_HIGH[2],
            SMALL_MULTIPLE_HIGH[3],
            MEDIUM_HIGH,
            0x3ff921fb,
            0x400921fb,
            0x4012d97c,
            0x401921fb,
        ];
        for high in highs {
            for dh in [-1i64, 0, 1] {
                let h = (i64::from(high) + dh) as u64;
                for low in [0u64, 1, 0x5444_2d18, 0x7fff_ffff, 0xffff_ffff] {
                    edges.push(f64::from_bits((h << 32) | low));
                }
            }
        }
        for m in 1..=40 {
            let x = f64::from(m) * std::f64::consts::FRAC_PI_4;
            for d in -3i64..=3 {
                edges.push(f64::from_bits((x.to_bits() as i64 + d) as u64));
            }
        }
        // Close to multiples of π/2 far out: the second and third reduction rounds.
        edges.extend([
            6381956970095103.0 * 2f64.powi(797),
            5.319372648326541e+255,
            1e5 * std::f64::consts::PI,
        ]);
        // Off multiples of π/2 by 2⁻¹⁴ to 2⁻⁵² of themselves: every exponent drop of the first
        // round, across libm's 16 and 49 for the second and third.
        for k in [3.0, 5.0, 7.0, 11.0, 100.0, 1001.0, 65537.0, 1e6] {
            for e in 14..=52 {
                let x = k * std::f64::consts::FRAC_PI_2;
                edges.push(x + x * 2f64.powi(-e));
            }
        }
        // A first round that cancelled exactly 17 bits, where libm's second round changes the
        // result's last bit (3 of 1.4 million such arguments near k·π/2 in a search).
        edges.extend(
            [
                0x40e0_5fd4_abcb_ba31,
                0x40e0_a33f_c7d0_609c,
                0x40e1_27fc_00f4_834e,
            ]
            .map(f64::from_bits),
        );
        let with_negatives: Vec<f64> = edges.iter().flat_map(|&x| [x, -x]).collect();
        check(&with_negatives);
    }

    /// Random arguments: uniform over the joints' and the sinusoids' ranges, and log-uniform over
    /// every magnitude.
    #[test]
    fn random_arguments_have_libm_bits() {
        let mut rng = Pcg64::seed_from_u64(41);
        let values: Vec<f64> = (0..60_000)
            .map(|k| match k % 3 {
                0 => rng.random_range(-8.0..8.0),
                1 => rng.random_range(-2000.0..2000.0),
                _ => {
                    let x = 10f64.powf(rng.random_range(-320.0..308.0));
                    if rng.random::<bool>() {
                        x
                    } else {
                        -x
                    }
                }
            })
            .collect();
        for chunk in values.chunks(997) {
            check(chunk);
        }
    }
}
