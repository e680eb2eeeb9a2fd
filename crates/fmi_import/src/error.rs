//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while importing or running an FMU.
///
/// Variants fall in four groups: the archive ([`Fmi2Error::EntryEscapes`] …), the
/// model description ([`Fmi2Error::MalformedXml`] …), the binary ([`Fmi2Error::MissingSymbols`] …)
/// and the running instance. FMI statuses map to `Result<Status, Fmi2Error>`: `fmi2OK`,
/// `fmi2Warning` and `fmi2Pending` are [`crate::Status`]; `fmi2Discard`, `fmi2Error` and
/// `fmi2Fatal` are [`Fmi2Error::Discard`], [`Fmi2Error::Error`] and [`Fmi2Error::Fatal`], each
/// with the function that returned it and the last message the FMU logged during that call.
#[derive(Debug, thiserror::Error)]
pub enum Fmi2Error {
    // ----- archive -----------------------------------------------------------------------------
    /// A file system operation failed.
    #[error("cannot {action} {path}")]
    Io {
        /// What was attempted ("open", "create", "write", …).
        action: &'static str,
        /// The path concerned.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The archive is not a readable zip file, or an entry cannot be read.
    #[error("{archive}: not a readable zip archive{}", entry.as_ref().map(|e| format!(" (entry {e:?})")).unwrap_or_default())]
    Zip {
        /// The `.fmu` file.
        archive: PathBuf,
        /// The entry being read, if the error concerns one.
        entry: Option<String>,
        /// The cause.
        source: zip::result::ZipError,
    },
    /// An entry's path leaves the extraction folder through `..` (zip slip).
    #[error("archive entry {entry:?} escapes the extraction folder (`..` component)")]
    EntryEscapes {
        /// The entry name as stored.
        entry: String,
    },
    /// An entry's path is absolute (`/x`, `\x` or `C:...`).
    #[error("archive entry {entry:?} has an absolute path")]
    AbsoluteEntry {
        /// The entry name as stored.
        entry: String,
    },
    /// An entry is a symbolic link; FMUs have no use for them and they can point anywhere.
    #[error("archive entry {entry:?} is a symbolic link")]
    SymlinkEntry {
        /// The entry name as stored.
        entry: String,
    },
    /// An entry's name is empty or contains a NUL character.
    #[error("archive entry {entry:?} has an invalid name")]
    InvalidEntryName {
        /// The entry name as stored.
        entry: String,
    },
    /// Two entries name the same file.
    #[error("archive entry {entry:?} appears more than once")]
    DuplicateEntry {
        /// The entry name as stored.
        entry: String,
    },
    /// The archive has more entries than [`crate::Limits::max_entries`]
    /// (default [`crate::MAX_ENTRIES`]).
    #[error("archive has {count} entries, more than the limit of {limit}")]
    TooManyEntries {
        /// Entries in the archive.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// The unpacked size exceeds [`crate::Limits::max_unpacked_bytes`]
    /// (default [`crate::MAX_UNPACKED_BYTES`]), by the sizes the archive declares or by the bytes
    /// actually inflated.
    #[error("archive unpacks to more than the limit of {limit} bytes (at entry {entry:?})")]
    ArchiveTooLarge {
        /// The entry at which the limit was crossed.
        entry: String,
        /// The limit in bytes.
        limit: u64,
    },
    /// An entry inflates to more bytes than its header declares (a zip bomb with lying sizes);
    /// unpacking stops one byte past the declared size.
    #[error(
        "archive entry {entry:?} inflates to more than the {declared} bytes its header declares"
    )]
    EntryLargerThanDeclared {
        /// The entry name as stored.
        entry: String,
        /// The size the archive declares for it.
        declared: u64,
    },
    /// The archive has no `modelDescription.xml` at its root.
    #[error("{archive}: no modelDescription.xml at the archive root")]
    MissingModelDescription {
        /// The `.fmu` file.
        archive: PathBuf,
    },
    /// The archive has no binary for this platform.
    #[error("no binary for this platform: the archive lacks {expected}")]
    MissingBinary {
        /// The path inside the archive that was looked for, e.g. `binaries/linux64/m.so`.
        expected: String,
    },
    /// FMI 2.0 defines no binary folder for this operating system and architecture.
    #[error("FMI 2.0 defines no binary folder for {os}/{arch}")]
    UnsupportedPlatform {
        /// `std::env::consts::OS`.
        os: &'static str,
        /// `std::env::consts::ARCH`.
        arch: &'static str,
    },

