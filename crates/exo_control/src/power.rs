//! Real odd-root powers.
//!
//! The paper's x^(p/q) with q odd is the *real* root: x^(p/q) = sign(x)^p |x|^(p/q). So
//! e^(2/5) ≥ 0 (p even), e^(1/3) keeps the sign of e (p odd), and e^(−2/3) > 0. `f64::powf` would
//! return NaN for every negative base instead.

use crate::ControlError;

/// x ↦ x^(num/den) for an odd denominator, with the exponent and its parity precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OddRootPower {
    exponent: f64,
    keeps_sign: bool,
}

impl OddRootPower {
    /// The power num/den; `den` must be odd and positive, so the real root exists for x < 0.
    pub fn new(num: i64, den: i64) -> Result<Self, ControlError> {
        if den <= 0 || den % 2 == 0 {
            return Err(ControlError::InvalidGain {
                table: String::new(),
                field: "exponent denominator",
                rule: "must be a positive odd integer",
                got: den.to_string(),
            });
        }
        Ok(Self {
            exponent: num as f64 / den as f64,
            keeps_sign: num % 2 != 0,
        })
    }

    /// The exponent num/den as a float.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// x^(num/den), real.
    #[inline]
    pub fn apply(&self, x: f64) -> f64 {
        let magnitude = x.abs().powf(self.exponent);
        if self.keeps_sign && x < 0.0 {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// |x|^(1/den) for a fixed odd `den`: one root shared by every power x^(k/den) of the same base,
/// so that a control step pays one root per base instead of one per exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OddRoot {
    den: i64,
}

impl OddRoot {
    /// The root of odd degree `den` ≥ 1.
    pub fn new(den: i64) -> Result<Self, ControlError> {
        OddRootPower::new(1, den)?;
        Ok(Self { den })
    }

    /// The degree.
    pub fn degree(&self) -> i64 {
        self.den
    }

    /// |x|^(1/den), to within 1 ulp (faithfully rounded; tested against double-double powers).
    #[inline(always)]
    pub fn root(&self, x: f64) -> f64 {
        odd_root(self.den, x)
    }

    /// x^(k/den) from `root` = |x|^(1/den): sign(x)^k · root^k (real odd-root power), k ≥ 0.
    #[inline(always)]
    pub fn power(x: f64, root: f64, k: i64) -> f64 {
        let e = k.unsigned_abs();
        let mut magnitude = if e < 16 {
            // The products of exponentiation by squaring below, in the same order (so the same
            // bits), without its loop. With k a compile-time constant the factors of 1 fold away
            // (x · 1 is exact), leaving the bare products.
            let r2 = root * root;
            let r4 = r2 * r2;
            let r8 = r4 * r4;
            let pick = |bit: u64, factor: f64| if e & bit != 0 { factor } else { 1.0 };
            pick(1, root) * pick(2, r2) * pick(4, r4) * pick(8, r8)
        } else {
            powi_small(root, e)
        };
        if k < 0 {
            magnitude = 1.0 / magnitude;
        }
        if k % 2 != 0 && x < 0.0 {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// |x|^(1/den) for an odd `den` ≥ 1 (the body of [`OddRoot::root`]). Inlined, so that a
/// compile-time `den` leaves only its own branch.
#[inline(always)]
pub(crate) fn odd_root(den: i64, x: f64) -> f64 {
    let m = x.abs();
    if den == 1 || m == 0.0 {
        return m;
    }
    // Beyond 1e±300 (and for ∞, NaN) the root is exp(ln m / den).
    if !in_newton_range(m) {
        return root_by_logarithm(den, m);
    }
    // Newton steps instead of exp(ln m / den): no libm call, 18 % fewer instructions in the
    // sliding law (callgrind; its wall time is unchanged, the roots' latency chain is as long),
    // and more accurate: exp(ln m / den) is off by up to 14 ulp over 1e-14..1e4, ~300 near
    // 1e-300.
    match den {
        3 => newton_root::<3>(m),
        5 => newton_root::<5>(m),
        7 => newton_root::<7>(m),
        9 => newton_root::<9>(m),
        _ => root_by_logarithm(den, m),
    }
}

/// exp(ln m / den): the rare path, kept out of line.
#[cold]
#[inline(never)]
fn root_by_logarithm(den: i64, m: f64) -> f64 {
    (m.ln() * (1.0 / den as f64)).exp()
}

/// r^n by squaring; with n a constant the compiler writes out the few multiplications.
#[inline(always)]
fn powi_small(r: f64, n: u64) -> f64 {
    let (mut base, mut e, mut p) = (r, n, 1.0);
    while e > 0 {
        if e & 1 == 1 {
            p *= base;
        }
        base *= base;
        e >>= 1;
    }
    p
}

/// m^(1/N) for m in [1e-300, 1e300]: a guess for r = m^(−1/N) from the bit pattern (the
/// exponent field divided by −N, about 3.5 % off), division-free third-order steps on r
/// (δ = 1 − m rᴺ, r ← r (1 + δ/N + (N+1)/(2N²) δ²): 3.5 % → 1e-9 in two steps), then one
/// Newton step on y = m r^(N−1) itself, which also removes the rounding of that product.
/// Few steps matter more than few operations: the roots of a control step depend on each other
/// (s needs the roots of e1 and e2), so their latency adds up.
#[inline(always)]
fn newton_root<const N: u32>(m: f64) -> f64 {
    let mut r = root_guess::<N>(m);
    for _ in 0..root_steps::<N>() {
        r = root_step::<N>(m, r);
    }
    root_final::<N>(m, r)
}

/// The bit-pattern guess for m^(−1/N). It and the steps below are the phases of [`newton_root`],
/// each a function of one lane, so that `crate::lanes` runs each phase for all joints side by
/// side with the same operations (so the same bits).
#[inline(always)]
pub(crate) fn root_guess<const N: u32>(m: f64) -> f64 {
    // m's bits are < 2^63, and the guess lies in [2^61, 2^63), so the casts through i64 are
    // single instructions.
    root_guess_with::<N>(m, |bits| bits as i64 as f64, |guess| guess as i64 as u64)
}

/// [`root_guess`] with its two conversions given: `to_f64` of m's bits (< 2^63), rounded to
/// nearest, and `to_bits` of the guess (an integer-valued float in [2^61, 2^63)), exact. The
/// lanes pass a second one that vectorizes (`crate::lanes`).
#[inline(always)]
pub(crate) fn root_guess_with<const N: u32>(
    m: f64,
    to_f64: impl Fn(u64) -> f64,
    to_bits: impl Fn(f64) -> u64,
) -> f64 {
    const ONE_BITS: f64 = 0x3FF0_0000_0000_0000_u64 as f64;
    // Lowers the guess by 2^-4 of an exponent step: centres its error (measured 3.6 % → 3.3 %).
    const CENTRING_BITS: f64 = (1_u64 << 48) as f64;
    let c1 = 1.0 / f64::from(N);
    let guess_bits = ONE_BITS * (1.0 + c1) - to_f64(m.to_bits()) * c1 - CENTRING_BITS;
    f64::from_bits(to_bits(guess_bits))
}

/// How many third-order steps: two leave < 1 ulp after the final one for N ≤ 5; 7 and 9 need a
/// third (tested).
#[inline(always)]
pub(crate) const fn root_steps<const N: u32>() -> usize {
    if N <= 5 {
        2
    } else {
        3
    }
}

/// One division-free third-order step on r ≈ m^(−1/N).
#[inline(always)]
pub(crate) fn root_step<const N: u32>(m: f64, r: f64) -> f64 {
    let n = f64::from(N);
    let (c1, c2) = (1.0 / n, (n + 1.0) / (2.0 * n * n));
    let delta = 1.0 - (m * r) * powi_small(r, u64::from(N - 1));
    r + (r * delta) * (c1 + delta * c2)
}

/// The final Newton step on y = m r^(N−1) ≈ m^(1/N).
#[inline(always)]
pub(crate) fn root_final<const N: u32>(m: f64, r: f64) -> f64 {
    let c1 = 1.0 / f64::from(N);
    let r_n_minus_1 = powi_small(r, u64::from(N - 1));
    let y = m * r_n_minus_1;
    y - (powi_small(y, u64::from(N)) - m) * (r_n_minus_1 * c1)
}

/// Whether [`odd_root`] takes the Newton steps for |x| = m (the bit-pattern guess needs a
/// normal m, and m^(±1) must not overflow in the steps); 0, ∞ and NaN are outside.
#[inline(always)]
pub(crate) fn in_newton_range(m: f64) -> bool {
    (1e-300..=1e300).contains(&m)
}

/// sgn(x) with sgn(0) = 0.
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;

    /// a·b as an unevaluated sum hi + lo (error-free product through fma).
    fn two_product(a: f64, b: f64) -> (f64, f64) {
        let hi = a * b;
        (hi, a.mul_add(b, -hi))
    }

    /// y^n in double-double (relative error ~1e-31), enough to tell on which side of m it lies.
    fn pow_dd(y: f64, n: i64) -> (f64, f64) {
        let (mut hi, mut lo) = (y, 0.0);
        for _ in 1..n {
            let (p, e) = two_product(hi, y);
            let e = e + lo * y;
            hi = p + e;
            lo = e - (hi - p);
        }
        (hi, lo)
    }

    fn below(a: (f64, f64), m: f64) -> bool {
        a.0 < m || (a.0 == m && a.1 < 0.0)
    }

    /// The true root lies strictly between the neighbours of the computed one: < 1 ulp error.
    fn assert_within_one_ulp(root: &OddRoot, m: f64) {
        let y = root.root(m);
        let (prev, next) = (
            f64::from_bits(y.to_bits() - 1),
            f64::from_bits(y.to_bits() + 1),
        );
        let n = root.degree();
        assert!(
            below(pow_dd(prev, n), m) && !below(pow_dd(next, n), m),
            "{m:e}^(1/{n}) = {y:e} is not within 1 ulp"
        );
    }

    #[test]
    fn roots_are_within_one_ulp_of_the_true_root() {
        let mut rng = Pcg64::seed_from_u64(21);
        // (Degree 11 and up take exp(ln m / den), which fails this test: ~10 ulp at 1e-7.)
        for den in [3, 5, 7, 9] {
            let root = OddRoot::new(den).unwrap();
            for _ in 0..20_000 {
                // Half over every normal magnitude, half over the loop's range.
                let exponent = if rng.random_bool(0.5) {
                    rng.random_range(-300.0..300.0)
                } else {
                    rng.random_range(-14.0..4.0)
                };
                assert_within_one_ulp(&root, 10f64.powf(exponent));
            }
            for m in [1e-300, 1.0, 8.0, 32.0, 1e300] {
                assert_within_one_ulp(&root, m);
            }
        }
    }

    #[test]
    fn roots_are_real_odd_roots_at_the_edges() {
        for den in [1, 3, 5, 9, 11] {
            let root = OddRoot::new(den).unwrap();
            let n = den as i32;
            assert_eq!(root.root(0.0), 0.0);
            assert_eq!(root.root(-0.0), 0.0);
            assert_eq!(
                root.root(-2f64.powi(n)),
                2.0,
                "|x|^(1/{den}) of a negative x"
            );
            assert_eq!(root.root(f64::INFINITY), f64::INFINITY);
            assert!(root.root(f64::NAN).is_nan());
            // Beyond 1e±300 (subnormals included): exp(ln m / den), checked against powf.
            for m in [4e-320_f64, f64::MIN_POSITIVE, 1e-301, 1e301, f64::MAX] {
                let expected = m.powf(1.0 / f64::from(n));
                assert!(
                    (root.root(m) - expected).abs() <= 1e-13 * expected,
                    "{m:e}, {den}"
                );
            }
        }
    }

    #[test]
    fn small_powers_have_the_bits_of_exponentiation_by_squaring() {
        let mut rng = Pcg64::seed_from_u64(22);
        for _ in 0..2000 {
            let x: f64 = rng.random_range(-2.0..2.0);
            let root = x.abs().powf(0.2);
            for k in -20..=20_i64 {
                let mut expected = powi_small(root, k.unsigned_abs());
                if k < 0 {
                    expected = 1.0 / expected;
                }
                if k % 2 != 0 && x < 0.0 {
                    expected = -expected;
                }
                let got = OddRoot::power(x, root, k);
                assert_eq!(got.to_bits(), expected.to_bits(), "x = {x}, k = {k}");
            }
        }
        // And the squaring itself against repeated multiplication.
        for k in 0..=20 {
            let naive = (0..k).fold(1.0, |p, _| p * 1.1);
            assert!((powi_small(1.1, k) - naive).abs() <= 1e-14 * naive, "{k}");
        }
    }
}
