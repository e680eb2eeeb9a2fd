//! An FMI 3.0 `modelDescription.xml`, typed: the raw serde layer is `raw.rs`, the checks of the
//! 3.0 rules into [`ModelDescription3`] are `validate.rs`. Shared concepts (causality, variability, initial,
//! units, the default experiment, dependency kinds) are the 2.0 types; what 3.0 adds (fourteen
//! variable types, arrays with structural dimensions, value-reference based `<ModelStructure>`,
//! the new `<CoSimulation>` flags) is here.

use std::collections::HashMap;
use std::path::Path;

use super::validate::validate;
use crate::description::{
    in_file, parse_raw, read_limited, Causality, DefaultExperiment, DependencyKind, Initial,
    LogCategory, Unit, Variability,
};
use crate::error::Result;

/// A parsed and checked FMI 3.0 model description (Co-Simulation).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription3 {
    /// `fmiVersion`, `3.0` or a 3.0.x revision.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `instantiationToken`, passed to `fmi3InstantiateCoSimulation`.
    pub instantiation_token: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// The `<CoSimulation>` element with the XSD defaults filled in.
    pub co_simulation: CoSimulation3,
    /// Whether the FMU also offers Model Exchange (not used by this importer).
    pub has_model_exchange: bool,
    /// Whether the FMU offers Scheduled Execution (not implemented by this importer).
    pub has_scheduled_execution: bool,
    /// `<UnitDefinitions>`.
    pub units: Vec<Unit>,
    /// `<LogCategories>`.
    pub log_categories: Vec<LogCategory>,
    /// `<DefaultExperiment>`.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>` in file order.
    pub model_variables: Vec<Variable3>,
    /// `<ModelStructure>`.
    pub model_structure: ModelStructure3,
    pub(super) by_name: HashMap<String, usize>,
    pub(super) by_vr: HashMap<u32, usize>,
}

/// `<CoSimulation>` of FMI 3.0, XSD defaults (all false, no fixed step) filled in.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation3 {
    /// `modelIdentifier`: the binary's file name without suffix.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canGetAndSetFMUState`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUState`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivatives`.
    pub provides_directional_derivatives: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `fixedInternalStepSize` (s), if the FMU integrates with one.
    pub fixed_internal_step_size_s: Option<f64>,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `providesIntermediateUpdate`.
    pub provides_intermediate_update: bool,
    /// `mightReturnEarlyFromDoStep`.
    pub might_return_early_from_do_step: bool,
    /// `canReturnEarlyAfterIntermediateUpdate`.
    pub can_return_early_after_intermediate_update: bool,
    /// `hasEventMode`.
    pub has_event_mode: bool,
}

/// The type element of an FMI 3.0 variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    /// `Float32` (`f32`).
    Float32,
    /// `Float64` (`f64`).
    Float64,
    /// `Int8`.
    Int8,
    /// `UInt8`.
    UInt8,
    /// `Int16`.
    Int16,
    /// `UInt16`.
    UInt16,
    /// `Int32`.
    Int32,
    /// `UInt32`.
    UInt32,
    /// `Int64`.
    Int64,
    /// `UInt64`.
    UInt64,
    /// `Boolean` (`fmi3Boolean`, a C `bool`).
    Boolean,
    /// `String`.
    String,
    /// `Binary` (bytes; `start` in hex).
    Binary,
    /// `Enumeration` (get/set as `Int64`).
    Enumeration,
    /// `Clock` (Scheduled Execution and event mode only).
    Clock,
}

impl VariableType {
    /// The element name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Float32 => "Float32",
            Self::Float64 => "Float64",
            Self::Int8 => "Int8",
            Self::UInt8 => "UInt8",
            Self::Int16 => "Int16",
            Self::UInt16 => "UInt16",
            Self::Int32 => "Int32",
            Self::UInt32 => "UInt32",
            Self::Int64 => "Int64",
            Self::UInt64 => "UInt64",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Binary => "Binary",
            Self::Enumeration => "Enumeration",
            Self::Clock => "Clock",
        }
    }

    /// Float32 or Float64.
    pub fn is_float(self) -> bool {
        matches!(self, Self::Float32 | Self::Float64)
    }

    /// One of the eight integer types or Enumeration.
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Self::Int8
                | Self::UInt8
                | Self::Int16
                | Self::UInt16
                | Self::Int32
                | Self::UInt32
                | Self::Int64
                | Self::UInt64
                | Self::Enumeration
        )
    }
}

