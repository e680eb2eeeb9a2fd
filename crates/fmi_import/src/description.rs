//! `modelDescription.xml`: serde + quick-xml into raw string-typed structs (lenient: unknown
//! elements and attributes are ignored), then a validating pass into the typed
//! [`ModelDescription`] (strict on everything the importer uses; every error names the element
//! or variable and the attribute).

use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use std::str::FromStr;

use crate::error::{Fmi2Error, Result};

// ===== public, validated model ==================================================================

/// A parsed and checked FMI 2.0 model description (Co-Simulation).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion`, always `"2.0"` here.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version`.
    pub version: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `variableNamingConvention` (default flat).
    pub variable_naming_convention: NamingConvention,
    /// `numberOfEventIndicators` (default 0).
    pub number_of_event_indicators: u32,
    /// The `<CoSimulation>` element with the XSD defaults filled in.
    pub co_simulation: CoSimulation,
    /// `<UnitDefinitions>`.
    pub units: Vec<Unit>,
    /// `<TypeDefinitions>`.
    pub type_definitions: Vec<SimpleType>,
    /// `<LogCategories>`.
    pub log_categories: Vec<LogCategory>,
    /// `<DefaultExperiment>`.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`, in file order: `Unknown` index `i` is `model_variables[i - 1]`.
    pub model_variables: Vec<ScalarVariable>,
    /// `<ModelStructure>`.
    pub model_structure: ModelStructure,
    by_name: HashMap<String, usize>,
}

/// `variableNamingConvention`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NamingConvention {
    /// Any string (the default).
    #[default]
    Flat,
    /// `a.b[1]` style names.
    Structured,
}

/// The `<CoSimulation>` capability flags; absent attributes take the XSD defaults (all `false`, order 0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CoSimulation {
    /// `modelIdentifier`: names the binary `binaries/<platform>/<modelIdentifier>.<ext>`.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (spelt as in the standard).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

/// `<Unit>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// `name`, e.g. `N.m`.
    pub name: String,
    /// `<BaseUnit>`: SI exponents, factor and offset.
    pub base_unit: Option<BaseUnit>,
    /// `<DisplayUnit>` elements.
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: `value_in_base = factor * value + offset` in `kg^kg m^m s^s A^A K^K mol^mol cd^cd rad^rad`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseUnit {
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of A.
    pub a: i32,
    /// Exponent of K.
    pub k: i32,
    /// Exponent of mol.
    pub mol: i32,
    /// Exponent of cd.
    pub cd: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor (default 1).
    pub factor: f64,
    /// Offset (default 0).
    pub offset: f64,
}

/// `<DisplayUnit>`.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    /// `name`.
    pub name: String,
    /// `factor` (default 1).
    pub factor: f64,
    /// `offset` (default 0).
    pub offset: f64,
}

/// `<SimpleType>` of `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    /// `name`, referenced by `declaredType`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
    /// The type element.
    pub kind: SimpleTypeKind,
}

/// The type element of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq)]
pub enum SimpleTypeKind {
    /// `<Real>`.
    Real {
        /// `quantity`.
        quantity: Option<String>,
        /// `unit`.
        unit: Option<String>,
        /// `displayUnit`.
        display_unit: Option<String>,
    },
    /// `<Integer>`.
    Integer {
        /// `quantity`.
        quantity: Option<String>,
    },
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
    /// `<Enumeration>`.
    Enumeration {
        /// `quantity`.
        quantity: Option<String>,
        /// `<Item>` elements.
        items: Vec<EnumerationItem>,
    },
}

/// `<Item>` of an enumeration type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnumerationItem {
    /// `name`.
    pub name: String,
    /// `value`.
    pub value: i32,
    /// `description`.
    pub description: Option<String>,
}

/// `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogCategory {
    /// `name`, passed to `fmi2SetDebugLogging`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start_time: Option<f64>,
    /// `stopTime` (s).
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize` (s).
    pub step_size: Option<f64>,
}

/// `causality` (default local).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Causality {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local` (the default).
    #[default]
    Local,
    /// `independent`.
    Independent,
}

/// `variability` (default continuous).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Variability {
    /// `constant`.
    Constant,
    /// `fixed`.
    Fixed,
    /// `tunable`.
    Tunable,
    /// `discrete`.
    Discrete,
    /// `continuous` (the default).
    #[default]
    Continuous,
}

/// `initial` (absent means the default of the causality/variability table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// `exact`.
    Exact,
    /// `approx`.
    Approx,
    /// `calculated`.
    Calculated,
}

/// The five FMI 2.0 variable types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DataType {
    /// `Real` (`f64`).
    Real,
    /// `Integer` (`i32`).
    Integer,
    /// `Boolean` (`bool`).
    Boolean,
    /// `String`.
    String,
    /// `Enumeration` (an `i32` accessed with the Integer functions).
    Enumeration,
}

