//! Implicit (Acary–Brogliato) discretization of the switching terms: the controller's k1 sgn(s)
//! (`variant.switching = "implicit"`) and the FTDO's/FTO's s_o/‖s_o‖ terms
//! (`variant.observer_discretization = "implicit"`).
//!
//! # The idea, for ṡ = u + δ, u ∈ −k Sgn(s)
//!
//! Take s_{k+1} = s_k + h (u_k + δ̂_k) with u_k ∈ −k Sgn(s_{k+1}) (the set-valued sign at the *new*
//! value). With s̃ = s_k + h δ̂_k the unique solution is u_k = −k proj_[−1,1](s̃ / (h k))
//! ([`implicit_sign`]): inside |s̃| ≤ h k the control puts the predicted s_{k+1} exactly at 0,
//! outside it is the full ±k. The band is one step of the law, not a tuning parameter.
//!
//! # The NTSMC's surface (eq 19) is not linear in the control
//!
//! s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3), and the switching acceleration w enters ė2. Under
//! the held torque the nominal model (with the observer cancelling the disturbance, δ̂ = 0) gives a
//! constant ė2 = β + w over the period, where β = −(cancel term) − (reaching term) of eq (21), so
//!
//! ```text
//!   y  = e2_{k+1} = e2_k + h (β + w)                 (exact for a constant acceleration)
//!   c  = e1_{k+1} = e1_k + h (e2_k + y) / 2          (the same: the trapezoid of a linear e2)
//!   s̃(w) = y^(m1/n1) + a c^(m2/n2) + b c^(m3/n3)
//! ```
//!
//! Nothing is linearized: s̃ is the surface at the predicted state. A linearization of s in e2,
//! s̃ ≈ s̃(0) + (m1/n1) e2^(m1/n1−1) h w, would have a band h k (m1/n1) e2^(2/3) that collapses at
//! e2 = 0, exactly where the arm crosses the surface in the reaching phase; the exact form has no
//! such point. s̃ is strictly increasing in w (y^(m1/n1) and both e1 powers are increasing, and c
//! increases with y), so the inclusion w ∈ −k1 Sgn(s̃(w)) has exactly one solution:
//!
//! - s̃(−k1) ≥ 0: w = −k1 (even the full push leaves s_{k+1} ≥ 0);
//! - s̃(+k1) ≤ 0: w = +k1;
//! - otherwise the root w* of s̃ in (−k1, k1), found by Newton's method safeguarded by bisection on
//!   the bracket [y(−k1), y(k1)] ([`surface_root`]), started from the closed-form root with
//!   e1_{k+1} taken at y = e2; a Newton step is taken only inside the bracket and while it halves,
//!   else the bracket is bisected, and the search stops at the round-off of w = (y − e2)/h − β (a few ulps of e2, h β and h k1),
//!   within [`MAX_ITERATIONS`] steps.
//!
//! As h → 0 the band 2 h k1 shrinks to nothing and w → −k1 sgn(s): the explicit law is the limit.
//! On the first sample, before any period is known, the controller uses that limit.
//!
//! What breaks the exact landing: everything the prediction does not know. The observer's residual
//! δ = d − v_o (d includes the model mismatch M⁻¹ − M̂⁻¹ and τ_d, τ_h), the change of ẍ_d, M̂ and the
//! drift within the period (O(h²) in e2), and a torque clipped by the limits. Each leaves s_{k+1} =
//! h δ + O(h²) instead of 0; the next step corrects it, so s stays in a band of that size and w does
//! not switch as long as |w*| < k1, i.e. as long as the residual is smaller than k1 (the sliding
//! condition of the continuous law).
//!
//! # The observer (eqs 14-16), after Brogliato, Polyakov and Efimov (2020)
//!
//! The observer is a super-twisting differentiator of s_o = e2 − w. At sample k, with the a-priori
//! state w⁻_k = w_{k−1} + h (ė2_model + v_{k−1}) and z_{k−1}, the implicit step evaluates the
//! set-valued terms at the new s_o:
//!
//! ```text
//!   σ = e2_k − w⁻_k − h v_k,   v_k = λ1 σ/‖σ‖^½ + λ2 σ ‖σ‖^(p−1) + z_k,   z_k = z_{k−1} + h g ξ,
//!   ξ ∈ Sgn(σ) (σ/‖σ‖, or any vector of the unit ball at σ = 0)
//! ```
//!
//! Every term is σ times a positive scalar, so σ is parallel to r = e2_k − w⁻_k − h z_{k−1} and
//! its norm ρ solves ρ + h λ1 √ρ + h λ2 ρ^p = ‖r‖ − h² g: none if ‖r‖ ≤ h² g (then σ = 0 and
//! ξ = r/(h² g), so z_k = z_{k−1} + r/h), else one root (the left side is increasing), found in
//! t = √ρ by the same safeguarded Newton. The FTO (kf1..kf4) has the same radial form. With a
//! constant d the observer reaches σ = 0 and v = z = d in finitely many samples and stays; a
//! varying d leaves v a step behind, O(h ḋ), with no switching.
//!
//! The state keeps its meaning between samples (w after the update, z), so `advance` is the
//! explicit one for w and takes z_k from the evaluation.

