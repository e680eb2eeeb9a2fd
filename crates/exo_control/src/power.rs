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
