//! Writes a `.fmu`: a deterministic zip (sorted entries, fixed timestamps, forward slashes).

use std::io::Write;
use std::path::Path;

use zip::write::SimpleFileOptions;

/// One file of the archive: its path inside the FMU and its bytes.
pub struct Entry {
    /// e.g. `binaries/linux64/exo_controller.so`.
    pub path: String,
    /// Contents.
    pub bytes: Vec<u8>,
    /// Unix permissions (0o644 for data, 0o755 for the binary).
    pub mode: u32,
}

/// Writes `entries` to `out` as a zip in sorted order with a fixed timestamp (1980-01-01), so the
/// same inputs give the same bytes.
pub fn write_fmu(out: &Path, mut entries: Vec<Entry>) -> std::io::Result<()> {
    entries.sort_by(|a, b| a.path.cmp(&b.path));
    let file = std::fs::File::create(out)?;
    let mut zip = zip::ZipWriter::new(file);
    for e in &entries {
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(e.mode);
        zip.start_file(e.path.as_str(), options)
            .map_err(std::io::Error::other)?;
        zip.write_all(&e.bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(())
}
