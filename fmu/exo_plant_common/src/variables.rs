//! The variables the plant FMUs share, and the slot type of their tables.
//!
//! Value references 0..44 are the same in the paper's two 5-joint FMUs ([`COMMON`]); each FMU
//! appends its integrator's Integer parameters ([`Slot::Engine`]) with [`groups`]. The plant FMU
//! of any arm uses [`ARM_COMMON`], the same groups with the loads' one-number parameters given per
//! joint, for N joints.

use exo_model::N_JOINTS;
use fmi_export::description::{Group, Role, Table, Type, Variable};
use fmi_export::start_fn;

/// Where a variable's value lives in [`crate::PlantFmu`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// Commanded joint torque τ (input).
    Tau,
    /// Extra external disturbance τ_d (input), subtracted from τ and held over the step.
    TauD,
    /// Joint angle q (output).
    Q,
    /// Joint velocity q̇ (output).
    Qd,
    /// Joint acceleration q̈ at the current state under the current inputs (output).
    Qdd,
    /// q(0).
    Q0,
    /// q̇(0).
    Qd0,
    /// A_i of the internal disturbance A_i sin(ω t).
    DisturbanceAmplitude,
    /// ω of the internal disturbance.
    DisturbanceFrequency,
    /// k_s of τ_h.
    Stiffness,
    /// k_d of τ_h.
    Damping,
    /// The human intent x_d,i = A sin(ω t + i φ) + offset: A, ω, φ, offset (index 0..4).
    Intent(u8),
    /// |q_i| beyond this is divergence.
    MaxAbsQ,
    /// |q̇_i| beyond this is divergence.
    MaxAbsQd,
    /// The FMU's own Integer parameter `k` (its integrator's settings).
    Engine(u8),
}

