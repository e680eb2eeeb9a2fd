//! The one variable table: it generates `modelDescription.xml` and drives get/set dispatch.
//!
//! Value references are positions in the table (vr = index − 1), so lookup is an array access.

use exo_model::N_JOINTS;

pub use fmi_export::description::{Role, Type};

/// A group of variables of this FMU (one scalar, or one per joint).
pub type Group = fmi_export::description::Group<Slot>;

/// One scalar variable of this FMU.
pub type Variable = fmi_export::description::Variable<Slot>;

/// Where a variable's value lives: one field of the FMU's instance data, of the variable's type
/// (a Real is stored as f64, an Integer as i32, a Boolean as bool), so a value is written to its
/// field directly, without a conversion or a positional index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// An f64 field (a joint vector, or one scalar).
    Real(RealField),
    /// An i32 field.
    Integer(IntegerField),
    /// A bool field.
    Boolean(BooleanField),
}

impl Slot {
    /// The FMI type of the field (the table's `ty` of the variable; a test checks they agree).
    pub const fn ty(self) -> Type {
        match self {
            Self::Real(_) => Type::Real,
            Self::Integer(_) => Type::Integer,
            Self::Boolean(_) => Type::Boolean,
        }
    }
}

/// The f64 fields: inputs, outputs (the controller's data) and Real parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RealField {
    /// Measured q.
    Q,
    /// Measured q̇.
    Qd,
    /// Reference x_d.
    QRef,
    /// Reference ẋ_d.
    QdRef,
    /// Reference ẍ_d.
    QddRef,
    /// τ.
    Tau,
    /// v_o.
    VO,
    /// s.
    S,
    /// s_o.
    SO,
    /// e1.
    E1,
    /// e2.
    E2,
    /// NTSMC a.
    A,
    /// NTSMC b.
    B,
    /// NTSMC η.
    Eta,
    /// NTSMC k1.
    K1,
    /// FTDO λ1.
    Lambda1,
    /// FTDO λ2.
    Lambda2,
    /// FTDO p.
    P,
    /// FTDO g.
    G,
    /// FTO kf1.
    Kf1,
    /// FTO kf2.
    Kf2,
    /// FTO kf3.
    Kf3,
    /// FTO kf4.
    Kf4,
    /// L, the bound on |ḋ| used to check g > 4L.
    DisturbanceRateBound,
    /// w(0).
    W0,
    /// z(0).
    Z0,
    /// |τ_i| ≤ `tau_max[i]`.
    TauMax,
    /// Φ of the boundary layer.
    BoundaryLayerWidth,
    /// k_a of the super-twisting term.
    SuperTwistingKSqrt,
    /// k_b of the super-twisting term.
    SuperTwistingKInt,
    /// ε of the smoothed φ.
    PhiEpsilon,
    /// δ of the observer's boundary layer.
    ObserverBoundaryLayer,
}

/// The i32 fields (Integer parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegerField {
    /// 0 none, 1 FTDO, 2 FTO.
    ObserverKind,
    /// 1 paper constants, 2 Armstrong constants.
    ConstantSet,
    /// NTSMC exponent m1.
    M1,
    /// NTSMC exponent n1.
    N1,
    /// NTSMC exponent m2.
    M2,
    /// NTSMC exponent n2.
    N2,
    /// NTSMC exponent m3.
    M3,
    /// NTSMC exponent n3.
    N3,
    /// The switching term: 0 k1 sgn(s) (paper), 1 boundary layer, 2 super-twisting, 3 implicit.
    Switching,
    /// The φ factor: 0 paper, 1 smoothed.
    PhiForm,
}

/// The bool fields (Boolean parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BooleanField {
    /// Switch to the internal sin(t + iπ/5) reference.
    UseInternalReference,
    /// Whether the torque limits apply.
    TorqueLimited,
}

use BooleanField as B;
use IntegerField as I;
use RealField as R;

const fn scalar(
    name: &'static str,
    ty: Type,
    unit: Option<&'static str>,
    start: fn(usize) -> f64,
    slot: Slot,
    description: &'static str,
) -> Group {
    Group::parameter(name, ty, unit, start, slot, description)
}

