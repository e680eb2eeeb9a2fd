//! Running a loaded scenario and everything computed from the recording.

use std::time::Instant;

use anyhow::{Context, Result};
use exo_control::FixedTimeBounds;
use exo_model::N_JOINTS;
use exo_sim::{ideal_torque_variation, ObserverConvergence, Recording, RunMetrics};
use serde::Serialize;

use crate::load::LoadedScenario;

/// A finished run.
pub struct RunOutcome {
    /// What was run.
    pub loaded: LoadedScenario,
    /// Every sample.
    pub recording: Recording,
    /// Metrics of the loop (its own observer included).
    pub metrics: RunMetrics,
    /// Convergence of each passive observer, by label.
    pub passive: Vec<PassiveMetrics>,
    /// The paper's bounds (FTDO scenarios).
    pub bounds: Option<FixedTimeBounds>,
    /// TV/s of the ideal smooth tracking torque over the second half (N·m/s).
    pub ideal_tau_variation_nm_per_s: [f64; N_JOINTS],
    /// Wall-clock time of the loop alone (s).
    pub loop_wall_time_s: f64,
}

/// Metrics of one passive observer.
#[derive(Debug, Clone, Serialize)]
pub struct PassiveMetrics {
    /// Its label.
    pub label: String,
    /// Convergence at the scenario's observer tolerance.
    pub convergence: ObserverConvergence,
    /// max over joints of |δ| at t = 0 (rad/s²).
    pub initial_error_max: f64,
    /// max over joints of |δ| at t = 0.1 s (rad/s²).
    pub error_at_0_1s_max: f64,
    /// max over joints of |δ| at t = 0.2 s (rad/s²).
    pub error_at_0_2s_max: f64,
}

/// Runs one scenario.
pub fn run(loaded: LoadedScenario) -> Result<RunOutcome> {
    let sc = &loaded.scenario;
    let context = || format!("scenario {} ({})", sc.id, loaded.path);
    let mut setup = sc
        .build(&loaded.plant_constants, &loaded.nominal_constants)
        .with_context(context)?;
    let started = Instant::now();
    let recording = setup.run().with_context(context)?;
    let loop_wall_time_s = started.elapsed().as_secs_f64();

    let metrics = RunMetrics::compute(
        &recording.samples,
        &sc.metrics.tracking_tolerances_rad,
        sc.metrics.observer_tolerance,
    );
    let times: Vec<f64> = recording.samples.iter().map(|s| s.t_s).collect();
    let error_at = |trace: &exo_sim::PassiveTrace, t: f64| {
        let k = times
            .partition_point(|&x| x < t - 1e-12)
            .min(times.len() - 1);
        (recording.samples[k].d - trace.v_o[k]).amax()
    };
    let passive = recording
        .passive
        .iter()
        .map(|trace| PassiveMetrics {
            label: trace.label.clone(),
            convergence: ObserverConvergence::compute(
                &times,
                |k| recording.samples[k].d - trace.v_o[k],
                sc.metrics.observer_tolerance,
            ),
            initial_error_max: error_at(trace, 0.0),
            error_at_0_1s_max: error_at(trace, 0.1),
            error_at_0_2s_max: error_at(trace, 0.2),
        })
        .collect();
    let ideal_tau_variation_nm_per_s = ideal_torque_variation(
        setup.plant.arm(),
        &sc.reference,
        &sc.disturbance,
        (0.5 * sc.duration_s, sc.duration_s),
        sc.simulation.control_period_s,
    );
    Ok(RunOutcome {
        bounds: setup.bounds,
        loaded,
        recording,
        metrics,
        passive,
        ideal_tau_variation_nm_per_s,
        loop_wall_time_s,
    })
}
