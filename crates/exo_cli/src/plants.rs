//! Scenario 4.1 on three plants: the paper's closed form, the rigid-body arm integrated analytically
//! (RK4), and the same arm as a Rapier multibody. The controller keeps the paper model, so on the
//! rigid arms the model mismatch joins τ_d and τ_h in the lumped disturbance the FTDO must absorb.
//! Each plant is run with the native controller and, when the FMU is given, with the controller FMU.
//!
//! [`actuator_modes`] runs 4.1 and 4.1-torque-limited on the Rapier arm once per actuator (torque,
//! motor, servo on the reference) and tabulates what the joints received (`actuators.md`).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use cosim_master::FmuController;
use exo_model::{forward_dynamics, ArmDynamics, ClosedFormArm, JointVector, N_JOINTS};
use exo_rapier::{RapierArm, RapierSettings};
use exo_rigid::RigidBodyModel;
use exo_sim::{
    max_joint_rms, peak_over_limit, rms, run_sampled_loop, second_half, AnalyticPlant, Plant,
    RapierActuatorKind, RapierConfig, Recording, RunMetrics, Sample, ServoSetpointKind, SimError,
};
use serde::Serialize;

use crate::load::LoadedScenario;
use crate::models::{load_arm, ModelFile};
use crate::plots::{self, Panel, Series};

/// What the comparison needs besides the scenario.
pub struct PlantOptions<'a> {
    /// Arm file of the rigid-body arm (joint 1 reversed to match the paper constants).
    pub arm_file: &'a ModelFile,
    /// Rapier substeps per control period.
    pub rapier: RapierSettings,
    /// The controller FMU, if any.
    pub controller_fmu: Option<&'a Path>,
    /// Every how many control periods a row of each plant's `timeseries.csv` is written.
    pub csv_stride: usize,
}

/// The folders of the three plants' time series, `OUT/plants/<scenario id>/<folder>/`, in the
/// order [`compare`] runs them (what `exofmu view` overlays on `OUT/<scenario id>/`).
pub const PLANT_FOLDERS: [&str; 3] = ["paper", "rigid", "rapier"];

/// The FMU run on one plant against the native run on it.
#[derive(Debug, Clone, Serialize)]
pub struct FmuOnPlant {
    /// q, q̇, τ, v_o, s, s_o equal bit for bit in every sample.
    pub bit_identical: bool,
    /// max |Δτ| (N·m).
    pub max_abs_tau_diff_nm: f64,
    /// Wall time of the loop (s).
    pub loop_wall_time_s: f64,
}

/// One plant's run, summarised.
#[derive(Debug, Clone, Serialize)]
pub struct PlantRun {
    /// Short name.
    pub plant: String,
    /// How it integrates.
    pub integrator: String,
    /// Worst joint's settling time into each tracking band (s); `None` if a joint never settles.
    pub tracking_settle_s: Vec<(f64, Option<f64>)>,
    /// max over joints of the RMS of e1 over the second half of the run (rad).
    pub rms_e1_second_half_rad: f64,
    /// max |e1| over the second half (rad).
    pub max_abs_e1_second_half_rad: f64,
    /// max |τ| (N·m) and the joint.
    pub peak_abs_tau_nm: f64,
    /// Total variation of τ per second over the second half, summed over joints (N·m/s).
    pub chattering_nm_per_s: f64,
    /// RMS over the second half of the lumped disturbance d (rad/s², Euclidean over joints).
    pub rms_d: f64,
    /// ... of the part of d that is model mismatch (plant vs nominal dynamics at the same state and
    /// torque, with no τ_d, τ_h).
    pub rms_d_mismatch: f64,
    /// ... of the observer error d − v_o.
    pub rms_observer_error: f64,
    /// ... of d_Δ − v_o, with d_Δ = (q̇_{k+1} − q̇_k)/T − q̈_nominal(q_k, q̇_k, τ_k) the disturbance as
    /// the sampled plant shows it (d is the plant's continuous-time acceleration, which for Rapier
    /// comes from the analytic rigid model, not from Rapier's integrator).
    pub rms_observer_error_sampled: f64,
    /// rms_d_mismatch / rms_d.
    pub mismatch_share: f64,
    /// Wall time of the native loop (s).
    pub loop_wall_time_s: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// The controller FMU on the same plant.
    pub fmu: Option<FmuOnPlant>,
}