/// A tunable Real gain.
const fn gain(
    name: &'static str,
    unit: Option<&'static str>,
    start: fn(usize) -> f64,
    slot: Slot,
    description: &'static str,
) -> Group {
    Group {
        name,
        per_joint: false,
        ty: Type::Real,
        role: Role::Tunable,
        unit,
        start: Some(start),
        slot,
        description,
    }
}

const fn joints(
    name: &'static str,
    role: Role,
    unit: &'static str,
    start: Option<fn(usize) -> f64>,
    slot: Slot,
    description: &'static str,
) -> Group {
    Group::joints(name, role, unit, start, slot, description)
}

fn zero(_: usize) -> f64 {
    0.0
}

/// PUMA 560-class actuator limits (N·m), the numbers the project uses for a real arm.
fn puma_torque_limit(joint: usize) -> f64 {
    [97.6, 186.4, 89.4, 24.2, 20.1][joint.clamp(1, 5) - 1]
}

/// w(0) = e2(0) of section 4.1 with the arm at rest: −cos(iπ/5), so s_o(0) = 0.
fn w0_start(joint: usize) -> f64 {
    -(joint as f64 * std::f64::consts::PI / 5.0).cos()
}

use fmi_export::start_fn as constant;

/// Every variable of the FMU, in value-reference order.
pub const GROUPS: [Group; 44] = [
    joints("q", Role::Input, "rad", Some(zero), Slot::Real(R::Q), "Measured joint angle"),
    joints("qd", Role::Input, "rad/s", Some(zero), Slot::Real(R::Qd), "Measured joint velocity"),
    joints("q_ref", Role::Input, "rad", Some(zero), Slot::Real(R::QRef), "Reference angle x_d (ignored with use_internal_reference)"),
    joints("qd_ref", Role::Input, "rad/s", Some(zero), Slot::Real(R::QdRef), "Reference velocity (ignored with use_internal_reference)"),
    joints("qdd_ref", Role::Input, "rad/s2", Some(zero), Slot::Real(R::QddRef), "Reference acceleration (ignored with use_internal_reference)"),
    joints("tau", Role::Output, "N.m", None, Slot::Real(R::Tau), "Joint torque tau = M(q) u"),
    joints("v_o", Role::Output, "rad/s2", None, Slot::Real(R::VO), "Disturbance estimate v_o"),
    joints("s", Role::Output, "rad/s", None, Slot::Real(R::S), "Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)"),
    joints("s_o", Role::Output, "rad/s", None, Slot::Real(R::SO), "Observer sliding variable s_o = e2 - w"),
    joints("e1", Role::Output, "rad", None, Slot::Real(R::E1), "Position error q - x_d"),
    joints("e2", Role::Output, "rad/s", None, Slot::Real(R::E2), "Velocity error qd - xd_d"),
    scalar("use_internal_reference", Type::Boolean, None, constant!(0.0), Slot::Boolean(B::UseInternalReference),
        "Use the internal reference x_d,i = sin(t + i pi/5) instead of the q_ref, qd_ref, qdd_ref inputs"),
    scalar("observer_kind", Type::Integer, None, constant!(1.0), Slot::Integer(I::ObserverKind),
        "Disturbance observer: 0 none, 1 fixed-time (FTDO, eq 16), 2 finite-time (FTO, section 4.2)"),
    scalar("constant_set", Type::Integer, None, constant!(1.0), Slot::Integer(I::ConstantSet),
        "Nominal model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong"),
    scalar("m1", Type::Integer, None, constant!(5.0), Slot::Integer(I::M1), "NTSMC exponent m1 (positive odd)"),
    scalar("n1", Type::Integer, None, constant!(3.0), Slot::Integer(I::N1), "NTSMC exponent n1 (positive odd)"),
    scalar("m2", Type::Integer, None, constant!(7.0), Slot::Integer(I::M2), "NTSMC exponent m2 (positive odd)"),
    scalar("n2", Type::Integer, None, constant!(5.0), Slot::Integer(I::N2), "NTSMC exponent n2 (positive odd)"),
    scalar("m3", Type::Integer, None, constant!(9.0), Slot::Integer(I::M3), "NTSMC exponent m3 (positive odd)"),
    scalar("n3", Type::Integer, None, constant!(5.0), Slot::Integer(I::N3), "NTSMC exponent n3 (positive odd)"),
    gain(
        "a", None, constant!(20.0), Slot::Real(R::A), "Sliding-surface coefficient a (> 0)"),
    gain(
        "b", None, constant!(20.0), Slot::Real(R::B), "Sliding-surface coefficient b (> 0)"),
    gain(
        "eta", None, constant!(0.01), Slot::Real(R::Eta), "Width of the singularity-avoiding phi (> 0)"),
    gain(
        "k1", Some("rad/s2"), constant!(1.0), Slot::Real(R::K1), "Switching gain k1 (> 0)"),
    gain(
        "lambda1", None, constant!(20.0), Slot::Real(R::Lambda1), "FTDO gain lambda1 (> sqrt(2 g))"),
    gain(
        "lambda2", None, constant!(30.0), Slot::Real(R::Lambda2), "FTDO gain lambda2 (> 0)"),
    gain(
        "p", None, constant!(1.5), Slot::Real(R::P), "FTDO exponent p (> 1)"),
    gain(
        "g", None, constant!(20.0), Slot::Real(R::G), "FTDO integral gain g (> 4 L)"),
    gain(
        "kf1", None, constant!(60.0), Slot::Real(R::Kf1), "FTO gain kf1 (> 0)"),
    gain(
        "kf2", None, constant!(30.0), Slot::Real(R::Kf2), "FTO gain kf2 (> 0)"),
    gain(
        "kf3", None, constant!(40.0), Slot::Real(R::Kf3), "FTO gain kf3 (> 0)"),
    gain(
        "kf4", None, constant!(40.0), Slot::Real(R::Kf4), "FTO gain kf4 (> 0)"),
    scalar("disturbance_rate_bound", Type::Real, Some("rad/s3"), constant!(3.0), Slot::Real(R::DisturbanceRateBound),
        "Bound L on |d'| of the lumped disturbance; the FTDO needs g > 4 L"),
    Group { name: "w0", per_joint: true, ty: Type::Real, role: Role::Parameter, unit: Some("rad/s"), start: Some(w0_start), slot: Slot::Real(R::W0),
        description: "Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)" },
    Group { name: "z0", per_joint: true, ty: Type::Real, role: Role::Parameter, unit: Some("rad/s2"), start: Some(zero), slot: Slot::Real(R::Z0),
        description: "Initial observer integral state z(0)" },
    scalar("torque_limited", Type::Boolean, None, constant!(0.0), Slot::Boolean(B::TorqueLimited),
        "Clip tau to +-tau_max; the observer is then fed the applied (clipped) torque"),
    Group { name: "tau_max", per_joint: true, ty: Type::Real, role: Role::Parameter, unit: Some("N.m"), start: Some(puma_torque_limit), slot: Slot::Real(R::TauMax),
        description: "Torque limit of the joint (> 0; used when torque_limited)" },
    scalar("switching", Type::Integer, None, constant!(0.0), Slot::Integer(I::Switching),
        "Switching term of the law: 0 -k1 sgn(s) (paper), 1 boundary layer -k1 sat(s/Phi), 2 super-twisting -k_a |s|^(1/2) sgn(s) + nu, nu' = -k_b sgn(s), 3 implicit Euler -k1 Sgn(s(k+1)) with the observer's implicit step"),
    scalar("boundary_layer_width", Type::Real, None, constant!(0.1), Slot::Real(R::BoundaryLayerWidth),
        "Boundary-layer width Phi (> 0; used when switching = 1)"),
    scalar("super_twisting_k_sqrt", Type::Real, Some("rad/s2"), constant!(1.5), Slot::Real(R::SuperTwistingKSqrt),
        "Super-twisting gain k_a (> 0; used when switching = 2)"),
    scalar("super_twisting_k_int", Type::Real, Some("rad/s3"), constant!(1.1), Slot::Real(R::SuperTwistingKInt),
        "Super-twisting integral gain k_b (> 0; used when switching = 2)"),
    scalar("phi_form", Type::Integer, None, constant!(0.0), Slot::Integer(I::PhiForm),
        "phi(x)/x factor: 0 as eq (20) (paper), 1 smoothed x/(x^2 + epsilon^2)"),
    scalar("phi_epsilon", Type::Real, None, constant!(0.3), Slot::Real(R::PhiEpsilon),
        "epsilon of the smoothed phi (> 0; used when phi_form = 1)"),
    scalar("observer_boundary_layer", Type::Real, Some("rad/s"), constant!(0.0), Slot::Real(R::ObserverBoundaryLayer),
        "Boundary layer delta on the observer's s_o/|s_o| factors (0: the paper's observer; > 0: linear inside |s_o| < delta)"),
];

