//! How a failed command reports: one line, and an exit status that tells a failed run (1) from
//! bad usage or input (2).

use cosim_master::CosimError;
use exo_sim::SimError;
use fmi_import::Fmi2Error;

/// Exit status of a run that failed: divergence, a non-finite torque, an FMU error.
pub const RUN_FAILED: u8 = 1;
/// Exit status of bad usage or input: a missing file, a bad key or value, a budget exceeded
/// (clap uses 2 for usage errors too).
pub const BAD_INPUT: u8 = 2;

fn is_run_failure(e: &(dyn std::error::Error + 'static)) -> bool {
    if let Some(s) = e.downcast_ref::<SimError>() {
        return matches!(
            s,
            SimError::Diverged { .. }
                | SimError::Controller { .. }
                | SimError::Plant { .. }
                | SimError::PlantEngine { .. }
                | SimError::External { .. }
        );
    }
    let fmi = e
        .downcast_ref::<Fmi2Error>()
        .or_else(|| e.downcast_ref::<Box<Fmi2Error>>().map(AsRef::as_ref));
    if let Some(f) = fmi {
        return matches!(
            f,
            Fmi2Error::InstantiationFailed { .. }
                | Fmi2Error::Discard { .. }
                | Fmi2Error::Error { .. }
                | Fmi2Error::Fatal { .. }
                | Fmi2Error::UnknownStatus { .. }
                | Fmi2Error::Pending { .. }
                | Fmi2Error::FmuCorrupted { .. }
        );
    }
    matches!(
        e.downcast_ref::<CosimError>(),
        Some(CosimError::Component { .. })
    )
}

/// [`RUN_FAILED`] if any cause in the chain is a failed run, else [`BAD_INPUT`].
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(is_run_failure) {
        RUN_FAILED
    } else {
        BAD_INPUT
    }
}

/// The error and its causes on one line (`a: b: c`). A cause whose text its predecessor already
/// ends with is left out (third-party errors such as quick-xml's repeat their own source), and
/// multi-line causes (the TOML parser's source excerpt with its `|` gutter) keep their message
/// lines only.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if parts.last().is_some_and(|p| p.ends_with(&text)) {
            continue;
        }
        parts.push(text);
    }
    parts
        .join(": ")
        .lines()
        .map(str::trim)
        .filter(|line| {
            let gutter = line
                .split_once('|')
                .is_some_and(|(before, _)| before.trim().chars().all(|c| c.is_ascii_digit()));
            !line.is_empty() && !gutter
        })
        .collect::<Vec<_>>()
        .join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_toml_excerpt_becomes_one_line() {
        let e = toml::from_str::<toml::Table>("a = \n").expect_err("bad TOML");
        let e = anyhow::Error::from(e).context("scenario file x.toml: invalid TOML");
        let line = one_line(&e);
        assert!(!line.contains('\n'), "{line}");
        assert!(
            line.starts_with("scenario file x.toml: invalid TOML: TOML parse error at line 1"),
            "{line}"
        );
        assert!(!line.contains(" | "), "{line}");
        assert_eq!(exit_code(&e), BAD_INPUT);
    }

    #[test]
    fn a_divergence_is_a_failed_run() {
        let e = anyhow::Error::from(SimError::Diverged {
            time_s: 1.0,
            joint: 2,
            quantity: "q",
            value: 1e3,
            limit: 100.0,
        })
        .context("scenario 4.1");
        assert_eq!(exit_code(&e), RUN_FAILED);
    }
}
