//! The five FMI 2.0 variable types, below both the description and the error (which names the
//! type a value reference was expected to have).

use std::fmt;

/// The five FMI 2.0 variable types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DataType {
    /// `Real` (`f64`).
    Real,
    /// `Integer` (`i32`).
    Integer,
    /// `Boolean` (`bool`).
    Boolean,
    /// `String`.
    String,
    /// `Enumeration` (an `i32` accessed with the Integer functions).
    Enumeration,
}

impl fmt::Display for DataType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Enumeration => "Enumeration",
        })
    }
}