impl fmt::Display for DataType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Enumeration => "Enumeration",
        })
    }
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// `name` (unique).
    pub name: String,
    /// `valueReference` (aliases share one within a type).
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial` as written (None when absent).
    pub initial: Option<Initial>,
    /// The type element and its attributes.
    pub kind: VariableKind,
}

impl ScalarVariable {
    /// The variable's type.
    pub fn data_type(&self) -> DataType {
        match self.kind {
            VariableKind::Real(_) => DataType::Real,
            VariableKind::Integer(_) => DataType::Integer,
            VariableKind::Boolean(_) => DataType::Boolean,
            VariableKind::String(_) => DataType::String,
            VariableKind::Enumeration(_) => DataType::Enumeration,
        }
    }

    /// The unit of a Real variable (its own, or its declared type's).
    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            VariableKind::Real(r) => r.unit.as_deref(),
            _ => None,
        }
    }
}

/// The type element of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    /// `<Real>`.
    Real(RealAttributes),
    /// `<Integer>`.
    Integer(IntegerAttributes),
    /// `<Boolean>`.
    Boolean(BooleanAttributes),
    /// `<String>`.
    String(StringAttributes),
    /// `<Enumeration>`.
    Enumeration(EnumerationAttributes),
}

/// Attributes of `<Real>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RealAttributes {
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `quantity` (own or inherited from the declared type).
    pub quantity: Option<String>,
    /// `unit` (own or inherited from the declared type); declared in `<UnitDefinitions>`.
    pub unit: Option<String>,
    /// `displayUnit` (own or inherited).
    pub display_unit: Option<String>,
    /// `start`.
    pub start: Option<f64>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// `nominal`.
    pub nominal: Option<f64>,
    /// `derivative`: 1-based `ModelVariables` index of the state this is the derivative of.
    pub derivative: Option<u32>,
    /// `reinit`.
    pub reinit: bool,
}

/// Attributes of `<Integer>`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct IntegerAttributes {
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `start`.
    pub start: Option<i32>,
    /// `min`.
    pub min: Option<i32>,
    /// `max`.
    pub max: Option<i32>,
}

/// Attributes of `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct BooleanAttributes {
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `start`.
    pub start: Option<bool>,
}

/// Attributes of `<String>`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct StringAttributes {
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `start`.
    pub start: Option<String>,
}

/// Attributes of `<Enumeration>`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EnumerationAttributes {
    /// `declaredType` (required): an Enumeration `<SimpleType>`.
    pub declared_type: String,
    /// `start`.
    pub start: Option<i32>,
    /// `min`.
    pub min: Option<i32>,
    /// `max`.
    pub max: Option<i32>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ModelStructure {
    /// `<Outputs>`.
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>`.
    pub derivatives: Vec<Unknown>,
    /// `<InitialUnknowns>`.
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Unknown>` of the model structure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    /// 1-based index into `ModelVariables` (not a value reference).
    pub index: u32,
    /// `dependencies`: `None` when the attribute is absent ("depends on all knowns"),
    /// `Some(vec![])` when it is present but empty ("depends on nothing"). 1-based indices.
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`, same length as `dependencies` when both are present.
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

/// An entry of `dependenciesKind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DependencyKind {
    /// `dependent`.
    Dependent,
    /// `constant`.
    Constant,
    /// `fixed`.
    Fixed,
    /// `tunable`.
    Tunable,
    /// `discrete`.
    Discrete,
}

/// Deepest element nesting [`ModelDescription::parse`] accepts.
pub const MAX_XML_DEPTH: usize = 100;

/// Fails if elements nest deeper than [`MAX_XML_DEPTH`] (one streaming pass, no allocation per
/// element beyond quick-xml's stack of open names); malformed XML is left to the parser proper.
fn check_depth(xml: &str) -> Result<()> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(_)) => {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(Fmi2Error::XmlTooDeep {
                        limit: MAX_XML_DEPTH,
                        offset: reader.buffer_position(),
                    });
                }
            }
            Ok(quick_xml::events::Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(quick_xml::events::Event::Eof) | Err(_) => return Ok(()),
            Ok(_) => {}
        }
    }
}

impl ModelDescription {
    /// Reads and checks `modelDescription.xml` (at most [`crate::MAX_MODEL_DESCRIPTION_BYTES`]).
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_file_with_limit(path, crate::MAX_MODEL_DESCRIPTION_BYTES)
    }

    /// As [`ModelDescription::from_file`], refusing files larger than `max_bytes`.
    pub fn from_file_with_limit(path: &Path, max_bytes: u64) -> Result<Self> {
        let io = |action| {
            move |source| Fmi2Error::Io {
                action,
                path: path.to_owned(),
                source,
            }
        };
        let size = std::fs::metadata(path).map_err(io("read"))?.len();
        if size > max_bytes {
            return Err(Fmi2Error::ModelDescriptionTooLarge {
                file: path.to_owned(),
                size,
                limit: max_bytes,
            });
        }
        let bytes = std::fs::read(path).map_err(io("read"))?;
        let text = std::str::from_utf8(&bytes).map_err(|e| Fmi2Error::NotUtf8 {
            file: path.to_owned(),
            offset: e.valid_up_to(),
        })?;
        Self::parse(text).map_err(|e| match e {
            Fmi2Error::MalformedXml { source, .. } => Fmi2Error::MalformedXml {
                file: path.to_owned(),
                source,
            },
            other => other,
        })
    }

    /// Parses and checks the text of a `modelDescription.xml`; elements may nest at most
    /// [`MAX_XML_DEPTH`] deep.
    pub fn parse(xml: &str) -> Result<Self> {
        check_depth(xml)?;
        let raw: raw::ModelDescription =
            quick_xml::de::from_str(xml).map_err(|source| Fmi2Error::MalformedXml {
                file: "modelDescription.xml".into(),
                source,
            })?;
        validate(raw)
    }

    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name
            .get(name)
            .and_then(|&i| self.model_variables.get(i))
    }

    /// The variable with this 1-based `ModelVariables` index (as in `<Unknown index=..>`).
    pub fn variable_by_index(&self, index: u32) -> Option<&ScalarVariable> {
        let i = usize::try_from(index).ok()?.checked_sub(1)?;
        self.model_variables.get(i)
    }

    /// The value reference of the variable with this name.
    pub fn value_reference(&self, name: &str) -> Result<u32> {
        self.variable(name)
            .map(|v| v.value_reference)
            .ok_or_else(|| Fmi2Error::UnknownVariable {
                name: name.to_owned(),
            })
    }

    /// The value reference of the variable with this name, if it has this type.
    pub fn typed_value_reference(&self, name: &str, expected: DataType) -> Result<u32> {
        let v = self
            .variable(name)
            .ok_or_else(|| Fmi2Error::UnknownVariable {
                name: name.to_owned(),
            })?;
        let found = v.data_type();
        let compatible =
            found == expected || (expected == DataType::Integer && found == DataType::Enumeration);
        if compatible {
            Ok(v.value_reference)
        } else {
            Err(Fmi2Error::WrongVariableType {
                name: name.to_owned(),
                expected,
                found,
            })
        }
    }

    /// The variables with `causality="output"`, in file order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.model_variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// The unit named `name` in `<UnitDefinitions>`.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.name == name)
    }
}

