//! The three actuators against each other and against the analytic truth.
//!
//! - `motor` (Rapier joint motor, method (b)) and `torque` (body torques, method (a)) agree in the
//!   closed loop within rapier.md's first-order bound 3·h rad, and their difference halves with h.
//! - Open loop the motor path is less accurate than the torque path (measured factor).
//! - With torque limits the motor never applies more than the limit (read back from the motion:
//!   Rapier 0.36 does not write motor impulses back, which is checked too).
//! - The servo is the PD it claims to be: the same PD on the RK4 analytic arm gives the same motion.

#![allow(clippy::unwrap_used)]

mod common;

use std::f64::consts::FRAC_PI_4;

use common::{arm, bare, load, max_diff, run_pd, Pd, ARM_FILES, PD_DT_S, PD_STEPS};
use exo_control::{SinusoidParameters, SinusoidReference};
use exo_model::{ArmState, JointVector};
use exo_rapier::{Actuator, RapierArm, ServoSetpoint, ServoSettings};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Plant, PlantLoad};

use exo_model::PUMA_TORQUE_LIMITS_NM as PUMA_LIMITS_NM;

/// The one table of the PUMA limits is the URDF's `effort` of each moving joint and the
/// torque-limited scenario's `[actuator]`.
#[test]
fn the_puma_limits_are_the_urdf_efforts_and_the_scenario_limits() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let urdf = std::fs::read_to_string(format!("{root}models/arms/puma560-5dof.urdf")).unwrap();
    let efforts: Vec<f64> = urdf
        .split("effort=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(
        efforts, PUMA_LIMITS_NM,
        "the URDF's efforts, joint by joint"
    );
    let scenario: toml::Table = toml::from_str(
        &std::fs::read_to_string(format!("{root}models/scenarios/4.1-torque-limited.toml"))
            .unwrap(),
    )
    .unwrap();
    let limits: Vec<f64> = scenario["actuator"]["torque_limits_nm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect();
    assert_eq!(limits, PUMA_LIMITS_NM);
}

fn driven(desc: &ArmDescription, iterations: usize, initial: ArmState, a: Actuator) -> RapierArm {
    arm(desc, iterations, initial).with_actuator(a).unwrap()
}

fn unlimited_motor() -> Actuator {
    Actuator::Motor {
        torque_limits_nm: None,
    }
}

/// The arms with armature (the real ones) and without (the stiff bare links).
fn arms() -> Vec<(String, ArmDescription)> {
    let mut out = Vec::new();
    for file in ARM_FILES {
        let desc = load(file);
        let name = file.rsplit('/').next().unwrap().trim_end_matches(".toml");
        out.push((format!("{name}+arm"), desc.clone()));
        out.push((name.to_owned(), bare(&desc)));
    }
    out
}

#[test]
fn motor_and_torque_agree_in_the_closed_loop_to_first_order() {
    println!("max |q_motor − q_torque| over 5 s of PD from rest, dt = 1 ms; iters 1 / 2 / 4");
    for (name, desc) in arms() {
        let pd = Pd::new(&desc);
        let diffs: Vec<f64> = [1, 2, 4]
            .iter()
            .map(|&iterations| {
                let torque = run_pd(&mut arm(&desc, iterations, ArmState::default()), &pd);
                let motor = run_pd(
                    &mut driven(&desc, iterations, ArmState::default(), unlimited_motor()),
                    &pd,
                );
                max_diff(&motor, &torque)
            })
            .collect();
        let ratios = [diffs[0] / diffs[1], diffs[1] / diffs[2]];
        println!(
            "{name:>28}: {:.3e} / {:.3e} / {:.3e} rad (= {:.3}·h at iters 1)  ratios {:.3}, {:.3}",
            diffs[0],
            diffs[1],
            diffs[2],
            diffs[0] / PD_DT_S,
            ratios[0],
            ratios[1]
        );
        for (d, iterations) in diffs.iter().zip([1.0, 2.0, 4.0]) {
            let h_s = PD_DT_S / iterations;
            assert!(
                *d <= 3.0 * h_s,
                "{name}, iters {iterations}: motor vs torque {d:e} > 3·h"
            );
        }
        for r in ratios {
            assert!(
                (1.6..=2.4).contains(&r),
                "{name}: motor − torque difference ratio {r} is not ≈ 2"
            );
        }
    }
}

