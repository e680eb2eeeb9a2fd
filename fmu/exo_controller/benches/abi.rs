//! ns per control step through the C ABI (set q, q̇; get τ; fmi2DoStep) against the native step.
//! Run with `cargo bench -p exo_controller --bench abi`.

#![allow(unsafe_code, missing_docs, clippy::unwrap_used)]

use std::ffi::CString;
use std::hint::black_box;
use std::ptr::null_mut;

use criterion::Criterion;
use exo_controller::exports::*;
use exo_controller::variables::all;
use fmi_export::ffi::{fmi2CallbackFunctions, fmi2False, fmi2Status, fmi2True, fmi2Type};

fn vr(name: &str) -> u32 {
    all().find(|v| v.name() == name).unwrap().vr
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let (name, guid) = (
        CString::new("bench").unwrap(),
        CString::new(exo_controller::description::guid()).unwrap(),
    );
    let inputs: Vec<u32> = (1..=5)
        .map(|i| vr(&format!("q[{i}]")))
        .chain((1..=5).map(|i| vr(&format!("qd[{i}]"))))
        .collect();
    let outputs: Vec<u32> = (1..=5).map(|i| vr(&format!("tau[{i}]"))).collect();
    let values = [0.1, 0.2, 0.3, 0.4, 0.5, 0.01, -0.02, 0.03, 0.0, 0.05];
    let mut tau = [0.0; 5];
    let dt = 1.25e-4;
    // SAFETY: valid strings and callbacks; the instance is used by this thread only and freed last.
    unsafe {
        let inst = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        );
        assert!(!inst.is_null());
        let internal = [vr("use_internal_reference")];
        fmi2SetBoolean(inst, internal.as_ptr(), 1, [fmi2True].as_ptr());
        fmi2SetupExperiment(inst, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        fmi2EnterInitializationMode(inst);
        assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status::OK);
        let mut t = 0.0;
        c.bench_function(
            "FMU control step via C ABI (set 10, get 5, fmi2DoStep)",
            |b| {
                b.iter(|| {
                    fmi2SetReal(
                        inst,
                        inputs.as_ptr(),
                        inputs.len(),
                        black_box(values.as_ptr()),
                    );
                    fmi2GetReal(inst, outputs.as_ptr(), outputs.len(), tau.as_mut_ptr());
                    let status = fmi2DoStep(inst, t, dt, fmi2True);
                    t += dt;
                    black_box((status, tau))
                })
            },
        );
        fmi2FreeInstance(inst);
    }
    c.final_summary();
}
