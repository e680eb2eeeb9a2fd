//! Writing output files so that a reader never sees a half-written one (shared by every command).

use std::path::Path;

use anyhow::{Context, Result};

/// Writes `contents` to `path` through a temporary file and a rename, so that a reader never sees
/// a half-written file.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, contents).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
}
