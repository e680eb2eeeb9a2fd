//! [`PlantFmu`]: parameters, inputs, the plant, the host's grid; get/set, doStep and FMU states,
//! generic over the plant ([`PlantKind`]).

use std::fmt::Debug;

use exo_control::{SinusoidParameters, SinusoidReference};
use exo_model::{ArmState, JointVector, N_JOINTS};
use exo_sim::{InteractionTorque, Plant, PlantLoad, SimError, SinusoidDisturbance};
use fmi_export::description::{Grid, ModelDescription, Table, Type, Variable};
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

use crate::variables::{self, Slot, UNITS};

/// Default communication step (s): the control period of scenario 4.1.
pub const DEFAULT_STEP_S: f64 = 1.25e-4;

/// What makes one plant FMU: its identity, its variable table and how its plant is built.
pub trait PlantKind: 'static {
    /// The `modelIdentifier`.
    const MODEL_IDENTIFIER: &'static str;
    /// The modelDescription's `description` attribute.
    const DESCRIPTION: &'static str;
    /// What the FMU reads at instantiation (the arm files of the Rapier FMU).
    type Resources: Clone + Debug;
    /// The plant (`Clone` is the FMU state).
    type Engine: Plant + Clone + Debug;

    /// The variables: [`variables::groups`] with this FMU's Integer parameters.
    fn table() -> &'static Table<Slot>;

    /// Reads the resources; an error names the file.
    fn load_resources(context: &InstantiationContext) -> Result<Self::Resources, FmuError>;

    /// Checks the FMU's Integer parameter `k` when the host sets it; the message names the rule.
    fn check_engine_parameter(k: u8, value: i32) -> Result<(), String>;

    /// The plant from the parameters, at `state` and plant time `time_s` (the experiment's start
    /// time, or a restored FMU state's time).
    fn build(
        resources: &Self::Resources,
        parameters: &Parameters,
        state: ArmState,
        time_s: f64,
    ) -> Result<Self::Engine, FmuError>;
}

/// The modelDescription of a plant FMU.
pub fn description<K: PlantKind>() -> ModelDescription<Slot> {
    ModelDescription {
        model_identifier: K::MODEL_IDENTIFIER,
        description: K::DESCRIPTION,
        version: env!("CARGO_PKG_VERSION"),
        units: &UNITS,
        default_experiment: [0.0, 10.0, DEFAULT_STEP_S],
        table: K::table(),
        output_dependencies: output_dependencies::<K>,
        initial_dependencies: initial_dependencies::<K>,
    }
}

fn initial_dependencies<K: PlantKind>(v: &Variable<Slot>) -> Vec<usize> {
    variables::initial_dependencies(K::table(), v)
}

fn output_dependencies<K: PlantKind>(v: &Variable<Slot>) -> Vec<usize> {
    variables::output_dependencies(K::table(), v)
}

/// Parameter values (all `fixed`), as set by the host.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    /// q(0) (rad).
    pub q0: [f64; N_JOINTS],
    /// q̇(0) (rad/s).
    pub qd0: [f64; N_JOINTS],
    /// A_i of τ_d (N·m).
    pub disturbance_amplitude: [f64; N_JOINTS],
    /// ω of τ_d (rad/s).
    pub disturbance_frequency: f64,
    /// k_s (N·m/rad).
    pub stiffness: f64,
    /// k_d (N·m·s/rad).
    pub damping: f64,
    /// Human intent: amplitude, frequency, phase step, offset.
    pub intent: [f64; 4],
    /// Divergence bound on |q_i| (rad).
    pub max_abs_q: f64,
    /// Divergence bound on |q̇_i| (rad/s).
    pub max_abs_qd: f64,
    /// The FMU's own Integer parameters ([`Slot::Engine`]).
    pub engine: [i32; 2],
}

impl Parameters {
    /// τ_d and τ_h as [`exo_sim::Scenario::plant_load`] builds them.
    pub fn load(&self) -> PlantLoad {
        let [amplitude_rad, angular_frequency_rad_per_s, phase_step_rad, offset_rad] = self.intent;
        PlantLoad {
            disturbance: SinusoidDisturbance::uniform(
                self.disturbance_amplitude,
                self.disturbance_frequency,
            ),
            interaction: InteractionTorque::uniform(self.stiffness, self.damping),
            human_intent: SinusoidReference::new(SinusoidParameters {
                amplitude_rad,
                angular_frequency_rad_per_s,
                phase_step_rad,
                offset_rad,
            }),
        }
    }

    /// The initial state.
    pub fn initial_state(&self) -> ArmState {
        ArmState {
            q: JointVector::from(self.q0),
            qd: JointVector::from(self.qd0),
        }
    }