/// τ_k = M(x_d) ẍ_d + C(x_d, ẋ_d) ẋ_d + G(x_d) at t_k, held over the period: the inverse dynamics of
/// the PD's reference, applied without feedback.
fn open_loop_torques(desc: &ArmDescription, steps: usize) -> Vec<JointVector> {
    let pd = Pd::new(desc);
    (0..steps)
        .map(|k| {
            let r = pd.reference.sample(k as f64 * PD_DT_S);
            pd.model.mass_matrix(&r.q) * r.qdd
                + pd.model.coriolis_matrix(&r.q, &r.qd) * r.qd
                + pd.model.gravity(&r.q)
        })
        .collect()
}

fn run_open_loop(plant: &mut impl Plant, torques: &[JointVector]) -> Vec<JointVector> {
    let mut out = vec![plant.state().q];
    for tau in torques {
        plant.step(tau, PD_DT_S).unwrap();
        out.push(plant.state().q);
    }
    out
}

/// The factor README.md and `exo_rapier`'s docs quote (tests/docs/check_docs.py reads this line),
/// checked to its printed digits for both arm files at 1 and 4 iterations.
const MOTOR_OVER_TORQUE_ERROR: f64 = 1.84;

#[test]
fn open_loop_the_motor_path_is_less_accurate_than_the_torque_path() {
    // 1 s: beyond about 2 s the open-loop arm drifts off chaotically and the error says nothing.
    let steps = 1000;
    println!("max |Δq| vs RK4 over 1 s open loop (rad), dt = 1 ms");
    let mut factors = Vec::new();
    for (name, desc) in arms().into_iter().filter(|(n, _)| n.ends_with("+arm")) {
        let torques = open_loop_torques(&desc, steps);
        let r0 = Pd::new(&desc).reference.sample(0.0);
        let initial = ArmState { q: r0.q, qd: r0.qd };
        let model = RigidBodyModel::<5>::new(&desc).unwrap();
        let truth = run_open_loop(
            &mut AnalyticPlant::new(model, PlantLoad::none(), 50, initial),
            &torques,
        );
        let truth_check = run_open_loop(
            &mut AnalyticPlant::new(model, PlantLoad::none(), 100, initial),
            &torques,
        );
        let truth_error = max_diff(&truth, &truth_check);
        for iterations in [1, 4] {
            let torque_error = max_diff(
                &run_open_loop(&mut arm(&desc, iterations, initial), &torques),
                &truth,
            );
            let motor_error = max_diff(
                &run_open_loop(
                    &mut driven(&desc, iterations, initial, unlimited_motor()),
                    &torques,
                ),
                &truth,
            );
            let factor = motor_error / torque_error;
            println!(
                "{name:>28}, iters {iterations}: torque {torque_error:.3e}, motor {motor_error:.3e}, \
                 factor {factor:.2}  (truth ±{truth_error:.0e})"
            );
            assert!(
                truth_error < 1e-3 * torque_error,
                "{name}: truth not converged"
            );
            assert!(
                factor > 1.0,
                "{name}, iters {iterations}: the motor path ({motor_error:e}) is not less accurate \
                 than the torque path ({torque_error:e})"
            );
            factors.push(factor);
        }
    }
    println!("factors motor/torque: {factors:.2?}");
    for f in &factors {
        assert_eq!(
            format!("{f:.2}"),
            format!("{MOTOR_OVER_TORQUE_ERROR:.2}"),
            "documented factor"
        );
    }
}

