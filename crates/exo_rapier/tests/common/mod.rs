//! Shared helpers: the two arm files, the bare (armature-free) variant, seeded randomness.

#![allow(dead_code, clippy::unwrap_used)]

use std::f64::consts::PI;
use std::path::PathBuf;

use exo_control::{SinusoidParameters, SinusoidReference};
use exo_model::{ArmState, JointVector};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{Plant, PlantLoad};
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

/// Control period of the PD loops (s).
pub const PD_DT_S: f64 = 1e-3;
/// Length of a PD run in control periods (5 s).
pub const PD_STEPS: usize = 5000;

/// PD + gravity compensation tracking a 0.5 rad sine: the plant-in-the-loop case of rapier.md.
pub struct Pd {
    pub model: RigidBodyModel<5>,
    pub kp: JointVector,
    pub kd: JointVector,
    pub reference: SinusoidReference,
}

impl Pd {
    /// Kp = 100·M_ii, Kd = 20·M_ii with M = M(0): ω_n ≈ 10 rad/s and ζ ≈ 1 on every joint, so the
    /// low-inertia wrist is as well damped as the shoulder (and stable at 1 kHz).
    pub fn new(desc: &ArmDescription) -> Self {
        let model = RigidBodyModel::<5>::new(desc).unwrap();
        let m = model.mass_matrix(&JointVector::zeros());
        Self {
            model,
            kp: JointVector::from_fn(|i, _| 100.0 * m[(i, i)]),
            kd: JointVector::from_fn(|i, _| 20.0 * m[(i, i)]),
            // q_ref,i = 0.5 sin(t + iπ/5): the paper's reference at half its amplitude.
            reference: SinusoidReference::new(SinusoidParameters {
                amplitude_rad: 0.5,
                ..SinusoidParameters::paper()
            }),
        }
    }

    /// τ = G(q) + Kp (q_ref − q) + Kd (q̇_ref − q̇).
    pub fn torque(&self, t_s: f64, s: &ArmState) -> JointVector {
        let r = self.reference.sample(t_s);
        self.model.gravity(&s.q)
            + self.kp.component_mul(&(r.q - s.q))
            + self.kd.component_mul(&(r.qd - s.qd))
    }
}

/// q at every sample t_k = k·dt, k = 0..=PD_STEPS, under the PD held over each period.
pub fn run_pd(plant: &mut impl Plant, pd: &Pd) -> Vec<JointVector> {
    let mut out = Vec::with_capacity(PD_STEPS + 1);
    out.push(plant.state().q);
    for _ in 0..PD_STEPS {
        let tau = pd.torque(plant.time_s(), &plant.state());
        plant.step(&tau, PD_DT_S).unwrap();
        out.push(plant.state().q);
    }
    out
}

/// max over samples and joints of |a − b|.
pub fn max_diff(a: &[JointVector], b: &[JointVector]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max)
}
