//! Progress with an ETA on a terminal (indicatif), nothing when stderr is not one (CI, pipes).

use std::io::IsTerminal;

/// A bar over a known amount of work (steps, runs).
pub struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar of `total` units named `unit`; hidden unless stderr is a terminal.
    pub fn new(total: u64, unit: &str) -> Self {
        let bar = if std::io::stderr().is_terminal() {
            indicatif::ProgressBar::new(total)
        } else {
            indicatif::ProgressBar::hidden()
        };
        let template =
            format!("{{elapsed_precise}} [{{bar:40}}] {{percent:>3}}% of {{human_len}} {unit}, eta {{eta}} {{msg}}");
        bar.set_style(
            indicatif::ProgressStyle::with_template(&template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self { bar }
    }

    /// What runs now.
    pub fn stage(&self, what: impl Into<String>) {
        self.bar.set_message(what.into());
    }

    /// `units` more done.
    pub fn advance(&self, units: u64) {
        self.bar.inc(units);
    }

    /// Sets the total.
    pub fn set_length(&self, total: u64) {
        self.bar.set_length(total);
    }

    /// Sets the units done.
    pub fn set(&self, done: u64) {
        self.bar.set_position(done);
    }

    /// Prints a line to stdout with the bar out of the way.
    pub fn println(&self, line: &str) {
        self.bar.suspend(|| println!("{line}"));
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// An estimate as a bar length (saturating; estimates are checked against the budget first).
pub fn units(estimate: f64) -> u64 {
    if estimate.is_finite() && estimate > 0.0 {
        estimate.min(u64::MAX as f64) as u64
    } else {
        0
    }
}
