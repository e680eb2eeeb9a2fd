//! [`FmuInstance`]: what a master needs of one Co-Simulation instance, whatever its FMI version,
//! so that one master loop drives FMI 2.0 and 3.0 FMUs side by side (systems may mix them).
//!
//! The variables are seen as [`Port`]s with a coarse [`PortKind`] (the SSP/OSP connector types
//! Real, Integer, Boolean, plus String); FMI 3.0's finer types are converted at the boundary:
//! Float32 ↔ f64 exactly (f64 → f32 rounds to nearest), the integer types ↔ i64 (a value outside
//! the FMU type's range is refused, never wrapped), Enumeration as Int64. Binary and Clock
//! variables have no port kind the master can exchange or record.

use std::ops::Range;
use std::path::Path;

use fmi_import::fmi3::{Fmu3, Instance3, Variable3, VariableType};
use fmi_import::{
    AnyFmu, Causality, DataType, Fmi2Error, Fmu, InstanceOptions, Instantiated, Stepping,
};

/// The exchangeable kind of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PortKind {
    /// 2.0 Real; 3.0 Float64 and Float32.
    Real,
    /// 2.0 Integer and Enumeration; 3.0 Int8 … UInt64 and Enumeration.
    Integer,
    /// Boolean.
    Boolean,
    /// String.
    String,
    /// 3.0 Binary and Clock: neither exchanged nor recorded.
    Other,
}

/// One variable as the master sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    /// The variable name.
    pub name: String,
    /// Its value reference.
    pub value_reference: u32,
    /// Its causality.
    pub causality: Causality,
    /// Its exchangeable kind.
    pub kind: PortKind,
    /// The FMI type name (`Real`, `Float32`, `UInt8`, …), for messages.
    pub type_name: &'static str,
    /// Scalar elements (1 for a scalar; an FMI 3.0 array's extent at the structural
    /// parameters' start values).
    pub elements: usize,
    /// The key `<ModelStructure>` dependencies use: the 1-based variable index in 2.0, the
    /// value reference in 3.0.
    pub key: u32,
    /// The keys of the inputs an output depends on; `None` = every input (attribute absent).
    pub dependencies: Option<Vec<u32>>,
    /// FMI 3.0: the start value(s) as written (one per array element); empty for 2.0.
    pub start: Vec<String>,
}

/// An FMU loaded from disk, of either version.
#[derive(Debug)]
pub struct LoadedFmu {
    fmu: AnyFmu,
    ports: Vec<Port>,
}

impl LoadedFmu {
    /// Loads the `.fmu` at `path` (FMI 2.0 or 3.0, as its `fmiVersion` says). A 3.0 FMU with
    /// Scheduled Execution only (the Reference FMUs' Clocks) is refused by the importer with
    /// [`Fmi2Error::Unsupported`], naming the model and the reason.
    pub fn from_file(path: &Path) -> Result<Self, Fmi2Error> {
        let fmu = fmi_import::load(path)?;
        let ports = match &fmu {
            AnyFmu::Fmi2(f) => ports2(f),
            AnyFmu::Fmi3(f) => ports3(f),
        };
        Ok(Self { fmu, ports })
    }

    /// `2` or `3`.
    pub fn fmi_major_version(&self) -> u8 {
        match self.fmu {
            AnyFmu::Fmi2(_) => 2,
            AnyFmu::Fmi3(_) => 3,
        }
    }

    /// The model identifier of the Co-Simulation interface.
    pub fn model_identifier(&self) -> &str {
        match &self.fmu {
            AnyFmu::Fmi2(f) => &f.description().co_simulation.model_identifier,
            AnyFmu::Fmi3(f) => &f.description().co_simulation.model_identifier,
        }
    }

    /// Every variable, in file order.
    pub fn ports(&self) -> &[Port] {
        &self.ports
    }

    /// The variable `name`.
    pub fn port(&self, name: &str) -> Option<&Port> {
        self.ports.iter().find(|p| p.name == name)
    }

