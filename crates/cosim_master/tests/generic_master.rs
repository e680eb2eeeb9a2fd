//! The generic master on the controller FMU + the paper plant FMU (scenario 4.1's plant with its
//! default parameters) against the native closed loop of scenario 4.1: q, q̇ and τ bit for bit.
//! Then the system files (SSP round trip through the archive) and the errors: algebraic loops,
//! causality, unknown names, an FMU refusing its parameters.
//!
//! Needs `target/fmu/exo_controller.fmu` and `target/fmu/exo_plant_paper.fmu` (`bash
//! fmu/exo_controller/build.sh`, `bash fmu/exo_plant_paper/build.sh`; the test command builds
//! both first).

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use cosim_master::system::{closed_loop, CONTROLLER, PLANT};
use cosim_master::{
    master, Connection, CosimError, Endpoint, StartValue, SystemSpec, Value, ValueType,
};
use exo_model::{PaperConstants, N_JOINTS};
use exo_sim::Scenario;

use common::error_chain;

const CONTROLLER_FMU: &str = "exo_controller.fmu";
const PLANT_FMU: &str = "exo_plant_paper.fmu";
const T_S: f64 = 1.25e-4;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// target/fmu, after checking both FMUs are there.
fn fmu_dir() -> PathBuf {
    let dir = root().join("target/fmu");
    for (fmu, build) in [
        (CONTROLLER_FMU, "exo_controller"),
        (PLANT_FMU, "exo_plant_paper"),
    ] {
        assert!(
            dir.join(fmu).is_file(),
            "{} is missing: build it with `bash fmu/{build}/build.sh` (the test command does)",
            dir.join(fmu).display()
        );
    }
    dir
}

fn native_41(duration_s: f64) -> exo_sim::Recording {
    let text =
        std::fs::read_to_string(root().join("models/scenarios/4.1-fixed-time-tracking.toml"))
            .unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    exo_sim::merge_toml(
        &mut table,
        toml::from_str(&format!("duration_s = {duration_s}")).unwrap(),
    );
    let k = PaperConstants::from_toml_str(
        &std::fs::read_to_string(root().join("models/constants/paper.toml")).unwrap(),
    )
    .unwrap();
    let sc = Scenario::from_table(table).unwrap();
    sc.build(&k, &k).unwrap().run().unwrap()
}

fn column(trace: &master::Trace, name: &str) -> Vec<f64> {
    trace
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}; columns: {:?}", trace.columns))
}

#[test]
fn controller_and_paper_plant_fmus_equal_the_native_loop_of_41_bit_for_bit() {
    let dir = fmu_dir();
    let spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 1.0);
    let trace = master::simulate(&spec, &dir).unwrap();
    let native = native_41(1.0);
    assert_eq!(trace.time_s.len(), native.samples.len());
    assert_eq!(trace.time_s.len(), 8001);
    let mut first_difference = None;
    for i in 0..N_JOINTS {
        for (name, pick) in [
            (format!("{PLANT}.q[{}]", i + 1), 0),
            (format!("{PLANT}.qd[{}]", i + 1), 1),
            (format!("{CONTROLLER}.tau[{}]", i + 1), 2),
        ] {
            let got = column(&trace, &name);
            for (k, s) in native.samples.iter().enumerate() {
                assert_eq!(trace.time_s[k], s.t_s, "time grid at k = {k}");
                let want = [s.q[i], s.qd[i], s.tau[i]][pick];
                if got[k].to_bits() != want.to_bits() && first_difference.is_none() {
                    first_difference = Some(format!(
                        "{name} at t = {} s: master {} vs native {want}",
                        s.t_s, got[k]
                    ));
                }
            }
        }
    }
    assert_eq!(first_difference, None);
}

#[test]
fn the_ssp_archive_runs_to_the_same_numbers_and_the_csv_holds_every_output() {
    let dir = fmu_dir();
    let spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 0.05);
    let direct = master::simulate(&spec, &dir).unwrap();

    let tmp = tempfile::tempdir().unwrap();
    let ssp = tmp.path().join("closed_loop.ssp");
    spec.write_ssp(&dir, &ssp).unwrap();
    let loaded = SystemSpec::from_ssp_file(&ssp).unwrap();
    let from_ssp = master::simulate(&loaded.spec, loaded.dir()).unwrap();
    assert_eq!(direct, from_ssp);

    let csv = tmp.path().join("out.csv");
    let summary = master::run(&spec, &dir, &csv).unwrap();
    assert_eq!(summary.steps, 400);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time");
    // Every output of both FMUs: the controller's 30 (τ, v_o, s, s_o, e1, e2) and the plant's.
    for want in [
        "controller.tau[1]",
        "controller.e2[5]",
        "plant.q[1]",
        "plant.qd[5]",
    ] {
        assert!(header.contains(&want), "{want} not in {header:?}");
    }
    assert_eq!(
        &header[1..],
        direct
            .columns
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>()
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 401);
    // Shortest round-trip numbers: the CSV holds the exact values.
    let n = direct.columns.len();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], direct.time_s[k]);
        assert_eq!(&row[1..], &direct.values[k * n..(k + 1) * n]);
    }
}

