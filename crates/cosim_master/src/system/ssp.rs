//! The `.ssp` archive (a zip with `SystemStructure.ssd` at its root and the FMUs under
//! `resources/`) and the bundle of files for other hosts.

use std::io::Write as _;

use super::*;

impl SystemSpec {
    /// Everything another host needs, in `out_dir`: a copy of each component's FMU (from
    /// `fmu_dir/<source>`), `OspSystemStructure.xml` (libcosim), `SystemStructure.ssd` (SSP hosts,
    /// FMUs beside it) and `<ssp_name>.ssp` (the same system as one archive). Returns the `.ssp` path.
    pub fn write_bundle(
        &self,
        fmu_dir: &Path,
        out_dir: &Path,
        ssp_name: &str,
    ) -> Result<PathBuf, CosimError> {
        self.validate()?;
        std::fs::create_dir_all(out_dir).map_err(io("create", out_dir))?;
        for c in &self.components {
            let (from, to) = (fmu_dir.join(&c.source), out_dir.join(&c.source));
            if from != to {
                std::fs::copy(&from, &to).map_err(io("copy", &from))?;
            }
        }
        let (osp, ssd) = (out_dir.join(OSP_FILE), out_dir.join(SSD_FILE));
        std::fs::write(&osp, self.to_osp_xml()).map_err(io("write", &osp))?;
        std::fs::write(&ssd, self.to_ssd_xml()).map_err(io("write", &ssd))?;
        let ssp = out_dir.join(format!("{ssp_name}.ssp"));
        self.write_ssp(out_dir, &ssp)?;
        Ok(ssp)
    }

    /// Writes the `.ssp` archive: `SystemStructure.ssd` at the root, each component's FMU (read
    /// from `fmu_dir/<source>`) under `resources/<file name>`, the SSD's sources pointing there.
    /// Deterministic: sorted entries, fixed timestamps; FMUs stored (already deflated).
    pub fn write_ssp(&self, fmu_dir: &Path, path: &Path) -> Result<(), CosimError> {
        let archive_error = |reason: String| CosimError::Archive {
            archive: path.to_owned(),
            reason,
        };
        let mut packed = self.clone();
        let mut fmus: Vec<(String, PathBuf)> = Vec::new();
        for c in &mut packed.components {
            let file = Path::new(&c.source)
                .file_name()
                .and_then(|f| f.to_str())
                .ok_or_else(|| {
                    archive_error(format!(
                        "component `{}`: source `{}` has no file name",
                        c.name, c.source
                    ))
                })?
                .to_owned();
            let entry = format!("resources/{file}");
            let from = fmu_dir.join(&c.source);
            match fmus.iter().find(|(e, _)| *e == entry) {
                Some((_, p)) if *p != from => {
                    return Err(archive_error(format!(
                        "two different FMUs would both be stored as {entry}"
                    )))
                }
                Some(_) => {}
                None => fmus.push((entry.clone(), from)),
            }
            c.source = entry;
        }
        fmus.sort();
        let file = std::fs::File::create(path).map_err(io("create", path))?;
        let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
        let options = |method| {
            zip::write::SimpleFileOptions::default()
                .compression_method(method)
                .last_modified_time(zip::DateTime::default())
                .unix_permissions(0o644)
        };
        let zip_err = |e: zip::result::ZipError| archive_error(e.to_string());
        zip.start_file(SSD_FILE, options(zip::CompressionMethod::Deflated))
            .map_err(zip_err)?;
        zip.write_all(packed.to_ssd_xml().as_bytes())
            .map_err(io("write", path))?;
        for (entry, from) in &fmus {
            let bytes = std::fs::read(from).map_err(io("read", from))?;
            zip.start_file(entry.as_str(), options(zip::CompressionMethod::Stored))
                .map_err(zip_err)?;
            zip.write_all(&bytes).map_err(io("write", path))?;
        }
        zip.finish().map_err(zip_err)?;
        Ok(())
    }

    /// Unpacks an `.ssp` archive into a private temporary folder and reads its
    /// `SystemStructure.ssd`; the FMUs are then found relative to [`SspFile::dir`]. Entries
    /// that would leave the folder (`..`, absolute paths), links, and archives over
    /// [`MAX_SSP_UNPACKED_BYTES`] are refused.
    pub fn from_ssp_file(path: &Path) -> Result<SspFile, CosimError> {
        let archive_error = |reason: String| CosimError::Archive {
            archive: path.to_owned(),
            reason,
        };
        // The importer's unpacking, with every check it makes for a `.fmu`.
        let limits = fmi_import::Limits {
            max_unpacked_bytes: MAX_SSP_UNPACKED_BYTES,
            ..fmi_import::Limits::default()
        };
        let dir =
            fmi_import::unpack_archive(path, &limits, "exofmu-ssp-").map_err(|e| match e {
                fmi_import::Fmi2Error::Io {
                    action,
                    path,
                    source,
                } => CosimError::Io {
                    action,
                    path,
                    source,
                },
                other => archive_error(other.to_string()),
            })?;
        let ssd = dir.path().join(SSD_FILE);
        if !ssd.is_file() {
            return Err(archive_error(format!(
                "no {SSD_FILE} at the archive's root"
            )));
        }
        let text = std::fs::read_to_string(&ssd).map_err(|source| CosimError::Io {
            action: "read",
            path: ssd.clone(),
            source,
        })?;
        let spec = Self::from_ssd(&text, &format!("{}!/{SSD_FILE}", path.display()))?;
        Ok(SspFile { spec, dir })
    }
}

/// An unpacked `.ssp`: its system and the temporary folder holding `SystemStructure.ssd` and
/// `resources/` (deleted on drop).
#[derive(Debug)]
pub struct SspFile {
    /// The system read from the archive's `SystemStructure.ssd`.
    pub spec: SystemSpec,
    dir: tempfile::TempDir,
}

impl SspFile {
    /// The folder the component sources are relative to (pass it to [`crate::master::run`]).
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }
}
