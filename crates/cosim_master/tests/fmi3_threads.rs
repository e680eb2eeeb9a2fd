//! 100 threads, each running scenario 4.1's closed loop through the FMI 3.0 controller and
//! FMI 3.0 paper plant in its own master (its own unpacked FMUs, loaded libraries, instances):
//! every run equals the lone run bit for bit (no shared state inside the FMUs or the importer).
//!
//! Needs target/fmu/exo_controller-fmi3.fmu and exo_plant_paper-fmi3.fmu (`bash
//! fmu/<model>/build.sh`).

#![allow(clippy::unwrap_used)]

use std::path::Path;

use cosim_master::master;
use cosim_master::system::closed_loop;

const THREADS: usize = 100;

#[test]
fn a_hundred_fmi3_closed_loops_on_threads_equal_the_lone_run() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu");
    let spec = closed_loop(
        "exo_controller-fmi3.fmu",
        "exo_plant_paper-fmi3.fmu",
        1.25e-4,
        0.02,
    );
    let lone = master::simulate(&spec, &dir).unwrap();
    let bits = |t: &master::Trace| t.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let expected = bits(&lone);
    assert!(lone.values.iter().any(|v| *v != 0.0));
    let runs: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|_| s.spawn(|| master::simulate(&spec, &dir).map(|t| bits(&t))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, run) in runs.into_iter().enumerate() {
        assert_eq!(run.unwrap(), expected, "thread {i}");
    }
}
