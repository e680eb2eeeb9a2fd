//! Disturbance observers that share the structure of eqs (13)-(16):
//!
//! ```text
//!     ẇ = −M⁻¹(C x2 + G) + u − ẍ_d + v        (13)
//!     s_o = e2 − w                             (14), so ṡ_o = d − v  (15)
//!     v = injection(s_o) + z,   ż = rate(s_o)  (16)
//! ```
//!
//! so v converges to the lumped disturbance d. The vector norms are Euclidean over the N joints
//! (Basin's multivariable super-twisting algorithm), and s/‖s‖^α is 0 at s = 0.

use exo_model::JointVectorN;
use serde::Deserialize;

use crate::gains::{FtdoGains, FtoGains};
use crate::ControlError;

/// Which observer feeds the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DisturbanceObserver {
    /// The paper's fixed-time observer (FTDO):
    /// v = λ1 s/‖s‖^½ + λ2 s‖s‖^(p−1) + z,  ż = g s/‖s‖.
    FixedTime(FtdoGains),
    /// The finite-time observer of section 4.2 (FTO):
    /// v = kf1 s/‖s‖^½ + kf2 s + z,  ż = kf3 s/‖s‖ + kf4 s.
    FiniteTime(FtoGains),
    /// No observer: v = 0 (the controller runs without disturbance compensation).
    None,
}

/// s/‖s‖^α, defined as 0 at s = 0.
#[inline]
fn scaled_by_norm_power<const N: usize>(
    s: &JointVectorN<N>,
    norm: f64,
    alpha: f64,
) -> JointVectorN<N> {
    if norm > 0.0 {
        s / power(norm, alpha)
    } else {
        JointVectorN::zeros()
    }
}

/// x^α for x > 0, with the exponents the observers use most (½, 1) as sqrt and identity, which
/// are exactly rounded and several times cheaper than a power. Other exponents use `libm::pow`:
/// glibc's `pow`, like its `sin`, is chosen by the processor at load time, and the observer's bits
/// should not depend on the host.
#[inline]
fn power(x: f64, alpha: f64) -> f64 {
    if alpha == 0.5 {
        x.sqrt()
    } else if alpha == 1.0 {
        x
    } else {
        libm::pow(x, alpha)
    }
}

/// The observer's state: w of eq (13) (rad/s) and the integral state z (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverState<const N: usize = 5> {
    /// w (rad/s).
    pub w: JointVectorN<N>,
    /// z1 of eq (16), or z_f of the FTO (rad/s²).
    pub z: JointVectorN<N>,
}

impl<const N: usize> Default for ObserverState<N> {
    fn default() -> Self {
        Self {
            w: JointVectorN::<N>::zeros(),
            z: JointVectorN::<N>::zeros(),
        }
    }
}

impl DisturbanceObserver {
    /// s_o = e2 − w and the estimate v_o at the current sample.
    #[inline]
    pub fn output<const N: usize>(
        &self,
        state: &ObserverState<N>,
        e2: &JointVectorN<N>,
    ) -> (JointVectorN<N>, JointVectorN<N>) {
        self.output_layered(state, e2, 0.0)
    }

    /// [`Self::output`] with a boundary layer of width `layer` (rad/s) on the discontinuous
    /// factors: s/‖s‖^α becomes s/max(‖s‖, layer)^α, linear inside the layer (0: the paper's).
    #[inline]
    pub fn output_layered<const N: usize>(
        &self,
        state: &ObserverState<N>,
        e2: &JointVectorN<N>,
        layer: f64,
    ) -> (JointVectorN<N>, JointVectorN<N>) {
        let s_o = e2 - state.w;
        let v_o = self.estimate_layered(&s_o, &state.z, layer);
        (s_o, v_o)
    }

    /// Advances the state by `dt_s` (explicit Euler) with ẇ = ė2_model + v_o (eq 13), where
    /// `e2_rate_model` = u − M⁻¹(C x2 + G) − ẍ_d is the velocity-error rate the nominal model
    /// predicts without disturbance.
    #[inline]
    pub fn advance<const N: usize>(
        &self,
        state: &mut ObserverState<N>,
        s_o: &JointVectorN<N>,
        v_o: &JointVectorN<N>,
        e2_rate_model: &JointVectorN<N>,
        dt_s: f64,
    ) {
        self.advance_layered(state, s_o, v_o, e2_rate_model, dt_s, 0.0);
    }

    /// [`Self::advance`] with the boundary layer of [`Self::output_layered`].
    #[inline]
    pub fn advance_layered<const N: usize>(
        &self,
        state: &mut ObserverState<N>,
        s_o: &JointVectorN<N>,
        v_o: &JointVectorN<N>,
        e2_rate_model: &JointVectorN<N>,
        dt_s: f64,
        layer: f64,
    ) {
        state.w += (e2_rate_model + v_o) * dt_s;
        state.z += self.integral_rate_layered(s_o, layer) * dt_s;
    }

