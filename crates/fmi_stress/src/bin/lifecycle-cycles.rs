//! `lifecycle-cycles FMU_NAME CYCLES`: CYCLES instantiate / setup / step / FMU-state / free
//! cycles of `target/fmu/FMU_NAME.fmu` (see `fmi_stress::cycles`), for
//! `bash tests/fuzz/valgrind_cycles.sh`. A name ending in `-fmi3` is an FMI 3.0 archive, cycled by
//! `fmi_stress::cycles3`.

use std::process::ExitCode;

use fmi_stress::{built_fmu, cycles, cycles3, FmuUnderTest};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(name), Some(count)) = (
        args.first(),
        args.get(1).and_then(|a| a.parse::<u64>().ok()),
    ) else {
        eprintln!("usage: lifecycle-cycles FMU_NAME CYCLES");
        return ExitCode::from(2);
    };
    let path = built_fmu(name);
    let result = if name.ends_with("-fmi3") {
        cycles3::run(&path, count)
    } else {
        FmuUnderTest::open(&path).and_then(|fmu| cycles::run(&fmu, count))
    };
    match result {
        Ok(()) => {
            println!("{name}: {count} cycles done");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{name}: {}", fmi_stress::error_chain(&e));
            ExitCode::FAILURE
        }
    }
}
