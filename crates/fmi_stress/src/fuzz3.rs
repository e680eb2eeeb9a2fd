//! A seeded call-sequence fuzzer for FMI 3.0 Co-Simulation FMUs, through their raw C symbols,
//! with its own model of the 3.0 state machine: the Co-Simulation states of the Reference FMUs'
//! masks (`fmi3Functions.c`: EnterInitializationMode in Instantiated, ExitInitializationMode in
//! InitializationMode, DoStep and Terminate in StepMode, Reset and FreeInstance anywhere,
//! GetFloat64/SetFloat64 in Instantiated, InitializationMode, StepMode and Terminated).
//!
//! An allowed call must return OK or Warning (and every Float64 output it reads must be
//! finite); a call the model forbids must return fmi3Error, after which the model is in
//! Terminated (as the Reference FMUs: an fmi3Error leaves Reset, FreeInstance and the FMU-state
//! functions; get/set stay allowed there by their masks). Each disagreement is a violation, reported with the
//! call number, the state and the function. The alphabet is the lifecycle plus Float64 get/set
//! of the model's own variables (start values for inputs), so a violation is a state-machine
//! defect, not a value the model refuses.
//!
//! Two rule sets ([`Rules`]): the Reference FMUs' ([`Rules::Reference`], above), and exofmu's own
//! documented ones ([`Rules::Exofmu`], `fmi_export::mask3`): Get in Initialization, Step and
//! Terminated only, Set in Instantiated, Initialization and Step; `fmi3Terminate` in Terminated is
//! a no-op answered with fmi3Warning (as in FMI 2.0, for hosts that terminate twice); and an
//! illegal call sequence is fmi3Error that leaves the state as it was (the FMI 2.0 layer's rule;
//! FMI 3.0 lets an FMU be more lenient than the standard's importer rules after an error).

#![allow(unsafe_code)]

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::ptr::null;

use fmi_ffi::fmi3 as ffi;
use fmi_ffi::fmi3::{fmi3Instance, fmi3Status};
use fmi_import::fmi3::{Fmu3, ModelDescription3, VariableType};
use fmi_import::Causality;
use rand::{Rng, SeedableRng};

use crate::StressError;

/// The model's states (no instance, then the four Co-Simulation states it reaches).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    None,
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
}

/// The fuzzer's alphabet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Call {
    Instantiate,
    Free,
    EnterInit,
    ExitInit,
    DoStep,
    Terminate,
    Reset,
    Get,
    Set,
}

const CALLS: [Call; 9] = [
    Call::Instantiate,
    Call::Free,
    Call::EnterInit,
    Call::ExitInit,
    Call::DoStep,
    Call::Terminate,
    Call::Reset,
    Call::Get,
    Call::Set,
];

/// What a run found.
#[derive(Debug, Clone, Default)]
pub struct Report3 {
    /// Calls made into the FMU.
    pub calls: u64,
    /// Calls the model forbids (each must have returned fmi3Error).
    pub forbidden: u64,
    /// Disagreements with the model.
    pub violation_count: u64,
    /// The first 20 of them.
    pub violations: Vec<String>,
}

fmi_import::function_table! {
    /// The FMI 3.0 functions the fuzzer calls.
    struct Functions {
        instantiate: ffi::fmi3InstantiateCoSimulationTYPE = "fmi3InstantiateCoSimulation",
        free: ffi::fmi3FreeInstanceTYPE = "fmi3FreeInstance",
        enter_init: ffi::fmi3EnterInitializationModeTYPE = "fmi3EnterInitializationMode",
        exit_init: ffi::fmi3ExitInitializationModeTYPE = "fmi3ExitInitializationMode",
        do_step: ffi::fmi3DoStepTYPE = "fmi3DoStep",
        terminate: ffi::fmi3TerminateTYPE = "fmi3Terminate",
        reset: ffi::fmi3ResetTYPE = "fmi3Reset",
        get: ffi::fmi3GetFloat64TYPE = "fmi3GetFloat64",
        set: ffi::fmi3SetFloat64TYPE = "fmi3SetFloat64",
    }
}

/// A logger that drops every message (the fuzzer judges statuses, not texts).
unsafe extern "C" fn quiet(
    _env: ffi::fmi3InstanceEnvironment,
    _status: fmi3Status,
    _category: ffi::fmi3String,
    _message: ffi::fmi3String,
) {
}