/// A PD 5× stiffer than [`Pd`]: from rest its torque is several times the PUMA limits on every
/// joint for the first tenths of a second, then well inside them while it tracks.
fn saturating_pd(pd: &Pd, t_s: f64, s: &ArmState) -> JointVector {
    let g = pd.model.gravity(&s.q);
    g + 5.0 * (pd.torque(t_s, s) - g)
}

struct LimitedRun {
    q: Vec<JointVector>,
    /// (commanded, clipped to the limits, estimated applied) per step.
    torques: Vec<(JointVector, JointVector, JointVector)>,
}

/// 2 s of the saturating PD; `clip_command` clips before the plant (what the torque path needs),
/// otherwise the plant gets the raw command.
fn limited_run(
    plant: &mut RapierArm,
    pd: &Pd,
    limits: &JointVector,
    clip_command: bool,
) -> LimitedRun {
    let mut run = LimitedRun {
        q: vec![plant.state().q],
        torques: Vec::new(),
    };
    for _ in 0..2000 {
        let command = saturating_pd(pd, plant.time_s(), &plant.state());
        let clipped = command.zip_map(limits, |t, l| t.clamp(-l, l));
        plant
            .try_step(if clip_command { &clipped } else { &command }, PD_DT_S)
            .unwrap();
        let applied = plant.applied_torque_estimate_nm().unwrap();
        run.torques.push((command, clipped, applied));
        run.q.push(plant.state().q);
    }
    run
}

#[test]
fn the_motor_never_applies_more_than_its_torque_limit() {
    let desc = load(ARM_FILES[0]);
    let pd = Pd::new(&desc);
    let limits = JointVector::from(PUMA_LIMITS_NM);
    let iterations = 4;
    let h_s = PD_DT_S / iterations as f64;
    let initial = ArmState::default();

    // The estimate's own error, where the applied torque is known exactly: the torque path.
    let mut torque_plant = arm(&desc, iterations, initial);
    let exact = limited_run(&mut torque_plant, &pd, &limits, true);
    let estimate_error_nm = exact
        .torques
        .iter()
        .map(|(_, clipped, applied)| (applied - clipped).amax())
        .fold(0.0, f64::max);

    let mut motor_plant = driven(
        &desc,
        iterations,
        initial,
        Actuator::Motor {
            torque_limits_nm: Some(limits),
        },
    );
    let motor = limited_run(&mut motor_plant, &pd, &limits, false);
    let saturated_steps = motor
        .torques
        .iter()
        .filter(|(command, _, _)| (0..5).any(|i| command[i].abs() > limits[i]))
        .count();
    let mut worst_excess_nm = f64::NEG_INFINITY;
    let (mut worst_saturated_nm, mut worst_unsaturated_nm) = (0.0_f64, 0.0_f64);
    for (command, clipped, applied) in &motor.torques {
        for i in 0..5 {
            worst_excess_nm = worst_excess_nm.max(applied[i].abs() - limits[i]);
            let e = (applied[i] - clipped[i]).abs();
            if command[i].abs() > limits[i] {
                worst_saturated_nm = worst_saturated_nm.max(e);
            } else {
                worst_unsaturated_nm = worst_unsaturated_nm.max(e);
            }
        }
    }
    let peak_command_nm = motor
        .torques
        .iter()
        .map(|(c, _, _)| c.component_div(&limits).amax())
        .fold(0.0, f64::max);
    println!(
        "peak command {peak_command_nm:.1}× the limit, {saturated_steps} of 2000 steps saturated; \
         estimate error on the torque path {estimate_error_nm:.3e} N·m; motor: max |τ_applied| − limit \
         = {worst_excess_nm:.3e} N·m, |τ_applied − clip(τ)| saturated {worst_saturated_nm:.3e}, \
         unsaturated {worst_unsaturated_nm:.3e} N·m; max |q_motor − q_torque| {:.3e} rad (3·h = {:.1e})",
        max_diff(&motor.q, &exact.q),
        3.0 * h_s
    );
    assert!(
        peak_command_nm > 2.0 && saturated_steps > 50,
        "the test must saturate"
    );
    assert!(saturated_steps < 1500, "the test must also run unsaturated");
    // Rapier bounds the motor impulse by max_force·h: what the joints got is the limit, not the
    // command (several times the limit), to within the estimate's error.
    let tolerance_nm = 3.0 * estimate_error_nm.max(1e-3);
    assert!(
        worst_excess_nm <= tolerance_nm,
        "the motor applied {worst_excess_nm:e} N·m beyond a limit (tolerance {tolerance_nm:e})"
    );
    assert!(
        worst_saturated_nm <= tolerance_nm && worst_unsaturated_nm <= tolerance_nm,
        "applied vs clipped: saturated {worst_saturated_nm:e}, unsaturated {worst_unsaturated_nm:e}"
    );
    // The same motion as the exact path given the clipped torque.
    assert!(max_diff(&motor.q, &exact.q) <= 3.0 * h_s);
    // Rapier 0.36 leaves the motor impulse at 0 (no writeback for multibody joints). When this
    // fails, Rapier writes it back: read impulse / h instead of the estimate.
    assert_eq!(motor_plant.motor_impulses().unwrap(), JointVector::zeros());
}