use exo_model::JointVectorN;

use crate::gains::NtsmcGains;
use crate::observer::DisturbanceObserver;
use crate::power::OddRootPower;
use crate::ControlError;

/// The most Newton/bisection steps a root search takes.
pub const MAX_ITERATIONS: usize = 200;

/// u = −k proj_[−1,1](s̃ / (h k)): the implicit Euler solution of s_{k+1} = s̃ + h u,
/// u ∈ −k Sgn(s_{k+1}), for the predicted surface value `s_pred`, the step `h_s` (> 0) and the
/// gain `k` (> 0).
pub fn implicit_sign(s_pred: f64, h_s: f64, k: f64) -> Result<f64, ControlError> {
    let check = |quantity: &'static str, value: f64, positive: bool| {
        let ok = value.is_finite() && (!positive || value > 0.0);
        if ok {
            Ok(())
        } else {
            Err(ControlError::InvalidImplicitInput {
                quantity,
                value,
                rule: if positive {
                    "must be finite and > 0"
                } else {
                    "must be finite"
                },
            })
        }
    };
    check("s_pred", s_pred, false)?;
    check("h_s", h_s, true)?;
    check("k", k, true)?;
    // Compared before dividing, so that |s̃| = h k is exactly the edge of the band.
    let band = h_s * k;
    Ok(if s_pred >= band {
        -k
    } else if s_pred <= -band {
        k
    } else {
        -s_pred / h_s
    })
}

/// The surface of eq (19) as a function of the next velocity error, for the implicit law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePredictor {
    a: f64,
    b: f64,
    p1: OddRootPower,
    p2: OddRootPower,
    p3: OddRootPower,
    d1: OddRootPower,
    d2: OddRootPower,
    d3: OddRootPower,
    /// x^(n1/m1), the inverse of the velocity term (the start of the search).
    inverse1: OddRootPower,
}

impl SurfacePredictor {
    /// The predictor for validated gains (exponents > 1, odd denominators).
    pub fn new(g: &NtsmcGains) -> Result<Self, ControlError> {
        Ok(Self {
            a: g.a,
            b: g.b,
            p1: OddRootPower::new(g.m1, g.n1)?,
            p2: OddRootPower::new(g.m2, g.n2)?,
            p3: OddRootPower::new(g.m3, g.n3)?,
            // The derivatives' powers m/n − 1 = (m − n)/n, even-numerator ones |x|^(…) ≥ 0.
            d1: OddRootPower::new(g.m1 - g.n1, g.n1)?,
            d2: OddRootPower::new(g.m2 - g.n2, g.n2)?,
            d3: OddRootPower::new(g.m3 - g.n3, g.n3)?,
            inverse1: OddRootPower::new(g.n1, g.m1)?,
        })
    }

    /// s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3).
    #[inline]
    pub fn surface(&self, e1: f64, e2: f64) -> f64 {
        self.p1.apply(e2) + self.a * self.p2.apply(e1) + self.b * self.p3.apply(e1)
    }

