//! The controller behind the FMI functions: parameters, inputs, the core controller and its data.

use exo_control::{
    ActuatorConfig, ControllerConfig, ControllerData, FixedTimeController, FtdoGains, FtoGains,
    LawConfig, NtsmcGains, ObserverConfig, ObserverDiscretization, ObserverKind, PhiKind,
    ReferenceSample, SinusoidReference, SwitchingKind, VariantConfig,
};
use exo_model::{ArmState, ClosedFormArm, JointVector, ModelVariant, PaperConstants, N_JOINTS};
use fmi_export::description::Grid;
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

use crate::MODEL_IDENTIFIER;

const PAPER_CONSTANTS: &str = include_str!("../../../models/constants/paper.toml");
const ARMSTRONG_CONSTANTS: &str = include_str!("../../../models/constants/armstrong.toml");

/// Parameter values, one field per parameter (a [`crate::variables::Slot`] names its field),
/// in the FMU's types: Integer as i32, Boolean as bool. The names are the configuration's
/// ([`ControllerConfig`]); `config` maps them, with the enumerations' codes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Parameters {
    pub(crate) use_internal_reference: bool,
    pub(crate) observer_kind: i32,
    pub(crate) constant_set: i32,
    pub(crate) m1: i32,
    pub(crate) n1: i32,
    pub(crate) m2: i32,
    pub(crate) n2: i32,
    pub(crate) m3: i32,
    pub(crate) n3: i32,
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) eta: f64,
    pub(crate) k1: f64,
    pub(crate) lambda1: f64,
    pub(crate) lambda2: f64,
    pub(crate) p: f64,
    pub(crate) g: f64,
    pub(crate) kf1: f64,
    pub(crate) kf2: f64,
    pub(crate) kf3: f64,
    pub(crate) kf4: f64,
    pub(crate) disturbance_rate_bound: f64,
    pub(crate) w0: [f64; N_JOINTS],
    pub(crate) z0: [f64; N_JOINTS],
    pub(crate) torque_limited: bool,
    pub(crate) tau_max: [f64; N_JOINTS],
    pub(crate) switching: i32,
    pub(crate) phi_form: i32,
    pub(crate) boundary_layer_width: f64,
    pub(crate) super_twisting_k_sqrt: f64,
    pub(crate) super_twisting_k_int: f64,
    pub(crate) phi_epsilon: f64,
    pub(crate) observer_boundary_layer: f64,
}

/// The FMU's message for a configuration error: the FMU's parameters carry the configuration's
/// field names (`n2`, `lambda1`, `boundary_layer_width`), except the torque limits (`tau_max`), so
/// the error names the parameter instead of the scenario's table.
fn parameter_error(e: exo_control::ControlError) -> FmuError {
    use exo_control::ControlError::InvalidGain;
    match e {
        InvalidGain {
            field, rule, got, ..
        } => {
            let name = if field == "torque_limits_nm" {
                "tau_max"
            } else {
                field
            };
            FmuError::error(format!(
                "parameter check failed: invalid gain `{name}`: {rule} (got {got})"
            ))
        }
        other => FmuError::error(format!("parameter check failed: {other}")),
    }
}

/// Input values, in the controller's types, so that an evaluation reads them in place.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Inputs {
    /// q, q̇.
    pub(crate) measured: ArmState,
    /// x_d, ẋ_d, ẍ_d (ignored with `use_internal_reference`).
    pub(crate) reference: ReferenceSample,
}

/// The controller FMU's instance data.
#[derive(Debug, Clone)]
pub struct ControllerFmu {
    pub(crate) parameters: Parameters,
    pub(crate) inputs: Inputs,
    /// Built from the parameters at the end of initialization (or on first use during it).
    pub(crate) controller: Option<FixedTimeController<ClosedFormArm>>,
    /// The paper's reference for `use_internal_reference`, built once: building it takes the
    /// sines and cosines of the joints' phases (five `sincos`).
    pub(crate) internal_reference: SinusoidReference,
    pub(crate) data: ControllerData,
    pub(crate) start_time_s: f64,
    pub(crate) time_s: f64,
    /// A run of equal steps: time = anchor + count · step, as a fixed-step host computes its grid
    /// (k · h), instead of the running sum t + h, which rounds differently every few steps.
    pub(crate) grid: Grid,
}