/// k_p = ω²·M_ii(0), k_d = 2ω·M_ii(0), ω = 20 rad/s: a critically damped joint servo.
fn servo_gains(desc: &ArmDescription) -> (JointVector, JointVector) {
    let m = RigidBodyModel::<5>::new(desc)
        .unwrap()
        .mass_matrix(&JointVector::zeros());
    let omega: f64 = 20.0;
    (
        JointVector::from_fn(|i, _| omega * omega * m[(i, i)]),
        JointVector::from_fn(|i, _| 2.0 * omega * m[(i, i)]),
    )
}

#[test]
fn the_servo_tracks_the_reference_as_the_same_pd_on_the_analytic_arm() {
    let desc = load(ARM_FILES[0]);
    let pd = Pd::new(&desc);
    let (kp, kd) = servo_gains(&desc);
    let r0 = pd.reference.sample(0.0);
    let initial = ArmState { q: r0.q, qd: r0.qd };
    let iterations = 4;
    let h_s = PD_DT_S / iterations as f64;
    let servo = Actuator::Servo(ServoSettings {
        stiffness_nm_per_rad: kp,
        damping_nm_s_per_rad: kd,
        torque_limits_nm: None,
        setpoint: ServoSetpoint::Reference(pd.reference),
    });
    let mut plant = driven(&desc, iterations, initial, servo);
    // The commanded torque is ignored: a NaN-free garbage command changes nothing.
    let mut q_rapier = vec![plant.state().q];
    let mut tau_rapier = Vec::new();
    for _ in 0..PD_STEPS {
        plant.step(&JointVector::repeat(1e3), PD_DT_S).unwrap();
        q_rapier.push(plant.state().q);
        tau_rapier.push(plant.applied_torque_estimate_nm().unwrap());
    }

    // The truth: the analytic arm under τ = k_p (q_sp − q) + k_d (q̇_sp − q̇) at every substep h,
    // the setpoint x_d(t_{k+1}) held over each period, as the servo sees it.
    let model = RigidBodyModel::<5>::new(&desc).unwrap();
    let mut truth = AnalyticPlant::new(model, PlantLoad::none(), 4, initial);
    let mut q_truth = vec![initial.q];
    for k in 0..PD_STEPS {
        let sp = pd.reference.sample((k + 1) as f64 * PD_DT_S);
        for _ in 0..iterations {
            let s = truth.state();
            let tau = kp.component_mul(&(sp.q - s.q)) + kd.component_mul(&(sp.qd - s.qd));
            truth.step(&tau, h_s).unwrap();
        }
        q_truth.push(truth.state().q);
    }
    let diff = max_diff(&q_rapier, &q_truth);
    let late = PD_STEPS / 2;
    let tracking_error = q_rapier[late..]
        .iter()
        .enumerate()
        .map(|(k, q)| (q - pd.reference.sample((k + late) as f64 * PD_DT_S).q).amax())
        .fold(0.0, f64::max);
    // The servo does not know gravity: its error is about the droop G/k_p.
    let droop = (0..=PD_STEPS)
        .map(|k| {
            let g = model.gravity(&pd.reference.sample(k as f64 * PD_DT_S).q);
            g.component_div(&kp).amax()
        })
        .fold(0.0, f64::max);
    let peak_tau = tau_rapier.iter().map(|t| t.amax()).fold(0.0, f64::max);
    println!(
        "servo (ω = 20 rad/s) vs the same PD on RK4: max |Δq| {diff:.3e} rad (h = {h_s:e} s); \
         servo tracking error (second half) {tracking_error:.3e} rad, gravity droop max|G/k_p| \
         {droop:.3e} rad; peak servo torque {peak_tau:.1} N·m"
    );
    assert!(
        diff <= 3.0 * h_s,
        "servo vs PD on the analytic arm: {diff:e}"
    );
    assert!(
        tracking_error <= 2.0 * droop && tracking_error >= 0.2 * droop,
        "servo error {tracking_error:e} is not of the order of the gravity droop {droop:e}"
    );
}

