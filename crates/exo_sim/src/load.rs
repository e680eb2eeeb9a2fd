//! Plant-side torques that the controller does not know: the external disturbance τ_d and the
//! human interaction torque τ_h (paper eqs 1-2).

use exo_control::SinusoidReference;
use exo_model::per_joint::PerJoint;
use exo_model::JointVectorN;
use serde::Deserialize;

/// τ_d,i(t) = A_i sin(ω_i t + ψ_i); the paper uses A_i = 0.5 N·m, ω_i = 1 rad/s, ψ_i = 0.
/// `angular_frequency_rad_per_s` is one number (every joint) or a list of N; `phase_rad` (ψ_i,
/// a list of N) is optional, 0 on every joint by default.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidDisturbance<const N: usize = 5> {
    /// A_i per joint (N·m).
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub amplitude_nm: [f64; N],
    /// ω (rad/s), one for every joint or one per joint.
    pub angular_frequency_rad_per_s: PerJoint<N>,
    /// ψ_i per joint (rad); none: 0 (and no addition of 0, which would turn a −0 angle into +0).
    #[serde(default, deserialize_with = "exo_model::per_joint::deserialize_option")]
    pub phase_rad: Option<[f64; N]>,
}

impl<const N: usize> SinusoidDisturbance<N> {
    /// A sin(ω t) on every joint, the paper's form.
    pub fn uniform(amplitude_nm: [f64; N], angular_frequency_rad_per_s: f64) -> Self {
        Self {
            amplitude_nm,
            angular_frequency_rad_per_s: PerJoint::All(angular_frequency_rad_per_s),
            phase_rad: None,
        }
    }

    /// τ_d(t) (N·m). `libm::sin` like the rest of the loop's trigonometry (exo_model's Trig).
    #[inline(always)]
    pub fn torque(&self, t_s: f64) -> JointVectorN<N> {
        match (&self.angular_frequency_rad_per_s, &self.phase_rad) {
            // The paper's form: one sine for every joint (its bits and its cost).
            (PerJoint::All(w), None) => self.torque_from_sin(libm::sin(w * t_s)),
            (w, phase) => JointVectorN::from_fn(|i, _| {
                let angle = w.get(i) * t_s;
                let angle = phase.map_or(angle, |p| angle + p[i]);
                self.amplitude_nm[i] * libm::sin(angle)
            }),
        }
    }

    /// ω t (rad) in the paper's form (one ω, no phases), whose sine gives τ_d(t) through
    /// [`Self::torque_from_sin`]; none in the other forms.
    #[inline(always)]
    pub fn uniform_angle_rad(&self, t_s: f64) -> Option<f64> {
        match (&self.angular_frequency_rad_per_s, &self.phase_rad) {
            (PerJoint::All(w), None) => Some(w * t_s),
            _ => None,
        }
    }

    /// τ_d in the paper's form from `libm::sin` of [`Self::uniform_angle_rad`].
    #[inline(always)]
    pub fn torque_from_sin(&self, sin: f64) -> JointVectorN<N> {
        JointVectorN::from(self.amplitude_nm) * sin
    }
}

/// τ_h = k_s (q − q_d) + k_d (q̇ − q̇_d) (eq 2): the human limb pulling towards its intent q_d.
/// Each gain is one number (every joint) or a list of N.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionTorque<const N: usize = 5> {
    /// k_s (N·m/rad).
    pub stiffness_nm_per_rad: PerJoint<N>,
    /// k_d (N·m·s/rad).
    pub damping_nm_s_per_rad: PerJoint<N>,
}

impl<const N: usize> InteractionTorque<N> {
    /// The same k_s and k_d on every joint, the paper's form.
    pub fn uniform(stiffness_nm_per_rad: f64, damping_nm_s_per_rad: f64) -> Self {
        Self {
            stiffness_nm_per_rad: PerJoint::All(stiffness_nm_per_rad),
            damping_nm_s_per_rad: PerJoint::All(damping_nm_s_per_rad),
        }
    }

    /// Whether τ_h is 0 at every state (both gains 0 on every joint).
    pub fn is_zero(&self) -> bool {
        let zero = |k: &PerJoint<N>| k.to_array().iter().all(|x| *x == 0.0);
        zero(&self.stiffness_nm_per_rad) && zero(&self.damping_nm_s_per_rad)
    }

    /// τ_h at a state, given the human's intended q_d and q̇_d. Always inlined: the plant's RK4
    /// stage compiles it into its AVX2 copy (`plant::qdd`).
    #[inline(always)]
    pub fn torque(
        &self,
        q: &JointVectorN<N>,
        qd: &JointVectorN<N>,
        q_intent: &JointVectorN<N>,
        qd_intent: &JointVectorN<N>,
    ) -> JointVectorN<N> {
        match (&self.stiffness_nm_per_rad, &self.damping_nm_s_per_rad) {
            (PerJoint::All(ks), PerJoint::All(kd)) => (q - q_intent) * *ks + (qd - qd_intent) * *kd,
            (ks, kd) => {
                (q - q_intent).component_mul(&JointVectorN::from(ks.to_array()))
                    + (qd - qd_intent).component_mul(&JointVectorN::from(kd.to_array()))
            }
        }
    }
}

/// Everything that loads the plant besides the commanded torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantLoad<const N: usize = 5> {
    /// τ_d.
    pub disturbance: SinusoidDisturbance<N>,
    /// τ_h.
    pub interaction: InteractionTorque<N>,
    /// The human's intended trajectory (the paper uses the controller's reference).
    pub human_intent: SinusoidReference<N>,
}

impl<const N: usize> PlantLoad<N> {
    /// No disturbance and no human: the plant feels only the commanded torque.
    pub fn none() -> Self {
        Self {
            disturbance: SinusoidDisturbance::uniform([0.0; N], 0.0),
            interaction: InteractionTorque::uniform(0.0, 0.0),
            human_intent: SinusoidReference::paper(),
        }
    }

    /// τ_d + τ_h at time t and state (q, q̇) (N·m); it enters eq (1) on the left-hand side.
    #[inline]
    pub fn torque(&self, t_s: f64, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointVectorN<N> {
        let intent = self.human_intent.sample_state(t_s);
        self.disturbance.torque(t_s) + self.interaction.torque(q, qd, &intent.q, &intent.qd)
    }
}
