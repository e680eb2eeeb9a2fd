//! What quick-xml deserializes from an FMI 3.0 `modelDescription.xml`: strings only, everything
//! optional, unknown attributes and child elements ignored. The pieces FMI 3.0 shares with 2.0
//! (units, log categories, the default experiment) reuse the 2.0 raw structs.

use serde::Deserialize;

use crate::description::raw::{DefaultExperiment, LogCategories, UnitDefinitions};

#[derive(Debug, Deserialize)]
pub(crate) struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    pub model_name: Option<String>,
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: Option<String>,
    #[serde(rename = "@description")]
    pub description: Option<String>,
    #[serde(rename = "@generationTool")]
    pub generation_tool: Option<String>,
    #[serde(rename = "ModelExchange")]
    pub model_exchange: Option<serde::de::IgnoredAny>,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "ScheduledExecution")]
    pub scheduled_execution: Option<serde::de::IgnoredAny>,
    #[serde(rename = "UnitDefinitions")]
    pub unit_definitions: Option<UnitDefinitions>,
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
pub(crate) struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@fixedInternalStepSize")]
    pub fixed_internal_step_size: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: Option<String>,
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: Option<String>,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: Option<String>,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub can_return_early_after_intermediate_update: Option<String>,
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct ModelVariables {
    /// The variables in file order, whatever their type element.
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable, tagged by its type element.
#[derive(Debug, Deserialize)]
pub(crate) enum Variable {
    Float32(Attributes),
    Float64(Attributes),
    Int8(Attributes),
    UInt8(Attributes),
    Int16(Attributes),
    UInt16(Attributes),
    Int32(Attributes),
    UInt32(Attributes),
    Int64(Attributes),
    UInt64(Attributes),
    Boolean(Attributes),
    String(Attributes),
    Binary(Attributes),
    Enumeration(Attributes),
    Clock(Attributes),
}

/// The attributes and children of every variable element (each type uses a subset).
#[derive(Debug, Deserialize)]
pub(crate) struct Attributes {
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
    #[serde(rename = "@unit")]
    pub unit: Option<String>,
    #[serde(rename = "@start")]
    pub start: Option<String>,
    #[serde(rename = "@derivative")]
    pub derivative: Option<String>,
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
    /// `<Alias name=..>` children: other names of the same variable.
    #[serde(rename = "Alias", default)]
    pub aliases: Vec<Alias>,
    /// `<Start value=..>` children of String and Binary variables (one per array element).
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

/// `<ModelStructure>`: the XSD orders the lists, so each is one contiguous run of elements.
#[derive(Debug, Deserialize)]
pub(crate) struct ModelStructure {
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative", default)]
    pub continuous_state_derivatives: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
    #[serde(rename = "EventIndicator", default)]
    pub event_indicators: Vec<Unknown>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: Option<String>,
    #[serde(rename = "@dependencies")]
    pub dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind")]
    pub dependencies_kind: Option<String>,
}
