//! An importer for FMI 2.0 Co-Simulation FMUs: open a `.fmu`, check it, load its binary, and run
//! instances through a safe, typestate API.
//!
//! ```no_run
//! # fn main() -> Result<(), fmi_import::Fmi2Error> {
//! use fmi_import::Fmu;
//!
//! let fmu = Fmu::from_file("target/fmu/exo_controller.fmu")?;
//! let mut ctl = fmu.instantiate("controller")?;
//! ctl.set_boolean_by_name("use_internal_reference", true)?;
//! ctl.setup_experiment(None, 0.0, None)?;
//! let mut ctl = ctl.enter_initialization_mode()?.exit_initialization_mode()?;
//! let q = [fmu.vr_by_name("q[1]")?];
//! let tau = [fmu.vr_by_name("tau[1]")?];
//! let mut out = [0.0];
//! ctl.set_real(&q, &[0.1])?;
//! ctl.get_real(&tau, &mut out)?;
//! ctl.do_step(0.0, 1.25e-4)?;
//! # Ok(()) }
//! ```
//!
//! # Layers, from the outside world in
//!
//! 1. **Archive** (`archive.rs`, safe): the zip is unpacked into a private temporary folder
//!    (`tempfile`, mode 0700). Before anything is written, every entry is checked: `..`
//!    components ([`Fmi2Error::EntryEscapes`]), absolute paths ([`Fmi2Error::AbsoluteEntry`]),
//!    symbolic links ([`Fmi2Error::SymlinkEntry`]), more than [`MAX_ENTRIES`] entries
//!    ([`Fmi2Error::TooManyEntries`]), more than [`MAX_UNPACKED_BYTES`] declared, and again while
//!    inflating, so lying headers do not help ([`Fmi2Error::ArchiveTooLarge`]); an entry that
//!    inflates past its own declared size stops one byte later
//!    ([`Fmi2Error::EntryLargerThanDeclared`]). Then
//!    `modelDescription.xml` ([`Fmi2Error::MissingModelDescription`]) and
//!    `binaries/linux64/<modelIdentifier>.so` ([`Fmi2Error::MissingBinary`]) must exist.
//! 2. **Model description** ([`ModelDescription`], safe): at most
//!    [`MAX_MODEL_DESCRIPTION_BYTES`] ([`Fmi2Error::ModelDescriptionTooLarge`]), UTF-8
//!    ([`Fmi2Error::NotUtf8`]), elements nested at most [`MAX_XML_DEPTH`] deep
//!    ([`Fmi2Error::XmlTooDeep`]); then serde + quick-xml into string-typed raw
//!    structs (unknown elements and attributes are ignored), then a checking pass into typed
//!    values: value references, causality, variability, initial, start, units (declared in
//!    `<UnitDefinitions>`, inherited from `declaredType`), the `<CoSimulation>` flags with the XSD
//!    defaults ([`CoSimulation`]), and `<ModelStructure>` ([`Unknown::dependencies`] keeps
//!    "attribute absent" (`None`) apart from "present but empty" (`Some(vec![])`)). Every error
//!    names the element or variable and the attribute.
//! 3. **Binding** (`binding.rs`, the only module with `unsafe` besides the logger): `libloading`
//!    opens the binary (`RTLD_LAZY | RTLD_LOCAL`) and resolves all 34 common and Co-Simulation
//!    functions ([`COSIMULATION_FUNCTIONS`]) up front; [`Fmi2Error::MissingSymbols`] lists every
//!    missing one. `fmi2GetVersion` must say `2.0` and `fmi2GetTypesPlatform` `default`. Each FFI
//!    call is one method that checks slice lengths and returns the raw status.
//! 4. **Logger** (`logger.rs` + `logger.c`): FMI 2's logger is C-variadic, so a C shim built by
//!    `build.rs` formats with `vsnprintf` (on the stack up to 1 KiB) and forwards the text to a
//!    panic-free Rust function through the instance's log sink, which `componentEnvironment`
//!    points to. Each instance keeps its last [`MAX_LOG_MESSAGES`] messages ([`LogMessage`]);
//!    a failing call's error carries the most severe message logged during that call.
//! 5. **Instance** ([`Instance`], safe): the lifecycle as a typestate: [`Fmu::instantiate`] →
//!    [`Instance<Instantiated>`] (`set_*`, [`Instance::setup_experiment`]) →
//!    [`Instance::enter_initialization_mode`] → [`Instance<Initializing>`] (`set_*`, `get_*`) →
//!    [`Instance::exit_initialization_mode`] → [`Instance<Stepping>`] ([`Instance::do_step`],
//!    `set_*`, `get_*`, status queries, [`Instance::set_fmu_state`]) → [`Instance::terminate`]
//!    → [`Instance<Terminated>`]; [`Instance::reset`] from any state. Calls that the standard
//!    forbids in a state do not exist on it. Statuses become `Result<Status, Fmi2Error>`: OK and
//!    Warning are [`Status`], Discard/Error/Fatal are [`Fmi2Error::Discard`],
//!    [`Fmi2Error::Error`], [`Fmi2Error::Fatal`] with the function name and the FMU's message.
//!    After `fmi2Fatal` no function of that binary is called again. Variables by name:
//!    [`Instance::vr_by_name`], [`Instance::set_real_by_name`], …; FMU states:
//!    [`Instance::get_fmu_state`], [`Instance::serialize_fmu_state`],
//!    [`Instance::deserialize_fmu_state`], [`Instance::free_fmu_state`] ([`FmuState`] handles
//!    owned by the instance). Dropping an instance frees its saved states, then calls
//!    `fmi2FreeInstance`; the callbacks and the log sink are boxed and outlive the FMU instance,
//!    and the library (an `Arc`) outlives every instance.
//!
//! Misuse is a compile error, e.g. stepping before initialization:
//!
//! ```compile_fail
//! fn step_too_early(mut c: fmi_import::Instance<fmi_import::Instantiated>) {
//!     c.do_step(0.0, 1e-3); // no method `do_step` on Instance<Instantiated>
//! }
//! ```
//!
//! or reading outputs before `fmi2EnterInitializationMode`:
//!
//! ```compile_fail
//! fn read_too_early(mut c: fmi_import::Instance<fmi_import::Instantiated>) {
//!     let mut tau = [0.0];
//!     c.get_real(&[25], &mut tau); // Instantiated is not CanGet
//! }
//! ```
//!
//! Every string the FMU returns is copied before the next call. `set_real`, `get_real` and
//! `do_step` do not allocate (Boolean get/set convert through a reused buffer). An instance is
//! `Send` (calls go one at a time through `&mut self`), not `Sync`.

