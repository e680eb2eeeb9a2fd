//! The controller behind the FMI functions: its nominal model ([`Nominal`]), the core controller
//! built from the parameters, and its evaluation; get/set are `access`, the FMI model (lifecycle,
//! FMU states) `fmu`.

use exo_control::{
    ActuatorConfig, ControllerConfig, ControllerData, FixedTimeController, FtdoGains, FtoGains,
    LawConfig, NtsmcGains, ObserverConfig, ObserverDiscretization, ObserverKind, PhiKind,
    SinusoidReference, SwitchingKind, VariantConfig,
};
use exo_model::{ArmDynamics, ClosedFormArm, JointVectorN, ModelVariant, PaperConstants, N_JOINTS};
use fmi_export::description::{Grid, Table};
use fmi_export::{FmuError, InstantiationContext};

use crate::parameters::{start_values, Inputs, Parameters};
use crate::variables::Slot;

const PAPER_CONSTANTS: &str = include_str!("../../../models/constants/paper.toml");
const ARMSTRONG_CONSTANTS: &str = include_str!("../../../models/constants/armstrong.toml");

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

/// What distinguishes one controller FMU from another: its variable table, its nominal model
/// (built from the parameters) and how an instance starts. The paper's FMU is [`PaperNominal`]
/// (the closed form, N = 5); `exo_arm_controller` wraps a URDF arm read from `resources/`.
pub trait Nominal<const N: usize>: Clone + std::fmt::Debug + Sized + 'static {
    /// The nominal model.
    type Arm: ArmDynamics<N> + Clone + std::fmt::Debug;
    /// The variable table (its per-joint groups have N elements).
    fn table() -> &'static Table<Slot>;
    /// The GUID the binary accepts ([`fmi_export::CoSimulationModel::guid`]).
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
        let (parameters, inputs) = start_values::<N>(K::table())?;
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

    pub(crate) fn controller(&mut self) -> Result<&FixedTimeController<K::Arm, N>, FmuError> {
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
