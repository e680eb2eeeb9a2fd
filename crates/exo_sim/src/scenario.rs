//! Scenario files (`models/scenarios/*.toml`): everything one closed-loop run needs, as data.
//!
//! File access stays with the caller: a scenario names its constant files by path, and
//! [`Scenario::build`] takes the parsed constant sets.

use exo_control::{
    ControlLaw, ControllerConfig, ControllerData, FixedTimeBounds, FtdoGains, FtoGains,
    ObserverConfig, ObserverKind, ObserverState, SinusoidReference,
};
use exo_model::{
    ArmDynamics, ArmStateN, ClosedFormArm, JointVectorN, ModelVariant, PaperConstants,
};
use serde::Deserialize;

use crate::closed_loop::{run_closed_loop, LoopSettings, PassiveObserver};
use crate::load::{InteractionTorque, PlantLoad, SinusoidDisturbance};
use crate::plant::{AnalyticPlant, Plant};
use crate::rapier_config::RapierConfig;
use crate::recording::{Recording, Sample};
use crate::sensor::SensorConfig;
use crate::{invalid, SimError};
use std::ops::ControlFlow;

/// Which models the plant and the controller use (`[model]`). Each of the two is either the
/// paper's closed form (`*_constants`, `*_variant`: 5 joints) or a URDF arm (`*_arm_file`: an arm
/// file, which names its URDF and adds armature, reversed joints and gravity; any number of
/// joints from 1 to 7). Exactly one of `plant_constants` and `plant_arm_file`, and one of
/// `nominal_constants` and `nominal_arm_file`, must be given; paths are relative to the scenario
/// file. The variants only apply to the closed form.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// Constant file of the simulated arm (the closed form).
    #[serde(default)]
    pub plant_constants: Option<String>,
    /// Variant of the simulated arm.
    #[serde(default)]
    pub plant_variant: ModelVariant,
    /// Arm file of the simulated arm (a URDF arm, integrated by RK4 or by Rapier).
    #[serde(default)]
    pub plant_arm_file: Option<String>,
    /// Constant file of the controller's nominal model (the closed form).
    #[serde(default)]
    pub nominal_constants: Option<String>,
    /// Variant of the nominal model.
    #[serde(default)]
    pub nominal_variant: ModelVariant,
    /// Arm file of the controller's nominal model (a URDF arm: `exo_rigid::RigidBodyModel`).
    #[serde(default)]
    pub nominal_arm_file: Option<String>,
}

/// One of the two models of `[model]`: the closed form's constant file or a URDF arm's arm file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSource<'a> {
    /// `*_constants`: the paper's closed form (5 joints).
    ClosedForm(&'a str),
    /// `*_arm_file`: a URDF arm.
    ArmFile(&'a str),
}

impl ModelConfig {
    fn source<'a>(
        role: &str,
        constants: &'a Option<String>,
        arm_file: &'a Option<String>,
    ) -> Result<ModelSource<'a>, SimError> {
        match (constants, arm_file) {
            (Some(c), None) => Ok(ModelSource::ClosedForm(c)),
            (None, Some(a)) => Ok(ModelSource::ArmFile(a)),
            (Some(_), Some(_)) => Err(invalid(
                &format!("model.{role}_constants"),
                &format!(
                    "and model.{role}_arm_file both given: the {role} model is either the closed \
                     form or a URDF arm"
                ),
            )),
            (None, None) => Err(invalid(
                &format!("model.{role}_constants"),
                &format!(
                    "missing: give it (the paper's closed form) or model.{role}_arm_file (a URDF arm)"
                ),
            )),
        }
    }

    /// The simulated arm's source.
    pub fn plant(&self) -> Result<ModelSource<'_>, SimError> {
        Self::source("plant", &self.plant_constants, &self.plant_arm_file)
    }

    /// The nominal model's source.
    pub fn nominal(&self) -> Result<ModelSource<'_>, SimError> {
        Self::source("nominal", &self.nominal_constants, &self.nominal_arm_file)
    }

    /// The constant file of the closed-form plant, or an error naming the key.
    pub fn plant_constants_file(&self) -> Result<&str, SimError> {
        match self.plant()? {
            ModelSource::ClosedForm(c) => Ok(c),
            ModelSource::ArmFile(_) => Err(closed_form_only("plant")),
        }
    }

    /// The constant file of the closed-form nominal model, or an error naming the key.
    pub fn nominal_constants_file(&self) -> Result<&str, SimError> {
        match self.nominal()? {
            ModelSource::ClosedForm(c) => Ok(c),
            ModelSource::ArmFile(_) => Err(closed_form_only("nominal")),
        }
    }
}

