//! The paper's fixed-time settling bounds (eqs 18, 43, 44, 47, 48).

use crate::gains::{check_positive, FtdoGains, NtsmcGains};
use crate::ControlError;

/// Settling-time bounds of the observer, the reaching phase and the sliding phase (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedTimeBounds {
    /// ε* = (n^¼ λ1/λ2)^(1/(p+½)), the ε that minimises T_o (Lemma 2).
    pub epsilon: f64,
    /// Observer bound T_o (eq 18), reading the printed factor 1 − √(2g/λ1) as 1 − √(2g)/λ1
    /// (the printed form is negative for the paper's own gains).
    pub t_observer: f64,
    /// Reaching time outside the φ region, T_r1 (eq 43).
    pub t_reach_outer: f64,
    /// Time to leave the φ region, T_r2 (eq 44).
    pub t_reach_inner: f64,
    /// T_r = T_r1 + T_r2.
    pub t_reach: f64,
    /// Sliding-phase bound T_s (eq 47).
    pub t_sliding: f64,
    /// T = T_o + T_r + T_s, as eq (48) states.
    pub t_total_eq48: f64,
    /// T = T_r + T_s: the sum the paper reports as 6.216 s, which leaves out T_o.
    pub t_total_paper: f64,
}

impl FixedTimeBounds {
    /// The bounds for `joints` joints, FTDO gains and a bound L on |ḋ| (the rate of the lumped
    /// disturbance, rad/s³). Fails if g ≤ 4L, which Lemma 2 needs.
    pub fn compute(
        controller: &NtsmcGains,
        observer: &FtdoGains,
        disturbance_rate_bound: f64,
        joints: usize,
    ) -> Result<Self, ControlError> {
        // The bounds span three tables of a configuration, so their errors name the table.
        controller
            .validate()
            .map_err(|e| e.in_table("controller"))?;
        observer
            .validate()
            .map_err(|e| e.in_table("observer.fixed_time"))?;
        let l = disturbance_rate_bound;
        check_positive("disturbance_rate_bound", l).map_err(|e| e.in_table("observer"))?;
        let FtdoGains {
            lambda1,
            lambda2,
            p,
            g,
        } = *observer;
        if g <= 4.0 * l {
            return Err(ControlError::InvalidGain {
                table: "observer.fixed_time".to_owned(),
                field: "g",
                rule: "need g > 4 L (L = observer.disturbance_rate_bound)",
                got: format!("g = {g}, 4 L = {}", 4.0 * l),
            });
        }
        let n = joints as f64;
        let epsilon = (n.powf(0.25) * lambda1 / lambda2).powf(1.0 / (p + 0.5));
        let (big_m, small_m) = (g + l, g - l);
        let t_observer = (1.0 / (lambda2 * (p - 1.0) * epsilon.powf(p - 1.0))
            + 2.0 * (n * epsilon).sqrt().sqrt() / lambda1)
            * (1.0 + big_m / (small_m * (1.0 - (2.0 * g).sqrt() / lambda1)));

        let c = controller;
        let k = c.n1 as f64 / c.m1 as f64;
        let lemma1 = 1.0 / (c.a.powf(k) * (1.0 - (c.m2 * c.n1) as f64 / (c.n2 * c.m1) as f64))
            + 1.0 / (c.b.powf(k) * ((c.m3 * c.n1) as f64 / (c.n3 * c.m1) as f64 - 1.0));
        let t_reach_inner = 2.0 * c.eta.powf(c.n1 as f64 / (c.m1 - c.n1) as f64) / c.k1;
        let t_reach = lemma1 + t_reach_inner;
        Ok(Self {
            epsilon,
            t_observer,
            t_reach_outer: lemma1,
            t_reach_inner,
            t_reach,
            t_sliding: lemma1,
            t_total_eq48: t_observer + t_reach + lemma1,
            t_total_paper: t_reach + lemma1,
        })
    }
}
