//! The trade figure: tracking RMS against peak torque and against chattering, one point per law
//! and condition (log-log), so that a smaller error bought with a larger torque shows as such.

use std::path::Path;

use anyhow::Result;

use super::{Cell, Comparison};
use crate::plots::{self, Panel, Series};

/// Draws `trade.png`: log10 RMS e1 against log10 peak |τ| (top) and log10 chattering (bottom).
pub fn draw(path: &Path, c: &Comparison, cells: &[Cell]) -> Result<()> {
    let log = |v: f64| v.max(1e-12).log10();
    let panel = |x_label: &str, x_of: fn(&Cell) -> Option<f64>| Panel {
        title: format!(
            "{}: RMS of e1 against what it costs (one point per law and condition)",
            c.name
        ),
        x_label: x_label.into(),
        y_label: "log10 RMS e1, second half (rad)".into(),
        series: c
            .controllers
            .iter()
            .map(|s| Series {
                label: s.label.clone(),
                points: cells
                    .iter()
                    .filter(|x| x.controller == s.label && x.error.is_none())
                    .filter_map(|x| Some((log(x_of(x)?), log(x.rms_e1_rad?))))
                    .collect(),
                dashed: false,
            })
            .collect(),
    };
    plots::scatter(
        path,
        &[
            panel("log10 peak |tau_i| (N.m)", |x| x.peak_abs_tau_nm),
            panel("log10 chattering index (N.m/s)", |x| x.chattering_nm_per_s),
        ],
    )
}