mod archive;
mod binding;
mod data_type;
mod description;
mod error;
pub mod fmi3;
mod fmu;
mod instance;
mod logger;
mod symbols;

pub use archive::{
    unpack_archive, Limits, MAX_ENTRIES, MAX_MODEL_DESCRIPTION_BYTES, MAX_UNPACKED_BYTES,
};
pub use binding::COSIMULATION_FUNCTIONS;
pub use data_type::DataType;
pub use description::MAX_XML_DEPTH;
pub use description::{
    BaseUnit, BooleanAttributes, Causality, CoSimulation, DefaultExperiment, DependencyKind,
    DisplayUnit, EnumerationAttributes, EnumerationItem, Initial, IntegerAttributes, LogCategory,
    ModelDescription, ModelStructure, NamingConvention, RealAttributes, ScalarVariable, SimpleType,
    SimpleTypeKind, StringAttributes, Unit, Unknown, Variability, VariableKind,
};
pub use error::{Fmi2Error, Result};
pub use fmi_ffi::fmi2 as ffi;
/// The workspace's one XML escaper (for the master's SSD and OSP writers).
pub use fmi_ffi::xml;
pub use fmu::{load, load_with_limits, AnyFmu, Fmu};
pub use instance::{
    CanGet, CanSet, FmuState, Initializing, Instance, InstanceOptions, Instantiated, State, Status,
    Stepping, Terminated,
};
pub use logger::{LogMessage, MAX_LOG_MESSAGES};
