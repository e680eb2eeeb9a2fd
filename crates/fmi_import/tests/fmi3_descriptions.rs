//! Every FMI 3.0 Reference FMU's `modelDescription.xml` parses with the 3.0 rules, and what the
//! master relies on (array extents, outputs, dependencies, the Scheduled Execution refusal) is
//! read as the file says.

mod reference;

use fmi_import::fmi3::{Dimension, ModelDescription3, VariableType};
use fmi_import::{Causality, Fmi2Error};

fn description(model: &str) -> Result<ModelDescription3, Fmi2Error> {
    let fmu = reference::fmu("fmi3", model);
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut zip = zip::ZipArchive::new(file).expect("a zip archive");
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut zip
            .by_name("modelDescription.xml")
            .expect("modelDescription.xml"),
        &mut text,
    )
    .expect("UTF-8");
    ModelDescription3::parse(&text)
}

#[test]
fn every_co_simulation_reference_fmu_parses() {
    for model in reference::CO_SIMULATION_MODELS {
        let md = description(model).unwrap_or_else(|e| panic!("{model}: {e}"));
        assert_eq!(md.co_simulation.model_identifier, *model);
        assert!(md.outputs().count() > 0, "{model} has outputs");
    }
}

#[test]
fn feedthrough_has_every_type_and_its_dependencies() {
    let md = description("Feedthrough").expect("parses");
    let types: std::collections::HashSet<_> =
        md.model_variables.iter().map(|v| v.variable_type).collect();
    for t in [
        VariableType::Float32,
        VariableType::Float64,
        VariableType::Int8,
        VariableType::UInt64,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Binary,
        VariableType::Enumeration,
    ] {
        assert!(types.contains(&t), "{t:?}");
    }
    let out = md.variable("Float64_continuous_output").expect("exists");
    let unknown = md
        .model_structure
        .outputs
        .iter()
        .find(|u| u.value_reference == out.value_reference)
        .expect("listed");
    let input = md.variable("Float64_continuous_input").expect("exists");
    assert_eq!(unknown.dependencies, Some(vec![input.value_reference]));
    assert_eq!(
        md.variable("Binary_input").map(|v| v.start.clone()),
        Some(vec!["666f6f".to_owned()])
    );
}

#[test]
fn state_space_arrays_have_structural_extents() {
    let md = description("StateSpace").expect("parses");
    let n = md.variable("n").expect("n");
    assert_eq!(n.causality, Causality::StructuralParameter);
    let a = md.variable("A").expect("A");
    assert_eq!(
        a.dimensions,
        vec![
            Dimension::Variable(n.value_reference),
            Dimension::Variable(n.value_reference)
        ]
    );
    assert_eq!(md.start_element_count(a), Some(9));
    assert_eq!(
        md.start_element_count(md.variable("y").expect("y")),
        Some(3)
    );
}

#[test]
fn clocks_is_refused_as_scheduled_execution_only() {
    let err = description("Clocks").expect_err("no Co-Simulation");
    let text = err.to_string();
    assert!(
        text.contains("Clocks") && text.contains("Scheduled Execution"),
        "{text}"
    );
}

#[test]
fn the_three_zero_rules_are_checked() {
    let base = |var: &str| {
        format!(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
<CoSimulation modelIdentifier="m"/><ModelVariables>{var}</ModelVariables>
<ModelStructure/></fmiModelDescription>"#
        )
    };
    for (var, needle) in [
        (
            r#"<Int32 name="i" valueReference="1" variability="continuous" start="0" causality="parameter"/>"#,
            "only Float32 and Float64",
        ),
        (
            r#"<Float64 name="p" valueReference="1" causality="parameter"/>"#,
            "requires a start value",
        ),
        (
            r#"<Float64 name="y" valueReference="1" causality="local" start="1" initial="calculated"/>"#,
            "forbidden",
        ),
        (
            r#"<UInt8 name="u" valueReference="1" causality="input" start="300"/>"#,
            "not a UInt8 value",
        ),
        (
            r#"<Float64 name="x" valueReference="1" causality="parameter" start="1 2"><Dimension start="3"/></Float64>"#,
            "3 elements",
        ),
        (
            r#"<Float64 name="x" valueReference="1" causality="parameter" start="1"><Dimension valueReference="1"/></Float64>"#,
            "structural parameter",
        ),
        (
            r#"<Float64 name="a" valueReference="1"/><Float64 name="b" valueReference="1"/>"#,
            "unique",
        ),
    ] {
        let err = ModelDescription3::parse(&base(var)).expect_err(var);
        assert!(err.to_string().contains(needle), "{var}: {err}");
    }
}
