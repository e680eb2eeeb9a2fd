//! `modelDescription.xml`: serde + quick-xml into raw string-typed structs (lenient: unknown
//! elements and attributes are ignored), then a validating pass into the typed
//! [`ModelDescription`] (strict on everything the importer uses; every error names the element
//! or variable and the attribute).

use std::collections::HashMap;
use std::path::Path;

use crate::data_type::DataType;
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
    /// `structuralParameter` (FMI 3.0 only: an array extent).
    StructuralParameter,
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
pub(crate) fn check_depth(xml: &str) -> Result<()> {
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

/// Parses `xml` (elements at most [`MAX_XML_DEPTH`] deep) into the raw serde structs `R` of a
/// model description of either version.
pub(crate) fn parse_raw<R: serde::de::DeserializeOwned>(xml: &str) -> Result<R> {
    check_depth(xml)?;
    quick_xml::de::from_str(xml).map_err(|source| Fmi2Error::MalformedXml {
        file: "modelDescription.xml".into(),
        source,
    })
}

/// Names `file` in a [`Fmi2Error::MalformedXml`] (which [`parse_raw`] cannot know); any other
/// error is kept.
pub(crate) fn in_file(file: &Path) -> impl FnOnce(Fmi2Error) -> Fmi2Error + '_ {
    move |e| match e {
        Fmi2Error::MalformedXml { source, .. } => Fmi2Error::MalformedXml {
            file: file.to_owned(),
            source,
        },
        other => other,
    }
}

/// The `fmiVersion` attribute of a model description of any version.
pub(crate) fn fmi_version(xml: &str) -> Result<String> {
    #[derive(serde::Deserialize)]
    struct Root {
        #[serde(rename = "@fmiVersion")]
        fmi_version: Option<String>,
    }
    let root: Root = parse_raw(xml)?;
    root.fmi_version.ok_or_else(|| Fmi2Error::MissingAttribute {
        element: "fmiModelDescription".into(),
        attribute: "fmiVersion",
    })
}

/// The text of `path`: at most `max_bytes`, UTF-8 (both FMI versions require it).
pub(crate) fn read_limited(path: &Path, max_bytes: u64) -> Result<String> {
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
    String::from_utf8(bytes).map_err(|e| Fmi2Error::NotUtf8 {
        file: path.to_owned(),
        offset: e.utf8_error().valid_up_to(),
    })
}

impl ModelDescription {
    /// Reads and checks `modelDescription.xml` (at most [`crate::MAX_MODEL_DESCRIPTION_BYTES`]).
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_file_with_limit(path, crate::MAX_MODEL_DESCRIPTION_BYTES)
    }

    /// As [`ModelDescription::from_file`], refusing files larger than `max_bytes`.
    pub fn from_file_with_limit(path: &Path, max_bytes: u64) -> Result<Self> {
        Self::parse(&read_limited(path, max_bytes)?).map_err(in_file(path))
    }

    /// Parses and checks the text of a `modelDescription.xml`; elements may nest at most
    /// [`MAX_XML_DEPTH`] deep.
    pub fn parse(xml: &str) -> Result<Self> {
        validate(parse_raw(xml)?)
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

pub(crate) mod attr;
pub(crate) mod raw;
pub(crate) mod validate;

use validate::validate;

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