    fn slot_mut(&mut self, slot: Slot, joint: usize) -> Option<&mut f64> {
        Some(match slot {
            Slot::Q0 => &mut self.q0[joint],
            Slot::Qd0 => &mut self.qd0[joint],
            Slot::DisturbanceAmplitude => &mut self.disturbance_amplitude[joint],
            Slot::DisturbanceFrequency => &mut self.disturbance_frequency,
            Slot::Stiffness => &mut self.stiffness,
            Slot::Damping => &mut self.damping,
            Slot::Intent(k) => self.intent.get_mut(k as usize)?,
            Slot::MaxAbsQ => &mut self.max_abs_q,
            Slot::MaxAbsQd => &mut self.max_abs_qd,
            Slot::Tau | Slot::TauD | Slot::Q | Slot::Qd | Slot::Qdd | Slot::Engine(_) => {
                return None
            }
        })
    }

    fn write_f64s(&self, w: &mut StateWriter) {
        w.f64s(&self.q0);
        w.f64s(&self.qd0);
        w.f64s(&self.disturbance_amplitude);
        w.f64s(&[self.disturbance_frequency, self.stiffness, self.damping]);
        w.f64s(&self.intent);
        w.f64s(&[self.max_abs_q, self.max_abs_qd]);
        for e in self.engine {
            w.i64(i64::from(e));
        }
    }

    fn read(r: &mut StateReader<'_>) -> Result<Self, String> {
        let mut p = Self::zeros();
        r.f64s(&mut p.q0)?;
        r.f64s(&mut p.qd0)?;
        r.f64s(&mut p.disturbance_amplitude)?;
        let mut scalars = [0.0; 3];
        r.f64s(&mut scalars)?;
        [p.disturbance_frequency, p.stiffness, p.damping] = scalars;
        r.f64s(&mut p.intent)?;
        let mut bounds = [0.0; 2];
        r.f64s(&mut bounds)?;
        [p.max_abs_q, p.max_abs_qd] = bounds;
        for e in &mut p.engine {
            let v = r.i64()?;
            *e = i32::try_from(v)
                .map_err(|_| format!("serialized state: integer {v} out of range"))?;
        }
        Ok(p)
    }

    fn zeros() -> Self {
        Self {
            q0: [0.0; N_JOINTS],
            qd0: [0.0; N_JOINTS],
            disturbance_amplitude: [0.0; N_JOINTS],
            disturbance_frequency: 0.0,
            stiffness: 0.0,
            damping: 0.0,
            intent: [0.0; 4],
            max_abs_q: 0.0,
            max_abs_qd: 0.0,
            engine: [0; 2],
        }
    }

    /// The start values of the table (the same numbers as the modelDescription's).
    pub fn start_values(table: &Table<Slot>) -> Self {
        let mut p = Self::zeros();
        for v in table.all() {
            if let Some(start) = v.start() {
                match v.group.slot {
                    Slot::Engine(k) => {
                        if let Some(e) = p.engine.get_mut(k as usize) {
                            *e = start as i32;
                        }
                    }
                    slot => {
                        if let Some(x) = p.slot_mut(slot, v.joint) {
                            *x = start;
                        }
                    }
                }
            }
        }
        p
    }
}

/// A plant FMU instance: parameters, inputs, the plant (built at the end of initialization) and
/// the host's clock.
pub struct PlantFmu<K: PlantKind> {
    parameters: Parameters,
    tau: JointVector,
    tau_d: JointVector,
    resources: K::Resources,
    plant: Option<K::Engine>,
    time_s: f64,
    grid: Grid,
}

impl<K: PlantKind> Clone for PlantFmu<K> {
    fn clone(&self) -> Self {
        Self {
            parameters: self.parameters.clone(),
            tau: self.tau,
            tau_d: self.tau_d,
            resources: self.resources.clone(),
            plant: self.plant.clone(),
            time_s: self.time_s,
            grid: self.grid,
        }
    }
}

impl<K: PlantKind> Debug for PlantFmu<K> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct(K::MODEL_IDENTIFIER)
            .field("time_s", &self.time_s)
            .field("plant", &self.plant)
            .finish_non_exhaustive()
    }
}

fn not_finite(v: &Variable<Slot>, value: f64) -> FmuError {
    FmuError::error(format!("`{}` must be finite, got {value}", v.name()))
}

impl<K: PlantKind> PlantFmu<K> {
    fn fresh(resources: K::Resources) -> Self {
        Self {
            parameters: Parameters::start_values(K::table()),
            tau: JointVector::zeros(),
            tau_d: JointVector::zeros(),
            resources,
            plant: None,
            time_s: 0.0,
            grid: Grid::default(),
        }
    }

