//! Figures of one run, named after the paper's figures they correspond to.

use std::path::{Path, PathBuf};

use anyhow::Result;
use exo_model::{JointVector, N_JOINTS};
use exo_sim::Sample;

use crate::plots::{draw, Panel, Series};
use crate::run::RunOutcome;

fn series(
    label: impl Into<String>,
    samples: &[Sample],
    t_max: f64,
    y: impl Fn(usize, &Sample) -> f64,
) -> Series {
    Series {
        label: label.into(),
        points: samples
            .iter()
            .enumerate()
            .take_while(|(_, s)| s.t_s <= t_max + 1e-12)
            .map(|(k, s)| (s.t_s, y(k, s)))
            .collect(),
        dashed: false,
    }
}

fn per_joint(
    samples: &[Sample],
    t_max: f64,
    name: &str,
    f: impl Fn(usize, &Sample) -> JointVector,
) -> Vec<Series> {
    (0..N_JOINTS)
        .map(|i| {
            series(format!("{name}{}", i + 1), samples, t_max, |k, s| {
                f(k, s)[i]
            })
        })
        .collect()
}

fn panel(title: impl Into<String>, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        series,
    }
}

/// Writes the figures of a section-4.1-type run (tracking, torque, observer and tracking errors)
/// and, when the run has passive observers, the Fig 12 comparison. Returns the files written.
pub fn write_all(dir: &Path, outcome: &RunOutcome) -> Result<Vec<PathBuf>> {
    let samples = &outcome.recording.samples;
    let t_end = samples.last().map_or(0.0, |s| s.t_s);
    let id = &outcome.loaded.scenario.id;
    let mut written = Vec::new();
    let mut save = |name: &str, panels: Vec<Panel>| -> Result<()> {
        let path = dir.join(name);
        draw(&path, &panels)?;
        written.push(path);
        Ok(())
    };

    if outcome.recording.passive.is_empty() {
        for i in 0..N_JOINTS {
            let mut reference = series(format!("x_d{}", i + 1), samples, t_end, |_, s| s.q_ref[i]);
            reference.dashed = true;
            let measured = series(
                format!("x1{} = q{}", i + 1, i + 1),
                samples,
                t_end,
                |_, s| s.q[i],
            );
            save(
                &format!("fig{:02}_joint{}_tracking.png", 4 + i, i + 1),
                vec![panel(
                    format!(
                        "[{id}] Joint {} position tracking (paper Fig {})",
                        i + 1,
                        4 + i
                    ),
                    "angle (rad)",
                    vec![measured, reference],
                )],
            )?;
        }
        let settle = 1.0_f64.min(t_end);
        save(
            "fig09_control_torque.png",
            vec![
                panel(
                    format!("[{id}] Control torque τ = M(q) u, whole run (paper Fig 9)"),
                    "τ (N·m)",
                    per_joint(samples, t_end, "τ", |_, s| s.tau),
                ),
                panel(
                    format!("[{id}] Control torque after t = {settle} s (spike-free window)"),
                    "τ (N·m)",
                    per_joint(samples, t_end, "τ", |_, s| s.tau)
                        .into_iter()
                        .map(|mut s| {
                            s.points.retain(|p| p.0 >= settle);
                            s
                        })
                        .collect(),
                ),
            ],
        )?;
        save(
            "fig10_observer_error.png",
            vec![panel(
                format!("[{id}] FTDO estimate error d − v_o, first 0.2 s (paper Fig 10)"),
                "d − v_o (rad/s²)",
                per_joint(samples, 0.2, "δ", |_, s| s.d - s.v_o),
            )],
        )?;
        save(
            "fig11_tracking_error.png",
            vec![panel(
                format!("[{id}] Position tracking error e1 = x1 − x_d, first 2 s (paper Fig 11)"),
                "e1 (rad)",
                per_joint(samples, 2.0, "e1,", |_, s| s.e1),
            )],
        )?;
    } else {
        let window = 0.4_f64.min(t_end);
        let panels = outcome
            .recording
            .passive
            .iter()
            .map(|trace| {
                panel(
                    format!(
                        "[{id}] {} estimate error d − v, first {window} s (paper Fig 12)",
                        trace.label
                    ),
                    "d − v (rad/s²)",
                    per_joint(samples, window, "δ", |k, s| s.d - trace.v_o[k]),
                )
            })
            .collect();
        save("fig12_observer_comparison.png", panels)?;
        let zoom = outcome
            .recording
            .passive
            .iter()
            .map(|trace| {
                let mut p = panel(
                    format!(
                        "[{id}] {} estimate error, |d − v| ≤ 10 rad/s² shown",
                        trace.label
                    ),
                    "d − v (rad/s²)",
                    per_joint(samples, 1.0_f64.min(t_end), "δ", |k, s| {
                        (s.d - trace.v_o[k]).map(|x| x.clamp(-10.0, 10.0))
                    }),
                );
                p.x_label = "t (s); values clipped to ±10".into();
                p
            })
            .collect();
        save("fig12b_observer_comparison_zoom.png", zoom)?;
    }
    Ok(written)
}
