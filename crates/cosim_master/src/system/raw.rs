//! What quick-xml deserializes: strings only, everything optional, unknown items ignored.

use serde::de::IgnoredAny;

use super::Deserialize;

#[derive(Debug, Deserialize)]
pub(super) struct Ssd {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "ssd:System", alias = "System")]
    pub system: Option<System>,
    #[serde(rename = "ssd:DefaultExperiment", alias = "DefaultExperiment")]
    pub default_experiment: Option<DefaultExperiment>,
}

#[derive(Debug, Deserialize)]
pub(super) struct System {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "ssd:Elements", alias = "Elements")]
    pub elements: Option<Elements>,
    #[serde(rename = "ssd:Connections", alias = "Connections")]
    pub connections: Option<Connections>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Elements {
    #[serde(rename = "ssd:Component", alias = "Component", default)]
    pub components: Vec<Component>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Component {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "@source")]
    pub source: Option<String>,
    #[serde(rename = "@type")]
    pub component_type: Option<String>,
    #[serde(rename = "ssd:Connectors", alias = "Connectors")]
    pub connectors: Option<Connectors>,
    #[serde(rename = "ssd:ParameterBindings", alias = "ParameterBindings")]
    pub bindings: Option<Bindings>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Connectors {
    #[serde(rename = "ssd:Connector", alias = "Connector", default)]
    pub connectors: Vec<Connector>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Connector {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "ssc:Real", alias = "Real")]
    pub real: Option<IgnoredAny>,
    #[serde(rename = "ssc:Integer", alias = "Integer")]
    pub integer: Option<IgnoredAny>,
    #[serde(rename = "ssc:Boolean", alias = "Boolean")]
    pub boolean: Option<IgnoredAny>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Bindings {
    #[serde(rename = "ssd:ParameterBinding", alias = "ParameterBinding", default)]
    pub bindings: Vec<Binding>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Binding {
    #[serde(rename = "@source")]
    pub source: Option<String>,
    #[serde(rename = "ssd:ParameterValues", alias = "ParameterValues")]
    pub values: Option<ParameterValues>,
}

#[derive(Debug, Deserialize)]
pub(super) struct ParameterValues {
    #[serde(rename = "ssv:ParameterSet", alias = "ParameterSet")]
    pub set: Option<ParameterSet>,
}

#[derive(Debug, Deserialize)]
pub(super) struct ParameterSet {
    #[serde(rename = "ssv:Parameters", alias = "Parameters")]
    pub parameters: Option<Parameters>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Parameters {
    #[serde(rename = "ssv:Parameter", alias = "Parameter", default)]
    pub parameters: Vec<Parameter>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Parameter {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "ssv:Real", alias = "Real")]
    pub real: Option<ValueAttr>,
    #[serde(rename = "ssv:Integer", alias = "Integer")]
    pub integer: Option<ValueAttr>,
    #[serde(rename = "ssv:Boolean", alias = "Boolean")]
    pub boolean: Option<ValueAttr>,
}

#[derive(Debug, Deserialize)]
pub(super) struct ValueAttr {
    #[serde(rename = "@value")]
    pub value: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Connections {
    #[serde(rename = "ssd:Connection", alias = "Connection", default)]
    pub connections: Vec<Connection>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    pub start_connector: Option<String>,
    #[serde(rename = "@endElement")]
    pub end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    pub end_connector: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(super) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    pub stop_time: Option<String>,
    #[serde(rename = "ssd:Annotations", alias = "Annotations")]
    pub annotations: Option<Annotations>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Annotations {
    #[serde(rename = "ssc:Annotation", alias = "Annotation", default)]
    pub annotations: Vec<Annotation>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Annotation {
    #[serde(rename = "@type")]
    pub kind: Option<String>,
    #[serde(rename = "osp:Algorithm", alias = "Algorithm")]
    pub algorithm: Option<Algorithm>,
}

#[derive(Debug, Deserialize)]
pub(super) struct Algorithm {
    #[serde(rename = "osp:FixedStepAlgorithm", alias = "FixedStepAlgorithm")]
    pub fixed_step: Option<FixedStep>,
}

#[derive(Debug, Deserialize)]
pub(super) struct FixedStep {
    #[serde(rename = "@baseStepSize")]
    pub base_step_size: Option<String>,
}
