//! A plant FMU (inputs `tau[i]`; outputs `q[i]`, `qd[i]`, `qdd[i]`) as an [`exo_sim::Plant`], so
//! that the sampled loop, its recorder and its metrics run unchanged on an FMU plant.

use exo_model::{ArmState, JointVector, ModelVariant, N_JOINTS};
use exo_sim::{Plant, Scenario, SimError};
use fmi_import::{Fmu, Instance, Stepping};

use crate::{joints, CosimError};

/// The plant FMU behind the [`Plant`] trait.
pub struct FmuPlant {
    instance: Instance<Stepping>,
    tau: [u32; N_JOINTS],
    /// q then q̇ (10).
    state_vrs: [u32; 2 * N_JOINTS],
    qdd: [u32; N_JOINTS],
    state: ArmState,
    time_s: f64,
}

fn plant_error(time_s: f64, e: &fmi_import::Fmi2Error) -> SimError {
    SimError::PlantEngine {
        time_s,
        message: e.to_string(),
    }
}

impl FmuPlant {
    /// Instantiates the FMU as the scenario's plant: initial state, disturbance, interaction
    /// gains, the human intent (= the reference), divergence bounds, and where the FMU has them
    /// the constant set (`constant_set`) and RK4 substeps (`rk4_substeps`).
    pub fn for_scenario(
        fmu: &Fmu,
        scenario: &Scenario,
        plant_constant_set_name: &str,
    ) -> Result<Self, CosimError> {
        let unsupported = |reason: String| CosimError::Unsupported {
            scenario: scenario.id.clone(),
            reason,
        };
        if scenario.model.plant_variant != ModelVariant::Corrected {
            return Err(unsupported("plant FMUs use the corrected model".into()));
        }
        let mut p = fmu.instantiate("plant")?;
        let init = &scenario.initial_state;
        // The plant FMU's parameters are the paper's one-number forms of the loads.
        let per_joint = |key: &str| {
            unsupported(format!(
                "`{key}` is given per joint; the plant FMU takes one value for every joint"
            ))
        };
        let (d, h) = (&scenario.disturbance, &scenario.interaction);
        let r = scenario.reference.parameters().ok_or_else(|| {
            unsupported(
                "`reference` gives joints their own amplitude_rad, offset_rad or phase_rad; the \
                 plant FMU takes one amplitude and offset and phase_step_rad"
                    .into(),
            )
        })?;
        if d.phase_rad.is_some() {
            return Err(per_joint("disturbance.phase_rad"));
        }
        let uniform = |key: &str, v: &exo_model::per_joint::PerJoint<N_JOINTS>| {
            v.uniform().ok_or_else(|| per_joint(key))
        };
        for i in 0..N_JOINTS {
            let joint = |base: &str| format!("{base}[{}]", i + 1);
            p.set_real_by_name(&joint("q0"), init.q_rad[i])?;
            p.set_real_by_name(&joint("qd0"), init.qd_rad_per_s[i])?;
            p.set_real_by_name(&joint("disturbance_amplitude"), d.amplitude_nm[i])?;
        }
        for (name, value) in [
            (
                "disturbance_frequency",
                uniform(
                    "disturbance.angular_frequency_rad_per_s",
                    &d.angular_frequency_rad_per_s,
                )?,
            ),
            (
                "k_s",
                uniform("interaction.stiffness_nm_per_rad", &h.stiffness_nm_per_rad)?,
            ),
            (
                "k_d",
                uniform("interaction.damping_nm_s_per_rad", &h.damping_nm_s_per_rad)?,
            ),
            ("intent_amplitude", r.amplitude_rad),
            ("intent_frequency", r.angular_frequency_rad_per_s),
            ("intent_phase_step", r.phase_step_rad),
            ("intent_offset", r.offset_rad),
            ("max_abs_q", scenario.simulation.max_abs_q_rad),
            ("max_abs_qd", scenario.simulation.max_abs_qd_rad_per_s),
        ] {
            p.set_real_by_name(name, value)?;
        }
        if fmu.vr_by_name("constant_set").is_ok() {
            let set = match plant_constant_set_name {
                "paper" => 1,
                "armstrong" => 2,
                other => {
                    return Err(unsupported(format!(
                        "plant constant set `{other}` is not built into the FMU"
                    )))
                }
            };
            p.set_integer_by_name("constant_set", set)?;
        }
        if fmu.vr_by_name("rk4_substeps").is_ok() {
            let substeps = i32::try_from(scenario.simulation.plant_substeps)
                .map_err(|_| unsupported("simulation.plant_substeps exceeds i32".into()))?;
            p.set_integer_by_name("rk4_substeps", substeps)?;
        }
        p.setup_experiment(None, 0.0, Some(scenario.duration_s))?;
        let mut instance = p.enter_initialization_mode()?.exit_initialization_mode()?;
        let (q, qd) = (
            joints::<N_JOINTS>(fmu, "q")?,
            joints::<N_JOINTS>(fmu, "qd")?,
        );
        let mut state_vrs = [0; 2 * N_JOINTS];
        state_vrs[..N_JOINTS].copy_from_slice(&q);
        state_vrs[N_JOINTS..].copy_from_slice(&qd);
        let mut values = [0.0; 2 * N_JOINTS];
        instance.get_real(&state_vrs, &mut values)?;
        Ok(Self {
            instance,
            tau: joints(fmu, "tau")?,
            state_vrs,
            qdd: joints(fmu, "qdd")?,
            state: state_from(&values),
            time_s: 0.0,
        })
    }
}

fn state_from(values: &[f64; 2 * N_JOINTS]) -> ArmState {
    ArmState {
        q: JointVector::from_column_slice(&values[..N_JOINTS]),
        qd: JointVector::from_column_slice(&values[N_JOINTS..]),
    }
}

impl Plant for FmuPlant {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmState {
        self.state
    }

    fn step(&mut self, tau: &JointVector, dt_s: f64) -> Result<(), SimError> {
        let t = self.time_s;
        self.instance
            .set_real(&self.tau, tau.as_slice())
            .map_err(|e| plant_error(t, &e))?;
        self.instance
            .do_step(t, dt_s)
            .map_err(|e| plant_error(t, &e))?;
        let mut values = [0.0; 2 * N_JOINTS];
        self.instance
            .get_real(&self.state_vrs, &mut values)
            .map_err(|e| plant_error(t + dt_s, &e))?;
        self.state = state_from(&values);
        self.time_s = t + dt_s;
        Ok(())
    }

    /// The FMU's `qdd` output under `tau` (its continuous-time model).
    fn acceleration(&mut self, tau: &JointVector) -> Result<JointVector, SimError> {
        let t = self.time_s;
        self.instance
            .set_real(&self.tau, tau.as_slice())
            .map_err(|e| plant_error(t, &e))?;
        let mut qdd = JointVector::zeros();
        self.instance
            .get_real(&self.qdd, qdd.as_mut_slice())
            .map_err(|e| plant_error(t, &e))?;
        Ok(qdd)
    }
}