impl ControllerFmu {
    /// A new instance with the table's start values.
    fn fresh() -> Result<Self, FmuError> {
        let (parameters, inputs) = crate::access::start_values()?;
        let data = ControllerData::new(
            JointVector::from(parameters.w0),
            JointVector::from(parameters.z0),
        );
        Ok(Self {
            parameters,
            inputs,
            controller: None,
            internal_reference: SinusoidReference::paper(),
            data,
            start_time_s: 0.0,
            time_s: 0.0,
            grid: Grid::default(),
        })
    }

    /// Builds and validates the controller from the parameters; the message names the parameter.
    pub(crate) fn build(p: &Parameters) -> Result<FixedTimeController<ClosedFormArm>, FmuError> {
        let text = match p.constant_set {
            1 => PAPER_CONSTANTS,
            2 => ARMSTRONG_CONSTANTS,
            other => {
                return Err(FmuError::error(format!(
                    "parameter `constant_set` must be 1 (paper) or 2 (Armstrong), got {other}"
                )))
            }
        };
        let constants = PaperConstants::from_toml_str(text)
            .map_err(|e| FmuError::error(format!("built-in constant set: {e}")))?;
        for (name, values) in [("w0", &p.w0), ("z0", &p.z0)] {
            if let Some(j) = values.iter().position(|v| !v.is_finite()) {
                return Err(FmuError::error(format!(
                    "parameter `{name}[{}]` must be finite",
                    j + 1
                )));
            }
        }
        let config = Self::config(p)?;
        // Checks g > 4 L (Lemma 2) with the given L.
        config.bounds().map_err(parameter_error)?;
        let nominal = ClosedFormArm::new(ModelVariant::Corrected, &constants);
        config.ntsmc(nominal, false).map_err(parameter_error)
    }

    /// The parameters as the controller's configuration. The enumerations are read with
    /// `from_code`; the variant's gains only where the chosen forms use them (the others keep
    /// their start values and are ignored, as their descriptions say).
    fn config(p: &Parameters) -> Result<ControllerConfig, FmuError> {
        let code = |name: &str, codes: &str, got: i32| {
            FmuError::error(format!("parameter `{name}` must be {codes}, got {got}"))
        };
        let kind = ObserverKind::from_code(p.observer_kind)
            .ok_or_else(|| code("observer_kind", ObserverKind::CODES, p.observer_kind))?;
        let switching = SwitchingKind::from_code(p.switching)
            .ok_or_else(|| code("switching", SwitchingKind::CODES, p.switching))?;
        let phi = PhiKind::from_code(p.phi_form)
            .ok_or_else(|| code("phi_form", PhiKind::CODES, p.phi_form))?;
        let layer = p.observer_boundary_layer;
        if !(layer.is_finite() && layer >= 0.0) {
            return Err(FmuError::error(format!(
                "parameter `observer_boundary_layer` must be finite and ≥ 0 (0: off), got {layer}"
            )));
        }
        let used = |on: bool, x: f64| on.then_some(x);
        Ok(ControllerConfig {
            law: LawConfig::default(),
            gains: NtsmcGains {
                m1: i64::from(p.m1),
                n1: i64::from(p.n1),
                m2: i64::from(p.m2),
                n2: i64::from(p.n2),
                m3: i64::from(p.m3),
                n3: i64::from(p.n3),
                a: p.a,
                b: p.b,
                eta: p.eta,
                k1: p.k1,
            },
            variant: VariantConfig {
                switching,
                boundary_layer_width: used(
                    switching == SwitchingKind::BoundaryLayer,
                    p.boundary_layer_width,
                ),
                super_twisting_k_sqrt: used(
                    switching == SwitchingKind::SuperTwisting,
                    p.super_twisting_k_sqrt,
                ),
                super_twisting_k_int: used(
                    switching == SwitchingKind::SuperTwisting,
                    p.super_twisting_k_int,
                ),
                phi,
                phi_epsilon: used(phi == PhiKind::Smoothed, p.phi_epsilon),
                observer_boundary_layer: used(layer > 0.0, layer),
                observer_discretization: ObserverDiscretization::implied_by(switching),
            },
            observer: ObserverConfig {
                kind,
                disturbance_rate_bound: used(
                    kind == ObserverKind::FixedTime,
                    p.disturbance_rate_bound,
                ),
                fixed_time: Some(FtdoGains {
                    lambda1: p.lambda1,
                    lambda2: p.lambda2,
                    p: p.p,
                    g: p.g,
                }),
                finite_time: Some(FtoGains {
                    kf1: p.kf1,
                    kf2: p.kf2,
                    kf3: p.kf3,
                    kf4: p.kf4,
                }),
            },
            actuator: p.torque_limited.then_some(ActuatorConfig {
                torque_limits_nm: p.tau_max,
            }),
        })
    }