    // ----- model description -------------------------------------------------------------------
    /// `modelDescription.xml` is not well-formed XML or does not have the expected structure.
    #[error("{file}: malformed XML")]
    MalformedXml {
        /// The file (for an FMU, `<archive.fmu>/modelDescription.xml`).
        file: PathBuf,
        /// The parser's message.
        source: quick_xml::DeError,
    },
    /// `modelDescription.xml` is larger than [`crate::Limits::max_model_description_bytes`]
    /// (default [`crate::MAX_MODEL_DESCRIPTION_BYTES`]).
    #[error("{file}: {size} bytes, more than the limit of {limit} bytes for a model description")]
    ModelDescriptionTooLarge {
        /// The file.
        file: PathBuf,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// `modelDescription.xml` is not UTF-8 (FMI 2.0 requires UTF-8).
    #[error("{file}: not UTF-8 (FMI 2.0 requires it): invalid byte at offset {offset}")]
    NotUtf8 {
        /// The file.
        file: PathBuf,
        /// Where the first invalid byte is.
        offset: usize,
    },
    /// Elements nest deeper than [`crate::MAX_XML_DEPTH`] (an FMI 2.0 description needs 5 levels;
    /// the limit leaves room for vendor annotations and stops pathological nesting).
    #[error("modelDescription.xml: elements nest deeper than the limit of {limit} levels (at byte {offset})")]
    XmlTooDeep {
        /// The limit.
        limit: usize,
        /// Byte offset where the limit was crossed.
        offset: u64,
    },
    /// A required element is absent.
    #[error("modelDescription.xml: {parent} has no <{element}> element")]
    MissingElement {
        /// The element expected.
        element: &'static str,
        /// Where it was expected.
        parent: String,
    },
    /// A required attribute is absent.
    #[error("modelDescription.xml: {element} has no {attribute} attribute")]
    MissingAttribute {
        /// The element, e.g. `ScalarVariable "tau[1]"`.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// An attribute's value is not what the schema allows.
    #[error("modelDescription.xml: {element}: {attribute}={value:?} is not {expected}")]
    InvalidAttribute {
        /// The element, e.g. `ScalarVariable "tau[1]"`.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value found.
        value: String,
        /// What the schema allows.
        expected: &'static str,
    },
    /// The file is not FMI 2.0.
    #[error("modelDescription.xml: fmiVersion={found:?}, this importer reads FMI 2.0 and 3.0")]
    UnsupportedFmiVersion {
        /// The `fmiVersion` attribute.
        found: String,
    },
    /// A value of an FMI 3.0 model description breaks a rule of the standard.
    #[error("modelDescription.xml: {element}: {attribute}={value:?}: {rule}")]
    RuleViolation {
        /// The element, e.g. `Float64 "y"`.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value found.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// The FMU needs an interface or feature this importer does not implement.
    #[error("{model}: {reason}")]
    Unsupported {
        /// The model name.
        model: String,
        /// What is missing, and why it is needed.
        reason: String,
    },
    /// The FMU has no `<CoSimulation>` element (Model Exchange only).
    #[error("modelDescription.xml: the FMU does not support Co-Simulation (no <CoSimulation>)")]
    NotCoSimulation,
    /// A `ScalarVariable` does not have exactly one type element (Real, Integer, …).
    #[error("modelDescription.xml: ScalarVariable {variable:?} has {count} type elements (Real, Integer, Boolean, String, Enumeration), expected exactly one")]
    VariableType {
        /// The variable name.
        variable: String,
        /// How many type elements it has.
        count: usize,
    },
    /// Two variables share a name.
    #[error("modelDescription.xml: the variable name {name:?} is not unique")]
    DuplicateVariableName {
        /// The name.
        name: String,
    },
    /// A variable uses a unit that `<UnitDefinitions>` does not declare.
    #[error("modelDescription.xml: variable {variable:?} uses unit {unit:?}, which <UnitDefinitions> does not declare")]
    UndefinedUnit {
        /// The variable (or type definition).
        variable: String,
        /// The unit.
        unit: String,
    },
    /// A `declaredType` names no `<SimpleType>` of the right kind.
    #[error("modelDescription.xml: variable {variable:?} has declaredType={declared_type:?}, which <TypeDefinitions> does not define as {expected}")]
    UnknownDeclaredType {
        /// The variable.
        variable: String,
        /// The type name.
        declared_type: String,
        /// The kind of type expected (e.g. `an Enumeration`).
        expected: &'static str,
    },
    /// A `ModelStructure` index (1-based into `ModelVariables`) is out of range.
    #[error("modelDescription.xml: ModelStructure/{list}: index {index} is not in 1..={count}")]
    IndexOutOfRange {
        /// `Outputs`, `Derivatives` or `InitialUnknowns` (and `dependencies` when it is one of those).
        list: &'static str,
        /// The index.
        index: u32,
        /// The number of variables.
        count: usize,
    },
    /// `dependencies` and `dependenciesKind` have different lengths.
    #[error("modelDescription.xml: ModelStructure/{list}/Unknown index={index}: {dependencies} dependencies but {kinds} dependenciesKind entries")]
    DependencyKindsLength {
        /// `Outputs`, `Derivatives` or `InitialUnknowns`.
        list: &'static str,
        /// The unknown's index.
        index: u32,
        /// Length of `dependencies`.
        dependencies: usize,
        /// Length of `dependenciesKind`.
        kinds: usize,
    },
    /// `modelIdentifier` cannot name a binary (it must be a C identifier).
    #[error("modelDescription.xml: modelIdentifier={identifier:?} is not a valid C identifier")]
    InvalidModelIdentifier {
        /// The identifier.
        identifier: String,
    },

    // ----- binary ------------------------------------------------------------------------------
    /// The binary cannot be loaded.
    #[error("cannot load {path}")]
    LoadLibrary {
        /// The shared library.
        path: PathBuf,
        /// The loader's message.
        source: libloading::Error,
    },
    /// The binary lacks FMI 2.0 functions; all are listed.
    #[error("{library} lacks {} of the 34 FMI 2.0 Co-Simulation functions: {}", missing.len(), missing.join(", "))]
    MissingSymbols {
        /// The shared library.
        library: PathBuf,
        /// Every missing function name.
        missing: Vec<&'static str>,
    },
    /// `fmi2GetVersion` or `fmi2GetTypesPlatform` returned an unexpected value.
    #[error("{function} returned {found:?}, expected {expected:?}")]
    BinaryMismatch {
        /// The function.
        function: &'static str,
        /// The value returned (copied).
        found: String,
        /// The value expected.
        expected: &'static str,
    },

    // ----- instance ----------------------------------------------------------------------------
    /// `fmi2Instantiate` returned NULL (for example a GUID that does not match the binary).
    #[error(
        "fmi2Instantiate returned NULL for instance {instance_name:?}{}",
        log_suffix(last_message)
    )]
    InstantiationFailed {
        /// The instance name.
        instance_name: String,
        /// The FMU's last log message during the call.
        last_message: Option<String>,
    },
    /// The model declares `canBeInstantiatedOnlyOncePerProcess` and already has an instance.
    #[error("{model_identifier} can be instantiated only once per process")]
    InstantiatedOnlyOnce {
        /// The model identifier.
        model_identifier: String,
    },
    /// A function returned `fmi2Discard`.
    #[error(
        "{function} returned {}Discard{}",
        prefix(function),
        log_suffix(last_message)
    )]
    Discard {
        /// The function.
        function: &'static str,
        /// The FMU's last log message during the call.
        last_message: Option<String>,
    },
    /// A function returned `fmi2Error`: the instance is unusable except for reset, FMU state
    /// restore and free.
    #[error(
        "{function} returned {}Error{}",
        prefix(function),
        log_suffix(last_message)
    )]
    Error {
        /// The function.
        function: &'static str,
        /// The FMU's last log message during the call.
        last_message: Option<String>,
    },
    /// A function returned `fmi2Fatal`: every instance of this binary is unusable, and no
    /// function of it is called again (not even `fmi2FreeInstance`).
    #[error(
        "{function} returned {}Fatal{}",
        prefix(function),
        log_suffix(last_message)
    )]
    Fatal {
        /// The function.
        function: &'static str,
        /// The FMU's last log message during the call.
        last_message: Option<String>,
    },
    /// A function returned a status outside the FMI 2.0 range.
    #[error("{function} returned the unknown status {status}")]
    UnknownStatus {
        /// The function.
        function: &'static str,
        /// The raw value.
        status: i32,
    },
    /// A function returned `fmi2Pending` although the importer never asks for asynchronous steps.
    #[error("{function} returned fmi2Pending; asynchronous steps are not supported")]
    Pending {
        /// The function.
        function: &'static str,
    },
    /// An earlier call returned `fmi2Fatal`, so no function of this binary is called any more.
    #[error("{function} not called: an earlier call returned fmi2Fatal")]
    FmuCorrupted {
        /// The function that was not called.
        function: &'static str,
    },
    /// No variable has this name.
    #[error("the FMU has no variable named {name:?}")]
    UnknownVariable {
        /// The name.
        name: String,
    },
    /// A variable has another type than the accessor used.
    #[error("variable {name:?} is {found}, not {expected}")]
    WrongVariableType {
        /// The name.
        name: String,
        /// The type the accessor handles.
        expected: crate::data_type::DataType,
        /// The variable's type.
        found: crate::data_type::DataType,
    },
    /// Value references and values have different lengths.
    #[error("{function}: {references} value references but {values} values")]
    LengthMismatch {
        /// The function.
        function: &'static str,
        /// Number of value references.
        references: usize,
        /// Number of values.
        values: usize,
    },
    /// A string passed to the FMU contains a NUL character.
    #[error("{what} {value:?} contains a NUL character")]
    NulInString {
        /// What the string is (instance name, string value, …).
        what: &'static str,
        /// The string.
        value: String,
    },
    /// An FMI 3.0 function called in a state where the standard forbids it (refused before the
    /// call reaches the FMU).
    #[error("{function} is not allowed in state {state} (allowed: {allowed})")]
    WrongState {
        /// The function.
        function: &'static str,
        /// The instance's state.
        state: &'static str,
        /// The states that allow it.
        allowed: &'static str,
    },
    /// An [`crate::FmuState`] does not belong to this instance.
    #[error("the FMU state was saved by another instance")]
    ForeignFmuState,
    /// The FMU's `fmi2SerializeFMUstate`/`fmi2GetStringStatus` broke the contract (e.g. NULL).
    #[error("{function}: {problem}")]
    ContractViolation {
        /// The function.
        function: &'static str,
        /// What was wrong.
        problem: &'static str,
    },
}

fn log_suffix(message: &Option<String>) -> String {
    match message {
        Some(m) => format!(": FMU log: {m}"),
        None => " (the FMU logged nothing)".to_owned(),
    }
}

/// `Result` with [`Fmi2Error`].
pub type Result<T, E = Fmi2Error> = std::result::Result<T, E>;

/// `fmi2` or `fmi3`: the status names of the version the function belongs to.
fn prefix(function: &str) -> &'static str {
    if function.starts_with("fmi3") {
        "fmi3"
    } else {
        "fmi2"
    }
}
