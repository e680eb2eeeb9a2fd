//! The arm controller's modelDescriptions (FMI 2.0 and 3.0) for N joints, with the start values
//! of its resources: the packaging command writes them, the binary recomputes the GUID (the
//! instantiation token in FMI 3.0) at instantiation.

use exo_controller_core::description::{dependencies_in, DEFAULT_STEP_S, UNITS};
use exo_controller_core::variables::{arm_table_for, Slot, Variable};
use exo_controller_core::Parameters;
use fmi_export::description::ModelDescription;

use crate::MODEL_IDENTIFIER;

fn dependencies<const N: usize>(v: &Variable) -> Vec<usize> {
    dependencies_in(arm_table_for::<N>(), N, v)
}

/// The description of the N-joint controller (the start values come with it:
/// [`model_description`], [`model_description_fmi3`]).
pub fn description<const N: usize>() -> ModelDescription<Slot> {
    ModelDescription {
        model_identifier: MODEL_IDENTIFIER,
        description: "Fixed-time disturbance observer (FTDO) and non-singular terminal sliding-mode fixed-time controller (NTSMC) of Zhang et al. 2020 for a serial arm read from resources/ (URDF + arm file)",
        version: env!("CARGO_PKG_VERSION"),
        units: &UNITS,
        default_experiment: [0.0, 10.0, DEFAULT_STEP_S],
        table: arm_table_for::<N>(),
        output_dependencies: dependencies::<N>,
        initial_dependencies: dependencies::<N>,
    }
}

/// `modelDescription.xml` with the start values `p`.
pub fn model_description<const N: usize>(p: &Parameters<N>) -> String {
    description::<N>().xml_with_starts(&|v| p.value(v))
}

/// The FMI 3.0 `modelDescription.xml` with the start values `p` (the joint vectors as arrays
/// with `<Dimension start="N"/>`).
pub fn model_description_fmi3<const N: usize>(p: &Parameters<N>) -> String {
    description::<N>().xml3_with_starts(&|v| p.value(v))
}