/// q̈_plant(τ, no load) − q̈_nominal(τ): the part of d that the models' difference makes.
fn mismatch<A: ArmDynamics, B: ArmDynamics>(plant: &A, nominal: &B, s: &Sample) -> JointVector {
    let plant_qdd = forward_dynamics(plant, &s.q, &s.qd, &s.tau);
    let nominal_qdd = forward_dynamics(nominal, &s.q, &s.qd, &s.tau);
    match (plant_qdd, nominal_qdd) {
        (Ok(p), Ok(n)) => p - n,
        _ => JointVector::repeat(f64::NAN),
    }
}

fn summarise<A: ArmDynamics>(
    plant: &str,
    integrator: String,
    loaded: &LoadedScenario,
    recording: &Recording,
    plant_model: &A,
    nominal: &ClosedFormArm,
    loop_wall_time_s: f64,
) -> PlantRun {
    let sc = &loaded.scenario;
    let metrics = RunMetrics::compute(
        &recording.samples,
        &sc.metrics.tracking_tolerances_rad,
        sc.metrics.observer_tolerance,
    );
    let late = second_half(&recording.samples);
    let rms_e1 = max_joint_rms(late, |s| s.e1);
    let rms_d = rms(late.iter().map(|s| s.d.norm()));
    let rms_d_mismatch = rms(late
        .iter()
        .map(|s| mismatch(plant_model, nominal, s).norm()));
    PlantRun {
        plant: plant.to_owned(),
        integrator,
        tracking_settle_s: metrics
            .tracking
            .iter()
            .map(|t| (t.tolerance, t.worst_s()))
            .collect(),
        rms_e1_second_half_rad: rms_e1,
        max_abs_e1_second_half_rad: late.iter().map(|s| s.e1.amax()).fold(0.0, f64::max),
        peak_abs_tau_nm: metrics.peak_abs_tau_nm.iter().copied().fold(0.0, f64::max),
        chattering_nm_per_s: metrics.chattering_nm_per_s.iter().sum(),
        rms_d,
        rms_d_mismatch,
        rms_observer_error: rms(late.iter().map(|s| (s.d - s.v_o).norm())),
        rms_observer_error_sampled: rms(late.windows(2).map(|w| {
            let nominal_qdd = forward_dynamics(nominal, &w[0].q, &w[0].qd, &w[0].tau)
                .unwrap_or(JointVector::repeat(f64::NAN));
            let sampled_d = (w[1].qd - w[0].qd) / (w[1].t_s - w[0].t_s) - nominal_qdd;
            (sampled_d - w[0].v_o).norm()
        })),
        mismatch_share: rms_d_mismatch / rms_d,
        loop_wall_time_s,
        real_time_factor: sc.duration_s / loop_wall_time_s,
        fmu: None,
    }
}

/// The scenario and what every plant's run shares.
struct Bench<'a> {
    loaded: &'a LoadedScenario,
    nominal: ClosedFormArm,
    fmu: Option<&'a fmi_import::Fmu>,
}

