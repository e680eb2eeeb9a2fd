//! `modelDescription.xml` and `documentation/index.html`, generated from the variable table.
//!
//! The GUID is the SHA-256 of the description written with an empty GUID, so any change to the
//! variables, units or flags changes it, and a stale binary/XML pair is refused at instantiation.

use fmi_export::description::{ModelDescription, Table, VARIABLE_TABLE_HEADER};

use crate::variables::{RealField as R, Slot, Variable, TABLE};
use crate::MODEL_IDENTIFIER;

/// Default communication step (s): the control period of section 4.1's converged run.
pub const DEFAULT_STEP_S: f64 = 1.25e-4;

/// The units the variables use, with their base units.
pub const UNITS: [(&str, &str); 6] = [
    ("rad", r#"rad="1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("rad/s2", r#"s="-2" rad="1""#),
    ("rad/s3", r#"s="-3" rad="1""#),
    ("N.m", r#"kg="1" m="2" s="-2""#),
    ("s", r#"s="1""#),
];

/// 1-based indices of the inputs an output depends on.
fn dependencies(v: &Variable) -> Vec<usize> {
    dependencies_in(&TABLE, exo_model::N_JOINTS, v)
}

/// 1-based indices of the inputs of `table` (with `joints` joints) that the output `v` depends on.
pub fn dependencies_in(table: &Table<Slot>, joints: usize, v: &Variable) -> Vec<usize> {
    let index = |field: R, joint: usize| table.index_of(&Slot::Real(field), joint);
    let same_joint = |slots: &[R]| {
        slots
            .iter()
            .filter_map(|s| index(*s, v.joint))
            .collect::<Vec<_>>()
    };
    let every_joint = |slots: &[R]| {
        (0..joints)
            .flat_map(|j| slots.iter().filter_map(move |s| index(*s, j)))
            .collect::<Vec<_>>()
    };
    let mut deps = match v.group.slot {
        Slot::Real(R::E1) => same_joint(&[R::Q, R::QRef]),
        Slot::Real(R::E2) => same_joint(&[R::Qd, R::QdRef]),
        Slot::Real(R::S) => same_joint(&[R::Q, R::QRef, R::Qd, R::QdRef]),
        // ‖s_o‖ couples the joints.
        Slot::Real(R::VO | R::SO) => every_joint(&[R::Qd, R::QdRef]),
        // M(q) couples the joints.
        _ => every_joint(&[R::Q, R::Qd, R::QRef, R::QdRef, R::QddRef]),
    };
    deps.sort_unstable();
    deps
}

/// The description: the variable table, units and what the outputs depend on.
pub static DESCRIPTION: ModelDescription<Slot> = ModelDescription {
    model_identifier: MODEL_IDENTIFIER,
    description: "Fixed-time disturbance observer (FTDO) and non-singular terminal sliding-mode fixed-time controller (NTSMC) for a 5-DOF upper-limb exoskeleton (Zhang et al. 2020)",
    version: env!("CARGO_PKG_VERSION"),
    units: &UNITS,
    default_experiment: [0.0, 10.0, DEFAULT_STEP_S],
    table: &TABLE,
    output_dependencies: dependencies,
    initial_dependencies: dependencies,
};

/// The GUID: `{` + the first 16 bytes of SHA-256(description with an empty GUID), as a UUID, `}`.
pub fn guid() -> String {
    DESCRIPTION.guid()
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    DESCRIPTION.xml()
}

/// The complete FMI 3.0 `modelDescription.xml` (the joint vectors as arrays).
pub fn model_description_fmi3() -> String {
    DESCRIPTION.xml3()
}

/// `documentation/index.html`: what the FMU does, its variables and an example.
pub fn documentation() -> String {
    let rows = DESCRIPTION.variable_rows_html();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{MODEL_IDENTIFIER}</title></head>
<body>
<h1>{MODEL_IDENTIFIER}: fixed-time controller for a 5-DOF upper-limb exoskeleton</h1>
<p>An FMI 2.0 Co-Simulation FMU of the controller of Zhang, Yang, Wang and Sun (Control Theory &amp;
Applications 37(1), 2020): a fixed-time disturbance observer (FTDO, eqs 13-16) or the finite-time
observer of section 4.2, feeding a non-singular terminal sliding-mode fixed-time controller (eqs 19-21),
tau = M(q) u with the paper's corrected closed-form model as the nominal model.</p>
<h2>Timing</h2>
<p>At each communication point the host sets the measured <code>q</code>, <code>qd</code> (and the
reference inputs, unless <code>use_internal_reference</code> is true) and reads <code>tau</code>: the
outputs depend directly on the inputs (declared in ModelStructure). <code>fmi2DoStep(t, h)</code> then
advances the observer by one explicit Euler step of length <code>h</code>, the step the host gives:
the FMU has no internal period, so any h &gt; 0 is accepted and the communication step is the control
period (zero-order hold on tau). The default step is {DEFAULT_STEP_S} s.</p>
<h2>Errors</h2>
<p>Gains are checked with the paper's conditions at <code>fmi2ExitInitializationMode</code>; a
violation is fmi2Error with a message naming the parameter. NaN or infinite inputs are fmi2Error with a
message; a torque is never NaN. The real gains are tunable: a new value between steps is validated
first and refused with fmi2Error if it breaks a condition; the observer state is kept. The exponents,
the observer kind, the constant set and the initial observer state are fixed.</p>
<h2>Example (fmpy)</h2>
<pre>from fmpy import simulate_fmu
res = simulate_fmu("{MODEL_IDENTIFIER}.fmu", stop_time=1.0, output_interval={DEFAULT_STEP_S},
                   start_values={{"use_internal_reference": True}}, output=["tau[1]", "tau[2]"])</pre>
<h2>Variables</h2>
{VARIABLE_TABLE_HEADER}
{rows}</table>
</body></html>
"#
    )
}
