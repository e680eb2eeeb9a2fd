//! Lifecycle cycles for the leak check: instantiate, set up, initialize, set inputs, read
//! outputs, step, free; every [`STATE_EVERY`]th cycle also saves an FMU state, serializes,
//! deserializes and restores it, and frees one of the two states (the other is left to
//! `fmi2FreeInstance`, alternately).

#![allow(unsafe_code)]

use std::ffi::CString;
use std::ptr::null_mut;

use fmi_ffi::fmi2::{fmi2Byte, fmi2FMUstate, fmi2False, fmi2True};

use crate::fuzz::STEP_S;
use crate::raw::{check, FmuUnderTest, LogCounters};
use crate::StressError;

/// Steps per cycle.
pub const STEPS_PER_CYCLE: usize = 3;
/// One cycle in this many exercises the FMU states (they rebuild the model, the slow part under
/// valgrind).
pub const STATE_EVERY: u64 = 10;

/// Runs `cycles` full lifecycles of `fmu`; every call must succeed.
pub fn run(fmu: &FmuUnderTest, cycles: u64) -> Result<(), StressError> {
    let f = fmu.f;
    let inputs: Vec<u32> = fmu
        .variables
        .iter()
        .filter(|v| v.is_input)
        .map(|v| v.vr)
        .collect();
    let reals: Vec<u32> = fmu
        .variables
        .iter()
        .filter(|v| v.data_type == fmi_import::DataType::Real)
        .map(|v| v.vr)
        .collect();
    let values = vec![0.01; inputs.len()];
    let mut out = vec![0.0; reals.len()];
    let name = CString::new("cycle").map_err(|_| StressError::Nul { what: "name" })?;
    for k in 0..cycles {
        let mut log = LogCounters::new();
        let c = fmu.instantiate(&name, &mut log);
        if c.is_null() {
            return Err(StressError::CallFailed {
                function: "fmi2Instantiate",
                status: -1,
                context: format!("cycle {k}: NULL; FMU log: {}", log.last()),
            });
        }
        // SAFETY: `c` is live until fmi2FreeInstance below; every buffer holds the count passed.
        let result = unsafe {
            (|| -> Result<(), StressError> {
                check(
                    "fmi2SetupExperiment",
                    (f.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
                    &log,
                )?;
                check(
                    "fmi2EnterInitializationMode",
                    (f.enter_initialization_mode)(c),
                    &log,
                )?;
                check(
                    "fmi2ExitInitializationMode",
                    (f.exit_initialization_mode)(c),
                    &log,
                )?;
                for step in 0..STEPS_PER_CYCLE {
                    check(
                        "fmi2SetReal",
                        (f.set_real)(c, inputs.as_ptr(), inputs.len(), values.as_ptr()),
                        &log,
                    )?;
                    check(
                        "fmi2GetReal",
                        (f.get_real)(c, reals.as_ptr(), reals.len(), out.as_mut_ptr()),
                        &log,
                    )?;
                    let t = step as f64 * STEP_S;
                    check("fmi2DoStep", (f.do_step)(c, t, STEP_S, fmi2True), &log)?;
                }
                if k % STATE_EVERY != 0 {
                    return check("fmi2Terminate", (f.terminate)(c), &log);
                }
                let mut saved: fmi2FMUstate = null_mut();
                check("fmi2GetFMUstate", (f.get_fmu_state)(c, &mut saved), &log)?;
                // Again into the same state (FMI's reuse of a state).
                check("fmi2GetFMUstate", (f.get_fmu_state)(c, &mut saved), &log)?;
                let mut size = 0usize;
                check(
                    "fmi2SerializedFMUstateSize",
                    (f.serialized_fmu_state_size)(c, saved, &mut size),
                    &log,
                )?;
                let mut blob = vec![0 as fmi2Byte; size];
                check(
                    "fmi2SerializeFMUstate",
                    (f.serialize_fmu_state)(c, saved, blob.as_mut_ptr(), size),
                    &log,
                )?;
                let mut restored: fmi2FMUstate = null_mut();
                check(
                    "fmi2DeSerializeFMUstate",
                    (f.deserialize_fmu_state)(c, blob.as_ptr(), size, &mut restored),
                    &log,
                )?;
                check("fmi2SetFMUstate", (f.set_fmu_state)(c, restored), &log)?;
                // One state freed by the host, the other left to fmi2FreeInstance.
                let free = if k % (2 * STATE_EVERY) == 0 {
                    &mut saved
                } else {
                    &mut restored
                };
                check("fmi2FreeFMUstate", (f.free_fmu_state)(c, free), &log)?;
                check("fmi2Terminate", (f.terminate)(c), &log)
            })()
        };
        // SAFETY: `c` is live and not used afterwards; `log` outlives it.
        unsafe { (f.free_instance)(c) };
        result?;
    }
    Ok(())
}
