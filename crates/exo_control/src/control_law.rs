//! [`ControlLaw`]: any of the compared controllers (the NTSMC, a baseline, a baseline with the
//! observer's estimate fed forward), chosen at run time, behind the one [`JointController`]
//! interface.

use exo_model::{ArmDynamics, ArmStateN, JointVectorN};

use crate::baseline_ftdo::BaselineFtdoController;
use crate::controller::FixedTimeController;
use crate::data::ControllerData;
use crate::law::{BaselineController, JointController};
use crate::reference::ReferenceSample;
use crate::{ControlError, DisturbanceObserver};

/// Any of the compared controllers, chosen at run time.
#[derive(Debug, Clone, PartialEq)]
// Clippy sizes the variants with N unknown (the baseline's arrays counted as empty); for the
// paper's N = 5 the two are close, and boxing would put the controller behind a pointer.
#[allow(clippy::large_enum_variant)]
pub enum ControlLaw<A, const N: usize = 5> {
    /// The paper's NTSMC with its observer (or its finite-time form).
    Ntsmc(FixedTimeController<A, N>),
    /// PD + gravity compensation or computed torque.
    Baseline(BaselineController<A, N>),
    /// PD + gravity or computed torque with the observer's estimate fed forward.
    BaselineFtdo(BaselineFtdoController<A, N>),
}

impl<const N: usize, A: ArmDynamics<N>> ControlLaw<A, N> {
    /// The nominal model the law uses.
    pub fn nominal(&self) -> &A {
        match self {
            Self::Ntsmc(c) => c.nominal(),
            Self::Baseline(c) => c.nominal(),
            Self::BaselineFtdo(c) => c.nominal(),
        }
    }

    /// The observer feeding the law (`None` for the baselines without one).
    pub fn observer(&self) -> &DisturbanceObserver {
        match self {
            Self::Ntsmc(c) => c.observer(),
            Self::BaselineFtdo(c) => c.observer(),
            Self::Baseline(_) => &DisturbanceObserver::None,
        }
    }

    /// The NTSMC, if this is one.
    pub fn as_ntsmc(&self) -> Option<&FixedTimeController<A, N>> {
        match self {
            Self::Ntsmc(c) => Some(c),
            Self::Baseline(_) | Self::BaselineFtdo(_) => None,
        }
    }
}

impl<const N: usize, A: ArmDynamics<N>> JointController<N> for ControlLaw<A, N> {
    #[inline]
    fn evaluate(
        &self,
        data: &mut ControllerData<N>,
        measured: &ArmStateN<N>,
        reference: &ReferenceSample<N>,
    ) -> Result<JointVectorN<N>, ControlError> {
        match self {
            Self::Ntsmc(c) => c.evaluate(data, measured, reference),
            Self::Baseline(c) => c.evaluate(data, measured, reference),
            Self::BaselineFtdo(c) => c.evaluate(data, measured, reference),
        }
    }

    #[inline]
    fn advance(&self, data: &mut ControllerData<N>, dt_s: f64) -> Result<(), ControlError> {
        match self {
            Self::Ntsmc(c) => c.advance(data, dt_s),
            Self::Baseline(c) => c.advance(data, dt_s),
            Self::BaselineFtdo(c) => c.advance(data, dt_s),
        }
    }
}
