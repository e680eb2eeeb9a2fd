//! What a run will cost, estimated before anything is allocated or stepped, and the limits a
//! command refuses to go beyond.
//!
//! Every estimate is an `f64`, so that absurd values (a duration of 1e300 s, a period of 1e-300 s,
//! 4·10⁹ sub-steps) give a finite or infinite number to compare instead of an overflow.

use crate::recording::Sample;
use crate::scenario::Scenario;
use crate::{show, SimError};

/// Upper bound of one CSV value written with `{:e}` (sign, 17 digits, point, `e-308`) and its comma.
pub const CSV_BYTES_PER_VALUE: f64 = 25.0;

/// Values per time-series row: `t_s` and 11 quantities of 5 joints (the passive observers add 5
/// each).
pub const CSV_VALUES_PER_ROW: f64 = 56.0;

/// The limits of one command. [`Budget::default`] admits the paper's runs many times over (the
/// whole `reproduce` is 6.8e6 steps, the fixed-time sweep at most 5.0e8) and refuses what would
/// take more than about half an hour of the closed-form loop (1.7 µs per step) or not fit in
/// memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Integration steps of every run of the command together: control periods × plant sub-steps
    /// (RK4 sub-steps, Rapier iterations, FMU communication steps × FMUs).
    pub max_steps: f64,
    /// Bytes of recordings held in memory at once.
    pub max_memory_bytes: f64,
    /// Bytes of CSV one command writes.
    pub max_csv_bytes: f64,
    /// Closed-loop runs of a campaign or a comparison, step refinements included.
    pub max_runs: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_steps: 1e9,
            max_memory_bytes: 4.0 * GIB,
            max_csv_bytes: 4.0 * GIB,
            max_runs: 1e6,
        }
    }
}

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// Which limit an estimate is held against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// [`Budget::max_steps`].
    Steps,
    /// [`Budget::max_memory_bytes`].
    Memory,
    /// [`Budget::max_csv_bytes`].
    Csv,
    /// [`Budget::max_runs`].
    Runs,
}

impl Limit {
    /// The command-line flag that raises it.
    pub fn flag(self) -> &'static str {
        match self {
            Self::Steps => "--max-steps",
            Self::Memory => "--max-memory-mib",
            Self::Csv => "--max-csv-mib",
            Self::Runs => "--max-runs",
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Self::Steps => "steps",
            Self::Memory => "bytes of recordings in memory",
            Self::Csv => "bytes of CSV",
            Self::Runs => "runs",
        }
    }
}

impl Budget {
    /// The value of `limit`.
    pub fn get(&self, limit: Limit) -> f64 {
        match limit {
            Limit::Steps => self.max_steps,
            Limit::Memory => self.max_memory_bytes,
            Limit::Csv => self.max_csv_bytes,
            Limit::Runs => self.max_runs,
        }
    }

    /// Refuses `estimate` if it is above `limit` or not a number: `keys` = `values` are what set it
    /// (`duration_s, simulation.control_period_s` = `10 s, 1e-9 s`).
    pub fn check(
        &self,
        limit: Limit,
        estimate: f64,
        keys: &str,
        values: &str,
    ) -> Result<(), SimError> {
        let max = self.get(limit);
        if estimate <= max {
            return Ok(());
        }
        Err(SimError::OverBudget {
            keys: keys.to_owned(),
            values: values.to_owned(),
            estimate: format!("{estimate:.3e} {}", limit.unit()),
            limit: format!("{max:.3e}"),
            flag: limit.flag(),
        })
    }
}

/// The cost of one closed-loop run of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCost {
    /// Control periods (the loop records one more sample than this).
    pub periods: f64,
    /// Periods × plant sub-steps.
    pub steps: f64,
    /// Bytes of the recording (samples and passive-observer traces).
    pub memory_bytes: f64,
}

impl RunCost {
    /// The keys that set it and their values, for [`Budget::check`].
    fn keys<const N: usize>(sc: &Scenario<N>) -> (&'static str, String) {
        (
            "duration_s, simulation.control_period_s, simulation.plant_substeps",
            format!(
                "{} s, {} s, {}",
                show(sc.duration_s),
                show(sc.simulation.control_period_s),
                sc.simulation.plant_substeps
            ),
        )
    }

    /// Checks the run's steps and memory against `budget`.
    pub fn check<const N: usize>(&self, sc: &Scenario<N>, budget: &Budget) -> Result<(), SimError> {
        let (keys, values) = Self::keys(sc);
        budget.check(Limit::Steps, self.steps, keys, &values)?;
        budget.check(Limit::Memory, self.memory_bytes, keys, &values)
    }
}

impl<const N: usize> Scenario<N> {
    /// What one run of this scenario costs at its own period and sub-steps.
    pub fn cost(&self) -> RunCost {
        self.cost_at(
            self.simulation.control_period_s,
            f64::from(self.simulation.plant_substeps),
        )
    }

    /// What one run costs at control period `period_s` with `substeps` plant steps per period.
    pub fn cost_at(&self, period_s: f64, substeps: f64) -> RunCost {
        let periods = (self.duration_s / period_s).round();
        let per_sample = std::mem::size_of::<Sample<N>>() as f64
            + (self.passive_observers.len() * N * std::mem::size_of::<f64>()) as f64;
        RunCost {
            periods,
            steps: periods * substeps,
            memory_bytes: (periods + 1.0) * per_sample,
        }
    }

    /// Bytes of the time-series CSV with one row every `stride` samples.
    pub fn csv_bytes(&self, stride: f64) -> f64 {
        let rows = (self.cost().periods / stride.max(1.0)).floor() + 2.0;
        // t_s and 11 quantities per joint (56 values for the paper's 5, `CSV_VALUES_PER_ROW`).
        let joints = N as f64;
        let values = 1.0 + 11.0 * joints + joints * self.passive_observers.len() as f64;
        rows * values * CSV_BYTES_PER_VALUE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_itself_is_accepted_and_the_next_value_refused() {
        let b = Budget::default();
        assert!(b.check(Limit::Steps, b.max_steps, "k", "v").is_ok());
        let next = b.max_steps * (1.0 + f64::EPSILON);
        let e = b
            .check(Limit::Steps, next, "duration_s", "1e9 s")
            .expect_err("over");
        assert_eq!(
            e.to_string(),
            "duration_s = 1e9 s: 1.000e9 steps, over the budget of 1.000e9 (raise it with --max-steps)"
        );
        assert!(b.check(Limit::Runs, f64::NAN, "k", "v").is_err());
        assert!(b.check(Limit::Csv, f64::INFINITY, "k", "v").is_err());
    }
}
