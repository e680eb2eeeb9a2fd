//! Connections resolved against the FMUs' model descriptions (component, variable, causality,
//! type, FMI 3.0 array elements) and ordered for the exchange (dependencies, algebraic loops).

use fmi_import::Causality;

use super::LoadedFmu;
use crate::instance::{Port, PortKind};
use crate::system::{Connection, SystemSpec, ValueType};
use crate::CosimError;

/// A connection resolved against the FMUs.
#[derive(Debug, Clone, Copy)]
pub(super) struct Link {
    pub(super) from: usize,
    pub(super) from_vr: u32,
    pub(super) to: usize,
    pub(super) to_vr: u32,
    pub(super) ty: ValueType,
    /// The output is element `index` of an FMI 3.0 Real array of `len` elements.
    pub(super) from_element: Option<Element>,
    /// The input is an element of an FMI 3.0 Real array, cached in `Arrays::inputs[slot]`.
    pub(super) to_element: Option<Element>,
}

/// One element of an FMI 3.0 array, addressed as `name[i]` (1-based) in a connection.
#[derive(Debug, Clone, Copy)]
pub(super) struct Element {
    pub(super) index: usize,
    pub(super) len: usize,
    pub(super) slot: usize,
}

/// FMI 3.0 gets and sets whole arrays: an element output is read with the whole array into
/// `scratch`; an element input is written into its cached array (the start values first, then
/// what the master last set), which is then set whole. Sized once, so stepping allocates nothing.
#[derive(Debug, Default)]
pub(super) struct Arrays {
    pub(super) inputs: Vec<Vec<f64>>,
    /// (component, value reference) of each cached input array.
    pub(super) owners: Vec<(usize, u32)>,
    pub(super) scratch: Vec<f64>,
}

/// The port `name`, or element `i - 1` of the array port `base` for `base[i]` (an FMI 3.0 array
/// connected element by element, as FMI 2.0 names its scalars).
pub(super) fn resolve<'a>(fmu: &'a LoadedFmu, name: &str) -> Option<(&'a Port, Option<usize>)> {
    if let Some(p) = fmu.port(name) {
        return Some((p, None));
    }
    let (base, rest) = name.rsplit_once('[')?;
    let i: usize = rest.strip_suffix(']')?.parse().ok()?;
    let p = fmu.port(base)?;
    (p.elements > 1 && (1..=p.elements).contains(&i)).then_some((p, Some(i - 1)))
}
/// The element `index` of array port `v` of component `c`; an input array gets a cache slot
/// holding its start values.
pub(super) fn element_of(
    arrays: &mut Arrays,
    c: usize,
    v: &Port,
    index: usize,
    input: bool,
) -> Element {
    arrays
        .scratch
        .resize(arrays.scratch.len().max(v.elements), 0.0);
    let slot = if input {
        match arrays
            .owners
            .iter()
            .position(|o| *o == (c, v.value_reference))
        {
            Some(slot) => slot,
            None => {
                let mut start: Vec<f64> = v.start.iter().filter_map(|t| t.parse().ok()).collect();
                start.resize(v.elements, 0.0);
                arrays.inputs.push(start);
                arrays.owners.push((c, v.value_reference));
                arrays.inputs.len() - 1
            }
        }
    } else {
        0
    };
    Element {
        index,
        len: v.elements,
        slot,
    }
}

pub(super) fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::StructuralParameter => "structuralParameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub(super) fn matches_type(ty: ValueType, found: PortKind) -> bool {
    matches!(
        (ty, found),
        (ValueType::Real, PortKind::Real)
            | (ValueType::Integer, PortKind::Integer)
            | (ValueType::Boolean, PortKind::Boolean)
    )
}

