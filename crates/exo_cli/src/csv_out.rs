//! The time-series CSV of a run: one row per control instant.

use std::path::Path;

use anyhow::{Context, Result};
use exo_model::JointVectorN;
use exo_sim::{Recording, Sample};

type Column<const N: usize> = (&'static str, fn(&Sample<N>) -> JointVectorN<N>);

/// The per-joint columns, in order (a function: a `const` cannot be generic over N).
fn columns<const N: usize>() -> [Column<N>; 11] {
    [
        ("q_rad", |s| s.q),
        ("qd_rad_per_s", |s| s.qd),
        ("q_ref_rad", |s| s.q_ref),
        ("qd_ref_rad_per_s", |s| s.qd_ref),
        ("e1_rad", |s| s.e1),
        ("e2_rad_per_s", |s| s.e2),
        ("tau_nm", |s| s.tau),
        ("v_o_rad_per_s2", |s| s.v_o),
        ("d_rad_per_s2", |s| s.d),
        ("s", |s| s.s),
        ("s_o_rad_per_s", |s| s.s_o),
    ]
}

/// A label reduced to `[a-z0-9_]`, for column names.
pub fn slug(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes every `stride`-th sample of `recording` to `path`; columns are `t_s`, then `<quantity>_<joint>` for joints 1..N, then
/// the passive observers' `v_<label>_rad_per_s2_<joint>`.
pub fn write<const N: usize>(path: &Path, recording: &Recording<N>, stride: usize) -> Result<()> {
    let columns = columns::<N>();
    let context = || format!("writing {}", path.display());
    let mut w = csv::Writer::from_path(path).with_context(context)?;
    let mut header = vec!["t_s".to_owned()];
    for (name, _) in columns {
        header.extend((1..=N).map(|j| format!("{name}_{j}")));
    }
    for trace in &recording.passive {
        let label = slug(&trace.label);
        header.extend((1..=N).map(|j| format!("v_{label}_rad_per_s2_{j}")));
    }
    w.write_record(&header).with_context(context)?;
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for (k, s) in recording.samples.iter().enumerate().step_by(stride.max(1)) {
        row.clear();
        row.push(format!("{}", s.t_s));
        for (_, get) in columns {
            row.extend(get(s).iter().map(|v| format!("{v:e}")));
        }
        for trace in &recording.passive {
            row.extend(trace.v_o[k].iter().map(|v| format!("{v:e}")));
        }
        w.write_record(&row).with_context(context)?;
    }
    w.flush().with_context(context)?;
    Ok(())
}
