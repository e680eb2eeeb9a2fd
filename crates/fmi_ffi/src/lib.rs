//! The C types of FMI 2.0 and FMI 3.0, written by hand from the standards' headers: one module per
//! version, no logic.
//!
//! The export layer (`fmi_export`) and the importer (`fmi_import`) both build on these types, so
//! both sides of the ABI share one definition. Names follow the standard's C names.

pub mod fmi2;
