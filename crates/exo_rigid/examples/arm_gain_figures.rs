//! The figures of docs/own-arm.md, "How to choose gains for a new arm": for each example arm, what
//! scales with its inertia (eigenvalues of M, gravity, the acceleration the torque limits allow, the
//! disturbance rate a torque disturbance becomes) and the paper's conditions and fixed-time bounds
//! for the paper's gains and for gains proposed for the arm.
//!
//! `cargo run --release -p exo_rigid --example arm_gain_figures -- docs/own-arm/gain-figures.json`
//!
//! The paper's gains and its disturbance come from `models/scenarios/4.1-fixed-time-tracking.toml`;
//! the joint limits from each arm's URDF. Every maximum and minimum over q is taken over a grid
//! within the joint limits (`points_per_joint` values per joint, ends included): a sampled extreme,
//! not a proven one. Joint 1 is held at 0 when it turns about the gravity axis (M and G do not
//! depend on it then).

use std::path::{Path, PathBuf};

use exo_control::{FixedTimeBounds, FtdoGains, NtsmcGains};
use exo_rigid::{ArmDescription, ArmFile, RigidBodyModel};
use nalgebra::SVector;
use serde::Deserialize;
use serde_json::{json, Value};

/// Margin of the proposed L over the computed rate of M⁻¹ τ̇_d: room for what the figure leaves out
/// (the q̇-dependent part M⁻¹ Ṁ M⁻¹ τ_d, an interaction torque, model error).
const L_MARGIN: f64 = 1.5;
/// Proposed g = G_OVER_L · L: the condition is g > 4 L.
const G_OVER_L: f64 = 5.0;
/// Proposed λ1 = LAMBDA1_OVER_MIN · √(2g), rounded up: the condition is λ1 > √(2g); the factor
/// 1 − √(2g)/λ1 of T_o (eq 18) is then 2/3.
const LAMBDA1_OVER_MIN: f64 = 3.0;
/// The tracking error at which the surface speed is compared with the joint velocity limits (rad).
const ERROR_FOR_SPEED_RAD: f64 = 0.5;

#[derive(Deserialize)]
struct Scenario {
    disturbance: Disturbance,
    controller: NtsmcGains,
    observer: Observer,
}

#[derive(Deserialize)]
struct Disturbance {
    amplitude_nm: Vec<f64>,
    angular_frequency_rad_per_s: f64,
}