impl Bench<'_> {
    /// Runs the scenario natively on a plant from `make_plant` (and with the FMU on a second one),
    /// and summarises it with `model` as the plant's continuous-time dynamics.
    fn run<P: Plant, A: ArmDynamics>(
        &self,
        plant: &str,
        integrator: String,
        make_plant: impl Fn() -> Result<P>,
        model: &A,
    ) -> Result<(PlantRun, Recording)> {
        let sc = &self.loaded.scenario;
        let context = || format!("scenario {} on the {plant} plant", sc.id);
        let mut setup = sc
            .build_with_plant(&self.loaded.nominal_constants, make_plant()?)
            .with_context(context)?;
        let started = Instant::now();
        let native = setup.run().with_context(context)?;
        let wall = started.elapsed().as_secs_f64();
        let mut run = summarise(
            plant,
            integrator,
            self.loaded,
            &native,
            model,
            &self.nominal,
            wall,
        );
        if let Some(fmu) = self.fmu {
            let mut controller =
                FmuController::for_scenario(fmu, sc, &self.loaded.nominal_constants.name)?;
            let started = Instant::now();
            let recording = run_sampled_loop(
                &mut controller,
                setup.controller.nominal(),
                &mut make_plant()?,
                &setup.reference,
                &setup.settings,
            )
            .with_context(|| format!("{} with the controller FMU", context()))?;
            let loop_wall_time_s = started.elapsed().as_secs_f64();
            let pairs = native.samples.iter().zip(&recording.samples);
            run.fmu = Some(FmuOnPlant {
                bit_identical: native.samples.len() == recording.samples.len()
                    && pairs.clone().all(|(a, b)| {
                        (a.q, a.qd, a.tau, a.v_o, a.s, a.s_o)
                            == (b.q, b.qd, b.tau, b.v_o, b.s, b.s_o)
                    }),
                max_abs_tau_diff_nm: pairs
                    .map(|(a, b)| (a.tau - b.tau).amax())
                    .fold(0.0, f64::max),
                loop_wall_time_s,
            });
        }
        Ok((run, native))
    }
}

/// Runs scenario `loaded` on the three plants and writes `plants.md`, `plants.json`,
/// `tracking.png` and each plant's `<scenario id>/<folder>/timeseries.csv` into `out`.
pub fn compare(
    loaded: &LoadedScenario,
    options: &PlantOptions,
    out: &Path,
) -> Result<Vec<PlantRun>> {
    let sc = &loaded.scenario;
    let desc =
        load_arm(options.arm_file).with_context(|| format!("rigid arm {}", options.arm_file))?;
    let rigid = RigidBodyModel::<N_JOINTS>::new(&desc)?;
    let paper = ClosedFormArm::new(sc.model.plant_variant, &loaded.plant_constants);
    let fmu = options
        .controller_fmu
        .map(|p| {
            fmi_import::Fmu::from_file(p)
                .with_context(|| format!("loading the controller FMU {}", p.display()))
        })
        .transpose()?;
    let bench = Bench {
        loaded,
        nominal: ClosedFormArm::new(sc.model.nominal_variant, &loaded.nominal_constants),
        fmu: fmu.as_ref(),
    };
    let (load, initial, substeps) = (
        sc.plant_load(),
        sc.initial_arm_state(),
        sc.simulation.plant_substeps,
    );
    let rk4 = format!("RK4, {substeps} substeps per T");
    let iters = options.rapier.num_solver_iterations;
    let (runs, recordings): (Vec<PlantRun>, Vec<Recording>) = [
        bench.run(
            "paper closed form",
            rk4.clone(),
            || Ok(AnalyticPlant::new(paper, load, substeps, initial)),
            &paper,
        )?,
        bench.run(
            "rigid body (CRBA/RNEA)",
            rk4,
            || Ok(AnalyticPlant::new(rigid, load, substeps, initial)),
            &rigid,
        )?,
        bench.run(
            "Rapier multibody",
            format!("Rapier semi-implicit Euler, {iters} substeps per T"),
            || Ok(RapierArm::new(&desc, options.rapier, load, initial)?),
            &rigid,
        )?,
    ]
    .into_iter()
    .unzip();

    for (folder, recording) in PLANT_FOLDERS.iter().zip(&recordings) {
        let dir = out.join(&sc.id).join(folder);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        crate::csv_out::write(&dir.join("timeseries.csv"), recording, options.csv_stride)?;
    }
    std::fs::write(out.join("plants.md"), markdown(&runs, sc.duration_s))
        .with_context(|| format!("writing {}", out.join("plants.md").display()))?;
    let json = serde_json::to_string_pretty(&runs).context("serialising plants.json")?;
    std::fs::write(out.join("plants.json"), json)
        .with_context(|| format!("writing {}", out.join("plants.json").display()))?;
    figure(&out.join("tracking.png"), &runs, &recordings)?;
    Ok(runs)
}

