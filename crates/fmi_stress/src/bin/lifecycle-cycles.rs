//! `lifecycle-cycles FMU_NAME CYCLES`: CYCLES instantiate / setup / step / FMU-state / free
//! cycles of `target/fmu/FMU_NAME.fmu` (see `fmi_stress::cycles`), for
//! `bash tests/fuzz/valgrind_cycles.sh`.

use std::process::ExitCode;

use fmi_stress::{built_fmu, cycles, FmuUnderTest};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(name), Some(count)) = (
        args.first(),
        args.get(1).and_then(|a| a.parse::<u64>().ok()),
    ) else {
        eprintln!("usage: lifecycle-cycles FMU_NAME CYCLES");
        return ExitCode::from(2);
    };
    let result = FmuUnderTest::open(&built_fmu(name)).and_then(|fmu| cycles::run(&fmu, count));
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
