//! FMI 3.0 Co-Simulation: the model description (`description.rs` over `raw.rs`), the binding
//! of the fmi3 functions and the [`Instance3`] API.

mod description;
mod raw;

pub use description::{
    CoSimulation3, Dimension, ModelDescription3, ModelStructure3, Unknown3, Variable3, VariableType,
};
