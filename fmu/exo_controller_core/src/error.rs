//! [`AccessError`]: the crate's one error, a refused get or set naming the variable and the rule.

use fmi_export::FmuError;

use crate::variables::{Type, Variable};

/// A refused get or set, naming the variable and the rule.
#[derive(Debug, Clone, thiserror::Error)]
pub enum AccessError {
    /// No variable of this type has the value reference.
    #[error("unknown {kind:?} value reference {vr}")]
    Unknown {
        /// The type the host asked for.
        kind: Type,
        /// The host's value reference.
        vr: u32,
    },
    /// A NaN or an infinity: refused when set, so a NaN never reaches the law and no output is
    /// ever NaN.
    #[error("non-finite {} = {value}: `{}` must be finite", .variable.name(), .variable.name())]
    NonFinite {
        /// The variable.
        variable: Variable,
        /// The refused value.
        value: f64,
    },
    /// A variable computed by the FMU (an output) has no field the host may write.
    #[error("`{}` cannot be set", .variable.name())]
    ReadOnly {
        /// The variable.
        variable: Variable,
    },
    /// A tunable gain changed between steps that the controller's conditions refuse.
    #[error("`{}` = {value} refused: {reason}", .variable.name())]
    Refused {
        /// The variable.
        variable: Variable,
        /// The refused value.
        value: f64,
        /// The broken condition, naming the parameter.
        reason: String,
    },
    /// A rule of the export layer (an output or a fixed parameter set now) or a failed
    /// evaluation of the outputs.
    #[error(transparent)]
    Model(#[from] FmuError),
}

impl From<AccessError> for FmuError {
    fn from(e: AccessError) -> Self {
        match e {
            AccessError::Model(e) => e,
            other => FmuError::error(other.to_string()),
        }
    }
}
