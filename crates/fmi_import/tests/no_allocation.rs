//! The importer's hot path (`set_real`, `get_real`, `do_step`) allocates nothing on the Rust side
//! of the ABI. (Allocations inside the FMU go through its own allocator and are not counted.)

#![allow(clippy::unwrap_used)]

mod common;

use common::{controller_fmu, DT};
use fmi_import::Fmu;

#[test]
fn the_stepping_loop_does_not_allocate() {
    let fmu = Fmu::from_file(controller_fmu()).unwrap();
    let names = |base: &str| -> [u32; 5] {
        std::array::from_fn(|i| fmu.vr_by_name(&format!("{base}[{}]", i + 1)).unwrap())
    };
    let (q, qd, tau) = (names("q"), names("qd"), names("tau"));
    let mut c = fmu.instantiate("hot").unwrap();
    c.set_boolean(
        &[fmu.vr_by_name("use_internal_reference").unwrap()],
        &[true],
    )
    .unwrap();
    let mut c = c
        .enter_initialization_mode()
        .unwrap()
        .exit_initialization_mode()
        .unwrap();
    let mut out = [0.0; 5];
    let mut flags = [false];
    let internal = [fmu.vr_by_name("use_internal_reference").unwrap()];
    // Warm-up: the Boolean conversion buffer grows once.
    c.get_boolean(&internal, &mut flags).unwrap();
    let info = allocation_counter::measure(|| {
        for k in 0..1000 {
            let x = 0.1 + 1e-4 * f64::from(k);
            c.set_real(&q, &[x, 0.2, 0.3, 0.4, 0.5]).unwrap();
            c.set_real(&qd, &[0.0; 5]).unwrap();
            c.get_real(&tau, &mut out).unwrap();
            c.get_boolean(&internal, &mut flags).unwrap();
            c.do_step(f64::from(k) * DT, DT).unwrap();
            std::hint::black_box(&out);
        }
    });
    assert_eq!(info.count_total, 0, "the stepping loop allocated");
    assert!(flags[0]);
}
