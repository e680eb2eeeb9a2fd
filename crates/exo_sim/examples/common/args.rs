//! The command-line options of the profiling examples (`exo_sim`'s `time_loop`, `exo_rapier`'s
//! `step_rapier`, which includes this file by path).

/// `--name value` from the arguments, parsed, or `default`.
pub fn option<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    match args.iter().position(|a| a == name) {
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{name} needs a value")),
        None => default,
    }
}