/// Which state-machine rules the fuzzer checks an FMU against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rules {
    /// The Reference FMUs' masks; after fmi3Error the model is in Terminated.
    Reference,
    /// exofmu's FMI 3.0 layer (`fmi_export::mask3`); after an illegal call the state is unchanged.
    Exofmu,
}

/// The model: the state after `call` from `state` if allowed, `None` if forbidden.
fn next(rules: Rules, state: State, call: Call) -> Option<State> {
    use State as S;
    if rules == Rules::Exofmu {
        match (call, state) {
            (Call::Get, S::Instantiated) | (Call::Set, S::Terminated) => return None,
            (Call::Terminate, S::Terminated) => return Some(S::Terminated),
            _ => {}
        }
    }
    match (call, state) {
        (Call::Instantiate, S::None) => Some(S::Instantiated),
        (Call::Instantiate, _) | (_, S::None) => None,
        (Call::Free, _) => Some(S::None),
        (Call::EnterInit, S::Instantiated) => Some(S::InitializationMode),
        (Call::ExitInit, S::InitializationMode) => Some(S::StepMode),
        (Call::DoStep, S::StepMode) => Some(S::StepMode),
        (Call::Terminate, S::StepMode) => Some(S::Terminated),
        (Call::Reset, _) => Some(S::Instantiated),
        (Call::Get | Call::Set, s) => Some(s),
        _ => None,
    }
}

/// The Float64 outputs (value reference, elements) and inputs (value reference, start values)
/// of `md`: what the fuzzer gets and sets.
type Float64Ports = (Vec<(u32, usize)>, Vec<(u32, Vec<f64>)>);

fn float64_ports(md: &ModelDescription3) -> Float64Ports {
    let outputs = md
        .model_variables
        .iter()
        .filter(|v| v.variable_type == VariableType::Float64 && v.causality == Causality::Output)
        .filter_map(|v| {
            Some((
                v.value_reference,
                usize::try_from(md.start_element_count(v)?).ok()?,
            ))
        })
        .collect();
    let inputs = md
        .model_variables
        .iter()
        .filter(|v| v.variable_type == VariableType::Float64 && v.causality == Causality::Input)
        .map(|v| {
            (
                v.value_reference,
                v.start.iter().filter_map(|t| t.parse().ok()).collect(),
            )
        })
        .collect();
    (outputs, inputs)
}

/// One fuzz run's bound functions, the strings `fmi3InstantiateCoSimulation` gets, the live
/// instance (NULL when there is none) and the time the driver keeps for it.
struct Session {
    f: Functions,
    name: CString,
    token: CString,
    resources: CString,
    instance: fmi3Instance,
    t: f64,
    step_s: f64,
    outputs: Vec<(u32, usize)>,
    inputs: Vec<(u32, Vec<f64>)>,
    values: Vec<f64>,
}

impl Session {
    /// Makes call `k`, `call`, in the modelled `state`; a non-finite value read is a violation.
    fn make(
        &mut self,
        k: u64,
        call: Call,
        state: State,
        rng: &mut rand_pcg::Pcg64,
        report: &mut Report3,
    ) -> fmi3Status {
        let f = &self.f;
        let instance = self.instance;
        // SAFETY: `instance` is live whenever state != None (it came from Instantiate and is
        // freed only by Free, after which state is None); pointers passed are to live locals.
        unsafe {
            match call {
                Call::Instantiate => {
                    self.instance = (f.instantiate)(
                        self.name.as_ptr(),
                        self.token.as_ptr(),
                        self.resources.as_ptr(),
                        false,
                        false,
                        false,
                        false,
                        null(),
                        0,
                        std::ptr::null_mut(),
                        Some(quiet),
                        None,
                    );
                    if self.instance.is_null() {
                        fmi3Status::Error
                    } else {
                        fmi3Status::OK
                    }
                }
                Call::Free => {
                    (f.free)(instance);
                    self.instance = std::ptr::null_mut();
                    fmi3Status::OK
                }
                Call::EnterInit => {
                    let s = (f.enter_init)(instance, false, 0.0, 0.0, false, 0.0);
                    // A refused call leaves the FMU's time where it was.
                    if s == fmi3Status::OK || s == fmi3Status::Warning {
                        self.t = 0.0;
                    }
                    s
                }
                Call::ExitInit => (f.exit_init)(instance),
                Call::DoStep => {
                    let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
                    let s = (f.do_step)(
                        instance,
                        self.t,
                        self.step_s,
                        true,
                        &mut a,
                        &mut b,
                        &mut c,
                        &mut last,
                    );
                    if s == fmi3Status::OK || s == fmi3Status::Warning {
                        self.t += self.step_s;
                    }
                    s
                }
                Call::Terminate => (f.terminate)(instance),
                Call::Reset => (f.reset)(instance),
                Call::Get => match self
                    .outputs
                    .get(rng.random_range(0..self.outputs.len().max(1)))
                {
                    Some(&(vr, n)) => {
                        let s = (f.get)(instance, &vr, 1, self.values.as_mut_ptr(), n);
                        if s == fmi3Status::OK && self.values[..n].iter().any(|v| !v.is_finite()) {
                            report.violations.push(format!(
                                "call {k}: fmi3GetFloat64(vr {vr}) in {state:?} returned a non-finite value"
                            ));
                        }
                        s
                    }
                    None => fmi3Status::OK,
                },
                Call::Set => match self
                    .inputs
                    .get(rng.random_range(0..self.inputs.len().max(1)))
                {
                    Some((vr, start)) => (f.set)(instance, vr, 1, start.as_ptr(), start.len()),
                    None => fmi3Status::OK,
                },
            }
        }
    }
}