    fn controller(&mut self) -> Result<&FixedTimeController<ClosedFormArm>, FmuError> {
        if self.controller.is_none() {
            self.controller = Some(Self::build(&self.parameters)?);
        }
        self.controller
            .as_ref()
            .ok_or_else(|| FmuError::error("controller not built"))
    }

    /// Computes the outputs from the current inputs if they are out of date (the check inline:
    /// `fmi2DoStep` after the host's Get of τ finds them up to date).
    #[inline]
    pub(crate) fn evaluate(&mut self) -> Result<(), FmuError> {
        if self.data.evaluated {
            return Ok(());
        }
        self.evaluate_now()
    }

    fn evaluate_now(&mut self) -> Result<(), FmuError> {
        let internal = self
            .parameters
            .use_internal_reference
            .then(|| self.internal_reference.sample(self.time_s));
        self.controller()?;
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| FmuError::error("controller not built"))?;
        let reference = internal.as_ref().unwrap_or(&self.inputs.reference);
        controller
            .evaluate(&mut self.data, &self.inputs.measured, reference)
            .map_err(|e| FmuError::error(e.to_string()))?;
        Ok(())
    }
}

fn put_vector(w: &mut StateWriter, v: &JointVector) {
    w.f64s(v.as_slice());
}

fn get_vector(r: &mut StateReader<'_>) -> Result<JointVector, String> {
    let mut v = JointVector::zeros();
    r.f64s(v.as_mut_slice())?;
    Ok(v)
}

