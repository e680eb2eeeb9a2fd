//! Desired joint trajectories.

use exo_model::JointVectorN;
#[cfg(test)]
use exo_model::N_JOINTS;
use serde::Deserialize;

/// The desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample<const N: usize = 5> {
    /// x_d (rad).
    pub q: JointVectorN<N>,
    /// ẋ_d (rad/s).
    pub qd: JointVectorN<N>,
    /// ẍ_d (rad/s²).
    pub qdd: JointVectorN<N>,
}

impl<const N: usize> Default for ReferenceSample<N> {
    fn default() -> Self {
        Self {
            q: JointVectorN::<N>::zeros(),
            qd: JointVectorN::<N>::zeros(),
            qdd: JointVectorN::<N>::zeros(),
        }
    }
}

/// The parameters of x_d,i(t) = offset + A sin(ω t + i φ), i = 1..N (the same formula for any
/// joint count N), as a scenario file writes them; [`SinusoidReference`] evaluates them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidParameters {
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

impl SinusoidParameters {
    /// The paper's section 4: A = 1, ω = 1, φ = π/5, offset 0.
    pub fn paper() -> Self {
        Self {
            amplitude_rad: 1.0,
            angular_frequency_rad_per_s: 1.0,
            phase_step_rad: std::f64::consts::PI / 5.0,
            offset_rad: 0.0,
        }
    }
}

/// x_d,i(t) = offset + A sin(ω t + i φ), i = 1..N; the paper's section 4 uses A = 1, ω = 1,
/// φ = π/5, offset 0.
///
/// Deserialises from the fields of [`SinusoidParameters`]. The parameters are private so that
/// the rotation by φ, computed once here instead of at every sample, cannot go stale.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(from = "SinusoidParameters")]
pub struct SinusoidReference {
    parameters: SinusoidParameters,
    /// (sin φ, cos φ).
    phase_step_sin_cos: (f64, f64),
}

impl From<SinusoidParameters> for SinusoidReference {
    fn from(parameters: SinusoidParameters) -> Self {
        Self::new(parameters)
    }
}

impl SinusoidReference {
    /// The reference with these parameters.
    pub fn new(parameters: SinusoidParameters) -> Self {
        Self {
            parameters,
            phase_step_sin_cos: libm::sincos(parameters.phase_step_rad),
        }
    }

    /// The paper's x_d,i = sin(t + iπ/5).
    pub fn paper() -> Self {
        Self::new(SinusoidParameters::paper())
    }

    /// The parameters it was made from.
    pub fn parameters(&self) -> &SinusoidParameters {
        &self.parameters
    }

    /// The reference and its first two derivatives at time `t` (s).
    #[inline]
    pub fn sample<const N: usize>(&self, t: f64) -> ReferenceSample<N> {
        let p = &self.parameters;
        let (a, w) = (p.amplitude_rad, p.angular_frequency_rad_per_s);
        // One sincos call (libm's, as in exo_model's Trig: cheaper than glibc's, the same on every
        // platform): the joint angles ωt + iφ follow by rotating through φ, joint by joint.
        let (mut s, mut c) = libm::sincos(w * t);
        let (sp, cp) = self.phase_step_sin_cos;
        let mut out = ReferenceSample::default();
        for i in 0..N {
            (s, c) = (s * cp + c * sp, c * cp - s * sp);
            out.q[i] = p.offset_rad + a * s;
            out.qd[i] = a * w * c;
            out.qdd[i] = -a * w * w * s;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;
    use exo_model::JointVector;

    /// The sampling as it was before φ's rotation was cached (sin φ, cos φ at every call).
    fn uncached_sample(p: &SinusoidParameters, t: f64) -> ReferenceSample {
        let (a, w) = (p.amplitude_rad, p.angular_frequency_rad_per_s);
        let (mut s, mut c) = libm::sincos(w * t);
        let (sp, cp) = libm::sincos(p.phase_step_rad);
        let mut out = ReferenceSample::default();
        for i in 0..N_JOINTS {
            (s, c) = (s * cp + c * sp, c * cp - s * sp);
            out.q[i] = p.offset_rad + a * s;
            out.qd[i] = a * w * c;
            out.qdd[i] = -a * w * w * s;
        }
        out
    }

    fn bits(v: &JointVector) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn cached_phase_rotation_gives_the_uncached_samples_bit_for_bit() {
        let mut rng = Pcg64::seed_from_u64(41);
        let mut params = vec![SinusoidParameters::paper()];
        params.extend((0..200).map(|_| SinusoidParameters {
            amplitude_rad: rng.random_range(-2.0..2.0),
            angular_frequency_rad_per_s: rng.random_range(0.0..20.0),
            phase_step_rad: rng.random_range(-7.0..7.0),
            offset_rad: rng.random_range(-1.0..1.0),
        }));
        for p in &params {
            let reference = SinusoidReference::new(*p);
            for _ in 0..50 {
                let t = rng.random_range(0.0..100.0);
                let (got, expected) = (reference.sample(t), uncached_sample(p, t));
                for (g, e) in [
                    (got.q, expected.q),
                    (got.qd, expected.qd),
                    (got.qdd, expected.qdd),
                ] {
                    assert_eq!(bits(&g), bits(&e), "{p:?} at t = {t}");
                }
            }
        }
    }

    /// Independent truth: each joint's sin(ωt + iφ) evaluated directly, to round-off.
    #[test]
    fn samples_are_the_sinusoid_and_its_derivatives() {
        let p = SinusoidParameters {
            amplitude_rad: 0.7,
            angular_frequency_rad_per_s: 2.0,
            phase_step_rad: 0.4,
            offset_rad: 0.1,
        };
        let reference = SinusoidReference::new(p);
        for t in [0.0, 0.3, 1.7, 12.5] {
            let r: ReferenceSample = reference.sample(t);
            for i in 0..N_JOINTS {
                let (s, c) = (2.0 * t + 0.4 * (i + 1) as f64).sin_cos();
                assert!((r.q[i] - (0.1 + 0.7 * s)).abs() < 1e-14);
                assert!((r.qd[i] - 1.4 * c).abs() < 1e-14);
                assert!((r.qdd[i] + 2.8 * s).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn deserialises_from_the_parameter_fields() {
        let text = "amplitude_rad = 0.5\nangular_frequency_rad_per_s = 1.0\nphase_step_rad = 0.2\n";
        let r: SinusoidReference = toml::from_str(text).unwrap();
        let expected = SinusoidReference::new(SinusoidParameters {
            amplitude_rad: 0.5,
            angular_frequency_rad_per_s: 1.0,
            phase_step_rad: 0.2,
            offset_rad: 0.0,
        });
        assert_eq!(r, expected);
        assert_eq!(r.sample::<N_JOINTS>(0.9), expected.sample::<N_JOINTS>(0.9));
        assert!(toml::from_str::<SinusoidReference>(&format!("{text}phase = 1.0\n")).is_err());
    }
}
