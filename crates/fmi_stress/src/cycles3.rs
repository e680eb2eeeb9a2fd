//! Lifecycle cycles of an FMI 3.0 FMU for the leak check, the FMI 3.0 counterpart of
//! [`crate::cycles`]: instantiate, initialize, set the Float64 inputs (their start values), read
//! every Float64 output, step, terminate, free; every [`STATE_EVERY`]th cycle also saves an FMU
//! state, serializes, deserializes and restores it, and frees one of the two states, alternately
//! (the importer frees the other before `fmi3FreeInstance`). Driven through `fmi_import::fmi3`:
//! the same C calls, and valgrind watches the whole process.

use std::path::Path;

use fmi_import::fmi3::{Fmu3, VariableType};
use fmi_import::Causality;

use crate::cycles::{STATE_EVERY, STEPS_PER_CYCLE};
use crate::fuzz::STEP_S;
use crate::StressError;

/// Runs `cycles` full lifecycles of the FMI 3.0 `.fmu` at `path`; every call must succeed.
pub fn run(path: &Path, cycles: u64) -> Result<(), StressError> {
    let import = |source| StressError::Import {
        path: path.to_owned(),
        source,
    };
    let fmu = Fmu3::from_file(path).map_err(import)?;
    let md = fmu.description();
    let float64 = |c: Causality| {
        md.model_variables
            .iter()
            .filter(move |v| v.variable_type == VariableType::Float64 && v.causality == c)
    };
    let inputs: Vec<u32> = float64(Causality::Input)
        .map(|v| v.value_reference)
        .collect();
    let input_values: Vec<f64> = float64(Causality::Input)
        .flat_map(|v| v.start.iter().filter_map(|t| t.parse::<f64>().ok()))
        .collect();
    let outputs: Vec<u32> = float64(Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let output_count: u64 = float64(Causality::Output)
        .filter_map(|v| md.start_element_count(v))
        .sum();
    let mut out = vec![0.0; usize::try_from(output_count).unwrap_or(0)];
    for k in 0..cycles {
        let mut c = fmu.instantiate("cycle3").map_err(import)?;
        c.enter_initialization_mode(None, 0.0, None)
            .map_err(import)?;
        c.exit_initialization_mode().map_err(import)?;
        for step in 0..STEPS_PER_CYCLE {
            c.set_float64(&inputs, &input_values).map_err(import)?;
            c.get_float64(&outputs, &mut out).map_err(import)?;
            c.do_step(step as f64 * STEP_S, STEP_S).map_err(import)?;
        }
        if k % STATE_EVERY == 0 {
            let saved = c.get_fmu_state().map_err(import)?;
            // Again into the same state (FMI's reuse of a state).
            c.update_fmu_state(&saved).map_err(import)?;
            let blob = c.serialize_fmu_state(&saved).map_err(import)?;
            let restored = c.deserialize_fmu_state(&blob).map_err(import)?;
            c.set_fmu_state(&restored).map_err(import)?;
            // One state freed here, the other when the instance is dropped.
            let (free, _kept) = if k % (2 * STATE_EVERY) == 0 {
                (saved, restored)
            } else {
                (restored, saved)
            };
            c.free_fmu_state(free).map_err(import)?;
        }
        c.terminate().map_err(import)?;
    }
    Ok(())
}
