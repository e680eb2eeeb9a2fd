//! ns per control step through the C ABI (set q, q̇; get τ; fmi2DoStep) against the same work
//! done natively (the internal reference's sample, the controller's evaluate and advance).
//! Run with `cargo bench -p exo_controller --bench abi`.
//!
//! With `EXO_ABI_STEPS=N` (and `EXO_ABI_PATH=abi` or `native`) the binary takes N steps of that
//! path without criterion and exits, for callgrind: the difference of two runs (N and 2N steps)
//! over N is the instruction count of one step with the setup cancelled out
//! (`bash fmu/exo_controller/benches/instructions.sh`).

#![allow(unsafe_code, missing_docs, clippy::unwrap_used)]

use std::ffi::CString;
use std::hint::black_box;

use criterion::Criterion;
use exo_control::JointController;
use exo_controller::exports::*;
use exo_controller::variables::all;
use exo_model::{ArmState, JointVector};
use fmi_export::ffi::{
    fmi2CallbackFunctions, fmi2Component, fmi2False, fmi2Status, fmi2True, fmi2Type,
};

const DT_S: f64 = 1.25e-4;
/// q (rad) then q̇ (rad/s), the inputs of every step.
const VALUES: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.01, -0.02, 0.03, 0.0, 0.05];

fn vr(name: &str) -> u32 {
    all().find(|v| v.name() == name).unwrap().vr
}

/// The FMU through its C ABI, ready to step, with the internal reference on.
struct AbiLoop {
    inst: fmi2Component,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    tau: [f64; 5],
    t: f64,
    _strings: (CString, CString),
}

impl AbiLoop {
    fn new() -> Self {
        let callbacks = fmi2CallbackFunctions::NONE;
        let (name, guid) = (
            CString::new("bench").unwrap(),
            CString::new(exo_controller::description::guid()).unwrap(),
        );
        let inputs: Vec<u32> = (1..=5)
            .map(|i| vr(&format!("q[{i}]")))
            .chain((1..=5).map(|i| vr(&format!("qd[{i}]"))))
            .collect();
        let outputs: Vec<u32> = (1..=5).map(|i| vr(&format!("tau[{i}]"))).collect();
        // SAFETY: valid strings and callbacks (copied by fmi2Instantiate); the instance is used by
        // this thread only and freed in `drop`.
        let inst = unsafe {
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
            inst
        };
        Self {
            inst,
            inputs,
            outputs,
            tau: [0.0; 5],
            t: 0.0,
            _strings: (name, guid),
        }
    }

    #[inline(never)]
    fn step(&mut self) -> fmi2Status {
        // SAFETY: a live instance; the pointers refer to live buffers of the given lengths.
        unsafe {
            fmi2SetReal(
                self.inst,
                self.inputs.as_ptr(),
                self.inputs.len(),
                black_box(VALUES.as_ptr()),
            );
            fmi2GetReal(
                self.inst,
                self.outputs.as_ptr(),
                self.outputs.len(),
                self.tau.as_mut_ptr(),
            );
            let status = fmi2DoStep(self.inst, self.t, DT_S, fmi2True);
            self.t += DT_S;
            black_box(self.tau);
            status
        }
    }
}

impl Drop for AbiLoop {
    fn drop(&mut self) {
        // SAFETY: the live instance of `new`, not used afterwards.
        unsafe { fmi2FreeInstance(self.inst) }
    }
}

/// The same work natively: the 4.1 scenario's controller (the FMU's defaults), its internal
/// reference sampled at t, evaluate and advance.
struct NativeLoop {
    setup: exo_sim::ClosedLoopSetup,
    measured: ArmState,
    t: f64,
}

impl NativeLoop {
    fn new() -> Self {
        let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
        let read = |path: &str| std::fs::read_to_string(format!("{root}/{path}")).unwrap();
        let scenario = exo_sim::Scenario::from_toml_str(&read(
            "models/scenarios/4.1-fixed-time-tracking.toml",
        ))
        .unwrap();
        let k =
            exo_model::PaperConstants::from_toml_str(&read("models/constants/paper.toml")).unwrap();
        let measured = ArmState {
            q: JointVector::from_column_slice(&VALUES[..5]),
            qd: JointVector::from_column_slice(&VALUES[5..]),
        };
        Self {
            setup: scenario.build(&k, &k).unwrap(),
            measured,
            t: 0.0,
        }
    }

    #[inline(never)]
    fn step(&mut self) -> JointVector {
        let s = &mut self.setup;
        let reference = s.reference.sample(self.t);
        let tau = s
            .controller
            .step(&mut s.data, black_box(&self.measured), &reference, DT_S)
            .unwrap();
        self.t += DT_S;
        black_box(tau)
    }
}

fn main() {
    if let Ok(steps) = std::env::var("EXO_ABI_STEPS") {
        let steps: u64 = steps.parse().unwrap();
        match std::env::var("EXO_ABI_PATH").as_deref() {
            Ok("native") => {
                let mut native = NativeLoop::new();
                for _ in 0..steps {
                    native.step();
                }
            }
            _ => {
                let mut abi = AbiLoop::new();
                for _ in 0..steps {
                    assert_eq!(abi.step(), fmi2Status::OK);
                }
            }
        }
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    let mut abi = AbiLoop::new();
    c.bench_function(
        "FMU control step via C ABI (set 10, get 5, fmi2DoStep)",
        |b| b.iter(|| abi.step()),
    );
    drop(abi);
    let mut native = NativeLoop::new();
    c.bench_function(
        "the same step natively (reference sample, evaluate, advance)",
        |b| b.iter(|| native.step()),
    );
    c.final_summary();
}
