//! `exofmu run` on URDF scenarios: the paper arm through the URDF path gives the rigid-body runs
//! of `RigidBodyModel<5>` built directly bit for bit, an arm of another joint count runs end to end
//! on both plants, and a per-joint list of the wrong length is refused by name.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use common::{exofmu, repo, stderr};
use exo_model::PaperConstants;
use exo_rigid::{ArmDescription, ArmFile, RigidBodyModel};
use exo_sim::{AnalyticPlant, Recording, Scenario};

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn arm_file() -> PathBuf {
    repo().join("models/arms/puma560-5dof-paper.toml")
}

/// The paper arm as `RigidBodyModel<5>`, read here without the CLI.
fn paper_arm() -> RigidBodyModel<5> {
    let options = ArmFile::from_toml_str(&read(&arm_file()), "paper arm").unwrap();
    let urdf = repo().join("models/arms").join(&options.urdf);
    let desc = ArmDescription::from_urdf_str(&read(&urdf), "urdf", &options).unwrap();
    RigidBodyModel::new(&desc).unwrap()
}

/// Section 4.1, shortened to `duration_s`, parsed as the paper's scenarios are.
fn paper_41(duration_s: f64) -> Scenario {
    let text = read(&repo().join("models/scenarios/4.1-fixed-time-tracking.toml"));
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    table.insert("duration_s".to_owned(), toml::Value::Float(duration_s));
    Scenario::from_table(table).unwrap()
}

