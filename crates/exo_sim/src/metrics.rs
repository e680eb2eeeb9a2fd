//! Figures of merit computed from a recorded run.

use exo_control::SinusoidReference;
use exo_model::{ArmDynamics, JointVectorN};

use crate::load::SinusoidDisturbance;
use serde::Serialize;

use crate::recording::Sample;

/// The first time after which |x(t)| stays below `tolerance`; `None` if it is above at the end.
pub fn settling_time(
    times: &[f64],
    values: impl Iterator<Item = f64>,
    tolerance: f64,
) -> Option<f64> {
    let mut last_above: Option<usize> = None;
    let mut n = 0;
    for (k, v) in values.enumerate() {
        if v.is_nan() || v.abs() >= tolerance {
            last_above = Some(k);
        }
        n = k + 1;
    }
    match last_above {
        None => times.first().copied(),
        Some(k) if k + 1 >= n => None,
        Some(k) => times.get(k + 1).copied(),
    }
}

/// The samples of the second half of a run (t ≥ t_end / 2), where the steady-state measures are
/// taken.
pub fn second_half<const N: usize>(samples: &[Sample<N>]) -> &[Sample<N>] {
    let end = samples.last().map_or(0.0, |s| s.t_s);
    let k = samples.partition_point(|s| s.t_s < 0.5 * end);
    &samples[k..]
}

/// The root mean square of `values` (0 for none).
pub fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// The largest per-joint RMS of a signal over `samples` (rad for e1).
pub fn max_joint_rms<const N: usize>(
    samples: &[Sample<N>],
    f: impl Fn(&Sample<N>) -> JointVectorN<N>,
) -> f64 {
    (0..N)
        .map(|i| rms(samples.iter().map(|s| f(s)[i])))
        .fold(0.0, f64::max)
}

/// The largest per-joint RMS of a signal's sample-to-sample steps (N·m for τ: the switching
/// amplitude).
pub fn max_joint_step_rms<const N: usize>(
    samples: &[Sample<N>],
    f: impl Fn(&Sample<N>) -> JointVectorN<N>,
) -> f64 {
    (0..N)
        .map(|i| rms(samples.windows(2).map(|w| f(&w[1])[i] - f(&w[0])[i])))
        .fold(0.0, f64::max)
}

/// A signal's total variation over `samples`, summed over the joints, per second of `span_s`
/// (N·m/s for a torque: chattering).
pub fn variation_rate<const N: usize>(
    samples: &[Sample<N>],
    span_s: f64,
    f: impl Fn(&Sample<N>) -> JointVectorN<N>,
) -> f64 {
    samples
        .windows(2)
        .map(|w| (f(&w[1]) - f(&w[0])).abs().sum())
        .sum::<f64>()
        / span_s
}

/// The largest |f_i| over the samples and the joints.
pub fn peak<const N: usize>(
    samples: &[Sample<N>],
    f: impl Fn(&Sample<N>) -> JointVectorN<N>,
) -> f64 {
    samples.iter().map(|s| f(s).amax()).fold(0.0, f64::max)
}

