//! Helpers the master's integration tests share.

/// An error and its causes as `a: b: c` (each cause is its `source()`, not part of the message).
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(&format!(": {c}"));
        cause = c.source();
    }
    text
}
