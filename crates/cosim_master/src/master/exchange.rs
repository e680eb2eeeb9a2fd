//! Values in transit: one connection's get and set (FMI 3.0 array elements through their
//! cached arrays), and the exchange of a whole plan.

use super::links::{Arrays, Link};
use crate::instance::FmuInstance;
use crate::system::ValueType;
use crate::CosimError;

/// One value in transit from an output to an input.
#[derive(Debug, Clone, Copy)]
pub(super) enum Held {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

pub(super) fn component_error(
    name: &str,
    time_s: Option<f64>,
) -> impl Fn(fmi_import::Fmi2Error) -> CosimError + Copy + '_ {
    move |source| CosimError::Component {
        component: name.to_owned(),
        time_s,
        source: Box::new(source),
    }
}

pub(super) fn get(
    inst: &mut dyn FmuInstance,
    l: &Link,
    arrays: &mut Arrays,
) -> fmi_import::Result<Held> {
    if let (ValueType::Real, Some(e)) = (l.ty, l.from_element) {
        let whole = &mut arrays.scratch[..e.len];
        inst.get_real(&[l.from_vr], whole)?;
        return Ok(Held::Real(whole[e.index]));
    }
    Ok(match l.ty {
        ValueType::Real => {
            let mut v = [0.0];
            inst.get_real(&[l.from_vr], &mut v)?;
            Held::Real(v[0])
        }
        ValueType::Integer => {
            let mut v = [0];
            inst.get_integer(&[l.from_vr], &mut v)?;
            Held::Integer(v[0])
        }
        ValueType::Boolean => {
            let mut v = [false];
            inst.get_boolean(&[l.from_vr], &mut v)?;
            Held::Boolean(v[0])
        }
    })
}

pub(super) fn set(
    inst: &mut dyn FmuInstance,
    l: &Link,
    v: Held,
    arrays: &mut Arrays,
) -> fmi_import::Result<()> {
    if let (Held::Real(x), Some(e)) = (v, l.to_element) {
        let cached = &mut arrays.inputs[e.slot];
        cached[e.index] = x;
        return inst.set_real(&[l.to_vr], cached);
    }
    match v {
        Held::Real(x) => inst.set_real(&[l.to_vr], &[x]),
        Held::Integer(x) => inst.set_integer(&[l.to_vr], &[x]),
        Held::Boolean(x) => inst.set_boolean(&[l.to_vr], &[x]),
    }
    .map(|_| ())
}

/// Orders the connections: (1) those whose output depends on no connected input of its
/// Copies every planned connection, output → input, in plan order (each input is set before
/// any output that depends on it is read).
pub(super) fn exchange(
    instances: &mut [Box<dyn FmuInstance>],
    plan: &[Link],
    names: &[String],
    time_s: Option<f64>,
    arrays: &mut Arrays,
) -> Result<(), CosimError> {
    for l in plan {
        let v = get(instances[l.from].as_mut(), l, arrays)
            .map_err(component_error(&names[l.from], time_s))?;
        set(instances[l.to].as_mut(), l, v, arrays)
            .map_err(component_error(&names[l.to], time_s))?;
    }
    Ok(())
}
