//! Rigid-body dynamics timings (CRBA, RNEA, Coriolis matrix, all terms, an RK4 plant step) next to the
//! paper closed form. Run with `cargo bench -p exo_rigid --bench rigid`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::Criterion;
use exo_model::{ArmDynamics, ArmState, JointVector, PaperArm, PaperConstants};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Plant, PlantLoad};

fn repo(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let arm = ArmDescription::load(&repo("models/arms/puma560-5dof-paper.toml")).unwrap();
    let rigid = RigidBodyModel::<5>::new(&arm).unwrap();
    let paper = PaperArm::new(
        &PaperConstants::from_toml_str(
            &std::fs::read_to_string(repo("models/constants/paper.toml")).unwrap(),
        )
        .unwrap(),
    );
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let qd = JointVector::new(0.3, -0.2, 0.1, 0.05, 0.4);
    let qdd = JointVector::new(1.0, -0.5, 0.2, 0.3, -0.1);

    let mut g = c.benchmark_group("rigid_body");
    g.bench_function("mass_matrix_crba", |b| {
        b.iter(|| rigid.mass_matrix(black_box(&q)))
    });
    g.bench_function("inverse_dynamics_rnea", |b| {
        b.iter(|| rigid.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    g.bench_function("gravity", |b| b.iter(|| rigid.gravity(black_box(&q))));
    g.bench_function("coriolis_matrix", |b| {
        b.iter(|| rigid.coriolis_matrix(black_box(&q), black_box(&qd)))
    });
    g.bench_function("terms", |b| {
        b.iter(|| rigid.terms(black_box(&q), black_box(&qd)))
    });
    g.bench_function("paper_closed_form_terms", |b| {
        b.iter(|| paper.terms(black_box(&q), black_box(&qd)))
    });
    let tau = JointVector::new(1.0, -30.0, -3.0, 0.1, 0.2);
    let mut plant = AnalyticPlant::new(rigid, PlantLoad::none(), 1, ArmState { q, qd });
    g.bench_function("rk4_plant_step_1ms", |b| {
        b.iter(|| plant.step(black_box(&tau), 1e-3).unwrap())
    });
    g.finish();
    c.final_summary();
}