fn closed_form_only(role: &str) -> SimError {
    invalid(
        &format!("model.{role}_arm_file"),
        &format!(
            "this path takes the paper's closed form only (model.{role}_constants); a URDF arm \
             runs with `exofmu run`"
        ),
    )
}

/// Initial conditions of the arm and the observer.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState<const N: usize = 5> {
    /// x1(0) (rad).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub q_rad: [f64; N],
    /// x2(0) (rad/s).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub qd_rad_per_s: [f64; N],
    /// Observer state w(0) (rad/s).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub observer_w: [f64; N],
    /// Observer integral state z(0) (rad/s²).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub observer_z: [f64; N],
}

fn default_max_abs_q() -> f64 {
    100.0
}

fn default_max_abs_qd() -> f64 {
    1e4
}

/// Discretisation and divergence limits.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Control period T (s): zero-order hold on τ, observer integrated at this rate.
    pub control_period_s: f64,
    /// RK4 plant sub-steps per control period.
    pub plant_substeps: u32,
    /// |q_i| beyond this is divergence (rad).
    #[serde(default = "default_max_abs_q")]
    pub max_abs_q_rad: f64,
    /// |q̇_i| beyond this is divergence (rad/s).
    #[serde(default = "default_max_abs_qd")]
    pub max_abs_qd_rad_per_s: f64,
}

/// Tolerances of the settling metrics.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Bands for the settling time of |e1| (rad); the first is also used for the RMS window.
    pub tracking_tolerances_rad: Vec<f64>,
    /// Band for the settling time of |d − v_o| (rad/s²).
    pub observer_tolerance: f64,
}

/// An observer run alongside the loop without acting on it (`[[passive_observers]]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveObserverConfig<const N: usize = 5> {
    /// Name used in plots and tables.
    pub label: String,
    /// Which observer.
    pub kind: ObserverKind,
    /// w(0) (rad/s).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub initial_w: [f64; N],
    /// z(0) (rad/s²).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub initial_z: [f64; N],
    /// Gains when `kind = "fixed_time"`.
    pub fixed_time: Option<FtdoGains>,
    /// Gains when `kind = "finite_time"`.
    pub finite_time: Option<FtoGains>,
}

/// One closed-loop run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario<const N: usize = 5> {
    /// Short identifier, e.g. `4.1` (the paper's section).
    pub id: String,
    /// One-line title.
    pub title: String,
    /// What the run shows, and the choices made where the paper is silent.
    #[serde(default)]
    pub description: String,
    /// A scenario file this one overrides (resolved by the loader before parsing).
    #[serde(default)]
    pub base: Option<String>,
    /// Run length (s).
    pub duration_s: f64,
    /// Plant and nominal models.
    pub model: ModelConfig,
    /// Initial conditions.
    pub initial_state: InitialState<N>,
    /// Desired trajectory (also the human's intent in τ_h).
    pub reference: SinusoidReference<N>,
    /// τ_d.
    pub disturbance: SinusoidDisturbance<N>,
    /// τ_h gains.
    pub interaction: InteractionTorque<N>,
    /// The controller: the `[law]`, `[controller]`, `[variant]`, `[observer]` and `[actuator]`
    /// tables, at the top level of the file.
    #[serde(flatten)]
    pub control: ControllerConfig<N>,
    /// How the Rapier plant is driven (ignored by the analytic plants).
    #[serde(default)]
    pub rapier: Option<RapierConfig<N>>,
    /// Observers that only watch the loop.
    #[serde(default)]
    pub passive_observers: Vec<PassiveObserverConfig<N>>,
    /// Measurement noise and delay (default: none).
    #[serde(default)]
    pub sensor: SensorConfig,
    /// Discretisation.
    pub simulation: SimulationConfig,
    /// Metric tolerances.
    pub metrics: MetricsConfig,
}

