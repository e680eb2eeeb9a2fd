//! Practical forms of the NTSMC law for a sampled, torque-limited actuator (`[variant]` in a
//! scenario). Each keeps the structure of eq (21) and replaces one non-smooth factor:
//!
//! ```text
//!   switching term  paper           −k1 sgn(s)
//!                   boundary layer  −k1 sat(s / Φ)                   (continuous; linear for |s| < Φ)
//!                   super-twisting  −k_a |s|^½ sgn(s) + ν,  ν̇ = −k_b sgn(s)   (continuous control)
//!                   implicit        w ∈ −k1 Sgn(s̃_{k+1}(w)), s̃ the surface one step ahead
//!                                   (exact on the nominal model; see `crate::implicit`)
//!   φ(x)/x          paper           φ(x)/x of eq (20): up to ≈ 1.2/η near x ≈ η, x = e2^(m1/n1 − 1)
//!                   smoothed        x / (x² + ε²): ≈ 1/x for x ≫ ε, at most 1/(2ε), C^∞
//!   observer        paper           s_o/‖s_o‖^½ and s_o/‖s_o‖ in eq (16)
//!                   boundary layer  s_o/max(‖s_o‖, δ)^½ and s_o/max(‖s_o‖, δ): linear for ‖s_o‖ < δ
//!                   implicit        both evaluated at the new s_o (Brogliato–Polyakov–Efimov)
//! ```
//!
//! The observer's layer is there because, once the switching term is continuous, the FTDO's own
//! discontinuities (the super-twisting integral g s_o/‖s_o‖) are what still switch τ at every
//! sample; inside the layer the estimate converges to a band of width O(δ) instead of exactly.
//!
//! The paper's law is the default. Torque limits (with the observer fed the applied torque) are
//! set separately ([`crate::FixedTimeController::with_torque_limits`]).

use std::f64::consts::FRAC_PI_2;

use serde::Deserialize;

use crate::ControlError;

/// Which switching term (`variant.switching`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SwitchingKind {
    /// −k1 sgn(s), as printed.
    #[default]
    Sign,
    /// −k1 sat(s/Φ).
    BoundaryLayer,
    /// −k_a |s|^½ sgn(s) + ν, ν̇ = −k_b sgn(s), in place of −k1 sgn(s).
    SuperTwisting,
    /// −k1 Sgn(s_{k+1}), implicit Euler ([`crate::implicit`]).
    Implicit,
}

/// How the observer's switching terms are discretized (`variant.observer_discretization`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObserverDiscretization {
    /// Explicit Euler, as the paper's sampled observer.
    #[default]
    Explicit,
    /// Implicit Euler of the set-valued terms ([`crate::implicit`]).
    Implicit,
}

impl ObserverDiscretization {
    /// The controller FMU has no parameter of its own for it: its `switching` = 3 (implicit)
    /// selects the implicit observer too, the other codes the explicit one.
    pub fn implied_by(switching: SwitchingKind) -> Self {
        match switching {
            SwitchingKind::Implicit => Self::Implicit,
            _ => Self::Explicit,
        }
    }
}

/// Which φ(x)/x factor (`variant.phi`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhiKind {
    /// φ(x)/x of eq (20).
    #[default]
    Paper,
    /// x / (x² + ε²).
    Smoothed,
}

impl SwitchingKind {
    /// Every kind, in code order.
    pub const ALL: [Self; 4] = [
        Self::Sign,
        Self::BoundaryLayer,
        Self::SuperTwisting,
        Self::Implicit,
    ];
    /// The codes as a message lists them.
    pub const CODES: &'static str =
        "0 (sgn), 1 (boundary layer), 2 (super-twisting) or 3 (implicit, with the implicit observer)";

    /// The integer code (the controller FMU's `switching`).
    pub const fn code(self) -> i32 {
        match self {
            Self::Sign => 0,
            Self::BoundaryLayer => 1,
            Self::SuperTwisting => 2,
            Self::Implicit => 3,
        }
    }

    /// The kind of an integer code, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }
}