/// Units the variables use (name, `BaseUnit` exponents).
pub const UNITS: [(&str, &str); 6] = [
    ("rad", r#"rad="1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("rad/s2", r#"s="-2" rad="1""#),
    ("N.m", r#"kg="1" m="2" s="-2""#),
    ("N.m/rad", r#"kg="1" m="2" s="-2" rad="-1""#),
    ("N.m.s/rad", r#"kg="1" m="2" s="-1" rad="-1""#),
];

fn zero(_: usize) -> f64 {
    0.0
}

/// q(0) of scenario 4.1 (rad); joints beyond the fifth (an arm's) start at joint 5's.
fn q0_start(joint: usize) -> f64 {
    [0.1, 0.2, 0.3, 0.4, 0.5][joint.clamp(1, N_JOINTS) - 1]
}

const fn real(
    name: &'static str,
    unit: Option<&'static str>,
    start: fn(usize) -> f64,
    slot: Slot,
    description: &'static str,
) -> Group<Slot> {
    Group::parameter(name, Type::Real, unit, start, slot, description)
}

/// Number of shared variable groups.
pub const N_COMMON: usize = 17;

/// The shared groups, in value-reference order; the defaults are scenario 4.1's plant.
pub const COMMON: [Group<Slot>; N_COMMON] = [
    Group::joints("tau", Role::Input, "N.m", Some(zero), Slot::Tau, "Commanded joint torque (held over the step)"),
    Group::joints("tau_d", Role::Input, "N.m", Some(zero), Slot::TauD,
        "Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)"),
    Group::joints("q", Role::Output, "rad", None, Slot::Q, "Joint angle"),
    Group::joints("qd", Role::Output, "rad/s", None, Slot::Qd, "Joint velocity"),
    Group::joints("qdd", Role::Output, "rad/s2", None, Slot::Qdd,
        "Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)"),
    Group::joints("q0", Role::Parameter, "rad", Some(q0_start), Slot::Q0, "Initial joint angle q(0)"),
    Group::joints("qd0", Role::Parameter, "rad/s", Some(zero), Slot::Qd0, "Initial joint velocity"),
    Group::joints("disturbance_amplitude", Role::Parameter, "N.m", Some(start_fn!(0.5)), Slot::DisturbanceAmplitude,
        "Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)"),
    real("disturbance_frequency", Some("rad/s"), start_fn!(1.0), Slot::DisturbanceFrequency,
        "Angular frequency w of the internal disturbance"),
    real("k_s", Some("N.m/rad"), start_fn!(50.0), Slot::Stiffness,
        "Stiffness of the human interaction torque tau_h = k_s (q - x_d) + k_d (qd - xd_d)"),
    real("k_d", Some("N.m.s/rad"), start_fn!(9.47), Slot::Damping, "Damping of the human interaction torque"),
    real("intent_amplitude", Some("rad"), start_fn!(1.0), Slot::Intent(0),
        "Human intent x_d,i = A sin(w t + i phi) + offset: amplitude A"),
    real("intent_frequency", Some("rad/s"), start_fn!(1.0), Slot::Intent(1), "Human intent: angular frequency w"),
    real("intent_phase_step", Some("rad"), start_fn!(std::f64::consts::PI / 5.0), Slot::Intent(2),
        "Human intent: phase phi added per joint"),
    real("intent_offset", Some("rad"), zero, Slot::Intent(3), "Human intent: constant offset"),
    real("max_abs_q", Some("rad"), start_fn!(100.0), Slot::MaxAbsQ,
        "Divergence bound: a step ending with |q_i| beyond it is an error (> 0)"),
    real("max_abs_qd", Some("rad/s"), start_fn!(1e4), Slot::MaxAbsQd,
        "Divergence bound: a step ending with |qd_i| beyond it is an error (> 0)"),
];

/// The groups of the plant FMU of any arm (`exo_arm_plant`): [`COMMON`] with the parameters that
/// `exo_sim`'s load takes one per joint (ω and the gains k_s, k_d; the intent's amplitude and
/// offset) as one variable per joint, `k_s[1]`..`k_s[N]`. The intent's ω and φ stay one number
/// (x_d,i = o_i + A_i sin(ω t + i φ)).
pub const ARM_COMMON: [Group<Slot>; N_COMMON] = {
    let mut out = COMMON;
    let mut i = 0;
    while i < N_COMMON {
        if matches!(
            out[i].slot,
            Slot::DisturbanceFrequency
                | Slot::Stiffness
                | Slot::Damping
                | Slot::Intent(0)
                | Slot::Intent(3)
        ) {
            out[i].per_joint = true;
        }
        i += 1;
    }
    out
};

/// `rk4_substeps`, the classical RK4 steps per communication step, as the Integer parameter
/// `slot` of an FMU whose plant is an `exo_sim::AnalyticPlant`.
pub const fn rk4_substeps(slot: Slot) -> Group<Slot> {
    Group::parameter(
        "rk4_substeps",
        Type::Integer,
        None,
        start_fn!(1.0),
        slot,
        "Classical RK4 steps per communication step (1 to 1000)",
    )
}

/// The shared groups followed by an FMU's own `engine` parameters (`T` = [`N_COMMON`] + `K`).
pub const fn groups<const K: usize, const T: usize>(engine: [Group<Slot>; K]) -> [Group<Slot>; T] {
    groups_on(COMMON, engine)
}

/// `common` ([`COMMON`] or [`ARM_COMMON`]) followed by `engine` (`T` = [`N_COMMON`] + `K`).
pub const fn groups_on<const K: usize, const T: usize>(
    common: [Group<Slot>; N_COMMON],
    engine: [Group<Slot>; K],
) -> [Group<Slot>; T] {
    assert!(N_COMMON + K == T, "T must be N_COMMON + K");
    let mut out = [common[0]; T];
    let mut i = 0;
    while i < T {
        out[i] = if i < N_COMMON {
            common[i]
        } else {
            engine[i - N_COMMON]
        };
        i += 1;
    }
    out
}

/// ModelStructure/Outputs: q and q̇ are states, with no direct feedthrough, so a master needs no
/// algebraic loop through the plant; q̈ depends on every `tau` and `tau_d` (M⁻¹ couples the joints)
/// of the N joints.
pub fn output_dependencies<const N: usize>(table: &Table<Slot>, v: &Variable<Slot>) -> Vec<usize> {
    match v.group.slot {
        Slot::Qdd => (0..N)
            .flat_map(|j| [Slot::Tau, Slot::TauD].map(|slot| table.index_of(&slot, j)))
            .flatten()
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect(),
        _ => Vec::new(),
    }
}

/// ModelStructure/InitialUnknowns: q(0) = `q0`, q̇(0) = `qd0`.
pub fn initial_dependencies(table: &Table<Slot>, v: &Variable<Slot>) -> Vec<usize> {
    let source = match v.group.slot {
        Slot::Q => Slot::Q0,
        Slot::Qd => Slot::Qd0,
        // q̈(0) depends on the inputs and on every parameter (state, load and integrator).
        Slot::Qdd => {
            return table
                .all()
                .filter(|u| matches!(u.group.role, Role::Input | Role::Parameter))
                .map(|u| u.index())
                .collect()
        }
        _ => return Vec::new(),
    };
    table.index_of(&source, v.joint).into_iter().collect()
}
