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

use crate::variables::{all, Role, Slot, Type, TABLE};
use crate::MODEL_IDENTIFIER;

const PAPER_CONSTANTS: &str = include_str!("../../../models/constants/paper.toml");
const ARMSTRONG_CONSTANTS: &str = include_str!("../../../models/constants/armstrong.toml");

/// Parameter values (all `fixed`).
#[derive(Debug, Clone, PartialEq)]
struct Parameters {
    use_internal_reference: bool,
    observer_kind: i32,
    constant_set: i32,
    exponents: [i32; 6],
    ntsmc: [f64; 4],
    observer: [f64; 8],
    disturbance_rate_bound: f64,
    w0: [f64; N_JOINTS],
    z0: [f64; N_JOINTS],
    torque_limited: bool,
    tau_max: [f64; N_JOINTS],
    switching: i32,
    phi_form: i32,
    variant: [f64; 5],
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

/// Input values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Inputs {
    q: JointVector,
    qd: JointVector,
    q_ref: JointVector,
    qd_ref: JointVector,
    qdd_ref: JointVector,
}

/// The controller FMU's instance data.
#[derive(Debug, Clone)]
pub struct ControllerFmu {
    parameters: Parameters,
    inputs: Inputs,
    /// Built from the parameters at the end of initialization (or on first use during it).
    controller: Option<FixedTimeController<ClosedFormArm>>,
    /// The paper's reference for `use_internal_reference`, built once: building it takes the
    /// sines and cosines of the joints' phases (five `sincos`).
    internal_reference: SinusoidReference,
    data: ControllerData,
    start_time_s: f64,
    time_s: f64,
    /// A run of equal steps: time = anchor + count · step, as a fixed-step host computes its grid
    /// (k · h), instead of the running sum t + h, which rounds differently every few steps.
    grid: Grid,
}

fn start_values() -> (Parameters, Inputs) {
    let mut p = Parameters {
        use_internal_reference: false,
        observer_kind: 0,
        constant_set: 0,
        exponents: [0; 6],
        ntsmc: [0.0; 4],
        observer: [0.0; 8],
        disturbance_rate_bound: 0.0,
        w0: [0.0; N_JOINTS],
        z0: [0.0; N_JOINTS],
        torque_limited: false,
        tau_max: [0.0; N_JOINTS],
        switching: 0,
        phi_form: 0,
        variant: [0.0; 5],
    };
    let mut inputs = Inputs::default();
    for v in all() {
        if let Some(start) = v.start() {
            // Start values come from the same table as the modelDescription, so they agree.
            let _ = write_slot(&mut p, &mut inputs, v.group.slot, v.joint, start);
        }
    }
    (p, inputs)
}

/// Stores `value` in the slot; inputs and parameters only.
fn write_slot(
    p: &mut Parameters,
    i: &mut Inputs,
    slot: Slot,
    joint: usize,
    value: f64,
) -> Result<(), ()> {
    match slot {
        Slot::Q => i.q[joint] = value,
        Slot::Qd => i.qd[joint] = value,
        Slot::QRef => i.q_ref[joint] = value,
        Slot::QdRef => i.qd_ref[joint] = value,
        Slot::QddRef => i.qdd_ref[joint] = value,
        Slot::UseInternalReference => p.use_internal_reference = value != 0.0,
        Slot::ObserverKind => p.observer_kind = value as i32,
        Slot::ConstantSet => p.constant_set = value as i32,
        Slot::Exponent(k) => p.exponents[k as usize] = value as i32,
        Slot::NtsmcGain(k) => p.ntsmc[k as usize] = value,
        Slot::ObserverGain(k) => p.observer[k as usize] = value,
        Slot::DisturbanceRateBound => p.disturbance_rate_bound = value,
        Slot::W0 => p.w0[joint] = value,
        Slot::Z0 => p.z0[joint] = value,
        Slot::TorqueLimited => p.torque_limited = value != 0.0,
        Slot::TauMax => p.tau_max[joint] = value,
        Slot::Switching => p.switching = value as i32,
        Slot::PhiForm => p.phi_form = value as i32,
        Slot::VariantGain(k) => p.variant[k as usize] = value,
        Slot::Tau | Slot::VO | Slot::S | Slot::SO | Slot::E1 | Slot::E2 => return Err(()),
    }
    Ok(())
}