impl PhiKind {
    /// Every kind, in code order.
    pub const ALL: [Self; 2] = [Self::Paper, Self::Smoothed];
    /// The codes as a message lists them.
    pub const CODES: &'static str = "0 (paper) or 1 (smoothed)";

    /// The integer code (the controller FMU's `phi_form`).
    pub const fn code(self) -> i32 {
        match self {
            Self::Paper => 0,
            Self::Smoothed => 1,
        }
    }

    /// The kind of an integer code, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }
}

/// The `[variant]` table.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantConfig {
    /// The switching term.
    #[serde(default)]
    pub switching: SwitchingKind,
    /// Φ of the boundary layer (units of s), > 0.
    pub boundary_layer_width: Option<f64>,
    /// k_a of the super-twisting term (rad/s² per unit √s), > 0.
    pub super_twisting_k_sqrt: Option<f64>,
    /// k_b of the super-twisting integral (rad/s³), > 0.
    pub super_twisting_k_int: Option<f64>,
    /// The φ factor.
    #[serde(default)]
    pub phi: PhiKind,
    /// ε of the smoothed φ, > 0.
    pub phi_epsilon: Option<f64>,
    /// δ of the observer's boundary layer (rad/s), > 0; absent: the paper's observer.
    pub observer_boundary_layer: Option<f64>,
    /// The observer's discretization (explicit: the paper's).
    #[serde(default)]
    pub observer_discretization: ObserverDiscretization,
}

/// The switching term, validated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SwitchingTerm {
    /// −k1 sgn(s).
    #[default]
    Sign,
    /// −k1 sat(s/Φ).
    BoundaryLayer {
        /// Φ.
        width: f64,
    },
    /// −k_a |s|^½ sgn(s) + ν, ν̇ = −k_b sgn(s).
    SuperTwisting {
        /// k_a.
        k_sqrt: f64,
        /// k_b.
        k_int: f64,
    },
    /// −k1 Sgn(s_{k+1}), implicit Euler ([`crate::implicit`]).
    Implicit,
}

/// The φ factor, validated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PhiForm {
    /// φ(x)/x of eq (20).
    #[default]
    Paper,
    /// x / (x² + ε²).
    Smoothed {
        /// ε.
        epsilon: f64,
    },
}

/// A variant of the law: the paper's by default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawVariant {
    /// The switching term.
    pub switching: SwitchingTerm,
    /// The φ factor.
    pub phi: PhiForm,
    /// δ of the observer's boundary layer (rad/s); 0 is the paper's observer.
    pub observer_layer: f64,
    /// The observer's discretization.
    pub observer_discretization: ObserverDiscretization,
}

fn required(
    field: &'static str,
    value: Option<f64>,
    because: &'static str,
) -> Result<f64, ControlError> {
    let v = value.ok_or(ControlError::InvalidGain {
        table: String::new(),
        field,
        rule: because,
        got: "missing".to_owned(),
    })?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ControlError::InvalidGain {
            table: String::new(),
            field,
            rule: "must be finite and > 0",
            got: v.to_string(),
        })
    }
}

