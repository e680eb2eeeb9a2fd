//! Co-simulation masters: a controller FMU, loaded by `fmi_import`, in the sampled-data loop of
//! `exo_sim` ([`FmuController`]) with a native plant or a plant FMU ([`FmuPlant`], so the loop's
//! recorder and metrics are the native simulator's); and a generic fixed-step master for a
//! system of FMUs ([`master`]) described by a [`SystemSpec`] that is written to and read from the
//! OSP and SSP formats ([`system`]).
//!
//! [`FmuController`] adapts an FMU instance to [`exo_sim::SampledController`]: at each communication
//! point the master sets the measured q, q̇ and the reference (x_d, ẋ_d, ẍ_d), reads the direct
//! feedthrough outputs (τ, v_o, s, s_o, e1, e2), holds τ on the plant for one step, then calls
//! `fmi2DoStep(t, T)`. This is the native loop's order, so the same scheme gives the same numbers.
//!
//! Initialization follows fmi.md §b: instantiate, set parameters (Instantiated), setup experiment,
//! enter and exit initialization mode. An `fmi2Discard` or `fmi2Error` stops the run with the FMU's
//! last log message in the error.

use exo_control::{ObserverKind, SinusoidReference};
use exo_model::{ArmState, JointVector, N_JOINTS};
use exo_sim::{ControllerOutput, SampledController, Scenario, SimError};
use fmi_import::{Fmu, Instance, Stepping};

mod error;
pub mod instance;
pub mod master;
mod plant;
pub mod system;

pub use error::CosimError;
pub use instance::{FmuInstance, LoadedFmu, Port, PortKind, StepOutcome};
pub use master::{Master, RunSummary, Scheme, Trace};
pub use plant::FmuPlant;
pub use system::{
    closed_loop, Component, Connection, Endpoint, SspFile, StartValue, SystemSpec, Value, ValueType,
};

/// Value references of one per-joint variable group.
fn joints(fmu: &Fmu, base: &str) -> Result<[u32; N_JOINTS], CosimError> {
    let mut vrs = [0; N_JOINTS];
    for (i, vr) in vrs.iter_mut().enumerate() {
        *vr = fmu.vr_by_name(&format!("{base}[{}]", i + 1))?;
    }
    Ok(vrs)
}

/// The controller FMU as a [`SampledController`].
pub struct FmuController {
    instance: Instance<Stepping>,
    reference: SinusoidReference,
    /// q, qd, q_ref, qd_ref, qdd_ref value references, in that order (25).
    inputs: [u32; 5 * N_JOINTS],
    /// tau, v_o, s, s_o, e1, e2 value references, in that order (30).
    outputs: [u32; 6 * N_JOINTS],
    input_values: [f64; 5 * N_JOINTS],
    output_values: [f64; 6 * N_JOINTS],
}

