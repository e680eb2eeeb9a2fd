//! FMU states across processes: a deterministic drive of any of the three FMUs (every Real input
//! set from a fixed sequence, every Real output read, one step), saved and serialized mid-run in
//! one process and restored in another (`state-blob`, `tests/fmu_states.rs`).

use fmi_import::{Causality, DataType, Fmi2Error, Fmu, Instance, Stepping};

use crate::fuzz::STEP_S;

/// Steps before the state is saved.
pub const SPLIT: usize = 300;
/// Steps after it, recorded.
pub const AFTER: usize = 300;

fn reals(fmu: &Fmu, causality: Causality) -> Vec<u32> {
    fmu.description()
        .model_variables
        .iter()
        .filter(|v| v.causality == causality && v.data_type() == DataType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// An instance of `fmu`, initialized at t = 0 with the default parameters.
pub fn start(fmu: &Fmu, name: &str) -> Result<Instance<Stepping>, Fmi2Error> {
    let mut i = fmu.instantiate(name)?;
    i.setup_experiment(None, 0.0, None)?;
    i.enter_initialization_mode()?.exit_initialization_mode()
}

/// Steps `from..to`: inputs `0.1 sin(0.01 k + j)`, then every Real output (bits appended to
/// `trace`), then `fmi2DoStep`.
pub fn drive(
    fmu: &Fmu,
    instance: &mut Instance<Stepping>,
    from: usize,
    to: usize,
    trace: &mut Vec<u64>,
) -> Result<(), Fmi2Error> {
    let (inputs, outputs) = (reals(fmu, Causality::Input), reals(fmu, Causality::Output));
    let mut values = vec![0.0; inputs.len()];
    let mut out = vec![0.0; outputs.len()];
    for k in from..to {
        for (j, v) in values.iter_mut().enumerate() {
            *v = 0.1 * (0.01 * k as f64 + j as f64).sin();
        }
        instance.set_real(&inputs, &values)?;
        instance.get_real(&outputs, &mut out)?;
        trace.extend(out.iter().map(|x| x.to_bits()));
        instance.do_step(k as f64 * STEP_S, STEP_S)?;
    }
    Ok(())
}

/// Runs to [`SPLIT`], serializes the state, runs [`AFTER`] more steps: (blob, trace after).
pub fn save(fmu: &Fmu) -> Result<(Vec<u8>, Vec<u64>), Fmi2Error> {
    let mut a = start(fmu, "save")?;
    drive(fmu, &mut a, 0, SPLIT, &mut Vec::new())?;
    let state = a.get_fmu_state()?;
    let blob = a.serialize_fmu_state(&state)?;
    let mut trace = Vec::new();
    drive(fmu, &mut a, SPLIT, SPLIT + AFTER, &mut trace)?;
    Ok((blob, trace))
}

/// A fresh instance restored from `blob`, run over the same [`AFTER`] steps: its trace.
pub fn restore(fmu: &Fmu, blob: &[u8]) -> Result<Vec<u64>, Fmi2Error> {
    let mut b = start(fmu, "restore")?;
    let state = b.deserialize_fmu_state(blob)?;
    b.set_fmu_state(&state)?;
    let mut trace = Vec::new();
    drive(fmu, &mut b, SPLIT, SPLIT + AFTER, &mut trace)?;
    Ok(trace)
}

/// Little-endian bytes of a trace (what `state-blob` writes).
pub fn trace_bytes(trace: &[u64]) -> Vec<u8> {
    trace.iter().flat_map(|x| x.to_le_bytes()).collect()
}
