//! What a run records: every output of every component, one column per scalar element, read
//! into reused buffers at each communication point.

use fmi_import::Causality;

use super::exchange::component_error;
use super::{LoadedFmu, Master};
use crate::instance::PortKind;
use crate::system::SystemSpec;
use crate::CosimError;

/// The outputs of one component, grouped by type, with their recording columns.
#[derive(Debug, Default)]
pub(super) struct Outputs {
    pub(super) real_vrs: Vec<u32>,
    pub(super) real_cols: Vec<usize>,
    pub(super) integer_vrs: Vec<u32>,
    pub(super) integer_cols: Vec<usize>,
    /// Scalar elements per component (arrays of FMI 3.0 take one column per element).
    pub(super) real_elements: usize,
    pub(super) integer_elements: usize,
    pub(super) boolean_elements: usize,
    pub(super) boolean_vrs: Vec<u32>,
    pub(super) boolean_cols: Vec<usize>,
}

/// Every output of every component at every communication point, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// `component.variable` of each column (Integer and Boolean outputs as f64, Booleans 0/1).
    pub columns: Vec<String>,
    /// t_k (s).
    pub time_s: Vec<f64>,
    /// Row-major values: row k holds `columns.len()` values at `time_s[k]`.
    pub values: Vec<f64>,
}

impl Trace {
    /// The column `component.variable` over time.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        let n = self.columns.len();
        Some(self.values.iter().skip(j).step_by(n).copied().collect())
    }
}

/// Reused buffers of a run (no allocation per step).
#[derive(Debug, Default)]
pub(super) struct Buffers {
    pub(super) row: Vec<f64>,
    pub(super) reals: Vec<f64>,
    pub(super) ints: Vec<i64>,
    pub(super) bools: Vec<bool>,
}

/// The recording columns of `spec`'s components, every output in file order, and each
/// component's outputs grouped by type.
pub(super) fn output_columns(
    spec: &SystemSpec,
    fmus: &[LoadedFmu],
) -> Result<(Vec<String>, Vec<Outputs>), CosimError> {
    // Recording columns: every output of every component, in file order.
    let mut columns = Vec::new();
    let mut outputs = Vec::with_capacity(fmus.len());
    for (c, fmu) in fmus.iter().enumerate() {
        let mut o = Outputs::default();
        for v in fmu
            .ports()
            .iter()
            .filter(|p| p.causality == Causality::Output)
        {
            let (vrs, cols, elements) = match v.kind {
                PortKind::Real => (&mut o.real_vrs, &mut o.real_cols, &mut o.real_elements),
                PortKind::Integer => (
                    &mut o.integer_vrs,
                    &mut o.integer_cols,
                    &mut o.integer_elements,
                ),
                PortKind::Boolean => (
                    &mut o.boolean_vrs,
                    &mut o.boolean_cols,
                    &mut o.boolean_elements,
                ),
                // String, Binary and Clock outputs have no number to record.
                PortKind::String | PortKind::Other => continue,
            };
            if v.elements == 0 {
                return Err(CosimError::UnsupportedVariable {
                    component: spec.components[c].name.clone(),
                    variable: v.name.clone(),
                    reason: "the array's extent is not known from the structural \
                             parameters' start values"
                        .into(),
                });
            }
            vrs.push(v.value_reference);
            *elements += v.elements;
            let name = &spec.components[c].name;
            for e in 0..v.elements {
                cols.push(columns.len());
                columns.push(if v.elements == 1 {
                    format!("{name}.{}", v.name)
                } else {
                    format!("{name}.{}[{}]", v.name, e + 1)
                });
            }
        }
        outputs.push(o);
    }

    Ok((columns, outputs))
}

impl Master {
    /// Every output of every component into `b.row`.
    pub(super) fn read_outputs(&mut self, t: f64, b: &mut Buffers) -> Result<(), CosimError> {
        for (c, inst) in self.instances.iter_mut().enumerate() {
            let o = &self.outputs[c];
            let err = component_error(&self.names[c], Some(t));
            if !o.real_vrs.is_empty() {
                b.reals.resize(o.real_elements, 0.0);
                inst.get_real(&o.real_vrs, &mut b.reals).map_err(err)?;
                for (col, v) in o.real_cols.iter().zip(&b.reals) {
                    b.row[*col] = *v;
                }
            }
            if !o.integer_vrs.is_empty() {
                b.ints.resize(o.integer_elements, 0);
                inst.get_integer(&o.integer_vrs, &mut b.ints).map_err(err)?;
                for (col, v) in o.integer_cols.iter().zip(&b.ints) {
                    // Exact up to 2^53; FMI 2.0 integers (i32) always are.
                    b.row[*col] = *v as f64;
                }
            }
            if !o.boolean_vrs.is_empty() {
                b.bools.resize(o.boolean_elements, false);
                inst.get_boolean(&o.boolean_vrs, &mut b.bools)
                    .map_err(err)?;
                for (col, v) in o.boolean_cols.iter().zip(&b.bools) {
                    b.row[*col] = f64::from(u8::from(*v));
                }
            }
        }
        Ok(())
    }
}
