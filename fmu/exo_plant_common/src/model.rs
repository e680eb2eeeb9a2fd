//! [`PlantFmu`]: parameters, inputs, the plant, the host's grid; get/set, doStep and FMU states,
//! generic over the plant ([`PlantKind`]) and the joint count N (5, the paper's, by default).

use std::fmt::Debug;

use exo_control::{SinusoidParameters, SinusoidReference};
use exo_model::per_joint::PerJoint;
use exo_model::{ArmStateN, JointVectorN};
use exo_sim::{InteractionTorque, Plant, PlantLoad, SimError, SinusoidDisturbance};
use fmi_export::description::{Grid, ModelDescription, Role, Table, Type, Variable};
use fmi_export::{
    CoSimulationModel, FmuError, InstantiationContext, ModelState, StateReader, StateWriter,
};

use crate::variables::{self, Slot, UNITS};

/// Default communication step (s): the control period of scenario 4.1.
pub const DEFAULT_STEP_S: f64 = 1.25e-4;

/// What makes one plant FMU of N joints: its identity, its variable table and how its plant is
/// built.
pub trait PlantKind<const N: usize = 5>: 'static {
    /// The `modelIdentifier`.
    const MODEL_IDENTIFIER: &'static str;
    /// The modelDescription's `description` attribute.
    const DESCRIPTION: &'static str;
    /// What the FMU reads at instantiation (the arm files of the Rapier FMU).
    type Resources: Clone + Debug;
    /// The plant (`Clone` is the FMU state).
    type Engine: Plant<N> + Clone + Debug;

    /// The variables: [`variables::groups`] with this FMU's Integer parameters.
    fn table() -> &'static Table<Slot>;

    /// Reads the resources; an error names the file.
    fn load_resources(context: &InstantiationContext) -> Result<Self::Resources, FmuError>;

    /// The parameters of a fresh (or reset) instance: by default the table's start values; an FMU
    /// whose start values come with its resources returns those.
    fn start_values(_resources: &Self::Resources) -> Parameters<N> {
        Parameters::start_values(Self::table())
    }

    /// Checks the FMU's Integer parameter `k` when the host sets it; the message names the rule.
    fn check_engine_parameter(k: u8, value: i32) -> Result<(), String>;

    /// The plant from the parameters, at `state` and plant time `time_s` (the experiment's start
    /// time, or a restored FMU state's time).
    fn build(
        resources: &Self::Resources,
        parameters: &Parameters<N>,
        state: ArmStateN<N>,
        time_s: f64,
    ) -> Result<Self::Engine, FmuError>;
}

/// The modelDescription of a plant FMU (with the table's start values; [`ModelDescription`]'s
/// `*_with_starts` write an FMU's own, [`Parameters::value`]).
pub fn description<K: PlantKind<N>, const N: usize>() -> ModelDescription<Slot> {
    ModelDescription {
        model_identifier: K::MODEL_IDENTIFIER,
        description: K::DESCRIPTION,
        version: env!("CARGO_PKG_VERSION"),
        units: &UNITS,
        default_experiment: [0.0, 10.0, DEFAULT_STEP_S],
        table: K::table(),
        output_dependencies: output_dependencies::<K, N>,
        initial_dependencies: initial_dependencies::<K, N>,
    }
}

fn initial_dependencies<K: PlantKind<N>, const N: usize>(v: &Variable<Slot>) -> Vec<usize> {
    variables::initial_dependencies(K::table(), v)
}

fn output_dependencies<K: PlantKind<N>, const N: usize>(v: &Variable<Slot>) -> Vec<usize> {
    variables::output_dependencies::<N>(K::table(), v)
}

/// Parameter values (all `fixed`), as set by the host. The loads' parameters are kept per joint:
/// a one-number variable of the table (the paper FMUs' `k_s`) sets every joint, a per-joint one
/// (the arm FMU's `k_s[i]`) its joint, and [`Self::load`] gives `exo_sim` the one-number form
/// whenever every joint has the same value (its scalar arithmetic and bits).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters<const N: usize = 5> {
    /// q(0) (rad).
    pub q0: [f64; N],
    /// q̇(0) (rad/s).
    pub qd0: [f64; N],
    /// A_i of τ_d (N·m).
    pub disturbance_amplitude: [f64; N],
    /// ω_i of τ_d (rad/s).
    pub disturbance_frequency: [f64; N],
    /// k_s per joint (N·m/rad).
    pub stiffness: [f64; N],
    /// k_d per joint (N·m·s/rad).
    pub damping: [f64; N],
    /// Human intent: amplitude A_i (rad).
    pub intent_amplitude: [f64; N],
    /// Human intent: ω (rad/s).
    pub intent_frequency: f64,
    /// Human intent: phase step φ (rad).
    pub intent_phase_step: f64,
    /// Human intent: offset o_i (rad).
    pub intent_offset: [f64; N],
    /// Divergence bound on |q_i| (rad).
    pub max_abs_q: f64,
    /// Divergence bound on |q̇_i| (rad/s).
    pub max_abs_qd: f64,
    /// The FMU's own Integer parameters ([`Slot::Engine`]).
    pub engine: [i32; 2],
}

