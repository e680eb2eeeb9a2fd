//! The importer against our controller FMU (`target/fmu/exo_controller.fmu`, built by
//! `bash fmu/exo_controller/build.sh`): its model description, the lifecycle, bit-identity with
//! the native controller, logging through the C shim, GUID check, FMU states.

#![allow(clippy::unwrap_used)]

mod common;

use common::{controller_fmu, native_run, DT};
use fmi_import::{
    Causality, DataType, DependencyKind, Fmi2Error, Fmu, Initial, Instance, InstanceOptions,
    Status, Stepping, Variability, VariableKind,
};

fn joints(fmu: &Fmu, base: &str) -> [u32; 5] {
    std::array::from_fn(|i| fmu.vr_by_name(&format!("{base}[{}]", i + 1)).unwrap())
}

/// Instantiated, internal reference on, initialized: ready for `do_step(0, DT)`.
fn ready(fmu: &Fmu, name: &str) -> Instance<Stepping> {
    let mut c = fmu.instantiate(name).unwrap();
    assert_eq!(
        c.set_boolean_by_name("use_internal_reference", true)
            .unwrap(),
        Status::Ok
    );
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode()
        .unwrap()
        .exit_initialization_mode()
        .unwrap()
}

#[test]
fn the_model_description_is_parsed() {
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let md = fmu.description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "exo_controller");
    assert!(
        md.guid.starts_with('{') && md.guid.ends_with('}'),
        "{}",
        md.guid
    );

    // As many variables as ScalarVariable elements in the FMU's own XML, counted as text.
    let xml = std::fs::read_to_string(fmu.unpacked_folder().join("modelDescription.xml")).unwrap();
    let expected = xml.matches("<ScalarVariable ").count();
    assert!(expected >= 87, "the FMU has {expected} variables");
    assert_eq!(md.model_variables.len(), expected);

    let q1 = md.variable("q[1]").unwrap();
    assert_eq!(
        (q1.value_reference, q1.causality, q1.variability, q1.initial),
        (0, Causality::Input, Variability::Continuous, None)
    );
    assert_eq!(q1.unit(), Some("rad"));
    assert!(matches!(&q1.kind, VariableKind::Real(r) if r.start == Some(0.0)));
    assert_eq!(md.variable("qd[3]").unwrap().unit(), Some("rad/s"));
    let tau1 = md.variable("tau[1]").unwrap();
    assert_eq!(
        (tau1.value_reference, tau1.causality, tau1.initial),
        (25, Causality::Output, Some(Initial::Calculated))
    );
    assert_eq!(tau1.unit(), Some("N.m"));
    assert!(matches!(&tau1.kind, VariableKind::Real(r) if r.start.is_none()));
    let m1 = md.variable("m1").unwrap();
    assert_eq!(m1.data_type(), DataType::Integer);
    assert_eq!(
        (m1.causality, m1.variability),
        (Causality::Parameter, Variability::Fixed)
    );
    assert!(matches!(&m1.kind, VariableKind::Integer(i) if i.start == Some(5)));
    let internal = md.variable("use_internal_reference").unwrap();
    assert!(matches!(&internal.kind, VariableKind::Boolean(b) if b.start == Some(false)));
    assert_eq!(md.variable("w0[5]").unwrap().unit(), Some("rad/s"));
    // Entities in attributes are decoded.
    let a = md.variable("a").unwrap().description.as_deref().unwrap();
    assert!(a.contains("(> 0)"), "{a}");
    assert!(md.variable("tau[6]").is_none());

    let nm = md.unit("N.m").unwrap().base_unit.unwrap();
    assert_eq!((nm.kg, nm.m, nm.s, nm.rad, nm.factor), (1, 2, -2, 0, 1.0));
    assert_eq!(md.default_experiment.unwrap().step_size, Some(DT));
    assert!(md.log_categories.iter().any(|c| c.name == "logStatusError"));

    let cs = &md.co_simulation;
    assert_eq!(cs.model_identifier, "exo_controller");
    assert!(cs.can_get_and_set_fmu_state);
    assert!(cs.can_serialize_fmu_state);
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_not_use_memory_management_functions);
    assert!(!cs.needs_execution_tool);
    assert!(!cs.can_interpolate_inputs);
    assert!(!cs.provides_directional_derivative);
    assert!(!cs.can_be_instantiated_only_once_per_process);
    assert_eq!(cs.max_output_derivative_order, 0);

    // Outputs: exactly the output variables (1-based indices), with dependencies.
    let outputs = &md.model_structure.outputs;
    let output_indices: Vec<u32> = md
        .model_variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32 + 1)
        .collect();
    assert_eq!(
        outputs.iter().map(|u| u.index).collect::<Vec<_>>(),
        output_indices
    );
    assert!(outputs.len() >= 30, "tau, v_o, s, s_o, e1, e2");
    assert_eq!(
        md.variable_by_index(outputs[0].index).unwrap().name,
        "tau[1]"
    );
    assert_eq!(
        outputs[0].dependencies.as_deref(),
        Some(&(1..=25).collect::<Vec<u32>>()[..])
    );
    let s1 = outputs
        .iter()
        .find(|u| md.variable_by_index(u.index).unwrap().name == "s[1]")
        .unwrap();
    assert_eq!(s1.dependencies, Some(vec![1, 6, 11, 16]));
    assert_eq!(
        s1.dependencies_kind,
        Some(vec![DependencyKind::Dependent; 4])
    );
    // Every output is initial="calculated", so InitialUnknowns lists the same indices.
    assert_eq!(
        md.model_structure
            .initial_unknowns
            .iter()
            .map(|u| u.index)
            .collect::<Vec<_>>(),
        output_indices
    );
    assert!(md.model_structure.derivatives.is_empty());
}