/// The largest |τ_i| / limit_i over the torques and the joints.
pub fn peak_over_limit<'a, const N: usize>(
    torques_nm: impl Iterator<Item = &'a JointVectorN<N>>,
    limits_nm: &[f64; N],
) -> f64 {
    torques_nm
        .map(|t| {
            (0..N)
                .map(|i| t[i].abs() / limits_nm[i])
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Settling times of one signal, per joint, at one tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettlingTimes<const N: usize = 5> {
    /// The band |x| < tolerance.
    pub tolerance: f64,
    /// Per joint (s); `None`: not settled by the end of the run.
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub per_joint_s: [Option<f64>; N],
}

impl<const N: usize> SettlingTimes<N> {
    /// The slowest joint, or `None` if any joint did not settle.
    pub fn worst_s(&self) -> Option<f64> {
        self.per_joint_s
            .iter()
            .try_fold(0.0_f64, |acc, t| t.map(|t| acc.max(t)))
    }
}

/// How the observer error δ = d − v_o converged, per joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverConvergence<const N: usize = 5> {
    /// The band |δ| < tolerance (rad/s²).
    pub tolerance: f64,
    /// First entry into the band (s).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub first_entry_s: [Option<f64>; N],
    /// Settling into the band for good (s).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub settle_s: [Option<f64>; N],
    /// Largest |δ| after the first entry (rad/s²): above the tolerance means the error left the band
    /// again.
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub max_after_entry: [f64; N],
    /// |δ(0)| (rad/s²).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub initial_abs: [f64; N],
    /// First time δ changes sign relative to δ(0) (s): the estimate crosses the true value.
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub first_crossing_s: [Option<f64>; N],
    /// Largest |δ| of the opposite sign to δ(0), as a fraction of |δ(0)| (overshoot).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub overshoot_fraction: [f64; N],
    /// Largest |δ| of the opposite sign to δ(0) (rad/s²).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub overshoot_abs: [f64; N],
}

impl<const N: usize> ObserverConvergence<N> {
    /// Convergence of δ_k = `delta(k)` sampled at `times`.
    pub fn compute(
        times: &[f64],
        delta: impl Fn(usize) -> JointVectorN<N>,
        tolerance: f64,
    ) -> Self {
        let n = times.len();
        let mut out = Self {
            tolerance,
            first_entry_s: [None; N],
            settle_s: [None; N],
            max_after_entry: [0.0; N],
            initial_abs: [0.0; N],
            first_crossing_s: [None; N],
            overshoot_fraction: [0.0; N],
            overshoot_abs: [0.0; N],
        };
        for i in 0..N {
            let series = || (0..n).map(|k| delta(k)[i]);
            out.settle_s[i] = settling_time(times, series(), tolerance);
            let entry = series().position(|x| x.abs() < tolerance);
            out.first_entry_s[i] = entry.map(|k| times[k]);
            if let Some(k) = entry {
                out.max_after_entry[i] = series().skip(k).map(f64::abs).fold(0.0, f64::max);
            }
            out.initial_abs[i] = series().next().map_or(0.0, f64::abs);
            if let Some(d0) = series().next().filter(|d0| *d0 != 0.0) {
                let opposite = series().map(|x| -x * d0.signum()).fold(0.0, f64::max);
                out.overshoot_abs[i] = opposite;
                out.overshoot_fraction[i] = opposite / d0.abs();
                out.first_crossing_s[i] = series()
                    .position(|x| x * d0.signum() < 0.0)
                    .map(|k| times[k]);
            }
        }
        out
    }
}

/// Total variation per second of τ*(t) = M(x_d) ẍ_d + C(x_d, ẋ_d) ẋ_d + G(x_d) + τ_d(t) over
/// [t0, t1], sampled every `dt_s`: the torque a perfectly tracking smooth controller applies (τ_h = 0
/// on the reference). A yardstick for the chattering index.
pub fn ideal_torque_variation<const N: usize, A: ArmDynamics<N>>(
    arm: &A,
    reference: &SinusoidReference<N>,
    disturbance: &SinusoidDisturbance<N>,
    (t0, t1): (f64, f64),
    dt_s: f64,
) -> [f64; N] {
    let torque = |t: f64| {
        let r = reference.sample(t);
        let terms = arm.terms(&r.q, &r.qd);
        terms.mass * r.qdd + terms.velocity_torque + terms.gravity + disturbance.torque(t)
    };
    let steps = ((t1 - t0) / dt_s).round().max(1.0) as usize;
    let mut tv = JointVectorN::zeros();
    let mut previous = torque(t0);
    for k in 1..=steps {
        let now = torque(t0 + k as f64 * dt_s);
        tv += (now - previous).abs();
        previous = now;
    }
    (tv / (t1 - t0)).into()
}

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics<const N: usize = 5> {
    /// Settling of |e1| for each requested tolerance (rad).
    pub tracking: Vec<SettlingTimes<N>>,
    /// Convergence of |d − v_o|.
    pub observer: ObserverConvergence<N>,
    /// max |τ_i| (N·m).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub peak_abs_tau_nm: [f64; N],
    /// When the peak happened (s).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub peak_tau_time_s: [f64; N],
    /// max |e1_i| over the run (rad).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub peak_abs_e1_rad: [f64; N],
    /// RMS of e1 after the joint settled at the first tracking tolerance (rad).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub rms_e1_after_settling_rad: [Option<f64>; N],
    /// Total variation of τ per second over the second half of the run (N·m/s).
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub chattering_nm_per_s: [f64; N],
    /// max |ḋ| by finite differences of the recorded d (rad/s³): compare with the bound L the
    /// observer's T_o assumes.
    #[serde(serialize_with = "exo_model::per_joint::serialize")]
    pub max_abs_d_rate: [f64; N],
}

fn joint<'a, const N: usize>(
    samples: &'a [Sample<N>],
    f: impl Fn(&Sample<N>) -> JointVectorN<N> + 'a,
    i: usize,
) -> impl Iterator<Item = f64> + 'a {
    samples.iter().map(move |s| f(s)[i])
}