/// One number when every joint has the same (bits), else one per joint.
fn per_joint<const N: usize>(values: [f64; N]) -> PerJoint<N> {
    match values.first() {
        Some(&first) if values.iter().all(|v| v.to_bits() == first.to_bits()) => {
            PerJoint::All(first)
        }
        _ => PerJoint::Each(values),
    }
}

impl<const N: usize> Parameters<N> {
    /// τ_d and τ_h as [`exo_sim::Scenario::plant_load`] builds them.
    pub fn load(&self) -> PlantLoad<N> {
        let (amplitude, offset) = (
            per_joint(self.intent_amplitude),
            per_joint(self.intent_offset),
        );
        let mut human_intent = SinusoidReference::new(SinusoidParameters {
            amplitude_rad: amplitude.get(0),
            angular_frequency_rad_per_s: self.intent_frequency,
            phase_step_rad: self.intent_phase_step,
            offset_rad: offset.get(0),
        });
        if let PerJoint::Each(a) = amplitude {
            human_intent = human_intent.with_amplitudes(a);
        }
        if let PerJoint::Each(o) = offset {
            human_intent = human_intent.with_offsets(o);
        }
        PlantLoad {
            disturbance: SinusoidDisturbance {
                amplitude_nm: self.disturbance_amplitude,
                angular_frequency_rad_per_s: per_joint(self.disturbance_frequency),
                phase_rad: None,
            },
            interaction: InteractionTorque {
                stiffness_nm_per_rad: per_joint(self.stiffness),
                damping_nm_s_per_rad: per_joint(self.damping),
            },
            human_intent,
        }
    }

    /// The initial state.
    pub fn initial_state(&self) -> ArmStateN<N> {
        ArmStateN {
            q: JointVectorN::from(self.q0),
            qd: JointVectorN::from(self.qd0),
        }
    }

    /// The storage of a Real parameter: N values, or one (`None` for the inputs, outputs and the
    /// Integer parameters).
    fn values_mut(&mut self, slot: Slot) -> Option<&mut [f64]> {
        Some(match slot {
            Slot::Q0 => &mut self.q0,
            Slot::Qd0 => &mut self.qd0,
            Slot::DisturbanceAmplitude => &mut self.disturbance_amplitude,
            Slot::DisturbanceFrequency => &mut self.disturbance_frequency,
            Slot::Stiffness => &mut self.stiffness,
            Slot::Damping => &mut self.damping,
            Slot::Intent(0) => &mut self.intent_amplitude,
            Slot::Intent(1) => std::slice::from_mut(&mut self.intent_frequency),
            Slot::Intent(2) => std::slice::from_mut(&mut self.intent_phase_step),
            Slot::Intent(3) => &mut self.intent_offset,
            Slot::MaxAbsQ => std::slice::from_mut(&mut self.max_abs_q),
            Slot::MaxAbsQd => std::slice::from_mut(&mut self.max_abs_qd),
            Slot::Intent(_)
            | Slot::Tau
            | Slot::TauD
            | Slot::Q
            | Slot::Qd
            | Slot::Qdd
            | Slot::Engine(_) => return None,
        })
    }

    /// The value of the parameter `v` (Real or Integer), `None` for another variable.
    pub fn value(&self, v: &Variable<Slot>) -> Option<f64> {
        if let Slot::Engine(k) = v.group.slot {
            return self.engine.get(k as usize).map(|e| f64::from(*e));
        }
        // One accessor for get and set: a copy of the parameters is cheap.
        self.clone().values_mut(v.group.slot)?.get(v.joint).copied()
    }

    /// Sets the parameter `v` (a one-number variable over per-joint storage sets every joint),
    /// checking the rules every plant FMU shares (finite; the bounds > 0). An Integer is stored as
    /// it comes: the FMU checks its own ([`PlantKind::check_engine_parameter`]).
    pub fn set(&mut self, v: &Variable<Slot>, value: f64) -> Result<(), FmuError> {
        if !value.is_finite() {
            return Err(not_finite(v, value));
        }
        if matches!(v.group.slot, Slot::MaxAbsQ | Slot::MaxAbsQd) && value <= 0.0 {
            return Err(FmuError::error(format!(
                "`{}` must be > 0, got {value}",
                v.name()
            )));
        }
        self.store(v, value)
    }

    fn store(&mut self, v: &Variable<Slot>, value: f64) -> Result<(), FmuError> {
        let cannot = || FmuError::error(format!("`{}` cannot be set", v.name()));
        if let Slot::Engine(k) = v.group.slot {
            *self.engine.get_mut(k as usize).ok_or_else(cannot)? = value as i32;
            return Ok(());
        }
        let values = self.values_mut(v.group.slot).ok_or_else(cannot)?;
        match values.get_mut(v.joint) {
            Some(x) if v.group.per_joint => *x = value,
            _ => values.fill(value),
        }
        Ok(())
    }