impl FmuController {
    /// Instantiates the FMU with the scenario's controller: its gains, observer, constant set,
    /// initial observer state and torque limits become FMU parameters; the reference comes in
    /// through the reference inputs.
    pub fn for_scenario(
        fmu: &Fmu,
        scenario: &Scenario,
        constant_set_name: &str,
    ) -> Result<Self, CosimError> {
        let unsupported = |reason: String| CosimError::Unsupported {
            scenario: scenario.id.clone(),
            reason,
        };
        let constant_set = match constant_set_name {
            "paper" => 1,
            "armstrong" => 2,
            other => {
                return Err(unsupported(format!(
                    "nominal constant set `{other}` is not built into the FMU"
                )))
            }
        };
        if scenario.model.nominal_variant != exo_model::ModelVariant::Corrected {
            return Err(unsupported(
                "the FMU's nominal model is the corrected one".into(),
            ));
        }
        if scenario.law.kind != exo_sim::LawKind::Ntsmc {
            return Err(unsupported(format!(
                "law.kind = {:?}: the controller FMU implements the NTSMC",
                scenario.law.kind
            )));
        }
        let mut c = fmu.instantiate(&format!("controller-{}", scenario.id))?;
        let g = &scenario.controller;
        for (name, v) in [
            ("m1", g.m1),
            ("n1", g.n1),
            ("m2", g.m2),
            ("n2", g.n2),
            ("m3", g.m3),
            ("n3", g.n3),
        ] {
            let v = i32::try_from(v).map_err(|_| {
                unsupported(format!(
                    "controller.{name} = {v} does not fit an fmi2Integer"
                ))
            })?;
            c.set_integer_by_name(name, v)?;
        }
        for (name, v) in [("a", g.a), ("b", g.b), ("eta", g.eta), ("k1", g.k1)] {
            c.set_real_by_name(name, v)?;
        }
        let o = &scenario.observer;
        let kind = match o.kind {
            ObserverKind::None => 0,
            ObserverKind::FixedTime => 1,
            ObserverKind::FiniteTime => 2,
        };
        c.set_integer_by_name("observer_kind", kind)?;
        if let Some(f) = o.fixed_time {
            for (name, v) in [
                ("lambda1", f.lambda1),
                ("lambda2", f.lambda2),
                ("p", f.p),
                ("g", f.g),
            ] {
                c.set_real_by_name(name, v)?;
            }
        }
        if let Some(f) = o.finite_time {
            for (name, v) in [
                ("kf1", f.kf1),
                ("kf2", f.kf2),
                ("kf3", f.kf3),
                ("kf4", f.kf4),
            ] {
                c.set_real_by_name(name, v)?;
            }
        }
        if let Some(l) = o.disturbance_rate_bound {
            c.set_real_by_name("disturbance_rate_bound", l)?;
        }
        c.set_integer_by_name("constant_set", constant_set)?;
        c.set_boolean_by_name("use_internal_reference", false)?;
        let init = &scenario.initial_state;
        for i in 0..N_JOINTS {
            c.set_real_by_name(&format!("w0[{}]", i + 1), init.observer_w[i])?;
            c.set_real_by_name(&format!("z0[{}]", i + 1), init.observer_z[i])?;
        }
        if let Some(actuator) = &scenario.actuator {
            c.set_boolean_by_name("torque_limited", true)?;
            for (i, l) in actuator.torque_limits_nm.iter().enumerate() {
                c.set_real_by_name(&format!("tau_max[{}]", i + 1), *l)?;
            }
        }
        let v = &scenario.variant;
        let switching = match v.switching {
            exo_control::SwitchingKind::Sign => 0,
            exo_control::SwitchingKind::BoundaryLayer => 1,
            exo_control::SwitchingKind::SuperTwisting => 2,
        };
        c.set_integer_by_name("switching", switching)?;
        let phi = match v.phi {
            exo_control::PhiKind::Paper => 0,
            exo_control::PhiKind::Smoothed => 1,
        };
        c.set_integer_by_name("phi_form", phi)?;
        for (name, value) in [
            ("boundary_layer_width", v.boundary_layer_width),
            ("super_twisting_k_sqrt", v.super_twisting_k_sqrt),
            ("super_twisting_k_int", v.super_twisting_k_int),
            ("phi_epsilon", v.phi_epsilon),
            ("observer_boundary_layer", v.observer_boundary_layer),
        ] {
            if let Some(x) = value {
                c.set_real_by_name(name, x)?;
            }
        }
        c.setup_experiment(None, 0.0, Some(scenario.duration_s))?;
        let instance = c.enter_initialization_mode()?.exit_initialization_mode()?;

        let mut inputs = [0; 5 * N_JOINTS];
        for (k, base) in ["q", "qd", "q_ref", "qd_ref", "qdd_ref"].iter().enumerate() {
            inputs[k * N_JOINTS..(k + 1) * N_JOINTS].copy_from_slice(&joints(fmu, base)?);
        }
        let mut outputs = [0; 6 * N_JOINTS];
        for (k, base) in ["tau", "v_o", "s", "s_o", "e1", "e2"].iter().enumerate() {
            outputs[k * N_JOINTS..(k + 1) * N_JOINTS].copy_from_slice(&joints(fmu, base)?);
        }
        Ok(Self {
            instance,
            reference: scenario.reference,
            inputs,
            outputs,
            input_values: [0.0; 5 * N_JOINTS],
            output_values: [0.0; 6 * N_JOINTS],
        })
    }
}

fn external(time_s: f64, e: &fmi_import::Fmi2Error) -> SimError {
    SimError::External {
        time_s,
        message: e.to_string(),
    }
}

fn block(values: &[f64], k: usize) -> JointVector {
    JointVector::from_column_slice(&values[k * N_JOINTS..(k + 1) * N_JOINTS])
}

impl SampledController for FmuController {
    fn output(&mut self, t_s: f64, measured: &ArmState) -> Result<ControllerOutput, SimError> {
        let r = self.reference.sample(t_s);
        for (k, v) in [measured.q, measured.qd, r.q, r.qd, r.qdd]
            .iter()
            .enumerate()
        {
            self.input_values[k * N_JOINTS..(k + 1) * N_JOINTS].copy_from_slice(v.as_slice());
        }
        self.instance
            .set_real(&self.inputs, &self.input_values)
            .map_err(|e| external(t_s, &e))?;
        self.instance
            .get_real(&self.outputs, &mut self.output_values)
            .map_err(|e| external(t_s, &e))?;
        let o = &self.output_values;
        Ok(ControllerOutput {
            tau: block(o, 0),
            v_o: block(o, 1),
            s: block(o, 2),
            s_o: block(o, 3),
            e1: block(o, 4),
            e2: block(o, 5),
        })
    }

    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError> {
        self.instance
            .do_step(t_s, dt_s)
            .map(|_| ())
            .map_err(|e| external(t_s, &e))
    }
}