#[test]
fn a_stiff_servo_on_the_controllers_setpoints_realises_the_controllers_torque() {
    // With k_d ≫ M/T the servo reaches the setpoint velocity q̇ + T q̈(τ) within the first substep,
    // so it moves the arm as τ would, up to O(T): q gains T² q̈ per step instead of T²/2 q̈. A soft
    // servo (k_d·T ≪ M) does not: it applies only about k_d·T·q̈ of M·q̈.
    let iterations = 4;
    for (name, desc) in arms().into_iter().filter(|(n, _)| n.ends_with("+arm")) {
        let pd = Pd::new(&desc);
        let m = pd.model.mass_matrix(&JointVector::zeros());
        let torque = run_pd(&mut arm(&desc, iterations, ArmState::default()), &pd);
        let servo = |stiffness: f64| {
            let damping = JointVector::from_fn(|i, _| stiffness * m[(i, i)] / PD_DT_S);
            let actuator = Actuator::Servo(ServoSettings {
                stiffness_nm_per_rad: JointVector::zeros(),
                damping_nm_s_per_rad: damping,
                torque_limits_nm: None,
                setpoint: ServoSetpoint::Controller,
            });
            max_diff(
                &run_pd(
                    &mut driven(&desc, iterations, ArmState::default(), actuator),
                    &pd,
                ),
                &torque,
            )
        };
        let (stiff, stiffer, soft) = (servo(1e3), servo(1e4), servo(1e-2));
        println!(
            "{name}: servo on the controller's setpoints vs the torque path, max |Δq|: \
             k_d = 1e3·M/T {stiff:.3e}, 1e4·M/T {stiffer:.3e}, 1e-2·M/T {soft:.3e} rad"
        );
        assert!(
            stiff <= 3.0 * PD_DT_S && stiffer <= stiff,
            "{name}: {stiff:e}, {stiffer:e}"
        );
        assert!(
            soft > 30.0 * stiff,
            "{name}: the soft servo ({soft:e}) tracks as well"
        );
    }
}

/// The PUMA 560 joint ranges (rad), the URDF's `lower`/`upper` (which rounds π/4 and 5π/4).
const PUMA_RANGES_RAD: [[f64; 2]; 5] = [
    [-2.7925, 2.7925],
    [-5.0 * FRAC_PI_4, FRAC_PI_4],
    [-FRAC_PI_4, 5.0 * FRAC_PI_4],
    [-1.9199, 2.9671],
    [-1.7453, 1.7453],
];

