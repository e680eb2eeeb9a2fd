//! Plant-side torques that the controller does not know: the external disturbance τ_d and the
//! human interaction torque τ_h (paper eqs 1-2).

use exo_control::SinusoidReference;
use exo_model::JointVectorN;
use serde::Deserialize;

/// τ_d,i(t) = A_i sin(ω t); the paper uses A_i = 0.5 N·m, ω = 1 rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidDisturbance<const N: usize = 5> {
    /// A_i per joint (N·m).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub amplitude_nm: [f64; N],
    /// ω (rad/s).
    pub angular_frequency_rad_per_s: f64,
}

impl<const N: usize> SinusoidDisturbance<N> {
    /// τ_d(t) (N·m). `libm::sin` like the rest of the loop's trigonometry (exo_model's Trig).
    #[inline]
    pub fn torque(&self, t_s: f64) -> JointVectorN<N> {
        JointVectorN::from(self.amplitude_nm) * libm::sin(self.angular_frequency_rad_per_s * t_s)
    }
}

/// τ_h = k_s (q − q_d) + k_d (q̇ − q̇_d) (eq 2): the human limb pulling towards its intent q_d.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionTorque {
    /// k_s (N·m/rad).
    pub stiffness_nm_per_rad: f64,
    /// k_d (N·m·s/rad).
    pub damping_nm_s_per_rad: f64,
}

impl InteractionTorque {
    /// τ_h at a state, given the human's intended q_d and q̇_d.
    #[inline]
    pub fn torque<const N: usize>(
        &self,
        q: &JointVectorN<N>,
        qd: &JointVectorN<N>,
        q_intent: &JointVectorN<N>,
        qd_intent: &JointVectorN<N>,
    ) -> JointVectorN<N> {
        (q - q_intent) * self.stiffness_nm_per_rad + (qd - qd_intent) * self.damping_nm_s_per_rad
    }
}

/// Everything that loads the plant besides the commanded torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantLoad<const N: usize = 5> {
    /// τ_d.
    pub disturbance: SinusoidDisturbance<N>,
    /// τ_h.
    pub interaction: InteractionTorque,
    /// The human's intended trajectory (the paper uses the controller's reference).
    pub human_intent: SinusoidReference,
}

impl<const N: usize> PlantLoad<N> {
    /// No disturbance and no human: the plant feels only the commanded torque.
    pub fn none() -> Self {
        Self {
            disturbance: SinusoidDisturbance {
                amplitude_nm: [0.0; N],
                angular_frequency_rad_per_s: 0.0,
            },
            interaction: InteractionTorque {
                stiffness_nm_per_rad: 0.0,
                damping_nm_s_per_rad: 0.0,
            },
            human_intent: SinusoidReference::paper(),
        }
    }

    /// τ_d + τ_h at time t and state (q, q̇) (N·m); it enters eq (1) on the left-hand side.
    #[inline]
    pub fn torque(&self, t_s: f64, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointVectorN<N> {
        let intent = self.human_intent.sample(t_s);
        self.disturbance.torque(t_s) + self.interaction.torque(q, qd, &intent.q, &intent.qd)
    }
}