/// A scenario turned into objects, ready to run. `P` is the plant: the scenario's own closed-form
/// arm unless [`Scenario::build_with_plant`] was given another (a rigid-body or Rapier arm); `A`
/// is the nominal model, the closed form unless [`Scenario::build_with_models`] was given another
/// (a URDF arm of `N` joints).
#[derive(Debug, Clone)]
pub struct ClosedLoopSetup<P = AnalyticPlant<ClosedFormArm>, A = ClosedFormArm, const N: usize = 5>
{
    /// The control law with its nominal model.
    pub controller: ControlLaw<A, N>,
    /// Observer initial state.
    pub data: ControllerData<N>,
    /// The plant at its initial state.
    pub plant: P,
    /// Desired trajectory.
    pub reference: SinusoidReference<N>,
    /// Observers that only watch the loop.
    pub passive: Vec<PassiveObserver<N>>,
    /// Loop timing.
    pub settings: LoopSettings,
    /// The paper's fixed-time bounds, when the observer is the FTDO and L is given.
    pub bounds: Option<FixedTimeBounds>,
}

impl<const N: usize, A: ArmDynamics<N>, P: Plant<N>> ClosedLoopSetup<P, A, N> {
    /// Runs the loop to the end without recording, and without the true disturbance d that only a
    /// recording needs (benchmarks); returns the number of samples taken.
    pub fn run_unrecorded(&mut self) -> Result<usize, SimError> {
        let record = self.settings.record_disturbance;
        self.settings.record_disturbance = false;
        let mut samples = 0;
        let result = self.run_until(|_, _| {
            samples += 1;
            ControlFlow::Continue(())
        });
        self.settings.record_disturbance = record;
        result.map(|_| samples)
    }

    /// Runs the loop until `sink` returns `Break` or the end; returns the time of the last sample
    /// taken (s).
    pub fn run_until(
        &mut self,
        sink: impl FnMut(&Sample<N>, &[PassiveObserver<N>]) -> ControlFlow<()>,
    ) -> Result<f64, SimError> {
        crate::closed_loop::run_closed_loop_until(
            &self.controller,
            &mut self.data,
            &mut self.plant,
            &self.reference,
            &mut self.passive,
            &self.settings,
            sink,
        )
    }

    /// Runs the loop to the end and returns every sample.
    pub fn run(&mut self) -> Result<Recording<N>, SimError> {
        run_closed_loop(
            &self.controller,
            &mut self.data,
            &mut self.plant,
            &self.reference,
            &mut self.passive,
            &self.settings,
        )
    }
}

fn check_finite_array(key: &str, values: &[f64]) -> Result<(), SimError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(invalid(&format!("{key}[{i}]"), "must be finite")),
    }
}

fn check_positive(key: &str, v: f64) -> Result<(), SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            key,
            &format!("must be finite and > 0 (got {})", crate::show(v)),
        ))
    }
}

/// Overlays `overlay` on `base`: tables merge key by key, every other value replaces.
pub fn merge_toml(base: &mut toml::Table, overlay: toml::Table) {
    for (key, value) in overlay {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_toml(b, o),
            (_, v) => {
                base.insert(key, v);
            }
        }
    }
}

impl Scenario {
    /// Parses a scenario of the paper's 5 joints from TOML text and checks every rule that does
    /// not need the constants.
    pub fn from_toml_str(text: &str) -> Result<Self, SimError> {
        Self::parse_toml_str(text)
    }

    /// Parses an already merged TOML table of a 5-joint scenario.
    pub fn from_table(table: toml::Table) -> Result<Self, SimError> {
        Self::parse_table(table)
    }

    /// Builds the controller, the scenario's closed-form plant and the loop settings.
    pub fn build(
        &self,
        plant_constants: &PaperConstants,
        nominal_constants: &PaperConstants,
    ) -> Result<ClosedLoopSetup, SimError> {
        let plant = AnalyticPlant::new(
            ClosedFormArm::new(self.model.plant_variant, plant_constants),
            self.plant_load(),
            self.simulation.plant_substeps,
            self.initial_arm_state(),
        );
        self.build_with_plant(nominal_constants, plant)
    }