    /// The plant, if built (after initialization).
    pub fn plant(&self) -> Option<&K::Engine> {
        self.plant.as_ref()
    }

    fn state(&self) -> ArmState {
        self.plant
            .as_ref()
            .map_or_else(|| self.parameters.initial_state(), Plant::state)
    }

    fn read(&mut self, vr: u32, ty: Type) -> Result<f64, FmuError> {
        let v = K::table().typed(vr, ty)?;
        let j = v.joint;
        Ok(match v.group.slot {
            Slot::Tau => self.tau[j],
            Slot::TauD => self.tau_d[j],
            Slot::Q => self.state().q[j],
            Slot::Qd => self.state().qd[j],
            Slot::Qdd => {
                // Also in initialization mode: the plant is built from the parameters set so far.
                self.build()?;
                let net = self.tau - self.tau_d;
                let plant = self
                    .plant
                    .as_mut()
                    .ok_or_else(|| FmuError::error("no plant"))?;
                let qdd = plant
                    .acceleration(&net)
                    .map_err(|e| FmuError::error(e.to_string()))?[j];
                // Finite inputs can still overflow (tau = 1e308, tau_d = -1e308): never an OK NaN.
                if !qdd.is_finite() {
                    return Err(FmuError::error(format!(
                        "`{}` = {qdd} is not finite: the input torque tau - tau_d = {} overflows the acceleration",
                        v.name(),
                        net[j]
                    )));
                }
                qdd
            }
            Slot::Engine(k) => f64::from(self.parameters.engine[k as usize]),
            // One accessor for get and set: a copy of the parameters is cheap.
            slot => self
                .parameters
                .clone()
                .slot_mut(slot, j)
                .map(|x| *x)
                .ok_or_else(|| FmuError::unknown_variable("Real", vr))?,
        })
    }

    fn write_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        let v = K::table().typed(vr, Type::Real)?;
        v.check_settable(state)?;
        if !value.is_finite() {
            return Err(not_finite(&v, value));
        }
        match v.group.slot {
            Slot::Tau => self.tau[v.joint] = value,
            Slot::TauD => self.tau_d[v.joint] = value,
            slot => {
                if matches!(slot, Slot::MaxAbsQ | Slot::MaxAbsQd) && value <= 0.0 {
                    return Err(FmuError::error(format!(
                        "`{}` must be > 0, got {value}",
                        v.name()
                    )));
                }
                let x = self
                    .parameters
                    .slot_mut(slot, v.joint)
                    .ok_or_else(|| FmuError::error(format!("`{}` cannot be set", v.name())))?;
                *x = value;
                // A new parameter takes effect when the plant is built.
                self.plant = None;
            }
        }
        Ok(())
    }

    fn write_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        let v = K::table().typed(vr, Type::Integer)?;
        v.check_settable(state)?;
        let Slot::Engine(k) = v.group.slot else {
            return Err(FmuError::error(format!("`{}` cannot be set", v.name())));
        };
        K::check_engine_parameter(k, value)
            .map_err(|rule| FmuError::error(format!("parameter `{}` {rule}", v.name())))?;
        self.parameters.engine[k as usize] = value;
        self.plant = None;
        Ok(())
    }

    fn build(&mut self) -> Result<(), FmuError> {
        if self.plant.is_none() {
            let initial = self.parameters.initial_state();
            self.check_bounds(&initial, self.time_s)?;
            self.plant = Some(K::build(
                &self.resources,
                &self.parameters,
                initial,
                self.time_s,
            )?);
        }
        Ok(())
    }

    /// [`SimError::Diverged`] if the state is non-finite or beyond `max_abs_q`, `max_abs_qd`.
    fn check_bounds(&self, state: &ArmState, time_s: f64) -> Result<(), FmuError> {
        let p = &self.parameters;
        for (quantity, v, limit) in [
            ("q", &state.q, p.max_abs_q),
            ("qd", &state.qd, p.max_abs_qd),
        ] {
            if let Some(j) = v.iter().position(|x| x.is_nan() || x.abs() > limit) {
                return Err(FmuError::error(
                    SimError::Diverged {
                        time_s,
                        joint: j + 1,
                        quantity,
                        value: v[j],
                        limit,
                    }
                    .to_string(),
                ));
            }
        }
        Ok(())
    }
}

impl<K: PlantKind> fmi_export::Fmi3Model for PlantFmu<K> {
    fn instantiation_token() -> String {
        description::<K>().instantiation_token()
    }

    fn array(&self, vr: u32) -> Option<fmi_export::description::Array> {
        K::table().array(vr)
    }
}

impl<K: PlantKind> CoSimulationModel for PlantFmu<K> {
    const MODEL_IDENTIFIER: &'static str = K::MODEL_IDENTIFIER;