#[derive(Deserialize)]
struct Observer {
    disturbance_rate_bound: f64,
    fixed_time: FtdoGains,
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Position, velocity and torque limits of the movable joints, from the arm's URDF.
struct Limits {
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

fn limits(arm_file: &Path, arm: &ArmDescription) -> Result<Limits, String> {
    let options = ArmFile::from_toml_str(&read(arm_file)?, &arm_file.display().to_string())
        .map_err(|e| e.to_string())?;
    let urdf_path = arm_file
        .parent()
        .unwrap_or(Path::new("."))
        .join(&options.urdf);
    let robot = urdf_rs::read_from_string(&read(&urdf_path)?).map_err(|e| e.to_string())?;
    let mut l = Limits {
        lower: Vec::new(),
        upper: Vec::new(),
        velocity: Vec::new(),
        effort: Vec::new(),
    };
    for name in arm.joint_names() {
        let joint = robot
            .joints
            .iter()
            .find(|j| j.name == name)
            .ok_or_else(|| format!("joint {name} not in {}", urdf_path.display()))?;
        let limit = &joint.limit;
        if !(limit.lower < limit.upper && limit.effort > 0.0 && limit.velocity > 0.0) {
            return Err(format!(
                "joint {name}: this example needs <limit lower < upper, effort > 0, velocity > 0>"
            ));
        }
        l.lower.push(limit.lower);
        l.upper.push(limit.upper);
        l.velocity.push(limit.velocity);
        l.effort.push(limit.effort);
    }
    Ok(l)
}

/// The inertia-dependent figures of one arm over the grid.
fn inertia_figures<const N: usize>(
    arm_file: &Path,
    points: usize,
    tau_d_amplitude_nm: f64,
    tau_d_omega: f64,
) -> Result<(Value, Limits, f64), String> {
    let arm = ArmDescription::load(arm_file).map_err(|e| e.to_string())?;
    let model = RigidBodyModel::<N>::new(&arm).map_err(|e| e.to_string())?;
    let limits = limits(arm_file, &arm)?;
    let first = &arm.bodies[0];
    let axis = first.joint_origin.rotation * first.axis.into_inner();
    let q1_fixed = axis.cross(&arm.gravity_m_s2).norm() <= 1e-12 * arm.gravity_m_s2.norm();
    let free: Vec<usize> = (usize::from(q1_fixed)..N).collect();
    let tau_d = SVector::<f64, N>::from_element(tau_d_amplitude_nm);

    let (mut min_eig, mut max_eig, mut max_rate) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    let mut max_gravity = [0.0_f64; N];
    let mut max_row_sum = [0.0_f64; N];
    let mut index = vec![0_usize; free.len()];
    let mut count = 0_usize;
    loop {
        let mut q = SVector::<f64, N>::zeros();
        for (&j, &k) in free.iter().zip(&index) {
            let t = k as f64 / (points - 1) as f64;
            q[j] = limits.lower[j] + t * (limits.upper[j] - limits.lower[j]);
        }
        let m = model.mass_matrix(&q);
        // (nalgebra's eigen solver needs a concrete or dynamic size.)
        let eig = nalgebra::DMatrix::from_column_slice(N, N, m.as_slice()).symmetric_eigenvalues();
        min_eig = min_eig.min(eig.min());
        max_eig = max_eig.max(eig.max());
        let g = model.gravity(&q);
        for i in 0..N {
            max_gravity[i] = max_gravity[i].max(g[i].abs());
            max_row_sum[i] = max_row_sum[i].max(m.row(i).abs().sum());
        }
        // d = −M⁻¹ τ_d, so for τ_d = A sin(ωt) on every joint ḋ contains −ω cos(ωt) M⁻¹ A.
        let m_inv_a = m.cholesky().ok_or("M not positive definite")?.solve(&tau_d);
        max_rate = max_rate.max(tau_d_omega * m_inv_a.norm());
        count += 1;
        // The next grid point (mixed radix over the free joints).
        let Some(pos) = index.iter().position(|&k| k + 1 < points) else {
            break;
        };
        for k in &mut index[..pos] {
            *k = 0;
        }
        index[pos] += 1;
    }
    // At rest with |u_j| ≤ U on every joint: |τ_i| ≤ Σ_j |M_ij| U + |G_i|.
    let budget = (0..N)
        .map(|i| (limits.effort[i] - max_gravity[i]) / max_row_sum[i])
        .fold(f64::INFINITY, f64::min);
    let total_mass: f64 = arm.bodies.iter().map(|b| b.inertia.mass_kg).sum();
    let figures = json!({
        "joints": N,
        "total_mass_kg": total_mass,
        "armature_kg_m2": model.armature().as_slice(),
        "grid": {"points_per_joint": points, "points": count, "q1_fixed": q1_fixed},
        "min_eig_m_kg_m2": min_eig,
        "max_eig_m_kg_m2": max_eig,
        "max_abs_gravity_nm": max_gravity.to_vec(),
        "max_gravity_nm": max_gravity.iter().copied().fold(0.0, f64::max),
        "max_row_abs_sum_m_kg_m2": max_row_sum.to_vec(),
        "torque_limits_nm": limits.effort,
        "velocity_limits_rad_s": limits.velocity,
        "acceleration_budget_rad_s2": budget,
        "tau_d_rate_rad_s3": max_rate,
    });
    Ok((figures, limits, max_rate))
}

fn bounds(controller: &NtsmcGains, observer: &FtdoGains, l: f64, joints: usize) -> Value {
    match FixedTimeBounds::compute(controller, observer, l, joints) {
        Ok(b) => json!({
            "refused": Value::Null,
            "epsilon": b.epsilon,
            "t_observer_s": b.t_observer,
            "t_reach_s": b.t_reach,
            "t_sliding_s": b.t_sliding,
            "t_total_s": b.t_total_eq48,
        }),
        Err(e) => json!({"refused": e.to_string()}),
    }
}

fn ftdo_json(g: &FtdoGains) -> Value {
    json!({"lambda1": g.lambda1, "lambda2": g.lambda2, "p": g.p, "g": g.g})
}

/// |e2| on the surface s = 0 at tracking error e1 (eq 45): (a e1^(m2/n2) + b e1^(m3/n3))^(n1/m1).
fn surface_speed(c: &NtsmcGains, e1: f64) -> f64 {
    let r = |m: i64, n: i64| m as f64 / n as f64;
    (c.a * e1.powf(r(c.m2, c.n2)) + c.b * e1.powf(r(c.m3, c.n3))).powf(r(c.n1, c.m1))
}

/// Two significant digits, rounded up (8.13 → 8.2, 281.8 → 290).
fn round_up_2(x: f64) -> f64 {
    let exponent = x.log10().floor() as i32 - 1;
    let digits = (x / 10_f64.powi(exponent)).ceil();
    // Dividing by an exact power of ten gives the nearest double to 8.2, multiplying by 0.1 not.
    if exponent >= 0 {
        digits * 10_f64.powi(exponent)
    } else {
        digits / 10_f64.powi(-exponent)
    }
}

fn gains_figures<const N: usize>(
    paper: &Scenario,
    limits: &Limits,
    tau_d_rate: f64,
) -> Result<Value, String> {
    let l = round_up_2(L_MARGIN * tau_d_rate);
    let g = G_OVER_L * l;
    let proposed = FtdoGains {
        lambda1: (LAMBDA1_OVER_MIN * (2.0 * g).sqrt()).ceil(),
        lambda2: paper.observer.fixed_time.lambda2,
        p: paper.observer.fixed_time.p,
        g,
    };
    let c = paper.controller;
    // The largest a = b (an integer, at most the paper's) whose surface speed at the reference
    // error stays within the slowest joint's velocity limit.
    let v_max = limits
        .velocity
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let ab = (1..=c.a as i64)
        .rev()
        .map(|k| k as f64)
        .find(|&k| surface_speed(&NtsmcGains { a: k, b: k, ..c }, ERROR_FOR_SPEED_RAD) <= v_max)
        .ok_or("no a = b >= 1 keeps the surface speed within the velocity limits")?;
    let slow = NtsmcGains { a: ab, b: ab, ..c };
    Ok(json!({
        "paper_gains_paper_l": bounds(&c, &paper.observer.fixed_time, paper.observer.disturbance_rate_bound, N),
        "paper_gains_arm_l": bounds(&c, &paper.observer.fixed_time, tau_d_rate, N),
        "proposed": {
            "disturbance_rate_bound": l,
            "ftdo": ftdo_json(&proposed),
            "bounds": bounds(&c, &proposed, l, N),
        },
        "surface_speed_rad_s": surface_speed(&c, ERROR_FOR_SPEED_RAD),
        "slowest_velocity_limit_rad_s": v_max,
        "speed_limited": {
            "a": ab,
            "b": ab,
            "surface_speed_rad_s": surface_speed(&slow, ERROR_FOR_SPEED_RAD),
            "bounds": bounds(&slow, &proposed, l, N),
        },
    }))
}

fn arm<const N: usize>(name: &str, paper: &Scenario, points: usize) -> Result<Value, String> {
    let arm_file = repo(&format!("models/arms/{name}.toml"));
    let tau_d = paper.disturbance.amplitude_nm[0];
    let (mut figures, limits, rate) = inertia_figures::<N>(
        &arm_file,
        points,
        tau_d,
        paper.disturbance.angular_frequency_rad_per_s,
    )?;
    figures["name"] = json!(name);
    figures["gains"] = gains_figures::<N>(paper, &limits, rate)?;
    Ok(figures)
}

fn main() -> Result<(), String> {
    let out = std::env::args()
        .nth(1)
        .ok_or("usage: arm_gain_figures OUT.json")?;
    let scenario_path = "models/scenarios/4.1-fixed-time-tracking.toml";
    let paper: Scenario = toml::from_str(&read(&repo(scenario_path))?)
        .map_err(|e| format!("{scenario_path}: {e}"))?;
    let a = &paper.disturbance.amplitude_nm;
    if a.iter().any(|&x| x != a[0]) {
        return Err(format!(
            "{scenario_path}: expected one τ_d amplitude on every joint"
        ));
    }
    let c = paper.controller;
    let doc = json!({
        "generator": "cargo run --release -p exo_rigid --example arm_gain_figures",
        "scenario": scenario_path,
        "tau_d": {"amplitude_nm": a[0], "angular_frequency_rad_per_s": paper.disturbance.angular_frequency_rad_per_s},
        "paper": {
            "ntsmc": {"m1": c.m1, "n1": c.n1, "m2": c.m2, "n2": c.n2, "m3": c.m3, "n3": c.n3,
                      "a": c.a, "b": c.b, "eta": c.eta, "k1": c.k1},
            "ftdo": ftdo_json(&paper.observer.fixed_time),
            "disturbance_rate_bound": paper.observer.disturbance_rate_bound,
        },
        "rules": {
            "l_margin": L_MARGIN, "g_over_l": G_OVER_L, "lambda1_over_min": LAMBDA1_OVER_MIN,
            "error_for_speed_rad": ERROR_FOR_SPEED_RAD,
        },
        "arms": [
            arm::<2>("planar-2link", &paper, 181)?,
            arm::<5>("puma560-5dof-paper", &paper, 13)?,
            arm::<7>("panda", &paper, 9)?,
        ],
    });
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&out, text).map_err(|e| format!("{out}: {e}"))?;
    Ok(())
}
