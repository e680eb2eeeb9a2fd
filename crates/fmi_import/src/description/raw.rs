//! What quick-xml deserializes from a `modelDescription.xml` of either version: strings only,
//! everything optional, unknown items ignored. The elements whose XML is the same in both (or
//! differs by attributes only one version has) are one struct here; FMI 3.0's own lists are in
//! `fmi3/raw.rs`.

use serde::Deserialize;

/// `<fmiModelDescription>` of either version: the attributes and children the two share, those
/// of one version only (absent from the other's files, so `None` there), and the children whose
/// content depends on the version, `<ModelVariables>` (`V`) and `<ModelStructure>` (`S`).
#[derive(Debug, Deserialize)]
pub(crate) struct Root<V, S> {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    pub model_name: Option<String>,
    /// 2.0.
    #[serde(rename = "@guid")]
    pub guid: Option<String>,
    /// 3.0.
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: Option<String>,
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
    /// 2.0 (3.0 lists the event indicators in `<ModelStructure>`).
    #[serde(rename = "@numberOfEventIndicators")]
    pub number_of_event_indicators: Option<String>,
    #[serde(rename = "ModelExchange")]
    pub model_exchange: Option<serde::de::IgnoredAny>,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: Option<CoSimulation>,
    /// 3.0.
    #[serde(rename = "ScheduledExecution")]
    pub scheduled_execution: Option<serde::de::IgnoredAny>,
    #[serde(rename = "UnitDefinitions")]
    pub unit_definitions: Option<UnitDefinitions>,
    /// 2.0's `<SimpleType>` list (3.0's type definitions are other elements, not read).
    #[serde(rename = "TypeDefinitions")]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    pub log_categories: Option<LogCategories>,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: Option<V>,
    #[serde(rename = "ModelStructure")]
    pub model_structure: Option<S>,
}

/// An FMI 2.0 `modelDescription.xml`.
pub(crate) type ModelDescription = Root<ModelVariables, ModelStructure>;

/// `<CoSimulation>` of either version. Where 3.0 renamed an attribute (`FMUstate` to `FMUState`,
/// `providesDirectionalDerivative` to `...Derivatives`) each spelling is a field of its own; the
/// attributes of one version only are absent from the other's files.
#[derive(Debug, Deserialize)]
pub(crate) struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: Option<String>,
    /// 2.0.
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: Option<String>,
    /// 2.0.
    #[serde(rename = "@canRunAsynchronuously")]
    pub can_run_asynchronuously: Option<String>,
    /// 2.0.
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: Option<String>,
    /// 2.0.
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: Option<String>,
    /// 2.0.
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: Option<String>,
    /// 2.0.
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: Option<String>,
    /// 3.0.
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state_3: Option<String>,
    /// 3.0.
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state_3: Option<String>,
    /// 3.0.
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: Option<String>,
    /// 3.0.
    #[serde(rename = "@fixedInternalStepSize")]
    pub fixed_internal_step_size: Option<String>,
    /// 3.0.
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: Option<String>,
    /// 3.0.
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: Option<String>,
    /// 3.0.
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub can_return_early_after_intermediate_update: Option<String>,
    /// 3.0.
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Unit {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "BaseUnit")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct BaseUnit {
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
pub(crate) struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "@factor")]
    pub factor: Option<String>,
    #[serde(rename = "@offset")]
    pub offset: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub types: Vec<Element>,
}

/// The attributes of a type element, in a `<SimpleType>` or a `<ScalarVariable>`.
#[derive(Debug, Deserialize, Default)]
pub(crate) struct TypeAttributes {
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
pub(crate) struct Item {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "@value")]
    pub value: Option<String>,
    #[serde(rename = "@description")]
    pub description: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Category {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "@description")]
    pub description: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct DefaultExperiment {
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
pub(crate) struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<Element>,
}

/// An element that declares a variable or a type, of either version: 2.0's `<ScalarVariable>` and
/// `<SimpleType>`, each with one type element child (`Real`, ...), and 3.0's variable elements
/// (`<Float64>`, ...), which carry their type's attributes themselves. Each reads what its element
/// has; the rest is absent from its files.
#[derive(Debug, Deserialize)]
pub(crate) struct Element {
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
    /// 2.0: the type element.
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
    /// 3.0: the type's attributes on the variable.
    #[serde(rename = "@unit")]
    pub unit: Option<String>,
    #[serde(rename = "@start")]
    pub start: Option<String>,
    #[serde(rename = "@derivative")]
    pub derivative: Option<String>,
    /// 3.0: the array dimensions.
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
    /// 3.0: `<Alias name=..>` children, other names of the same variable.
    #[serde(rename = "Alias", default)]
    pub aliases: Vec<Alias>,
    /// 3.0: `<Start value=..>` children of String and Binary variables (one per array element).
    #[serde(rename = "Start", default)]
    pub starts: Vec<StartValue>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Alias {
    #[serde(rename = "@name")]
    pub name: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Dimension {
    #[serde(rename = "@start")]
    pub start: Option<String>,
    #[serde(rename = "@valueReference")]
    pub value_reference: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct StartValue {
    #[serde(rename = "@value")]
    pub value: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives")]
    pub derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Option<Unknowns>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Unknown {
    #[serde(rename = "@index")]
    pub index: Option<String>,
    #[serde(rename = "@dependencies")]
    pub dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind")]
    pub dependencies_kind: Option<String>,
}
