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

use std::io::Write as _;
use std::path::Path;

use fmi_import::{Causality, InstanceOptions};

use exo_sim::{Budget, Limit};

use crate::instance::{FmuInstance, LoadedFmu, Port, PortKind};
use crate::system::{Connection, SystemSpec, Value, ValueType};
use crate::CosimError;

/// A connection resolved against the FMUs.
#[derive(Debug, Clone, Copy)]
struct Link {
    from: usize,
    from_vr: u32,
    to: usize,
    to_vr: u32,
    ty: ValueType,
    /// The output is element `index` of an FMI 3.0 Real array of `len` elements.
    from_element: Option<Element>,
    /// The input is an element of an FMI 3.0 Real array, cached in `Arrays::inputs[slot]`.
    to_element: Option<Element>,
}

/// One element of an FMI 3.0 array, addressed as `name[i]` (1-based) in a connection.
#[derive(Debug, Clone, Copy)]
struct Element {
    index: usize,
    len: usize,
    slot: usize,
}

/// FMI 3.0 gets and sets whole arrays: an element output is read with the whole array into
/// `scratch`; an element input is written into its cached array (the start values first, then
/// what the master last set), which is then set whole. Sized once, so stepping allocates nothing.
#[derive(Debug, Default)]
struct Arrays {
    inputs: Vec<Vec<f64>>,
    /// (component, value reference) of each cached input array.
    owners: Vec<(usize, u32)>,
    scratch: Vec<f64>,
}

/// The port `name`, or element `i - 1` of the array port `base` for `base[i]` (an FMI 3.0 array
/// connected element by element, as FMI 2.0 names its scalars).
fn resolve<'a>(fmu: &'a LoadedFmu, name: &str) -> Option<(&'a Port, Option<usize>)> {
    if let Some(p) = fmu.port(name) {
        return Some((p, None));
    }
    let (base, rest) = name.rsplit_once('[')?;
    let i: usize = rest.strip_suffix(']')?.parse().ok()?;
    let p = fmu.port(base)?;
    (p.elements > 1 && (1..=p.elements).contains(&i)).then_some((p, Some(i - 1)))
}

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

/// The element `index` of array port `v` of component `c`; an input array gets a cache slot
/// holding its start values.
fn element_of(arrays: &mut Arrays, c: usize, v: &Port, index: usize, input: bool) -> Element {
    arrays
        .scratch
        .resize(arrays.scratch.len().max(v.elements), 0.0);
    let slot = if input {
        match arrays
            .owners
            .iter()
            .position(|o| *o == (c, v.value_reference))
        {
            Some(slot) => slot,
            None => {
                let mut start: Vec<f64> = v.start.iter().filter_map(|t| t.parse().ok()).collect();
                start.resize(v.elements, 0.0);
                arrays.inputs.push(start);
                arrays.owners.push((c, v.value_reference));
                arrays.inputs.len() - 1
            }
        }
    } else {
        0
    };
    Element {
        index,
        len: v.elements,
        slot,
    }
}

/// The outputs of one component, grouped by type, with their recording columns.
#[derive(Debug, Default)]
struct Outputs {
    real_vrs: Vec<u32>,
    real_cols: Vec<usize>,
    integer_vrs: Vec<u32>,
    integer_cols: Vec<usize>,
    /// Scalar elements per component (arrays of FMI 3.0 take one column per element).
    real_elements: usize,
    integer_elements: usize,
    boolean_elements: usize,
    boolean_vrs: Vec<u32>,
    boolean_cols: Vec<usize>,
}

/// Every output of every component at every communication point, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// `component.variable` of each column (Integer and Boolean outputs as f64, Booleans 0/1).
    pub columns: Vec<String>,
    /// t_k (s).
    pub time_s: Vec<f64>,
    /// Row-major values: row k holds `columns.len()` values at `time_s[k]`.
    pub values: Vec<f64>,
}

impl Trace {
    /// The column `component.variable` over time.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        let n = self.columns.len();
        Some(self.values.iter().skip(j).step_by(n).copied().collect())
    }
}

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Communication steps N (N + 1 rows, t_0 … t_N).
    pub steps: u64,
    /// The recorded columns after `time`.
    pub columns: Vec<String>,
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

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::StructuralParameter => "structuralParameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn matches_type(ty: ValueType, found: PortKind) -> bool {
    matches!(
        (ty, found),
        (ValueType::Real, PortKind::Real)
            | (ValueType::Integer, PortKind::Integer)
            | (ValueType::Boolean, PortKind::Boolean)
    )
}

