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

/// The FMI 3.0 platform tuples (FMI 3.0.2 §2.5.1.1): `<arch>-<os>`, one folder per architecture
/// (darwin too: two thin binaries, not a universal one).
pub const PLATFORMS_FMI3: [Platform; 5] = [
    Platform::new("x86_64-linux", "so", &["x86_64-unknown-linux-gnu"]),
    Platform::new(
        "x86_64-windows",
        "dll",
        &["x86_64-pc-windows-gnu", "x86_64-pc-windows-msvc"],
    ),
    Platform::new("x86_64-darwin", "dylib", &["x86_64-apple-darwin"]),
    Platform::new("aarch64-darwin", "dylib", &["aarch64-apple-darwin"]),
    Platform::new("aarch64-linux", "so", &["aarch64-unknown-linux-gnu"]),
];

/// The FMI 3.0 platform of an FMI 2.0 folder that holds one architecture (not `darwin64`, a
/// universal binary).
fn fmi3_of_fmi2_folder(folder: &str) -> Option<Platform> {
    let tuple = match folder {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        "aarch64-linux" => "aarch64-linux",
        _ => return None,
    };
    PLATFORMS_FMI3.into_iter().find(|p| p.folder == tuple)
}

/// The FMI 2.0 and FMI 3.0 platforms a binary named by `name` goes to: a Rust target triple (both
/// versions' folders of that target; a darwin triple's thin binary goes into darwin64 too), an
/// FMI 2.0 folder (`linux64`, `win64`, `aarch64-linux`: both; `darwin64`, a universal binary: FMI
/// 2.0 only) or an FMI 3.0 tuple (`x86_64-darwin`, ...: FMI 3.0 only); `(None, None)` for an
/// unknown name.
pub fn platforms_of(name: &str) -> (Option<Platform>, Option<Platform>) {
    let by_target = (
        Platform::of_target(name),
        PLATFORMS_FMI3
            .into_iter()
            .find(|p| p.targets.contains(&name)),
    );
    match by_target {
        (None, None) => (
            Platform::of_folder(name),
            PLATFORMS_FMI3
                .into_iter()
                .find(|p| p.folder == name)
                .or_else(|| fmi3_of_fmi2_folder(name)),
        ),
        found => found,
    }
}

/// The binaries of each version's archive.
#[derive(Debug, Default, PartialEq)]
struct Binaries {
    fmi2: Vec<(Platform, String)>,
    fmi3: Vec<(Platform, String)>,
}

fn add(
    list: &mut Vec<(Platform, String)>,
    platform: Platform,
    library: &str,
    pair: &str,
) -> Result<(), String> {
    if list.iter().any(|(p, _)| *p == platform) {
        return Err(format!(
            "argument `{pair}`: platform `{}` given twice",
            platform.folder
        ));
    }
    list.push((platform, library.to_owned()));
    Ok(())
}

/// Reads the packager's arguments `OUT_DIR PLATFORM=LIBRARY...`. PLATFORM is a Rust target triple
/// (what a native build passes: the binary goes into both archives, so the folders follow the
/// target, not the host; a darwin triple's thin binary goes into darwin64 too), an FMI 2.0 folder (`linux64`, `win64`, `aarch64-linux`: both archives;
/// `darwin64`, a universal binary: the FMI 2.0 archive only) or an FMI 3.0 tuple (`x86_64-darwin`,
/// `aarch64-darwin`, ...: the FMI 3.0 archive only). At least one binary; each platform once per
/// archive.
fn parse_binaries(args: &[String]) -> Result<(String, Binaries), String> {
    let names = || {
        PLATFORMS
            .iter()
            .chain(PLATFORMS_FMI3.iter())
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
    let mut binaries = Binaries::default();
    for pair in pairs {
        let Some((name, library)) = pair.split_once('=') else {
            return Err(format!("argument `{pair}` is not PLATFORM=LIBRARY"));
        };
        let (fmi2, fmi3) = platforms_of(name);
        if fmi2.is_none() && fmi3.is_none() {
            return Err(format!(
                "argument `{pair}`: unknown platform `{name}` (one of the folders {} or their Rust target triples)",
                names()
            ));
        }
        if let Some(p) = fmi2 {
            add(&mut binaries.fmi2, p, library, pair)?;
        }
        if let Some(p) = fmi3 {
            add(&mut binaries.fmi3, p, library, pair)?;
        }
    }
    Ok((out_dir.clone(), binaries))
}

/// The descriptions of an FMU, one per FMI version.
pub struct Descriptions {
    /// FMI 2.0 `modelDescription.xml`.
    pub fmi2: String,
    /// FMI 3.0 `modelDescription.xml`.
    pub fmi3: String,
}

/// Writes one archive: the description, the documentation, the binaries and the files.
fn write_archive(
    out: &Path,
    model_identifier: &str,
    description: &str,
    documentation: &str,
    binaries: &[(Platform, String)],
    files: &[(&str, &Path)],
) -> Result<(), String> {
    let read = |path: &Path, what: &str| {
        std::fs::read(path).map_err(|e| format!("cannot read {what} {}: {e}", path.display()))
    };
    let mut entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            bytes: description.as_bytes().to_vec(),
            mode: 0o644,
        },
        Entry {
            path: "documentation/index.html".into(),
            bytes: documentation.as_bytes().to_vec(),
            mode: 0o644,
        },
    ];
    for (platform, library) in binaries {
        entries.push(Entry {
            path: platform.binary_path(model_identifier),
            bytes: read(Path::new(library), "the FMU binary")?,
            mode: 0o755,
        });
    }
    for (inside, file) in files {
        entries.push(Entry {
            path: (*inside).to_owned(),
            bytes: read(file, "the resource")?,
            mode: 0o644,
        });
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    write_fmu(out, entries).map_err(|e| format!("writing {}: {e}", out.display()))
}

