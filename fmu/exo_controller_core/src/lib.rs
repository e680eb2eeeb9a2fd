//! The controller FMUs' model, without the C symbols (an rlib that two cdylibs link: the `fmi2*`
//! symbols of one crate would clash in the other).
//!
//! - [`variables`]: the variable tables (the paper's; the arm's for 1 to 7 joints); they generate
//!   the modelDescription and drive get/set;
//! - [`description`]: the paper FMU's `modelDescription.xml` (GUID = hash of its content) and
//!   HTML documentation, and the dependencies of any table's outputs;
//! - [`Parameters`] and the inputs, each variable in a typed field (`parameters`: the one mapping
//!   from a variable to its field, the start values);
//! - [`Controller`]: the model behind the FMI functions for N joints and a [`Nominal`] model
//!   (`model`; `exo_control` does the control); its get/set (`access`) write each variable's
//!   field directly, a joint vector at a time, and refuse with an [`AccessError`] naming the
//!   variable and the rule; `fmu`: the FMI model (lifecycle, doStep, FMU states).
//!   [`ControllerFmu`] is the paper's (N = 5, the closed form, [`PaperNominal`]).
//!
//! The modules point one way: `variables` ← `error` ← `parameters` ← `model` ← `access` ← `fmu`
//! (`description` beside them, below `model` and `fmu`).
//!
//! Timing: the host sets `q`, `qd` (and the reference) at a communication point and reads `tau`
//! (direct feedthrough); `fmi2DoStep(t, h)` advances the observer by one explicit Euler step of the
//! host's `h`. There is no internal period: the communication step is the control period.

mod access;
pub mod description;
mod error;
mod fmu;
mod model;
mod parameters;
pub mod variables;

pub use error::AccessError;
pub use model::{Controller, ControllerFmu, Nominal, PaperNominal};
pub use parameters::Parameters;

/// The paper FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_controller";