/// Checks call `k`'s `status` against the rules' `expected` state and moves the model's `state`.
fn judge(
    rules: Rules,
    (k, call, expected, status): (u64, Call, Option<State>, fmi3Status),
    state: &mut State,
    report: &mut Report3,
) {
    let ok = status == fmi3Status::OK || status == fmi3Status::Warning;
    match expected {
        Some(s) if ok => *state = s,
        Some(_) => report.violations.push(format!(
            "call {k}: {call:?} in {state:?} is allowed but returned status {}",
            status.0
        )),
        None => {
            report.forbidden += 1;
            // fmi3Error leaves only Reset, FreeInstance and the FMU-state functions: the
            // Reference FMUs (CALL(Error) in fmi3Functions.c) move to Terminated; exofmu's
            // layer refuses the call and keeps its state.
            if rules == Rules::Reference {
                *state = State::Terminated;
            }
            if status != fmi3Status::Error {
                report.violations.push(format!(
                    "call {k}: {call:?} in {state:?} is forbidden but returned status {} (expected fmi3Error)",
                    status.0
                ));
            }
        }
    }
}

/// Runs `calls` seeded calls against the FMI 3.0 `.fmu` at `path`, stepping by `step_s`.
pub fn run(
    path: &Path,
    seed: u64,
    calls: u64,
    step_s: f64,
    rules: Rules,
) -> Result<Report3, StressError> {
    let fmu = Fmu3::from_file(path).map_err(|source| StressError::Import {
        path: path.to_owned(),
        source,
    })?;
    let md = fmu.description();
    let (outputs, inputs) = float64_ports(md);
    let binary: PathBuf = fmu.binary_path().to_owned();
    let (_library, f) = crate::raw::open_again(&binary, Functions::resolve)?;
    let nul = |what| move |_| StressError::Nul { what };
    let mut session = Session {
        f,
        name: CString::new("fuzz3").map_err(nul("instance name"))?,
        token: CString::new(md.instantiation_token.as_str()).map_err(nul("instantiation token"))?,
        resources: CString::new(fmu.resource_path()).map_err(nul("resource path"))?,
        instance: std::ptr::null_mut(),
        t: 0.0,
        step_s,
        values: vec![0.0; outputs.iter().map(|o| o.1).max().unwrap_or(0)],
        outputs,
        inputs,
    };

    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut report = Report3::default();
    let mut state = State::None;
    for k in 0..calls {
        let call = CALLS[rng.random_range(0..CALLS.len())];
        let expected = next(rules, state, call);
        // Without an instance only Instantiate can be called; with one, Instantiate would make
        // a second instance (allowed by FMI), not a state-machine call: both are skipped.
        if (state == State::None) != (call == Call::Instantiate) {
            continue;
        }
        report.calls += 1;
        let status = session.make(k, call, state, &mut rng, &mut report);
        judge(rules, (k, call, expected, status), &mut state, &mut report);
    }
    report.violation_count = report.violations.len() as u64;
    report.violations.truncate(20);
    if !session.instance.is_null() {
        // SAFETY: live instance, freed once.
        unsafe { (session.f.free)(session.instance) };
    }
    Ok(report)
}
