//! Get and set: each variable's [`Slot`] names the field that holds it, in the variable's type,
//! and a run of consecutive value references (a joint vector) is looked up once and copied.
//!
//! This is the controller FMU's hot path through the C ABI (set q, q̇; get τ; at every period),
//! so the work per call is what the arguments need: one table lookup per run of a group, the
//! rules of that group checked once, a finiteness scan, and a copy.

use exo_control::ControllerData;
use exo_model::JointVectorN;
use fmi_export::description::Table;
use fmi_export::{run_vr, ModelState};

use crate::error::AccessError;
use crate::model::{Controller, Nominal};
use crate::parameters::{
    boolean_mut, elements, integer_mut, reals_mut, unknown, Inputs, Parameters,
};
use crate::variables::{RealField, Role, Slot, Type, Variable};

/// The variable `vr` if its slot is of the type `kind`, with that slot's field.
#[inline]
fn lookup<F>(
    table: &'static Table<Slot>,
    vr: u32,
    kind: Type,
    field: impl Fn(Slot) -> Option<F>,
) -> Result<(Variable, F), AccessError> {
    table
        .variable(vr)
        .and_then(|v| Some((v, field(v.group.slot)?)))
        .ok_or(AccessError::Unknown { kind, vr })
}

fn real_variable(
    table: &'static Table<Slot>,
    vr: u32,
) -> Result<(Variable, RealField), AccessError> {
    lookup(table, vr, Type::Real, |s| match s {
        Slot::Real(f) => Some(f),
        _ => None,
    })
}

/// The variable `k` elements after `v` in its group.
fn element(v: Variable, k: usize) -> Variable {
    Variable {
        joint: v.joint + k,
        vr: v.vr.saturating_add(u32::try_from(k).unwrap_or(u32::MAX)),
        ..v
    }
}

/// How many of `remaining` consecutive references from `v` stay in its group.
fn run_len<const N: usize>(v: Variable, remaining: usize) -> usize {
    let group_len = if v.group.per_joint { N } else { 1 };
    group_len.saturating_sub(v.joint).min(remaining)
}

/// How many values of `run` are finite before the first NaN or infinity.
#[inline]
fn finite_prefix(run: &[f64]) -> usize {
    if run.iter().all(|x| x.is_finite()) {
        run.len()
    } else {
        run.iter().position(|x| !x.is_finite()).unwrap_or(run.len())
    }
}

/// `dst = src` (equal lengths); a whole joint vector as one fixed-size move, which the compiler
/// inlines, where a slice copy of unknown length is a call to `memcpy`.
#[inline]
fn copy<const N: usize>(dst: &mut [f64], src: &[f64]) {
    match (
        <&mut [f64; N]>::try_from(&mut *dst),
        <&[f64; N]>::try_from(src),
    ) {
        (Ok(d), Ok(s)) => *d = *s,
        _ => {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = *s;
            }
        }
    }
}

#[cold]
fn non_finite(variable: Variable, value: f64) -> AccessError {
    AccessError::NonFinite { variable, value }
}

/// The storage of an output (the controller's data); `None` for inputs and parameters (not
/// inlined, as [`field_mut`]).
#[inline(never)]
fn output<const N: usize>(d: &ControllerData<N>, field: RealField) -> Option<&[f64]> {
    use RealField as R;
    Some(match field {
        R::Tau => d.tau.as_slice(),
        R::VO => d.v_o.as_slice(),
        R::S => d.s.as_slice(),
        R::SO => d.s_o.as_slice(),
        R::E1 => d.e1.as_slice(),
        R::E2 => d.e2.as_slice(),
        _ => return None,
    })
}

impl<K: Nominal<N>, const N: usize> Controller<K, N> {
    /// Reals `first_vr..` into `out`, a group at a time; outputs are computed first if stale.
    #[inline]
    pub(crate) fn read_reals(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), AccessError> {
        let mut k = 0;
        while k < out.len() {
            let (v, field) = real_variable(K::table(), run_vr(first_vr, k)?)?;
            let len = run_len::<N>(v, out.len() - k);
            let dst = &mut out[k..k + len];
            if v.group.role == Role::Output {
                self.evaluate()?;
                let src = output(&self.data, field).and_then(|s| s.get(v.joint..v.joint + len));
                copy::<N>(dst, src.ok_or_else(|| unknown(v))?);
            } else {
                let src = reals_mut(&mut self.parameters, &mut self.inputs, field, v)?;
                copy::<N>(dst, elements(src, v, len)?);
            }
            k += len;
        }
        Ok(())
    }

