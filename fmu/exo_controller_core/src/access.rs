//! Get and set: each variable's [`Slot`] names the field that holds it, in the variable's type,
//! and a run of consecutive value references (a joint vector) is looked up once and copied.
//!
//! This is the controller FMU's hot path through the C ABI (set q, q̇; get τ; at every period),
//! so the work per call is what the arguments need: one table lookup per run of a group, the
//! rules of that group checked once, a finiteness scan, and a copy.

use exo_control::ControllerData;
use exo_model::JointVectorN;
use fmi_export::description::Table;
use fmi_export::{run_vr, FmuError, ModelState};

use crate::model::{Controller, Inputs, Nominal, Parameters};
use crate::variables::{BooleanField, IntegerField, RealField, Role, Slot, Type, Variable};

/// A refused get or set, naming the variable and the rule.
#[derive(Debug, Clone, thiserror::Error)]
pub enum AccessError {
    /// No variable of this type has the value reference.
    #[error("unknown {kind:?} value reference {vr}")]
    Unknown {
        /// The type the host asked for.
        kind: Type,
        /// The host's value reference.
        vr: u32,
    },
    /// A NaN or an infinity: refused when set, so a NaN never reaches the law and no output is
    /// ever NaN.
    #[error("non-finite {} = {value}: `{}` must be finite", .variable.name(), .variable.name())]
    NonFinite {
        /// The variable.
        variable: Variable,
        /// The refused value.
        value: f64,
    },
    /// A variable computed by the FMU (an output) has no field the host may write.
    #[error("`{}` cannot be set", .variable.name())]
    ReadOnly {
        /// The variable.
        variable: Variable,
    },
    /// A tunable gain changed between steps that the controller's conditions refuse.
    #[error("`{}` = {value} refused: {reason}", .variable.name())]
    Refused {
        /// The variable.
        variable: Variable,
        /// The refused value.
        value: f64,
        /// The broken condition, naming the parameter.
        reason: String,
    },
    /// A rule of the export layer (an output or a fixed parameter set now) or a failed
    /// evaluation of the outputs.
    #[error(transparent)]
    Model(#[from] FmuError),
}

impl From<AccessError> for FmuError {
    fn from(e: AccessError) -> Self {
        match e {
            AccessError::Model(e) => e,
            other => FmuError::error(other.to_string()),
        }
    }
}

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

/// Elements `v.joint..v.joint + len` of a field (`Unknown` if the table and the field disagree,
/// which the tests rule out).
fn elements<T>(field: &mut [T], v: Variable, len: usize) -> Result<&mut [T], AccessError> {
    field
        .get_mut(v.joint..v.joint + len)
        .ok_or_else(|| unknown(v))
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

#[cold]
fn unknown(v: Variable) -> AccessError {
    AccessError::Unknown {
        kind: v.group.ty,
        vr: v.vr,
    }
}

/// The storage of a writable f64 field: an input or a parameter; outputs are `ReadOnly`.
#[inline]
fn reals_mut<'a, const N: usize>(
    p: &'a mut Parameters<N>,
    i: &'a mut Inputs<N>,
    field: RealField,
    v: Variable,
) -> Result<&'a mut [f64], AccessError> {
    match field_mut(p, i, field) {
        Some(s) => Ok(s),
        None => Err(read_only(v)),
    }
}

#[cold]
fn read_only(variable: Variable) -> AccessError {
    AccessError::ReadOnly { variable }
}

/// [`reals_mut`]'s match, `None` for an output. Not inlined: inlined into a loop, LLVM hoists
/// the address of every arm out of it and spills them (72 instructions per call before the
/// first value was set); called, the match is one jump, and the slice comes back in registers.
#[inline(never)]
fn field_mut<'a, const N: usize>(
    p: &'a mut Parameters<N>,
    i: &'a mut Inputs<N>,
    field: RealField,
) -> Option<&'a mut [f64]> {
    use std::slice::from_mut as one;
    use RealField as R;
    Some(match field {
        R::Q => i.measured.q.as_mut_slice(),
        R::Qd => i.measured.qd.as_mut_slice(),
        R::QRef => i.reference.q.as_mut_slice(),
        R::QdRef => i.reference.qd.as_mut_slice(),
        R::QddRef => i.reference.qdd.as_mut_slice(),
        R::A => one(&mut p.a),
        R::B => one(&mut p.b),
        R::Eta => one(&mut p.eta),
        R::K1 => one(&mut p.k1),
        R::Lambda1 => one(&mut p.lambda1),
        R::Lambda2 => one(&mut p.lambda2),
        R::P => one(&mut p.p),
        R::G => one(&mut p.g),
        R::Kf1 => one(&mut p.kf1),
        R::Kf2 => one(&mut p.kf2),
        R::Kf3 => one(&mut p.kf3),
        R::Kf4 => one(&mut p.kf4),
        R::DisturbanceRateBound => one(&mut p.disturbance_rate_bound),
        R::W0 => &mut p.w0,
        R::Z0 => &mut p.z0,
        R::TauMax => &mut p.tau_max,
        R::BoundaryLayerWidth => one(&mut p.boundary_layer_width),
        R::SuperTwistingKSqrt => one(&mut p.super_twisting_k_sqrt),
        R::SuperTwistingKInt => one(&mut p.super_twisting_k_int),
        R::PhiEpsilon => one(&mut p.phi_epsilon),
        R::ObserverBoundaryLayer => one(&mut p.observer_boundary_layer),
        R::Tau | R::VO | R::S | R::SO | R::E1 | R::E2 => return None,
    })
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

