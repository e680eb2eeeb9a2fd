//! What the packaging command (`exofmu fmu arm`) puts into the archives besides the binary: for
//! each of FMI 2.0 and FMI 3.0 the modelDescription for the arm's N and `documentation/index.html`
//! naming the arm, and in both the same `resources/` (the manifest, the arm file, the URDF). No
//! I/O: the caller reads the files and writes the zips.

use exo_arm_common::package::{self, Archives, ArmFiles, Described, PackedArm, Source};
use exo_arm_common::{for_joints, ArmFmuError, Manifest};
use exo_control::{ControllerConfig, LawKind, ObserverDiscretization};
use exo_controller_core::description::DEFAULT_STEP_S;
use exo_controller_core::variables::{arm_table_for, Role};
use exo_controller_core::Parameters;
use exo_rigid::ArmDescription;
use fmi_export::description::{escape, VARIABLE_TABLE_HEADER};
use fmi_export::FmiVersion;

use crate::description::{description, model_description, model_description_fmi3};
use crate::{KIND, MANIFEST_FILE, MODEL_IDENTIFIER};

/// The parameters of the N-joint FMU from `source`.
fn parameters<const N: usize>(source: &Source<'_>) -> Result<Parameters<N>, ArmFmuError> {
    let table = arm_table_for::<N>();
    let fail = |m: String| ArmFmuError::Parameter(m);
    match source {
        Source::Defaults => {
            let mut p = Parameters::<N>::start_values(table).map_err(|e| fail(e.message))?;
            for v in table.all().filter(|v| matches!(v.group.name, "w0" | "z0")) {
                p.set(&v, 0.0).map_err(|e| fail(e.message))?;
            }
            Ok(p)
        }
        Source::Scenario { name, table: t } => {
            let sc = exo_sim::Scenario::<N>::parse_table(t.clone()).map_err(|e| {
                fail(format!(
                    "scenario {name} (the arm has {N} joints: every per-joint list needs {N} entries): {e}"
                ))
            })?;
            check_controller(name, &sc.control)?;
            let init = &sc.initial_state;
            Parameters::from_config(table, &sc.control, init.observer_w, init.observer_z)
                .map_err(|e| fail(format!("scenario {name}: {}", e.message)))
        }
    }
}

/// The controller FMU implements the NTSMC, and its switching code selects the observer's
/// discretization: a scenario that asks otherwise would run another controller than natively.
fn check_controller<const N: usize>(
    name: &str,
    control: &ControllerConfig<N>,
) -> Result<(), ArmFmuError> {
    if control.law.kind != LawKind::Ntsmc {
        return Err(ArmFmuError::Parameter(format!(
            "scenario {name}: law.kind = {:?}: the controller FMU implements the NTSMC",
            control.law.kind
        )));
    }
    let v = &control.variant;
    let implied = ObserverDiscretization::implied_by(v.switching);
    if v.observer_discretization != implied {
        return Err(ArmFmuError::Parameter(format!(
            "scenario {name}: variant.observer_discretization = {:?} with variant.switching = {:?}: in the FMU the switching code selects the observer's discretization ({implied:?})",
            v.observer_discretization, v.switching
        )));
    }
    Ok(())
}

/// Every entry of the two archives but the binaries: each version's modelDescription and
/// documentation, and the manifest, arm file and URDF in `resources/`
/// ([`exo_arm_common::package::entries`]). The arm is checked as the FMU will read it.
pub fn entries(files: &ArmFiles<'_>, source: &Source<'_>) -> Result<Archives, ArmFmuError> {
    package::entries(&KIND, files, |arm| {
        for_joints!(arm.description.dof(), N => described::<N>(arm, source),
            other => Err(arm.too_many_joints(&KIND, other)))
    })
}