impl<const N: usize> RunMetrics<N> {
    /// Computes every metric from the samples of one run.
    pub fn compute(
        samples: &[Sample<N>],
        tracking_tolerances_rad: &[f64],
        observer_tolerance: f64,
    ) -> Self {
        let times: Vec<f64> = samples.iter().map(|s| s.t_s).collect();
        let tracking: Vec<SettlingTimes<N>> = tracking_tolerances_rad
            .iter()
            .map(|&tol| SettlingTimes {
                tolerance: tol,
                per_joint_s: std::array::from_fn(|i| {
                    settling_time(&times, joint(samples, |s| s.e1, i), tol)
                }),
            })
            .collect();

        let observer = ObserverConvergence::compute(
            &times,
            |k| samples[k].d - samples[k].v_o,
            observer_tolerance,
        );

        let mut peak_abs_tau_nm = [0.0; N];
        let mut peak_tau_time_s = [0.0; N];
        let mut peak_abs_e1_rad = [0.0_f64; N];
        for s in samples {
            for i in 0..N {
                peak_abs_e1_rad[i] = peak_abs_e1_rad[i].max(s.e1[i].abs());
                if s.tau[i].abs() > peak_abs_tau_nm[i] {
                    peak_abs_tau_nm[i] = s.tau[i].abs();
                    peak_tau_time_s[i] = s.t_s;
                }
            }
        }

        let rms_e1_after_settling_rad = std::array::from_fn(|i| {
            let start = tracking.first()?.per_joint_s[i]?;
            let (sum, n) = samples
                .iter()
                .filter(|s| s.t_s >= start)
                .fold((0.0, 0usize), |(sum, n), s| {
                    (sum + s.e1[i] * s.e1[i], n + 1)
                });
            (n > 0).then(|| (sum / n as f64).sqrt())
        });

        let mut chattering_nm_per_s = [0.0; N];
        if let (Some(first), Some(last)) = (samples.first(), samples.last()) {
            let half = 0.5 * (first.t_s + last.t_s);
            let second_half: Vec<&Sample<N>> = samples.iter().filter(|s| s.t_s >= half).collect();
            let span = last.t_s - half;
            if span > 0.0 {
                let tv: JointVectorN<N> = second_half
                    .windows(2)
                    .map(|w| (w[1].tau - w[0].tau).abs())
                    .sum();
                chattering_nm_per_s = (tv / span).into();
            }
        }

        let mut max_abs_d_rate = [0.0; N];
        for w in samples.windows(2) {
            let rate = (w[1].d - w[0].d).abs() / (w[1].t_s - w[0].t_s);
            for (m, r) in max_abs_d_rate.iter_mut().zip(rate.iter()) {
                *m = f64::max(*m, *r);
            }
        }

        Self {
            tracking,
            observer,
            peak_abs_tau_nm,
            peak_tau_time_s,
            peak_abs_e1_rad,
            rms_e1_after_settling_rad,
            chattering_nm_per_s,
            max_abs_d_rate,
        }
    }
}