    /// Sets reals `first_vr..` to `values`, a group at a time. Up to the first refused value
    /// everything is set, as one value at a time would.
    #[inline]
    pub(crate) fn write_reals(
        &mut self,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), AccessError> {
        let mut k = 0;
        while k < values.len() {
            let (v, field) = real_variable(K::table(), run_vr(first_vr, k)?)?;
            let len = run_len::<N>(v, values.len() - k);
            let run = &values[k..k + len];
            if v.group.role == Role::Input {
                // The hot path (q, q̇ at every period). An input may be set in every state that
                // allows a Set, so the export layer's check has nothing to refuse.
                let finite = finite_prefix(run);
                if finite > 0 {
                    let dst = reals_mut(&mut self.parameters, &mut self.inputs, field, v)?;
                    copy::<N>(elements(dst, v, finite)?, &run[..finite]);
                    self.data.evaluated = false;
                }
                if let Some(&value) = run.get(finite) {
                    return Err(non_finite(element(v, finite), value));
                }
            } else {
                self.write_parameter_reals(state, v, field, run)?;
            }
            k += len;
        }
        Ok(())
    }

    /// [`Self::write_reals`] for a run of one parameter group (out of line: parameters are set
    /// once, before the run, or a tunable gain now and then).
    #[inline(never)]
    fn write_parameter_reals(
        &mut self,
        state: ModelState,
        v: Variable,
        field: RealField,
        run: &[f64],
    ) -> Result<(), AccessError> {
        v.check_settable(state)?;
        let finite = finite_prefix(run);
        let good = &run[..finite];
        if v.group.role == Role::Tunable && state == ModelState::STEP_COMPLETE {
            // Each new gain is validated before it takes effect.
            for (j, &x) in good.iter().enumerate() {
                let e = element(v, j);
                self.store(state, e, x, |p, i| {
                    elements(reals_mut(p, i, field, e)?, e, 1)?[0] = x;
                    Ok(())
                })?;
            }
        } else if let Some(&first) = good.first() {
            self.store(state, v, first, |p, i| {
                copy::<N>(elements(reals_mut(p, i, field, v)?, v, good.len())?, good);
                Ok(())
            })?;
        }
        match run.get(finite) {
            Some(&value) => Err(non_finite(element(v, finite), value)),
            None => Ok(()),
        }
    }

    /// Applies `write` (already checked against the table's rules) as the variable's role says.
    /// `value` is for the message only.
    fn store(
        &mut self,
        state: ModelState,
        v: Variable,
        value: f64,
        write: impl Fn(&mut Parameters<N>, &mut Inputs<N>) -> Result<(), AccessError>,
    ) -> Result<(), AccessError> {
        match v.group.role {
            Role::Tunable if state == ModelState::STEP_COMPLETE => {
                // Validate the new gain before it takes effect; the observer keeps its state.
                let mut candidate = self.parameters.clone();
                write(&mut candidate, &mut self.inputs)?;
                let controller =
                    Self::build(&self.kind, &candidate).map_err(|e| AccessError::Refused {
                        variable: v,
                        value,
                        reason: e.message,
                    })?;
                self.parameters = candidate;
                self.controller = Some(controller);
                self.data.evaluated = false;
            }
            Role::Parameter | Role::Tunable => {
                // Before stepping: takes effect when the controller is built; the observer restarts
                // from w0, z0.
                self.controller = None;
                write(&mut self.parameters, &mut self.inputs)?;
                self.data = ControllerData::new(
                    JointVectorN::<N>::from(self.parameters.w0),
                    JointVectorN::<N>::from(self.parameters.z0),
                );
            }
            Role::Input | Role::Output => {
                write(&mut self.parameters, &mut self.inputs)?;
                self.data.evaluated = false;
            }
        }
        Ok(())
    }

    pub(crate) fn read_integer(&mut self, vr: u32) -> Result<i32, AccessError> {
        let (_, field) = lookup(K::table(), vr, Type::Integer, |s| match s {
            Slot::Integer(f) => Some(f),
            _ => None,
        })?;
        Ok(*integer_mut(&mut self.parameters, field))
    }

