//! The FTDO + NTSMC fixed-time controller of Zhang et al. (2020) as an FMI 2.0 and an FMI 3.0 Co-Simulation FMU
//! (one library exports both `fmi2*` and `fmi3*`).
//!
//! The model is `exo_controller_core` (re-exported here): the variable table, the
//! modelDescription, get/set, doStep and FMU states of [`ControllerFmu`]; this crate adds the C
//! symbols:
//! the `fmi2*` symbols come from `fmi_export::export_fmi2!`, the `fmi3*` ones from
//! `fmi_export::export_fmi3!`.
//!
//! Build the `.fmu` with `bash fmu/exo_controller/build.sh` (writes `target/fmu/exo_controller.fmu`).

pub use exo_controller_core::{
    description, variables, AccessError, ControllerFmu, MODEL_IDENTIFIER,
};

/// The 44 `fmi2*` functions (public so that tests can drive the C ABI in-process).
#[allow(unsafe_code, missing_docs)]
pub mod exports {
    fmi_export::export_fmi2!(exo_controller_core::ControllerFmu);
}

/// The 75 `fmi3*` functions, from the same model (the names do not clash with `fmi2*`).
#[allow(unsafe_code, missing_docs)]
pub mod exports3 {
    fmi_export::export_fmi3!(exo_controller_core::ControllerFmu);
}