    /// The disturbance estimate v from the auxiliary sliding variable s_o and the integral state z.
    #[inline]
    pub fn estimate<const N: usize>(
        &self,
        s_o: &JointVectorN<N>,
        z: &JointVectorN<N>,
    ) -> JointVectorN<N> {
        self.estimate_layered(s_o, z, 0.0)
    }

    /// [`Self::estimate`] with the boundary layer of [`Self::output_layered`].
    #[inline]
    pub fn estimate_layered<const N: usize>(
        &self,
        s_o: &JointVectorN<N>,
        z: &JointVectorN<N>,
        layer: f64,
    ) -> JointVectorN<N> {
        let norm = s_o.norm();
        let layered = norm.max(layer);
        match self {
            Self::FixedTime(k) => {
                scaled_by_norm_power(s_o, layered, 0.5) * k.lambda1
                    + s_o * (k.lambda2 * power(norm, k.p - 1.0))
                    + z
            }
            Self::FiniteTime(k) => {
                scaled_by_norm_power(s_o, layered, 0.5) * k.kf1 + s_o * k.kf2 + z
            }
            Self::None => JointVectorN::zeros(),
        }
    }

    /// The rate ż of the integral state.
    #[inline]
    pub fn integral_rate<const N: usize>(&self, s_o: &JointVectorN<N>) -> JointVectorN<N> {
        self.integral_rate_layered(s_o, 0.0)
    }

    /// [`Self::integral_rate`] with the boundary layer of [`Self::output_layered`].
    #[inline]
    pub fn integral_rate_layered<const N: usize>(
        &self,
        s_o: &JointVectorN<N>,
        layer: f64,
    ) -> JointVectorN<N> {
        let norm = s_o.norm().max(layer);
        match self {
            Self::FixedTime(k) => scaled_by_norm_power(s_o, norm, 1.0) * k.g,
            Self::FiniteTime(k) => scaled_by_norm_power(s_o, norm, 1.0) * k.kf3 + s_o * k.kf4,
            Self::None => JointVectorN::zeros(),
        }
    }
}

/// The observer kinds a configuration can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObserverKind {
    /// [`DisturbanceObserver::FixedTime`].
    FixedTime,
    /// [`DisturbanceObserver::FiniteTime`].
    FiniteTime,
    /// [`DisturbanceObserver::None`].
    None,
}

impl ObserverKind {
    /// Every kind, in code order.
    pub const ALL: [Self; 3] = [Self::None, Self::FixedTime, Self::FiniteTime];
    /// The codes as a message lists them.
    pub const CODES: &'static str = "0 (none), 1 (FTDO) or 2 (FTO)";

    /// The integer code (the controller FMU's `observer_kind`).
    pub const fn code(self) -> i32 {
        match self {
            Self::None => 0,
            Self::FixedTime => 1,
            Self::FiniteTime => 2,
        }
    }

    /// The kind of an integer code, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }
}

/// The `[observer]` table of a scenario: a kind, and the gain tables it may choose from. Errors
/// name fields within this table (`fixed_time.g`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    /// Which observer runs.
    pub kind: ObserverKind,
    /// Bound L on |ḋ| (rad/s³) used for T_o and the condition g > 4L.
    pub disturbance_rate_bound: Option<f64>,
    /// Gains used when `kind = "fixed_time"`.
    pub fixed_time: Option<FtdoGains>,
    /// Gains used when `kind = "finite_time"`.
    pub finite_time: Option<FtoGains>,
}

impl ObserverConfig {
    /// The validated observer the configuration selects.
    pub fn build(&self) -> Result<DisturbanceObserver, ControlError> {
        match self.kind {
            ObserverKind::FixedTime => {
                let gains = self.fixed_time.ok_or(ControlError::MissingTable {
                    table: String::new(),
                    field: "fixed_time",
                    because: "kind = \"fixed_time\"",
                })?;
                gains.validate().map_err(|e| e.in_table("fixed_time"))?;
                Ok(DisturbanceObserver::FixedTime(gains))
            }
            ObserverKind::FiniteTime => {
                let gains = self.finite_time.ok_or(ControlError::MissingTable {
                    table: String::new(),
                    field: "finite_time",
                    because: "kind = \"finite_time\"",
                })?;
                gains.validate().map_err(|e| e.in_table("finite_time"))?;
                Ok(DisturbanceObserver::FiniteTime(gains))
            }
            ObserverKind::None => Ok(DisturbanceObserver::None),
        }
    }
}