fn connection(from: (&str, &str), to: (&str, &str)) -> Connection {
    Connection {
        from: Endpoint::new(from.0, from.1),
        to: Endpoint::new(to.0, to.1),
        value_type: ValueType::Real,
    }
}

/// The error of simulating `spec` and its causes, `a: b: c`.
fn error_of(spec: &SystemSpec) -> String {
    error_chain(&master::simulate(spec, &fmu_dir()).unwrap_err())
}

#[test]
fn an_algebraic_loop_of_feedthrough_outputs_is_refused() {
    // Two controllers feeding each other's q with their τ: τ depends on q, both ways.
    let mut spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 0.01);
    spec.components[1].name = "other".into();
    spec.components[1].source = CONTROLLER_FMU.into();
    spec.connections = vec![
        connection((CONTROLLER, "tau[1]"), ("other", "q[1]")),
        connection(("other", "tau[2]"), (CONTROLLER, "q[2]")),
    ];
    let e = error_of(&spec);
    assert!(e.contains("algebraic loop"), "{e}");
    assert!(e.contains("controller.tau[1] -> other.q[1]"), "{e}");
    assert!(e.contains("other.tau[2] -> controller.q[2]"), "{e}");

    // A feedthrough chain without a cycle is fine: other's q comes from controller's τ after
    // controller's own inputs are set (here none are connected).
    spec.connections.truncate(1);
    master::simulate(&spec, &fmu_dir()).unwrap();

    // One controller feeding itself.
    let mut spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 0.01);
    spec.connections = vec![connection((CONTROLLER, "e1[1]"), (CONTROLLER, "q[1]"))];
    let e = error_of(&spec);
    assert!(
        e.contains(
            "algebraic loop of direct-feedthrough outputs: controller.e1[1] -> controller.q[1]"
        ),
        "{e}"
    );
}

#[test]
fn wrong_connections_and_start_values_name_what_is_wrong() {
    let base = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 0.01);

    let mut spec = base.clone();
    spec.connections[0] = connection((PLANT, "tau[1]"), (CONTROLLER, "q[1]"));
    spec.connections
        .retain(|c| !(c.to == Endpoint::new(CONTROLLER, "q[1]") && c.from.variable == "q[1]"));
    let e = error_of(&spec);
    assert!(
        e.contains("`plant.tau[1]` has causality input, but must be output"),
        "{e}"
    );

    let mut spec = base.clone();
    spec.connections[3].to.variable = "tau[9]".into();
    let e = error_of(&spec);
    assert!(
        e.contains("component `plant` (exo_plant_paper.fmu) has no variable `tau[9]`"),
        "{e}"
    );

    let mut spec = base.clone();
    spec.connections[2].value_type = ValueType::Integer;
    let e = error_of(&spec);
    assert!(
        e.contains("`controller.tau[3]` is Real, but Integer was given"),
        "{e}"
    );

    let mut spec = base.clone();
    spec.components[0].start_values.push(StartValue {
        variable: "tau[1]".into(),
        value: Value::Real(1.0),
    });
    let e = error_of(&spec);
    assert!(
        e.contains("`controller.tau[1]`: its causality is output"),
        "{e}"
    );

    let mut spec = base.clone();
    spec.components[0].start_values[0].value = Value::Real(1.0);
    let e = error_of(&spec);
    assert!(
        e.contains("`controller.use_internal_reference` is Boolean, but Real was given"),
        "{e}"
    );

    let mut spec = base.clone();
    spec.components[1].source = "missing.fmu".into();
    assert!(matches!(
        master::simulate(&spec, &fmu_dir()),
        Err(CosimError::LoadFmu { .. })
    ));
}

#[test]
fn an_fmu_error_stops_the_run_with_the_fmu_message() {
    let mut spec = closed_loop(CONTROLLER_FMU, PLANT_FMU, T_S, 0.01);
    spec.components[0].start_values.push(StartValue {
        variable: "a".into(),
        value: Value::Real(-1.0),
    });
    let e = error_of(&spec);
    // Refused at the first evaluation (the exchange inside initialization mode), with the FMU's
    // own message naming the parameter.
    assert!(
        e.starts_with("component `controller`: fmi2GetReal returned fmi2Error"),
        "{e}"
    );
    assert!(e.contains("invalid gain `a`"), "{e}");
}
