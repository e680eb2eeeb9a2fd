//! Desired joint trajectories.

use exo_model::{JointVector, N_JOINTS};
use serde::Deserialize;

/// The desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceSample {
    /// x_d (rad).
    pub q: JointVector,
    /// ẋ_d (rad/s).
    pub qd: JointVector,
    /// ẍ_d (rad/s²).
    pub qdd: JointVector,
}

/// x_d,i(t) = offset + A sin(ω t + i φ), i = 1..5; the paper's section 4 uses A = 1, ω = 1,
/// φ = π/5, offset 0.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidReference {
    /// A (rad).
    pub amplitude_rad: f64,
    /// ω (rad/s).
    pub angular_frequency_rad_per_s: f64,
    /// φ: phase added per joint index (rad).
    pub phase_step_rad: f64,
    /// Constant offset (rad).
    #[serde(default)]
    pub offset_rad: f64,
}

impl SinusoidReference {
    /// The paper's x_d,i = sin(t + iπ/5).
    pub fn paper() -> Self {
        Self {
            amplitude_rad: 1.0,
            angular_frequency_rad_per_s: 1.0,
            phase_step_rad: std::f64::consts::PI / 5.0,
            offset_rad: 0.0,
        }
    }

    /// The reference and its first two derivatives at time `t` (s).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let (a, w) = (self.amplitude_rad, self.angular_frequency_rad_per_s);
        // Two sin_cos calls: the joint angles ωt + iφ follow by rotating through φ, joint by joint.
        let (mut s, mut c) = (w * t).sin_cos();
        let (sp, cp) = self.phase_step_rad.sin_cos();
        let mut out = ReferenceSample::default();
        for i in 0..N_JOINTS {
            (s, c) = (s * cp + c * sp, c * cp - s * sp);
            out.q[i] = self.offset_rad + a * s;
            out.qd[i] = a * w * c;
            out.qdd[i] = -a * w * w * s;
        }
        out
    }
}
