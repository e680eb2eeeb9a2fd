//! The checks of the FMI 3.0 rules, from the raw strings of `raw.rs` into the typed
//! [`ModelDescription3`]: the 3.0 causality/variability/initial/start table, arrays and their
//! structural dimensions, unique value references, value-reference based `<ModelStructure>`.
//! Every error names the variable or element and the attribute.

use std::collections::HashMap;

use super::description::{
    CoSimulation3, Dimension, ModelDescription3, ModelStructure3, Unknown3, Variable3, VariableType,
};
use super::raw;
use crate::description::attr::{
    causality, dependencies, flag, initial, model_identifier, parse_attr, parse_f64, parse_u32,
    required, required_u32, variability,
};
use crate::description::validate::{
    required_element, validate_default_experiment, validate_log_categories, validate_units,
};
use crate::description::{Causality, Initial, Unit, Variability};
use crate::error::{Fmi2Error, Result};

fn validate_co_simulation(cs: raw::CoSimulation) -> Result<CoSimulation3> {
    let e = || "CoSimulation".to_owned();
    Ok(CoSimulation3 {
        model_identifier: model_identifier(&e, cs.model_identifier.as_deref())?,
        needs_execution_tool: flag(&e, "needsExecutionTool", cs.needs_execution_tool.as_deref())?,
        can_be_instantiated_only_once_per_process: flag(
            &e,
            "canBeInstantiatedOnlyOncePerProcess",
            cs.can_be_instantiated_only_once_per_process.as_deref(),
        )?,
        can_get_and_set_fmu_state: flag(
            &e,
            "canGetAndSetFMUState",
            cs.can_get_and_set_fmu_state_3.as_deref(),
        )?,
        can_serialize_fmu_state: flag(
            &e,
            "canSerializeFMUState",
            cs.can_serialize_fmu_state_3.as_deref(),
        )?,
        provides_directional_derivatives: flag(
            &e,
            "providesDirectionalDerivatives",
            cs.provides_directional_derivatives.as_deref(),
        )?,
        can_handle_variable_communication_step_size: flag(
            &e,
            "canHandleVariableCommunicationStepSize",
            cs.can_handle_variable_communication_step_size.as_deref(),
        )?,
        fixed_internal_step_size_s: parse_f64(
            &e,
            "fixedInternalStepSize",
            cs.fixed_internal_step_size.as_deref(),
        )?,
        max_output_derivative_order: parse_u32(
            &e,
            "maxOutputDerivativeOrder",
            cs.max_output_derivative_order.as_deref(),
        )?
        .unwrap_or(0),
        provides_intermediate_update: flag(
            &e,
            "providesIntermediateUpdate",
            cs.provides_intermediate_update.as_deref(),
        )?,
        might_return_early_from_do_step: flag(
            &e,
            "mightReturnEarlyFromDoStep",
            cs.might_return_early_from_do_step.as_deref(),
        )?,
        can_return_early_after_intermediate_update: flag(
            &e,
            "canReturnEarlyAfterIntermediateUpdate",
            cs.can_return_early_after_intermediate_update.as_deref(),
        )?,
        has_event_mode: flag(&e, "hasEventMode", cs.has_event_mode.as_deref())?,
    })
}