fn figure(path: &Path, runs: &[PlantRun], recordings: &[Recording]) -> Result<()> {
    let series = |f: &dyn Fn(&Sample) -> f64| -> Vec<Series> {
        runs.iter()
            .zip(recordings)
            .map(|(run, rec)| Series {
                label: run.plant.clone(),
                points: rec.samples.iter().map(|s| (s.t_s, f(s))).collect(),
                dashed: false,
            })
            .collect()
    };
    plots::draw(
        path,
        &[
            Panel {
                title: "Scenario 4.1, tracking error on three plants".to_owned(),
                x_label: "t (s)".to_owned(),
                y_label: "log10 max_i |e1_i| (rad)".to_owned(),
                series: series(&|s| s.e1.amax().max(1e-12).log10()),
            },
            Panel {
                title: "Lumped disturbance d (model mismatch included)".to_owned(),
                x_label: "t (s)".to_owned(),
                y_label: "|d| (rad/s^2)".to_owned(),
                series: series(&|s| s.d.norm()),
            },
        ],
    )
}

/// "t₁ / t₂" of the settling times per band, "never" where a joint never settles.
fn settle_cell(tracking_settle_s: &[(f64, Option<f64>)]) -> String {
    tracking_settle_s
        .iter()
        .map(|(_, t)| t.map_or_else(|| "never".to_owned(), |t| format!("{t:.3}")))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// The table for the summary.
pub fn markdown(runs: &[PlantRun], duration_s: f64) -> String {
    let mut md = String::from(
        "\n## Scenario 4.1 on three plants\n\nThe controller keeps the paper model (paper constants) in every \
         run; the rigid-body arm is `models/arms/puma560-5dof-paper.toml` (joint 1 reversed). Settling is the \
         worst joint's last entry into the band; RMS, chattering (Σ_i TV(τ_i)/s) and the disturbance split are \
         over the second half of the run. \"Mismatch share\" is RMS|q̈_plant(τ) − q̈_nominal(τ)| over RMS|d|: \
         how much of what the FTDO estimates is model error rather than τ_d + τ_h. d is the plant's \
         continuous-time q̈ minus the nominal one (for Rapier from the analytic rigid model of the same arm); \
         d_Δ = Δq̇/T − q̈_nominal is the disturbance as the sampled plant shows it. Disturbances in rad/s².\n\n\
         | plant | integrator | settle 1e-2 / 1e-3 rad (s) | RMS e1 (rad) | max e1 (rad) | peak τ (N·m) | chattering (N·m/s) | RMS d | RMS mismatch | mismatch share | RMS (d − v_o) | RMS (d_Δ − v_o) | real-time factor | FMU on this plant |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        let settle = settle_cell(&r.tracking_settle_s);
        let fmu = r.fmu.as_ref().map_or_else(
            || "not run".to_owned(),
            |f| {
                if f.bit_identical {
                    "bit-identical".to_owned()
                } else {
                    format!("max Δτ {:.2e}", f.max_abs_tau_diff_nm)
                }
            },
        );
        md.push_str(&format!(
            "| {} | {} | {} | {:.2e} | {:.2e} | {:.3e} | {:.3e} | {:.3} | {:.3} | {:.1} % | {:.3} | {:.3} | {:.0} | {} |\n",
            r.plant,
            r.integrator,
            settle,
            r.rms_e1_second_half_rad,
            r.max_abs_e1_second_half_rad,
            r.peak_abs_tau_nm,
            r.chattering_nm_per_s,
            r.rms_d,
            r.rms_d_mismatch,
            100.0 * r.mismatch_share,
            r.rms_observer_error,
            r.rms_observer_error_sampled,
            duration_s / r.loop_wall_time_s,
            fmu
        ));
    }
    md
}

/// The scenarios [`actuator_modes`] runs, by id.
pub const ACTUATOR_SCENARIOS: [&str; 2] = ["4.1", "4.1-torque-limited"];

/// One scenario on the Rapier arm with one actuator.
#[derive(Debug, Clone, Serialize)]
pub struct ActuatorRun {
    /// Scenario id.
    pub scenario: String,
    /// `torque`, `motor`, `servo (reference)` or `servo (controller)`.
    pub actuator: String,
    /// What the run measured; `None` when it failed.
    pub metrics: Option<ActuatorMetrics>,
    /// Why the run stopped (divergence, ...), with the time.
    pub failure: Option<String>,
}

/// The measured part of an [`ActuatorRun`].
#[derive(Debug, Clone, Serialize)]
pub struct ActuatorMetrics {
    /// Worst joint's settling time into each tracking band (s); `None` if a joint never settles.
    pub tracking_settle_s: Vec<(f64, Option<f64>)>,
    /// max over joints of the RMS of e1 over the second half (rad).
    pub rms_e1_second_half_rad: f64,
    /// max |τ| the controller commanded (N·m).
    pub peak_abs_tau_commanded_nm: f64,
    /// max |τ| the joints received (N·m), from [`RapierArm::applied_torque_estimate_nm`].
    pub peak_abs_tau_applied_nm: f64,
    /// max over steps and joints of |τ_applied| / limit, when the scenario has limits.
    pub max_applied_over_limit: Option<f64>,
    /// Σ_i TV(τ_applied,i) per second over the second half (N·m/s).
    pub chattering_applied_nm_per_s: f64,
    /// max over samples and joints of |q − q_torque| against the torque path of the same scenario.
    pub max_abs_q_diff_from_torque_rad: f64,
    /// Wall time of the loop (s).
    pub loop_wall_time_s: f64,
}

/// The Rapier arm that records the torque its joints received at every step.
struct Recorded {
    arm: RapierArm,
    applied_nm: Vec<JointVector>,
}

impl Plant for Recorded {
    fn time_s(&self) -> f64 {
        self.arm.time_s()
    }

    fn state(&self) -> exo_model::ArmState {
        self.arm.state()
    }

    fn step(&mut self, tau: &JointVector, dt_s: f64) -> Result<(), SimError> {
        self.arm.step(tau, dt_s)?;
        let applied = self
            .arm
            .applied_torque_estimate_nm()
            .unwrap_or(JointVector::repeat(f64::NAN));
        self.applied_nm.push(applied);
        Ok(())
    }

    fn acceleration(&mut self, tau: &JointVector) -> Result<JointVector, SimError> {
        self.arm.acceleration(tau)
    }
}

/// The modes of the table: actuator and, for the servo, its setpoint. The servo on the
/// controller's setpoints is left out: with the scenario's 50 rad/s servo it cannot realise the
/// controller's torque (its k_d·T is about 1 % of M) and 4.1 diverges at 5.3 s; it is a scenario
/// option (`setpoint = "controller"`), tested in `exo_rapier/tests/actuators.rs`.
pub const MODES: [(&str, RapierActuatorKind, ServoSetpointKind); 3] = [
    (
        "torque",
        RapierActuatorKind::Torque,
        ServoSetpointKind::Reference,
    ),
    (
        "motor",
        RapierActuatorKind::Motor,
        ServoSetpointKind::Reference,
    ),
    (
        "servo (reference)",
        RapierActuatorKind::Servo,
        ServoSetpointKind::Reference,
    ),
];

/// Runs each of `scenarios` on the Rapier arm of `arm_file` in every mode of [`MODES`] and writes
/// `actuators.md` and `actuators.json` into `out`. A scenario without a `[rapier]` table uses the
/// first one given (4.1 borrows 4.1-torque-limited's iterations and servo gains); servo modes are
/// skipped when no `[rapier.servo]` table is found.
pub fn actuator_modes(
    scenarios: &[&LoadedScenario],
    arm_file: &ModelFile,
    out: &Path,
) -> Result<Vec<ActuatorRun>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let desc = load_arm(arm_file).with_context(|| format!("rigid arm {arm_file}"))?;
    let shared = scenarios
        .iter()
        .find_map(|l| l.scenario.rapier.clone())
        .unwrap_or_default();
    let mut runs = Vec::new();
    for loaded in scenarios {
        let base = loaded.scenario.rapier.clone().unwrap_or(shared.clone());
        let mut torque_q: Vec<JointVector> = Vec::new();
        for (name, kind, setpoint) in MODES {
            let servo = base.servo.clone().map(|mut s| {
                s.setpoint = setpoint;
                s
            });
            if kind == RapierActuatorKind::Servo && servo.is_none() {
                continue;
            }
            let mut sc = loaded.scenario.clone();
            sc.rapier = Some(RapierConfig {
                actuator: kind,
                servo,
                ..base.clone()
            });
            let context = || format!("scenario {} on the Rapier arm, actuator {name}", sc.id);
            let steps = (sc.duration_s / sc.simulation.control_period_s).round() as usize;
            let plant = Recorded {
                arm: RapierArm::for_scenario(&desc, &sc).with_context(context)?,
                applied_nm: Vec::with_capacity(steps + 1),
            };
            let mut setup = sc
                .build_with_plant(&loaded.nominal_constants, plant)
                .with_context(context)?;
            let started = Instant::now();
            let (metrics, failure) = match setup.run() {
                // The servo on the controller's setpoints can diverge: that is a result, not an
                // error of the command (the torque path must not fail).
                Err(e) if kind != RapierActuatorKind::Torque => (None, Some(e.to_string())),
                Err(e) => return Err(e).with_context(context),
                Ok(recording) => {
                    let loop_wall_time_s = started.elapsed().as_secs_f64();
                    let q: Vec<JointVector> = recording.samples.iter().map(|s| s.q).collect();
                    if kind == RapierActuatorKind::Torque {
                        torque_q.clone_from(&q);
                    }
                    let m = actuator_metrics(
                        loaded,
                        &recording.samples,
                        &setup.plant.applied_nm,
                        &q,
                        &torque_q,
                        loop_wall_time_s,
                    );
                    (Some(m), None)
                }
            };
            runs.push(ActuatorRun {
                scenario: sc.id.clone(),
                actuator: name.to_owned(),
                metrics,
                failure,
            });
        }
    }
    std::fs::write(out.join("actuators.md"), actuator_markdown(&runs))
        .with_context(|| format!("writing {}", out.join("actuators.md").display()))?;
    let json = serde_json::to_string_pretty(&runs).context("serialising actuators.json")?;
    std::fs::write(out.join("actuators.json"), json)
        .with_context(|| format!("writing {}", out.join("actuators.json").display()))?;
    Ok(runs)
}