#[test]
fn the_fmu_reproduces_the_native_controller_bit_for_bit() {
    let recording = native_run(0.1);
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let (q, qd, tau) = (joints(&fmu, "q"), joints(&fmu, "qd"), joints(&fmu, "tau"));
    let mut c = ready(&fmu, "controller");
    let mut out = [0.0; 5];
    assert!(recording.samples.len() > 700);
    for (k, s) in recording.samples.iter().enumerate() {
        c.set_real(&q, s.q.as_slice()).unwrap();
        c.set_real(&qd, s.qd.as_slice()).unwrap();
        c.get_real(&tau, &mut out).unwrap();
        for (j, (fmu_tau, native_tau)) in out.iter().zip(s.tau.iter()).enumerate() {
            assert_eq!(
                fmu_tau.to_bits(),
                native_tau.to_bits(),
                "step {k}, tau[{}]: FMU {fmu_tau:e}, native {native_tau:e}",
                j + 1
            );
        }
        assert_eq!(
            c.do_step(k as f64 * DT, DT).unwrap(),
            Status::Ok,
            "step {k}"
        );
    }
    let c = c.terminate().unwrap();
    let mut c = c.reset().unwrap();
    assert_eq!(c.set_real_by_name("q[1]", 0.5).unwrap(), Status::Ok);
}

