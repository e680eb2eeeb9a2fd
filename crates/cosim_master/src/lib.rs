//! Co-simulation masters: a controller FMU, loaded by `fmi_import`, in the sampled-data loop of
//! `exo_sim` ([`FmuController`]) with a native plant or a plant FMU ([`FmuPlant`], so the loop's
//! recorder and metrics are the native simulator's); and a generic fixed-step master for a
//! system of FMUs ([`master`]) described by a [`SystemSpec`] that is written to and read from the
//! OSP and SSP formats ([`system`]).
//!
//! [`FmuController`] adapts an FMU instance to [`exo_sim::SampledController`]: at each communication
//! point the master sets the measured q, q̇ and the reference (x_d, ẋ_d, ẍ_d), reads the direct
//! feedthrough outputs (τ, v_o, s, s_o, e1, e2), holds τ on the plant for one step, then calls
//! `fmi2DoStep(t, T)` (`fmi3DoStep` for an FMI 3.0 arm controller). This is the native loop's
//! order, so the same scheme gives the same numbers.
//!
//! Initialization follows fmi.md §b: instantiate, set parameters (Instantiated), setup experiment,
//! enter and exit initialization mode. An `fmi2Discard` or `fmi2Error` stops the run with the FMU's
//! last log message in the error.

use exo_control::{ControllerConfig, ReferenceSample};
use exo_model::{ArmStateN, JointVectorN, N_JOINTS};
use exo_sim::{ControllerOutput, SampledController, Scenario, SimError, TorqueTerms};
use fmi_import::fmi3::{Fmu3, Instance3};
use fmi_import::{Fmu, Instance, Instantiated, Stepping};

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
fn joints<const N: usize>(fmu: &Fmu, base: &str) -> Result<[u32; N], CosimError> {
    let mut vrs = [0; N];
    for (i, vr) in vrs.iter_mut().enumerate() {
        *vr = fmu.vr_by_name(&format!("{base}[{}]", i + 1))?;
    }
    Ok(vrs)
}

/// The controller FMU as a [`SampledController`] of N joints: the paper's `exo_controller`
/// (N = 5, [`Self::for_scenario`]) or an arm's `exo_arm_controller` ([`Self::for_arm_scenario`]),
/// both FMI 2.0, or an arm's FMI 3.0 archive ([`Self::for_fmi3_arm_archive`]).
pub struct FmuController<const N: usize = N_JOINTS> {
    io: ControllerIo<N>,
    /// q, qd, q_ref, qd_ref, qdd_ref, in that order (fixed arrays: no allocation per period).
    input_values: [[f64; N]; 5],
    /// tau, v_o, s, s_o, e1, e2, in that order.
    output_values: [[f64; N]; 6],
}

/// The instance and value references of either FMI version: the one thing that differs between
/// them in the loop (FMI 2.0 names each joint's scalar, FMI 3.0 each Float64 array of N).
enum ControllerIo<const N: usize> {
    Fmi2 {
        instance: Instance<Stepping>,
        /// q, qd, q_ref, qd_ref, qdd_ref value references, in that order (5 N, contiguous).
        inputs: [[u32; N]; 5],
        /// tau, v_o, s, s_o, e1, e2 value references, in that order (6 N, contiguous).
        outputs: [[u32; N]; 6],
    },
    Fmi3 {
        instance: Instance3,
        /// The arrays q, qd, q_ref, qd_ref, qdd_ref.
        inputs: [u32; 5],
        /// The arrays tau, v_o, s, s_o, e1, e2.
        outputs: [u32; 6],
    },
}

impl<const N: usize> ControllerIo<N> {
    /// Sets all inputs in one `fmiXSet…` call.
    fn set_inputs(&mut self, values: &[f64]) -> Result<(), fmi_import::Fmi2Error> {
        match self {
            Self::Fmi2 {
                instance, inputs, ..
            } => instance.set_real(inputs.as_flattened(), values).map(|_| ()),
            Self::Fmi3 {
                instance, inputs, ..
            } => instance.set_float64(inputs, values).map(|_| ()),
        }
    }

    /// Reads all outputs in one `fmiXGet…` call.
    fn get_outputs(&mut self, out: &mut [f64]) -> Result<(), fmi_import::Fmi2Error> {
        match self {
            Self::Fmi2 {
                instance, outputs, ..
            } => instance.get_real(outputs.as_flattened(), out).map(|_| ()),
            Self::Fmi3 {
                instance, outputs, ..
            } => instance.get_float64(outputs, out).map(|_| ()),
        }
    }