struct LimitRun {
    max_q5_rad: f64,
    limit_steps: [usize; 5],
    /// Median estimated τ5 over the steps that ended at the limit (N·m); the median, because
    /// the step that stops the joint takes a large impulse.
    median_tau5_at_limit_nm: f64,
}

/// Joints 1-4 held at 0 by the PD, joint 5 driven by a constant 15 N·m (limit 20.1): it reaches
/// its upper limit 1.7453 rad after about 0.2 s and is pressed against it for the rest of 1 s.
fn press_joint_5(actuator: Actuator, limits: bool) -> LimitRun {
    let desc = load(ARM_FILES[0]);
    let mut pd = Pd::new(&desc);
    pd.reference = SinusoidReference::new(SinusoidParameters {
        amplitude_rad: 0.0,
        ..*pd.reference.parameters().unwrap()
    });
    let mut plant = driven(&desc, 4, ArmState::default(), actuator);
    if limits {
        plant = plant.with_joint_limits(PUMA_RANGES_RAD).unwrap();
    }
    let mut max_q5_rad = f64::NEG_INFINITY;
    let mut at_limit_nm = Vec::new();
    for _ in 0..1000 {
        let mut tau = pd.torque(plant.time_s(), &plant.state());
        tau[4] = 15.0;
        let before = plant.limit_steps()[4];
        plant.try_step(&tau, PD_DT_S).unwrap();
        max_q5_rad = max_q5_rad.max(plant.state().q[4]);
        if plant.limit_steps()[4] > before {
            at_limit_nm.push(plant.applied_torque_estimate_nm().unwrap()[4]);
        }
    }
    at_limit_nm.sort_by(f64::total_cmp);
    LimitRun {
        max_q5_rad,
        limit_steps: plant.limit_steps(),
        median_tau5_at_limit_nm: at_limit_nm
            .get(at_limit_nm.len() / 2)
            .copied()
            .unwrap_or(f64::NAN),
    }
}

#[test]
fn joint_limits_stop_the_joint_in_every_mode_and_the_motor_then_delivers_less() {
    let upper = PUMA_RANGES_RAD[4][1];
    let motor = Actuator::Motor {
        torque_limits_nm: Some(JointVector::from(PUMA_LIMITS_NM)),
    };
    let free = press_joint_5(motor, false);
    println!("no limits, motor: max q5 {:.3} rad", free.max_q5_rad);
    assert!(
        free.max_q5_rad > upper + 1.0,
        "nothing stops the joint without limits"
    );
    assert_eq!(free.limit_steps, [0; 5]);
    for (name, actuator) in [("torque", Actuator::Torque), ("motor", motor)] {
        let run = press_joint_5(actuator, true);
        println!(
            "limits on, {name}: max q5 − upper = {:.3e} rad, steps at a limit {:?}, median τ5 \
             received there {:.3} N·m (commanded 15)",
            run.max_q5_rad - upper,
            run.limit_steps,
            run.median_tau5_at_limit_nm
        );
        assert!(run.max_q5_rad <= upper + 1e-2, "{name}: {}", run.max_q5_rad);
        if name == "motor" {
            // The clamped target velocity (upper − q)/h lands the joint on the limit exactly.
            assert!(run.max_q5_rad <= upper + 1e-12, "{}", run.max_q5_rad);
        } else {
            // The limit row acts only once the joint is past the limit (and is soft).
            assert!(run.max_q5_rad > upper, "{}", run.max_q5_rad);
        }
        assert!(run.limit_steps[4] > 500, "{name}: {:?}", run.limit_steps);
        assert_eq!(run.limit_steps[..4], [0; 4], "{name}");
        // Pressed against the limit the joint stops: it gets only what holds it, not 15 N·m.
        assert!(
            run.median_tau5_at_limit_nm.abs() < 1.5,
            "{name}: {}",
            run.median_tau5_at_limit_nm
        );
    }
}