fmi_export::variable_table! {
    /// The variables in value-reference order.
    pub static TABLE: Slot = GROUPS, joints = N_JOINTS;
}

/// The groups of the controller FMU for an arm read from `resources/` (`exo_arm_controller`):
/// [`GROUPS`] without `use_internal_reference` (the paper's sin(t + iπ/5)) and `constant_set`
/// (the paper's closed form); the reference comes in through the inputs and the nominal model is
/// the arm.
pub const ARM_GROUPS: [Group; 42] = without(&GROUPS, ["use_internal_reference", "constant_set"]);

/// `groups` without the groups named in `skip`, in order (`K` = the length left).
const fn without<const K: usize, const S: usize>(groups: &[Group], skip: [&str; S]) -> [Group; K] {
    let mut out = [groups[0]; K];
    let (mut g, mut k) = (0, 0);
    while g < groups.len() {
        let mut skipped = false;
        let mut s = 0;
        while s < S {
            skipped |= const_str_eq(groups[g].name, skip[s]);
            s += 1;
        }
        if !skipped {
            out[k] = groups[g];
            k += 1;
        }
        g += 1;
    }
    assert!(
        k == K,
        "ARM_GROUPS' length differs from GROUPS without the skipped groups"
    );
    out
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

macro_rules! arm_tables {
    ($($name:ident = $n:literal),*) => {
        $(fmi_export::variable_table! {
            /// The arm controller's variables for this joint count.
            static $name: Slot = ARM_GROUPS, joints = $n;
        })*
        /// The arm controller's variable table for `joints` joints (1 to
        /// [`exo_model::MAX_JOINTS`]).
        pub fn arm_table(joints: usize) -> Option<&'static fmi_export::description::Table<Slot>> {
            match joints {
                $($n => Some(&$name),)*
                _ => None,
            }
        }
    };
}

/// [`arm_table`] for a joint count known at compile time (1 to [`exo_model::MAX_JOINTS`], checked
/// when the caller is compiled).
pub fn arm_table_for<const N: usize>() -> &'static fmi_export::description::Table<Slot> {
    const {
        assert!(
            N >= 1 && N <= exo_model::MAX_JOINTS,
            "1 to MAX_JOINTS joints"
        )
    };
    // The assertion above makes the fallback unreachable.
    arm_table(N).unwrap_or(&ARM1)
}

arm_tables!(
    ARM1 = 1,
    ARM2 = 2,
    ARM3 = 3,
    ARM4 = 4,
    ARM5 = 5,
    ARM6 = 6,
    ARM7 = 7
);

/// Number of scalar variables.
pub const N_VARIABLES: usize = fmi_export::description::count(&GROUPS, N_JOINTS);

/// The variable with value reference `vr`.
#[inline]
pub fn variable(vr: u32) -> Option<Variable> {
    TABLE.variable(vr)
}

/// Every variable in value-reference order.
pub fn all() -> impl Iterator<Item = Variable> {
    TABLE.all()
}