    /// s̃ and ds̃/dy at next velocity error `y`, with e1_{k+1} = e1 + h (e2 + y)/2.
    #[inline]
    fn predicted(&self, e1: f64, e2: f64, h: f64, y: f64) -> (f64, f64) {
        let c = e1 + 0.5 * h * (e2 + y);
        let value = self.surface(c, y);
        let slope = self.p1.exponent() * self.d1.apply(y).abs()
            + 0.5
                * h
                * (self.a * self.p2.exponent() * self.d2.apply(c).abs()
                    + self.b * self.p3.exponent() * self.d3.apply(c).abs());
        (value, slope)
    }

    /// The implicit switching acceleration w ∈ [−k1, k1] for errors `e1`, `e2`, the rest `beta`
    /// of the feedback acceleration, the period `h` (> 0) and the gain `k1` (> 0); see the module
    /// documentation. Inputs are assumed finite (the controller checks them).
    #[inline]
    pub fn switching(&self, e1: f64, e2: f64, beta: f64, h: f64, k1: f64) -> f64 {
        let y_lo = e2 + h * (beta - k1);
        let y_hi = e2 + h * (beta + k1);
        let f = |y: f64| self.predicted(e1, e2, h, y);
        let (f_lo, _) = f(y_lo);
        if f_lo >= 0.0 {
            return -k1;
        }
        let (f_hi, _) = f(y_hi);
        if f_hi <= 0.0 {
            return k1;
        }
        // w = (y − e2)/h − β rounds at the scale of e2, h β and h k1: y needs no more.
        let tol = 2.0 * f64::EPSILON * e2.abs().max(h * beta.abs()).max(h * k1);
        // Start on the surface with e1_{k+1} taken at y = e2 (y^(m1/n1) = −a c^… − b c^…, closed
        // form): the rest depends on y only through h/2, so Newton needs a step or two from there.
        let c = e1 + h * e2;
        let start = -self
            .inverse1
            .apply(self.a * self.p2.apply(c) + self.b * self.p3.apply(c));
        let y = surface_root(f, y_lo, y_hi, f_lo, f_hi, start, tol);
        ((y - e2) / h - beta).clamp(-k1, k1)
    }
}

/// The root of an increasing `f` (value, slope) on [lo, hi] with f(lo) < 0 < f(hi), to within
/// `tol` (the caller's round-off scale: below it the result cannot change what it feeds): Newton's
/// step where it stays inside the bracket and is at most half the previous step, bisection
/// otherwise. It starts at
/// `start` if that is inside the bracket, else at the secant point (exact for a linear f).
#[inline]
pub fn surface_root(
    f: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    f_lo: f64,
    f_hi: f64,
    start: f64,
    tol: f64,
) -> f64 {
    let mut x = if start > lo && start < hi {
        start
    } else {
        lo - f_lo * (hi - lo) / (f_hi - f_lo)
    };
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    let mut last_step = hi - lo;
    for _ in 0..MAX_ITERATIONS {
        let (v, slope) = f(x);
        if v == 0.0 {
            return x;
        }
        if v < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let width = hi - lo;
        let mid = 0.5 * (lo + hi);
        if width <= tol || !(mid > lo && mid < hi) {
            // Narrower than the tolerance, or no float strictly between.
            return mid.clamp(lo, hi);
        }
        let newton = x - v / slope;
        if (newton - x).abs() <= tol && newton > lo && newton < hi {
            // Newton's last correction is below the tolerance: converged.
            return newton;
        }
        // Bisect when Newton leaves the bracket or its step did not halve (rtsafe's rule).
        let next = if newton > lo && newton < hi && (newton - x).abs() <= 0.5 * last_step {
            newton
        } else {
            mid
        };
        last_step = (next - x).abs();
        x = next;
    }
    x
}

/// The observer's implicit step at one sample: σ (= s_o), v_o and z_k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitObserverStep<const N: usize = 5> {
    /// σ = e2 − w⁻ − h v_o.
    pub s_o: JointVectorN<N>,
    /// v_o = λ1 σ/‖σ‖^½ + λ2 σ ‖σ‖^(p−1) + z_k (or the FTO's form).
    pub v_o: JointVectorN<N>,
    /// z_k, which `advance` stores.
    pub z_next: JointVectorN<N>,
}