    fn guid() -> String {
        description::<K>().guid()
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        Ok(Self::fresh(K::load_resources(context)?))
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        _stop: Option<f64>,
        _tol: Option<f64>,
    ) -> Result<(), FmuError> {
        // The plant's clock (the disturbance sin(w t) and the human intent x_d(t)) starts here.
        self.time_s = start_time_s;
        self.plant = None;
        self.grid = Grid::default();
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        self.build()
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        self.read(vr, Type::Real)
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        self.write_real(state, vr, value)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        Ok(self.read(vr, Type::Integer)? as i32)
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        self.write_integer(state, vr, value)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        Ok(self.read(vr, Type::Boolean)? != 0.0)
    }

    fn set_boolean(&mut self, _state: ModelState, vr: u32, _value: bool) -> Result<(), FmuError> {
        Err(FmuError::unknown_variable("Boolean", vr))
    }

    /// τ − τ_d(input) is held over the step; the plant adds its own load (τ_d(t) + τ_h) inside.
    /// With τ_d(input) = 0 this is exactly `plant.step(&tau, h)` (x − 0 = x in IEEE 754).
    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        self.build()?;
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| FmuError::error("plant not built"))?;
        plant
            .step(&(self.tau - self.tau_d), step_s)
            .map_err(|e| FmuError::error(e.to_string()))?;
        let (state, plant_time_s) = (plant.state(), plant.time_s());
        self.check_bounds(&state, plant_time_s)?;
        self.time_s = self.grid.advance(self.time_s, current_time_s, step_s);
        Ok(())
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        *self = Self::fresh(self.resources.clone());
        Ok(())
    }

    fn serialize(&self, w: &mut StateWriter) {
        self.parameters.write_f64s(w);
        w.f64s(self.tau.as_slice());
        w.f64s(self.tau_d.as_slice());
        w.bool(self.plant.is_some());
        let state = self.state();
        w.f64s(state.q.as_slice());
        w.f64s(state.qd.as_slice());
        w.f64(self.plant.as_ref().map_or(0.0, Plant::time_s));
        w.f64(self.time_s);
        self.grid.serialize(w);
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let vector = |r: &mut StateReader<'_>| -> Result<JointVector, String> {
            let mut v = JointVector::zeros();
            r.f64s(v.as_mut_slice())?;
            Ok(v)
        };
        let parameters = Parameters::read(r)?;
        let (tau, tau_d) = (vector(r)?, vector(r)?);
        let built = r.bool()?;
        let (q, qd) = (vector(r)?, vector(r)?);
        let plant_time_s = r.f64()?;
        let time_s = r.f64()?;
        let grid = Grid::deserialize(r)?;
        let plant = if built {
            let plant = K::build(
                &self.resources,
                &parameters,
                ArmState { q, qd },
                plant_time_s,
            )
            .map_err(|e| e.message)?;
            Some(plant)
        } else {
            None
        };
        *self = Self {
            parameters,
            tau,
            tau_d,
            resources: self.resources.clone(),
            plant,
            time_s,
            grid,
        };
        Ok(())
    }
}

/// The documentation page of a plant FMU: `about` (HTML paragraphs on the plant) and the
/// variable table.
pub fn documentation<K: PlantKind>(title: &str, about: &str) -> String {
    let id = K::MODEL_IDENTIFIER;
    let rows = description::<K>().variable_rows_html();
    let header = fmi_export::description::VARIABLE_TABLE_HEADER;
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title></head>
<body>
<h1>{id}: {title}</h1>
{about}
<h2>Timing</h2>
<p>The host sets <code>tau</code> (and <code>tau_d</code>) at a communication point and calls
<code>fmi2DoStep(t, h)</code>: the torque tau - tau_d is held over the step (zero-order hold) and the
plant integrates to t + h, adding its internal load (the disturbance A_i sin(w t) and the human
interaction torque tau_h = k_s (q - x_d) + k_d (qd - xd_d), evaluated on the plant's own clock, which
starts at the experiment's startTime). <code>q</code>, <code>qd</code> are states: they do not depend on the inputs at the same
instant (no direct feedthrough, declared in ModelStructure). Any h &gt; 0 and any startTime are
accepted. With the default parameters the plant is the one of scenario 4.1.</p>
<h2>Errors</h2>
<p>NaN or infinite inputs and parameters are refused when set (fmi2Error, with a message naming the
variable). A step that ends beyond <code>max_abs_q</code> / <code>max_abs_qd</code>, or that the plant
cannot take, is fmi2Error with a message naming the time, the joint and the value.</p>
<h2>Variables</h2>
{header}
{rows}</table>
</body></html>
"#
    )
}
