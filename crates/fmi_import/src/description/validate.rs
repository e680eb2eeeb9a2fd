//! The checking pass from the raw strings into the typed model: every error names the element
//! or variable and the attribute.

use std::collections::HashMap;

use super::attr::*;
use super::*;
use crate::error::{Fmi2Error, Result};

pub(super) fn validate(raw: raw::ModelDescription) -> Result<ModelDescription> {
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
    let units = validate_units(raw.unit_definitions)?;
    let type_definitions = raw
        .type_definitions
        .map(|t| t.types)
        .unwrap_or_default()
        .into_iter()
        .map(|t| validate_simple_type(t, &units))
        .collect::<Result<Vec<_>>>()?;
    let log_categories = validate_log_categories(raw.log_categories)?;
    let default_experiment = validate_default_experiment(raw.default_experiment)?;

    let raw_variables = required_element("ModelVariables", raw.model_variables)?.variables;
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
    let structure = required_element("ModelStructure", raw.model_structure)?;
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
    let model_identifier = model_identifier(&element, cs.model_identifier.as_deref())?;
    let flag = |attribute: &'static str, value: Option<String>| -> Result<bool> {
        flag(&element, attribute, value.as_deref())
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

/// Exactly one type element (`Real`, `Integer`, ...) in a `<SimpleType>` or `<ScalarVariable>`
/// `name`; `present` says which are.
fn one_type_element(name: &str, present: [bool; 5]) -> Result<()> {
    let count = present.iter().filter(|p| **p).count();
    if count != 1 {
        return Err(Fmi2Error::VariableType {
            variable: name.to_owned(),
            count,
        });
    }
    Ok(())
}

/// A child element of `<fmiModelDescription>` that must be there (both versions).
pub(crate) fn required_element<T>(element: &'static str, value: Option<T>) -> Result<T> {
    value.ok_or_else(|| Fmi2Error::MissingElement {
        element,
        parent: "fmiModelDescription".to_owned(),
    })
}

/// `<UnitDefinitions>` (the same in both versions).
pub(crate) fn validate_units(raw: Option<raw::UnitDefinitions>) -> Result<Vec<Unit>> {
    raw.map(|u| u.units)
        .unwrap_or_default()
        .into_iter()
        .map(validate_unit)
        .collect()
}

pub(crate) fn validate_unit(u: raw::Unit) -> Result<Unit> {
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

fn validate_simple_type(t: raw::Element, units: &[Unit]) -> Result<SimpleType> {
    let anonymous = || "TypeDefinitions/SimpleType".to_owned();
    let name = required(&anonymous, "name", t.name.as_deref())?.to_owned();
    let element = || format!("SimpleType {name:?}");
    one_type_element(
        &name,
        [
            t.real.is_some(),
            t.integer.is_some(),
            t.boolean.is_some(),
            t.string.is_some(),
            t.enumeration.is_some(),
        ],
    )?;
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
    v: raw::Element,
    units: &[Unit],
    types: &[SimpleType],
) -> Result<ScalarVariable> {
    let anonymous = || format!("ScalarVariable #{position}");
    let name = required(&anonymous, "name", v.name.as_deref())?.to_owned();
    let element = || format!("ScalarVariable {name:?}");
    let value_reference = required_u32(&element, "valueReference", v.value_reference.as_deref())?;
    let causality = causality(&element, v.causality.as_deref(), false)?.unwrap_or_default();
    let variability = variability(&element, v.variability.as_deref())?.unwrap_or_default();
    let initial = initial(&element, v.initial.as_deref())?;

    one_type_element(
        &name,
        [
            v.real.is_some(),
            v.integer.is_some(),
            v.boolean.is_some(),
            v.string.is_some(),
            v.enumeration.is_some(),
        ],
    )?;
    let kind = if let Some(r) = v.real {
        VariableKind::Real(real_attributes(&name, &element, r, units, types)?)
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

/// A `<Real>` variable's attributes; quantity, unit and display unit default to its declared
/// type's.
fn real_attributes(
    name: &str,
    element: &dyn Fn() -> String,
    r: raw::TypeAttributes,
    units: &[Unit],
    types: &[SimpleType],
) -> Result<RealAttributes> {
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
                    variable: name.to_owned(),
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
    check_unit(name, unit.as_ref(), units)?;
    Ok(RealAttributes {
        quantity: r
            .quantity
            .clone()
            .or_else(|| declared.and_then(|d| d.0.clone())),
        display_unit: r
            .display_unit
            .clone()
            .or_else(|| declared.and_then(|d| d.2.clone())),
        unit,
        start: parse_f64(element, "start", r.start.as_deref())?,
        min: parse_f64(element, "min", r.min.as_deref())?,
        max: parse_f64(element, "max", r.max.as_deref())?,
        nominal: parse_f64(element, "nominal", r.nominal.as_deref())?,
        derivative: parse_u32(element, "derivative", r.derivative.as_deref())?,
        reinit: parse_bool(element, "reinit", r.reinit.as_deref())?.unwrap_or(false),
        declared_type: r.declared_type,
    })
}

pub(crate) fn validate_unknowns(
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
            let index = in_range(required_u32(&element, "index", u.index.as_deref())?)?;
            let element = || format!("ModelStructure/{list}/Unknown index={index}");
            let (dependencies, dependencies_kind) = dependencies(
                &element,
                list,
                index,
                u.dependencies.as_deref(),
                u.dependencies_kind.as_deref(),
                in_range,
            )?;
            Ok(Unknown {
                index,
                dependencies,
                dependencies_kind,
            })
        })
        .collect()
}

/// `<LogCategories>` (the same in both versions).
pub(crate) fn validate_log_categories(raw: Option<raw::LogCategories>) -> Result<Vec<LogCategory>> {
    raw.map(|c| c.categories)
        .unwrap_or_default()
        .into_iter()
        .map(|c| {
            let element = || "LogCategories/Category".to_owned();
            Ok(LogCategory {
                name: required(&element, "name", c.name.as_deref())?.to_owned(),
                description: c.description,
            })
        })
        .collect()
}

/// `<DefaultExperiment>` (the same in both versions).
pub(crate) fn validate_default_experiment(
    raw: Option<raw::DefaultExperiment>,
) -> Result<Option<DefaultExperiment>> {
    raw.map(|d| {
        let element = || "DefaultExperiment".to_owned();
        Ok(DefaultExperiment {
            start_time: parse_f64(&element, "startTime", d.start_time.as_deref())?,
            stop_time: parse_f64(&element, "stopTime", d.stop_time.as_deref())?,
            tolerance: parse_f64(&element, "tolerance", d.tolerance.as_deref())?,
            step_size: parse_f64(&element, "stepSize", d.step_size.as_deref())?,
        })
    })
    .transpose()
}
