//! The FMI 3.0 instance API against the Reference FMUs: the lifecycle, every Feedthrough type,
//! arrays, refusals in the wrong state, and FMU states serialized into a fresh instance.

mod reference;

use fmi_import::fmi3::{Fmu3, Instance3};
use fmi_import::{load, AnyFmu, Fmi2Error};

fn started(fmu: &Fmu3, name: &str) -> Instance3 {
    let mut i = fmu.instantiate(name).expect("instantiates");
    i.enter_initialization_mode(None, 0.0, None)
        .expect("enters");
    i.exit_initialization_mode().expect("exits");
    i
}

fn vr(fmu: &Fmu3, name: &str) -> u32 {
    fmu.description()
        .variable(name)
        .map(|v| v.value_reference)
        .unwrap_or_else(|| panic!("{name}"))
}

#[test]
fn load_dispatches_on_the_version() {
    for (version, is3) in [("fmi2", false), ("fmi3", true)] {
        match load(reference::fmu(version, "Dahlquist")).expect("loads") {
            AnyFmu::Fmi2(_) => assert!(!is3),
            AnyFmu::Fmi3(f) => {
                assert!(is3);
                assert!(f
                    .binary_path()
                    .ends_with("binaries/x86_64-linux/Dahlquist.so"));
            }
        }
    }
}

#[test]
fn feedthrough_passes_every_type_through() {
    let fmu = Fmu3::from_file(reference::fmu("fmi3", "Feedthrough")).expect("loads");
    let mut i = started(&fmu, "ft");
    let v = |n: &str| [vr(&fmu, n)];
    i.set_float64(&v("Float64_continuous_input"), &[0.125])
        .expect("set");
    i.set_float32(&v("Float32_continuous_input"), &[1.5])
        .expect("set");
    i.set_int8(&v("Int8_input"), &[-7]).expect("set");
    i.set_uint64(&v("UInt64_input"), &[u64::MAX]).expect("set");
    i.set_boolean(&v("Boolean_input"), &[true]).expect("set");
    i.set_string(&v("String_input"), &["héllo"]).expect("set");
    i.set_binary(&v("Binary_input"), &[b"\x00\x01ab"])
        .expect("set");
    i.do_step(0.0, 0.1).expect("steps");
    let mut f64s = [0.0];
    i.get_float64(&v("Float64_continuous_output"), &mut f64s)
        .expect("get");
    assert_eq!(f64s[0].to_bits(), 0.125_f64.to_bits());
    let mut f32s = [0.0_f32];
    i.get_float32(&v("Float32_continuous_output"), &mut f32s)
        .expect("get");
    assert_eq!(f32s, [1.5]);
    let mut i8s = [0_i8];
    i.get_int8(&v("Int8_output"), &mut i8s).expect("get");
    assert_eq!(i8s, [-7]);
    let mut u64s = [0_u64];
    i.get_uint64(&v("UInt64_output"), &mut u64s).expect("get");
    assert_eq!(u64s, [u64::MAX]);
    let mut b = [false];
    i.get_boolean(&v("Boolean_output"), &mut b).expect("get");
    assert_eq!(b, [true]);
    let mut s = vec![String::new()];
    i.get_string(&v("String_output"), &mut s).expect("get");
    assert_eq!(s, ["héllo"]);
    let mut bin = vec![Vec::new()];
    i.get_binary(&v("Binary_output"), &mut bin).expect("get");
    assert_eq!(bin, [b"\x00\x01ab".to_vec()]);
    i.terminate().expect("terminates");
}

#[test]
fn state_space_reads_arrays() {
    let fmu = Fmu3::from_file(reference::fmu("fmi3", "StateSpace")).expect("loads");
    let mut i = started(&fmu, "ss");
    let mut y = [f64::NAN; 3];
    i.get_float64(&[vr(&fmu, "y")], &mut y).expect("get");
    // x0 = 0, D = identity, u = (1, 2, 3): y = C x + D u = u.
    assert_eq!(y, [1.0, 2.0, 3.0]);
}

#[test]
fn wrong_state_calls_are_refused_before_the_fmu() {
    let fmu = Fmu3::from_file(reference::fmu("fmi3", "Dahlquist")).expect("loads");
    let mut i = fmu.instantiate("d").expect("instantiates");
    let err = i.do_step(0.0, 0.1).expect_err("not initialized");
    assert!(
        matches!(
            err,
            Fmi2Error::WrongState {
                function: "fmi3DoStep",
                state: "Instantiated",
                ..
            }
        ),
        "{err}"
    );
    let err = i.terminate().expect_err("not stepping");
    assert!(
        matches!(
            err,
            Fmi2Error::WrongState {
                function: "fmi3Terminate",
                ..
            }
        ),
        "{err}"
    );
    // Getting in Instantiated is allowed (the Reference FMUs' mask): the start value.
    let mut x = [0.0];
    i.get_float64(&[vr(&fmu, "x")], &mut x)
        .expect("get in Instantiated");
    assert_eq!(x, [1.0]);
}

#[test]
fn serialized_state_continues_bit_for_bit_in_a_new_instance() {
    let fmu = Fmu3::from_file(reference::fmu("fmi3", "VanDerPol")).expect("loads");
    let x0 = [vr(&fmu, "x0"), vr(&fmu, "x1")];
    let mut a = started(&fmu, "a");
    for k in 0..20 {
        a.do_step(f64::from(k) * 0.05, 0.05).expect("steps");
    }
    let saved = a.get_fmu_state().expect("saves");
    let bytes = a.serialize_fmu_state(&saved).expect("serializes");
    let mut b = started(&fmu, "b");
    let restored = b.deserialize_fmu_state(&bytes).expect("deserializes");
    b.set_fmu_state(&restored).expect("restores");
    let (mut xa, mut xb) = ([0.0; 2], [0.0; 2]);
    for k in 20..60 {
        let t = f64::from(k) * 0.05;
        a.do_step(t, 0.05).expect("a steps");
        b.do_step(t, 0.05).expect("b steps");
        a.get_float64(&x0, &mut xa).expect("get");
        b.get_float64(&x0, &mut xb).expect("get");
        assert_eq!(xa.map(f64::to_bits), xb.map(f64::to_bits), "t = {t}");
    }
}