/// One `<Dimension>` of an array variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// `start=n`: a fixed extent.
    Fixed(u64),
    /// `valueReference=vr`: the extent is the value of a structural parameter or constant.
    Variable(u32),
}

/// One FMI 3.0 variable (scalar, or an array when `dimensions` is not empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    /// `name`.
    pub name: String,
    /// `valueReference` (unique in FMI 3.0).
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// The type element.
    pub variable_type: VariableType,
    /// `causality` (default local).
    pub causality: Causality,
    /// `variability` (default continuous for floats, discrete otherwise; fixed for structural
    /// parameters is not defaulted: the standard requires it to be given).
    pub variability: Variability,
    /// `initial`, with the 3.0 table's default when absent (`None` for independent and clocks).
    pub initial: Option<Initial>,
    /// `<Dimension>` elements in order (row-major), empty for a scalar.
    pub dimensions: Vec<Dimension>,
    /// The start value(s) as written (`start` split at whitespace, or the `<Start value>`
    /// children of String and Binary), checked to parse as the type.
    pub start: Vec<String>,
    /// `unit`.
    pub unit: Option<String>,
    /// `derivative`: the value reference of the state this is the derivative of.
    pub derivative: Option<u32>,
    /// The names of its `<Alias>` elements (same value reference, same value).
    pub aliases: Vec<String>,
}

/// `<ModelStructure>` of FMI 3.0 (every reference is a value reference).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure3 {
    /// `<Output>` elements.
    pub outputs: Vec<Unknown3>,
    /// `<ContinuousStateDerivative>` elements.
    pub continuous_state_derivatives: Vec<Unknown3>,
    /// `<InitialUnknown>` elements.
    pub initial_unknowns: Vec<Unknown3>,
    /// How many `<EventIndicator>` elements.
    pub event_indicators: usize,
}

/// One element of a `<ModelStructure>` list.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown3 {
    /// `valueReference` of the unknown.
    pub value_reference: u32,
    /// `dependencies` (value references); `None` = attribute absent = depends on everything.
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`, as long as `dependencies`.
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

impl ModelDescription3 {
    /// Parses and checks the text of an FMI 3.0 `modelDescription.xml`.
    pub fn parse(xml: &str) -> Result<Self> {
        validate(parse_raw(xml)?)
    }

    /// Reads and checks the file at `path` (at most `max_bytes`).
    pub fn from_file_with_limit(path: &Path, max_bytes: u64) -> Result<Self> {
        Self::parse(&read_limited(path, max_bytes)?).map_err(in_file(path))
    }

    /// The variable with this name or alias.
    pub fn variable(&self, name: &str) -> Option<&Variable3> {
        self.by_name
            .get(name)
            .and_then(|&i| self.model_variables.get(i))
    }

    /// The variable with this value reference.
    pub fn variable_by_vr(&self, vr: u32) -> Option<&Variable3> {
        self.by_vr
            .get(&vr)
            .and_then(|&i| self.model_variables.get(i))
    }

    /// The variables with `causality="output"`, in file order.
    pub fn outputs(&self) -> impl Iterator<Item = &Variable3> {
        self.model_variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// The number of elements of `v` with the structural parameters at their start values
    /// (1 for a scalar); `None` if a dimension's parameter has no usable start value.
    pub fn start_element_count(&self, v: &Variable3) -> Option<u64> {
        v.dimensions.iter().try_fold(1_u64, |n, d| {
            let extent = match *d {
                Dimension::Fixed(e) => e,
                Dimension::Variable(vr) => {
                    let p = self.variable_by_vr(vr)?;
                    p.start.first()?.parse::<u64>().ok()?
                }
            };
            n.checked_mul(extent)
        })
    }
}
