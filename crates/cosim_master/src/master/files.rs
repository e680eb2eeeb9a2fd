//! The run functions: in memory ([`simulate`]) or to a CSV file ([`run`]), within a budget.

use std::io::Write as _;
use std::path::Path;

use exo_sim::Budget;

use super::{Master, Scheme, Trace};
use crate::system::SystemSpec;
use crate::CosimError;

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Communication steps N (N + 1 rows, t_0 … t_N).
    pub steps: u64,
    /// The recorded columns after `time`.
    pub columns: Vec<String>,
}

/// Runs the system in memory (FMUs from `dir/<source>`), [`Scheme::Ordered`].
pub fn simulate(spec: &SystemSpec, dir: &Path) -> Result<Trace, CosimError> {
    simulate_with(spec, dir, Scheme::Ordered)
}

/// Runs the system in memory with `scheme`.
pub fn simulate_with(spec: &SystemSpec, dir: &Path, scheme: Scheme) -> Result<Trace, CosimError> {
    let master = Master::with_scheme(spec, dir, scheme)?;
    let columns = master.columns().to_vec();
    let rows = usize::try_from(master.steps())
        .unwrap_or(usize::MAX)
        .saturating_add(1);
    let mut time_s = Vec::with_capacity(rows);
    let mut values = Vec::with_capacity(rows.saturating_mul(columns.len()));
    master.run(|t, row| {
        time_s.push(t);
        values.extend_from_slice(row);
        Ok(())
    })?;
    Ok(Trace {
        columns,
        time_s,
        values,
    })
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Runs the system (FMUs from `dir/<source>`) with [`Scheme::Ordered`] and writes every output
/// at every step to `out_csv`: header `time,<component>.<variable>,...`, numbers in shortest
/// round-trip form.
pub fn run(spec: &SystemSpec, dir: &Path, out_csv: &Path) -> Result<RunSummary, CosimError> {
    run_with(spec, dir, out_csv, Scheme::Ordered)
}

/// As [`run`], stepping with `scheme`.
pub fn run_with(
    spec: &SystemSpec,
    dir: &Path,
    out_csv: &Path,
    scheme: Scheme,
) -> Result<RunSummary, CosimError> {
    let unlimited = Budget {
        max_steps: f64::INFINITY,
        max_memory_bytes: f64::INFINITY,
        max_csv_bytes: f64::INFINITY,
        max_runs: f64::INFINITY,
    };
    run_budgeted(spec, dir, out_csv, scheme, &unlimited, |_, _| {})
}

/// As [`run_with`], refusing a run over `budget` ([`Master::check_budget`]) before the first
/// step, and calling `progress(k, N)` after each communication point k of N.
pub fn run_budgeted(
    spec: &SystemSpec,
    dir: &Path,
    out_csv: &Path,
    scheme: Scheme,
    budget: &Budget,
    mut progress: impl FnMut(u64, u64),
) -> Result<RunSummary, CosimError> {
    let master = Master::with_scheme(spec, dir, scheme)?;
    master.check_budget(spec, budget)?;
    let columns = master.columns().to_vec();
    let steps = master.steps();
    let io = |source| CosimError::Io {
        action: "write",
        path: out_csv.to_owned(),
        source,
    };
    let file = std::fs::File::create(out_csv).map_err(|source| CosimError::Io {
        action: "create",
        path: out_csv.to_owned(),
        source,
    })?;
    let mut w = std::io::BufWriter::new(file);
    let header: Vec<String> = std::iter::once("time".to_owned())
        .chain(columns.iter().map(|c| csv_field(c)))
        .collect();
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let mut k = 0;
    master.run(|t, row| {
        progress(k, steps);
        k += 1;
        write!(w, "{t}").map_err(io)?;
        for v in row {
            write!(w, ",{v}").map_err(io)?;
        }
        writeln!(w).map_err(io)
    })?;
    w.flush().map_err(io)?;
    Ok(RunSummary { steps, columns })
}