#[test]
fn the_fmus_log_reaches_the_error() {
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let mut c = fmu
        .instantiate_with(
            "gains",
            InstanceOptions {
                logging_on: true,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(c.set_integer_by_name("m1", 4).unwrap(), Status::Ok);
    let c = c.enter_initialization_mode().unwrap();
    let error = c.exit_initialization_mode().unwrap_err();
    let message = error.to_string();
    match &error {
        Fmi2Error::Error {
            function,
            last_message: Some(text),
        } => {
            assert_eq!(*function, "fmi2ExitInitializationMode");
            assert!(text.contains("invalid gain `m1`"), "{text}");
        }
        other => panic!("expected Fmi2Error::Error with a log message, got {other:?}"),
    }
    assert!(message.contains("invalid gain `m1`"), "{message}");
    eprintln!("{message}");

    // Misuse the safe layer can't prevent statically: a fixed parameter after initialization.
    let mut c = ready(&fmu, "fixed");
    let err = c
        .set_real_by_name("disturbance_rate_bound", 4.0)
        .unwrap_err();
    assert!(
        matches!(
            &err,
            Fmi2Error::Error {
                function: "fmi2SetReal",
                last_message: Some(_)
            }
        ),
        "{err:?}"
    );
    let log = c.log_messages();
    let last = log.last().unwrap();
    assert_eq!(last.status, fmi_import::ffi::fmi2Status::Error);
    assert_eq!(last.instance_name, "fixed");
    assert!(!last.category.is_empty());
    assert_eq!(c.last_log_message().as_ref(), Some(last));

    // Name and type errors come from the importer, before any FFI call.
    let mut c = ready(&fmu, "names");
    assert!(matches!(
        c.set_real_by_name("no_such_variable", 1.0),
        Err(Fmi2Error::UnknownVariable { ref name }) if name == "no_such_variable"
    ));
    assert!(matches!(
        c.get_real_by_name("m1"),
        Err(Fmi2Error::WrongVariableType {
            expected: DataType::Real,
            found: DataType::Integer,
            ..
        })
    ));
    assert!(matches!(
        c.get_real(&[0, 1], &mut [0.0]),
        Err(Fmi2Error::LengthMismatch {
            function: "fmi2GetReal",
            references: 2,
            values: 1
        })
    ));
    assert_eq!(c.get_integer_by_name("m1").unwrap(), 5);
    assert!(c.get_boolean_by_name("use_internal_reference").unwrap());
}

#[test]
fn a_wrong_guid_is_refused_with_the_fmus_message() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::edited_controller(dir.path(), "wrong_guid.fmu", |list| {
        let md = common::entry_mut(list, "modelDescription.xml");
        let text = String::from_utf8(md.clone()).unwrap();
        let start = text.find("guid=\"").unwrap() + 6;
        let end = start + text[start..].find('"').unwrap();
        *md = format!(
            "{}{{00000000-0000-0000-0000-000000000000}}{}",
            &text[..start],
            &text[end..]
        )
        .into_bytes();
    });
    let fmu = Fmu::from_file(&path).unwrap();
    let err = fmu.instantiate("wrong").unwrap_err();
    match &err {
        Fmi2Error::InstantiationFailed {
            instance_name,
            last_message: Some(text),
        } => {
            assert_eq!(instance_name, "wrong");
            assert!(text.contains("wrong GUID"), "{text}");
        }
        other => panic!("expected InstantiationFailed with the FMU's message, got {other:?}"),
    }
    assert!(err.to_string().contains("wrong GUID"), "{err}");
}

/// Drives `c` with the recorded inputs over `range`, returning τ at each step.
fn drive(
    c: &mut Instance<Stepping>,
    fmu: &Fmu,
    recording: &exo_sim::Recording,
    range: std::ops::Range<usize>,
) -> Vec<f64> {
    let (q, qd, tau) = (joints(fmu, "q"), joints(fmu, "qd"), joints(fmu, "tau"));
    let mut all = Vec::new();
    let mut out = [0.0; 5];
    for k in range {
        let s = &recording.samples[k];
        c.set_real(&q, s.q.as_slice()).unwrap();
        c.set_real(&qd, s.qd.as_slice()).unwrap();
        c.get_real(&tau, &mut out).unwrap();
        all.extend_from_slice(&out);
        c.do_step(k as f64 * DT, DT).unwrap();
    }
    all
}

#[test]
fn fmu_states_round_trip() {
    let recording = native_run(0.1);
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let mut a = ready(&fmu, "a");
    let mut b = ready(&fmu, "b");
    drive(&mut a, &fmu, &recording, 0..300);
    // Another instance of the same library does not disturb the first.
    b.set_real_by_name("q[1]", 3.0).unwrap();
    b.do_step(0.0, DT).unwrap();

    let saved = a.get_fmu_state().unwrap();
    let first = drive(&mut a, &fmu, &recording, 300..600);
    assert_eq!(a.set_fmu_state(&saved).unwrap(), Status::Ok);
    assert_eq!(drive(&mut a, &fmu, &recording, 300..600), first);

    // Overwrite the saved state in place, restore, and continue from 600 identically.
    a.update_fmu_state(&saved).unwrap();
    let tail = drive(&mut a, &fmu, &recording, 600..700);
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(drive(&mut a, &fmu, &recording, 600..700), tail);

    // Serialize, restore into another instance, continue: bit-identical.
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    assert!(!bytes.is_empty());
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    assert_eq!(drive(&mut b, &fmu, &recording, 600..700), tail);

    // A state belongs to its instance.
    assert!(matches!(
        b.set_fmu_state(&saved),
        Err(Fmi2Error::ForeignFmuState)
    ));
    // A damaged blob is the FMU's error, not a crash.
    let mut damaged = bytes.clone();
    damaged[0] ^= 0x55;
    assert!(matches!(
        b.deserialize_fmu_state(&damaged),
        Err(Fmi2Error::Error {
            function: "fmi2DeSerializeFMUstate",
            ..
        })
    ));
    assert_eq!(a.free_fmu_state(saved).unwrap(), Status::Ok);
    // `restored` is left to Drop, which frees it before fmi2FreeInstance.
    let _kept = restored;
    drop(b);
    // The library outlives the Fmu while instances exist.
    drop(fmu);
    assert_eq!(a.do_step(700.0 * DT, DT).unwrap(), Status::Ok);
}

#[test]
fn instances_are_send() {
    fn send<T: Send>() {}
    send::<Instance<Stepping>>();
    send::<Fmu>();
    fn send_sync<T: Send + Sync + 'static>() {}
    send_sync::<Fmu>();
    send_sync::<Fmi2Error>(); // usable with anyhow in the CLI
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let mut c = ready(&fmu, "thread");
    let t = std::thread::spawn(move || {
        c.do_step(0.0, DT).unwrap();
        c
    });
    let mut c = t.join().unwrap();
    assert_eq!(c.do_step(DT, DT).unwrap(), Status::Ok);
}