/// The radial coefficients of an observer: v = c_half σ/‖σ‖^½ + c_pow σ ‖σ‖^(p−1) + c_lin σ + z,
/// ż = c_sgn σ/‖σ‖ + c_int σ.
struct Radial {
    c_half: f64,
    c_pow: f64,
    p: f64,
    c_lin: f64,
    c_sgn: f64,
    c_int: f64,
}

impl DisturbanceObserver {
    fn radial(&self) -> Option<Radial> {
        match *self {
            Self::FixedTime(k) => Some(Radial {
                c_half: k.lambda1,
                c_pow: k.lambda2,
                p: k.p,
                c_lin: 0.0,
                c_sgn: k.g,
                c_int: 0.0,
            }),
            Self::FiniteTime(k) => Some(Radial {
                c_half: k.kf1,
                c_pow: 0.0,
                p: 1.0,
                c_lin: k.kf2,
                c_sgn: k.kf3,
                c_int: k.kf4,
            }),
            Self::None => None,
        }
    }

    /// The implicit step (module documentation) from the a-priori state `w` (w⁻_k), `z`
    /// (z_{k−1}), the measured `e2` and the period `h` (≥ 0; 0 is the explicit output with z held).
    pub fn implicit_output<const N: usize>(
        &self,
        w: &JointVectorN<N>,
        z: &JointVectorN<N>,
        e2: &JointVectorN<N>,
        h: f64,
    ) -> ImplicitObserverStep<N> {
        let Some(k) = self.radial() else {
            return ImplicitObserverStep {
                s_o: e2 - w,
                v_o: JointVectorN::zeros(),
                z_next: JointVectorN::zeros(),
            };
        };
        let r = e2 - w - z * h;
        let r_norm = r.norm();
        let scale_lin = 1.0 + h * (k.c_lin + h * k.c_int);
        let excess = r_norm - h * h * k.c_sgn;
        let (s_o, xi) = if excess <= 0.0 || r_norm == 0.0 {
            // σ = 0: ξ = r/(h² g) lies in the unit ball (h = 0 only reaches here with r = 0).
            let xi = if h > 0.0 && k.c_sgn > 0.0 {
                r / (h * h * k.c_sgn)
            } else {
                JointVectorN::zeros()
            };
            (JointVectorN::zeros(), xi)
        } else {
            // G(t) = scale t² + h c_half t + h c_pow t^(2p) − excess, increasing on t ≥ 0.
            let g = |t: f64| {
                let tp = if k.c_pow > 0.0 {
                    libm::pow(t, 2.0 * k.p - 1.0)
                } else {
                    0.0
                };
                (
                    scale_lin * t * t + h * k.c_half * t + h * k.c_pow * tp * t - excess,
                    2.0 * scale_lin * t + h * k.c_half + 2.0 * k.p * h * k.c_pow * tp,
                )
            };
            let t_hi = (excess / scale_lin).sqrt();
            let (g_hi, _) = g(t_hi);
            let t = if g_hi <= 0.0 {
                t_hi
            } else {
                surface_root(
                    g,
                    0.0,
                    t_hi,
                    -excess,
                    g_hi,
                    f64::NAN,
                    2.0 * f64::EPSILON * t_hi,
                )
            };
            let rho = t * t;
            let unit = r / r_norm;
            (unit * rho, unit)
        };
        let rho = s_o.norm();
        let z_next = z + (xi * k.c_sgn + s_o * k.c_int) * h;
        let half = if rho > 0.0 { s_o / rho.sqrt() } else { s_o };
        let pow = if rho > 0.0 && k.c_pow > 0.0 {
            s_o * libm::pow(rho, k.p - 1.0)
        } else {
            JointVectorN::zeros()
        };
        let v_o = half * k.c_half + pow * k.c_pow + s_o * k.c_lin + z_next;
        ImplicitObserverStep { s_o, v_o, z_next }
    }
}
