//! The controller's part of reading `resources/` at `fmi2Instantiate`
//! (`fmi3InstantiateCoSimulation`): the manifest's start values as the N-joint controller's
//! parameters, the host's token checked against the description they give, and the controller
//! built on the arm's rigid-body model. Reading the files and the checks both arm FMUs share are
//! `exo_arm_common` ([`exo_arm_common::Resources`], [`exo_arm_common::HostToken`]).

use exo_arm_common::{ArmFmuError, HostToken, Manifest, Resources};
use exo_controller_core::variables::{arm_table_for, Role};
use exo_controller_core::Parameters;

use crate::{ArmController, ArmNominal, KIND};

fn is_parameter(role: Role) -> bool {
    matches!(role, Role::Parameter | Role::Tunable)
}

fn parameter(e: fmi_export::FmuError) -> ArmFmuError {
    ArmFmuError::Parameter(e.message)
}

/// The parameters of the N-joint table with the manifest's start values; every parameter of the
/// table must have one, and every value must name a parameter.
pub fn parameters<const N: usize>(manifest: &Manifest) -> Result<Parameters<N>, ArmFmuError> {
    let table = arm_table_for::<N>();
    let mut p = Parameters::<N>::start_values(table).map_err(parameter)?;
    for v in table.all().filter(|v| is_parameter(v.group.role)) {
        let value = manifest.start_value(&KIND, &v.name())?;
        p.set(&v, value).map_err(parameter)?;
    }
    manifest.refuse_unknown(&KIND, N, |name| {
        table
            .by_name(name)
            .is_some_and(|v| is_parameter(v.group.role))
    })?;
    Ok(p)
}

/// The controller for N joints from the resources, its token checked against the host's.
pub fn build<const N: usize>(
    resources: &Resources,
    host: HostToken<'_>,
) -> Result<ArmController<N>, ArmFmuError> {
    let model = resources.model::<N>()?;
    let p = parameters::<N>(&resources.manifest)?;
    host.check(&crate::description::description::<N>(), &|v| p.value(v))?;
    ArmController::<N>::with_parameters(ArmNominal(model), p).map_err(parameter)
}