    fn do_step(&mut self, t_s: f64, dt_s: f64) -> Result<(), fmi_import::Fmi2Error> {
        match self {
            Self::Fmi2 { instance, .. } => instance.do_step(t_s, dt_s).map(|_| ()),
            Self::Fmi3 { instance, .. } => instance.do_step(t_s, dt_s).map(|_| ()),
        }
    }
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
        Self::instantiate(fmu, scenario, |c| {
            c.set_integer_by_name("constant_set", constant_set)?;
            c.set_boolean_by_name("use_internal_reference", false)?;
            Ok(())
        })
    }
}

impl<const N: usize> FmuController<N> {
    /// Instantiates an arm's controller FMU (`exofmu fmu arm`) with the scenario's controller,
    /// as [`FmuController::for_scenario`] does for the paper's: its nominal model is the arm in
    /// the FMU's `resources/`, the reference comes in through the reference inputs.
    pub fn for_arm_scenario(fmu: &Fmu, scenario: &Scenario<N>) -> Result<Self, CosimError> {
        Self::instantiate(fmu, scenario, |_| Ok(()))
    }

    /// The common part: the checks, the parameters (with `extra`'s), initialization and the
    /// value references.
    fn instantiate(
        fmu: &Fmu,
        scenario: &Scenario<N>,
        extra: impl FnOnce(&mut Instance<Instantiated>) -> Result<(), CosimError>,
    ) -> Result<Self, CosimError> {
        let unsupported = |reason: String| CosimError::Unsupported {
            scenario: scenario.id.clone(),
            reason,
        };
        let control = &scenario.control;
        if control.law.kind != exo_sim::LawKind::Ntsmc {
            return Err(unsupported(format!(
                "law.kind = {:?}: the controller FMU implements the NTSMC",
                control.law.kind
            )));
        }
        // The FMU has no parameter of its own for the observer's discretization: its switching
        // code selects it (ObserverDiscretization::implied_by). A scenario that pairs them
        // otherwise would run another controller in the FMU than natively: refused.
        let v = &control.variant;
        let implied = exo_control::ObserverDiscretization::implied_by(v.switching);
        if v.observer_discretization != implied {
            return Err(unsupported(format!(
                "variant.observer_discretization = {:?} with variant.switching = {:?}: in the FMU the switching code selects the observer's discretization ({implied:?})",
                v.observer_discretization, v.switching
            )));
        }
        let mut c = fmu.instantiate(&format!("controller-{}", scenario.id))?;
        set_controller(&mut c, control).map_err(|e| match e {
            ParameterError::TooWide { name, value } => unsupported(format!(
                "controller.{name} = {value} does not fit an fmi2Integer"
            )),
            ParameterError::Fmu(e) => e,
        })?;
        extra(&mut c)?;
        let init = &scenario.initial_state;
        for i in 0..N {
            c.set_real_by_name(&format!("w0[{}]", i + 1), init.observer_w[i])?;
            c.set_real_by_name(&format!("z0[{}]", i + 1), init.observer_z[i])?;
        }
        c.setup_experiment(None, 0.0, Some(scenario.duration_s))?;
        let instance = c.enter_initialization_mode()?.exit_initialization_mode()?;

        let mut inputs = [[0; N]; 5];
        for (vrs, base) in inputs
            .iter_mut()
            .zip(["q", "qd", "q_ref", "qd_ref", "qdd_ref"])
        {
            *vrs = joints(fmu, base)?;
        }
        let mut outputs = [[0; N]; 6];
        for (vrs, base) in outputs
            .iter_mut()
            .zip(["tau", "v_o", "s", "s_o", "e1", "e2"])
        {
            *vrs = joints(fmu, base)?;
        }
        Ok(Self::with_io(ControllerIo::Fmi2 {
            instance,
            inputs,
            outputs,
        }))
    }

