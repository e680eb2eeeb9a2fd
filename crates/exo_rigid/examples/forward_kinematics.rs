//! Forward kinematics of an arm file, the independent truth for the 3D viewer's browser test.
//!
//! `cargo run --release -p exo_rigid --example forward_kinematics -- ARM_FILE < q.txt`: one
//! configuration per input line (the joint angles, comma separated, rad); one JSON line out per
//! configuration: the world pose of every URDF link (`p` in m, `R` row-major), in link order.

use std::io::BufRead;

use exo_rigid::{ArmDescription, RigidBodyModel};
use nalgebra::SVector;

fn main() -> Result<(), String> {
    let arm_file = std::env::args()
        .nth(1)
        .ok_or("usage: forward_kinematics ARM_FILE < lines of comma-separated q")?;
    let arm = ArmDescription::load(arm_file.as_ref()).map_err(|e| e.to_string())?;
    let model = RigidBodyModel::<5>::new(&arm).map_err(|e| e.to_string())?;
    for (n, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("input line {}: {e}", n + 1))?;
        if values.len() != 5 {
            return Err(format!(
                "input line {}: expected 5 joint angles, found {}",
                n + 1,
                values.len()
            ));
        }
        let q = SVector::<f64, 5>::from_column_slice(&values);
        let poses = arm
            .link_poses(&model.body_poses(&q))
            .ok_or("one pose per body")?;
        let links: Vec<serde_json::Value> = arm
            .links
            .iter()
            .zip(&poses)
            .map(|(l, pose)| {
                let r = pose.rotation.to_rotation_matrix();
                let rows: Vec<f64> = (0..9).map(|k| r[(k / 3, k % 3)]).collect();
                serde_json::json!({
                    "link": l.link,
                    "p": pose.translation.vector.as_slice(),
                    "R": rows,
                })
            })
            .collect();
        println!("{}", serde_json::Value::Array(links));
    }
    Ok(())
}