impl CoSimulationModel for ControllerFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn guid() -> String {
        crate::description::guid()
    }

    fn instantiate(_context: &InstantiationContext) -> Result<Self, FmuError> {
        Self::fresh()
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        _stop: Option<f64>,
        _tol: Option<f64>,
    ) -> Result<(), FmuError> {
        self.start_time_s = start_time_s;
        self.time_s = start_time_s;
        self.grid = Grid::default();
        self.data.evaluated = false;
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        self.controller()?;
        Ok(())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        let mut value = [0.0];
        self.read_reals(vr, &mut value)?;
        Ok(value[0])
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        Ok(self.write_reals(state, vr, &[value])?)
    }

    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        Ok(self.read_reals(first_vr, out)?)
    }

    fn set_real_run(
        &mut self,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), FmuError> {
        Ok(self.write_reals(state, first_vr, values)?)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        Ok(self.read_integer(vr)?)
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        Ok(self.write_integer(state, vr, value)?)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        Ok(self.read_boolean(vr)?)
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        Ok(self.write_boolean(state, vr, value)?)
    }

    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        self.evaluate()?;
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| FmuError::error("controller not built"))?;
        controller
            .advance(&mut self.data, step_s)
            .map_err(|e| FmuError::error(e.to_string()))?;
        // The host's time (fmi.md §d.9): the grid point anchor + count·h while the host repeats h.
        self.time_s = self.grid.advance(self.time_s, current_time_s, step_s);
        Ok(())
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        *self = Self::fresh()?;
        Ok(())
    }

    fn serialize(&self, w: &mut StateWriter) {
        let p = &self.parameters;
        w.bool(p.use_internal_reference);
        w.i64(i64::from(p.observer_kind));
        w.i64(i64::from(p.constant_set));
        for e in [p.m1, p.n1, p.m2, p.n2, p.m3, p.n3] {
            w.i64(i64::from(e));
        }
        w.f64s(&[p.a, p.b, p.eta, p.k1]);
        w.f64s(&[p.lambda1, p.lambda2, p.p, p.g, p.kf1, p.kf2, p.kf3, p.kf4]);
        w.f64(p.disturbance_rate_bound);
        w.f64s(&p.w0);
        w.f64s(&p.z0);
        w.bool(p.torque_limited);
        w.f64s(&p.tau_max);
        w.i64(i64::from(p.switching));
        w.i64(i64::from(p.phi_form));
        w.f64s(&[
            p.boundary_layer_width,
            p.super_twisting_k_sqrt,
            p.super_twisting_k_int,
            p.phi_epsilon,
            p.observer_boundary_layer,
        ]);
        let i = &self.inputs;
        let (m, r) = (&i.measured, &i.reference);
        for v in [&m.q, &m.qd, &r.q, &r.qd, &r.qdd] {
            put_vector(w, v);
        }
        let d = &self.data;
        for v in [
            &d.observer.w,
            &d.observer.z,
            &d.e1,
            &d.e2,
            &d.s,
            &d.s_o,
            &d.v_o,
            &d.u,
            &d.tau,
            &d.e2_rate_model,
            &d.twisting,
            &d.observer_z_next,
        ] {
            put_vector(w, v);
        }
        w.f64(d.period_s);
        w.u64(d.steps);
        w.bool(d.evaluated);
        w.bool(self.controller.is_some());
        w.f64(self.start_time_s);
        w.f64(self.time_s);
        self.grid.serialize(w);
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let int = |r: &mut StateReader<'_>| -> Result<i32, String> {
            let v = r.i64()?;
            i32::try_from(v).map_err(|_| format!("serialized state: integer {v} out of range"))
        };
        let mut p = self.parameters.clone();
        p.use_internal_reference = r.bool()?;
        p.observer_kind = int(r)?;
        p.constant_set = int(r)?;
        for e in [
            &mut p.m1, &mut p.n1, &mut p.m2, &mut p.n2, &mut p.m3, &mut p.n3,
        ] {
            *e = int(r)?;
        }
        for x in [
            &mut p.a,
            &mut p.b,
            &mut p.eta,
            &mut p.k1,
            &mut p.lambda1,
            &mut p.lambda2,
            &mut p.p,
            &mut p.g,
            &mut p.kf1,
            &mut p.kf2,
            &mut p.kf3,
            &mut p.kf4,
            &mut p.disturbance_rate_bound,
        ] {
            *x = r.f64()?;
        }
        r.f64s(&mut p.w0)?;
        r.f64s(&mut p.z0)?;
        p.torque_limited = r.bool()?;
        r.f64s(&mut p.tau_max)?;
        p.switching = int(r)?;
        p.phi_form = int(r)?;
        for x in [
            &mut p.boundary_layer_width,
            &mut p.super_twisting_k_sqrt,
            &mut p.super_twisting_k_int,
            &mut p.phi_epsilon,
            &mut p.observer_boundary_layer,
        ] {
            *x = r.f64()?;
        }
        let mut i = Inputs::default();
        for v in [
            &mut i.measured.q,
            &mut i.measured.qd,
            &mut i.reference.q,
            &mut i.reference.qd,
            &mut i.reference.qdd,
        ] {
            *v = get_vector(r)?;
        }
        let mut d = ControllerData::default();
        for v in [
            &mut d.observer.w,
            &mut d.observer.z,
            &mut d.e1,
            &mut d.e2,
            &mut d.s,
            &mut d.s_o,
            &mut d.v_o,
            &mut d.u,
            &mut d.tau,
            &mut d.e2_rate_model,
            &mut d.twisting,
            &mut d.observer_z_next,
        ] {
            *v = get_vector(r)?;
        }
        d.period_s = r.f64()?;
        d.steps = r.u64()?;
        d.evaluated = r.bool()?;
        let built = r.bool()?;
        let start = r.f64()?;
        let time = r.f64()?;
        let grid = Grid::deserialize(r)?;
        let controller = if built {
            Some(Self::build(&p).map_err(|e| e.message)?)
        } else {
            None
        };
        *self = Self {
            parameters: p,
            inputs: i,
            controller,
            internal_reference: self.internal_reference,
            data: d,
            start_time_s: start,
            time_s: time,
            grid,
        };
        Ok(())
    }
}
