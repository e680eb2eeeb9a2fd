//! Gains of the controller and of the observers, with the paper's admissibility conditions.

use serde::Deserialize;

use crate::ControlError;

/// Non-singular terminal sliding-mode controller gains (eqs 19-21, Table 1).
///
/// s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NtsmcGains {
    /// Numerator of the velocity exponent m1/n1.
    pub m1: i64,
    /// Denominator of the velocity exponent m1/n1.
    pub n1: i64,
    /// Numerator of the small-error exponent m2/n2.
    pub m2: i64,
    /// Denominator of m2/n2.
    pub n2: i64,
    /// Numerator of the large-error exponent m3/n3.
    pub m3: i64,
    /// Denominator of m3/n3.
    pub n3: i64,
    /// Sliding-surface coefficient a (> 0).
    pub a: f64,
    /// Sliding-surface coefficient b (> 0).
    pub b: f64,
    /// Width η of the singularity-avoiding function φ (eq 20), > 0.
    pub eta: f64,
    /// Switching gain k1 (> 0), in rad/s².
    pub k1: f64,
}

/// Fixed-time disturbance observer gains (eq 16).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FtdoGains {
    /// λ1: gain of the s/‖s‖^½ term; needs λ1 > √(2g).
    pub lambda1: f64,
    /// λ2: gain of the s‖s‖^(p−1) term (> 0).
    pub lambda2: f64,
    /// p > 1: exponent of the fixed-time term.
    pub p: f64,
    /// g: gain of the integral (super-twisting) term; needs g > 4L.
    pub g: f64,
}

/// Finite-time disturbance observer gains (section 4.2, after Dong et al. 2017).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FtoGains {
    /// Gain of the s/‖s‖^½ term.
    pub kf1: f64,
    /// Gain of the linear term.
    pub kf2: f64,
    /// Gain of the integrated s/‖s‖ term.
    pub kf3: f64,
    /// Gain of the integrated linear term.
    pub kf4: f64,
}

fn invalid(field: &'static str, rule: &'static str, got: impl ToString) -> ControlError {
    ControlError::InvalidGain {
        table: String::new(),
        field,
        rule,
        got: got.to_string(),
    }
}

/// Fails unless `value` is finite and > 0.
pub(crate) fn check_positive(field: &'static str, value: f64) -> Result<(), ControlError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, "must be finite and > 0", value))
    }
}

impl NtsmcGains {
    /// Checks the conditions stated under eq (19) and eq (21).
    pub fn validate(&self) -> Result<(), ControlError> {
        for (field, v) in [
            ("m1", self.m1),
            ("n1", self.n1),
            ("m2", self.m2),
            ("n2", self.n2),
            ("m3", self.m3),
            ("n3", self.n3),
        ] {
            if v <= 0 || v % 2 == 0 {
                return Err(invalid(field, "must be a positive odd integer", v));
            }
        }
        let r1 = self.m1 as f64 / self.n1 as f64;
        let r2 = self.m2 as f64 / self.n2 as f64;
        let r3 = self.m3 as f64 / self.n3 as f64;
        // Exact integer comparisons of the ratios: 1 < m2/n2 < m1/n1 < m3/n3 < 2.
        let ordered = self.n2 < self.m2
            && self.m2 * self.n1 < self.m1 * self.n2
            && self.m1 * self.n3 < self.m3 * self.n1
            && self.m3 < 2 * self.n3;
        if !ordered {
            return Err(invalid(
                "m1..n3",
                "need 1 < m2/n2 < m1/n1 < m3/n3 < 2",
                format!("m2/n2 = {r2:.4}, m1/n1 = {r1:.4}, m3/n3 = {r3:.4}"),
            ));
        }
        if self.n1 * self.n1 * self.m3 >= self.m1 * self.m1 * self.n3 {
            return Err(invalid(
                "m1..n3",
                "need n1² m3 / (m1² n3) < 1",
                (self.n1 * self.n1 * self.m3) as f64 / (self.m1 * self.m1 * self.n3) as f64,
            ));
        }
        check_positive("a", self.a)?;
        check_positive("b", self.b)?;
        check_positive("eta", self.eta)?;
        check_positive("k1", self.k1)
    }
}

impl FtdoGains {
    /// Checks p > 1, λ2 > 0, g > 0 and λ1 > √(2g) (Lemma 2). The condition g > 4L involves the
    /// disturbance-rate bound L and is checked by [`crate::FixedTimeBounds::compute`].
    pub fn validate(&self) -> Result<(), ControlError> {
        check_positive("lambda2", self.lambda2)?;
        check_positive("g", self.g)?;
        check_positive("lambda1", self.lambda1)?;
        if !(self.p.is_finite() && self.p > 1.0) {
            return Err(invalid("p", "must be finite and > 1", self.p));
        }
        if self.lambda1 <= (2.0 * self.g).sqrt() {
            return Err(invalid(
                "lambda1",
                "need lambda1 > sqrt(2 g)",
                format!(
                    "lambda1 = {}, sqrt(2 g) = {:.4}",
                    self.lambda1,
                    (2.0 * self.g).sqrt()
                ),
            ));
        }
        Ok(())
    }
}

impl FtoGains {
    /// All four gains must be finite and > 0.
    pub fn validate(&self) -> Result<(), ControlError> {
        check_positive("kf1", self.kf1)?;
        check_positive("kf2", self.kf2)?;
        check_positive("kf3", self.kf3)?;
        check_positive("kf4", self.kf4)
    }
}
