//! The joints side by side in SIMD lanes: fixed-width blocks of [`LANES`] values on which each
//! phase of the sliding law runs one operation for every lane, branch-free, so that the compiler
//! turns it into vector instructions (SSE2 f64x2 on any x86-64, AVX2 f64x4 where
//! [`crate::dispatch`] finds it, NEON f64x2 on aarch64, scalar code elsewhere).
//!
//! Bits: every lane runs the scalar code's operations in the scalar code's order (IEEE add, mul,
//! div and sqrt are exact in vector form too, and Rust never contracts a multiply and an add into
//! an FMA), so each lane's result is the scalar result bit for bit (tested against the scalar
//! functions in `controller.rs` and here).

use exo_model::JointVectorN;

use crate::power::{in_newton_range, odd_root, root_final, root_guess_with, root_step, root_steps};

/// Lanes per block with AVX2: the paper's five joints (and every N ≤ 8) in one block, two f64x4.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) const WIDE_LANES: usize = 8;

/// Lanes per block with the baseline's f64x2 (SSE2, NEON): the paper's five joints in three
/// vectors. Instructions per 4.1 period with `EXO_SIMD=baseline` (callgrind,
/// `bench/instructions.sh`): 7,940 with six lanes, 8,323 with eight (four vectors), 8,831 with
/// two blocks of four, against 8,355 for the scalar law.
pub(crate) const NARROW_LANES: usize = 6;

/// One block of L joint values.
pub(crate) type Lanes<const L: usize> = [f64; L];

/// The value of the lanes beyond the last joint: 1 has a finite root of every degree and finite
/// integer powers of either sign, so the padded lanes raise no ∞ or NaN; their results are dropped.
const PADDING: f64 = 1.0;

/// Joints `start..start + L` of `v`, padded.
#[inline(always)]
pub(crate) fn load<const L: usize, const N: usize>(v: &JointVectorN<N>, start: usize) -> Lanes<L> {
    std::array::from_fn(|i| if start + i < N { v[start + i] } else { PADDING })
}

/// Writes the lanes that are joints back into `v` from joint `start` on.
#[inline(always)]
pub(crate) fn store<const L: usize, const N: usize>(
    lanes: &Lanes<L>,
    v: &mut JointVectorN<N>,
    start: usize,
) {
    for (i, value) in lanes.iter().enumerate().take(N.saturating_sub(start)) {
        v[start + i] = *value;
    }
}

/// f applied to every lane.
#[inline(always)]
pub(crate) fn map<const L: usize>(a: &Lanes<L>, f: impl Fn(f64) -> f64) -> Lanes<L> {
    let mut out = [0.0; L];
    for i in 0..L {
        out[i] = f(a[i]);
    }
    out
}

/// f applied to every pair of lanes.
#[inline(always)]
pub(crate) fn zip<const L: usize>(
    a: &Lanes<L>,
    b: &Lanes<L>,
    f: impl Fn(f64, f64) -> f64,
) -> Lanes<L> {
    let mut out = [0.0; L];
    for i in 0..L {
        out[i] = f(a[i], b[i]);
    }
    out
}

/// |x|^(1/den) in every lane, each lane's bits those of [`odd_root`].
#[inline(always)]
pub(crate) fn odd_roots<const L: usize>(den: i64, x: &Lanes<L>) -> Lanes<L> {
    let m = map(x, f64::abs);
    match den {
        1 => m,
        3 => newton_roots::<3, L>(&m),
        5 => newton_roots::<5, L>(&m),
        7 => newton_roots::<7, L>(&m),
        9 => newton_roots::<9, L>(&m),
        _ => map(&m, |m| odd_root(den, m)),
    }
}

/// [`odd_root`]'s Newton path for every lane, with no select in the vectors: a zero error (common)
/// comes out of the steps as +0, as `odd_root` returns it (y = 0 · r^(N−1) with r finite); the
/// other lanes outside the range (tiny, huge, ∞, NaN: rare) run the steps on their own value,
/// whose ∞ or NaN raise no trap (floating-point exceptions are masked), and then take
/// `odd_root`'s result one at a time.
#[inline(always)]
fn newton_roots<const D: u32, const L: usize>(m: &Lanes<L>) -> Lanes<L> {
    let mut r = map(m, lane_guess::<D>);
    for _ in 0..root_steps::<D>() {
        r = zip(m, &r, root_step::<D>);
    }
    let mut y = zip(m, &r, root_final::<D>);
    // A fold with `&` rather than `all`: no early exit, so one vector test.
    let all_inside = m
        .iter()
        .fold(true, |all, &m| all & (in_newton_range(m) | (m == 0.0)));
    if !all_inside {
        fix_outside::<D, L>(m, &mut y);
    }
    y
}

