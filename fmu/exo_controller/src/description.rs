//! `modelDescription.xml` and `documentation/index.html`, generated from the variable table.
//!
//! The GUID is the SHA-256 of the description written with an empty GUID, so any change to the
//! variables, units or flags changes it, and a stale binary/XML pair is refused at instantiation.

use std::fmt::Write;

use fmi2_export::LOG_CATEGORIES;
use sha2::{Digest, Sha256};

use crate::variables::{all, Role, Slot, Type, Variable};
use crate::MODEL_IDENTIFIER;

/// Default communication step (s): the control period of section 4.1's converged run.
pub const DEFAULT_STEP_S: f64 = 1.25e-4;

const UNITS: [(&str, &str); 6] = [
    ("rad", r#"rad="1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("rad/s2", r#"s="-2" rad="1""#),
    ("rad/s3", r#"s="-3" rad="1""#),
    ("N.m", r#"kg="1" m="2" s="-2""#),
    ("s", r#"s="1""#),
];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Formats a start value the way the type wants it.
fn start_text(v: &Variable, value: f64) -> String {
    match v.group.ty {
        Type::Real => format!("{value:?}"),
        Type::Integer => format!("{}", value as i64),
        Type::Boolean => (if value != 0.0 { "true" } else { "false" }).to_owned(),
    }
}

/// 1-based indices of the inputs an output depends on.
fn dependencies(v: &Variable) -> Vec<usize> {
    let index = |slot: Slot, joint: usize| {
        all()
            .find(|x| x.group.slot == slot && x.joint == joint)
            .map(|x| x.vr as usize + 1)
    };
    let same_joint = |slots: &[Slot]| {
        slots
            .iter()
            .filter_map(|s| index(*s, v.joint))
            .collect::<Vec<_>>()
    };
    let every_joint = |slots: &[Slot]| {
        (0..exo_model::N_JOINTS)
            .flat_map(|j| slots.iter().filter_map(move |s| index(*s, j)))
            .collect::<Vec<_>>()
    };
    let mut deps = match v.group.slot {
        Slot::E1 => same_joint(&[Slot::Q, Slot::QRef]),
        Slot::E2 => same_joint(&[Slot::Qd, Slot::QdRef]),
        Slot::S => same_joint(&[Slot::Q, Slot::QRef, Slot::Qd, Slot::QdRef]),
        // ‖s_o‖ couples the joints.
        Slot::VO | Slot::SO => every_joint(&[Slot::Qd, Slot::QdRef]),
        // M(q) couples the joints.
        _ => every_joint(&[Slot::Q, Slot::Qd, Slot::QRef, Slot::QdRef, Slot::QddRef]),
    };
    deps.sort_unstable();
    deps
}

fn write_description(guid: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="Fixed-time disturbance observer (FTDO) and non-singular terminal sliding-mode fixed-time controller (NTSMC) for a 5-DOF upper-limb exoskeleton (Zhang et al. 2020)" author="exofmu" version="{}" generationTool="exofmu fmi2_export" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(w, "  <UnitDefinitions>");
    for (name, base) in UNITS {
        let _ = writeln!(
            w,
            r#"    <Unit name="{}"><BaseUnit {base}/></Unit>"#,
            escape(name)
        );
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    let _ = writeln!(w, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(
            w,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(description)
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="{DEFAULT_STEP_S:?}"/>"#
    );
    let _ = writeln!(w, "  <ModelVariables>");
    for v in all() {
        let g = v.group;
        let (causality, variability, initial) = match g.role {
            Role::Input => ("input", "continuous", ""),
            Role::Output => ("output", "continuous", r#" initial="calculated""#),
            Role::Parameter => ("parameter", "fixed", r#" initial="exact""#),
            Role::Tunable => ("parameter", "tunable", r#" initial="exact""#),
        };
        let variability = if g.ty == Type::Real {
            variability
        } else {
            "fixed"
        };
        let _ = writeln!(
            w,
            r#"    <!-- {} --><ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}">"#,
            v.vr + 1,
            v.name(),
            v.vr,
            escape(g.description)
        );
        let tag = match g.ty {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
        };
        let unit = g
            .unit
            .map(|u| format!(r#" unit="{}""#, escape(u)))
            .unwrap_or_default();
        let start = v
            .start()
            .map(|s| format!(r#" start="{}""#, start_text(&v, s)))
            .unwrap_or_default();
        let _ = writeln!(w, "      <{tag}{unit}{start}/>\n    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    for section in ["Outputs", "InitialUnknowns"] {
        let _ = writeln!(w, "    <{section}>");
        for v in all().filter(|v| v.group.role == Role::Output) {
            let deps = dependencies(&v);
            let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
            let kinds = vec!["dependent"; deps.len()].join(" ");
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}" dependenciesKind="{kinds}"/>"#,
                v.vr + 1,
                list.join(" ")
            );
        }
        let _ = writeln!(w, "    </{section}>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The GUID: `{` + the first 16 bytes of SHA-256(description with an empty GUID), as a UUID, `}`.
pub fn guid() -> String {
    let digest = Sha256::digest(write_description("").as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    write_description(&guid())
}

/// `documentation/index.html`: what the FMU does, its variables and an example.
pub fn documentation() -> String {
    let mut rows = String::new();
    for v in all() {
        let g = v.group;
        let role = match g.role {
            Role::Input => "input",
            Role::Output => "output",
            Role::Parameter => "parameter (fixed)",
            Role::Tunable => "parameter (tunable)",
        };
        let start = v.start().map(|s| start_text(&v, s)).unwrap_or_default();
        let _ = writeln!(
            rows,
            "<tr><td><code>{}</code></td><td>{}</td><td>{role}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            v.name(),
            v.vr,
            escape(g.unit.unwrap_or("")),
            start,
            escape(g.description)
        );
    }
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
<table border="1" cellspacing="0" cellpadding="3">
<tr><th>name</th><th>value reference</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
</body></html>
"#
    )
}