/// The input keys (2.0: 1-based indices, 3.0: value references) the output with `key` depends
/// on: `<ModelStructure>` dependencies filtered to inputs, every input when absent.
fn input_dependencies(fmu: &LoadedFmu, key: u32) -> Vec<u32> {
    let inputs = || {
        fmu.ports()
            .iter()
            .filter(|p| p.causality == Causality::Input)
            .map(|p| p.key)
    };
    match fmu
        .ports()
        .iter()
        .find(|p| p.key == key)
        .and_then(|p| p.dependencies.as_ref())
    {
        Some(deps) => inputs().filter(|k| deps.contains(k)).collect(),
        None => inputs().collect(),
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
        let position = |name: &str| spec.components.iter().position(|c| c.name == name);

        // Resolve the connections; remember each destination's variable index for the ordering.
        let mut arrays = Arrays::default();
        let mut links = Vec::with_capacity(spec.connections.len());
        let mut to_index = Vec::with_capacity(spec.connections.len());
        let mut from_index = Vec::with_capacity(spec.connections.len());
        for conn in &spec.connections {
            let mut ends = [(0, 0, 0, None); 2];
            for (k, (end, expected)) in [
                (&conn.from, Causality::Output),
                (&conn.to, Causality::Input),
            ]
            .into_iter()
            .enumerate()
            {
                let context = format!("connection {conn}");
                let c = position(&end.component).ok_or_else(|| CosimError::UnknownComponent {
                    context: context.clone(),
                    component: end.component.clone(),
                })?;
                let (v, element) = resolve(&fmus[c], &end.variable).ok_or_else(|| {
                    CosimError::UnknownVariable {
                        context: context.clone(),
                        component: end.component.clone(),
                        fmu: spec.components[c].source.clone(),
                        variable: end.variable.clone(),
                    }
                })?;
                if v.causality != expected {
                    return Err(CosimError::CausalityMismatch {
                        connection: conn.to_string(),
                        variable: end.to_string(),
                        expected: causality_name(expected),
                        found: causality_name(v.causality).to_owned(),
                    });
                }
                if !matches_type(conn.value_type, v.kind) {
                    return Err(CosimError::TypeMismatch {
                        context,
                        variable: end.to_string(),
                        expected: conn.value_type.name().to_owned(),
                        found: v.type_name.to_owned(),
                    });
                }
                let element = match element {
                    None if v.elements != 1 => {
                        return Err(CosimError::UnsupportedVariable {
                            component: end.component.clone(),
                            variable: end.variable.clone(),
                            reason: format!(
                                "an array of {} elements: connect its elements, `{}[1]` …",
                                v.elements, v.name
                            ),
                        })
                    }
                    None => None,
                    Some(_) if v.kind != PortKind::Real => {
                        return Err(CosimError::UnsupportedVariable {
                            component: end.component.clone(),
                            variable: end.variable.clone(),
                            reason: format!(
                                "only Float32/Float64 arrays connect element-wise, this is {}",
                                v.type_name
                            ),
                        })
                    }
                    Some(index) => Some(element_of(&mut arrays, c, v, index, k == 1)),
                };
                ends[k] = (c, v.value_reference, v.key, element);
            }
            links.push(Link {
                from: ends[0].0,
                from_vr: ends[0].1,
                to: ends[1].0,
                to_vr: ends[1].1,
                ty: conn.value_type,
                from_element: ends[0].3,
                to_element: ends[1].3,
            });
            from_index.push(ends[0].2);
            to_index.push(ends[1].2);
        }
        let plan = order(&spec.connections, &links, &fmus, &from_index, &to_index)?;

        // Recording columns: every output of every component, in file order.
        let mut columns = Vec::new();
        let mut outputs = Vec::with_capacity(fmus.len());
        for (c, fmu) in fmus.iter().enumerate() {
            let mut o = Outputs::default();
            for v in fmu
                .ports()
                .iter()
                .filter(|p| p.causality == Causality::Output)
            {
                let (vrs, cols, elements) = match v.kind {
                    PortKind::Real => (&mut o.real_vrs, &mut o.real_cols, &mut o.real_elements),
                    PortKind::Integer => (
                        &mut o.integer_vrs,
                        &mut o.integer_cols,
                        &mut o.integer_elements,
                    ),
                    PortKind::Boolean => (
                        &mut o.boolean_vrs,
                        &mut o.boolean_cols,
                        &mut o.boolean_elements,
                    ),
                    // String, Binary and Clock outputs have no number to record.
                    PortKind::String | PortKind::Other => continue,
                };
                if v.elements == 0 {
                    return Err(CosimError::UnsupportedVariable {
                        component: spec.components[c].name.clone(),
                        variable: v.name.clone(),
                        reason: "the array's extent is not known from the structural \
                                 parameters' start values"
                            .into(),
                    });
                }
                vrs.push(v.value_reference);
                *elements += v.elements;
                let name = &spec.components[c].name;
                for e in 0..v.elements {
                    cols.push(columns.len());
                    columns.push(if v.elements == 1 {
                        format!("{name}.{}", v.name)
                    } else {
                        format!("{name}.{}[{}]", v.name, e + 1)
                    });
                }
            }
            outputs.push(o);
        }

        // Instantiate, start values, initialize.
        let component_error = |c: usize, source| CosimError::Component {
            component: spec.components[c].name.clone(),
            time_s: None,
            source: Box::new(source),
        };
        let mut initializing = Vec::with_capacity(fmus.len());
        for (c, (comp, fmu)) in spec.components.iter().zip(&fmus).enumerate() {
            let mut inst = fmu
                .instantiate(&comp.name, InstanceOptions::default())
                .map_err(|e| component_error(c, e))?;
            for s in &comp.start_values {
                let context = format!("start value {}.{}", comp.name, s.variable);
                let v = fmu
                    .port(&s.variable)
                    .ok_or_else(|| CosimError::UnknownVariable {
                        context: context.clone(),
                        component: comp.name.clone(),
                        fmu: comp.source.clone(),
                        variable: s.variable.clone(),
                    })?;
                let variable = format!("{}.{}", comp.name, s.variable);
                if !matches!(v.causality, Causality::Parameter | Causality::Input) {
                    return Err(CosimError::NotSettable {
                        variable,
                        causality: causality_name(v.causality).to_owned(),
                    });
                }
                if !matches_type(s.value.value_type(), v.kind) {
                    return Err(CosimError::TypeMismatch {
                        context,
                        variable,
                        expected: s.value.value_type().name().to_owned(),
                        found: v.type_name.to_owned(),
                    });
                }
                if v.elements != 1 {
                    return Err(CosimError::UnsupportedVariable {
                        component: comp.name.clone(),
                        variable: s.variable.clone(),
                        reason: "a start value sets a scalar, this is an array".into(),
                    });
                }
                let vr = [v.value_reference];
                match s.value {
                    Value::Real(x) => inst.set_real(&vr, &[x]),
                    Value::Integer(x) => inst.set_integer(&vr, &[i64::from(x)]),
                    Value::Boolean(x) => inst.set_boolean(&vr, &[x]),
                }
                .map_err(|e| component_error(c, e))?;
            }
            inst.enter_initialization(spec.start_s, Some(spec.stop_s))
                .map_err(|e| component_error(c, e))?;
            initializing.push(inst);
        }
        let names: Vec<String> = spec.components.iter().map(|c| c.name.clone()).collect();
        exchange(&mut initializing, &plan, &names, None, &mut arrays)?;
        let mut instances = initializing;
        for (c, inst) in instances.iter_mut().enumerate() {
            inst.exit_initialization()
                .map_err(|e| component_error(c, e))?;
        }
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

    /// Every output of every component into `b.row`.
    fn read_outputs(&mut self, t: f64, b: &mut Buffers) -> Result<(), CosimError> {
        for (c, inst) in self.instances.iter_mut().enumerate() {
            let o = &self.outputs[c];
            let err = component_error(&self.names[c], Some(t));
            if !o.real_vrs.is_empty() {
                b.reals.resize(o.real_elements, 0.0);
                inst.get_real(&o.real_vrs, &mut b.reals).map_err(err)?;
                for (col, v) in o.real_cols.iter().zip(&b.reals) {
                    b.row[*col] = *v;
                }
            }
            if !o.integer_vrs.is_empty() {
                b.ints.resize(o.integer_elements, 0);
                inst.get_integer(&o.integer_vrs, &mut b.ints).map_err(err)?;
                for (col, v) in o.integer_cols.iter().zip(&b.ints) {
                    // Exact up to 2^53; FMI 2.0 integers (i32) always are.
                    b.row[*col] = *v as f64;
                }
            }
            if !o.boolean_vrs.is_empty() {
                b.bools.resize(o.boolean_elements, false);
                inst.get_boolean(&o.boolean_vrs, &mut b.bools)
                    .map_err(err)?;
                for (col, v) in o.boolean_cols.iter().zip(&b.bools) {
                    b.row[*col] = f64::from(u8::from(*v));
                }
            }
        }
        Ok(())
    }
}

/// Reused buffers of a run (no allocation per step).
#[derive(Debug, Default)]
struct Buffers {
    row: Vec<f64>,
    reals: Vec<f64>,
    ints: Vec<i64>,
    bools: Vec<bool>,
}

/// One value in transit from an output to an input.
#[derive(Debug, Clone, Copy)]
enum Held {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

fn component_error(
    name: &str,
    time_s: Option<f64>,
) -> impl Fn(fmi_import::Fmi2Error) -> CosimError + Copy + '_ {
    move |source| CosimError::Component {
        component: name.to_owned(),
        time_s,
        source: Box::new(source),
    }
}

fn get(inst: &mut dyn FmuInstance, l: &Link, arrays: &mut Arrays) -> fmi_import::Result<Held> {
    if let (ValueType::Real, Some(e)) = (l.ty, l.from_element) {
        let whole = &mut arrays.scratch[..e.len];
        inst.get_real(&[l.from_vr], whole)?;
        return Ok(Held::Real(whole[e.index]));
    }
    Ok(match l.ty {
        ValueType::Real => {
            let mut v = [0.0];
            inst.get_real(&[l.from_vr], &mut v)?;
            Held::Real(v[0])
        }
        ValueType::Integer => {
            let mut v = [0];
            inst.get_integer(&[l.from_vr], &mut v)?;
            Held::Integer(v[0])
        }
        ValueType::Boolean => {
            let mut v = [false];
            inst.get_boolean(&[l.from_vr], &mut v)?;
            Held::Boolean(v[0])
        }
    })
}

fn set(
    inst: &mut dyn FmuInstance,
    l: &Link,
    v: Held,
    arrays: &mut Arrays,
) -> fmi_import::Result<()> {
    if let (Held::Real(x), Some(e)) = (v, l.to_element) {
        let cached = &mut arrays.inputs[e.slot];
        cached[e.index] = x;
        return inst.set_real(&[l.to_vr], cached);
    }
    match v {
        Held::Real(x) => inst.set_real(&[l.to_vr], &[x]),
        Held::Integer(x) => inst.set_integer(&[l.to_vr], &[x]),
        Held::Boolean(x) => inst.set_boolean(&[l.to_vr], &[x]),
    }
    .map(|_| ())
}

/// Orders the connections: (1) those whose output depends on no connected input of its
/// component, in spec order; (2) the feedthrough ones, each after every connection feeding an
/// input its output depends on (depth-first; a cycle is an algebraic loop).
fn order(
    connections: &[Connection],
    links: &[Link],
    fmus: &[LoadedFmu],
    from_index: &[u32],
    to_index: &[u32],
) -> Result<Vec<Link>, CosimError> {
    let n = links.len();
    // preds[i]: the connections that feed an input that connection i's output depends on.
    let preds: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            let deps = input_dependencies(&fmus[links[i].from], from_index[i]);
            (0..n)
                .filter(|&j| links[j].to == links[i].from && deps.contains(&to_index[j]))
                .collect()
        })
        .collect();
    let mut plan: Vec<Link> = (0..n)
        .filter(|&i| preds[i].is_empty())
        .map(|i| links[i])
        .collect();
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut mark = vec![0_u8; n];
    for i in (0..n).filter(|&i| preds[i].is_empty()) {
        mark[i] = 2;
    }
    fn visit(
        i: usize,
        preds: &[Vec<usize>],
        mark: &mut [u8],
        stack: &mut Vec<usize>,
        out: &mut Vec<usize>,
    ) -> Result<(), Vec<usize>> {
        match mark[i] {
            2 => return Ok(()),
            1 => {
                let start = stack.iter().position(|&s| s == i).unwrap_or_default();
                return Err(stack[start..].to_vec());
            }
            _ => {}
        }
        mark[i] = 1;
        stack.push(i);
        for &p in &preds[i] {
            visit(p, preds, mark, stack, out)?;
        }
        stack.pop();
        mark[i] = 2;
        out.push(i);
        Ok(())
    }
    let mut feedthrough = Vec::new();
    let mut stack = Vec::new();
    for i in 0..n {
        visit(i, &preds, &mut mark, &mut stack, &mut feedthrough).map_err(|cycle| {
            // The stack runs from a connection to those it waits for: print it in data-flow order.
            let text: Vec<String> = cycle
                .iter()
                .rev()
                .map(|&c| connections[c].to_string())
                .collect();
            CosimError::AlgebraicLoop {
                cycle: text.join(", then "),
            }
        })?;
    }
    plan.extend(feedthrough.into_iter().map(|i| links[i]));
    Ok(plan)
}

/// Copies every planned connection, output → input, in plan order (each input is set before
/// any output that depends on it is read).
fn exchange(
    instances: &mut [Box<dyn FmuInstance>],
    plan: &[Link],
    names: &[String],
    time_s: Option<f64>,
    arrays: &mut Arrays,
) -> Result<(), CosimError> {
    for l in plan {
        let v = get(instances[l.from].as_mut(), l, arrays)
            .map_err(component_error(&names[l.from], time_s))?;
        set(instances[l.to].as_mut(), l, v, arrays)
            .map_err(component_error(&names[l.to], time_s))?;
    }
    Ok(())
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
