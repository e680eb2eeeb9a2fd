//! The error every model call returns: the FMI status and the message the layer logs.

use fmi_ffi::fmi2::fmi2Status;

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct FmuError {
    /// `fmi2Discard`, `fmi2Error` or `fmi2Fatal`.
    pub status: fmi2Status,
    /// Logged through the host's logger.
    pub message: String,
}

impl FmuError {
    /// An `fmi2Error` with a message.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: fmi2Status::Error,
            message: message.into(),
        }
    }

    /// An `fmi2Discard` with a message.
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: fmi2Status::Discard,
            message: message.into(),
        }
    }

    /// The error for a value reference the model does not have (or not of this type).
    pub fn unknown_variable(kind: &str, vr: u32) -> Self {
        Self::error(format!("unknown {kind} value reference {vr}"))
    }
}
