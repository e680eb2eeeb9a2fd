//! Compiles `src/logger.c`, the C side of the raw driver's logger callback
//! (`crates/fmi_import/logger_build.rs`).

const LOGGER_LIBRARY: &str = "fmi_stress_logger";

include!("../fmi_import/logger_build.rs");