pub(super) fn validate(raw: raw::ModelDescription) -> Result<ModelDescription3> {
    let root = || "fmiModelDescription".to_owned();
    let fmi_version = required(&root, "fmiVersion", raw.fmi_version.as_deref())?.to_owned();
    if !(fmi_version == "3.0" || fmi_version.starts_with("3.0.")) {
        return Err(Fmi2Error::UnsupportedFmiVersion { found: fmi_version });
    }
    let model_name = required(&root, "modelName", raw.model_name.as_deref())?.to_owned();
    let instantiation_token = required(
        &root,
        "instantiationToken",
        raw.instantiation_token.as_deref(),
    )?
    .to_owned();
    let co_simulation = match raw.co_simulation {
        Some(cs) => validate_co_simulation(cs)?,
        None if raw.scheduled_execution.is_some() => {
            return Err(Fmi2Error::Unsupported {
                model: model_name,
                reason: "the FMU offers Scheduled Execution (clocks) and no Co-Simulation; \
                         this importer implements FMI 3.0 Co-Simulation only"
                    .into(),
            })
        }
        None => return Err(Fmi2Error::NotCoSimulation),
    };
    let units = validate_units(raw.unit_definitions)?;
    let log_categories = validate_log_categories(raw.log_categories)?;
    let default_experiment = validate_default_experiment(raw.default_experiment)?;

    let raw_variables = required_element("ModelVariables", raw.model_variables)?.variables;
    let mut model_variables = Vec::with_capacity(raw_variables.len());
    let mut by_name = HashMap::with_capacity(raw_variables.len());
    let mut by_vr = HashMap::with_capacity(raw_variables.len());
    for (i, v) in raw_variables.into_iter().enumerate() {
        let variable = validate_variable(v, &units)?;
        for name in std::iter::once(&variable.name).chain(&variable.aliases) {
            if by_name.insert(name.clone(), i).is_some() {
                return Err(Fmi2Error::DuplicateVariableName { name: name.clone() });
            }
        }
        if by_vr.insert(variable.value_reference, i).is_some() {
            return Err(rule(
                &variable,
                "valueReference",
                variable.value_reference.to_string(),
                "FMI 3.0 value references are unique (aliases are <Alias> children)",
            ));
        }
        model_variables.push(variable);
    }
    let structure = raw.model_structure.unwrap_or(raw::ModelStructure {
        outputs: Vec::new(),
        continuous_state_derivatives: Vec::new(),
        initial_unknowns: Vec::new(),
        event_indicators: Vec::new(),
    });
    let mut md = ModelDescription3 {
        fmi_version,
        model_name,
        instantiation_token,
        description: raw.description,
        generation_tool: raw.generation_tool,
        co_simulation,
        has_model_exchange: raw.model_exchange.is_some(),
        has_scheduled_execution: raw.scheduled_execution.is_some(),
        units,
        log_categories,
        default_experiment,
        model_variables,
        model_structure: ModelStructure3::default(),
        by_name,
        by_vr,
    };
    md.model_structure = ModelStructure3 {
        outputs: validate_unknowns(&md, "Output", structure.outputs)?,
        continuous_state_derivatives: validate_unknowns(
            &md,
            "ContinuousStateDerivative",
            structure.continuous_state_derivatives,
        )?,
        initial_unknowns: validate_unknowns(&md, "InitialUnknown", structure.initial_unknowns)?,
        event_indicators: structure.event_indicators.len(),
    };
    check_references(&md)?;
    Ok(md)
}

fn rule(v: &Variable3, attribute: &'static str, value: String, text: &str) -> Fmi2Error {
    Fmi2Error::RuleViolation {
        element: format!("{} {:?}", v.variable_type.name(), v.name),
        attribute,
        value,
        rule: text.to_owned(),
    }
}

/// The 3.0 defaults: variability by type, initial by causality and variability.
fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    match (causality, variability) {
        (Causality::Independent, _) => None,
        (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
        (Causality::Parameter | Causality::StructuralParameter | Causality::Input, _) => {
            Some(Initial::Exact)
        }
        (_, Variability::Constant) => Some(Initial::Exact),
        (Causality::Output | Causality::Local, _) => Some(Initial::Calculated),
    }
}

/// The `initial` values the 3.0 table allows for a causality and variability.
fn allowed_initial(causality: Causality, variability: Variability) -> &'static [Initial] {
    use Initial::{Approx, Calculated, Exact};
    match (causality, variability) {
        (Causality::Independent, _) => &[],
        (Causality::Parameter | Causality::StructuralParameter | Causality::Input, _) => &[Exact],
        (Causality::CalculatedParameter, _) => &[Calculated, Approx],
        (_, Variability::Constant) => &[Exact],
        (Causality::Local, Variability::Fixed | Variability::Tunable) => &[Calculated, Approx],
        (Causality::Output | Causality::Local, _) => &[Calculated, Exact, Approx],
    }
}

fn variable_type(v: raw::Variable) -> (VariableType, raw::Element) {
    use raw::Variable as R;
    use VariableType as T;
    match v {
        R::Float32(a) => (T::Float32, a),
        R::Float64(a) => (T::Float64, a),
        R::Int8(a) => (T::Int8, a),
        R::UInt8(a) => (T::UInt8, a),
        R::Int16(a) => (T::Int16, a),
        R::UInt16(a) => (T::UInt16, a),
        R::Int32(a) => (T::Int32, a),
        R::UInt32(a) => (T::UInt32, a),
        R::Int64(a) => (T::Int64, a),
        R::UInt64(a) => (T::UInt64, a),
        R::Boolean(a) => (T::Boolean, a),
        R::String(a) => (T::String, a),
        R::Binary(a) => (T::Binary, a),
        R::Enumeration(a) => (T::Enumeration, a),
        R::Clock(a) => (T::Clock, a),
    }
}

