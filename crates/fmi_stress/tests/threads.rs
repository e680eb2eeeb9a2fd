//! 100 closed loops (controller FMU + paper plant FMU, 100 instances of each, every loop from its
//! own q(0)) on 100 threads at once: each trace is bit for bit the one the same loop gives alone
//! on the main thread. The FMUs keep no global state, so nothing may leak between instances.

use std::sync::Barrier;

use fmi_import::Fmu;
use fmi_stress::built_fmu;
use fmi_stress::closed_loop::{run, LoopSetup, Trace};

const LOOPS: usize = 100;
const STEPS: usize = 2000;

fn setup(k: usize) -> LoopSetup {
    LoopSetup {
        q0: std::array::from_fn(|j| 0.002 * k as f64 - 0.05 * j as f64),
        steps: STEPS,
        tau_max: None,
    }
}

fn open(name: &str) -> Fmu {
    let path = built_fmu(name);
    Fmu::from_file(&path)
        .unwrap_or_else(|e| panic!("{e} (build it with `bash fmu/{name}/build.sh`)"))
}

#[test]
fn hundred_loops_on_hundred_threads_equal_the_single_threaded_runs() {
    let (controller, plant) = (open("exo_controller"), open("exo_plant_paper"));
    let alone: Vec<Trace> = (0..LOOPS)
        .map(|k| {
            run(&controller, &plant, &format!("alone{k}"), &setup(k))
                .unwrap_or_else(|e| panic!("loop {k}: {e}"))
        })
        .collect();
    // Different starting points give different traces, so a mix-up between instances shows.
    assert_ne!(alone[0].bits(), alone[1].bits());
    let barrier = Barrier::new(LOOPS);
    let threaded: Vec<Trace> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..LOOPS)
            .map(|k| {
                let (controller, plant, barrier) = (&controller, &plant, &barrier);
                scope.spawn(move || {
                    // All instances exist at once and step concurrently.
                    barrier.wait();
                    run(controller, plant, &format!("thread{k}"), &setup(k))
                })
            })
            .collect();
        handles
            .into_iter()
            .enumerate()
            .map(|(k, h)| match h.join() {
                Ok(Ok(trace)) => trace,
                Ok(Err(e)) => panic!("thread {k}: {e}"),
                Err(_) => panic!("thread {k} panicked"),
            })
            .collect()
    });
    for (k, (a, b)) in alone.iter().zip(&threaded).enumerate() {
        assert_eq!(a.q.len(), STEPS * 5);
        if let Some(i) = a.bits().iter().zip(b.bits()).position(|(x, y)| *x != y) {
            panic!("loop {k}: the threaded run differs from the lone run at value {i}");
        }
    }
}