    /// Builds the controller and loop settings around a plant of the caller's (which should start at
    /// [`Scenario::initial_arm_state`] and carry [`Scenario::plant_load`]).
    pub fn build_with_plant<P: Plant>(
        &self,
        nominal_constants: &PaperConstants,
        plant: P,
    ) -> Result<ClosedLoopSetup<P>, SimError> {
        let nominal = ClosedFormArm::new(self.model.nominal_variant, nominal_constants);
        self.build_with_models(nominal, plant)
    }
}

impl<const N: usize> Scenario<N> {
    /// Parses a scenario of an arm with `N` joints from TOML text (every per-joint list must have
    /// `N` entries) and checks every rule that does not need the models.
    pub fn parse_toml_str(text: &str) -> Result<Self, SimError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| SimError::Parse {
            message: e.to_string(),
        })?;
        Self::parse_table(table)
    }

    /// Parses an already merged TOML table of a scenario of an arm with `N` joints.
    pub fn parse_table(table: toml::Table) -> Result<Self, SimError> {
        let scenario: Self = table
            .try_into()
            .map_err(|e: toml::de::Error| SimError::Parse {
                message: e.to_string(),
            })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Checks ranges and consistency (gains are checked by [`Scenario::build`]).
    pub fn validate(&self) -> Result<(), SimError> {
        check_positive("duration_s", self.duration_s)?;
        let sim = &self.simulation;
        check_positive("simulation.control_period_s", sim.control_period_s)?;
        let periods = self.duration_s / sim.control_period_s;
        if (periods - periods.round()).abs() > 1e-6 * periods.max(1.0) {
            return Err(invalid(
                "simulation.control_period_s",
                &format!(
                    "must divide duration_s = {} into whole periods",
                    crate::show(self.duration_s)
                ),
            ));
        }
        if periods.round() < 1.0 {
            return Err(invalid(
                "simulation.control_period_s",
                &format!(
                    "must not be longer than duration_s = {} (got {})",
                    crate::show(self.duration_s),
                    crate::show(sim.control_period_s)
                ),
            ));
        }
        if sim.plant_substeps == 0 {
            return Err(invalid("simulation.plant_substeps", "must be ≥ 1"));
        }
        check_positive("simulation.max_abs_q_rad", sim.max_abs_q_rad)?;
        check_positive("simulation.max_abs_qd_rad_per_s", sim.max_abs_qd_rad_per_s)?;
        let init = &self.initial_state;
        check_finite_array("initial_state.q_rad", &init.q_rad)?;
        check_finite_array("initial_state.qd_rad_per_s", &init.qd_rad_per_s)?;
        check_finite_array("initial_state.observer_w", &init.observer_w)?;
        check_finite_array("initial_state.observer_z", &init.observer_z)?;
        self.validate_loads()?;
        if self.metrics.tracking_tolerances_rad.is_empty() {
            return Err(invalid(
                "metrics.tracking_tolerances_rad",
                "needs at least one tolerance",
            ));
        }
        for (i, &tol) in self.metrics.tracking_tolerances_rad.iter().enumerate() {
            check_positive(&format!("metrics.tracking_tolerances_rad[{i}]"), tol)?;
        }
        check_positive(
            "metrics.observer_tolerance",
            self.metrics.observer_tolerance,
        )?;
        self.sensor.validate()?;
        let law = &self.control.law;
        if law.is_ntsmc() && (law.kp.is_some() || law.kd.is_some()) {
            return Err(invalid(
                "law.kp",
                "only a baseline law (pd_gravity, computed_torque, pd_gravity_ftdo, computed_torque_ftdo) takes kp and kd",
            ));
        }
        if let Some(rapier) = &self.rapier {
            rapier.validate()?;
        }
        self.model.plant()?;
        self.model.nominal()?;
        for (i, p) in self.passive_observers.iter().enumerate() {
            check_finite_array(&format!("passive_observers[{i}].initial_w"), &p.initial_w)?;
            check_finite_array(&format!("passive_observers[{i}].initial_z"), &p.initial_z)?;
        }
        Ok(())
    }

    /// The reference's, τ_d's and τ_h's parameters are finite (each per joint).
    fn validate_loads(&self) -> Result<(), SimError> {
        let r = &self.reference;
        check_finite_array("reference.amplitude_rad", r.amplitude_rad())?;
        check_finite_array(
            "reference.angular_frequency_rad_per_s",
            &[r.angular_frequency_rad_per_s()],
        )?;
        match r.phase_step_rad() {
            Some(step) => check_finite_array("reference.phase_step_rad", &[step])?,
            None => check_finite_array("reference.phase_rad", &r.phase_rad())?,
        }
        check_finite_array("reference.offset_rad", r.offset_rad())?;
        let d = &self.disturbance;
        check_finite_array("disturbance.amplitude_nm", &d.amplitude_nm)?;
        check_finite_array(
            "disturbance.angular_frequency_rad_per_s",
            &d.angular_frequency_rad_per_s.to_array(),
        )?;
        check_finite_array("disturbance.phase_rad", &d.phase_rad.unwrap_or([0.0; N]))?;
        let h = &self.interaction;
        check_finite_array(
            "interaction.stiffness_nm_per_rad",
            &h.stiffness_nm_per_rad.to_array(),
        )?;
        check_finite_array(
            "interaction.damping_nm_s_per_rad",
            &h.damping_nm_s_per_rad.to_array(),
        )
    }

    /// The fixed-time bounds, if the law is the NTSMC, the observer is the FTDO and
    /// `observer.disturbance_rate_bound` is set.
    pub fn bounds(&self) -> Result<Option<FixedTimeBounds>, SimError> {
        self.control
            .bounds()
            .map_err(|reason| SimError::Config { reason })
    }

    /// τ_d and τ_h as the scenario sets them (the human's intent is the reference).
    pub fn plant_load(&self) -> PlantLoad<N> {
        PlantLoad {
            disturbance: self.disturbance,
            interaction: self.interaction,
            human_intent: self.reference,
        }
    }

    /// The arm's initial state.
    pub fn initial_arm_state(&self) -> ArmStateN<N> {
        ArmStateN {
            q: JointVectorN::from(self.initial_state.q_rad),
            qd: JointVectorN::from(self.initial_state.qd_rad_per_s),
        }
    }

    /// Builds the controller on the nominal model `nominal` (of `N` joints: the closed form, a
    /// URDF arm) and the loop settings around a plant of the caller's (which should start at
    /// [`Scenario::initial_arm_state`] and carry [`Scenario::plant_load`]).
    pub fn build_with_models<A: ArmDynamics<N>, P: Plant<N>>(
        &self,
        nominal: A,
        plant: P,
    ) -> Result<ClosedLoopSetup<P, A, N>, SimError> {
        let config = |reason| SimError::Config { reason };
        let controller = self.control.build(nominal).map_err(config)?;
        let bounds = self.bounds()?;
        let init = &self.initial_state;
        let data = ControllerData::new(
            JointVectorN::from(init.observer_w),
            JointVectorN::from(init.observer_z),
        );
        let passive = self
            .passive_observers
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let observer = ObserverConfig {
                    kind: p.kind,
                    disturbance_rate_bound: None,
                    fixed_time: p.fixed_time,
                    finite_time: p.finite_time,
                }
                .build()
                .map_err(|e| config(e.in_table(&format!("passive_observers[{i}]"))))?;
                let state = ObserverState {
                    w: JointVectorN::from(p.initial_w),
                    z: JointVectorN::from(p.initial_z),
                };
                Ok(PassiveObserver::new(p.label.clone(), observer, state))
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(ClosedLoopSetup {
            controller,
            data,
            plant,
            reference: self.reference,
            passive,
            settings: LoopSettings {
                duration_s: self.duration_s,
                control_period_s: self.simulation.control_period_s,
                max_abs_q_rad: self.simulation.max_abs_q_rad,
                max_abs_qd_rad_per_s: self.simulation.max_abs_qd_rad_per_s,
                sensor: self.sensor,
                record_disturbance: true,
            },
            bounds,
        })
    }
}