    /// The FMI 2.0 FMU, if it is one.
    pub fn as_fmi2(&self) -> Option<&Fmu> {
        match &self.fmu {
            AnyFmu::Fmi2(f) => Some(f),
            AnyFmu::Fmi3(_) => None,
        }
    }

    /// The FMI 3.0 FMU, if it is one.
    pub fn as_fmi3(&self) -> Option<&Fmu3> {
        match &self.fmu {
            AnyFmu::Fmi2(_) => None,
            AnyFmu::Fmi3(f) => Some(f),
        }
    }

    /// Instantiates as Co-Simulation.
    pub fn instantiate(
        &self,
        name: &str,
        options: InstanceOptions,
    ) -> Result<Box<dyn FmuInstance>, Fmi2Error> {
        Ok(match &self.fmu {
            AnyFmu::Fmi2(f) => Box::new(Fmi2Instance {
                life: Life2::Instantiated(f.instantiate_with(name, options)?),
                scratch: Vec::new(),
            }),
            AnyFmu::Fmi3(f) => Box::new(Fmi3Instance {
                instance: f.instantiate_with(name, options)?,
                types: self
                    .ports
                    .iter()
                    .map(|p| (p.value_reference, p.type_name, p.elements))
                    .collect(),
                scratch: Scratch::default(),
            }),
        })
    }
}

fn ports2(fmu: &Fmu) -> Vec<Port> {
    let md = fmu.description();
    md.model_variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let key = u32::try_from(i + 1).unwrap_or(u32::MAX);
            let (kind, type_name) = match v.data_type() {
                DataType::Real => (PortKind::Real, "Real"),
                DataType::Integer => (PortKind::Integer, "Integer"),
                DataType::Enumeration => (PortKind::Integer, "Enumeration"),
                DataType::Boolean => (PortKind::Boolean, "Boolean"),
                DataType::String => (PortKind::String, "String"),
            };
            let dependencies = md
                .model_structure
                .outputs
                .iter()
                .find(|u| u.index == key)
                .and_then(|u| u.dependencies.clone());
            Port {
                name: v.name.clone(),
                value_reference: v.value_reference,
                causality: v.causality,
                kind,
                type_name,
                elements: 1,
                key,
                dependencies,
                start: Vec::new(),
            }
        })
        .collect()
}

fn kind3(t: VariableType) -> PortKind {
    match t {
        VariableType::Float32 | VariableType::Float64 => PortKind::Real,
        VariableType::Boolean => PortKind::Boolean,
        VariableType::String => PortKind::String,
        VariableType::Binary | VariableType::Clock => PortKind::Other,
        _ => PortKind::Integer,
    }
}

fn ports3(fmu: &Fmu3) -> Vec<Port> {
    let md = fmu.description();
    md.model_variables
        .iter()
        .map(|v: &Variable3| Port {
            name: v.name.clone(),
            value_reference: v.value_reference,
            causality: v.causality,
            kind: kind3(v.variable_type),
            type_name: v.variable_type.name(),
            elements: md
                .start_element_count(v)
                .and_then(|n| usize::try_from(n).ok())
                .unwrap_or(0),
            key: v.value_reference,
            dependencies: md
                .model_structure
                .outputs
                .iter()
                .find(|u| u.value_reference == v.value_reference)
                .and_then(|u| u.dependencies.clone()),
            start: v.start.clone(),
        })
        .collect()
}

/// What [`FmuInstance::do_step`] reports besides success.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepOutcome {
    /// The FMU asks to end the simulation: 3.0 `terminateSimulation`, or 2.0 `fmi2Discard`
    /// with `fmi2GetBooleanStatus(fmi2Terminated)` true.
    pub terminate_requested: bool,
    /// Where a terminating 2.0 step stopped (`fmi2LastSuccessfulTime`); `None` = t + h.
    pub last_successful_time_s: Option<f64>,
    /// The FMU's last log message with a terminating 2.0 step (what it said with the Discard).
    pub message: Option<String>,
}