/// The lanes outside the Newton range, one at a time.
#[cold]
#[inline(never)]
fn fix_outside<const D: u32, const L: usize>(m: &Lanes<L>, y: &mut Lanes<L>) {
    for (y, &m) in y.iter_mut().zip(m) {
        if !in_newton_range(m) {
            *y = odd_root(i64::from(D), m);
        }
    }
}

/// [`root_guess`] with its second cast replaced by [`integer_f64_to_bits`].
#[inline(always)]
fn lane_guess<const D: u32>(m: f64) -> f64 {
    root_guess_with::<D>(m, |bits| bits as i64 as f64, integer_f64_to_bits)
}

/// `d as i64 as u64` for an integer-valued d in [2^52, 2^63), exactly: the mantissa with its
/// implicit bit, shifted by the exponent beyond 52 (a per-lane shift, one AVX2 instruction; the
/// cast has no vector form before AVX-512). Every guess of [`root_guess_with`] lies in [2^61,
/// 2^63) whatever the lane holds, so the guess is the scalar one (tested). Measured per 4.1
/// period: −62 instructions with AVX2, −115 with SSE2, against the cast; an exact emulation of
/// the other cast (u64 → f64) from vector operations cost 10 more with AVX2, so it stays a cast.
#[inline(always)]
fn integer_f64_to_bits(d: f64) -> u64 {
    let bits = d.to_bits();
    let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
    mantissa.wrapping_shl(((bits >> 52) & 0x7FF).wrapping_sub(1075) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::power::root_guess;

    /// Every lane's bits are the scalar root's, inside and outside the Newton range, with any mix
    /// of the two in one block.
    #[test]
    fn lane_roots_have_the_scalar_bits() {
        let values = [
            0.0,
            -0.0,
            1e-320,
            1e-301,
            1e-300,
            3.7e-12,
            -0.25,
            1.0,
            8.0,
            -1e4,
            1e300,
            1e301,
            f64::INFINITY,
            f64::NAN,
            2.5e-7,
            -123.456,
        ];
        for den in [1, 3, 5, 7, 9, 11] {
            for start in 0..values.len() {
                let x: Lanes<WIDE_LANES> =
                    std::array::from_fn(|i| values[(start + 3 * i) % values.len()]);
                let lanes = odd_roots(den, &x);
                for (got, x) in lanes.iter().zip(x) {
                    let want = odd_root(den, x.abs());
                    assert!(
                        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                        "{x:e}^(1/{den}): lanes {got:e}, scalar {want:e}"
                    );
                }
            }
        }
    }

    /// The guess with the shift in place of the cast is the scalar guess, for every lane value
    /// (the guess lies in [2^61, 2^63) for any bits of a non-negative m).
    #[test]
    fn lane_guess_is_the_scalar_guess() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(23);
        let edges = [
            0,
            1,
            0x7FF0_0000_0000_0000,
            0x7FF8_0000_0000_0000,
            (1 << 63) - 1,
        ];
        let random = (0..200_000).map(|_| rng.random::<u64>() >> 1);
        for bits in edges.into_iter().chain(random) {
            let m = f64::from_bits(bits);
            for (got, want) in [
                (lane_guess::<3>(m), root_guess::<3>(m)),
                (lane_guess::<5>(m), root_guess::<5>(m)),
                (lane_guess::<7>(m), root_guess::<7>(m)),
                (lane_guess::<9>(m), root_guess::<9>(m)),
            ] {
                assert_eq!(got.to_bits(), want.to_bits(), "m = {m:e}");
            }
        }
        // And the shift is the cast over its whole range, not only at the guesses.
        for _ in 0..200_000 {
            let d = rng.random_range(2f64.powi(52)..2f64.powi(63)).trunc();
            assert_eq!(integer_f64_to_bits(d), d as i64 as u64, "{d:e}");
        }
    }

    /// Loading pads with finite values and storing writes back only the joints.
    #[test]
    fn load_and_store_keep_the_joints() {
        let v = JointVectorN::<5>::from_fn(|i, _| i as f64 + 0.5);
        let lanes: Lanes<WIDE_LANES> = load(&v, 0);
        assert_eq!(&lanes[..5], v.as_slice());
        assert!(lanes[5..].iter().all(|&x| x == PADDING));
        let mut back = JointVectorN::<5>::zeros();
        store(&lanes, &mut back, 0);
        assert_eq!(back, v);
        // A second block of nine joints: one joint, seven padded lanes.
        let nine = JointVectorN::<9>::from_fn(|i, _| -(i as f64));
        let second: Lanes<WIDE_LANES> = load(&nine, WIDE_LANES);
        assert_eq!(second[0], -8.0);
        assert!(second[1..].iter().all(|&x| x == PADDING));
        let mut out = JointVectorN::<9>::zeros();
        store(&load::<WIDE_LANES, 9>(&nine, 0), &mut out, 0);
        store(&second, &mut out, WIDE_LANES);
        assert_eq!(out, nine);
    }
}