fn actuator_metrics(
    loaded: &LoadedScenario,
    samples: &[Sample],
    applied_nm: &[JointVector],
    q: &[JointVector],
    torque_q: &[JointVector],
    loop_wall_time_s: f64,
) -> ActuatorMetrics {
    let sc = &loaded.scenario;
    let metrics = RunMetrics::compute(
        samples,
        &sc.metrics.tracking_tolerances_rad,
        sc.metrics.observer_tolerance,
    );
    // The same samples with the torque the joints received over each period (the last sample
    // starts no period: it keeps the last applied torque).
    let applied_samples: Vec<Sample> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| Sample {
            tau: applied_nm
                .get(k)
                .or(applied_nm.last())
                .copied()
                .unwrap_or(s.tau),
            ..*s
        })
        .collect();
    let applied = RunMetrics::compute(
        &applied_samples,
        &sc.metrics.tracking_tolerances_rad,
        sc.metrics.observer_tolerance,
    );
    let late = second_half(samples);
    ActuatorMetrics {
        tracking_settle_s: metrics
            .tracking
            .iter()
            .map(|t| (t.tolerance, t.worst_s()))
            .collect(),
        rms_e1_second_half_rad: max_joint_rms(late, |s| s.e1),
        peak_abs_tau_commanded_nm: metrics.peak_abs_tau_nm.iter().copied().fold(0.0, f64::max),
        peak_abs_tau_applied_nm: applied.peak_abs_tau_nm.iter().copied().fold(0.0, f64::max),
        max_applied_over_limit: sc
            .control
            .actuator
            .as_ref()
            .map(|a| peak_over_limit(applied_nm.iter(), &a.torque_limits_nm)),
        chattering_applied_nm_per_s: applied.chattering_nm_per_s.iter().sum(),
        max_abs_q_diff_from_torque_rad: q
            .iter()
            .zip(torque_q)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max),
        loop_wall_time_s,
    }
}