    /// Instantiates an arm's FMI 3.0 controller archive (`exofmu fmu arm`'s `-fmi3.fmu`) with
    /// the start values it was packed with (the parameters of the scenario given to the packer)
    /// and initializes it at t = 0 with stop time `duration_s`.
    pub fn for_fmi3_arm_archive(fmu: &Fmu3, duration_s: f64) -> Result<Self, CosimError> {
        let md = fmu.description();
        // Each name is one Float64 array of N elements (at the structural parameters' start
        // values): another extent would shift every block of the one get/set call.
        let vr = |name: &str| -> Result<u32, CosimError> {
            let v = md
                .variable(name)
                .ok_or_else(|| fmi_import::Fmi2Error::UnknownVariable {
                    name: name.to_owned(),
                })?;
            match md.start_element_count(v) {
                Some(n) if n == N as u64 => Ok(v.value_reference),
                n => Err(CosimError::UnsupportedVariable {
                    component: md.model_name.clone(),
                    variable: name.to_owned(),
                    reason: format!(
                        "has {} elements; a controller of {N} joints needs an array of {N}",
                        n.map_or("an unknown number of".to_owned(), |n| n.to_string())
                    ),
                }),
            }
        };
        let mut inputs = [0; 5];
        for (r, name) in inputs
            .iter_mut()
            .zip(["q", "qd", "q_ref", "qd_ref", "qdd_ref"])
        {
            *r = vr(name)?;
        }
        let mut outputs = [0; 6];
        for (r, name) in outputs
            .iter_mut()
            .zip(["tau", "v_o", "s", "s_o", "e1", "e2"])
        {
            *r = vr(name)?;
        }
        let mut instance = fmu.instantiate("arm-controller-fmi3")?;
        instance.enter_initialization_mode(None, 0.0, Some(duration_s))?;
        instance.exit_initialization_mode()?;
        Ok(Self::with_io(ControllerIo::Fmi3 {
            instance,
            inputs,
            outputs,
        }))
    }

    fn with_io(io: ControllerIo<N>) -> Self {
        Self {
            io,
            input_values: [[0.0; N]; 5],
            output_values: [[0.0; N]; 6],
        }
    }
}

/// Why [`set_controller`] failed.
enum ParameterError {
    /// An exponent does not fit an fmi2Integer.
    TooWide { name: &'static str, value: i64 },
    /// The FMU refused a value.
    Fmu(CosimError),
}

impl<E: Into<CosimError>> From<E> for ParameterError {
    fn from(e: E) -> Self {
        Self::Fmu(e.into())
    }
}

/// Sets the controller FMU's parameters from `config`: each field to the parameter of its name,
/// each enumeration to its code (`exo_control`'s `code()`, which the FMU reads back with
/// `from_code()`). Optional gains that are absent keep the FMU's start values.
fn set_controller<const N: usize>(
    c: &mut Instance<Instantiated>,
    config: &ControllerConfig<N>,
) -> Result<(), ParameterError> {
    let g = &config.gains;
    for (name, value) in [
        ("m1", g.m1),
        ("n1", g.n1),
        ("m2", g.m2),
        ("n2", g.n2),
        ("m3", g.m3),
        ("n3", g.n3),
    ] {
        let v = i32::try_from(value).map_err(|_| ParameterError::TooWide { name, value })?;
        c.set_integer_by_name(name, v)?;
    }
    for (name, v) in [("a", g.a), ("b", g.b), ("eta", g.eta), ("k1", g.k1)] {
        c.set_real_by_name(name, v)?;
    }
    let o = &config.observer;
    c.set_integer_by_name("observer_kind", o.kind.code())?;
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
    if let Some(actuator) = &config.actuator {
        c.set_boolean_by_name("torque_limited", true)?;
        for (i, l) in actuator.torque_limits_nm.iter().enumerate() {
            c.set_real_by_name(&format!("tau_max[{}]", i + 1), *l)?;
        }
    }
    let v = &config.variant;
    c.set_integer_by_name("switching", v.switching.code())?;
    c.set_integer_by_name("phi_form", v.phi.code())?;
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
    Ok(())
}

fn external(time_s: f64, e: &fmi_import::Fmi2Error) -> SimError {
    SimError::External {
        time_s,
        message: e.to_string(),
    }
}

impl<const N: usize> SampledController<N> for FmuController<N> {
    fn output(
        &mut self,
        t_s: f64,
        measured: &ArmStateN<N>,
        r: &ReferenceSample<N>,
    ) -> Result<ControllerOutput<N>, SimError> {
        for (dst, v) in
            self.input_values
                .iter_mut()
                .zip([measured.q, measured.qd, r.q, r.qd, r.qdd])
        {
            dst.copy_from_slice(v.as_slice());
        }
        self.io
            .set_inputs(self.input_values.as_flattened())
            .map_err(|e| external(t_s, &e))?;
        self.io
            .get_outputs(self.output_values.as_flattened_mut())
            .map_err(|e| external(t_s, &e))?;
        let block = |k: usize| JointVectorN::<N>::from(self.output_values[k]);
        Ok(ControllerOutput {
            tau: block(0),
            v_o: block(1),
            s: block(2),
            s_o: block(3),
            e1: block(4),
            e2: block(5),
            // The FMU reports neither the model's rate of e2 nor the parts of τ.
            e2_rate_model: None,
            tau_terms: TorqueTerms::default(),
        })
    }

    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError> {
        self.io.do_step(t_s, dt_s).map_err(|e| external(t_s, &e))
    }
}
