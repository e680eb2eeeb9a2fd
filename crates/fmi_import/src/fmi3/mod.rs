//! FMI 3.0 Co-Simulation: the model description (`description.rs`, checked by `validate.rs` from `raw.rs`), the binding
//! of the fmi3 functions (`binding.rs`, the only `unsafe` here), [`Fmu3`] and [`Instance3`].
//! FMI 3.0 shares the archive checks, the limits, the error type, the log sink and the
//! causality/variability/initial types with 2.0.

mod binding;
mod description;
mod fmu;
mod instance;
mod raw;
mod validate;

pub use binding::StepResult;
pub use description::{
    CoSimulation3, Dimension, ModelDescription3, ModelStructure3, Unknown3, Variable3, VariableType,
};
pub use fmu::Fmu3;
pub use instance::{FmuState3, Instance3, State3};
