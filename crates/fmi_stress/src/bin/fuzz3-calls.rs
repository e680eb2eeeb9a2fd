//! The FMI 3.0 call-sequence fuzzer on the command line: `fuzz3-calls CALLS SEED STEP_S
//! [--allow-violations] [--exofmu-rules] FMU...` runs [`fmi_stress::fuzz3::run`] on each `.fmu` and prints the
//! report; exits 1 on any state-machine violation unless `--allow-violations` (used under
//! valgrind, where the memory check is the point: tests/fuzz/valgrind_fuzz.sh); `--exofmu-rules`
//! checks exofmu's own FMI 3.0 rules instead of the Reference FMUs' ([`fmi_stress::fuzz3::Rules`]).

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(calls), Some(seed), Some(step_s)) = (
        args.first().and_then(|a| a.parse::<u64>().ok()),
        args.get(1).and_then(|a| a.parse::<u64>().ok()),
        args.get(2).and_then(|a| a.parse::<f64>().ok()),
    ) else {
        eprintln!(
            "usage: fuzz3-calls CALLS SEED STEP_S [--allow-violations] [--exofmu-rules] FMU..."
        );
        return ExitCode::from(2);
    };
    let allow = args.iter().any(|a| a == "--allow-violations");
    let rules = if args.iter().any(|a| a == "--exofmu-rules") {
        fmi_stress::fuzz3::Rules::Exofmu
    } else {
        fmi_stress::fuzz3::Rules::Reference
    };
    let mut failed = false;
    for fmu in args.iter().skip(3).filter(|a| !a.starts_with("--")) {
        match fmi_stress::fuzz3::run(Path::new(fmu), seed, calls, step_s, rules) {
            Ok(r) => {
                println!(
                    "{fmu}: seed {seed}: {} calls, {} forbidden, {} violations",
                    r.calls, r.forbidden, r.violation_count
                );
                for v in &r.violations {
                    println!("  {v}");
                }
                failed |= !r.violations.is_empty() && !allow;
            }
            Err(e) => {
                eprintln!("{fmu}: {}", fmi_stress::error_chain(&e));
                return ExitCode::from(2);
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
