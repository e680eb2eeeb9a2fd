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

/// The FMU platforms this project packs: the `binaries/` folder and the library suffix for a
/// Rust target triple. FMI 2.0 names linux64, win64 and darwin64 (one folder for both Mac
/// architectures: the packer puts a universal Mach-O there); it has no name for 64-bit ARM
/// Linux, for which we use FMI 3.0's `aarch64-linux` (the folder fmpy's FMI 3 loader and the
/// Reference-FMUs' aarch64 builds use).
pub const PLATFORMS: [Platform; 4] = [
    Platform::new("linux64", "so", &["x86_64-unknown-linux-gnu"]),
    Platform::new(
        "win64",
        "dll",
        &["x86_64-pc-windows-gnu", "x86_64-pc-windows-msvc"],
    ),
    Platform::new(
        "darwin64",
        "dylib",
        &["x86_64-apple-darwin", "aarch64-apple-darwin"],
    ),
    Platform::new("aarch64-linux", "so", &["aarch64-unknown-linux-gnu"]),
];

/// One FMU platform: its `binaries/` folder, the library suffix and the Rust targets it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// Folder under `binaries/`, e.g. `win64`.
    pub folder: &'static str,
    /// Library suffix without the dot, e.g. `dll`.
    pub suffix: &'static str,
    /// Rust target triples whose cdylib goes into this folder.
    pub targets: &'static [&'static str],
}

impl Platform {
    const fn new(
        folder: &'static str,
        suffix: &'static str,
        targets: &'static [&'static str],
    ) -> Self {
        Self {
            folder,
            suffix,
            targets,
        }
    }

    /// The platform of a Rust target triple, if the project packs it.
    pub fn of_target(triple: &str) -> Option<Self> {
        PLATFORMS.into_iter().find(|p| p.targets.contains(&triple))
    }

    /// The platform of a folder name (`linux64`, `win64`, ...).
    pub fn of_folder(folder: &str) -> Option<Self> {
        PLATFORMS.into_iter().find(|p| p.folder == folder)
    }

    /// The binary's path inside the FMU, e.g. `binaries/win64/exo_controller.dll`.
    pub fn binary_path(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder, self.suffix
        )
    }
}

