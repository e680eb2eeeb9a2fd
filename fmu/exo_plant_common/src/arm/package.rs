//! What the packing command (`exofmu fmu arm-plant`) puts into the two archives besides the
//! binaries: for each of FMI 2.0 and 3.0 the modelDescription for the arm's N with the start
//! values of a scenario (or the table's) and `documentation/index.html` naming the arm, and in
//! both the same `resources/` (the manifest, the arm file, the URDF;
//! [`exo_arm_common::package`]). No I/O: the caller reads the files and writes the zips.

use exo_arm_common::package::{self, Archives, ArmFiles, Described, PackedArm, Source};
use exo_arm_common::{for_joints, ArmFmuError, Manifest};
use exo_sim::Scenario;
use fmi_export::description::escape;
use fmi_export::FmiVersion;

use super::{description, model_description, model_description_fmi3, table_for, KIND};
use super::{MANIFEST_FILE, MODEL_IDENTIFIER};
use crate::{parameters_of, Parameters, DEFAULT_STEP_S};

/// The plant of the scenario `name` as the FMU's parameters: its initial state, its load
/// (`[disturbance]`, `[interaction]`, the human intent = `[reference]`), its divergence bounds and
/// plant substeps. What the FMU cannot express is refused naming the key.
fn from_scenario<const N: usize>(
    name: &str,
    table: &toml::Table,
) -> Result<Parameters<N>, ArmFmuError> {
    let fail = |m: String| ArmFmuError::Parameter(format!("scenario {name}: {m}"));
    let sc = Scenario::<N>::parse_table(table.clone()).map_err(|e| {
        fail(format!(
            "{e} (the arm has {N} joints: every per-joint list needs {N} entries)"
        ))
    })?;
    if sc.disturbance.phase_rad.is_some() {
        return Err(fail(
            "`disturbance.phase_rad` is given: the plant FMU's disturbance is A_i sin(w_i t), without phases".into(),
        ));
    }
    let reference = &sc.reference;
    let phase_step_rad = reference.phase_step_rad().ok_or_else(|| {
        fail("`reference.phase_rad` is given: the plant FMU's human intent is o_i + A_i sin(w t + i phase_step_rad)".into())
    })?;
    let substeps = i32::try_from(sc.simulation.plant_substeps)
        .ok()
        .filter(|s| crate::check_substeps(*s).is_ok())
        .ok_or_else(|| {
            fail(format!(
                "`simulation.plant_substeps` = {}: the plant FMU's rk4_substeps must be from 1 to {}",
                sc.simulation.plant_substeps,
                crate::MAX_SUBSTEPS
            ))
        })?;
    let mut p = Parameters::<N>::start_values(table_for::<N>());
    p.q0 = sc.initial_state.q_rad;
    p.qd0 = sc.initial_state.qd_rad_per_s;
    p.disturbance_amplitude = sc.disturbance.amplitude_nm;
    p.disturbance_frequency = sc.disturbance.angular_frequency_rad_per_s.to_array();
    p.stiffness = sc.interaction.stiffness_nm_per_rad.to_array();
    p.damping = sc.interaction.damping_nm_s_per_rad.to_array();
    p.intent_amplitude = *reference.amplitude_rad();
    p.intent_frequency = reference.angular_frequency_rad_per_s();
    p.intent_phase_step = phase_step_rad;
    p.intent_offset = *reference.offset_rad();
    p.max_abs_q = sc.simulation.max_abs_q_rad;
    p.max_abs_qd = sc.simulation.max_abs_qd_rad_per_s;
    p.engine[0] = substeps;
    Ok(p)
}

/// Every entry of the two archives but the binaries: each version's modelDescription and
/// documentation, and the manifest, arm file and URDF in `resources/`
/// ([`exo_arm_common::package::entries`]). The arm and the start values are checked as the FMU
/// will check them at instantiation.
pub fn entries(files: &ArmFiles<'_>, source: &Source<'_>) -> Result<Archives, ArmFmuError> {
    package::entries(&KIND, files, |arm| {
        for_joints!(arm.description.dof(), N => described::<N>(arm, source),
            other => Err(arm.too_many_joints(&KIND, other)))
    })
}

