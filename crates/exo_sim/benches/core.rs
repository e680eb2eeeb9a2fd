//! Hot-path timings: controller + observer step, model evaluation, plant step, and the real-time
//! factor of the 10-s section-4.1 scenario. Run with `cargo bench -p exo_sim --bench core`.

#![allow(missing_docs, clippy::unwrap_used)]

use exo_control::JointController;
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use exo_control::OddRoot;
use exo_model::{
    dense_forward_dynamics, forward_dynamics, ArmDynamics, ArmState, JointVector, PaperArm,
    PaperConstants,
};
use exo_sim::{ClosedLoopSetup, Plant, Scenario};

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn constants() -> PaperConstants {
    PaperConstants::from_toml_str(
        &std::fs::read_to_string(repo("models/constants/paper.toml")).unwrap(),
    )
    .unwrap()
}

fn setup(control_period_s: Option<f64>) -> ClosedLoopSetup {
    let mut scenario = Scenario::from_toml_str(
        &std::fs::read_to_string(repo("models/scenarios/4.1-fixed-time-tracking.toml")).unwrap(),
    )
    .unwrap();
    if let Some(t) = control_period_s {
        scenario.simulation.control_period_s = t;
    }
    let k = constants();
    scenario.build(&k, &k).unwrap()
}

fn run_without_recording(mut s: ClosedLoopSetup) -> usize {
    s.run_unrecorded().unwrap()
}

fn benches(c: &mut Criterion) {
    let arm = PaperArm::new(&constants());
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5);
    let qd = JointVector::new(0.3, -0.2, 0.1, 0.05, 0.4);
    let tau = JointVector::new(1.0, -30.0, -3.0, 0.1, 0.2);

    let mut g = c.benchmark_group("model");
    g.bench_function("mass_matrix", |b| b.iter(|| arm.mass_matrix(black_box(&q))));
    g.bench_function("velocity_torque", |b| {
        b.iter(|| arm.velocity_torque(black_box(&q), black_box(&qd)))
    });
    g.bench_function("gravity", |b| b.iter(|| arm.gravity(black_box(&q))));
    g.bench_function("terms (M, C q̇, G)", |b| {
        b.iter(|| arm.terms(black_box(&q), black_box(&qd)))
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| forward_dynamics(&arm, black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    g.bench_function("forward_dynamics, dense Cholesky", |b| {
        b.iter(|| {
            dense_forward_dynamics(&arm, black_box(&q), black_box(&qd), black_box(&tau)).unwrap()
        })
    });
    g.finish();

    // Independent roots of 8 magnitudes spread over 1e-12..1e2 (throughput, not latency).
    let bases: [f64; 8] = std::array::from_fn(|i| 10f64.powf(-12.0 + 2.0 * i as f64) * 1.37);
    let mut g = c.benchmark_group("odd roots, 8 per iteration");
    for den in [3, 5] {
        let root = OddRoot::new(den).unwrap();
        g.bench_function(format!("OddRoot::root, degree {den}"), |b| {
            b.iter(|| black_box(&bases).map(|x| root.root(x)))
        });
        let inv = 1.0 / den as f64;
        g.bench_function(format!("exp(ln x / {den})"), |b| {
            b.iter(|| black_box(&bases).map(|x| (x.ln() * inv).exp()))
        });
    }
    g.finish();

    let s = setup(None);
    let t = 0.37;
    let measured = ArmState {
        q: s.reference.sample(t).q + q * 1e-2,
        qd: s.reference.sample(t).qd + qd * 1e-2,
    };
    let reference = s.reference.sample(t);
    let mut data = s.data;
    c.bench_function("controller + observer step (FTDO + NTSMC)", |b| {
        b.iter(|| {
            s.controller
                .step(
                    &mut data,
                    black_box(&measured),
                    black_box(&reference),
                    exo_sim::PAPER_CONTROL_PERIOD_S,
                )
                .unwrap()
        })
    });
    c.bench_function("reference sample (5 joints)", |b| {
        b.iter(|| s.reference.sample(black_box(t)))
    });
    let mut plant = s.plant.clone();
    c.bench_function("plant step (1 RK4 step, loads included)", |b| {
        b.iter(|| {
            plant
                .step(black_box(&tau), exo_sim::PAPER_CONTROL_PERIOD_S)
                .unwrap()
        })
    });

    let mut g = c.benchmark_group("scenario 4.1, 10 s, no recording");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    let default_period = setup(None).settings.control_period_s;
    for period in [default_period, 1e-3] {
        g.bench_function(format!("T = {period:e} s"), |b| {
            b.iter(|| run_without_recording(setup(Some(period))))
        });
    }
    g.finish();
}

/// Median wall time of `runs` full 10-s runs, printed as a real-time factor.
fn real_time_factors() {
    let default_period = setup(None).settings.control_period_s;
    println!(
        "\nReal-time factor of the 10-s section-4.1 scenario (median of 9 runs, no recording):"
    );
    for period in [default_period, 1e-3] {
        let mut times: Vec<f64> = (0..9)
            .map(|_| {
                let s = setup(Some(period));
                let start = Instant::now();
                black_box(run_without_recording(s));
                start.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        let steps = (10.0 / period).round();
        println!(
            "  T = {period:e} s{}: {:.2} ms per run, {:.0} ns per control period, {:.0}x real time",
            if period == default_period {
                " (default)"
            } else {
                ""
            },
            median * 1e3,
            median / steps * 1e9,
            10.0 / median
        );
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    real_time_factors();
}
