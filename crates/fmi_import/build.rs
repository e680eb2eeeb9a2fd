//! Compiles `src/logger.c`, the C side of the FMU logger callback (`logger_build.rs`).

const LOGGER_LIBRARY: &str = "fmi_import_logger";

include!("logger_build.rs");
