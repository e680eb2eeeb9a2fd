//! [`Fmu3`]: an unpacked, parsed and loaded FMI 3.0 FMU, the factory of [`Instance3`]s.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::binding::{InstantiateArgs3, Library3, RawInstance3};
use super::{Instance3, ModelDescription3};
use crate::archive::{unpack, Limits, Unpacked};
use crate::error::{Fmi2Error, Result};
use crate::instance::InstanceOptions;

/// An FMI 3.0 FMU ready to instantiate (the library and the unpacked folder outlive every
/// instance through an `Arc`).
#[derive(Debug)]
pub struct Fmu3 {
    description: Arc<ModelDescription3>,
    library: Arc<Library3>,
    folder: PathBuf,
    resource_path: String,
}

/// The FMI 3.0 platform tuple of this machine (`binaries/<tuple>/`) and the library suffix.
/// Darwin has one folder per architecture in 3.0, not a universal binary.
pub(crate) fn platform_tuple() -> Result<(&'static str, &'static str)> {
    use std::env::consts::{ARCH, OS};
    match (OS, ARCH) {
        ("linux", "x86_64") => Ok(("x86_64-linux", "so")),
        ("linux", "aarch64") => Ok(("aarch64-linux", "so")),
        ("linux", "x86") => Ok(("x86-linux", "so")),
        ("windows", "x86_64") => Ok(("x86_64-windows", "dll")),
        ("windows", "x86") => Ok(("x86-windows", "dll")),
        ("macos", "x86_64") => Ok(("x86_64-darwin", "dylib")),
        ("macos", "aarch64") => Ok(("aarch64-darwin", "dylib")),
        (os, arch) => Err(Fmi2Error::UnsupportedPlatform { os, arch }),
    }
}

impl Fmu3 {
    /// Unpacks, parses and loads the FMI 3.0 `.fmu` at `path`.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let limits = Limits::default();
        let unpacked = unpack(path.as_ref(), &limits)?;
        Self::from_unpacked(unpacked, path.as_ref(), &limits)
    }

    pub(crate) fn from_unpacked(unpacked: Unpacked, path: &Path, limits: &Limits) -> Result<Self> {
        let folder = unpacked.dir.path().to_owned();
        let description = ModelDescription3::from_file_with_limit(
            &folder.join("modelDescription.xml"),
            limits.max_model_description_bytes,
        )
        .map_err(crate::description::in_file(
            &path.join("modelDescription.xml"),
        ))?;
        let (tuple, extension) = platform_tuple()?;
        let relative = format!(
            "binaries/{tuple}/{}.{extension}",
            description.co_simulation.model_identifier
        );
        let binary = folder.join(&relative);
        if !binary.is_file() {
            return Err(Fmi2Error::MissingBinary { expected: relative });
        }
        let library = Library3::load(&binary, Some(unpacked.dir))?;
        match library.static_string(|f| f.get_version) {
            Some(v) if v.starts_with("3.") => {}
            found => {
                return Err(Fmi2Error::BinaryMismatch {
                    function: "fmi3GetVersion",
                    found: found.unwrap_or_else(|| "NULL".to_owned()),
                    expected: "3.x",
                })
            }
        }
        // FMI 3.0 passes a native path ending in a separator, not a URI.
        let mut resource_path = folder.join("resources").to_string_lossy().into_owned();
        resource_path.push(std::path::MAIN_SEPARATOR);
        Ok(Self {
            description: Arc::new(description),
            library: Arc::new(library),
            folder,
            resource_path,
        })
    }

    /// The parsed model description.
    pub fn description(&self) -> &ModelDescription3 {
        &self.description
    }

    /// The folder the archive was unpacked to.
    pub fn unpacked_folder(&self) -> &Path {
        &self.folder
    }

    /// The shared library that was loaded.
    pub fn binary_path(&self) -> &Path {
        self.library.path()
    }

    /// The `resourcePath` passed to `fmi3InstantiateCoSimulation`.
    pub fn resource_path(&self) -> &str {
        &self.resource_path
    }

    /// `fmi3InstantiateCoSimulation`, invisible, without debug logging.
    pub fn instantiate(&self, instance_name: &str) -> Result<Instance3> {
        self.instantiate_with(instance_name, InstanceOptions::default())
    }

    /// `fmi3InstantiateCoSimulation` without event mode or early return; refused while another
    /// instance exists if the model declares `canBeInstantiatedOnlyOncePerProcess`.
    pub fn instantiate_with(
        &self,
        instance_name: &str,
        options: InstanceOptions,
    ) -> Result<Instance3> {
        if self.library.is_fatal() {
            return Err(Fmi2Error::FmuCorrupted {
                function: "fmi3InstantiateCoSimulation",
            });
        }
        let cs = &self.description.co_simulation;
        let once = cs.can_be_instantiated_only_once_per_process;
        self.library.claim_once(once, &cs.model_identifier)?;
        let raw = RawInstance3::instantiate(
            &self.library,
            &InstantiateArgs3 {
                name: instance_name,
                token: &self.description.instantiation_token,
                resource_path: &self.resource_path,
                visible: options.visible,
                logging_on: options.logging_on,
            },
        );
        match raw {
            Ok(raw) => Ok(Instance3::new(raw, Arc::clone(&self.description))),
            Err(e) => {
                self.library.release_once(once);
                Err(e)
            }
        }
    }
}
