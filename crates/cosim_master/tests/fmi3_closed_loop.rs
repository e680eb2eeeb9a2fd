//! Scenario 4.1's closed loop through our FMI 3.0 controller and FMI 3.0 plant in the generic
//! master equals the FMI 2.0 run bit for bit, on both plants (paper and Rapier), and so does a
//! mixed system (2.0 controller, 3.0 plant). The 3.0 FMUs have array variables (`tau`, `q`,
//! `qd`): the master connects them element by element (`tau[1]` …), as 2.0 names its scalars,
//! and records them one column per element under the same names. Then an FMI 3.0 plant state,
//! serialized and deserialized into a new instance, continues with the same bits.
//!
//! Needs target/fmu/exo_controller{,-fmi3}.fmu and exo_plant_{paper,rapier}{,-fmi3}.fmu
//! (`bash fmu/<model>/build.sh` writes both versions; run_all does it before `cargo test`).

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use cosim_master::master;
use cosim_master::system::closed_loop;
use fmi_import::fmi3::Fmu3;

const T_S: f64 = 1.25e-4;

fn fmu_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu");
    for model in ["exo_controller", "exo_plant_paper", "exo_plant_rapier"] {
        for file in [format!("{model}.fmu"), format!("{model}-fmi3.fmu")] {
            assert!(
                dir.join(&file).is_file(),
                "{} is missing: build it with `bash fmu/{model}/build.sh`",
                dir.join(&file).display()
            );
        }
    }
    dir
}

fn same_bits(a: &master::Trace, b: &master::Trace, what: &str) {
    assert_eq!(a.columns, b.columns, "{what}: columns");
    assert_eq!(a.time_s, b.time_s, "{what}: grid");
    let differing = a
        .values
        .iter()
        .zip(&b.values)
        .position(|(x, y)| x.to_bits() != y.to_bits());
    if let Some(i) = differing {
        let n = a.columns.len();
        panic!(
            "{what}: {} at t = {} s differs: {} vs {}",
            a.columns[i % n],
            a.time_s[i / n],
            a.values[i],
            b.values[i]
        );
    }
}

fn check_plant(plant: &str, stop_s: f64) {
    let dir = fmu_dir();
    let run = |controller: &str, plant: &str| {
        master::simulate(&closed_loop(controller, plant, T_S, stop_s), &dir)
            .unwrap_or_else(|e| panic!("{controller} + {plant}: {e:?}"))
    };
    let fmi2 = run("exo_controller.fmu", &format!("{plant}.fmu"));
    let fmi3 = run("exo_controller-fmi3.fmu", &format!("{plant}-fmi3.fmu"));
    let mixed = run("exo_controller.fmu", &format!("{plant}-fmi3.fmu"));
    assert_eq!(fmi2.time_s.len(), (stop_s / T_S).round() as usize + 1);
    assert!(
        fmi2.columns.iter().any(|c| c == "plant.q[5]"),
        "{:?}",
        fmi2.columns
    );
    assert!(
        fmi2.values.iter().any(|v| *v != 0.0),
        "the loop moves something"
    );
    same_bits(&fmi2, &fmi3, &format!("{plant}: FMI 3.0 vs 2.0"));
    same_bits(
        &fmi2,
        &mixed,
        &format!("{plant}: 2.0 controller + 3.0 plant vs 2.0"),
    );
}

#[test]
fn fmi3_loop_equals_fmi2_on_the_paper_plant() {
    check_plant("exo_plant_paper", 0.25);
}

#[test]
fn fmi3_loop_equals_fmi2_on_the_rapier_plant() {
    check_plant("exo_plant_rapier", 0.05);
}

#[test]
fn a_serialized_fmi3_plant_state_continues_bit_for_bit_in_a_new_instance() {
    let fmu = Fmu3::from_file(fmu_dir().join("exo_plant_paper-fmi3.fmu")).unwrap();
    let vr = |n: &str| fmu.description().variable(n).unwrap().value_reference;
    let (tau, q) = (vr("tau"), vr("q"));
    let start = |name: &str| {
        let mut i = fmu.instantiate(name).unwrap();
        i.enter_initialization_mode(None, 0.0, None).unwrap();
        i.exit_initialization_mode().unwrap();
        i
    };
    let mut a = start("a");
    let torque = |k: u32| [0.3, -0.2, 0.1, 0.05, -0.4].map(|x| x * f64::from(k % 7));
    for k in 0..200 {
        a.set_float64(&[tau], &torque(k)).unwrap();
        a.do_step(f64::from(k) * T_S, T_S).unwrap();
    }
    let saved = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    let mut b = start("b");
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    let (mut qa, mut qb) = ([0.0; 5], [0.0; 5]);
    for k in 200..400 {
        let t = f64::from(k) * T_S;
        for i in [&mut a, &mut b] {
            i.set_float64(&[tau], &torque(k)).unwrap();
            i.do_step(t, T_S).unwrap();
        }
        a.get_float64(&[q], &mut qa).unwrap();
        b.get_float64(&[q], &mut qb).unwrap();
        assert_eq!(qa.map(f64::to_bits), qb.map(f64::to_bits), "t = {t}");
    }
    assert!(qa.iter().any(|x| *x != 0.0));
}
