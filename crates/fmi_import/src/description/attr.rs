//! Attribute parsing shared by the FMI 2.0 and 3.0 model descriptions: numbers, booleans and
//! enumerations from the raw strings, the causality/variability/initial tables, the
//! `<CoSimulation>` identifier and flags, and the dependency lists of `<ModelStructure>`. Each
//! error names the element and the attribute.

use std::str::FromStr;

use super::{Causality, DependencyKind, Initial, Variability};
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

/// A required `xs:unsignedInt` (a value reference, an index).
pub(crate) fn required_u32(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<u32> {
    parse_u32(element, attribute, value)?.ok_or_else(|| Fmi2Error::MissingAttribute {
        element: element(),
        attribute,
    })
}

/// A `<CoSimulation>` capability flag (absent: false).
pub(crate) fn flag(
    element: &dyn Fn() -> String,
    attribute: &'static str,
    value: Option<&str>,
) -> Result<bool> {
    Ok(parse_bool(element, attribute, value)?.unwrap_or(false))
}

/// `modelIdentifier`: required, and a C identifier (it names the binary and, in 2.0, prefixes
/// the symbols).
pub(crate) fn model_identifier(
    element: &dyn Fn() -> String,
    value: Option<&str>,
) -> Result<String> {
    let identifier = required(element, "modelIdentifier", value)?;
    if !is_c_identifier(identifier) {
        return Err(Fmi2Error::InvalidModelIdentifier {
            identifier: identifier.to_owned(),
        });
    }
    Ok(identifier.to_owned())
}

/// The causalities of FMI 3.0, in the standard's order; FMI 2.0 has all but
/// `structuralParameter`.
const CAUSALITIES: [(&str, Causality); 7] = [
    ("parameter", Causality::Parameter),
    ("calculatedParameter", Causality::CalculatedParameter),
    ("structuralParameter", Causality::StructuralParameter),
    ("input", Causality::Input),
    ("output", Causality::Output),
    ("local", Causality::Local),
    ("independent", Causality::Independent),
];

/// `causality`; `structural_parameter` says whether the version knows `structuralParameter`
/// (3.0 does, 2.0 does not).
pub(crate) fn causality(
    element: &dyn Fn() -> String,
    value: Option<&str>,
    structural_parameter: bool,
) -> Result<Option<Causality>> {
    let expected = if structural_parameter {
        "parameter, calculatedParameter, structuralParameter, input, output, local or independent"
    } else {
        "parameter, calculatedParameter, input, output, local or independent"
    };
    match enum_attr(element, "causality", value, &CAUSALITIES, expected)? {
        Some(Causality::StructuralParameter) if !structural_parameter => {
            Err(Fmi2Error::InvalidAttribute {
                element: element(),
                attribute: "causality",
                value: value.unwrap_or_default().to_owned(),
                expected,
            })
        }
        c => Ok(c),
    }
}

/// `variability` (the same five values in both versions; the default differs).
pub(crate) fn variability(
    element: &dyn Fn() -> String,
    value: Option<&str>,
) -> Result<Option<Variability>> {
    enum_attr(
        element,
        "variability",
        value,
        &[
            ("constant", Variability::Constant),
            ("fixed", Variability::Fixed),
            ("tunable", Variability::Tunable),
            ("discrete", Variability::Discrete),
            ("continuous", Variability::Continuous),
        ],
        "constant, fixed, tunable, discrete or continuous",
    )
}

/// `initial` (the same three values in both versions).
pub(crate) fn initial(
    element: &dyn Fn() -> String,
    value: Option<&str>,
) -> Result<Option<Initial>> {
    enum_attr(
        element,
        "initial",
        value,
        &[
            ("exact", Initial::Exact),
            ("approx", Initial::Approx),
            ("calculated", Initial::Calculated),
        ],
        "exact, approx or calculated",
    )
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

/// An entry's `dependencies` and `dependenciesKind` (`None`: the attribute is absent).
pub(crate) type Dependencies = (Option<Vec<u32>>, Option<Vec<DependencyKind>>);

/// The `dependencies` and `dependenciesKind` of one `<ModelStructure>` entry `key` (2.0: its
/// index, 3.0: its value reference) in `list`; `known` checks that each dependency exists.
pub(crate) fn dependencies(
    element: &dyn Fn() -> String,
    list: &'static str,
    key: u32,
    dependencies: Option<&str>,
    kinds: Option<&str>,
    known: impl Fn(u32) -> Result<u32>,
) -> Result<Dependencies> {
    let dependencies = dependencies
        .map(|text| {
            text.split_whitespace()
                .map(|d| parse_u32(element, "dependencies", Some(d))?.map_or(Ok(0), &known))
                .collect::<Result<Vec<_>>>()
        })
        .transpose()?;
    let dependencies_kind = kinds
        .map(|text| dependency_kinds(element, text))
        .transpose()?;
    let (nd, nk) = (
        dependencies.as_ref().map_or(0, Vec::len),
        dependencies_kind.as_ref().map_or(0, Vec::len),
    );
    if dependencies_kind.is_some() && nd != nk {
        return Err(Fmi2Error::DependencyKindsLength {
            list,
            index: key,
            dependencies: nd,
            kinds: nk,
        });
    }
    Ok((dependencies, dependencies_kind))
}
