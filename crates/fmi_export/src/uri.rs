//! The `fmuResourceLocation` URI, parsed as tolerantly as hosts write it.

use std::path::PathBuf;

/// The folder a `file:` URI names, or `None` if it is not a local `file:` URI.
///
/// Accepts `file:///p`, `file:////p` (OMSimulator), `file:/p`, `file://localhost/p` and
/// percent-encoding (`%20`); a trailing slash is ignored. On Windows `file:///C:/p` names
/// `C:/p` (without the leading slash, which Windows would read as the current drive's root).
pub fn resource_folder(uri: &str) -> Option<PathBuf> {
    resource_folder_on(uri, cfg!(windows))
}

/// [`resource_folder`] as on Windows (`windows`) or on a Unix host.
fn resource_folder_on(uri: &str, windows: bool) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))?;
    let rest = if let Some(after) = rest.strip_prefix("//") {
        // An authority follows: empty or localhost; anything else is a remote host.
        if let Some(path) = after.strip_prefix("localhost") {
            path
        } else if after.starts_with('/') {
            after
        } else {
            return None;
        }
    } else {
        rest
    };
    let decoded = percent_decode(rest)?;
    if windows {
        let path = decoded.trim_start_matches('/');
        let drive = path.as_bytes();
        if drive.len() >= 2 && drive[0].is_ascii_alphabetic() && drive[1] == b':' {
            let kept = path.trim_end_matches('/');
            // `C:` alone is the drive's current folder, `C:/` its root.
            return Some(PathBuf::from(if kept.len() == 2 { path } else { kept }));
        }
    }
    // Collapse the extra leading slashes of `file:////p`.
    let trimmed = format!("/{}", decoded.trim_start_matches('/'));
    let trimmed = if trimmed.len() > 1 {
        trimmed.trim_end_matches('/').to_owned()
    } else {
        trimmed
    };
    Some(PathBuf::from(trimmed))
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::{resource_folder, resource_folder_on};
    use std::path::PathBuf;

    #[test]
    fn every_form_hosts_use_names_the_same_folder() {
        let want = Some(PathBuf::from("/tmp/a b/resources"));
        for uri in [
            "file:///tmp/a%20b/resources",
            "file:////tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
            "file:///tmp/a%20b/resources/",
            "file:///tmp/a b/resources",
        ] {
            assert_eq!(resource_folder(uri), want, "{uri}");
        }
    }

    #[test]
    fn other_uris_are_refused() {
        assert_eq!(resource_folder("http://host/x"), None);
        assert_eq!(resource_folder("file://server/share"), None);
        assert_eq!(resource_folder("file:///bad%2"), None);
        assert_eq!(resource_folder("/tmp/plain/path"), None);
    }

    #[test]
    fn a_windows_drive_letter_loses_the_leading_slash_on_windows_only() {
        for uri in [
            "file:///C:/Users/a%20b/resources",
            "file:///C:/Users/a b/resources/",
            "file:/C:/Users/a%20b/resources",
            "file://localhost/C:/Users/a%20b/resources",
        ] {
            assert_eq!(
                resource_folder_on(uri, true),
                Some(PathBuf::from("C:/Users/a b/resources")),
                "{uri}"
            );
        }
        assert_eq!(
            resource_folder_on("file:///Z:/", true),
            Some(PathBuf::from("Z:/"))
        );
        assert_eq!(
            resource_folder_on("file:///C:/x", false),
            Some(PathBuf::from("/C:/x"))
        );
        // Without a drive letter Windows reads the same form as Unix does.
        assert_eq!(
            resource_folder_on("file:///tmp/r", true),
            Some(PathBuf::from("/tmp/r"))
        );
    }
}
