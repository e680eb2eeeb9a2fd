//! The parameters and inputs of a controller instance, each variable in its own typed field,
//! and the one mapping from a variable ([`Slot`]) to its field: the start values, `put`,
//! `value_of`, and the storage that `access` reads and writes.

use exo_control::{ControllerConfig, ReferenceSample};
use exo_model::{ArmStateN, N_JOINTS};
use fmi_export::description::Table;
use fmi_export::FmuError;

use crate::error::AccessError;
use crate::variables::{BooleanField, IntegerField, RealField, Role, Slot, Variable};

/// Parameter values, one field per parameter (a [`crate::variables::Slot`] names its field),
/// in the FMU's types: Integer as i32, Boolean as bool. The names are the configuration's
/// ([`ControllerConfig`]); `config` maps them, with the enumerations' codes.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters<const N: usize = N_JOINTS> {
    pub(crate) use_internal_reference: bool,
    pub(crate) observer_kind: i32,
    pub(crate) constant_set: i32,
    pub(crate) m1: i32,
    pub(crate) n1: i32,
    pub(crate) m2: i32,
    pub(crate) n2: i32,
    pub(crate) m3: i32,
    pub(crate) n3: i32,
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) eta: f64,
    pub(crate) k1: f64,
    pub(crate) lambda1: f64,
    pub(crate) lambda2: f64,
    pub(crate) p: f64,
    pub(crate) g: f64,
    pub(crate) kf1: f64,
    pub(crate) kf2: f64,
    pub(crate) kf3: f64,
    pub(crate) kf4: f64,
    pub(crate) disturbance_rate_bound: f64,
    pub(crate) w0: [f64; N],
    pub(crate) z0: [f64; N],
    pub(crate) torque_limited: bool,
    pub(crate) tau_max: [f64; N],
    pub(crate) switching: i32,
    pub(crate) phi_form: i32,
    pub(crate) boundary_layer_width: f64,
    pub(crate) super_twisting_k_sqrt: f64,
    pub(crate) super_twisting_k_int: f64,
    pub(crate) phi_epsilon: f64,
    pub(crate) observer_boundary_layer: f64,
}

impl<const N: usize> Parameters<N> {
    /// The parameters of `table` that give the controller `config` with the observer starting
    /// at (`w0`, `z0`); what `config` leaves open (the gains of forms it does not use) keeps the
    /// table's start value. The inverse of the FMU's own mapping: `Controller::build` of the
    /// result builds `config`'s controller.
    pub fn from_config(
        table: &'static Table<Slot>,
        config: &ControllerConfig<N>,
        w0: [f64; N],
        z0: [f64; N],
    ) -> Result<Self, FmuError> {
        let (mut p, _) = start_values::<N>(table)?;
        let g = &config.gains;
        let int = |name: &str, value: i64| {
            i32::try_from(value).map_err(|_| {
                FmuError::error(format!(
                    "controller.{name} = {value} does not fit an fmi2Integer"
                ))
            })
        };
        (p.m1, p.n1, p.m2, p.n2) = (
            int("m1", g.m1)?,
            int("n1", g.n1)?,
            int("m2", g.m2)?,
            int("n2", g.n2)?,
        );
        (p.m3, p.n3) = (int("m3", g.m3)?, int("n3", g.n3)?);
        (p.a, p.b, p.eta, p.k1) = (g.a, g.b, g.eta, g.k1);
        let o = &config.observer;
        p.observer_kind = o.kind.code();
        if let Some(f) = o.fixed_time {
            (p.lambda1, p.lambda2, p.p, p.g) = (f.lambda1, f.lambda2, f.p, f.g);
        }
        if let Some(f) = o.finite_time {
            (p.kf1, p.kf2, p.kf3, p.kf4) = (f.kf1, f.kf2, f.kf3, f.kf4);
        }
        if let Some(l) = o.disturbance_rate_bound {
            p.disturbance_rate_bound = l;
        }
        if let Some(actuator) = &config.actuator {
            p.torque_limited = true;
            p.tau_max = actuator.torque_limits_nm;
        }
        let v = &config.variant;
        p.switching = v.switching.code();
        p.phi_form = v.phi.code();
        for (field, value) in [
            (&mut p.boundary_layer_width, v.boundary_layer_width),
            (&mut p.super_twisting_k_sqrt, v.super_twisting_k_sqrt),
            (&mut p.super_twisting_k_int, v.super_twisting_k_int),
            (&mut p.phi_epsilon, v.phi_epsilon),
            (&mut p.observer_boundary_layer, v.observer_boundary_layer),
        ] {
            if let Some(x) = value {
                *field = x;
            }
        }
        (p.w0, p.z0) = (w0, z0);
        Ok(p)
    }

    /// The start values of `table`'s variables.
    pub fn start_values(table: &'static Table<Slot>) -> Result<Self, FmuError> {
        Ok(start_values::<N>(table)?.0)
    }

    /// The value of the parameter `v` as the XML writes a start value; an input its
    /// table start value, an output none.
    pub fn value(&self, v: &Variable) -> Option<f64> {
        match v.group.role {
            Role::Output => None,
            Role::Input => v.start(),
            Role::Parameter | Role::Tunable => {
                value_of(&mut self.clone(), &mut Inputs::default(), *v)
            }
        }
    }

    /// Sets the parameter `v` to `value` (as the XML writes it); an input or output is refused.
    pub fn set(&mut self, v: &Variable, value: f64) -> Result<(), FmuError> {
        match v.group.role {
            Role::Parameter | Role::Tunable => Ok(put(self, &mut Inputs::default(), *v, value)?),
            Role::Input | Role::Output => Err(FmuError::error(format!(
                "`{}` is not a parameter",
                v.name()
            ))),
        }
    }
}

/// Input values, in the controller's types, so that an evaluation reads them in place.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Inputs<const N: usize = N_JOINTS> {
    /// q, q̇.
    pub(crate) measured: ArmStateN<N>,
    /// x_d, ẋ_d, ẍ_d (ignored with `use_internal_reference`).
    pub(crate) reference: ReferenceSample<N>,
}

/// Elements `v.joint..v.joint + len` of a field (`Unknown` if the table and the field disagree,
/// which the tests rule out).
pub(crate) fn elements<T>(
    field: &mut [T],
    v: Variable,
    len: usize,
) -> Result<&mut [T], AccessError> {
    field
        .get_mut(v.joint..v.joint + len)
        .ok_or_else(|| unknown(v))
}

#[cold]
pub(crate) fn unknown(v: Variable) -> AccessError {
    AccessError::Unknown {
        kind: v.group.ty,
        vr: v.vr,
    }
}

/// The storage of a writable f64 field: an input or a parameter; outputs are `ReadOnly`.
#[inline]
pub(crate) fn reals_mut<'a, const N: usize>(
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
pub(crate) fn read_only(variable: Variable) -> AccessError {
    AccessError::ReadOnly { variable }
}

/// [`reals_mut`]'s match, `None` for an output. Not inlined: inlined into a loop, LLVM hoists
/// the address of every arm out of it and spills them (72 instructions per call before the
/// first value was set); called, the match is one jump, and the slice comes back in registers.
#[inline(never)]
pub(crate) fn field_mut<'a, const N: usize>(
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

pub(crate) fn integer_mut<const N: usize>(p: &mut Parameters<N>, field: IntegerField) -> &mut i32 {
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

pub(crate) fn boolean_mut<const N: usize>(p: &mut Parameters<N>, field: BooleanField) -> &mut bool {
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