/// The input keys (2.0: 1-based indices, 3.0: value references) the output with `key` depends
/// on: `<ModelStructure>` dependencies filtered to inputs, every input when absent.
pub(super) fn input_dependencies(fmu: &LoadedFmu, key: u32) -> Vec<u32> {
    let inputs = || {
        fmu.ports()
            .iter()
            .filter(|p| p.causality == Causality::Input)
            .map(|p| p.key)
    };
    match fmu
        .ports()
        .iter()
        .find(|p| p.key == key)
        .and_then(|p| p.dependencies.as_ref())
    {
        Some(deps) => inputs().filter(|k| deps.contains(k)).collect(),
        None => inputs().collect(),
    }
}
/// Resolves every connection of `spec` (an array element's input gets its cache slot in
/// `arrays`) and orders them: phase (1) then phase (2), in execution order.
pub(super) fn plan(
    spec: &SystemSpec,
    fmus: &[LoadedFmu],
    arrays: &mut Arrays,
) -> Result<Vec<Link>, CosimError> {
    let position = |name: &str| spec.components.iter().position(|c| c.name == name);

    // Remember each destination's variable index for the ordering.
    let mut links = Vec::with_capacity(spec.connections.len());
    let mut to_index = Vec::with_capacity(spec.connections.len());
    let mut from_index = Vec::with_capacity(spec.connections.len());
    for conn in &spec.connections {
        let mut ends = [(0, 0, 0, None); 2];
        for (k, (end, expected)) in [
            (&conn.from, Causality::Output),
            (&conn.to, Causality::Input),
        ]
        .into_iter()
        .enumerate()
        {
            let context = format!("connection {conn}");
            let c = position(&end.component).ok_or_else(|| CosimError::UnknownComponent {
                context: context.clone(),
                component: end.component.clone(),
            })?;
            let (v, element) =
                resolve(&fmus[c], &end.variable).ok_or_else(|| CosimError::UnknownVariable {
                    context: context.clone(),
                    component: end.component.clone(),
                    fmu: spec.components[c].source.clone(),
                    variable: end.variable.clone(),
                })?;
            if v.causality != expected {
                return Err(CosimError::CausalityMismatch {
                    connection: conn.to_string(),
                    variable: end.to_string(),
                    expected: causality_name(expected),
                    found: causality_name(v.causality).to_owned(),
                });
            }
            if !matches_type(conn.value_type, v.kind) {
                return Err(CosimError::TypeMismatch {
                    context,
                    variable: end.to_string(),
                    expected: conn.value_type.name().to_owned(),
                    found: v.type_name.to_owned(),
                });
            }
            let element = match element {
                None if v.elements != 1 => {
                    return Err(CosimError::UnsupportedVariable {
                        component: end.component.clone(),
                        variable: end.variable.clone(),
                        reason: format!(
                            "an array of {} elements: connect its elements, `{}[1]` …",
                            v.elements, v.name
                        ),
                    })
                }
                None => None,
                Some(_) if v.kind != PortKind::Real => {
                    return Err(CosimError::UnsupportedVariable {
                        component: end.component.clone(),
                        variable: end.variable.clone(),
                        reason: format!(
                            "only Float32/Float64 arrays connect element-wise, this is {}",
                            v.type_name
                        ),
                    })
                }
                Some(index) => Some(element_of(arrays, c, v, index, k == 1)),
            };
            ends[k] = (c, v.value_reference, v.key, element);
        }
        links.push(Link {
            from: ends[0].0,
            from_vr: ends[0].1,
            to: ends[1].0,
            to_vr: ends[1].1,
            ty: conn.value_type,
            from_element: ends[0].3,
            to_element: ends[1].3,
        });
        from_index.push(ends[0].2);
        to_index.push(ends[1].2);
    }
    order(&spec.connections, &links, fmus, &from_index, &to_index)
}

/// component, in spec order; (2) the feedthrough ones, each after every connection feeding an
/// input its output depends on (depth-first; a cycle is an algebraic loop).
fn order(
    connections: &[Connection],
    links: &[Link],
    fmus: &[LoadedFmu],
    from_index: &[u32],
    to_index: &[u32],
) -> Result<Vec<Link>, CosimError> {
    let n = links.len();
    // preds[i]: the connections that feed an input that connection i's output depends on.
    let preds: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            let deps = input_dependencies(&fmus[links[i].from], from_index[i]);
            (0..n)
                .filter(|&j| links[j].to == links[i].from && deps.contains(&to_index[j]))
                .collect()
        })
        .collect();
    let mut plan: Vec<Link> = (0..n)
        .filter(|&i| preds[i].is_empty())
        .map(|i| links[i])
        .collect();
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut mark = vec![0_u8; n];
    for i in (0..n).filter(|&i| preds[i].is_empty()) {
        mark[i] = 2;
    }
    fn visit(
        i: usize,
        preds: &[Vec<usize>],
        mark: &mut [u8],
        stack: &mut Vec<usize>,
        out: &mut Vec<usize>,
    ) -> Result<(), Vec<usize>> {
        match mark[i] {
            2 => return Ok(()),
            1 => {
                let start = stack.iter().position(|&s| s == i).unwrap_or_default();
                return Err(stack[start..].to_vec());
            }
            _ => {}
        }
        mark[i] = 1;
        stack.push(i);
        for &p in &preds[i] {
            visit(p, preds, mark, stack, out)?;
        }
        stack.pop();
        mark[i] = 2;
        out.push(i);
        Ok(())
    }
    let mut feedthrough = Vec::new();
    let mut stack = Vec::new();
    for i in 0..n {
        visit(i, &preds, &mut mark, &mut stack, &mut feedthrough).map_err(|cycle| {
            // The stack runs from a connection to those it waits for: print it in data-flow order.
            let text: Vec<String> = cycle
                .iter()
                .rev()
                .map(|&c| connections[c].to_string())
                .collect();
            CosimError::AlgebraicLoop {
                cycle: text.join(", then "),
            }
        })?;
    }
    plan.extend(feedthrough.into_iter().map(|i| links[i]));
    Ok(plan)
}