    pub(crate) fn write_integer(
        &mut self,
        state: ModelState,
        vr: u32,
        value: i32,
    ) -> Result<(), AccessError> {
        let (v, field) = lookup(K::table(), vr, Type::Integer, |s| match s {
            Slot::Integer(f) => Some(f),
            _ => None,
        })?;
        v.check_settable(state)?;
        self.store(state, v, f64::from(value), |p, _| {
            *integer_mut(p, field) = value;
            Ok(())
        })
    }

    pub(crate) fn read_boolean(&mut self, vr: u32) -> Result<bool, AccessError> {
        let (_, field) = lookup(K::table(), vr, Type::Boolean, |s| match s {
            Slot::Boolean(f) => Some(f),
            _ => None,
        })?;
        Ok(*boolean_mut(&mut self.parameters, field))
    }

    pub(crate) fn write_boolean(
        &mut self,
        state: ModelState,
        vr: u32,
        value: bool,
    ) -> Result<(), AccessError> {
        let (v, field) = lookup(K::table(), vr, Type::Boolean, |s| match s {
            Slot::Boolean(f) => Some(f),
            _ => None,
        })?;
        v.check_settable(state)?;
        self.store(state, v, f64::from(u8::from(value)), |p, _| {
            *boolean_mut(p, field) = value;
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters::start_values;
    use crate::variables::{all, TABLE};
    use exo_model::N_JOINTS;

    /// Every variable's slot has the table's type, and its field holds exactly the group's
    /// elements, so a run never leaves its field.
    #[test]
    fn each_slot_is_a_field_of_the_variables_type_and_length() {
        let (mut p, mut i) = start_values::<N_JOINTS>(&TABLE).unwrap();
        let d = ControllerData::<N_JOINTS>::default();
        for v in all() {
            assert_eq!(v.group.slot.ty(), v.group.ty, "{}", v.name());
            let len = if v.group.per_joint { N_JOINTS } else { 1 };
            if let Slot::Real(f) = v.group.slot {
                let n = match v.group.role {
                    Role::Output => output(&d, f).map(<[f64]>::len),
                    _ => reals_mut(&mut p, &mut i, f, v).ok().map(|s| s.len()),
                };
                assert_eq!(n, Some(len), "{}", v.name());
                assert_eq!(
                    v.group.role == Role::Output,
                    reals_mut(&mut p, &mut i, f, v).is_err(),
                    "{}",
                    v.name()
                );
            }
        }
    }

    /// Distinct variables are distinct fields: writing one changes no other.
    #[test]
    fn slots_do_not_alias() {
        let (p0, i0) = start_values::<N_JOINTS>(&TABLE).unwrap();
        for v in all().filter(|v| v.group.role != Role::Output) {
            let (mut p, mut i) = (p0.clone(), i0);
            match v.group.slot {
                Slot::Real(f) => {
                    elements(reals_mut(&mut p, &mut i, f, v).unwrap(), v, 1).unwrap()[0] = 1e300
                }
                Slot::Integer(f) => *integer_mut(&mut p, f) = i32::MIN,
                Slot::Boolean(f) => {
                    let b = boolean_mut(&mut p, f);
                    *b = !*b;
                }
            }
            let changed = all()
                .filter(|w| w.group.role != Role::Output)
                .filter(|w| {
                    let (mut p1, mut i1, mut p2, mut i2) = (p.clone(), i, p0.clone(), i0);
                    match w.group.slot {
                        Slot::Real(f) => {
                            let a = reals_mut(&mut p1, &mut i1, f, *w).unwrap()[w.joint];
                            let b = reals_mut(&mut p2, &mut i2, f, *w).unwrap()[w.joint];
                            a.to_bits() != b.to_bits()
                        }
                        Slot::Integer(f) => *integer_mut(&mut p1, f) != *integer_mut(&mut p2, f),
                        Slot::Boolean(f) => *boolean_mut(&mut p1, f) != *boolean_mut(&mut p2, f),
                    }
                })
                .map(|w| w.name())
                .collect::<Vec<_>>();
            assert_eq!(changed, [v.name()]);
        }
    }
}
