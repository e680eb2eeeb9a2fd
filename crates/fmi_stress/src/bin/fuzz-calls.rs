//! The long call-sequence fuzz run: `fuzz-calls CALLS SEED [FMU_NAME ...]` fuzzes each named FMU
//! of `target/fmu/` (default: all three) with CALLS calls from SEED and prints the report; exits
//! 1 on any violation. `bash tests/fuzz/run_long.sh` runs it with 10^6 calls per FMU.

use std::process::ExitCode;

use fmi_stress::{built_fmu, fuzz, FmuUnderTest, FMU_NAMES};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(calls), Some(seed)) = (
        args.first().and_then(|a| a.parse::<u64>().ok()),
        args.get(1).and_then(|a| a.parse::<u64>().ok()),
    ) else {
        eprintln!("usage: fuzz-calls CALLS SEED [FMU_NAME ...] (CALLS and SEED are integers)");
        return ExitCode::from(2);
    };
    let names: Vec<&str> = if args.len() > 2 {
        args[2..].iter().map(String::as_str).collect()
    } else {
        FMU_NAMES.to_vec()
    };
    let mut failed = false;
    for name in names {
        let fmu = match FmuUnderTest::open(&built_fmu(name)) {
            Ok(f) => f,
            Err(e) => {
                eprintln!(
                    "{name}: {} (build it with `bash fmu/{name}/build.sh`)",
                    fmi_stress::error_chain(&e)
                );
                return ExitCode::from(2);
            }
        };
        let started = std::time::Instant::now();
        let r = fuzz::run(&fmu, seed, calls);
        println!(
            "{name}: seed {seed}: {} calls in {:.1} s, {} instances, {} OK steps, {} serialized \
             states, {} fmi2Error, {} OK/Warning, {} log messages, longest call {:?} ({}), {} \
             violations",
            r.calls,
            started.elapsed().as_secs_f64(),
            r.instances,
            r.steps_ok,
            r.blobs,
            r.errors(),
            r.successes(),
            r.log_messages,
            r.longest_call,
            r.longest_function,
            r.violation_count
        );
        for v in &r.violations {
            println!("  {v}");
        }
        failed |= r.violation_count > 0;
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
