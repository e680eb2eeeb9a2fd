//! Shared helpers: the two arm files, the bare (armature-free) variant, seeded randomness.

#![allow(dead_code, clippy::unwrap_used)]

use std::f64::consts::PI;
use std::path::PathBuf;

use exo_model::{ArmState, JointVector};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::ArmDescription;
use exo_sim::PlantLoad;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The arm files the plant is checked on.
pub const ARM_FILES: [&str; 2] = [
    "models/arms/puma560-5dof-paper.toml",
    "models/arms/puma560-5dof-armstrong.toml",
];

pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

pub fn load(arm_file: &str) -> ArmDescription {
    ArmDescription::load(&repo(arm_file)).unwrap()
}

/// The same arm with every armature zeroed (the bare links).
pub fn bare(desc: &ArmDescription) -> ArmDescription {
    let mut d = desc.clone();
    for b in &mut d.bodies {
        b.armature = 0.0;
    }
    d
}

/// Every (name, description) variant: both arm files, with and without armature.
pub fn variants() -> Vec<(String, ArmDescription)> {
    let mut out = Vec::new();
    for file in ARM_FILES {
        let desc = load(file);
        let name = file.rsplit('/').next().unwrap().trim_end_matches(".toml");
        out.push((name.to_owned(), bare(&desc)));
        out.push((format!("{name}+arm"), desc));
    }
    out
}

/// The paper arm with joint 3 (elbow) made prismatic along its axis: exercises the force-pair path
/// and the prismatic coordinate, which the real arm does not use.
pub fn prismatic_variant() -> (String, ArmDescription) {
    let mut desc = load(ARM_FILES[0]);
    desc.bodies[2].kind = exo_rigid::JointKind::Prismatic;
    desc.bodies[2].armature = 2.0; // kg, reflected actuator mass
    ("paper, joint 3 prismatic".to_owned(), desc)
}

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

pub fn random_q(rng: &mut Pcg64) -> JointVector {
    JointVector::from_fn(|_, _| rng.random_range(-PI..PI))
}

pub fn random_vector(rng: &mut Pcg64, scale: f64) -> JointVector {
    JointVector::from_fn(|_, _| rng.random_range(-scale..scale))
}

pub fn arm(desc: &ArmDescription, iterations: usize, initial: ArmState) -> RapierArm {
    RapierArm::new(
        desc,
        RapierSettings {
            num_solver_iterations: iterations,
        },
        PlantLoad::none(),
        initial,
    )
    .unwrap()
}

/// max |a_ij − b_ij| / max |b_ij|.
pub fn relative_max<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (a - b).amax() / b.amax()
}
