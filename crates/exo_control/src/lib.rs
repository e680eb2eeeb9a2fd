//! The robust controller of Zhang, Yang, Wang and Sun (2020): a fixed-time disturbance observer
//! (FTDO, an improved super-twisting design) feeding a non-singular terminal sliding-mode
//! fixed-time controller (NTSMC).
//!
//! ```text
//!   e1 = x1 − x_d,  e2 = x2 − ẋ_d
//!   FTDO  ẇ = −M⁻¹(C x2 + G) + u − ẍ_d + v_o,  s_o = e2 − w,
//!         v_o = λ1 s_o/‖s_o‖^½ + λ2 s_o ‖s_o‖^(p−1) + z1,  ż1 = g s_o/‖s_o‖          (13)-(16)
//!   NTSMC s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)                                  (19)
//!         u = M⁻¹(C x2 + G) + ẍ_d − v_o − (n1/m1)(a m2/n2 e1^(m2/n2−1) + b m3/n3 e1^(m3/n3−1)) e2^(2−m1/n1)
//!             − (n1/m1) φ(e2^(m1/n1−1)) e2^(1−m1/n1) (a s^(m2/n2) + b s^(m3/n3))^(n1/m1) − k1 sgn s  (21)
//!         τ = M(q) u
//! ```
//!
//! Powers are real odd-root powers ([`OddRootPower`]); products of vectors are element-wise.
//!
//! Principal items:
//! - [`ControllerConfig`]: the law, gains, variant, observer and torque limits as data, which a
//!   scenario embeds and the controller FMU's parameters fill; `build` makes the controller;
//! - [`FixedTimeController`] (immutable model: nominal dynamics, gains) and [`ControllerData`]
//!   (observer state and outputs), stepped by [`JointController::step`] without allocation;
//! - [`JointController`], the interface every compared law implements, and [`ControlLaw`]: the
//!   NTSMC (also in its finite-time form) or a [`BaselineController`] (PD + gravity, computed torque),
//!   also fed by the observer ([`BaselineFtdoController`]);
//! - [`LawVariant`] ([`VariantConfig`]): practical forms of the law (boundary layer, super-twisting,
//!   smoothed φ, and the implicit discretization of [`implicit`]) for a sampled, torque-limited
//!   actuator;
//! - [`DisturbanceObserver`]: the FTDO, the finite-time observer of section 4.2, or none;
//! - [`NtsmcGains`], [`FtdoGains`], [`FtoGains`] with the paper's admissibility conditions;
//! - [`FixedTimeBounds`]: T_o, T_r, T_s and T (eqs 18, 43, 44, 47, 48);
//! - [`SinusoidReference`]: the paper's x_d,i = sin(t + iπ/5).

mod baseline_ftdo;
mod bounds;
mod config;
mod control_law;
mod controller;
mod data;
mod dispatch;
mod gains;
pub mod implicit;
mod lanes;
mod law;
mod observer;
mod power;
mod reference;
mod variant;

pub use baseline_ftdo::BaselineFtdoController;
pub use bounds::FixedTimeBounds;
pub use config::{ActuatorConfig, ControllerConfig, LawConfig, LawKind};
pub use control_law::ControlLaw;
pub use controller::FixedTimeController;
pub use data::ControllerData;
pub use dispatch::{instruction_set as lane_instruction_set, run_kernel, Kernel};
pub use gains::{FtdoGains, FtoGains, NtsmcGains};
pub use law::{BaselineController, BaselineGains, BaselineKind, JointController};
pub use observer::{DisturbanceObserver, ObserverConfig, ObserverKind, ObserverState};
pub use power::{sgn, OddRoot, OddRootPower};
pub use reference::{ReferenceSample, SinusoidParameters, SinusoidReference};
pub use variant::{
    phi_over_argument, LawVariant, ObserverDiscretization, PhiForm, PhiKind, SwitchingKind,
    SwitchingTerm, VariantConfig,
};

/// `table.field`, or `field` alone at the top (and `table` alone for an empty field).
fn path(table: &str, field: &str) -> String {
    if field.is_empty() {
        table.to_owned()
    } else if table.is_empty() {
        field.to_owned()
    } else {
        format!("{table}.{field}")
    }
}

impl ControlError {
    /// The error with its field placed in `table` (a configuration names its sub-table; the
    /// caller of the configuration adds nothing or its own table).
    #[must_use]
    pub fn in_table(self, outer: &str) -> Self {
        match self {
            Self::InvalidGain {
                table,
                field,
                rule,
                got,
            } => Self::InvalidGain {
                table: path(outer, &table),
                field,
                rule,
                got,
            },
            Self::MissingTable {
                table,
                field,
                because,
            } => Self::MissingTable {
                table: path(outer, &table),
                field,
                because,
            },
            other => other,
        }
    }

    /// The field an error names, without its table (`m1`, `lambda1`), if it names one: the
    /// controller FMU's parameters carry these names.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            Self::InvalidGain { field, .. } | Self::MissingTable { field, .. } => Some(field),
            _ => None,
        }
    }
}

/// Everything that can go wrong in this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A gain violates one of the paper's conditions.
    #[error("invalid gain `{}`: {rule} (got {got})", path(table, field))]
    InvalidGain {
        /// The table of the configuration the field is in (`controller`, `observer.fixed_time`),
        /// empty when the field is named alone; [`ControlError::in_table`] adds to it.
        table: String,
        /// The field within its table, e.g. `m1`.
        field: &'static str,
        /// The rule it breaks.
        rule: &'static str,
        /// The offending value(s).
        got: String,
    },
    /// A gain table the chosen kind needs is absent.
    #[error(
        "missing table `[{}]`, required because {}",
        path(table, field),
        path(table, because)
    )]
    MissingTable {
        /// The table the missing one is in (empty: the top).
        table: String,
        /// The missing table's name within it.
        field: &'static str,
        /// The setting that requires it, e.g. `kind = "fixed_time"`.
        because: &'static str,
    },
    /// A measurement, reference or computed torque is NaN or infinite.
    #[error("non-finite {quantity}[{joint}] = {value}")]
    NonFiniteInput {
        /// Which quantity (`q`, `qd`, `q_d`, `tau`, ...).
        quantity: &'static str,
        /// 1-based joint number.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// An input of the implicit switching term is out of its domain.
    #[error("implicit switching: `{quantity}` {rule}, got {value}")]
    InvalidImplicitInput {
        /// Which input (`s_pred`, `h_s`, `k`).
        quantity: &'static str,
        /// The value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The step size is not a finite positive number.
    #[error("control period must be finite and > 0, got {dt_s} s")]
    InvalidStep {
        /// The rejected step (s).
        dt_s: f64,
    },
    /// `advance` was called without an `evaluate` for the current sample.
    #[error(
        "the observer cannot advance before the controller output of this sample is evaluated"
    )]
    NotEvaluated,
    /// The nominal model failed.
    #[error(transparent)]
    Model(#[from] exo_model::ModelError),
}
