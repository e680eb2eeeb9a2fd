//! Helpers the master's integration tests share.

// Each test binary uses some of them.
#![allow(dead_code, clippy::unwrap_used)]

use exo_model::ArmDynamics;
use exo_sim::{run_sampled_loop, ClosedLoopSetup, Plant, Recording, SampledController};

/// An error and its causes as `a: b: c` (each cause is its `source()`, not part of the message).
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(&format!(": {c}"));
        cause = c.source();
    }
    text
}

/// `controller` (an FMU) in exo_sim's sampled loop with the setup's plant, reference and timing,
/// every sample kept.
pub fn run_with<const N: usize, C, P, A>(
    controller: &mut C,
    setup: &mut ClosedLoopSetup<P, A, N>,
) -> Recording<N>
where
    C: SampledController<N>,
    P: Plant<N>,
    A: ArmDynamics<N>,
{
    run_sampled_loop(
        controller,
        setup.controller.nominal(),
        &mut setup.plant,
        &setup.reference,
        &setup.settings,
    )
    .unwrap()
}

/// The samples of `a` and `b` agree in q, q̇, τ, v_o, s, s_o bit for bit (`what` names the run
/// in a failure).
pub fn assert_same_run<const N: usize>(what: &str, a: &Recording<N>, b: &Recording<N>) {
    assert_eq!(a.samples.len(), b.samples.len(), "{what}: samples");
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(
            (x.q, x.qd, x.tau, x.v_o, x.s, x.s_o),
            (y.q, y.qd, y.tau, y.v_o, y.s, y.s_o),
            "{what}: t = {}",
            x.t_s
        );
    }
}
