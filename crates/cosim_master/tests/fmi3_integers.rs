//! `FmuInstance`'s integer get/set on an FMI 3.0 FMU: an `Int32` parameter set as an `i64` reads
//! back the same, and a value outside `Int32` is refused before the FMU sees it, naming the FMI
//! function (the 2.0 interface is one integer type; 3.0 converts per type).

#![allow(clippy::unwrap_used)]

use std::path::Path;

use cosim_master::LoadedFmu;
use fmi_import::InstanceOptions;

#[test]
fn fmi3_integers_convert_both_ways_and_refuse_values_out_of_range() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu/exo_controller-fmi3.fmu");
    assert!(
        path.is_file(),
        "{} is missing: build it with `bash fmu/exo_controller/build.sh`",
        path.display()
    );
    let fmu = LoadedFmu::from_file(&path).unwrap();
    let m1 = fmu.port("m1").unwrap().value_reference;
    let mut instance = fmu
        .instantiate("integers", InstanceOptions::default())
        .unwrap();
    instance.set_integer(&[m1], &[7]).unwrap();
    instance.enter_initialization(0.0, None).unwrap();
    let mut out = [0_i64];
    instance.get_integer(&[m1], &mut out).unwrap();
    assert_eq!(out, [7]);
    let err = instance
        .set_integer(&[m1], &[i64::from(i32::MAX) + 1])
        .unwrap_err()
        .to_string();
    assert!(err.contains("fmi3SetInt32"), "{err}");
    instance.get_integer(&[m1], &mut out).unwrap();
    assert_eq!(out, [7], "the refused value did not reach the FMU");
}