/// Runs `exofmu run SCENARIO --plant PLANT` and returns the time series it wrote, as numbers.
fn run_cli(dir: &Path, scenario: &Path, id: &str, plant: &str) -> Vec<Vec<f64>> {
    let out = dir.join("out");
    let o = exofmu(&[
        "run",
        scenario.to_str().unwrap(),
        "--plant",
        plant,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = read(&out.join(id).join(plant).join("timeseries.csv"));
    let metrics = read(&out.join(id).join(plant).join("metrics.json"));
    assert!(metrics.contains("\"tracking\""), "{metrics}");
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// Every row's q, q̇ and τ against the recording, bit for bit (`{:e}` prints the shortest text
/// that parses back to the same f64).
fn assert_same_bits(rows: &[Vec<f64>], direct: &Recording) {
    assert_eq!(rows.len(), direct.samples.len());
    for (row, s) in rows.iter().zip(&direct.samples) {
        assert_eq!(row[0].to_bits(), s.t_s.to_bits());
        // Columns: t_s, then 5 per quantity: q (1..), qd (6..), ..., tau (31..).
        for (offset, v) in [(1, &s.q), (6, &s.qd), (31, &s.tau)] {
            for j in 0..5 {
                assert_eq!(
                    row[offset + j].to_bits(),
                    v[j].to_bits(),
                    "t = {}, column {}",
                    s.t_s,
                    offset + j
                );
            }
        }
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_paper_arm_through_the_urdf_path_is_the_rigid_body_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let base = repo().join("models/scenarios/urdf-puma560-4.1.toml");
    let scenario = write(
        dir.path(),
        "short.toml",
        &format!(
            "base = {:?}\nduration_s = 0.5\n",
            base.display().to_string()
        ),
    );
    let rows = run_cli(dir.path(), &scenario, "urdf-puma560-4.1", "rigid");

    let sc = paper_41(0.5);
    let rigid = paper_arm();
    let plant = AnalyticPlant::new(
        rigid,
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    );
    let direct = sc.build_with_models(rigid, plant).unwrap().run().unwrap();
    assert_same_bits(&rows, &direct);
}

/// The closed-form controller on the URDF plant is what `exofmu reproduce` runs on its rigid-body
/// plant (`plants.rs`: `build_with_plant` on `AnalyticPlant<RigidBodyModel<5>>`).
#[test]
fn the_closed_form_controller_on_the_urdf_plant_is_the_rigid_run_of_reproduce() {
    let dir = tempfile::tempdir().unwrap();
    let text = read(&repo().join("models/scenarios/4.1-fixed-time-tracking.toml"));
    let constants = repo().join("models/constants/paper.toml");
    let model = format!(
        "[model]\nnominal_constants = {:?}\nplant_arm_file = {:?}\n",
        constants.display().to_string(),
        arm_file().display().to_string()
    );
    let start = text.find("[model]").unwrap();
    let end = text.find("[initial_state]").unwrap();
    let edited = format!("{}{model}\n{}", &text[..start], &text[end..])
        .replace("duration_s = 10.0", "duration_s = 0.5");
    let scenario = write(dir.path(), "mixed.toml", &edited);
    let rows = run_cli(dir.path(), &scenario, "4.1", "rigid");

    let sc = paper_41(0.5);
    let k = PaperConstants::from_toml_str(&read(&constants)).unwrap();
    let plant = AnalyticPlant::new(
        paper_arm(),
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    );
    let direct = sc.build_with_plant(&k, plant).unwrap().run().unwrap();
    assert_same_bits(&rows, &direct);
}

/// A planar 2-link arm (two revolute joints about y, links 0.5 m and 0.4 m).
const TWO_LINK_URDF: &str = r#"<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0.25 0 0"/><mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.0"/>
      <inertia ixx="0.005" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="5"/>
  </joint>
</robot>
"#;

/// Section 4.1's law on the 2-link arm: every per-joint list has 2 entries.
fn two_link_scenario(dir: &Path, q_rad: &str) -> PathBuf {
    write(dir, "two_link.urdf", TWO_LINK_URDF);
    write(
        dir,
        "two_link.toml",
        "urdf = \"two_link.urdf\"\ngravity_m_s2 = [0.0, 0.0, -9.81]\n\
         [joints.shoulder]\narmature_kg_m2 = 0.1\n[joints.elbow]\narmature_kg_m2 = 0.05\n",
    );
    let text = read(&repo().join("models/scenarios/urdf-puma560-4.1.toml"));
    let table_end = text.find("[interaction]").unwrap();
    let scenario = format!(
        "id = \"two-link\"\ntitle = \"2-link\"\nduration_s = 1.5\n\
         [model]\nnominal_arm_file = \"two_link.toml\"\nplant_arm_file = \"two_link.toml\"\n\
         [initial_state]\nq_rad = {q_rad}\nqd_rad_per_s = [0.0, 0.0]\n\
         observer_w = [-0.8090169943749475, -0.30901699437494745]\nobserver_z = [0.0, 0.0]\n\
         [reference]\namplitude_rad = 1.0\nangular_frequency_rad_per_s = 1.0\n\
         phase_step_rad = 0.6283185307179586\n\
         [disturbance]\namplitude_nm = [0.5, 0.5]\nangular_frequency_rad_per_s = 1.0\n{}",
        &text[table_end..]
    );
    write(dir, "two_link_scenario.toml", &scenario)
}

#[test]
fn a_two_link_arm_runs_on_both_plants_and_tracks() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = two_link_scenario(dir.path(), "[0.1, 0.2]");
    for plant in ["rigid", "rapier"] {
        let rows = run_cli(dir.path(), &scenario, "two-link", plant);
        // t_s and 11 quantities of 2 joints.
        assert_eq!(rows[0].len(), 1 + 11 * 2);
        // e1 (columns 9, 10) ends inside the scenario's first band: the law tracks on 2 joints.
        let last = rows.last().unwrap();
        assert!(
            last[9].abs() < 1e-2 && last[10].abs() < 1e-2,
            "{plant}: {last:?}"
        );
        assert!(
            rows[0][9].abs() > 1e-2,
            "{plant}: the run starts off the reference"
        );
    }
}

#[test]
fn a_per_joint_list_of_the_wrong_length_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = two_link_scenario(dir.path(), "[0.1, 0.2, 0.3, 0.4, 0.5]");
    let o = exofmu(&["run", scenario.to_str().unwrap(), "--out", "unused"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("q_rad") && e.contains("has 5 entries, the arm has 2 joints"),
        "{e}"
    );
}