    /// Writes the Real parameters of `table` in value-reference order, then every engine
    /// parameter: for the paper's 5-joint tables the layout the FMUs have always written.
    fn write(&self, table: &Table<Slot>, w: &mut StateWriter) {
        for v in reals_of(table) {
            w.f64(self.value(&v).unwrap_or(0.0));
        }
        for e in self.engine {
            w.i64(i64::from(e));
        }
    }

    fn read(table: &Table<Slot>, r: &mut StateReader<'_>) -> Result<Self, String> {
        let mut p = Self::zeros();
        for v in reals_of(table) {
            p.store(&v, r.f64()?).map_err(|e| e.message)?;
        }
        for e in &mut p.engine {
            let v = r.i64()?;
            *e = i32::try_from(v)
                .map_err(|_| format!("serialized state: integer {v} out of range"))?;
        }
        Ok(p)
    }

    fn zeros() -> Self {
        Self {
            q0: [0.0; N],
            qd0: [0.0; N],
            disturbance_amplitude: [0.0; N],
            disturbance_frequency: [0.0; N],
            stiffness: [0.0; N],
            damping: [0.0; N],
            intent_amplitude: [0.0; N],
            intent_frequency: 0.0,
            intent_phase_step: 0.0,
            intent_offset: [0.0; N],
            max_abs_q: 0.0,
            max_abs_qd: 0.0,
            engine: [0; 2],
        }
    }

    /// The start values of the table (the same numbers as the modelDescription's).
    pub fn start_values(table: &Table<Slot>) -> Self {
        let mut p = Self::zeros();
        for v in parameters_of(table) {
            if let Some(start) = v.start() {
                // Every parameter of a plant table has its storage: nothing to refuse.
                let _stored = p.store(&v, start).is_ok();
            }
        }
        p
    }
}

fn reals_of(table: &Table<Slot>) -> impl Iterator<Item = Variable<Slot>> + '_ {
    parameters_of(table).filter(|v| v.group.ty == Type::Real)
}

/// The parameters of `table`, in value-reference order.
pub fn parameters_of(table: &Table<Slot>) -> impl Iterator<Item = Variable<Slot>> + '_ {
    table
        .all()
        .filter(|v| matches!(v.group.role, Role::Parameter | Role::Tunable))
}

/// A plant FMU instance: parameters, inputs, the plant (built at the end of initialization) and
/// the host's clock.
pub struct PlantFmu<K: PlantKind<N>, const N: usize = 5> {
    parameters: Parameters<N>,
    tau: JointVectorN<N>,
    tau_d: JointVectorN<N>,
    resources: K::Resources,
    plant: Option<K::Engine>,
    time_s: f64,
    grid: Grid,
}

impl<K: PlantKind<N>, const N: usize> Clone for PlantFmu<K, N> {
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

impl<K: PlantKind<N>, const N: usize> Debug for PlantFmu<K, N> {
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

impl<K: PlantKind<N>, const N: usize> PlantFmu<K, N> {
    /// A fresh instance on `resources` (what [`CoSimulationModel::instantiate`] makes after
    /// [`PlantKind::load_resources`]; an FMU that reads its resources itself calls it directly),
    /// its parameters [`PlantKind::start_values`].
    pub fn fresh(resources: K::Resources) -> Self {
        Self {
            parameters: K::start_values(&resources),
            tau: JointVectorN::zeros(),
            tau_d: JointVectorN::zeros(),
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

    fn state(&self) -> ArmStateN<N> {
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
            _ => self
                .parameters
                .value(&v)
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
            _ => {
                self.parameters.set(&v, value)?;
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
    fn check_bounds(&self, state: &ArmStateN<N>, time_s: f64) -> Result<(), FmuError> {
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

impl<K: PlantKind<N>, const N: usize> fmi_export::Fmi3Model for PlantFmu<K, N> {
    fn instantiation_token() -> String {
        description::<K, N>().instantiation_token()
    }

    fn array(&self, vr: u32) -> Option<fmi_export::description::Array> {
        K::table().array(vr)
    }
}

impl<K: PlantKind<N>, const N: usize> CoSimulationModel for PlantFmu<K, N> {
    const MODEL_IDENTIFIER: &'static str = K::MODEL_IDENTIFIER;

    fn guid() -> String {
        description::<K, N>().guid()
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
        self.parameters.write(K::table(), w);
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
        let vector = |r: &mut StateReader<'_>| -> Result<JointVectorN<N>, String> {
            let mut v = JointVectorN::<N>::zeros();
            r.f64s(v.as_mut_slice())?;
            Ok(v)
        };
        let parameters = Parameters::read(K::table(), r)?;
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
                ArmStateN { q, qd },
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
    let rows = description::<K, 5>().variable_rows_html();
    documentation_page(
        K::MODEL_IDENTIFIER,
        title,
        about,
        "With the default parameters the plant is the one of scenario 4.1.",
        &rows,
    )
}

/// The page of [`documentation`] for the FMU `id`: `about` and `defaults` (HTML) around the timing
/// and errors every plant FMU shares, then the variable table's `rows`.
pub fn documentation_page(
    id: &str,
    title: &str,
    about: &str,
    defaults: &str,
    rows: &str,
) -> String {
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
accepted. {defaults}</p>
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
