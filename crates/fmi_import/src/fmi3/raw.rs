//! What quick-xml deserializes from an FMI 3.0 `modelDescription.xml` beyond what both versions
//! share (`description/raw.rs`: the root, `<CoSimulation>`, the variable element, units, log
//! categories, the default experiment): strings only, everything optional, unknown attributes and
//! child elements ignored.

use serde::Deserialize;

use crate::description::raw::Root;
pub(crate) use crate::description::raw::{CoSimulation, Element};

/// An FMI 3.0 `modelDescription.xml`.
pub(crate) type ModelDescription = Root<ModelVariables, ModelStructure>;

#[derive(Debug, Deserialize)]
pub(crate) struct ModelVariables {
    /// The variables in file order, whatever their type element.
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable, tagged by its type element.
#[derive(Debug, Deserialize)]
pub(crate) enum Variable {
    Float32(Element),
    Float64(Element),
    Int8(Element),
    UInt8(Element),
    Int16(Element),
    UInt16(Element),
    Int32(Element),
    UInt32(Element),
    Int64(Element),
    UInt64(Element),
    Boolean(Element),
    String(Element),
    Binary(Element),
    Enumeration(Element),
    Clock(Element),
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
