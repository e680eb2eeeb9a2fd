//! Choosing between the corrected and the as-printed closed form at run time.

use serde::Deserialize;

use crate::PrintedAppendixArm;
use crate::{
    ArmDynamics, ConfigurationAnchor, DynamicsTerms, JointMatrix, JointVector, ModelError,
    PaperArm, PaperConstants,
};

/// Which reading of the appendix to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelVariant {
    /// [`PaperArm`]: corrections 1-5 and the Christoffel C.
    #[default]
    Corrected,
    /// [`PrintedAppendixArm`]: the appendix as printed (creates energy).
    AsPrinted,
}

/// A closed-form model of either variant, behind one type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClosedFormArm {
    /// The corrected model.
    Corrected(PaperArm),
    /// The printed model.
    AsPrinted(PrintedAppendixArm),
}

impl ClosedFormArm {
    /// The model of `variant` with `constants`.
    pub fn new(variant: ModelVariant, constants: &PaperConstants) -> Self {
        match variant {
            ModelVariant::Corrected => Self::Corrected(PaperArm::new(constants)),
            ModelVariant::AsPrinted => Self::AsPrinted(PrintedAppendixArm::new(constants)),
        }
    }
}

impl ArmDynamics for ClosedFormArm {
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix {
        match self {
            Self::Corrected(a) => a.mass_matrix(q),
            Self::AsPrinted(a) => a.mass_matrix(q),
        }
    }

    fn coriolis_matrix(&self, q: &JointVector, qd: &JointVector) -> JointMatrix {
        match self {
            Self::Corrected(a) => a.coriolis_matrix(q, qd),
            Self::AsPrinted(a) => a.coriolis_matrix(q, qd),
        }
    }

    fn gravity(&self, q: &JointVector) -> JointVector {
        match self {
            Self::Corrected(a) => a.gravity(q),
            Self::AsPrinted(a) => a.gravity(q),
        }
    }

    fn velocity_torque(&self, q: &JointVector, qd: &JointVector) -> JointVector {
        match self {
            Self::Corrected(a) => a.velocity_torque(q, qd),
            Self::AsPrinted(a) => a.velocity_torque(q, qd),
        }
    }

    // Always: the controller's `evaluate` compiles it into its AVX2 copy.
    #[inline(always)]
    fn terms(&self, q: &JointVector, qd: &JointVector) -> DynamicsTerms {
        match self {
            Self::Corrected(a) => a.terms(q, qd),
            Self::AsPrinted(a) => a.terms(q, qd),
        }
    }

    #[inline]
    fn joint_acceleration(
        &self,
        q: &JointVector,
        qd: &JointVector,
        tau_net: &JointVector,
    ) -> Result<JointVector, ModelError> {
        match self {
            Self::Corrected(a) => a.joint_acceleration(q, qd, tau_net),
            Self::AsPrinted(a) => a.joint_acceleration(q, qd, tau_net),
        }
    }

    #[inline(always)]
    fn anchor(&self, q: &JointVector) -> ConfigurationAnchor {
        match self {
            Self::Corrected(a) => a.anchor(q),
            Self::AsPrinted(a) => a.anchor(q),
        }
    }

    // Always: the plant's RK4 stage compiles this path into its AVX2 copy (exo_sim's `qdd`).
    #[inline(always)]
    fn joint_acceleration_near(
        &self,
        anchor: &ConfigurationAnchor,
        q: &JointVector,
        qd: &JointVector,
        tau_net: &JointVector,
    ) -> Result<JointVector, ModelError> {
        match self {
            Self::Corrected(a) => a.joint_acceleration_near(anchor, q, qd, tau_net),
            Self::AsPrinted(a) => a.joint_acceleration_near(anchor, q, qd, tau_net),
        }
    }
}
