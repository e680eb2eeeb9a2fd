//! The controller FMU closing the loop around a plant FMU, through `fmi_import` (safe API), in
//! the order of the native loop: read the plant's q, q̇, give them to the controller, read τ, give
//! it to the plant, step both. For the thread and torque-limit checks.

use fmi_import::{Fmi2Error, Fmu, Instance, Stepping};

use crate::fuzz::STEP_S;

/// Joints of the arm.
pub const JOINTS: usize = 5;

/// How one closed-loop run is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopSetup {
    /// The plant's q(0) (rad).
    pub q0: [f64; JOINTS],
    /// Communication steps.
    pub steps: usize,
    /// `tau_max` of the controller with `torque_limited` on, or `None` for no limit.
    pub tau_max: Option<[f64; JOINTS]>,
}

/// What a run produced, sample by sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// q at each communication point (rad), flattened: sample k is `q[5k..5k+5]`.
    pub q: Vec<f64>,
    /// τ applied over each step (N·m), flattened the same way.
    pub tau: Vec<f64>,
}

impl Trace {
    /// Every value's bits, for bit-for-bit comparisons.
    pub fn bits(&self) -> Vec<u64> {
        self.q
            .iter()
            .chain(&self.tau)
            .map(|x| x.to_bits())
            .collect()
    }
}

fn names(base: &str) -> [String; JOINTS] {
    std::array::from_fn(|j| format!("{base}[{}]", j + 1))
}

fn vrs(fmu: &Fmu, base: &str) -> Result<[u32; JOINTS], Fmi2Error> {
    let names = names(base);
    let mut out = [0; JOINTS];
    for (o, n) in out.iter_mut().zip(&names) {
        *o = fmu.vr_by_name(n)?;
    }
    Ok(out)
}

fn start_controller(
    fmu: &Fmu,
    name: &str,
    tau_max: Option<[f64; JOINTS]>,
) -> Result<Instance<Stepping>, Fmi2Error> {
    let mut c = fmu.instantiate(name)?;
    c.set_boolean_by_name("use_internal_reference", true)?;
    if let Some(limits) = tau_max {
        c.set_boolean_by_name("torque_limited", true)?;
        c.set_real(&vrs(fmu, "tau_max")?, &limits)?;
    }
    c.setup_experiment(None, 0.0, None)?;
    c.enter_initialization_mode()?.exit_initialization_mode()
}

fn start_plant(fmu: &Fmu, name: &str, q0: &[f64; JOINTS]) -> Result<Instance<Stepping>, Fmi2Error> {
    let mut p = fmu.instantiate(name)?;
    p.set_real(&vrs(fmu, "q0")?, q0)?;
    p.setup_experiment(None, 0.0, None)?;
    p.enter_initialization_mode()?.exit_initialization_mode()
}

/// Runs the loop; the instances are named after `name`.
pub fn run(
    controller: &Fmu,
    plant: &Fmu,
    name: &str,
    setup: &LoopSetup,
) -> Result<Trace, Fmi2Error> {
    let mut c = start_controller(controller, &format!("{name}-controller"), setup.tau_max)?;
    let mut p = start_plant(plant, &format!("{name}-plant"), &setup.q0)?;
    let (c_q, c_qd, c_tau) = (
        vrs(controller, "q")?,
        vrs(controller, "qd")?,
        vrs(controller, "tau")?,
    );
    let (p_q, p_qd, p_tau) = (vrs(plant, "q")?, vrs(plant, "qd")?, vrs(plant, "tau")?);
    let mut trace = Trace {
        q: Vec::with_capacity(setup.steps * JOINTS),
        tau: Vec::with_capacity(setup.steps * JOINTS),
    };
    let (mut q, mut qd, mut tau) = ([0.0; JOINTS], [0.0; JOINTS], [0.0; JOINTS]);
    for k in 0..setup.steps {
        let t = k as f64 * STEP_S;
        p.get_real(&p_q, &mut q)?;
        p.get_real(&p_qd, &mut qd)?;
        c.set_real(&c_q, &q)?;
        c.set_real(&c_qd, &qd)?;
        c.get_real(&c_tau, &mut tau)?;
        p.set_real(&p_tau, &tau)?;
        c.do_step(t, STEP_S)?;
        p.do_step(t, STEP_S)?;
        trace.q.extend_from_slice(&q);
        trace.tau.extend_from_slice(&tau);
    }
    Ok(trace)
}
