//! The one XML escaper of the workspace, for the files it writes about FMUs: the exporter's
//! `modelDescription.xml` (`fmi_export`) and the master's SSD and OSP system files
//! (`cosim_master`, through `fmi_import::xml`). It lives here because this is the one crate
//! below both (the master depends on the importer, not on the exporter).

/// `text` with `&`, `<`, `>` and `"` escaped, for element text and `"`-quoted attribute values
/// (every writer in the workspace quotes attributes with `"`, so `'` stays as it is: escaping
/// it would change the FMUs' GUIDs, which hash the description text, for no XML reason).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn the_markup_characters_are_escaped_and_nothing_else() {
        assert_eq!(
            escape(r#"a&b <c> "d" 'e' &amp; µ"#),
            "a&amp;b &lt;c&gt; &quot;d&quot; 'e' &amp;amp; µ"
        );
        assert_eq!(escape(""), "");
    }
}
