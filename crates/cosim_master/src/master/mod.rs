//! A generic fixed-step master: any [`SystemSpec`] of Co-Simulation FMUs through `fmi_import`.
//!
//! ```text
//! load every FMU ─► check connections (component, variable, output → input, type) ─► order them
//! instantiate ─► start values (Instantiated) ─► setup experiment ─► enter init
//!            ─► exchange once ─► exit init
//! for k = 0..=N, t_k = start + k·h:
//!     exchange: (1) connections whose output does not depend on a connected input, in spec order
//!               (2) feedthrough connections, each after the inputs its output depends on
//!     record every output of every component at t_k
//!     if k < N: DoStep(t_k, h) on every component, in spec order (FMI 2.0 or 3.0); a 3.0
//!               terminateSimulation makes t_k+1 the last point
//! terminate every component
//! ```
//!
//! For controller + plant this is the native loop's order (plant state → controller → τ → plant
//! step), so the result is the native one bit for bit when the FMUs compute what the native
//! code does. A cycle of feedthrough outputs (an algebraic loop) has no such order and is
//! refused with [`CosimError::AlgebraicLoop`]; dependencies come from `<ModelStructure>`
//! ([`fmi_import::Unknown::dependencies`]: absent = depends on every input). The time grid is
//! `start + k·h`, never a running sum. The first FMU error stops the run, naming the component
//! and the time, with the FMU's own message.

mod exchange;
mod files;
mod init;
mod links;
mod record;

use std::path::Path;

use exo_sim::{Budget, Limit};

use crate::instance::{FmuInstance, LoadedFmu};
use crate::system::SystemSpec;
use crate::CosimError;
use exchange::{component_error, exchange, get, set, Held};
use links::{Arrays, Link};
use record::{Buffers, Outputs};

pub use files::{run, run_budgeted, run_with, simulate, simulate_with, RunSummary};
pub use record::Trace;

/// How outputs reach inputs during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Scheme {
    /// Gauss-Seidel in dependency order (the default): at t_k, outputs without feedthrough are
    /// copied first, then each feedthrough output after the inputs it depends on; then every
    /// FMU steps. For controller + plant this is the native sampled-data loop.
    #[default]
    Ordered,
    /// Jacobi, as libcosim's fixed-step algorithm: every FMU steps on the inputs it holds; the
    /// outputs are read right after the step, and only then copied to the inputs for the next
    /// step. A feedthrough output therefore reaches its input one step late (for
    /// controller + plant: τ applied over [t_k, t_k+1] was computed from q(t_k-1)).
    Jacobi,
}

/// The loaded, initialized system, ready to step.
pub struct Master {
    names: Vec<String>,
    instances: Vec<Box<dyn FmuInstance>>,
    /// Phase (1) then phase (2), already in execution order.
    plan: Vec<Link>,
    outputs: Vec<Outputs>,
    columns: Vec<String>,
    steps: u64,
    /// The last grid index recorded: `steps`, or earlier if a component asked to terminate.
    end_k: u64,
    start_s: f64,
    step_s: f64,
    scheme: Scheme,
    arrays: Arrays,
    // The Fmus are kept so the unpacked folders live as long as the master.
    _fmus: Vec<LoadedFmu>,
}

