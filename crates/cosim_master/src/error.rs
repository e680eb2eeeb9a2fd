//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while describing, writing, reading or running a co-simulation.
///
/// Variants name what is wrong: the component, the variable, the connection (as
/// `from.var -> to.var`), the XML element and attribute, the file, or the time of a failed step.
#[derive(Debug, thiserror::Error)]
pub enum CosimError {
    /// The controller FMU of [`crate::FmuController`] refused a call or lacks a variable.
    #[error("controller FMU")]
    Fmu(#[from] fmi_import::Fmi2Error),
    /// The scenario cannot be expressed with the FMU's parameters.
    #[error("scenario `{scenario}` cannot run in the controller FMU: {reason}")]
    Unsupported {
        /// The scenario id.
        scenario: String,
        /// Why.
        reason: String,
    },

    // ----- system structure --------------------------------------------------------------------
    /// Two components have the same instance name.
    #[error("component `{name}` is declared twice")]
    DuplicateComponent {
        /// The instance name.
        name: String,
    },
    /// A connection or start value names a component that the system does not have.
    #[error("{context}: no component `{component}` in the system")]
    UnknownComponent {
        /// Where it is named, e.g. `connection plant.q[1] -> controller.q[1]`.
        context: String,
        /// The missing component.
        component: String,
    },
    /// A connection or start value names a variable that the component's FMU does not have.
    #[error("{context}: component `{component}` ({fmu}) has no variable `{variable}`")]
    UnknownVariable {
        /// Where it is named.
        context: String,
        /// The component.
        component: String,
        /// Its FMU file.
        fmu: String,
        /// The missing variable.
        variable: String,
    },
    /// A connection does not run from an output to an input.
    #[error("connection {connection}: `{variable}` has causality {found}, but must be {expected}")]
    CausalityMismatch {
        /// The connection.
        connection: String,
        /// The offending end, `component.variable`.
        variable: String,
        /// What it must be (`output` at the start, `input` at the end).
        expected: &'static str,
        /// What it is.
        found: String,
    },
    /// The two ends of a connection, or a start value and its variable, have different types.
    #[error("{context}: `{variable}` is {found}, but {expected} was given")]
    TypeMismatch {
        /// The connection or start value.
        context: String,
        /// The variable, `component.variable`.
        variable: String,
        /// The type the system structure gives.
        expected: String,
        /// The variable's type in the FMU.
        found: String,
    },
    /// One input is fed by two connections.
    #[error("input `{input}` is fed by two connections: {first} and {second}")]
    InputConnectedTwice {
        /// The input, `component.variable`.
        input: String,
        /// The first connection.
        first: String,
        /// The second connection.
        second: String,
    },
    /// A start value is given for a variable that cannot take one before initialization.
    #[error("start value for `{variable}`: its causality is {causality}; only parameters and inputs take start values")]
    NotSettable {
        /// The variable, `component.variable`.
        variable: String,
        /// Its causality.
        causality: String,
    },
    /// Direct-feedthrough outputs form a cycle through the connections: there is no order in
    /// which every output can be read after the inputs it depends on are set.
    #[error("algebraic loop of direct-feedthrough outputs: {cycle}")]
    AlgebraicLoop {
        /// The connections of the cycle, in order.
        cycle: String,
    },
    /// Step size, start or stop time make no fixed-step grid.
    #[error("experiment: {reason}")]
    InvalidExperiment {
        /// Why.
        reason: String,
    },

    /// The run would exceed the caller's budget (steps, CSV bytes, memory).
    #[error(transparent)]
    OverBudget(exo_sim::SimError),

    // ----- files -------------------------------------------------------------------------------
    /// A system structure file is not what the format requires.
    #[error("{file}: <{element}>{}: {reason}", attribute.as_ref().map(|a| format!(" attribute `{a}`")).unwrap_or_default())]
    MalformedSystem {
        /// The file (or `SystemStructure.ssd` for text).
        file: String,
        /// The element concerned.
        element: String,
        /// The attribute concerned, if one.
        attribute: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// A file system operation failed.
    #[error("cannot {action} {path}")]
    Io {
        /// What was attempted.
        action: &'static str,
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A `.ssp` archive cannot be written or read, or holds an unsafe entry.
    #[error("{archive}: {reason}")]
    Archive {
        /// The `.ssp` file.
        archive: PathBuf,
        /// What is wrong.
        reason: String,
    },

    // ----- running -----------------------------------------------------------------------------
    /// A component's FMU could not be loaded.
    #[error("component `{component}`: cannot load {path}")]
    LoadFmu {
        /// The component.
        component: String,
        /// The FMU file.
        path: PathBuf,
        /// The importer's error (boxed: it is large).
        source: Box<fmi_import::Fmi2Error>,
    },
    /// A component's FMU refused a call; the importer's error carries the FMU's last message.
    #[error("component `{component}`{}", time_s.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    Component {
        /// The component.
        component: String,
        /// The communication point, once stepping.
        time_s: Option<f64>,
        /// The importer's error (function, status, FMU message; boxed: it is large).
        source: Box<fmi_import::Fmi2Error>,
    },
    /// A component's variable cannot take part in the system as asked (an FMI 3.0 array in a
    /// connection, a structural parameter as a start value, an extent not known at load).
    #[error("component `{component}`: variable `{variable}`: {reason}")]
    UnsupportedVariable {
        /// The component.
        component: String,
        /// The variable.
        variable: String,
        /// Why.
        reason: String,
    },
}
