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

/// The `main` of an FMU's packager binary: `<binary name> <path to lib<id>.so> <output folder>`
/// writes `<output folder>/<id>.fmu` with the description, the binary as
/// `binaries/linux64/<id>.so`, `documentation/index.html` and each `(path in the FMU, file)` of
/// `files` (e.g. `resources/arm.toml`), and prints its path.
pub fn packager_main(
    model_identifier: &str,
    model_description: String,
    documentation: String,
    files: &[(&str, &Path)],
) -> std::process::ExitCode {
    use std::process::ExitCode;
    let args: Vec<String> = std::env::args().collect();
    let (Some(library), Some(out_dir)) = (args.get(1), args.get(2)) else {
        eprintln!(
            "usage: package-{} <lib{model_identifier}.so> <output folder>",
            model_identifier.replace('_', "-")
        );
        return ExitCode::FAILURE;
    };
    let read = |path: &Path, what: &str| {
        std::fs::read(path)
            .map_err(|e| eprintln!("error: cannot read {what} {}: {e}", path.display()))
    };
    let Ok(binary) = read(Path::new(library), "the FMU binary") else {
        return ExitCode::FAILURE;
    };
    let mut entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            bytes: model_description.into_bytes(),
            mode: 0o644,
        },
        Entry {
            path: format!("binaries/linux64/{model_identifier}.so"),
            bytes: binary,
            mode: 0o755,
        },
        Entry {
            path: "documentation/index.html".into(),
            bytes: documentation.into_bytes(),
            mode: 0o644,
        },
    ];
    for (inside, file) in files {
        let Ok(bytes) = read(file, "the resource") else {
            return ExitCode::FAILURE;
        };
        entries.push(Entry {
            path: (*inside).to_owned(),
            bytes,
            mode: 0o644,
        });
    }
    let out = Path::new(out_dir).join(format!("{model_identifier}.fmu"));
    if let Err(e) = std::fs::create_dir_all(out_dir).and_then(|()| write_fmu(&out, entries)) {
        eprintln!("error: writing {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    println!("{}", out.display());
    ExitCode::SUCCESS
}