/// One Co-Simulation instance of either version, with the lifecycle checked at run time. Value
/// slices hold every element of every referenced variable (arrays in row-major order).
pub trait FmuInstance: Send + std::fmt::Debug {
    /// Setup (2.0: `fmi2SetupExperiment` + `fmi2EnterInitializationMode`; 3.0:
    /// `fmi3EnterInitializationMode(tolerance, start, stop)`).
    fn enter_initialization(&mut self, start_s: f64, stop_s: Option<f64>) -> Result<(), Fmi2Error>;
    /// `ExitInitializationMode`.
    fn exit_initialization(&mut self) -> Result<(), Fmi2Error>;
    /// `DoStep(t, h)`.
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepOutcome, Fmi2Error>;
    /// `Terminate`.
    fn terminate(&mut self) -> Result<(), Fmi2Error>;
    /// Reals (3.0: Float64 or Float32, converted).
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Fmi2Error>;
    /// Sets reals.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Fmi2Error>;
    /// Integers of any width, as i64.
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i64]) -> Result<(), Fmi2Error>;
    /// Sets integers; a value outside the variable's type is refused.
    fn set_integer(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), Fmi2Error>;
    /// Booleans.
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Fmi2Error>;
    /// Sets booleans.
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Fmi2Error>;
    /// Strings.
    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Fmi2Error>;
    /// Sets strings.
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Fmi2Error>;
}

// ===== FMI 2.0 ==================================================================================

/// The 2.0 typestate held at run time.
#[derive(Debug)]
enum Life2 {
    Instantiated(fmi_import::Instance<Instantiated>),
    Initializing(fmi_import::Instance<fmi_import::Initializing>),
    Stepping(fmi_import::Instance<Stepping>),
    Terminated(fmi_import::Instance<fmi_import::Terminated>),
    /// A transition failed: the instance was consumed and freed.
    Gone,
}

#[derive(Debug)]
struct Fmi2Instance {
    life: Life2,
    scratch: Vec<i32>,
}

/// The standard's name of the FMI 2.0 state a `Life2` variant holds, as a literal.
macro_rules! state_name {
    (Instantiated) => {
        "Instantiated"
    };
    (Initializing) => {
        "InitializationMode"
    };
    (Stepping) => {
        "StepComplete"
    };
    (Terminated) => {
        "Terminated"
    };
}

fn wrong2(function: &'static str, life: &Life2, allowed: &'static str) -> Fmi2Error {
    let state = match life {
        Life2::Instantiated(_) => state_name!(Instantiated),
        Life2::Initializing(_) => state_name!(Initializing),
        Life2::Stepping(_) => state_name!(Stepping),
        Life2::Terminated(_) => state_name!(Terminated),
        Life2::Gone => "freed after a failed transition",
    };
    Fmi2Error::WrongState {
        function,
        state,
        allowed,
    }
}

/// Runs `$body` with `$i` bound to the typed instance if the life is one of the states, else
/// returns the wrong-state error of function `$f` (naming the states it allows).
macro_rules! in_state {
    ($self:ident, $f:literal, [$first:ident $(, $state:ident)*], $i:ident => $body:expr) => {
        match &mut $self.life {
            Life2::$first($i) => $body,
            $(Life2::$state($i) => $body,)*
            other => {
                let allowed = concat!(state_name!($first) $(, ", ", state_name!($state))*);
                return Err(wrong2($f, other, allowed));
            }
        }
    };
}

/// Moves the life from `$from` (`$i` binds its typed instance) to the state `$next` evaluates
/// to; in any other state the life is kept and the wrong-state error of `$f` returned. A
/// transition that fails (`?` inside `$next`) leaves `Gone`: the instance was consumed.
macro_rules! transition {
    ($self:ident, $f:literal, $from:ident, $i:pat => $next:expr) => {
        match std::mem::replace(&mut $self.life, Life2::Gone) {
            Life2::$from($i) => {
                $self.life = $next;
                Ok(())
            }
            other => {
                let e = wrong2($f, &other, state_name!($from));
                $self.life = other;
                Err(e)
            }
        }
    };
}