/// Whether one start token parses as `ty`.
fn start_token_ok(ty: VariableType, token: &str) -> bool {
    use VariableType as T;
    match ty {
        T::Float32 => token.parse::<f32>().is_ok(),
        T::Float64 => token.parse::<f64>().is_ok(),
        T::Int8 => token.parse::<i8>().is_ok(),
        T::UInt8 => token.parse::<u8>().is_ok(),
        T::Int16 => token.parse::<i16>().is_ok(),
        T::UInt16 => token.parse::<u16>().is_ok(),
        T::Int32 => token.parse::<i32>().is_ok(),
        T::UInt32 => token.parse::<u32>().is_ok(),
        T::Int64 | T::Enumeration => token.parse::<i64>().is_ok(),
        T::UInt64 => token.parse::<u64>().is_ok(),
        T::Boolean => matches!(token, "true" | "false" | "1" | "0"),
        T::Binary => token.len() % 2 == 0 && token.bytes().all(|b| b.is_ascii_hexdigit()),
        T::String | T::Clock => true,
    }
}

fn validate_variable(v: raw::Variable, units: &[Unit]) -> Result<Variable3> {
    let (variable_type, a) = variable_type(v);
    let anonymous = || format!("{} (unnamed)", variable_type.name());
    let name = required(&anonymous, "name", a.name.as_deref())?.to_owned();
    let element = || format!("{} {:?}", variable_type.name(), name);
    let value_reference = required_u32(&element, "valueReference", a.value_reference.as_deref())?;
    let causality = causality(&element, a.causality.as_deref(), true)?.unwrap_or_default();
    let default_variability = if variable_type.is_float() {
        Variability::Continuous
    } else {
        Variability::Discrete
    };
    let variability =
        variability(&element, a.variability.as_deref())?.unwrap_or(default_variability);
    let initial_given = initial(&element, a.initial.as_deref())?;
    let start: Vec<String> = match variable_type {
        VariableType::String | VariableType::Binary => a
            .starts
            .iter()
            .map(|s| s.value.clone().unwrap_or_default())
            .chain(a.start.clone())
            .collect(),
        _ => a
            .start
            .as_deref()
            .map(|s| s.split_whitespace().map(str::to_owned).collect())
            .unwrap_or_default(),
    };
    let dimensions = a
        .dimensions
        .iter()
        .map(|d| {
            let element = || format!("{}/Dimension", element());
            match (
                parse_attr::<u64>(&element, "start", d.start.as_deref(), "an xs:unsignedLong")?,
                parse_u32(&element, "valueReference", d.value_reference.as_deref())?,
            ) {
                (Some(n), None) => Ok(Dimension::Fixed(n)),
                (None, Some(vr)) => Ok(Dimension::Variable(vr)),
                _ => Err(Fmi2Error::RuleViolation {
                    element: element(),
                    attribute: "start",
                    value: format!("{:?} / valueReference={:?}", d.start, d.value_reference),
                    rule: "a Dimension has exactly one of start and valueReference".into(),
                }),
            }
        })
        .collect::<Result<Vec<_>>>()?;
    let derivative = parse_u32(&element, "derivative", a.derivative.as_deref())?;
    let variable = Variable3 {
        name: name.clone(),
        value_reference,
        description: a.description,
        variable_type,
        causality,
        variability,
        initial: initial_given.or_else(|| default_initial(causality, variability)),
        dimensions,
        start,
        unit: a.unit,
        derivative,
        aliases: a
            .aliases
            .iter()
            .map(|al| required(&element, "Alias name", al.name.as_deref()).map(str::to_owned))
            .collect::<Result<_>>()?,
    };
    check_variable(&variable, initial_given, units)?;
    Ok(variable)
}

