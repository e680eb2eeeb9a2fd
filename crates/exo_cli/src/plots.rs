//! PNG figures equivalent to the paper's Figs 4-12, drawn with plotters.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// One curve.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Dashed (used for references).
    pub dashed: bool,
}

/// One chart of a figure.
pub struct Panel {
    /// Chart caption.
    pub title: String,
    /// x-axis description with unit.
    pub x_label: String,
    /// y-axis description with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

const MAX_POINTS: usize = 4000;
pub(crate) const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
];

/// Keeps at most `MAX_POINTS` points, preserving each stride's min and max so that spikes and
/// chattering stay visible.
fn decimate(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= MAX_POINTS {
        return points.to_vec();
    }
    let stride = points.len().div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for chunk in points.chunks(stride) {
        let lo = chunk
            .iter()
            .copied()
            .fold(chunk[0], |a, b| if b.1 < a.1 { b } else { a });
        let hi = chunk
            .iter()
            .copied()
            .fold(chunk[0], |a, b| if b.1 > a.1 { b } else { a });
        if lo.0 <= hi.0 {
            out.extend([lo, hi]);
        } else {
            out.extend([hi, lo]);
        }
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// Draws `panels` stacked vertically into a PNG at `path`.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<()> {
    draw_with(path, panels, false)
}

/// [`draw`] with each series as unconnected markers (a filled circle for the first six colours,
/// a triangle for the next six): one point per run.
pub fn scatter(path: &Path, panels: &[Panel]) -> Result<()> {
    draw_with(path, panels, true)
}

fn draw_with(path: &Path, panels: &[Panel], markers: bool) -> Result<()> {
    let height = 420 * panels.len() as u32;
    let root = BitMapBackend::new(path, (1100, height)).into_drawing_area();
    let fail = |e: &dyn std::fmt::Display| anyhow!("plot {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        let series: Vec<(&Series, Vec<(f64, f64)>)> = panel
            .series
            .iter()
            .map(|s| (s, decimate(&s.points)))
            .collect();
        let (x0, mut x1) = range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)));
        if markers {
            // Room on the right for the legend, which would otherwise hide points.
            x1 += 0.6 * (x1 - x0);
        }
        let (y0, y1) = range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(|e| fail(&e))?;
        for (i, (s, points)) in series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            if markers {
                let triangle = (i / COLORS.len()) % 2 == 1;
                let marker =
                    move |p: (f64, f64)| -> DynElement<'static, BitMapBackend, (f64, f64)> {
                        if triangle {
                            TriangleMarker::new(p, 7, color.filled()).into_dyn()
                        } else {
                            Circle::new(p, 5, color.filled()).into_dyn()
                        }
                    };
                chart
                    .draw_series(points.iter().map(|p| marker(*p)))
                    .map_err(|e| fail(&e))?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        if triangle {
                            TriangleMarker::new((x + 10, y), 7, color.filled()).into_dyn()
                        } else {
                            Circle::new((x + 10, y), 5, color.filled()).into_dyn()
                        }
                    });
                continue;
            }
            let style = ShapeStyle::from(&color).stroke_width(2);
            let drawn = if s.dashed {
                chart.draw_series(DashedLineSeries::new(points.iter().copied(), 8, 5, style))
            } else {
                chart.draw_series(LineSeries::new(points.iter().copied(), style))
            }
            .map_err(|e| fail(&e))?;
            drawn.label(&s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