/// The `main` of an FMU's packager binary: `<binary name> OUT_DIR PLATFORM=LIBRARY...` (e.g.
/// `target/fmu linux64=target/release/libexo_controller.so win64=.../exo_controller.dll`) writes
/// `OUT_DIR/<id>.fmu` (FMI 2.0) and `OUT_DIR/<id>-fmi3.fmu` (FMI 3.0, when a binary has an FMI 3.0
/// platform), each with its description, the binaries as `binaries/<PLATFORM>/<id>.<suffix>`
/// (the suffix follows the platform, not the host), `documentation/index.html` and each
/// `(path in the FMU, file)` of `files` (e.g. `resources/arm.toml`), and prints their paths.
pub fn packager_main(
    model_identifier: &str,
    descriptions: Descriptions,
    documentation: String,
    files: &[(&str, &Path)],
) -> std::process::ExitCode {
    use std::process::ExitCode;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out_dir, binaries) = match parse_binaries(&args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!(
                "error: {e}\nusage: package-{} OUT_DIR PLATFORM=LIBRARY... (PLATFORM: a Rust target triple, {} or {})",
                model_identifier.replace('_', "-"),
                PLATFORMS.map(|p| p.folder).join(", "),
                PLATFORMS_FMI3.map(|p| p.folder).join(", ")
            );
            return ExitCode::FAILURE;
        }
    };
    for (suffix, description, list) in [
        ("", &descriptions.fmi2, &binaries.fmi2),
        ("-fmi3", &descriptions.fmi3, &binaries.fmi3),
    ] {
        if list.is_empty() {
            continue;
        }
        let out = Path::new(&out_dir).join(format!("{model_identifier}{suffix}.fmu"));
        if let Err(e) = write_archive(
            &out,
            model_identifier,
            description,
            &documentation,
            list,
            files,
        ) {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
        println!("{}", out.display());
    }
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
        assert_eq!(bins.fmi2.len(), 2);
        assert_eq!(bins.fmi2[1].0.folder, "win64");
        assert_eq!(bins.fmi3[1].0.folder, "x86_64-windows");
    }

    /// cross.sh's arguments: FMI 2.0 gets the universal darwin binary, FMI 3.0 the two thin ones.
    #[test]
    fn darwin_is_universal_in_fmi2_and_two_folders_in_fmi3() {
        let (_, bins) = parse_binaries(&args(&[
            "out",
            "linux64=l.so",
            "darwin64=u.dylib",
            "x86_64-darwin=x.dylib",
            "aarch64-darwin=a.dylib",
            "aarch64-linux=al.so",
        ]))
        .unwrap_or_default();
        let folders = |l: &[(Platform, String)]| -> Vec<(String, String)> {
            l.iter()
                .map(|(p, f)| (p.folder.to_owned(), f.clone()))
                .collect()
        };
        let pairs = |v: &[(&str, &str)]| -> Vec<(String, String)> {
            v.iter()
                .map(|(a, b)| ((*a).to_owned(), (*b).to_owned()))
                .collect()
        };
        assert_eq!(
            folders(&bins.fmi2),
            pairs(&[
                ("linux64", "l.so"),
                ("darwin64", "u.dylib"),
                ("aarch64-linux", "al.so")
            ])
        );
        assert_eq!(
            folders(&bins.fmi3),
            pairs(&[
                ("x86_64-linux", "l.so"),
                ("x86_64-darwin", "x.dylib"),
                ("aarch64-darwin", "a.dylib"),
                ("aarch64-linux", "al.so")
            ])
        );
        // A native build on a Mac passes its triple: its thin binary goes to darwin64 (it runs on
        // that Mac) and to its FMI 3.0 folder.
        let (_, mac) =
            parse_binaries(&args(&["out", "aarch64-apple-darwin=m.dylib"])).unwrap_or_default();
        assert_eq!(mac.fmi2[0].0.folder, "darwin64");
        assert_eq!(mac.fmi3[0].0.folder, "aarch64-darwin");
    }
}
