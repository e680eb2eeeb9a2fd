//! Unpacking a `.fmu` (a zip archive) into a private temporary folder, refusing anything that
//! could write outside it or exhaust the disk.

use std::fs::{self, File};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Fmi2Error, Result};

/// Default limit on the number of archive entries (files and folders).
pub const MAX_ENTRIES: usize = 10_000;
/// Default limit on the total unpacked size, in bytes (1 GiB): the sizes the archive declares and
/// the bytes actually inflated are both checked, so a zip bomb with lying headers stops too.
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;

/// Default limit on the size of `modelDescription.xml`, in bytes (256 MiB; the largest real-world
/// descriptions, with 10^5 variables, are tens of MB).
pub const MAX_MODEL_DESCRIPTION_BYTES: u64 = 256 << 20;

/// Limits applied while unpacking and reading; [`Limits::default`] uses [`MAX_ENTRIES`],
/// [`MAX_UNPACKED_BYTES`] and [`MAX_MODEL_DESCRIPTION_BYTES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most entries (files and folders) an archive may have.
    pub max_entries: usize,
    /// Most bytes all entries may unpack to.
    pub max_unpacked_bytes: u64,
    /// Most bytes `modelDescription.xml` may have.
    pub max_model_description_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_entries: MAX_ENTRIES,
            max_unpacked_bytes: MAX_UNPACKED_BYTES,
            max_model_description_bytes: MAX_MODEL_DESCRIPTION_BYTES,
        }
    }
}

/// An unpacked archive: a private temporary folder (mode 0700), deleted on drop.
#[derive(Debug)]
pub(crate) struct Unpacked {
    pub(crate) dir: tempfile::TempDir,
}

/// The relative path of a stored entry name, or the refusal.
fn checked_entry_path(name: &str) -> Result<PathBuf> {
    let owned = || name.to_owned();
    if name.is_empty() || name.contains('\0') {
        return Err(Fmi2Error::InvalidEntryName { entry: owned() });
    }
    let bytes = name.as_bytes();
    let drive = bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':';
    if name.starts_with('/') || name.starts_with('\\') || drive {
        return Err(Fmi2Error::AbsoluteEntry { entry: owned() });
    }
    let mut path = PathBuf::new();
    // Backslashes count as separators too: an archive made on Windows may use them, and a `..`
    // between backslashes must not slip through.
    for part in name.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => return Err(Fmi2Error::EntryEscapes { entry: owned() }),
            p if p.contains(':') => return Err(Fmi2Error::InvalidEntryName { entry: owned() }),
            p => path.push(p),
        }
    }
    Ok(path)
}

/// Unpacks a `.fmu` into a new private temporary folder; it must hold `modelDescription.xml`.
pub(crate) fn unpack(archive: &Path, limits: &Limits) -> Result<Unpacked> {
    let dir = unpack_archive(archive, limits, "fmi_import-")?;
    if !dir.path().join("modelDescription.xml").is_file() {
        return Err(Fmi2Error::MissingModelDescription {
            archive: archive.to_owned(),
        });
    }
    Ok(Unpacked { dir })
}

