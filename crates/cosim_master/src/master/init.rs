//! Instantiation and initialization: every component instantiated, its start values set
//! (checked against its model description), initialization mode entered, one ordered exchange,
//! initialization mode left.

use fmi_import::{Causality, InstanceOptions};

use super::exchange::exchange;
use super::links::{causality_name, matches_type, Arrays, Link};
use super::LoadedFmu;
use crate::instance::FmuInstance;
use crate::system::{SystemSpec, Value};
use crate::CosimError;

/// The instances of `spec`'s components, initialized, with `plan` exchanged once inside
/// initialization mode.
pub(super) fn initialize(
    spec: &SystemSpec,
    fmus: &[LoadedFmu],
    plan: &[Link],
    names: &[String],
    arrays: &mut Arrays,
) -> Result<Vec<Box<dyn FmuInstance>>, CosimError> {
    let component_error = |c: usize, source| CosimError::Component {
        component: spec.components[c].name.clone(),
        time_s: None,
        source: Box::new(source),
    };
    let mut initializing = Vec::with_capacity(fmus.len());
    for (c, (comp, fmu)) in spec.components.iter().zip(fmus).enumerate() {
        let mut inst = fmu
            .instantiate(&comp.name, InstanceOptions::default())
            .map_err(|e| component_error(c, e))?;
        for s in &comp.start_values {
            let context = format!("start value {}.{}", comp.name, s.variable);
            let v = fmu
                .port(&s.variable)
                .ok_or_else(|| CosimError::UnknownVariable {
                    context: context.clone(),
                    component: comp.name.clone(),
                    fmu: comp.source.clone(),
                    variable: s.variable.clone(),
                })?;
            let variable = format!("{}.{}", comp.name, s.variable);
            if !matches!(v.causality, Causality::Parameter | Causality::Input) {
                return Err(CosimError::NotSettable {
                    variable,
                    causality: causality_name(v.causality).to_owned(),
                });
            }
            if !matches_type(s.value.value_type(), v.kind) {
                return Err(CosimError::TypeMismatch {
                    context,
                    variable,
                    expected: s.value.value_type().name().to_owned(),
                    found: v.type_name.to_owned(),
                });
            }
            if v.elements != 1 {
                return Err(CosimError::UnsupportedVariable {
                    component: comp.name.clone(),
                    variable: s.variable.clone(),
                    reason: "a start value sets a scalar, this is an array".into(),
                });
            }
            let vr = [v.value_reference];
            match s.value {
                Value::Real(x) => inst.set_real(&vr, &[x]),
                Value::Integer(x) => inst.set_integer(&vr, &[i64::from(x)]),
                Value::Boolean(x) => inst.set_boolean(&vr, &[x]),
            }
            .map_err(|e| component_error(c, e))?;
        }
        inst.enter_initialization(spec.start_s, Some(spec.stop_s))
            .map_err(|e| component_error(c, e))?;
        initializing.push(inst);
    }
    exchange(&mut initializing, plan, names, None, arrays)?;
    let mut instances = initializing;
    for (c, inst) in instances.iter_mut().enumerate() {
        inst.exit_initialization()
            .map_err(|e| component_error(c, e))?;
    }
    Ok(instances)
}
