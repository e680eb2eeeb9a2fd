//! What the controller measures: the plant state, optionally delayed by whole samples and with
//! additive Gaussian noise (`[sensor]` in a scenario).

use exo_model::{ArmStateN, JointVectorN};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;
use serde::Deserialize;

use crate::SimError;

/// The longest measurement delay the loop supports (samples): the buffer is a fixed array, so the
/// loop stays allocation-free.
pub const MAX_DELAY_SAMPLES: usize = 16;

/// Measurement imperfections (`[sensor]`); the default is a perfect sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    /// Standard deviation of the noise added to each q_i (rad).
    #[serde(default)]
    pub noise_q_rad: f64,
    /// Standard deviation of the noise added to each q̇_i (rad/s).
    #[serde(default)]
    pub noise_qd_rad_per_s: f64,
    /// The controller sees the state of this many samples ago (0 = the current one).
    #[serde(default)]
    pub delay_samples: u32,
    /// Seed of the noise generator (runs are reproducible).
    #[serde(default)]
    pub seed: u64,
}

impl SensorConfig {
    /// Noise levels finite and ≥ 0; delay at most [`MAX_DELAY_SAMPLES`].
    pub fn validate(&self) -> Result<(), SimError> {
        for (key, v) in [
            ("sensor.noise_q_rad", self.noise_q_rad),
            ("sensor.noise_qd_rad_per_s", self.noise_qd_rad_per_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimError::InvalidScenario {
                    key: key.to_owned(),
                    rule: format!("must be finite and ≥ 0 (got {})", crate::show(v)),
                });
            }
        }
        if self.delay_samples as usize > MAX_DELAY_SAMPLES {
            return Err(SimError::InvalidScenario {
                key: "sensor.delay_samples".to_owned(),
                rule: format!(
                    "must be at most {MAX_DELAY_SAMPLES} (got {})",
                    self.delay_samples
                ),
            });
        }
        Ok(())
    }

    /// Whether the sensor is perfect (no noise, no delay).
    pub fn is_ideal(&self) -> bool {
        self.noise_q_rad == 0.0 && self.noise_qd_rad_per_s == 0.0 && self.delay_samples == 0
    }
}

/// The sensor's running state: a ring of past states and the noise generator.
#[derive(Debug, Clone)]
pub(crate) struct Sensor<const N: usize> {
    config: SensorConfig,
    history: [ArmStateN<N>; MAX_DELAY_SAMPLES + 1],
    samples_seen: usize,
    rng: Pcg64Mcg,
}

impl<const N: usize> Sensor<N> {
    pub(crate) fn new(config: SensorConfig) -> Self {
        Self {
            config,
            history: [ArmStateN::default(); MAX_DELAY_SAMPLES + 1],
            samples_seen: 0,
            rng: Pcg64Mcg::seed_from_u64(config.seed),
        }
    }

    /// Records the true state of this sample and returns what the controller measures. Before
    /// `delay_samples` samples exist, the oldest one is repeated (the sensor starts settled).
    #[inline]
    pub(crate) fn measure(&mut self, truth: &ArmStateN<N>) -> ArmStateN<N> {
        if self.config.is_ideal() {
            return *truth;
        }
        let ring = self.history.len();
        self.history[self.samples_seen % ring] = *truth;
        let delay = (self.config.delay_samples as usize).min(self.samples_seen);
        let delayed = self.history[(self.samples_seen - delay) % ring];
        self.samples_seen += 1;
        let mut noise = |sigma: f64| -> JointVectorN<N> {
            if sigma == 0.0 {
                JointVectorN::zeros()
            } else {
                JointVectorN::from_fn(|_, _| {
                    sigma
                        * <StandardNormal as Distribution<f64>>::sample(
                            &StandardNormal,
                            &mut self.rng,
                        )
                })
            }
        };
        let dq = noise(self.config.noise_q_rad);
        let dqd = noise(self.config.noise_qd_rad_per_s);
        ArmStateN {
            q: delayed.q + dq,
            qd: delayed.qd + dqd,
        }
    }
}