// ===== raw serde layer ==========================================================================

mod raw {
    //! What quick-xml deserializes: strings only, everything optional, unknown items ignored.
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    pub(super) struct ModelDescription {
        #[serde(rename = "@fmiVersion")]
        pub fmi_version: Option<String>,
        #[serde(rename = "@modelName")]
        pub model_name: Option<String>,
        #[serde(rename = "@guid")]
        pub guid: Option<String>,
        #[serde(rename = "@description")]
        pub description: Option<String>,
        #[serde(rename = "@author")]
        pub author: Option<String>,
        #[serde(rename = "@version")]
        pub version: Option<String>,
        #[serde(rename = "@generationTool")]
        pub generation_tool: Option<String>,
        #[serde(rename = "@variableNamingConvention")]
        pub variable_naming_convention: Option<String>,
        #[serde(rename = "@numberOfEventIndicators")]
        pub number_of_event_indicators: Option<String>,
        #[serde(rename = "CoSimulation")]
        pub co_simulation: Option<CoSimulation>,
        #[serde(rename = "UnitDefinitions")]
        pub unit_definitions: Option<UnitDefinitions>,
        #[serde(rename = "TypeDefinitions")]
        pub type_definitions: Option<TypeDefinitions>,
        #[serde(rename = "LogCategories")]
        pub log_categories: Option<LogCategories>,
        #[serde(rename = "DefaultExperiment")]
        pub default_experiment: Option<DefaultExperiment>,
        #[serde(rename = "ModelVariables")]
        pub model_variables: Option<ModelVariables>,
        #[serde(rename = "ModelStructure")]
        pub model_structure: Option<ModelStructure>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct CoSimulation {
        #[serde(rename = "@modelIdentifier")]
        pub model_identifier: Option<String>,
        #[serde(rename = "@needsExecutionTool")]
        pub needs_execution_tool: Option<String>,
        #[serde(rename = "@canHandleVariableCommunicationStepSize")]
        pub can_handle_variable_communication_step_size: Option<String>,
        #[serde(rename = "@canInterpolateInputs")]
        pub can_interpolate_inputs: Option<String>,
        #[serde(rename = "@maxOutputDerivativeOrder")]
        pub max_output_derivative_order: Option<String>,
        #[serde(rename = "@canRunAsynchronuously")]
        pub can_run_asynchronuously: Option<String>,
        #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
        pub can_be_instantiated_only_once_per_process: Option<String>,
        #[serde(rename = "@canNotUseMemoryManagementFunctions")]
        pub can_not_use_memory_management_functions: Option<String>,
        #[serde(rename = "@canGetAndSetFMUstate")]
        pub can_get_and_set_fmu_state: Option<String>,
        #[serde(rename = "@canSerializeFMUstate")]
        pub can_serialize_fmu_state: Option<String>,
        #[serde(rename = "@providesDirectionalDerivative")]
        pub provides_directional_derivative: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct UnitDefinitions {
        #[serde(rename = "Unit", default)]
        pub units: Vec<Unit>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Unit {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "BaseUnit")]
        pub base_unit: Option<BaseUnit>,
        #[serde(rename = "DisplayUnit", default)]
        pub display_units: Vec<DisplayUnit>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct BaseUnit {
        #[serde(rename = "@kg")]
        pub kg: Option<String>,
        #[serde(rename = "@m")]
        pub m: Option<String>,
        #[serde(rename = "@s")]
        pub s: Option<String>,
        #[serde(rename = "@A")]
        pub a: Option<String>,
        #[serde(rename = "@K")]
        pub k: Option<String>,
        #[serde(rename = "@mol")]
        pub mol: Option<String>,
        #[serde(rename = "@cd")]
        pub cd: Option<String>,
        #[serde(rename = "@rad")]
        pub rad: Option<String>,
        #[serde(rename = "@factor")]
        pub factor: Option<String>,
        #[serde(rename = "@offset")]
        pub offset: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct DisplayUnit {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@factor")]
        pub factor: Option<String>,
        #[serde(rename = "@offset")]
        pub offset: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct TypeDefinitions {
        #[serde(rename = "SimpleType", default)]
        pub types: Vec<SimpleType>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct SimpleType {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@description")]
        pub description: Option<String>,
        #[serde(rename = "Real")]
        pub real: Option<TypeAttributes>,
        #[serde(rename = "Integer")]
        pub integer: Option<TypeAttributes>,
        #[serde(rename = "Boolean")]
        pub boolean: Option<TypeAttributes>,
        #[serde(rename = "String")]
        pub string: Option<TypeAttributes>,
        #[serde(rename = "Enumeration")]
        pub enumeration: Option<TypeAttributes>,
    }

    /// The attributes of a type element, in a `<SimpleType>` or a `<ScalarVariable>`.
    #[derive(Debug, Deserialize, Default)]
    pub(super) struct TypeAttributes {
        #[serde(rename = "@declaredType")]
        pub declared_type: Option<String>,
        #[serde(rename = "@quantity")]
        pub quantity: Option<String>,
        #[serde(rename = "@unit")]
        pub unit: Option<String>,
        #[serde(rename = "@displayUnit")]
        pub display_unit: Option<String>,
        #[serde(rename = "@start")]
        pub start: Option<String>,
        #[serde(rename = "@min")]
        pub min: Option<String>,
        #[serde(rename = "@max")]
        pub max: Option<String>,
        #[serde(rename = "@nominal")]
        pub nominal: Option<String>,
        #[serde(rename = "@derivative")]
        pub derivative: Option<String>,
        #[serde(rename = "@reinit")]
        pub reinit: Option<String>,
        #[serde(rename = "Item", default)]
        pub items: Vec<Item>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Item {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@value")]
        pub value: Option<String>,
        #[serde(rename = "@description")]
        pub description: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct LogCategories {
        #[serde(rename = "Category", default)]
        pub categories: Vec<Category>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Category {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@description")]
        pub description: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct DefaultExperiment {
        #[serde(rename = "@startTime")]
        pub start_time: Option<String>,
        #[serde(rename = "@stopTime")]
        pub stop_time: Option<String>,
        #[serde(rename = "@tolerance")]
        pub tolerance: Option<String>,
        #[serde(rename = "@stepSize")]
        pub step_size: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ModelVariables {
        #[serde(rename = "ScalarVariable", default)]
        pub variables: Vec<ScalarVariable>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ScalarVariable {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@valueReference")]
        pub value_reference: Option<String>,
        #[serde(rename = "@description")]
        pub description: Option<String>,
        #[serde(rename = "@causality")]
        pub causality: Option<String>,
        #[serde(rename = "@variability")]
        pub variability: Option<String>,
        #[serde(rename = "@initial")]
        pub initial: Option<String>,
        #[serde(rename = "Real")]
        pub real: Option<TypeAttributes>,
        #[serde(rename = "Integer")]
        pub integer: Option<TypeAttributes>,
        #[serde(rename = "Boolean")]
        pub boolean: Option<TypeAttributes>,
        #[serde(rename = "String")]
        pub string: Option<TypeAttributes>,
        #[serde(rename = "Enumeration")]
        pub enumeration: Option<TypeAttributes>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ModelStructure {
        #[serde(rename = "Outputs")]
        pub outputs: Option<Unknowns>,
        #[serde(rename = "Derivatives")]
        pub derivatives: Option<Unknowns>,
        #[serde(rename = "InitialUnknowns")]
        pub initial_unknowns: Option<Unknowns>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Unknowns {
        #[serde(rename = "Unknown", default)]
        pub unknowns: Vec<Unknown>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Unknown {
        #[serde(rename = "@index")]
        pub index: Option<String>,
        #[serde(rename = "@dependencies")]
        pub dependencies: Option<String>,
        #[serde(rename = "@dependenciesKind")]
        pub dependencies_kind: Option<String>,
    }
}

// ===== validation ===============================================================================

/// Parses an attribute with `FromStr`; `expected` says what the schema allows.
fn parse_attr<T: FromStr>(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
    expected: &'static str,
) -> Result<Option<T>> {
    match value {
        None => Ok(None),
        Some(v) => v
            .trim()
            .parse::<T>()
            .map(Some)
            .map_err(|_| Fmi2Error::InvalidAttribute {
                element: element(),
                attribute,
                value: v.to_owned(),
                expected,
            }),
    }
}

fn parse_f64(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<f64>> {
    parse_attr(element, attribute, value, "an xs:double")
}

fn parse_i32(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<i32>> {
    parse_attr(element, attribute, value, "an xs:int")
}

fn parse_u32(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<u32>> {
    parse_attr(element, attribute, value, "an xs:unsignedInt")
}

/// `xs:boolean`: `true`, `false`, `1`, `0`.
fn parse_bool(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<bool>> {
    match value.map(str::trim) {
        None => Ok(None),
        Some("true" | "1") => Ok(Some(true)),
        Some("false" | "0") => Ok(Some(false)),
        Some(v) => Err(Fmi2Error::InvalidAttribute {
            element: element(),
            attribute,
            value: v.to_owned(),
            expected: "an xs:boolean (true, false, 1, 0)",
        }),
    }
}

fn required<'a>(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&'a str>,
) -> Result<&'a str> {
    value.ok_or_else(|| Fmi2Error::MissingAttribute {
        element: element(),
        attribute,
    })
}

fn enum_attr<T: Copy>(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
    table: &[(&str, T)],
    expected: &'static str,
) -> Result<Option<T>> {
    match value {
        None => Ok(None),
        Some(v) => table
            .iter()
            .find(|(name, _)| *name == v)
            .map(|&(_, t)| Some(t))
            .ok_or_else(|| Fmi2Error::InvalidAttribute {
                element: element(),
                attribute,
                value: v.to_owned(),
                expected,
            }),
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn validate(raw: raw::ModelDescription) -> Result<ModelDescription> {
    let root = || "fmiModelDescription".to_owned();
    let fmi_version = required(&root, "fmiVersion", raw.fmi_version.as_deref())?.to_owned();
    if fmi_version.trim() != "2.0" {
        return Err(Fmi2Error::UnsupportedFmiVersion { found: fmi_version });
    }
    let model_name = required(&root, "modelName", raw.model_name.as_deref())?.to_owned();
    let guid = required(&root, "guid", raw.guid.as_deref())?.to_owned();
    let variable_naming_convention = enum_attr(
        &root,
        "variableNamingConvention",
        raw.variable_naming_convention.as_deref(),
        &[
            ("flat", NamingConvention::Flat),
            ("structured", NamingConvention::Structured),
        ],
        "flat or structured",
    )?
    .unwrap_or_default();
    let number_of_event_indicators = parse_u32(
        &root,
        "numberOfEventIndicators",
        raw.number_of_event_indicators.as_deref(),
    )?
    .unwrap_or(0);

    let co_simulation =
        validate_co_simulation(raw.co_simulation.ok_or(Fmi2Error::NotCoSimulation)?)?;
    let units = raw
        .unit_definitions
        .map(|u| u.units)
        .unwrap_or_default()
        .into_iter()
        .map(validate_unit)
        .collect::<Result<Vec<_>>>()?;
    let type_definitions = raw
        .type_definitions
        .map(|t| t.types)
        .unwrap_or_default()
        .into_iter()
        .map(|t| validate_simple_type(t, &units))
        .collect::<Result<Vec<_>>>()?;
    let log_categories = raw
        .log_categories
        .map(|c| c.categories)
        .unwrap_or_default()
        .into_iter()
        .map(|c| {
            let element = || "LogCategories/Category".to_owned();
            Ok(LogCategory {
                name: required(&element, "name", c.name.as_deref())?.to_owned(),
                description: c.description,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let default_experiment = raw
        .default_experiment
        .map(|d| {
            let element = || "DefaultExperiment".to_owned();
            Ok::<_, Fmi2Error>(DefaultExperiment {
                start_time: parse_f64(&element, "startTime", d.start_time.as_deref())?,
                stop_time: parse_f64(&element, "stopTime", d.stop_time.as_deref())?,
                tolerance: parse_f64(&element, "tolerance", d.tolerance.as_deref())?,
                step_size: parse_f64(&element, "stepSize", d.step_size.as_deref())?,
            })
        })
        .transpose()?;

    let raw_variables = raw
        .model_variables
        .ok_or_else(|| Fmi2Error::MissingElement {
            element: "ModelVariables",
            parent: root(),
        })?
        .variables;
    let mut model_variables = Vec::with_capacity(raw_variables.len());
    let mut by_name = HashMap::with_capacity(raw_variables.len());
    for (i, v) in raw_variables.into_iter().enumerate() {
        let variable = validate_variable(i + 1, v, &units, &type_definitions)?;
        if by_name.insert(variable.name.clone(), i).is_some() {
            return Err(Fmi2Error::DuplicateVariableName {
                name: variable.name,
            });
        }
        model_variables.push(variable);
    }
    let structure = raw
        .model_structure
        .ok_or_else(|| Fmi2Error::MissingElement {
            element: "ModelStructure",
            parent: root(),
        })?;
    let count = model_variables.len();
    let model_structure = ModelStructure {
        outputs: validate_unknowns("Outputs", structure.outputs, count)?,
        derivatives: validate_unknowns("Derivatives", structure.derivatives, count)?,
        initial_unknowns: validate_unknowns("InitialUnknowns", structure.initial_unknowns, count)?,
    };
    for v in &model_variables {
        if let VariableKind::Real(RealAttributes {
            derivative: Some(d),
            ..
        }) = v.kind
        {
            if d == 0 || d as usize > count {
                return Err(Fmi2Error::InvalidAttribute {
                    element: format!("ScalarVariable {:?}", v.name),
                    attribute: "derivative",
                    value: d.to_string(),
                    expected: "a 1-based ModelVariables index",
                });
            }
        }
    }

    Ok(ModelDescription {
        fmi_version,
        model_name,
        guid,
        description: raw.description,
        author: raw.author,
        version: raw.version,
        generation_tool: raw.generation_tool,
        variable_naming_convention,
        number_of_event_indicators,
        co_simulation,
        units,
        type_definitions,
        log_categories,
        default_experiment,
        model_variables,
        model_structure,
        by_name,
    })
}

fn validate_co_simulation(cs: raw::CoSimulation) -> Result<CoSimulation> {
    let element = || "CoSimulation".to_owned();
    let model_identifier =
        required(&element, "modelIdentifier", cs.model_identifier.as_deref())?.to_owned();
    if !is_c_identifier(&model_identifier) {
        return Err(Fmi2Error::InvalidModelIdentifier {
            identifier: model_identifier,
        });
    }
    let flag = |attribute: &'static str, value: Option<String>| -> Result<bool> {
        Ok(parse_bool(&element, attribute, value.as_deref())?.unwrap_or(false))
    };
    Ok(CoSimulation {
        model_identifier,
        needs_execution_tool: flag("needsExecutionTool", cs.needs_execution_tool)?,
        can_handle_variable_communication_step_size: flag(
            "canHandleVariableCommunicationStepSize",
            cs.can_handle_variable_communication_step_size,
        )?,
        can_interpolate_inputs: flag("canInterpolateInputs", cs.can_interpolate_inputs)?,
        max_output_derivative_order: parse_u32(
            &element,
            "maxOutputDerivativeOrder",
            cs.max_output_derivative_order.as_deref(),
        )?
        .unwrap_or(0),
        can_run_asynchronuously: flag("canRunAsynchronuously", cs.can_run_asynchronuously)?,
        can_be_instantiated_only_once_per_process: flag(
            "canBeInstantiatedOnlyOncePerProcess",
            cs.can_be_instantiated_only_once_per_process,
        )?,
        can_not_use_memory_management_functions: flag(
            "canNotUseMemoryManagementFunctions",
            cs.can_not_use_memory_management_functions,
        )?,
        can_get_and_set_fmu_state: flag("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state)?,
        can_serialize_fmu_state: flag("canSerializeFMUstate", cs.can_serialize_fmu_state)?,
        provides_directional_derivative: flag(
            "providesDirectionalDerivative",
            cs.provides_directional_derivative,
        )?,
    })
}

fn validate_unit(u: raw::Unit) -> Result<Unit> {
    let anonymous = || "UnitDefinitions/Unit".to_owned();
    let name = required(&anonymous, "name", u.name.as_deref())?.to_owned();
    let element = || format!("Unit {name:?}");
    let base_unit = u
        .base_unit
        .map(|b| {
            let element = || format!("Unit {name:?}/BaseUnit");
            let e = |attribute, v: Option<String>| -> Result<i32> {
                Ok(parse_i32(&element, attribute, v.as_deref())?.unwrap_or(0))
            };
            Ok::<_, Fmi2Error>(BaseUnit {
                kg: e("kg", b.kg)?,
                m: e("m", b.m)?,
                s: e("s", b.s)?,
                a: e("A", b.a)?,
                k: e("K", b.k)?,
                mol: e("mol", b.mol)?,
                cd: e("cd", b.cd)?,
                rad: e("rad", b.rad)?,
                factor: parse_f64(&element, "factor", b.factor.as_deref())?.unwrap_or(1.0),
                offset: parse_f64(&element, "offset", b.offset.as_deref())?.unwrap_or(0.0),
            })
        })
        .transpose()?;
    let display_units = u
        .display_units
        .into_iter()
        .map(|d| {
            let display = required(&element, "DisplayUnit name", d.name.as_deref())?.to_owned();
            let element = || format!("Unit {name:?}/DisplayUnit {display:?}");
            Ok(DisplayUnit {
                factor: parse_f64(&element, "factor", d.factor.as_deref())?.unwrap_or(1.0),
                offset: parse_f64(&element, "offset", d.offset.as_deref())?.unwrap_or(0.0),
                name: display,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Unit {
        name,
        base_unit,
        display_units,
    })
}

fn check_unit(owner: &str, unit: Option<&String>, units: &[Unit]) -> Result<()> {
    match unit {
        Some(u) if !units.iter().any(|d| &d.name == u) => Err(Fmi2Error::UndefinedUnit {
            variable: owner.to_owned(),
            unit: u.clone(),
        }),
        _ => Ok(()),
    }
}

fn validate_simple_type(t: raw::SimpleType, units: &[Unit]) -> Result<SimpleType> {
    let anonymous = || "TypeDefinitions/SimpleType".to_owned();
    let name = required(&anonymous, "name", t.name.as_deref())?.to_owned();
    let element = || format!("SimpleType {name:?}");
    let present = [
        t.real.is_some(),
        t.integer.is_some(),
        t.boolean.is_some(),
        t.string.is_some(),
        t.enumeration.is_some(),
    ]
    .iter()
    .filter(|p| **p)
    .count();
    if present != 1 {
        return Err(Fmi2Error::VariableType {
            variable: name,
            count: present,
        });
    }
    let kind = if let Some(r) = t.real {
        check_unit(&name, r.unit.as_ref(), units)?;
        SimpleTypeKind::Real {
            quantity: r.quantity,
            unit: r.unit,
            display_unit: r.display_unit,
        }
    } else if let Some(i) = t.integer {
        SimpleTypeKind::Integer {
            quantity: i.quantity,
        }
    } else if t.boolean.is_some() {
        SimpleTypeKind::Boolean
    } else if t.string.is_some() {
        SimpleTypeKind::String
    } else {
        let e = t.enumeration.unwrap_or_default();
        let items =
            e.items
                .into_iter()
                .map(|item| {
                    let item_name =
                        required(&element, "Item name", item.name.as_deref())?.to_owned();
                    let item_element = || format!("SimpleType {name:?}/Item {item_name:?}");
                    let value = parse_i32(&item_element, "value", item.value.as_deref())?
                        .ok_or_else(|| Fmi2Error::MissingAttribute {
                            element: item_element(),
                            attribute: "value",
                        })?;
                    Ok(EnumerationItem {
                        name: item_name,
                        value,
                        description: item.description,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
        SimpleTypeKind::Enumeration {
            quantity: e.quantity,
            items,
        }
    };
    Ok(SimpleType {
        name,
        description: t.description,
        kind,
    })
}

fn validate_variable(
    position: usize,
    v: raw::ScalarVariable,
    units: &[Unit],
    types: &[SimpleType],
) -> Result<ScalarVariable> {
    let anonymous = || format!("ScalarVariable #{position}");
    let name = required(&anonymous, "name", v.name.as_deref())?.to_owned();
    let element = || format!("ScalarVariable {name:?}");
    let value_reference = parse_u32(&element, "valueReference", v.value_reference.as_deref())?
        .ok_or_else(|| Fmi2Error::MissingAttribute {
            element: element(),
            attribute: "valueReference",
        })?;
    let causality = enum_attr(
        &element,
        "causality",
        v.causality.as_deref(),
        &[
            ("parameter", Causality::Parameter),
            ("calculatedParameter", Causality::CalculatedParameter),
            ("input", Causality::Input),
            ("output", Causality::Output),
            ("local", Causality::Local),
            ("independent", Causality::Independent),
        ],
        "parameter, calculatedParameter, input, output, local or independent",
    )?
    .unwrap_or_default();
    let variability = enum_attr(
        &element,
        "variability",
        v.variability.as_deref(),
        &[
            ("constant", Variability::Constant),
            ("fixed", Variability::Fixed),
            ("tunable", Variability::Tunable),
            ("discrete", Variability::Discrete),
            ("continuous", Variability::Continuous),
        ],
        "constant, fixed, tunable, discrete or continuous",
    )?
    .unwrap_or_default();
    let initial = enum_attr(
        &element,
        "initial",
        v.initial.as_deref(),
        &[
            ("exact", Initial::Exact),
            ("approx", Initial::Approx),
            ("calculated", Initial::Calculated),
        ],
        "exact, approx or calculated",
    )?;

    let present = [
        v.real.is_some(),
        v.integer.is_some(),
        v.boolean.is_some(),
        v.string.is_some(),
        v.enumeration.is_some(),
    ]
    .iter()
    .filter(|p| **p)
    .count();
    if present != 1 {
        return Err(Fmi2Error::VariableType {
            variable: name,
            count: present,
        });
    }
    let kind = if let Some(r) = v.real {
        let declared = match &r.declared_type {
            None => None,
            Some(t) => match types.iter().find(|s| &s.name == t).map(|s| &s.kind) {
                Some(SimpleTypeKind::Real {
                    quantity,
                    unit,
                    display_unit,
                }) => Some((quantity, unit, display_unit)),
                _ => {
                    return Err(Fmi2Error::UnknownDeclaredType {
                        variable: name,
                        declared_type: t.clone(),
                        expected: "a Real type",
                    })
                }
            },
        };
        let unit = r
            .unit
            .clone()
            .or_else(|| declared.and_then(|d| d.1.clone()));
        check_unit(&name, unit.as_ref(), units)?;
        VariableKind::Real(RealAttributes {
            quantity: r
                .quantity
                .clone()
                .or_else(|| declared.and_then(|d| d.0.clone())),
            display_unit: r
                .display_unit
                .clone()
                .or_else(|| declared.and_then(|d| d.2.clone())),
            unit,
            start: parse_f64(&element, "start", r.start.as_deref())?,
            min: parse_f64(&element, "min", r.min.as_deref())?,
            max: parse_f64(&element, "max", r.max.as_deref())?,
            nominal: parse_f64(&element, "nominal", r.nominal.as_deref())?,
            derivative: parse_u32(&element, "derivative", r.derivative.as_deref())?,
            reinit: parse_bool(&element, "reinit", r.reinit.as_deref())?.unwrap_or(false),
            declared_type: r.declared_type,
        })
    } else if let Some(i) = v.integer {
        VariableKind::Integer(IntegerAttributes {
            start: parse_i32(&element, "start", i.start.as_deref())?,
            min: parse_i32(&element, "min", i.min.as_deref())?,
            max: parse_i32(&element, "max", i.max.as_deref())?,
            declared_type: i.declared_type,
        })
    } else if let Some(b) = v.boolean {
        VariableKind::Boolean(BooleanAttributes {
            start: parse_bool(&element, "start", b.start.as_deref())?,
            declared_type: b.declared_type,
        })
    } else if let Some(s) = v.string {
        VariableKind::String(StringAttributes {
            start: s.start,
            declared_type: s.declared_type,
        })
    } else {
        let e = v.enumeration.unwrap_or_default();
        let declared_type = required(&element, "declaredType", e.declared_type.as_deref())?;
        let is_enumeration = types.iter().any(|s| {
            s.name == declared_type && matches!(s.kind, SimpleTypeKind::Enumeration { .. })
        });
        if !is_enumeration {
            return Err(Fmi2Error::UnknownDeclaredType {
                variable: name,
                declared_type: declared_type.to_owned(),
                expected: "an Enumeration type",
            });
        }
        VariableKind::Enumeration(EnumerationAttributes {
            declared_type: declared_type.to_owned(),
            start: parse_i32(&element, "start", e.start.as_deref())?,
            min: parse_i32(&element, "min", e.min.as_deref())?,
            max: parse_i32(&element, "max", e.max.as_deref())?,
        })
    };
    // FMI 2.0 §2.2.7: only Real variables may be continuous (the default variability).
    if variability == Variability::Continuous && !matches!(kind, VariableKind::Real(_)) {
        return Err(Fmi2Error::InvalidAttribute {
            element: element(),
            attribute: "variability",
            value: v.variability.unwrap_or_else(|| "continuous (the default)".to_owned()),
            expected: "allowed for a non-Real variable (only Real variables may be continuous: give discrete, fixed, tunable or constant)",
        });
    }
    Ok(ScalarVariable {
        name,
        value_reference,
        description: v.description,
        causality,
        variability,
        initial,
        kind,
    })
}

fn validate_unknowns(
    list: &'static str,
    raw: Option<raw::Unknowns>,
    count: usize,
) -> Result<Vec<Unknown>> {
    let in_range = |index: u32| -> Result<u32> {
        if index >= 1 && (index as usize) <= count {
            Ok(index)
        } else {
            Err(Fmi2Error::IndexOutOfRange { list, index, count })
        }
    };
    raw.map(|u| u.unknowns)
        .unwrap_or_default()
        .into_iter()
        .map(|u| {
            let element = || format!("ModelStructure/{list}/Unknown");
            let index = in_range(
                parse_u32(&element, "index", u.index.as_deref())?.ok_or_else(|| {
                    Fmi2Error::MissingAttribute {
                        element: element(),
                        attribute: "index",
                    }
                })?,
            )?;
            let element = || format!("ModelStructure/{list}/Unknown index={index}");
            let dependencies = u
                .dependencies
                .as_deref()
                .map(|text| {
                    text.split_whitespace()
                        .map(|d| {
                            parse_u32(&element, "dependencies", Some(d))?.map_or(Ok(0), in_range)
                        })
                        .collect::<Result<Vec<_>>>()
                })
                .transpose()?;
            let dependencies_kind = u
                .dependencies_kind
                .as_deref()
                .map(|text| {
                    text.split_whitespace()
                        .map(|k| {
                            enum_attr(
                                &element,
                                "dependenciesKind",
                                Some(k),
                                &[
                                    ("dependent", DependencyKind::Dependent),
                                    ("constant", DependencyKind::Constant),
                                    ("fixed", DependencyKind::Fixed),
                                    ("tunable", DependencyKind::Tunable),
                                    ("discrete", DependencyKind::Discrete),
                                ],
                                "dependent, constant, fixed, tunable or discrete",
                            )
                            .map(|k| k.unwrap_or(DependencyKind::Dependent))
                        })
                        .collect::<Result<Vec<_>>>()
                })
                .transpose()?;
            let (nd, nk) = (
                dependencies.as_ref().map_or(0, Vec::len),
                dependencies_kind.as_ref().map_or(0, Vec::len),
            );
            if dependencies_kind.is_some() && nd != nk {
                return Err(Fmi2Error::DependencyKindsLength {
                    list,
                    index,
                    dependencies: nd,
                    kinds: nk,
                });
            }
            Ok(Unknown {
                index,
                dependencies,
                dependencies_kind,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}" someFutureAttribute="x">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUstate="true"><SourceFiles/></CoSimulation>
  <UnitDefinitions><Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit></UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Torque"><Real quantity="Torque" unit="N.m"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <VendorAnnotations><Tool name="x"><anything/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="1e-3"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="0" causality="output" initial="calculated"><Real declaredType="Torque"/><Annotations/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="-3"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="2" causality="parameter" variability="fixed"><Boolean start="1"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="3" causality="parameter" variability="fixed"><String start="hi"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn minimal_description_with_unknown_items() {
        let md = ModelDescription::parse(MINIMAL).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(md.co_simulation.model_identifier, "m");
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_handle_variable_communication_step_size);
        assert_eq!(md.model_variables.len(), 6);
        assert_eq!(md.variable("y").and_then(ScalarVariable::unit), Some("N.m"));
        assert_eq!(
            md.variable("u").map(|v| v.kind.clone()),
            Some(VariableKind::Real(RealAttributes {
                start: Some(1e-3),
                ..Default::default()
            }))
        );
        assert_eq!(
            md.variable("b").map(|v| v.kind.clone()),
            Some(VariableKind::Boolean(BooleanAttributes {
                start: Some(true),
                declared_type: None
            }))
        );
        assert_eq!(md.model_structure.outputs[0].dependencies, Some(vec![]));
        assert_eq!(md.model_structure.initial_unknowns[0].dependencies, None);
        assert_eq!(
            md.typed_value_reference("e", DataType::Integer).ok(),
            Some(4)
        );
        assert!(matches!(
            md.typed_value_reference("n", DataType::Real),
            Err(Fmi2Error::WrongVariableType { .. })
        ));
    }

    #[test]
    fn errors_name_the_variable_and_attribute() {
        let bad = MINIMAL.replace(r#"causality="input""#, r#"causality="inptu""#);
        let e = ModelDescription::parse(&bad).err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("modelDescription.xml: ScalarVariable \"u\": causality=\"inptu\" is not parameter, calculatedParameter, input, output, local or independent")
        );
        let bad = MINIMAL.replace(r#"<Integer start="-3"/>"#, r#"<Integer start="x"/>"#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::InvalidAttribute { attribute: "start", ref element, .. }) if element == "ScalarVariable \"n\""
        ));
        // An Integer with the default (continuous) variability, which fmpy also refuses.
        let bad = MINIMAL.replace(
            r#"name="n" valueReference="1" causality="parameter" variability="fixed""#,
            r#"name="n" valueReference="1" causality="parameter""#,
        );
        assert_ne!(bad, MINIMAL);
        let e = ModelDescription::parse(&bad).err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("modelDescription.xml: ScalarVariable \"n\": variability=\"continuous (the default)\" is not allowed for a non-Real variable (only Real variables may be continuous: give discrete, fixed, tunable or constant)")
        );
        let bad = MINIMAL.replace(r#"unit="N.m"/>"#, r#"unit="Nm"/>"#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::UndefinedUnit { ref unit, .. }) if unit == "Nm"
        ));
        let bad = MINIMAL.replace(r#"<Unknown index="2"/>"#, r#"<Unknown index="9"/>"#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::IndexOutOfRange {
                list: "InitialUnknowns",
                index: 9,
                ..
            })
        ));
        let bad = MINIMAL.replace(
            r#"dependencies="""#,
            r#"dependencies="1" dependenciesKind="""#,
        );
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::DependencyKindsLength { .. })
        ));
        let bad = MINIMAL.replace(
            r#"canGetAndSetFMUstate="true""#,
            r#"canGetAndSetFMUstate="yes""#,
        );
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::InvalidAttribute {
                attribute: "canGetAndSetFMUstate",
                ..
            })
        ));
        let bad = MINIMAL.replace(r#"name="s""#, r#"name="u""#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::DuplicateVariableName { .. })
        ));
        let bad = MINIMAL.replace(r#"<String start="hi"/>"#, "");
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::VariableType { count: 0, .. })
        ));
        let bad = MINIMAL.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::UnsupportedFmiVersion { .. })
        ));
        let bad = MINIMAL.replace(r#"modelIdentifier="m""#, r#"modelIdentifier="../m""#);
        assert!(matches!(
            ModelDescription::parse(&bad),
            Err(Fmi2Error::InvalidModelIdentifier { .. })
        ));
    }
}