/// `in_state!` for the setters (FMI 2.0: before and during initialization, and stepping).
macro_rules! in_set_state {
    ($self:ident, $f:literal, $i:ident => $body:expr) => {
        in_state!($self, $f, [Instantiated, Initializing, Stepping], $i => $body)
    };
}

/// `in_state!` for the getters (FMI 2.0: from initialization until terminated).
macro_rules! in_get_state {
    ($self:ident, $f:literal, $i:ident => $body:expr) => {
        in_state!($self, $f, [Initializing, Stepping, Terminated], $i => $body)
    };
}

/// A Get/Set pair of `FmuInstance` whose slices the FMI 2.0 instance takes as they are (in the
/// states `in_get_state!` and `in_set_state!` allow).
macro_rules! get_set_unchanged {
    ($get:ident, $set:ident, $t:ty, $get_fn:literal, $set_fn:literal) => {
        fn $get(&mut self, vrs: &[u32], out: &mut [$t]) -> Result<(), Fmi2Error> {
            in_get_state!(self, $get_fn, i => i.$get(vrs, out)?);
            Ok(())
        }

        fn $set(&mut self, vrs: &[u32], values: &[$t]) -> Result<(), Fmi2Error> {
            in_set_state!(self, $set_fn, i => i.$set(vrs, values)?);
            Ok(())
        }
    };
}

fn to_i32(function: &'static str, v: i64) -> Result<i32, Fmi2Error> {
    i32::try_from(v).map_err(|_| Fmi2Error::ContractViolation {
        function,
        problem: "value outside the range of an FMI 2.0 Integer (i32)",
    })
}

impl FmuInstance for Fmi2Instance {
    fn enter_initialization(&mut self, start_s: f64, stop_s: Option<f64>) -> Result<(), Fmi2Error> {
        transition!(self, "fmi2EnterInitializationMode", Instantiated, mut i => {
            i.setup_experiment(None, start_s, stop_s)?;
            Life2::Initializing(i.enter_initialization_mode()?)
        })
    }

    fn exit_initialization(&mut self) -> Result<(), Fmi2Error> {
        transition!(self, "fmi2ExitInitializationMode", Initializing, i => {
            Life2::Stepping(i.exit_initialization_mode()?)
        })
    }

    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepOutcome, Fmi2Error> {
        match &mut self.life {
            Life2::Stepping(i) => match i.do_step(t_s, h_s) {
                Ok(_) => Ok(StepOutcome::default()),
                // FMI 2.0's way to end a simulation: Discard, then the Terminated status (the
                // Reference FMUs' Stair does this; fmpy reads both and stops).
                Err(Fmi2Error::Discard {
                    function,
                    last_message,
                }) => {
                    if i.terminated()? {
                        Ok(StepOutcome {
                            terminate_requested: true,
                            last_successful_time_s: Some(i.last_successful_time()?),
                            message: last_message,
                        })
                    } else {
                        Err(Fmi2Error::Discard {
                            function,
                            last_message,
                        })
                    }
                }
                Err(e) => Err(e),
            },
            other => Err(wrong2("fmi2DoStep", other, "StepComplete")),
        }
    }

    fn terminate(&mut self) -> Result<(), Fmi2Error> {
        transition!(self, "fmi2Terminate", Stepping, i => {
            Life2::Terminated(i.terminate()?)
        })
    }

    get_set_unchanged!(get_real, set_real, f64, "fmi2GetReal", "fmi2SetReal");

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i64]) -> Result<(), Fmi2Error> {
        self.scratch.resize(out.len(), 0);
        let scratch = &mut self.scratch;
        in_get_state!(self, "fmi2GetInteger", i => i.get_integer(vrs, scratch)?);
        for (o, v) in out.iter_mut().zip(scratch.iter()) {
            *o = i64::from(*v);
        }
        Ok(())
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), Fmi2Error> {
        self.scratch.clear();
        for v in values {
            self.scratch.push(to_i32("fmi2SetInteger", *v)?);
        }
        let scratch = &self.scratch;
        in_set_state!(self, "fmi2SetInteger", i => i.set_integer(vrs, scratch)?);
        Ok(())
    }

    get_set_unchanged!(
        get_boolean,
        set_boolean,
        bool,
        "fmi2GetBoolean",
        "fmi2SetBoolean"
    );

    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Fmi2Error> {
        let values = in_get_state!(self, "fmi2GetString", i => i.get_string(vrs)?);
        for (o, v) in out.iter_mut().zip(values) {
            *o = v;
        }
        Ok(())
    }

    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Fmi2Error> {
        in_set_state!(self, "fmi2SetString", i => i.set_string(vrs, values)?);
        Ok(())
    }
}

