//! What the packing command (`exofmu fmu arm-plant`) puts into the archive besides the binary:
//! the modelDescription for the arm's N with the start values of a scenario (or the table's),
//! `documentation/index.html` naming the arm, and `resources/` (the manifest, the arm file, the
//! URDF). No I/O: the caller reads the files and writes the zip.

use crate::{parameters_of, Parameters, DEFAULT_STEP_S};
use exo_model::MAX_JOINTS;
use exo_rigid::{ArmDescription, ArmFile};
use exo_sim::Scenario;
use fmi_export::description::escape;
use fmi_export::package::Entry;

use super::manifest::{is_file_name, ArmPlantError, Manifest};
use super::{description, model_description, table_for, MANIFEST_FILE, MODEL_IDENTIFIER};

/// Where the plant's parameters come from.
pub enum Source<'a> {
    /// A scenario file (its name, for messages and the documentation, and its merged table).
    Scenario {
        /// As the user wrote it.
        name: &'a str,
        /// The scenario, `base` resolved.
        table: toml::Table,
    },
    /// The variable table's start values (scenario 4.1's load).
    Defaults,
}

/// The arm's files as the user gave them.
pub struct ArmFiles<'a> {
    /// The arm file's name (its last path component goes into `resources/`).
    pub arm_file_name: &'a str,
    /// Its text.
    pub arm_file_text: &'a str,
    /// The text of the URDF it names (which goes beside it into `resources/`).
    pub urdf_text: &'a str,
}

/// The plant of the scenario `name` as the FMU's parameters: its initial state, its load
/// (`[disturbance]`, `[interaction]`, the human intent = `[reference]`), its divergence bounds and
/// plant substeps. What the FMU cannot express is refused naming the key.
fn from_scenario<const N: usize>(
    name: &str,
    table: &toml::Table,
) -> Result<Parameters<N>, ArmPlantError> {
    let fail = |m: String| ArmPlantError::Parameter(format!("scenario {name}: {m}"));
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

fn text_entry(path: String, text: &str) -> Entry {
    Entry {
        path,
        bytes: text.as_bytes().to_vec(),
        mode: 0o644,
    }
}

/// Every entry of the archive but the binary: the modelDescription, the documentation, and the
/// manifest, arm file and URDF in `resources/`. The arm and the start values are checked as the
/// FMU will check them at instantiation.
pub fn entries(files: &ArmFiles<'_>, source: &Source<'_>) -> Result<Vec<Entry>, ArmPlantError> {
    let arm_file = std::path::Path::new(files.arm_file_name)
        .file_name()
        .and_then(|f| f.to_str())
        .unwrap_or(files.arm_file_name)
        .to_owned();
    let arm_error = |source| ArmPlantError::Arm {
        file: arm_file.clone(),
        source,
    };
    let options =
        ArmFile::from_toml_str(files.arm_file_text, files.arm_file_name).map_err(arm_error)?;
    let urdf = options.urdf.clone();
    if !is_file_name(&urdf) || urdf == MANIFEST_FILE || urdf == arm_file {
        return Err(ArmPlantError::Manifest(format!(
            "the arm file {} names the URDF `{urdf}`: to be packed it must be a file name beside the arm file (not {MANIFEST_FILE} or the arm file itself)",
            files.arm_file_name
        )));
    }
    let arm = ArmDescription::from_urdf_str(files.urdf_text, &urdf, &options).map_err(arm_error)?;
    let described = match arm.dof() {
        1 => described::<1>,
        2 => described::<2>,
        3 => described::<3>,
        4 => described::<4>,
        5 => described::<5>,
        6 => described::<6>,
        7 => described::<7>,
        other => {
            return Err(ArmPlantError::JointCount {
                file: arm_file,
                robot: arm.name.clone(),
                arm: other,
                declared: format!("the plant FMU takes 1 to {MAX_JOINTS}"),
            })
        }
    };
    let (xml, manifest, html) = described(&arm, &arm_file, &urdf, source)?;
    Ok(vec![
        text_entry("modelDescription.xml".into(), &xml),
        text_entry("documentation/index.html".into(), &html),
        text_entry(format!("resources/{MANIFEST_FILE}"), &manifest.to_toml()?),
        text_entry(format!("resources/{arm_file}"), files.arm_file_text),
        text_entry(format!("resources/{urdf}"), files.urdf_text),
    ])
}

/// The modelDescription, manifest and documentation for N joints.
fn described<const N: usize>(
    arm: &ArmDescription,
    arm_file: &str,
    urdf: &str,
    source: &Source<'_>,
) -> Result<(String, Manifest, String), ArmPlantError> {
    let table = table_for::<N>();
    let p = match source {
        Source::Scenario { name, table } => from_scenario::<N>(name, table)?,
        Source::Defaults => Parameters::<N>::start_values(table),
    };
    let manifest = Manifest {
        joints: N,
        arm_file: arm_file.to_owned(),
        start: parameters_of(table)
            .filter_map(|v| Some((v.name(), p.value(&v)?)))
            .collect(),
    };
    // The FMU's own reading of the manifest: what it will refuse is refused now.
    let read_back = manifest.parameters::<N>()?;
    if read_back != p {
        return Err(ArmPlantError::Manifest(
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
    let rows =
        description::<N>().variable_rows_html_with_starts(&|v| p.value(v).or_else(|| v.start()));
    let html = documentation(arm, N, arm_file, urdf, &origin, &rows);
    Ok((model_description::<N>(&p), manifest, html))
}

/// `documentation/index.html`: the arm (robot name, N, joints, files), where the start values
/// come from, the timing, errors and the variables.
fn documentation(
    arm: &ArmDescription,
    n: usize,
    arm_file: &str,
    urdf: &str,
    origin: &str,
    rows: &str,
) -> String {
    let robot = escape(&arm.name);
    let joints: Vec<String> = arm
        .joint_names()
        .enumerate()
        .map(|(i, j)| {
            format!(
                "<li><code>q[{}]</code>: joint <code>{}</code></li>",
                i + 1,
                escape(j)
            )
        })
        .collect();
    let about = format!(
        "<p>An FMI 2.0 Co-Simulation FMU of the arm <code>{robot}</code>, {n} movable joints (fixed \
         joints merged), read at <code>fmi2Instantiate</code> from the URDF \
         <code>resources/{urdf}</code> and the arm file <code>resources/{arm_file}</code> (gravity, \
         armature, reversed joints): its rigid-body model (CRBA for M(q), RNEA for the bias \
         torques) integrated with classical RK4, <code>rk4_substeps</code> steps per communication \
         step, as <code>exofmu run --plant rigid</code> steps it.</p>\n<ul>\n{}\n</ul>\n\
         <p>The load parameters are per joint (<code>k_s[i]</code>, <code>k_d[i]</code>, \
         <code>disturbance_frequency[i]</code>, <code>intent_amplitude[i]</code>, \
         <code>intent_offset[i]</code>). The start values come from {origin}; they are in \
         <code>resources/{MANIFEST_FILE}</code> too, which the binary reads. An arm file or URDF \
         that breaks a rule, an arm of another joint count than this modelDescription, or a \
         modelDescription that is not the one these resources give is refused at instantiation \
         with a message naming the file, link or joint and the rule (fmi2Instantiate returns \
         NULL). The default step is {DEFAULT_STEP_S} s.</p>",
        joints.join("\n"),
        arm_file = escape(arm_file),
        urdf = escape(urdf),
    );
    let title = format!("the arm <code>{robot}</code> ({n} joints) as a rigid-body plant");
    crate::documentation_page(MODEL_IDENTIFIER, &title, &about, "", rows)
}