/// Unpacks any zip archive (a `.fmu`, a `.ssp`) into a new private temporary folder (mode 0700,
/// name starting with `prefix`, deleted on drop), refusing before anything is written every
/// entry that could leave the folder (`..`, absolute paths, drive letters, backslash tricks),
/// symbolic links, more than `limits.max_entries` entries and more than
/// `limits.max_unpacked_bytes` declared; and while inflating, an entry that grows past its
/// declared size or the total budget (a zip bomb with lying headers stops one byte later).
/// The one unpacking function of the workspace: the importer and the SSP reader both use it.
pub fn unpack_archive(archive: &Path, limits: &Limits, prefix: &str) -> Result<tempfile::TempDir> {
    let zip_error = |entry: Option<String>| {
        let archive = archive.to_owned();
        move |source| Fmi2Error::Zip {
            archive,
            entry,
            source,
        }
    };
    let file = File::open(archive).map_err(|source| Fmi2Error::Io {
        action: "open",
        path: archive.to_owned(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(io::BufReader::new(file)).map_err(zip_error(None))?;
    if zip.len() > limits.max_entries {
        return Err(Fmi2Error::TooManyEntries {
            count: zip.len(),
            limit: limits.max_entries,
        });
    }

    // First pass over the central directory: every name and type, and the declared sizes,
    // before anything is written.
    let mut declared: u64 = 0;
    let mut entries = Vec::with_capacity(zip.len());
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(zip_error(None))?;
        let name = entry.name().to_owned();
        if entry.is_symlink() {
            return Err(Fmi2Error::SymlinkEntry { entry: name });
        }
        let path = checked_entry_path(&name)?;
        if entry.enclosed_name().is_none() {
            // The zip crate's own check disagrees (e.g. a name it decodes differently).
            return Err(Fmi2Error::EntryEscapes { entry: name });
        }
        declared = declared.saturating_add(entry.size());
        if declared > limits.max_unpacked_bytes {
            return Err(Fmi2Error::ArchiveTooLarge {
                entry: name,
                limit: limits.max_unpacked_bytes,
            });
        }
        entries.push((path, entry.is_dir(), entry.size()));
    }

    let dir = tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(|source| Fmi2Error::Io {
            action: "create a temporary folder in",
            path: std::env::temp_dir(),
            source,
        })?;
    let io_error = |action: &'static str, path: &Path| {
        let path = path.to_owned();
        move |source| Fmi2Error::Io {
            action,
            path,
            source,
        }
    };

    let mut budget = limits.max_unpacked_bytes;
    for (i, (relative, is_dir, declared_size)) in entries.into_iter().enumerate() {
        let target = dir.path().join(&relative);
        if is_dir || relative.as_os_str().is_empty() {
            fs::create_dir_all(&target).map_err(io_error("create", &target))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(io_error("create", parent))?;
        }
        let mut entry = zip.by_index(i).map_err(zip_error(None))?;
        let name = entry.name().to_owned();
        let mut out = match File::create_new(&target) {
            Ok(f) => f,
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                return Err(Fmi2Error::DuplicateEntry { entry: name })
            }
            Err(e) => return Err(io_error("create", &target)(e)),
        };
        // Copy at most one byte more than the entry declares and the budget allows: a lying
        // header (a zip bomb declaring 100 bytes and inflating to gigabytes) stops right there
        // instead of filling the disk up to the total limit.
        let allowed = budget.min(declared_size);
        let mut limited = (&mut entry).take(allowed.saturating_add(1));
        let written = io::copy(&mut limited, &mut out).map_err(|e| {
            // The zip crate reports CRC and inflate errors as io::Error.
            Fmi2Error::Zip {
                archive: archive.to_owned(),
                entry: Some(name.clone()),
                source: zip::result::ZipError::Io(e),
            }
        })?;
        if written > declared_size {
            return Err(Fmi2Error::EntryLargerThanDeclared {
                entry: name,
                declared: declared_size,
            });
        }
        if written > budget {
            return Err(Fmi2Error::ArchiveTooLarge {
                entry: name,
                limit: limits.max_unpacked_bytes,
            });
        }
        budget -= written;
        out.flush().map_err(io_error("write", &target))?;
    }

    Ok(dir)
}

/// The FMI 2.0 binary folder and library suffix of this platform.
pub(crate) fn platform_binary() -> Result<(&'static str, &'static str)> {
    use std::env::consts::{ARCH, OS};
    match (OS, ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "so")),
        ("linux", "x86") => Ok(("linux32", "so")),
        ("windows", "x86_64") => Ok(("win64", "dll")),
        ("windows", "x86") => Ok(("win32", "dll")),
        ("macos", "x86_64") => Ok(("darwin64", "dylib")),
        (os, arch) => Err(Fmi2Error::UnsupportedPlatform { os, arch }),
    }
}

/// `file://` URI of an absolute path, percent-encoding everything but RFC 3986 unreserved
/// characters and `/` (so `/tmp/a b` → `file:///tmp/a%20b`).
pub(crate) fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    let text = path.to_string_lossy();
    for &b in text.as_bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b'/') {
            uri.push(char::from(b));
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names() {
        assert_eq!(
            checked_entry_path("binaries/linux64/m.so").ok(),
            Some(PathBuf::from("binaries/linux64/m.so"))
        );
        assert_eq!(
            checked_entry_path("./a//b").ok(),
            Some(PathBuf::from("a/b"))
        );
        assert!(matches!(
            checked_entry_path("../evil"),
            Err(Fmi2Error::EntryEscapes { .. })
        ));
        assert!(matches!(
            checked_entry_path("a\\..\\..\\evil"),
            Err(Fmi2Error::EntryEscapes { .. })
        ));
        assert!(matches!(
            checked_entry_path("/etc/passwd"),
            Err(Fmi2Error::AbsoluteEntry { .. })
        ));
        assert!(matches!(
            checked_entry_path("C:/x"),
            Err(Fmi2Error::AbsoluteEntry { .. })
        ));
        assert!(matches!(
            checked_entry_path(""),
            Err(Fmi2Error::InvalidEntryName { .. })
        ));
    }

    #[test]
    fn uris() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résources")),
            "file:///tmp/a%20b/r%C3%A9sources"
        );
    }
}
