//! The controller behind the FMI functions: parameters, inputs, the core controller and its data.

use exo_control::{
    ActuatorConfig, ControllerConfig, ControllerData, FixedTimeController, FtdoGains, FtoGains,
    LawConfig, NtsmcGains, ObserverConfig, ObserverDiscretization, ObserverKind, PhiKind,
    ReferenceSample, SinusoidReference, SwitchingKind, VariantConfig,
};
use exo_model::{
    ArmDynamics, ArmStateN, ClosedFormArm, JointVectorN, ModelVariant, PaperConstants, N_JOINTS,
};
use fmi_export::description::{Grid, Table};
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

use crate::variables::{Role, Slot, Variable};
use crate::MODEL_IDENTIFIER;

const PAPER_CONSTANTS: &str = include_str!("../../../models/constants/paper.toml");
const ARMSTRONG_CONSTANTS: &str = include_str!("../../../models/constants/armstrong.toml");

/// Parameter values, one field per parameter (a [`crate::variables::Slot`] names its field),
/// in the FMU's types: Integer as i32, Boolean as bool. The names are the configuration's
/// ([`ControllerConfig`]); `config` maps them, with the enumerations' codes.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters<const N: usize = N_JOINTS> {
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
    pub(crate) w0: [f64; N],
    pub(crate) z0: [f64; N],
    pub(crate) torque_limited: bool,
    pub(crate) tau_max: [f64; N],
    pub(crate) switching: i32,
    pub(crate) phi_form: i32,
    pub(crate) boundary_layer_width: f64,
    pub(crate) super_twisting_k_sqrt: f64,
    pub(crate) super_twisting_k_int: f64,
    pub(crate) phi_epsilon: f64,
    pub(crate) observer_boundary_layer: f64,
}

impl<const N: usize> Parameters<N> {
    /// The parameters of `table` that give the controller `config` with the observer starting
    /// at (`w0`, `z0`); what `config` leaves open (the gains of forms it does not use) keeps the
    /// table's start value. The inverse of the FMU's own mapping: `Controller::build` of the
    /// result builds `config`'s controller.
    pub fn from_config(
        table: &'static Table<Slot>,
        config: &ControllerConfig<N>,
        w0: [f64; N],
        z0: [f64; N],
    ) -> Result<Self, FmuError> {
        let (mut p, _) = crate::access::start_values::<N>(table)?;
        let g = &config.gains;
        let int = |name: &str, value: i64| {
            i32::try_from(value).map_err(|_| {
                FmuError::error(format!(
                    "controller.{name} = {value} does not fit an fmi2Integer"
                ))
            })
        };
        (p.m1, p.n1, p.m2, p.n2) = (
            int("m1", g.m1)?,
            int("n1", g.n1)?,
            int("m2", g.m2)?,
            int("n2", g.n2)?,
        );
        (p.m3, p.n3) = (int("m3", g.m3)?, int("n3", g.n3)?);
        (p.a, p.b, p.eta, p.k1) = (g.a, g.b, g.eta, g.k1);
        let o = &config.observer;
        p.observer_kind = o.kind.code();
        if let Some(f) = o.fixed_time {
            (p.lambda1, p.lambda2, p.p, p.g) = (f.lambda1, f.lambda2, f.p, f.g);
        }
        if let Some(f) = o.finite_time {
            (p.kf1, p.kf2, p.kf3, p.kf4) = (f.kf1, f.kf2, f.kf3, f.kf4);
        }
        if let Some(l) = o.disturbance_rate_bound {
            p.disturbance_rate_bound = l;
        }
        if let Some(actuator) = &config.actuator {
            p.torque_limited = true;
            p.tau_max = actuator.torque_limits_nm;
        }
        let v = &config.variant;
        p.switching = v.switching.code();
        p.phi_form = v.phi.code();
        for (field, value) in [
            (&mut p.boundary_layer_width, v.boundary_layer_width),
            (&mut p.super_twisting_k_sqrt, v.super_twisting_k_sqrt),
            (&mut p.super_twisting_k_int, v.super_twisting_k_int),
            (&mut p.phi_epsilon, v.phi_epsilon),
            (&mut p.observer_boundary_layer, v.observer_boundary_layer),
        ] {
            if let Some(x) = value {
                *field = x;
            }
        }
        (p.w0, p.z0) = (w0, z0);
        Ok(p)
    }

    /// The start values of `table`'s variables.
    pub fn start_values(table: &'static Table<Slot>) -> Result<Self, FmuError> {
        Ok(crate::access::start_values::<N>(table)?.0)
    }

    /// The value of the parameter `v` as the XML writes a start value; an input its
    /// table start value, an output none.
    pub fn value(&self, v: &Variable) -> Option<f64> {
        match v.group.role {
            Role::Output => None,
            Role::Input => v.start(),
            Role::Parameter | Role::Tunable => {
                crate::access::value_of(&mut self.clone(), &mut Inputs::default(), *v)
            }
        }
    }