/// The modelDescriptions, manifest and documentation for N joints.
fn described<const N: usize>(
    packed: &PackedArm,
    source: &Source<'_>,
) -> Result<Described, ArmFmuError> {
    let (arm, arm_file, urdf) = (&packed.description, &packed.arm_file, &packed.urdf);
    let p = parameters::<N>(source)?;
    let table = arm_table_for::<N>();
    let start = table
        .all()
        .filter(|v| matches!(v.group.role, Role::Parameter | Role::Tunable))
        .filter_map(|v| Some((v.name(), p.value(&v)?)))
        .collect();
    let manifest = Manifest {
        joints: N,
        arm_file: arm_file.to_owned(),
        start,
    };
    let source_text = match source {
        Source::Scenario { name, .. } => format!("the scenario <code>{}</code> (its <code>[controller]</code>, <code>[variant]</code>, <code>[observer]</code>, <code>[actuator]</code> tables and <code>initial_state.observer_w</code>, <code>observer_z</code>)", escape(name)),
        Source::Defaults => "the defaults: Table 1 of the paper for the gains (L = 3, g = 20: check them against the arm, docs/own-arm.md), w(0) = z(0) = 0, no torque limits".to_owned(),
    };
    let starts = |v: &_| p.value(v);
    let d = description::<N>();
    let page = |version, rows: &str| {
        Page {
            arm,
            n: N,
            arm_file,
            urdf,
            joints: &packed.joints_html(),
            source: &source_text,
            version,
        }
        .html(rows)
    };
    let rows2 = d.variable_rows_html_with_starts(&starts);
    let rows3 = d.variable_rows_html3_with_starts(&starts);
    Ok(Described {
        fmi2: [model_description::<N>(&p), page(FmiVersion::Fmi2, &rows2)],
        fmi3: [
            model_description_fmi3::<N>(&p),
            page(FmiVersion::Fmi3, &rows3),
        ],
        manifest,
    })
}

/// `documentation/index.html`: the arm (robot name, N, joints, files), where the parameters come
/// from, the timing and the variables, for the FMI version of the archive.
struct Page<'a> {
    arm: &'a ArmDescription,
    n: usize,
    arm_file: &'a str,
    urdf: &'a str,
    /// The joints as list items ([`PackedArm::joints_html`]).
    joints: &'a str,
    source: &'a str,
    version: FmiVersion,
}

impl Page<'_> {
    /// The page: the arm, the parameters' source, the timing and the variables (`rows`).
    fn html(&self, rows: &str) -> String {
        let (arm, n, source) = (self.arm, self.n, self.source);
        let (version, instantiate, do_step, layout) = match self.version {
            FmiVersion::Fmi2 => ("FMI 2.0", "fmi2Instantiate", "fmi2DoStep", String::new()),
            FmiVersion::Fmi3 => (
                "FMI 3.0",
                "fmi3InstantiateCoSimulation",
                "fmi3DoStep",
                format!(" (each joint vector is one Float64 array of {n} elements, <code>&lt;Dimension start=\"{n}\"/&gt;</code>; <code>q[i]</code> is element i of <code>q</code>)"),
            ),
        };
        let robot = escape(&arm.name);
        let (arm_file, urdf) = (escape(self.arm_file), escape(self.urdf));
        let joints = self.joints;
        format!(
            r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{MODEL_IDENTIFIER}: {robot}</title></head>
<body>
<h1>{MODEL_IDENTIFIER}: fixed-time controller for the arm <code>{robot}</code>, {n} joints</h1>
<p>An {version} Co-Simulation FMU of the controller of Zhang, Yang, Wang and Sun (Control Theory &amp;
Applications 37(1), 2020): the fixed-time disturbance observer (FTDO, eqs 13-16) or the finite-time
observer of section 4.2, feeding the non-singular terminal sliding-mode controller (eqs 19-21),
tau = M(q) u, with the rigid-body model of the arm below as the nominal model.</p>
<h2>The arm</h2>
<p>URDF robot <code>{robot}</code> (<code>resources/{urdf}</code>) with the arm file
<code>resources/{arm_file}</code> (gravity, armature, reversed joints), {n} movable joints (fixed
joints merged), read at <code>{instantiate}</code>{layout}:</p>
<ul>
{joints}
</ul>
<p>The parameters' start values come from {source}; they are in
<code>resources/{MANIFEST_FILE}</code> too, which the binary reads. An arm file or URDF that breaks
a rule, an arm of another joint count than this modelDescription, or a modelDescription that is not
the one these resources give is refused at instantiation with a message naming the file, link or
joint and the rule ({instantiate} returns NULL).</p>
<h2>Timing</h2>
<p>At each communication point the host sets the measured <code>q</code>, <code>qd</code> and the
reference <code>q_ref</code>, <code>qd_ref</code>, <code>qdd_ref</code>, and reads <code>tau</code>
(direct feedthrough). <code>{do_step}(t, h)</code> advances the observer by one explicit Euler step
of <code>h</code>: the communication step is the control period. The default step is
{DEFAULT_STEP_S} s.</p>
<h2>Variables</h2>
{VARIABLE_TABLE_HEADER}
{rows}</table>
</body></html>
"#
        )
    }
}
