//! The reliability campaign at the FMU boundary (issue 9): the three built FMUs
//! (`target/fmu/*.fmu`) driven through their raw C symbols, the way a careless or hostile host
//! would, not through `fmi_import`'s safe wrapper (which refuses bad calls itself).
//!
//! - [`raw`]: [`FmuUnderTest`] unpacks a `.fmu` with `fmi_import` (for its checks and its
//!   model description), then `dlopen`s the binary again with `libloading` and resolves all 44
//!   `fmi2*` symbols as plain C function pointers; [`raw::LogCounters`] is the C logger's record.
//! - [`fuzz`]: a seeded call-sequence fuzzer ([`fuzz::run`]). It keeps an independent model of
//!   the FMI 2.0 Co-Simulation state machine for every live instance, so besides "no crash, no
//!   hang, every status in 0..=5" it checks that calls in the wrong state, NULL arguments, unknown
//!   value references, bad steps and foreign or damaged FMU states are `fmi2Error`, that calls
//!   which must succeed do, and that every Real read with `fmi2OK` is finite. It never passes a
//!   freed component (that is undefined behaviour by the standard, not a test of the FMU).
//! - [`cycles`]: instantiate / setup / step / FMU-state / free cycles for the leak check
//!   (`tests/fuzz/valgrind_cycles.sh`).
//!
//! Binaries: `fuzz-calls` (the long fuzz run, `tests/fuzz/run_long.sh`), `lifecycle-cycles`
//! (under valgrind), `state-blob` (serialize in one process, restore in another).
//!
//! Random numbers come from `rand_pcg` (already in the workspace for the other crates' property
//! tests): a seed reproduces a run call for call, which is what a failing fuzz report needs.

pub mod closed_loop;
pub mod cycles;
pub mod cycles3;
pub mod fuzz;
pub mod fuzz3;
pub mod raw;
pub mod states;

pub use raw::FmuUnderTest;

use std::path::PathBuf;

/// `e` and its causes on one line (`a: b: c`): the error types keep each cause out of their own
/// message and return it as `source()`, so `{e}` alone would drop it.
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

/// Everything that can go wrong in a stress driver (not in the FMU: the FMU's failures are
/// findings, reported as [`StressError::Violations`]).
#[derive(Debug, thiserror::Error)]
pub enum StressError {
    /// The `.fmu` could not be imported (missing file, refused archive, ...).
    #[error("importing {path}")]
    Import {
        /// The `.fmu`.
        path: PathBuf,
        /// The importer's error.
        source: fmi_import::Fmi2Error,
    },
    /// The binary could not be opened a second time.
    #[error("dlopen {path}")]
    Load {
        /// The shared library.
        path: PathBuf,
        /// The loader's message.
        source: libloading::Error,
    },
    /// The binary lacks an `fmi2*` symbol.
    #[error("{path} lacks the symbol {symbol}")]
    MissingSymbol {
        /// The shared library.
        path: PathBuf,
        /// The function.
        symbol: &'static str,
    },
    /// A string for the FMU contains a NUL byte.
    #[error("{what} contains a NUL byte")]
    Nul {
        /// Which string.
        what: &'static str,
    },
    /// The model description lacks a variable a driver needs.
    #[error("{model}: no variable named {name:?}")]
    UnknownVariable {
        /// The model identifier.
        model: String,
        /// The name.
        name: String,
    },
    /// An FMU call that must succeed did not.
    #[error("{function} returned status {status} ({context})")]
    CallFailed {
        /// The function.
        function: &'static str,
        /// The raw status.
        status: i32,
        /// What the driver was doing, and the FMU's last log message.
        context: String,
    },
    /// The FMU broke a property the fuzzer checks; each entry names the seed, the call index,
    /// the function and the rule.
    #[error("{} violation(s), first: {}", violations.len(), violations.first().map_or("", String::as_str))]
    Violations {
        /// Every violation found (the first [`fuzz::MAX_RECORDED_VIOLATIONS`]).
        violations: Vec<String>,
    },
}

/// `target/fmu/NAME.fmu` of this workspace (what `bash fmu/NAME/build.sh` writes).
pub fn built_fmu(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/fmu")
        .join(format!("{name}.fmu"))
}

/// The three FMUs of the project.
pub const FMU_NAMES: [&str; 3] = ["exo_controller", "exo_plant_paper", "exo_plant_rapier"];