/// The per-mode table for the summary.
pub fn actuator_markdown(runs: &[ActuatorRun]) -> String {
    let mut md = String::from(
        "\n## Rapier arm: torque, motor and servo actuators\n\nThe Rapier arm (paper arm file, `[rapier]` \
         settings of `4.1-torque-limited.toml`) driven three ways: `torque` applies τ as equal and \
         opposite body torques (exact); `motor` has each joint's Rapier motor deliver τ (force-based \
         velocity motor at an unreachable target, max_force = min(|τ|, limit)); the servo is each \
         joint's Rapier position/velocity motor (k_p, k_d of `[rapier.servo]`, max_force = the limit) \
         tracking the reference x_d(t_{k+1}), a baseline: the controller still runs, but its torque \
         (the commanded column) is not applied. Applied τ is what the \
         joints received, inferred from the motion (Rapier 0.36 does not report motor impulses); \
         peak and chattering (Σ_i TV(τ_i)/s over the second half) are of the applied τ. \
         The estimate is good to about 0.02 N·m (torque path, `exo_rapier/tests/actuators.rs`), so a \
         max |τ|/limit of 1.0001 is within it. Δq is max |q − q_torque| over the run.\n\n\
         | scenario | actuator | settle 1e-2 / 1e-3 rad (s) | RMS e1 (rad) | peak τ commanded (N·m) | peak τ applied (N·m) | max \\|τ\\|/limit | chattering (N·m/s) | Δq vs torque (rad) | wall time (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for run in runs {
        let Some(r) = &run.metrics else {
            md.push_str(&format!(
                "| {} | {} | {} | | | | | | | |\n",
                run.scenario,
                run.actuator,
                run.failure.as_deref().unwrap_or("failed")
            ));
            continue;
        };
        let settle = settle_cell(&r.tracking_settle_s);
        md.push_str(&format!(
            "| {} | {} | {} | {:.2e} | {:.3e} | {:.3e} | {} | {:.3e} | {:.2e} | {:.2} |\n",
            run.scenario,
            run.actuator,
            settle,
            r.rms_e1_second_half_rad,
            r.peak_abs_tau_commanded_nm,
            r.peak_abs_tau_applied_nm,
            r.max_applied_over_limit
                .map_or_else(|| "no limit".to_owned(), |x| format!("{x:.4}")),
            r.chattering_applied_nm_per_s,
            r.max_abs_q_diff_from_torque_rad,
            r.loop_wall_time_s
        ));
    }
    md
}