impl VariantConfig {
    /// The validated variant; a parameter the chosen form needs must be present and > 0, and one it
    /// does not use is refused (it would be silently ignored).
    pub fn build(&self) -> Result<LawVariant, ControlError> {
        let unused = |field: &'static str, v: Option<f64>, rule: &'static str| match v {
            Some(x) => Err(ControlError::InvalidGain {
                table: String::new(),
                field,
                rule,
                got: x.to_string(),
            }),
            None => Ok(()),
        };
        let switching = match self.switching {
            SwitchingKind::Sign => SwitchingTerm::Sign,
            SwitchingKind::BoundaryLayer => SwitchingTerm::BoundaryLayer {
                width: required(
                    "boundary_layer_width",
                    self.boundary_layer_width,
                    "required by switching = \"boundary_layer\"",
                )?,
            },
            SwitchingKind::SuperTwisting => SwitchingTerm::SuperTwisting {
                k_sqrt: required(
                    "super_twisting_k_sqrt",
                    self.super_twisting_k_sqrt,
                    "required by switching = \"super_twisting\"",
                )?,
                k_int: required(
                    "super_twisting_k_int",
                    self.super_twisting_k_int,
                    "required by switching = \"super_twisting\"",
                )?,
            },
            SwitchingKind::Implicit => SwitchingTerm::Implicit,
        };
        if self.switching != SwitchingKind::BoundaryLayer {
            unused(
                "boundary_layer_width",
                self.boundary_layer_width,
                "only used by switching = \"boundary_layer\"",
            )?;
        }
        if self.switching != SwitchingKind::SuperTwisting {
            let rule = "only used by switching = \"super_twisting\"";
            unused("super_twisting_k_sqrt", self.super_twisting_k_sqrt, rule)?;
            unused("super_twisting_k_int", self.super_twisting_k_int, rule)?;
        }
        let phi = match self.phi {
            PhiKind::Paper => {
                unused(
                    "phi_epsilon",
                    self.phi_epsilon,
                    "only used by phi = \"smoothed\"",
                )?;
                PhiForm::Paper
            }
            PhiKind::Smoothed => PhiForm::Smoothed {
                epsilon: required(
                    "phi_epsilon",
                    self.phi_epsilon,
                    "required by phi = \"smoothed\"",
                )?,
            },
        };
        let observer_layer = match self.observer_boundary_layer {
            None => 0.0,
            Some(_) => required(
                "observer_boundary_layer",
                self.observer_boundary_layer,
                "must be finite and > 0",
            )?,
        };
        if self.observer_discretization == ObserverDiscretization::Implicit {
            unused(
                "observer_boundary_layer",
                self.observer_boundary_layer,
                "not used with observer_discretization = \"implicit\" (it needs no layer)",
            )?;
        }
        Ok(LawVariant {
            switching,
            phi,
            observer_layer,
            observer_discretization: self.observer_discretization,
        })
    }
}

/// φ(x)/x for x ≥ 0 (eq 20 divided by its argument), with its limit 0 at x = 0.
///
/// This is the product φ(e2^(m1/n1−1)) · e2^(1−m1/n1) of eq (21): computing it as one function
/// removes the 0 · ∞ at e2 = 0 that the separate factors would produce. `libm::sin`, like the
/// model's trigonometry: glibc picks its `sin` by the processor (an FMA build or an SSE2 one),
/// and the controller's bits should not depend on the host.
#[inline]
pub fn phi_over_argument(x: f64, eta: f64) -> f64 {
    if x > eta {
        1.0 / x
    } else if x > 0.0 {
        libm::sin(FRAC_PI_2 * (x / eta) * (x / eta)) / x
    } else {
        0.0
    }
}

impl PhiForm {
    /// The factor φ(x)/x (x ≥ 0) with the paper's η.
    #[inline]
    pub fn over_argument(&self, x: f64, eta: f64) -> f64 {
        match *self {
            Self::Paper => phi_over_argument(x, eta),
            Self::Smoothed { epsilon } => x / (x * x + epsilon * epsilon),
        }
    }
}

impl SwitchingTerm {
    /// The term's acceleration for sliding variable `s`, switching gain `k1` and super-twisting
    /// state `nu` (rad/s²). For the implicit form, its limit as the period goes to 0, −k1 sgn(s)
    /// (the controller replaces it by the implicit solution once the period is known).
    #[inline]
    pub fn acceleration(&self, s: f64, k1: f64, nu: f64) -> f64 {
        match *self {
            Self::Sign | Self::Implicit => -k1 * crate::sgn(s),
            Self::BoundaryLayer { width } => -k1 * (s / width).clamp(-1.0, 1.0),
            Self::SuperTwisting { k_sqrt, .. } => -k_sqrt * s.abs().sqrt() * crate::sgn(s) + nu,
        }
    }

    /// ν̇ of the super-twisting state (0 for the other forms).
    #[inline]
    pub fn state_rate(&self, s: f64) -> f64 {
        match *self {
            Self::SuperTwisting { k_int, .. } => -k_int * crate::sgn(s),
            _ => 0.0,
        }
    }
}