/// Reads the packager's arguments `OUT_DIR PLATFORM=LIBRARY...`, where PLATFORM is a folder
/// name (`win64`) or a Rust target triple (`x86_64-pc-windows-gnu`; what a native build passes,
/// so the folder follows the target, not the host); at least one binary, each platform once.
fn parse_binaries(args: &[String]) -> Result<(String, Vec<(Platform, String)>), String> {
    let names = || {
        PLATFORMS
            .iter()
            .map(|p| p.folder)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (Some(out_dir), pairs) = (args.first(), args.get(1..).unwrap_or(&[])) else {
        return Err("missing the output folder".into());
    };
    if pairs.is_empty() {
        return Err("missing the binaries: give at least one PLATFORM=LIBRARY".into());
    }
    let mut binaries: Vec<(Platform, String)> = Vec::new();
    for pair in pairs {
        let Some((folder, library)) = pair.split_once('=') else {
            return Err(format!("argument `{pair}` is not PLATFORM=LIBRARY"));
        };
        let Some(platform) = Platform::of_folder(folder).or_else(|| Platform::of_target(folder))
        else {
            return Err(format!(
                "argument `{pair}`: unknown platform `{folder}` (one of the folders {} or their Rust target triples)",
                names()
            ));
        };
        if binaries.iter().any(|(p, _)| *p == platform) {
            return Err(format!(
                "argument `{pair}`: platform `{folder}` given twice"
            ));
        }
        binaries.push((platform, library.to_owned()));
    }
    Ok((out_dir.clone(), binaries))
}

/// The `main` of an FMU's packager binary: `<binary name> OUT_DIR PLATFORM=LIBRARY...` (e.g.
/// `target/fmu linux64=target/release/libexo_controller.so win64=.../exo_controller.dll`) writes
/// `OUT_DIR/<id>.fmu` with the description, each binary as `binaries/<PLATFORM>/<id>.<suffix>`
/// (the suffix follows the platform, not the host), `documentation/index.html` and each
/// `(path in the FMU, file)` of `files` (e.g. `resources/arm.toml`), and prints its path.
pub fn packager_main(
    model_identifier: &str,
    model_description: String,
    documentation: String,
    files: &[(&str, &Path)],
) -> std::process::ExitCode {
    use std::process::ExitCode;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out_dir, binaries) = match parse_binaries(&args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!(
                "error: {e}\nusage: package-{} OUT_DIR PLATFORM=LIBRARY... (PLATFORM: {})",
                model_identifier.replace('_', "-"),
                PLATFORMS.map(|p| p.folder).join(", ")
            );
            return ExitCode::FAILURE;
        }
    };
    let read = |path: &Path, what: &str| {
        std::fs::read(path)
            .map_err(|e| eprintln!("error: cannot read {what} {}: {e}", path.display()))
    };
    let mut entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            bytes: model_description.into_bytes(),
            mode: 0o644,
        },
        Entry {
            path: "documentation/index.html".into(),
            bytes: documentation.into_bytes(),
            mode: 0o644,
        },
    ];
    for (platform, library) in &binaries {
        let Ok(bytes) = read(Path::new(library), "the FMU binary") else {
            return ExitCode::FAILURE;
        };
        entries.push(Entry {
            path: platform.binary_path(model_identifier),
            bytes,
            mode: 0o755,
        });
    }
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
    let out = Path::new(&out_dir).join(format!("{model_identifier}.fmu"));
    if let Err(e) = std::fs::create_dir_all(&out_dir).and_then(|()| write_fmu(&out, entries)) {
        eprintln!("error: writing {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    println!("{}", out.display());
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::{parse_binaries, Platform, PLATFORMS};

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn the_folder_and_suffix_follow_the_target_not_the_host() {
        let path = |t: &str| Platform::of_target(t).map(|p| p.binary_path("m"));
        assert_eq!(
            path("x86_64-unknown-linux-gnu").as_deref(),
            Some("binaries/linux64/m.so")
        );
        assert_eq!(
            path("x86_64-pc-windows-gnu").as_deref(),
            Some("binaries/win64/m.dll")
        );
        assert_eq!(
            path("x86_64-pc-windows-msvc").as_deref(),
            Some("binaries/win64/m.dll")
        );
        assert_eq!(
            path("x86_64-apple-darwin").as_deref(),
            Some("binaries/darwin64/m.dylib")
        );
        assert_eq!(
            path("aarch64-apple-darwin").as_deref(),
            Some("binaries/darwin64/m.dylib")
        );
        assert_eq!(
            path("aarch64-unknown-linux-gnu").as_deref(),
            Some("binaries/aarch64-linux/m.so")
        );
        assert_eq!(path("riscv64gc-unknown-linux-gnu"), None);
        // Each target is in one platform only.
        for p in PLATFORMS {
            for t in p.targets {
                assert_eq!(Platform::of_target(t), Some(p), "{t}");
            }
        }
    }

    #[test]
    fn bad_packager_arguments_are_named() {
        let err = |a: &[&str]| parse_binaries(&args(a)).err().unwrap_or_default();
        assert!(err(&[]).contains("output folder"));
        assert!(err(&["out"]).contains("at least one PLATFORM=LIBRARY"));
        assert!(err(&["out", "lib.so"]).contains("`lib.so` is not PLATFORM=LIBRARY"));
        let e = err(&["out", "linux32=lib.so"]);
        assert!(
            e.contains("unknown platform `linux32`") && e.contains("win64"),
            "{e}"
        );
        assert!(err(&["out", "win64=a.dll", "x86_64-pc-windows-gnu=b.dll"]).contains("given twice"));
        let (out, bins) = parse_binaries(&args(&[
            "out",
            "linux64=a.so",
            "x86_64-pc-windows-msvc=b.dll",
        ]))
        .unwrap_or_default();
        assert_eq!(out, "out");
        assert_eq!(bins.len(), 2);
        assert_eq!(bins[1].0.folder, "win64");
    }
}