// ===== FMI 3.0 ==================================================================================

/// Reused conversion buffers (no allocation per step once grown).
#[derive(Debug, Default)]
struct Scratch {
    f32s: Vec<f32>,
}

/// Integer variables up to this many elements convert through the stack (no allocation per
/// step); larger integer arrays through a temporary vector.
const STACK_ELEMENTS: usize = 16;

/// Runs `f` on a scratch buffer of `n` elements: on the stack up to [`STACK_ELEMENTS`], else on
/// the heap.
fn with_buffer<T: Copy + Default, R>(n: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    let mut stack = [T::default(); STACK_ELEMENTS];
    let mut heap = Vec::new();
    let buf = if n <= stack.len() {
        &mut stack[..n]
    } else {
        heap.resize(n, T::default());
        &mut heap[..]
    };
    f(buf)
}

#[derive(Debug)]
struct Fmi3Instance {
    instance: Instance3,
    /// Value reference → (type name, elements), from the ports.
    types: Vec<(u32, &'static str, usize)>,
    scratch: Scratch,
}

/// Each value reference of `vrs` with its type name and the range of its elements in a buffer
/// of `len` values (one for a scalar, the extent for an array), in order; a reference not in the
/// model description, or a buffer too short, is an error naming `function`.
fn spans<'a>(
    types: &'a [(u32, &'static str, usize)],
    function: &'static str,
    vrs: &'a [u32],
    len: usize,
) -> impl Iterator<Item = Result<(u32, &'static str, Range<usize>), Fmi2Error>> + 'a {
    let mut at = 0;
    vrs.iter().map(move |&vr| {
        let (t, n) = types
            .iter()
            .find(|(v, _, _)| *v == vr)
            .map(|(_, t, n)| (*t, *n))
            .ok_or(Fmi2Error::ContractViolation {
                function,
                problem: "value reference not in the model description",
            })?;
        if at + n > len {
            return Err(Fmi2Error::LengthMismatch {
                function,
                references: vrs.len(),
                values: len,
            });
        }
        at += n;
        Ok((vr, t, at - n..at))
    })
}

fn range_error(function: &'static str) -> Fmi2Error {
    Fmi2Error::ContractViolation {
        function,
        problem: "value outside the range of the variable's integer type",
    }
}

/// The FMI 3.0 integer types an `i64` is exchanged as: type name => Rust type, get and set
/// methods of `Instance3`, and the functions a range error names.
macro_rules! int_types {
    ($m:ident) => {
        $m! {
            "Int8" => i8, get_int8, set_int8, "fmi3GetInt8", "fmi3SetInt8";
            "UInt8" => u8, get_uint8, set_uint8, "fmi3GetUInt8", "fmi3SetUInt8";
            "Int16" => i16, get_int16, set_int16, "fmi3GetInt16", "fmi3SetInt16";
            "UInt16" => u16, get_uint16, set_uint16, "fmi3GetUInt16", "fmi3SetUInt16";
            "Int32" => i32, get_int32, set_int32, "fmi3GetInt32", "fmi3SetInt32";
            "UInt32" => u32, get_uint32, set_uint32, "fmi3GetUInt32", "fmi3SetUInt32";
            "Int64" => i64, get_int64, set_int64, "fmi3GetInt64", "fmi3SetInt64";
            "UInt64" => u64, get_uint64, set_uint64, "fmi3GetUInt64", "fmi3SetUInt64";
            "Enumeration" => i64, get_int64, set_int64, "fmi3GetInt64", "fmi3SetInt64";
        }
    };
}

impl FmuInstance for Fmi3Instance {
    fn enter_initialization(&mut self, start_s: f64, stop_s: Option<f64>) -> Result<(), Fmi2Error> {
        self.instance
            .enter_initialization_mode(None, start_s, stop_s)
            .map(|_| ())
    }

    fn exit_initialization(&mut self) -> Result<(), Fmi2Error> {
        self.instance.exit_initialization_mode().map(|_| ())
    }

    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepOutcome, Fmi2Error> {
        let r = self.instance.do_step(t_s, h_s)?;
        Ok(StepOutcome {
            terminate_requested: r.terminate_simulation,
            last_successful_time_s: None,
            message: None,
        })
    }

    fn terminate(&mut self) -> Result<(), Fmi2Error> {
        self.instance.terminate().map(|_| ())
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Fmi2Error> {
        for span in spans(&self.types, "fmi3GetFloat64", vrs, out.len()) {
            let (vr, t, range) = span?;
            let slot = &mut out[range];
            if t == "Float32" {
                self.scratch.f32s.resize(slot.len(), 0.0);
                self.instance.get_float32(&[vr], &mut self.scratch.f32s)?;
                for (o, v) in slot.iter_mut().zip(&self.scratch.f32s) {
                    *o = f64::from(*v);
                }
            } else {
                self.instance.get_float64(&[vr], slot)?;
            }
        }
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Fmi2Error> {
        for span in spans(&self.types, "fmi3SetFloat64", vrs, values.len()) {
            let (vr, t, range) = span?;
            let slot = &values[range];
            if t == "Float32" {
                self.scratch.f32s.clear();
                // Rounds to the nearest f32: FMI 3.0 gives the variable that precision.
                self.scratch.f32s.extend(slot.iter().map(|v| *v as f32));
                self.instance.set_float32(&[vr], &self.scratch.f32s)?;
            } else {
                self.instance.set_float64(&[vr], slot)?;
            }
        }
        Ok(())
    }

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i64]) -> Result<(), Fmi2Error> {
        for span in spans(&self.types, "fmi3GetInt64", vrs, out.len()) {
            let (vr, t, range) = span?;
            let slot = &mut out[range];
            macro_rules! get {
                ($($name:literal => $ty:ty, $get:ident, $set:ident, $get_fn:literal, $set_fn:literal;)*) => {
                    match t {
                        $($name => with_buffer(slot.len(), |buf: &mut [$ty]| {
                            self.instance.$get(&[vr], buf)?;
                            for (o, v) in slot.iter_mut().zip(buf.iter()) {
                                *o = i64::try_from(*v).map_err(|_| range_error($get_fn))?;
                            }
                            Ok::<(), Fmi2Error>(())
                        })?,)*
                        _ => return Err(range_error("fmi3GetInt64")),
                    }
                };
            }
            int_types!(get);
        }
        Ok(())
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), Fmi2Error> {
        for span in spans(&self.types, "fmi3SetInt64", vrs, values.len()) {
            let (vr, t, range) = span?;
            let slot = &values[range];
            macro_rules! set {
                ($($name:literal => $ty:ty, $get:ident, $set:ident, $get_fn:literal, $set_fn:literal;)*) => {
                    match t {
                        $($name => with_buffer(slot.len(), |buf: &mut [$ty]| {
                            for (b, v) in buf.iter_mut().zip(slot) {
                                *b = <$ty>::try_from(*v).map_err(|_| range_error($set_fn))?;
                            }
                            self.instance.$set(&[vr], buf)
                        })?,)*
                        _ => return Err(range_error("fmi3SetInt64")),
                    }
                };
            }
            int_types!(set);
        }
        Ok(())
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Fmi2Error> {
        self.instance.get_boolean(vrs, out).map(|_| ())
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Fmi2Error> {
        self.instance.set_boolean(vrs, values).map(|_| ())
    }

    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Fmi2Error> {
        self.instance.get_string(vrs, out).map(|_| ())
    }

    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Fmi2Error> {
        self.instance.set_string(vrs, values).map(|_| ())
    }
}
