//! The checking pass from the raw strings into the typed model: every error names the element
//! or variable and the attribute.

use std::collections::HashMap;
use std::str::FromStr;

use super::*;
use crate::error::{Fmi2Error, Result};

pub(crate) fn parse_attr<T: FromStr>(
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

pub(crate) fn parse_f64(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<f64>> {
    parse_attr(element, attribute, value, "an xs:double")
}

pub(crate) fn parse_i32(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<i32>> {
    parse_attr(element, attribute, value, "an xs:int")
}

pub(crate) fn parse_u32(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<Option<u32>> {
    parse_attr(element, attribute, value, "an xs:unsignedInt")
}

/// `xs:boolean`: `true`, `false`, `1`, `0`.
pub(crate) fn parse_bool(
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

pub(crate) fn required<'a>(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&'a str>,
) -> Result<&'a str> {
    value.ok_or_else(|| Fmi2Error::MissingAttribute {
        element: element(),
        attribute,
    })
}

pub(crate) fn enum_attr<T: Copy>(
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

pub(crate) fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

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
    let log_categories = validate_log_categories(raw.log_categories)?;
    let default_experiment = validate_default_experiment(raw.default_experiment)?;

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
                .map(|text| dependency_kinds(&element, text))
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

/// A `dependenciesKind` list (both versions use the same five kinds).
pub(crate) fn dependency_kinds(
    element: &dyn Fn() -> String,
    text: &str,
) -> Result<Vec<DependencyKind>> {
    text.split_whitespace()
        .map(|k| {
            enum_attr(
                element,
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
