//! The plant's part of reading `resources/` at instantiation: the manifest's start values as the
//! N-joint plant's parameters (each under the FMU's rule for it), the host's token checked
//! against the description they give, and the instance built on the arm's rigid-body model.
//! Reading the files and the checks both arm FMUs share are `exo_arm_common`.

use exo_arm_common::{ArmFmuError, HostToken, Manifest, Resources};
use fmi_export::description::Type;

use super::{description, start_in, table_for, ArmPlant, ArmResources, RigidArm, KIND};
use crate::variables::Slot;
use crate::{parameters_of, Parameters, PlantKind};

/// The start values as the N-joint plant's parameters: every parameter of the table once, each
/// value under the FMU's rule for it (the rule a host's fmi2Set meets).
pub fn parameters<const N: usize>(manifest: &Manifest) -> Result<Parameters<N>, ArmFmuError> {
    let table = table_for::<N>();
    let mut p = Parameters::<N>::start_values(table);
    for v in parameters_of(table) {
        let name = v.name();
        let value = manifest.start_value(&KIND, &name)?;
        let rule = |m: String| {
            ArmFmuError::Parameter(format!(
                "resources/{}: start value of {m}",
                KIND.manifest_file
            ))
        };
        if v.group.ty == Type::Integer {
            let Some(i) = as_i32(value) else {
                return Err(rule(format!("`{name}` = {value}: must be an integer")));
            };
            if let Slot::Engine(k) = v.group.slot {
                RigidArm::<N>::check_engine_parameter(k, i)
                    .map_err(|r| rule(format!("`{name}` {r}")))?;
            }
        }
        p.set(&v, value).map_err(|e| rule(e.message))?;
    }
    manifest.refuse_unknown(&KIND, N, |name| {
        table.by_name(name).is_some_and(|v| p.value(&v).is_some())
    })?;
    Ok(p)
}

fn as_i32(x: f64) -> Option<i32> {
    (x.fract() == 0.0 && x >= f64::from(i32::MIN) && x <= f64::from(i32::MAX)).then_some(x as i32)
}

/// The plant for N joints from the resources, its token checked against the host's.
pub fn build<const N: usize>(
    resources: &Resources,
    host: HostToken<'_>,
) -> Result<ArmPlant<N>, ArmFmuError> {
    let model = resources.model::<N>()?;
    let start = parameters::<N>(&resources.manifest)?;
    host.check(&description::<N>(), &|v| start_in(&start, v))?;
    Ok(ArmPlant::<N>::fresh(ArmResources { model, start }))
}