/// The modelDescriptions, manifest and documentation for N joints.
fn described<const N: usize>(
    arm: &PackedArm,
    source: &Source<'_>,
) -> Result<Described, ArmFmuError> {
    let table = table_for::<N>();
    let p = match source {
        Source::Scenario { name, table } => from_scenario::<N>(name, table)?,
        Source::Defaults => Parameters::<N>::start_values(table),
    };
    let manifest = Manifest {
        joints: N,
        arm_file: arm.arm_file.clone(),
        start: parameters_of(table)
            .filter_map(|v| Some((v.name(), p.value(&v)?)))
            .collect(),
    };
    // The FMU's own reading of the manifest: what it will refuse is refused now.
    let read_back = super::resources::parameters::<N>(&manifest)?;
    if read_back != p {
        return Err(exo_arm_common::manifest::manifest_error(
            &KIND,
            "the start values do not survive the manifest (a value outside the FMU's rules)".into(),
        ));
    }
    let origin = match source {
        Source::Scenario { name, .. } => format!(
            "the scenario <code>{}</code> (<code>initial_state</code>, <code>[disturbance]</code>, <code>[interaction]</code>, <code>[reference]</code> as the human intent, <code>simulation.max_abs_q_rad</code>, <code>max_abs_qd_rad_per_s</code>, <code>plant_substeps</code>)",
            escape(name)
        ),
        Source::Defaults => "the variable table's defaults (scenario 4.1's load and bounds; q(0) = 0.1 i rad up to joint 5, 0.5 rad beyond)".to_owned(),
    };
    let starts = |v: &_| {
        p.value(v)
            .or_else(|| fmi_export::description::Variable::start(v))
    };
    let d = description::<N>();
    let page = |version| Page {
        arm,
        n: N,
        origin: &origin,
        version,
    };
    Ok(Described {
        fmi2: [
            model_description::<N>(&p),
            page(FmiVersion::Fmi2).html(&d.variable_rows_html_with_starts(&starts)),
        ],
        fmi3: [
            model_description_fmi3::<N>(&p),
            page(FmiVersion::Fmi3).html(&d.variable_rows_html3_with_starts(&starts)),
        ],
        manifest,
    })
}

/// `documentation/index.html`: the arm (robot name, N, joints, files), where the start values
/// come from, the timing, errors and the variables, for the FMI version of the archive.
struct Page<'a> {
    arm: &'a PackedArm,
    n: usize,
    origin: &'a str,
    version: FmiVersion,
}

impl Page<'_> {
    /// The page, with the variables' rows `rows`.
    fn html(&self, rows: &str) -> String {
        let (n, origin) = (self.n, self.origin);
        let robot = escape(&self.arm.description.name);
        let (version, instantiate, layout) = match self.version {
            FmiVersion::Fmi2 => ("FMI 2.0", "fmi2Instantiate", String::new()),
            FmiVersion::Fmi3 => (
                "FMI 3.0",
                "fmi3InstantiateCoSimulation",
                format!(" In this FMI 3.0 archive each joint vector is one Float64 array of {n} elements (<code>&lt;Dimension start=\"{n}\"/&gt;</code>; <code>q[i]</code> is element i of <code>q</code>), and the functions below are the fmi3 ones (fmi3DoStep, fmi3Error)."),
            ),
        };
        let about = format!(
            "<p>An {version} Co-Simulation FMU of the arm <code>{robot}</code>, {n} movable joints (fixed \
             joints merged), read at <code>{instantiate}</code> from the URDF \
             <code>resources/{urdf}</code> and the arm file <code>resources/{arm_file}</code> (gravity, \
             armature, reversed joints): its rigid-body model (CRBA for M(q), RNEA for the bias \
             torques) integrated with classical RK4, <code>rk4_substeps</code> steps per communication \
             step, as <code>exofmu run --plant rigid</code> steps it.</p>\n<ul>\n{joints}\n</ul>\n\
             <p>The load parameters are per joint (<code>k_s[i]</code>, <code>k_d[i]</code>, \
             <code>disturbance_frequency[i]</code>, <code>intent_amplitude[i]</code>, \
             <code>intent_offset[i]</code>). The start values come from {origin}; they are in \
             <code>resources/{MANIFEST_FILE}</code> too, which the binary reads. An arm file or URDF \
             that breaks a rule, an arm of another joint count than this modelDescription, or a \
             modelDescription that is not the one these resources give is refused at instantiation \
             with a message naming the file, link or joint and the rule ({instantiate} returns \
             NULL). The default step is {DEFAULT_STEP_S} s.{layout}</p>",
            joints = self.arm.joints_html(),
            arm_file = escape(&self.arm.arm_file),
            urdf = escape(&self.arm.urdf),
        );
        let title = format!("the arm <code>{robot}</code> ({n} joints) as a rigid-body plant");
        crate::documentation_page(MODEL_IDENTIFIER, &title, &about, "", rows)
    }
}
