//! The figures of one `exofmu run` plant run (any joint count): log10 |e1| against the settling
//! bands and the fixed-time bound T, and the control torque τ.

use std::path::{Path, PathBuf};

use anyhow::Result;
use exo_sim::Sample;

use crate::plots::{draw, Panel, Series, COLORS};

/// |e1| below this is drawn at it (log10 of an exact zero is −∞).
const LOG_FLOOR_RAD: f64 = 1e-12;

/// τ is also drawn from this time on, after the first periods' spike (s).
const AFTER_SPIKE_S: f64 = 1.0;

fn per_joint<const N: usize>(
    samples: &[Sample<N>],
    name: &str,
    from_s: f64,
    y: impl Fn(&Sample<N>, usize) -> f64,
) -> Vec<Series> {
    (0..N)
        .map(|i| Series {
            // plots.rs has one colour per joint up to COLORS.len(); joints beyond it are dashed.
            label: if i < COLORS.len() {
                format!("{name}{}", i + 1)
            } else {
                format!("{name}{} (dashed)", i + 1)
            },
            points: samples
                .iter()
                .filter(|s| s.t_s >= from_s)
                .map(|s| (s.t_s, y(s, i)))
                .collect(),
            dashed: i >= COLORS.len(),
        })
        .collect()
}

fn line(label: String, points: Vec<(f64, f64)>) -> Series {
    Series {
        label,
        points,
        dashed: true,
    }
}

/// Writes `e1_log.png` and `tau.png` into `dir`; returns the files written.
pub fn write<const N: usize>(
    dir: &Path,
    title: &str,
    samples: &[Sample<N>],
    tolerances_rad: &[f64],
    fixed_time_bound_s: Option<f64>,
) -> Result<Vec<PathBuf>> {
    let t_end_s = samples.last().map_or(0.0, |s| s.t_s);
    let mut e1 = per_joint(samples, "|e1|", 0.0, |s, i| {
        s.e1[i].abs().max(LOG_FLOOR_RAD).log10()
    });
    let lowest = e1
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0, f64::min);
    for tol in tolerances_rad {
        let y = tol.log10();
        e1.push(line(
            format!("band {tol:e} rad"),
            vec![(0.0, y), (t_end_s, y)],
        ));
    }
    if let Some(t) = fixed_time_bound_s.filter(|t| *t <= t_end_s) {
        e1.push(line(format!("T = {t:.3} s"), vec![(t, lowest), (t, 0.0)]));
    }
    let e1_path = dir.join("e1_log.png");
    draw(
        &e1_path,
        &[Panel {
            title: format!("[{title}] tracking error, log scale"),
            x_label: "t (s)".into(),
            y_label: "log10 |e1| (rad)".into(),
            series: e1,
        }],
    )?;
    let tau_panel = |from_s: f64, what: &str| Panel {
        title: format!("[{title}] control torque τ, {what}"),
        x_label: "t (s)".into(),
        y_label: "τ (N·m)".into(),
        series: per_joint(samples, "τ", from_s, |s, i| s.tau[i]),
    };
    let tau_path = dir.join("tau.png");
    draw(
        &tau_path,
        &[
            tau_panel(0.0, "whole run"),
            tau_panel(AFTER_SPIKE_S, &format!("after t = {AFTER_SPIKE_S} s")),
        ],
    )?;
    Ok(vec![e1_path, tau_path])
}