/// [`write_slot`] for a variable the host sets.
fn store(
    p: &mut Parameters,
    i: &mut Inputs,
    v: &crate::variables::Variable,
    value: f64,
) -> Result<(), FmuError> {
    write_slot(p, i, v.group.slot, v.joint, value)
        .map_err(|()| FmuError::error(format!("`{}` cannot be set", v.name())))
}

impl ControllerFmu {
    fn fresh() -> Self {
        let (parameters, inputs) = start_values();
        let data = ControllerData::new(
            JointVector::from(parameters.w0),
            JointVector::from(parameters.z0),
        );
        Self {
            parameters,
            inputs,
            controller: None,
            internal_reference: SinusoidReference::paper(),
            data,
            start_time_s: 0.0,
            time_s: 0.0,
            grid: Grid::default(),
        }
    }

    /// Builds and validates the controller from the parameters; the message names the parameter.
    fn build(p: &Parameters) -> Result<FixedTimeController<ClosedFormArm>, FmuError> {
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
        let v = &p.variant;
        if !(v[4].is_finite() && v[4] >= 0.0) {
            return Err(FmuError::error(format!(
                "parameter `observer_boundary_layer` must be finite and ≥ 0 (0: off), got {}",
                v[4]
            )));
        }
        let (e, g, o) = (p.exponents.map(i64::from), &p.ntsmc, &p.observer);
        let used = |on: bool, x: f64| on.then_some(x);
        Ok(ControllerConfig {
            law: LawConfig::default(),
            gains: NtsmcGains {
                m1: e[0],
                n1: e[1],
                m2: e[2],
                n2: e[3],
                m3: e[4],
                n3: e[5],
                a: g[0],
                b: g[1],
                eta: g[2],
                k1: g[3],
            },
            variant: VariantConfig {
                switching,
                boundary_layer_width: used(switching == SwitchingKind::BoundaryLayer, v[0]),
                super_twisting_k_sqrt: used(switching == SwitchingKind::SuperTwisting, v[1]),
                super_twisting_k_int: used(switching == SwitchingKind::SuperTwisting, v[2]),
                phi,
                phi_epsilon: used(phi == PhiKind::Smoothed, v[3]),
                observer_boundary_layer: used(v[4] > 0.0, v[4]),
                observer_discretization: ObserverDiscretization::implied_by(switching),
            },
            observer: ObserverConfig {
                kind,
                disturbance_rate_bound: used(
                    kind == ObserverKind::FixedTime,
                    p.disturbance_rate_bound,
                ),
                fixed_time: Some(FtdoGains {
                    lambda1: o[0],
                    lambda2: o[1],
                    p: o[2],
                    g: o[3],
                }),
                finite_time: Some(FtoGains {
                    kf1: o[4],
                    kf2: o[5],
                    kf3: o[6],
                    kf4: o[7],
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

    fn reference(&self) -> ReferenceSample {
        if self.parameters.use_internal_reference {
            self.internal_reference.sample(self.time_s)
        } else {
            ReferenceSample {
                q: self.inputs.q_ref,
                qd: self.inputs.qd_ref,
                qdd: self.inputs.qdd_ref,
            }
        }
    }

    /// Computes the outputs from the current inputs if they are out of date.
    fn evaluate(&mut self) -> Result<(), FmuError> {
        if self.data.evaluated {
            return Ok(());
        }
        let measured = ArmState {
            q: self.inputs.q,
            qd: self.inputs.qd,
        };
        let reference = self.reference();
        self.controller()?;
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| FmuError::error("controller not built"))?;
        controller
            .evaluate(&mut self.data, &measured, &reference)
            .map_err(|e| FmuError::error(e.to_string()))?;
        Ok(())
    }

    fn read(&mut self, vr: u32, ty: Type) -> Result<f64, FmuError> {
        let v = TABLE.typed(vr, ty)?;
        if v.group.role == Role::Output {
            self.evaluate()?;
        }
        let (p, i, d, j) = (&self.parameters, &self.inputs, &self.data, v.joint);
        Ok(match v.group.slot {
            Slot::Q => i.q[j],
            Slot::Qd => i.qd[j],
            Slot::QRef => i.q_ref[j],
            Slot::QdRef => i.qd_ref[j],
            Slot::QddRef => i.qdd_ref[j],
            Slot::Tau => d.tau[j],
            Slot::VO => d.v_o[j],
            Slot::S => d.s[j],
            Slot::SO => d.s_o[j],
            Slot::E1 => d.e1[j],
            Slot::E2 => d.e2[j],
            Slot::UseInternalReference => f64::from(u8::from(p.use_internal_reference)),
            Slot::ObserverKind => f64::from(p.observer_kind),
            Slot::ConstantSet => f64::from(p.constant_set),
            Slot::Exponent(k) => f64::from(p.exponents[k as usize]),
            Slot::NtsmcGain(k) => p.ntsmc[k as usize],
            Slot::ObserverGain(k) => p.observer[k as usize],
            Slot::DisturbanceRateBound => p.disturbance_rate_bound,
            Slot::W0 => p.w0[j],
            Slot::Z0 => p.z0[j],
            Slot::TorqueLimited => f64::from(u8::from(p.torque_limited)),
            Slot::TauMax => p.tau_max[j],
            Slot::Switching => f64::from(p.switching),
            Slot::PhiForm => f64::from(p.phi_form),
            Slot::VariantGain(k) => p.variant[k as usize],
        })
    }

    fn write(&mut self, state: ModelState, vr: u32, ty: Type, value: f64) -> Result<(), FmuError> {
        let v = TABLE.typed(vr, ty)?;
        v.check_settable(state)?;
        if !value.is_finite() {
            // Refused when set, so a NaN never reaches the law and no output is ever NaN.
            let name = v.name();
            return Err(FmuError::error(format!(
                "non-finite {name} = {value}: `{name}` must be finite"
            )));
        }
        match v.group.role {
            Role::Tunable if state == ModelState::STEP_COMPLETE => {
                // Validate the new gain before it takes effect; the observer keeps its state.
                let mut candidate = self.parameters.clone();
                store(&mut candidate, &mut self.inputs, &v, value)?;
                let controller = Self::build(&candidate).map_err(|e| {
                    FmuError::error(format!("`{}` = {value} refused: {}", v.name(), e.message))
                })?;
                self.parameters = candidate;
                self.controller = Some(controller);
                self.data.evaluated = false;
                return Ok(());
            }
            Role::Parameter | Role::Tunable => {
                // Before stepping: takes effect when the controller is built; the observer restarts
                // from w0, z0.
                self.controller = None;
                store(&mut self.parameters, &mut self.inputs, &v, value)?;
                self.data = ControllerData::new(
                    JointVector::from(self.parameters.w0),
                    JointVector::from(self.parameters.z0),
                );
            }
            Role::Input | Role::Output => {
                store(&mut self.parameters, &mut self.inputs, &v, value)?;
                self.data.evaluated = false;
            }
        }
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
        Ok(Self::fresh())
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
        self.read(vr, Type::Real)
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        self.write(state, vr, Type::Real, value)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        Ok(self.read(vr, Type::Integer)? as i32)
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        self.write(state, vr, Type::Integer, f64::from(value))
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        Ok(self.read(vr, Type::Boolean)? != 0.0)
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        self.write(state, vr, Type::Boolean, f64::from(u8::from(value)))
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
        *self = Self::fresh();
        Ok(())
    }

    fn serialize(&self, w: &mut StateWriter) {
        let p = &self.parameters;
        w.bool(p.use_internal_reference);
        w.i64(i64::from(p.observer_kind));
        w.i64(i64::from(p.constant_set));
        for e in p.exponents {
            w.i64(i64::from(e));
        }
        w.f64s(&p.ntsmc);
        w.f64s(&p.observer);
        w.f64(p.disturbance_rate_bound);
        w.f64s(&p.w0);
        w.f64s(&p.z0);
        w.bool(p.torque_limited);
        w.f64s(&p.tau_max);
        w.i64(i64::from(p.switching));
        w.i64(i64::from(p.phi_form));
        w.f64s(&p.variant);
        let i = &self.inputs;
        for v in [&i.q, &i.qd, &i.q_ref, &i.qd_ref, &i.qdd_ref] {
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
        for e in &mut p.exponents {
            *e = int(r)?;
        }
        r.f64s(&mut p.ntsmc)?;
        r.f64s(&mut p.observer)?;
        p.disturbance_rate_bound = r.f64()?;
        r.f64s(&mut p.w0)?;
        r.f64s(&mut p.z0)?;
        p.torque_limited = r.bool()?;
        r.f64s(&mut p.tau_max)?;
        p.switching = int(r)?;
        p.phi_form = int(r)?;
        r.f64s(&mut p.variant)?;
        let mut i = Inputs::default();
        for v in [
            &mut i.q,
            &mut i.qd,
            &mut i.q_ref,
            &mut i.qd_ref,
            &mut i.qdd_ref,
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