/// The 3.0 causality/variability/initial/start rules for one variable.
fn check_variable(v: &Variable3, initial_given: Option<Initial>, units: &[Unit]) -> Result<()> {
    if v.variability == Variability::Continuous && !v.variable_type.is_float() {
        return Err(rule(
            v,
            "variability",
            "continuous".into(),
            "only Float32 and Float64 variables may be continuous",
        ));
    }
    if v.causality == Causality::Independent
        && (v.variable_type != VariableType::Float64 && v.variable_type != VariableType::Float32)
    {
        return Err(rule(
            v,
            "causality",
            "independent".into(),
            "the independent variable is a float",
        ));
    }
    if v.causality == Causality::StructuralParameter && v.variable_type != VariableType::UInt64 {
        // The standard allows any integer type; extents here must be unsigned 64-bit.
        if !v.variable_type.is_integer() {
            return Err(rule(
                v,
                "causality",
                "structuralParameter".into(),
                "a structural parameter is an integer",
            ));
        }
    }
    if let Some(given) = initial_given {
        let allowed = allowed_initial(v.causality, v.variability);
        if !allowed.contains(&given) {
            return Err(rule(
                v,
                "initial",
                format!("{given:?}").to_lowercase(),
                &format!(
                    "the FMI 3.0 table allows {allowed:?} for causality {:?} with variability {:?}",
                    v.causality, v.variability
                ),
            ));
        }
    }
    let needs_start = matches!(v.initial, Some(Initial::Exact | Initial::Approx))
        && v.variable_type != VariableType::Clock;
    if needs_start && v.start.is_empty() {
        return Err(rule(
            v,
            "start",
            String::new(),
            &format!("initial={:?} requires a start value", v.initial),
        ));
    }
    if !needs_start && !v.start.is_empty() {
        return Err(rule(
            v,
            "start",
            v.start.join(" "),
            &format!(
                "a start value is forbidden with initial={:?} (causality {:?})",
                v.initial, v.causality
            ),
        ));
    }
    if let Some(bad) = v.start.iter().find(|t| !start_token_ok(v.variable_type, t)) {
        return Err(rule(
            v,
            "start",
            bad.clone(),
            &format!("not a {} value", v.variable_type.name()),
        ));
    }
    if v.dimensions.is_empty() && v.start.len() > 1 {
        return Err(rule(
            v,
            "start",
            v.start.join(" "),
            "a scalar has one start value",
        ));
    }
    if let Some(unit) = &v.unit {
        if !units.iter().any(|u| &u.name == unit) {
            return Err(Fmi2Error::UndefinedUnit {
                variable: v.name.clone(),
                unit: unit.clone(),
            });
        }
    }
    Ok(())
}

/// Dimensions, derivatives and array start counts refer to variables that exist and fit.
fn check_references(md: &ModelDescription3) -> Result<()> {
    for v in &md.model_variables {
        for d in &v.dimensions {
            if let Dimension::Variable(vr) = *d {
                let ok = md.variable_by_vr(vr).is_some_and(|p| {
                    p.variable_type.is_integer()
                        && (p.causality == Causality::StructuralParameter
                            || p.variability == Variability::Constant)
                });
                if !ok {
                    return Err(rule(
                        v,
                        "Dimension valueReference",
                        vr.to_string(),
                        "must be an integer structural parameter or constant",
                    ));
                }
            }
        }
        if let Some(d) = v.derivative {
            if md.variable_by_vr(d).is_none() {
                return Err(rule(
                    v,
                    "derivative",
                    d.to_string(),
                    "no variable has this value reference",
                ));
            }
        }
        if !v.dimensions.is_empty() && !v.start.is_empty() {
            if let Some(n) = md.start_element_count(v) {
                if v.start.len() as u64 != n {
                    return Err(rule(
                        v,
                        "start",
                        format!("{} values", v.start.len()),
                        &format!(
                            "the array has {n} elements at the structural parameters' start values"
                        ),
                    ));
                }
            }
        }
    }
    let listed: Vec<u32> = md
        .model_structure
        .outputs
        .iter()
        .map(|u| u.value_reference)
        .collect();
    for v in md.outputs() {
        if !listed.contains(&v.value_reference) {
            return Err(rule(
                v,
                "causality",
                "output".into(),
                "every output is listed in ModelStructure/Output",
            ));
        }
    }
    Ok(())
}

fn validate_unknowns(
    md: &ModelDescription3,
    list: &'static str,
    raw: Vec<raw::Unknown>,
) -> Result<Vec<Unknown3>> {
    raw.into_iter()
        .map(|u| {
            let element = || format!("ModelStructure/{list}");
            let exists = |vr: u32| -> Result<u32> {
                if md.variable_by_vr(vr).is_some() {
                    Ok(vr)
                } else {
                    Err(Fmi2Error::RuleViolation {
                        element: element(),
                        attribute: "valueReference",
                        value: vr.to_string(),
                        rule: "no variable has this value reference".into(),
                    })
                }
            };
            let value_reference = exists(required_u32(
                &element,
                "valueReference",
                u.value_reference.as_deref(),
            )?)?;
            if list == "Output"
                && md.variable_by_vr(value_reference).map(|v| v.causality)
                    != Some(Causality::Output)
            {
                return Err(Fmi2Error::RuleViolation {
                    element: element(),
                    attribute: "valueReference",
                    value: value_reference.to_string(),
                    rule: "an Output lists a variable with causality output".into(),
                });
            }
            let (dependencies, dependencies_kind) = dependencies(
                &element,
                list,
                value_reference,
                u.dependencies.as_deref(),
                u.dependencies_kind.as_deref(),
                exists,
            )?;
            Ok(Unknown3 {
                value_reference,
                dependencies,
                dependencies_kind,
            })
        })
        .collect()
}
