//! Wall time per control period of the paper's law (4.1's gains and FTDO) on URDF arms of N = 2,
//! 5 and 7 joints, each its own nominal model and RK4 plant (one sub-step, 4.1's period), plus the
//! paper arm's URDF (N = 5). Not a test: timings depend on the machine.
//!
//!     cargo run --release -p exo_rapier --example cost_per_period

use exo_rigid::{ArmDescription, ArmFile, RigidBodyModel};
use exo_sim::{AnalyticPlant, ClosedLoopSetup, Scenario};

#[path = "../tests/common/chain.rs"]
mod chain_urdf;

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// 4.1 with every per-joint list cut or padded to N entries (0.1 rad initial offset on the new
/// joints, 0.5 N·m disturbance amplitude on each).
fn scenario<const N: usize>() -> Scenario<N> {
    let mut table: toml::Table = toml::from_str(&read(&repo(
        "models/scenarios/4.1-fixed-time-tracking.toml",
    )))
    .expect("4.1 is TOML");
    let resize = |v: &mut toml::Value, fill: f64| {
        if let toml::Value::Array(a) = v {
            a.resize(N, toml::Value::Float(fill));
        }
    };
    for (key, fill) in [
        ("q_rad", 0.1),
        ("qd_rad_per_s", 0.0),
        ("observer_w", 0.0),
        ("observer_z", 0.0),
    ] {
        resize(&mut table["initial_state"][key], fill);
    }
    resize(&mut table["disturbance"]["amplitude_nm"], 0.5);
    table.insert("duration_s".to_owned(), toml::Value::Float(2.0));
    Scenario::<N>::parse_table(table).expect("a valid scenario")
}

fn time<const N: usize>(label: &str, desc: &ArmDescription) {
    let sc = scenario::<N>();
    let model = RigidBodyModel::<N>::new(desc).expect("N joints");
    let plant: AnalyticPlant<RigidBodyModel<N>, N> = AnalyticPlant::new(
        model,
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    );
    let setup: ClosedLoopSetup<_, _, N> = sc.build_with_models(model, plant).expect("builds");
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let mut s = setup.clone();
        let started = std::time::Instant::now();
        let periods = s.run_unrecorded().expect("runs");
        best = best.min(started.elapsed().as_secs_f64() / periods as f64);
    }
    println!(
        "{label:<32} N = {N}: {:>7.0} ns per control period (best of 5 runs of 2 s)",
        best * 1e9
    );
}

fn main() {
    let options = ArmFile::from_toml_str(
        "urdf = \"chain.urdf\"\ngravity_m_s2 = [0.0, 0.0, -9.81]\n",
        "chain",
    )
    .expect("arm file");
    let chain = |n| {
        ArmDescription::from_urdf_str(&chain_urdf::chain_urdf(n), "chain.urdf", &options)
            .expect("chain URDF")
    };
    time::<2>("serial chain", &chain(2));
    time::<5>("serial chain", &chain(5));
    time::<7>("serial chain", &chain(7));
    let paper = read(&repo("models/arms/puma560-5dof-paper.toml"));
    let paper = ArmFile::from_toml_str(&paper, "paper").expect("arm file");
    let urdf = read(&repo("models/arms/puma560-5dof.urdf"));
    let puma = ArmDescription::from_urdf_str(&urdf, "puma", &paper).expect("puma");
    time::<5>("puma560-5dof (paper arm file)", &puma);
}