fn integer_mut<const N: usize>(p: &mut Parameters<N>, field: IntegerField) -> &mut i32 {
    use IntegerField as I;
    match field {
        I::ObserverKind => &mut p.observer_kind,
        I::ConstantSet => &mut p.constant_set,
        I::M1 => &mut p.m1,
        I::N1 => &mut p.n1,
        I::M2 => &mut p.m2,
        I::N2 => &mut p.n2,
        I::M3 => &mut p.m3,
        I::N3 => &mut p.n3,
        I::Switching => &mut p.switching,
        I::PhiForm => &mut p.phi_form,
    }
}

fn boolean_mut<const N: usize>(p: &mut Parameters<N>, field: BooleanField) -> &mut bool {
    match field {
        BooleanField::UseInternalReference => &mut p.use_internal_reference,
        BooleanField::TorqueLimited => &mut p.torque_limited,
    }
}

/// The parameters and inputs at the start values of `table` (the modelDescription's, so they
/// agree).
pub(crate) fn start_values<const N: usize>(
    table: &'static Table<Slot>,
) -> Result<(Parameters<N>, Inputs<N>), AccessError> {
    let mut p = Parameters {
        use_internal_reference: false,
        observer_kind: 0,
        constant_set: 0,
        m1: 0,
        n1: 0,
        m2: 0,
        n2: 0,
        m3: 0,
        n3: 0,
        a: 0.0,
        b: 0.0,
        eta: 0.0,
        k1: 0.0,
        lambda1: 0.0,
        lambda2: 0.0,
        p: 0.0,
        g: 0.0,
        kf1: 0.0,
        kf2: 0.0,
        kf3: 0.0,
        kf4: 0.0,
        disturbance_rate_bound: 0.0,
        w0: [0.0; N],
        z0: [0.0; N],
        torque_limited: false,
        tau_max: [0.0; N],
        switching: 0,
        phi_form: 0,
        boundary_layer_width: 0.0,
        super_twisting_k_sqrt: 0.0,
        super_twisting_k_int: 0.0,
        phi_epsilon: 0.0,
        observer_boundary_layer: 0.0,
    };
    let mut inputs = Inputs::default();
    for v in table.all() {
        let Some(start) = v.start() else { continue };
        put(&mut p, &mut inputs, v, start)?;
    }
    Ok((p, inputs))
}

/// Writes `value` into the field of `v` (an input or a parameter), as the XML writes a start
/// value: an f64, an Integer's an integer, a Boolean's 0 or 1.
pub(crate) fn put<const N: usize>(
    p: &mut Parameters<N>,
    inputs: &mut Inputs<N>,
    v: Variable,
    value: f64,
) -> Result<(), AccessError> {
    match v.group.slot {
        Slot::Real(f) => elements(reals_mut(p, inputs, f, v)?, v, 1)?[0] = value,
        Slot::Integer(f) => *integer_mut(p, f) = value as i32,
        Slot::Boolean(f) => *boolean_mut(p, f) = value != 0.0,
    }
    Ok(())
}

/// The value of the parameter or input `v` as the XML writes a start value (`None` for an
/// output).
pub(crate) fn value_of<const N: usize>(
    p: &mut Parameters<N>,
    inputs: &mut Inputs<N>,
    v: Variable,
) -> Option<f64> {
    Some(match v.group.slot {
        Slot::Real(f) => *reals_mut(p, inputs, f, v).ok()?.get(v.joint)?,
        Slot::Integer(f) => f64::from(*integer_mut(p, f)),
        Slot::Boolean(f) => f64::from(u8::from(*boolean_mut(p, f))),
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