    /// Sets the parameter `v` to `value` (as the XML writes it); an input or output is refused.
    pub fn set(&mut self, v: &Variable, value: f64) -> Result<(), FmuError> {
        match v.group.role {
            Role::Parameter | Role::Tunable => {
                Ok(crate::access::put(self, &mut Inputs::default(), *v, value)?)
            }
            Role::Input | Role::Output => Err(FmuError::error(format!(
                "`{}` is not a parameter",
                v.name()
            ))),
        }
    }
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
pub(crate) struct Inputs<const N: usize = N_JOINTS> {
    /// q, q̇.
    pub(crate) measured: ArmStateN<N>,
    /// x_d, ẋ_d, ẍ_d (ignored with `use_internal_reference`).
    pub(crate) reference: ReferenceSample<N>,
}

/// What distinguishes one controller FMU from another: its variable table, its nominal model
/// (built from the parameters) and how an instance starts. The paper's FMU is [`PaperNominal`]
/// (the closed form, N = 5); `exo_arm_controller` wraps a URDF arm read from `resources/`.
pub trait Nominal<const N: usize>: Clone + std::fmt::Debug + Sized + 'static {
    /// The nominal model.
    type Arm: ArmDynamics<N> + Clone + std::fmt::Debug;
    /// The variable table (its per-joint groups have N elements).
    fn table() -> &'static Table<Slot>;
    /// The GUID the binary accepts ([`CoSimulationModel::guid`]).
    fn guid() -> String;
    /// The instance's nominal-model source at `fmi2Instantiate`.
    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError>;
    /// The nominal model for these parameters.
    fn nominal(&self, p: &Parameters<N>) -> Result<Self::Arm, FmuError>;
}

/// The paper's FMU: the corrected closed form with the constant set `constant_set`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperNominal;

impl Nominal<N_JOINTS> for PaperNominal {
    type Arm = ClosedFormArm;

    fn table() -> &'static Table<Slot> {
        &crate::variables::TABLE
    }

    fn guid() -> String {
        crate::description::guid()
    }

    fn instantiate(_context: &InstantiationContext) -> Result<Self, FmuError> {
        Ok(Self)
    }

    fn nominal(&self, p: &Parameters) -> Result<ClosedFormArm, FmuError> {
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
        Ok(ClosedFormArm::new(ModelVariant::Corrected, &constants))
    }
}

/// The paper's controller FMU: the closed form, 5 joints.
pub type ControllerFmu = Controller<PaperNominal, N_JOINTS>;

/// A controller FMU's instance data, for N joints and the nominal model of `K`.
#[derive(Debug, Clone)]
pub struct Controller<K: Nominal<N>, const N: usize> {
    pub(crate) kind: K,
    /// The parameters it started with, for `fmi2Reset`.
    pub(crate) initial: Parameters<N>,
    pub(crate) parameters: Parameters<N>,
    pub(crate) inputs: Inputs<N>,
    /// Built from the parameters at the end of initialization (or on first use during it).
    pub(crate) controller: Option<FixedTimeController<K::Arm, N>>,
    /// The paper's reference for `use_internal_reference`, built once: building it takes the
    /// sines and cosines of the joints' phases (five `sincos`).
    pub(crate) internal_reference: SinusoidReference<N>,
    pub(crate) data: ControllerData<N>,
    pub(crate) start_time_s: f64,
    pub(crate) time_s: f64,
    /// A run of equal steps: time = anchor + count · step, as a fixed-step host computes its grid
    /// (k · h), instead of the running sum t + h, which rounds differently every few steps.
    pub(crate) grid: Grid,
}

impl<K: Nominal<N>, const N: usize> Controller<K, N> {
    /// A new instance with the table's start values.
    pub fn fresh(kind: K) -> Result<Self, FmuError> {
        let (parameters, inputs) = crate::access::start_values::<N>(K::table())?;
        Self::with_inputs(kind, parameters, inputs)
    }

    /// The joint count N.
    pub const fn joints(&self) -> usize {
        N
    }

    /// A new instance with these parameters (inputs at their start values, 0); `fmi2Reset`
    /// returns to them.
    pub fn with_parameters(kind: K, parameters: Parameters<N>) -> Result<Self, FmuError> {
        Self::with_inputs(kind, parameters, Inputs::default())
    }

    fn with_inputs(
        kind: K,
        parameters: Parameters<N>,
        inputs: Inputs<N>,
    ) -> Result<Self, FmuError> {
        let data = ControllerData::new(
            JointVectorN::<N>::from(parameters.w0),
            JointVectorN::<N>::from(parameters.z0),
        );
        Ok(Self {
            kind,
            initial: parameters.clone(),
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
    pub(crate) fn build(
        kind: &K,
        p: &Parameters<N>,
    ) -> Result<FixedTimeController<K::Arm, N>, FmuError> {
        let nominal = kind.nominal(p)?;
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
        config.ntsmc(nominal, false).map_err(parameter_error)
    }

    /// The parameters as the controller's configuration. The enumerations are read with
    /// `from_code`; the variant's gains only where the chosen forms use them (the others keep
    /// their start values and are ignored, as their descriptions say).
    fn config(p: &Parameters<N>) -> Result<ControllerConfig<N>, FmuError> {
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

    fn controller(&mut self) -> Result<&FixedTimeController<K::Arm, N>, FmuError> {
        if self.controller.is_none() {
            self.controller = Some(Self::build(&self.kind, &self.parameters)?);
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

fn put_vector<const N: usize>(w: &mut StateWriter, v: &JointVectorN<N>) {
    w.f64s(v.as_slice());
}

fn get_vector<const N: usize>(r: &mut StateReader<'_>) -> Result<JointVectorN<N>, String> {
    let mut v = JointVectorN::<N>::zeros();
    r.f64s(v.as_mut_slice())?;
    Ok(v)
}

impl<K: Nominal<N>, const N: usize> CoSimulationModel for Controller<K, N> {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn guid() -> String {
        K::guid()
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        Self::fresh(K::instantiate(context)?)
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
        *self = Self::with_parameters(self.kind.clone(), self.initial.clone())?;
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
            Some(Self::build(&self.kind, &p).map_err(|e| e.message)?)
        } else {
            None
        };
        *self = Self {
            kind: self.kind.clone(),
            initial: self.initial.clone(),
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