impl std::fmt::Debug for Master {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Master")
            .field("components", &self.names)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl Master {
    /// Loads every component's FMU from `dir/<source>`, checks the connections against the
    /// model descriptions, orders the exchange, instantiates, sets the start values and
    /// initializes (one ordered exchange inside initialization mode); [`Scheme::Ordered`].
    pub fn new(spec: &SystemSpec, dir: &Path) -> Result<Self, CosimError> {
        Self::with_scheme(spec, dir, Scheme::Ordered)
    }

    /// As [`Master::new`], stepping with `scheme`. Initialization is the same for both schemes:
    /// one ordered exchange, which is the fixed point libcosim's repeated Jacobi sweeps reach
    /// on a loop without algebraic cycles.
    pub fn with_scheme(spec: &SystemSpec, dir: &Path, scheme: Scheme) -> Result<Self, CosimError> {
        spec.validate()?;
        let steps = spec.grid_steps()?;
        let mut fmus = Vec::with_capacity(spec.components.len());
        for c in &spec.components {
            let path = dir.join(&c.source);
            let fmu = LoadedFmu::from_file(&path).map_err(|source| CosimError::LoadFmu {
                component: c.name.clone(),
                path: path.clone(),
                source: Box::new(source),
            })?;
            fmus.push(fmu);
        }
        let mut arrays = Arrays::default();
        let plan = links::plan(spec, &fmus, &mut arrays)?;
        let (columns, outputs) = record::output_columns(spec, &fmus)?;
        let names: Vec<String> = spec.components.iter().map(|c| c.name.clone()).collect();
        let instances = init::initialize(spec, &fmus, &plan, &names, &mut arrays)?;
        Ok(Self {
            names,
            instances,
            plan,
            outputs,
            columns,
            steps,
            end_k: steps,
            start_s: spec.start_s,
            step_s: spec.step_s,
            scheme,
            arrays,
            _fmus: fmus,
        })
    }

    /// The recorded columns, `component.variable`.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Communication steps N.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Runs t_0 … t_N, handing `sink` the time and every output (in [`Master::columns`] order)
    /// at each point, then terminates every component. If an FMI 3.0 component's step returns
    /// `terminateSimulation`, the point that step reached is the last one recorded (fmpy does
    /// the same), so the run may end before t_N.
    pub fn run(
        mut self,
        mut sink: impl FnMut(f64, &[f64]) -> Result<(), CosimError>,
    ) -> Result<(), CosimError> {
        let mut buffers = Buffers {
            row: vec![0.0; self.columns.len()],
            ..Buffers::default()
        };
        let h = self.step_s;
        // The grid point itself, as a fixed-step host computes it (no running sum).
        let start_s = self.start_s;
        let grid = move |k: u64| start_s + k as f64 * h;
        match self.scheme {
            Scheme::Ordered => {
                let mut last = self.steps;
                let mut end_s = None;
                let mut k = 0;
                while k <= last {
                    let t = if k == last {
                        end_s.unwrap_or(grid(k))
                    } else {
                        grid(k)
                    };
                    exchange(
                        &mut self.instances,
                        &self.plan,
                        &self.names,
                        Some(t),
                        &mut self.arrays,
                    )?;
                    self.read_outputs(t, &mut buffers)?;
                    sink(t, &buffers.row)?;
                    if k < last {
                        if let Some(stop) = self.step(t)? {
                            // Record the point the terminating step reached, then stop (as fmpy).
                            last = k + 1;
                            end_s = stop;
                        }
                    }
                    k += 1;
                }
                self.end_k = last;
            }
            Scheme::Jacobi => {
                // Initialization already set every input from a consistent set of outputs.
                self.read_outputs(grid(0), &mut buffers)?;
                sink(grid(0), &buffers.row)?;
                let mut held = vec![Held::Real(0.0); self.plan.len()];
                self.end_k = self.steps;
                for k in 0..self.steps {
                    let t = grid(k);
                    let terminating = self.step(t)?;
                    let t_next = terminating.flatten().unwrap_or(grid(k + 1));
                    // Outputs as they are right after the step, before any input changes ...
                    self.read_outputs(t_next, &mut buffers)?;
                    for (l, v) in self.plan.iter().zip(held.iter_mut()) {
                        *v = get(self.instances[l.from].as_mut(), l, &mut self.arrays)
                            .map_err(component_error(&self.names[l.from], Some(t_next)))?;
                    }
                    // ... then every input takes its output's value, for the next step.
                    for (l, v) in self.plan.iter().zip(&held) {
                        set(self.instances[l.to].as_mut(), l, *v, &mut self.arrays)
                            .map_err(component_error(&self.names[l.to], Some(t_next)))?;
                    }
                    sink(t_next, &buffers.row)?;
                    if terminating.is_some() {
                        self.end_k = k + 1;
                        break;
                    }
                }
            }
        }
        let end = grid(self.end_k);
        // A 2.0 component that ended the run with fmi2Discard is in StepFailed: fmi2Terminate
        // is allowed there.
        for (c, inst) in self.instances.iter_mut().enumerate() {
            inst.terminate()
                .map_err(component_error(&self.names[c], Some(end)))?;
        }
        Ok(())
    }

    /// `DoStep(t, h)` on every component, in spec order. `Some` if one asked to terminate the
    /// simulation: the run then ends at t + h, or at the earliest `fmi2LastSuccessfulTime`
    /// (the inner `Some`) of a 2.0 component that stopped short.
    fn step(&mut self, t: f64) -> Result<Option<Option<f64>>, CosimError> {
        let mut terminate: Option<Option<f64>> = None;
        for (c, inst) in self.instances.iter_mut().enumerate() {
            let outcome = inst
                .do_step(t, self.step_s)
                .map_err(component_error(&self.names[c], Some(t)))?;
            if outcome.terminate_requested {
                let earliest = match (terminate.flatten(), outcome.last_successful_time_s) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                };
                terminate = Some(earliest);
            }
        }
        Ok(terminate)
    }
}

impl Master {
    /// Refuses a run that would exceed `budget`: steps × components against the step limit, the
    /// CSV of [`run_with`] (every output at every point) against the CSV limit, and the in-memory
    /// [`Trace`] of [`simulate_with`] against the memory limit. `spec` names the keys.
    pub fn check_budget(&self, spec: &SystemSpec, budget: &Budget) -> Result<(), CosimError> {
        let keys = "DefaultExperiment startTime, stopTime, step size";
        let values = format!(
            "{} s, {} s, {} s",
            exo_sim::show(spec.start_s),
            exo_sim::show(spec.stop_s),
            exo_sim::show(spec.step_s)
        );
        let rows = self.steps as f64 + 1.0;
        let columns = self.columns.len() as f64 + 1.0;
        let over = CosimError::OverBudget;
        budget
            .check(
                Limit::Steps,
                self.steps as f64 * self.instances.len() as f64,
                keys,
                &values,
            )
            .map_err(over)?;
        budget
            .check(
                Limit::Csv,
                rows * columns * exo_sim::CSV_BYTES_PER_VALUE,
                keys,
                &values,
            )
            .map_err(over)?;
        budget
            .check(Limit::Memory, rows * columns * 8.0, keys, &values)
            .map_err(over)
    }
}
