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
/// so that a control step pays one transcendental call per base instead of one per exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OddRoot {
    den: i64,
    inv_den: f64,
}

impl OddRoot {
    /// The root of odd degree `den` ≥ 1.
    pub fn new(den: i64) -> Result<Self, ControlError> {
        OddRootPower::new(1, den)?;
        Ok(Self {
            den,
            inv_den: 1.0 / den as f64,
        })
    }

    /// The degree.
    pub fn degree(&self) -> i64 {
        self.den
    }

    /// |x|^(1/den).
    #[inline]
    pub fn root(&self, x: f64) -> f64 {
        let m = x.abs();
        if self.den == 1 || m == 0.0 {
            m
        } else {
            // exp(ln|x| / den): measured 11 ns here, against 16 ns for powf and 17 ns for cbrt.
            (m.ln() * self.inv_den).exp()
        }
    }

    /// x^(k/den) from `root` = |x|^(1/den): sign(x)^k · root^k (real odd-root power), k ≥ 0.
    #[inline]
    pub fn power(x: f64, root: f64, k: i64) -> f64 {
        // Exponentiation by squaring: the exponents here are small (≤ 9), and this inlines where
        // powi is a library call.
        let (mut base, mut e, mut magnitude) = (root, k.unsigned_abs(), 1.0);
        while e > 0 {
            if e & 1 == 1 {
                magnitude *= base;
            }
            base *= base;
            e >>= 1;
        }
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
