//! The FTDO + NTSMC fixed-time controller of Zhang et al. (2020) as an FMI 2.0 and an FMI 3.0 Co-Simulation FMU
//! (one library exports both `fmi2*` and `fmi3*`).
//!
//! - [`variables`]: the variable table; it generates the modelDescription and drives get/set;
//! - [`description`]: `modelDescription.xml` (GUID = hash of its content) and the HTML documentation;
//! - [`ControllerFmu`]: the model behind the FMI functions (`exo_control` does the control); its
//!   get/set (`access`) write each variable's field directly, a joint vector at a time, and refuse
//!   with an [`AccessError`] naming the variable and the rule;
//! - the `fmi2*` symbols come from `fmi_export::export_fmi2!`, the `fmi3*` ones from
//!   `fmi_export::export_fmi3!`.
//!
//! Timing: the host sets `q`, `qd` (and the reference) at a communication point and reads `tau`
//! (direct feedthrough); `fmi2DoStep(t, h)` advances the observer by one explicit Euler step of the
//! host's `h`. There is no internal period: the communication step is the control period.
//!
//! Build the `.fmu` with `bash fmu/exo_controller/build.sh` (writes `target/fmu/exo_controller.fmu`).

mod access;
pub mod description;
mod model;
pub mod variables;

pub use access::AccessError;
pub use model::ControllerFmu;

/// The FMU's `modelIdentifier` and binary name.
pub const MODEL_IDENTIFIER: &str = "exo_controller";

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(crate::ControllerFmu);
}

/// The 75 `fmi3*` functions, from the same model (the names do not clash with `fmi2*`).
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(crate::ControllerFmu);
}
