//! [`Fmu`]: an unpacked, parsed and loaded FMU, the factory of instances.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::archive::{file_uri, platform_binary, unpack, Limits, Unpacked};
use crate::binding::{InstantiateArgs, Library, RawInstance};
use crate::description::ModelDescription;
use crate::error::{Fmi2Error, Result};
use crate::instance::{Instance, InstanceOptions, Instantiated};

/// An FMU ready to instantiate: unpacked into a private temporary folder, its
/// `modelDescription.xml` parsed and checked, its binary loaded with all 34 functions bound.
///
/// Instances share the loaded library through an `Arc`, so the library (and the folder, deleted
/// after the library is unloaded) outlive every instance, even if the `Fmu` is dropped first.
#[derive(Debug)]
pub struct Fmu {
    description: Arc<ModelDescription>,
    library: Arc<Library>,
    folder: PathBuf,
    resource_uri: String,
}

impl Fmu {
    /// Unpacks, parses and loads the `.fmu` at `path` with the default [`Limits`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        Self::from_file_with_limits(path, &Limits::default())
    }

    /// As [`Fmu::from_file`], with explicit unpacking limits.
    pub fn from_file_with_limits(path: impl AsRef<Path>, limits: &Limits) -> Result<Self> {
        let unpacked = unpack(path.as_ref(), limits)?;
        Self::from_unpacked(unpacked, path.as_ref(), limits)
    }

    /// Parses and loads an archive already unpacked from `path`.
    pub(crate) fn from_unpacked(unpacked: Unpacked, path: &Path, limits: &Limits) -> Result<Self> {
        let folder = unpacked.dir.path().to_owned();
        let description = ModelDescription::from_file_with_limit(
            &folder.join("modelDescription.xml"),
            limits.max_model_description_bytes,
        )
        .map_err(|e| {
            // Name the file inside the archive, not in the temporary folder.
            let file = path.join("modelDescription.xml");
            match e {
                Fmi2Error::MalformedXml { source, .. } => Fmi2Error::MalformedXml { file, source },
                Fmi2Error::ModelDescriptionTooLarge { size, limit, .. } => {
                    Fmi2Error::ModelDescriptionTooLarge { file, size, limit }
                }
                Fmi2Error::NotUtf8 { offset, .. } => Fmi2Error::NotUtf8 { file, offset },
                other => other,
            }
        })?;
        let (platform, extension) = platform_binary()?;
        let relative = format!(
            "binaries/{platform}/{}.{extension}",
            description.co_simulation.model_identifier
        );
        let binary = folder.join(&relative);
        if !binary.is_file() {
            return Err(Fmi2Error::MissingBinary { expected: relative });
        }
        let library = Library::load(&binary, Some(unpacked.dir))?;
        for (function, found, expected) in [
            (
                "fmi2GetVersion",
                library.static_string(|f| f.get_version),
                "2.0",
            ),
            (
                "fmi2GetTypesPlatform",
                library.static_string(|f| f.get_types_platform),
                "default",
            ),
        ] {
            if found.as_deref() != Some(expected) {
                return Err(Fmi2Error::BinaryMismatch {
                    function,
                    found: found.unwrap_or_else(|| "NULL".to_owned()),
                    expected,
                });
            }
        }
        Ok(Self {
            resource_uri: file_uri(&folder.join("resources")),
            description: Arc::new(description),
            library: Arc::new(library),
            folder,
        })
    }

    /// The parsed model description.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The value reference of the variable `name`.
    pub fn vr_by_name(&self, name: &str) -> Result<u32> {
        self.description.value_reference(name)
    }

    /// The folder the archive was unpacked to (deleted when the last instance and the `Fmu` are gone).
    pub fn unpacked_folder(&self) -> &Path {
        &self.folder
    }

    /// The shared library that was loaded.
    pub fn binary_path(&self) -> &Path {
        self.library.path()
    }

    /// The `file://` URI of the `resources` folder passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        &self.resource_uri
    }

    /// `fmi2Instantiate` as Co-Simulation, invisible, without debug logging.
    pub fn instantiate(&self, instance_name: &str) -> Result<Instance<Instantiated>> {
        self.instantiate_with(instance_name, InstanceOptions::default())
    }

    /// `fmi2Instantiate` as Co-Simulation with the GUID of the model description.
    ///
    /// Refused with [`Fmi2Error::InstantiatedOnlyOnce`] while another instance of this `Fmu`
    /// exists if the model declares `canBeInstantiatedOnlyOncePerProcess`.
    pub fn instantiate_with(
        &self,
        instance_name: &str,
        options: InstanceOptions,
    ) -> Result<Instance<Instantiated>> {
        if self.library.is_fatal() {
            return Err(Fmi2Error::FmuCorrupted {
                function: "fmi2Instantiate",
            });
        }
        let cs = &self.description.co_simulation;
        let once = cs.can_be_instantiated_only_once_per_process;
        self.library.claim_once(once, &cs.model_identifier)?;
        let raw = RawInstance::instantiate(
            &self.library,
            &InstantiateArgs {
                name: instance_name,
                guid: &self.description.guid,
                resource_uri: &self.resource_uri,
                visible: options.visible,
                logging_on: options.logging_on,
            },
        );
        match raw {
            Ok(raw) => Ok(Instance::new(raw, Arc::clone(&self.description))),
            Err(e) => {
                self.library.release_once(once);
                Err(e)
            }
        }
    }
}

/// An FMU of either version, as [`load`] found it.
#[derive(Debug)]
pub enum AnyFmu {
    /// `fmiVersion="2.0"`.
    Fmi2(Fmu),
    /// `fmiVersion="3.0"`.
    Fmi3(crate::fmi3::Fmu3),
}

/// Unpacks the `.fmu` at `path` once, reads its `fmiVersion` and loads it as FMI 2.0 or 3.0.
pub fn load(path: impl AsRef<Path>) -> Result<AnyFmu> {
    load_with_limits(path, &Limits::default())
}

/// As [`load`], with explicit unpacking limits.
pub fn load_with_limits(path: impl AsRef<Path>, limits: &Limits) -> Result<AnyFmu> {
    let path = path.as_ref();
    let unpacked = unpack(path, limits)?;
    let md = unpacked.dir.path().join("modelDescription.xml");
    let text = crate::description::read_limited(&md, limits.max_model_description_bytes)?;
    // Name the file inside the archive, not in the temporary folder.
    let version = crate::description::fmi_version(&text).map_err(crate::description::in_file(
        &path.join("modelDescription.xml"),
    ))?;
    match version.as_str() {
        "2.0" => Ok(AnyFmu::Fmi2(Fmu::from_unpacked(unpacked, path, limits)?)),
        v if v == "3.0" || v.starts_with("3.0.") => Ok(AnyFmu::Fmi3(
            crate::fmi3::Fmu3::from_unpacked(unpacked, path, limits)?,
        )),
        other => Err(Fmi2Error::UnsupportedFmiVersion {
            found: other.to_owned(),
        }),
    }
}
