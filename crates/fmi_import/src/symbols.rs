//! Binding an FMU binary's C functions, for both FMI versions and for `fmi_stress`'s raw
//! driver: [`function_table!`](crate::function_table) declares a struct of typed function
//! pointers with the symbol name of each, and [`Library::open`] loads a binary, checks that
//! every required symbol is there (naming all that are missing) and binds the table.

#![allow(unsafe_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr::NonNull;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use fmi_ffi::{names_of, FunctionName, Interface};

use crate::error::{Fmi2Error, Result};
use crate::logger::LogSink;

/// Declares a struct of C function pointers, `field: Type = "symbol",` one per line, with
/// `NAMES` (the symbols in binding order) and `resolve(&libloading::Library)`, which looks up
/// every symbol and returns the names of all that are missing. The caller depends on
/// `libloading`, and allows `unsafe_code` where it expands the table (the lookups are `unsafe`).
#[doc(hidden)]
#[macro_export]
macro_rules! function_table {
    (
        $(#[$meta:meta])*
        $vis:vis struct $table:ident {
            $($field:ident: $ty:ty = $name:literal,)*
        }
    ) => {
        $(#[$meta])*
        $vis struct $table {
            $($vis $field: $ty,)*
        }

        impl $table {
            /// The symbols, in binding order.
            #[allow(dead_code)]
            $vis const NAMES: [&'static str; [$($name),*].len()] = [$($name,)*];

            /// Resolves every function; the error lists all that are missing.
            fn resolve(
                library: &libloading::Library,
            ) -> ::std::result::Result<Self, Vec<&'static str>> {
                let mut missing = Vec::new();
                $(
                    // SAFETY: the symbol is looked up with the C type that the FMI headers
                    // (fmi2FunctionTypes.h, fmi3FunctionTypes.h) give it; the copied pointer is
                    // kept next to the `libloading::Library` that keeps the code mapped.
                    let $field = match unsafe { library.get::<$ty>($name.as_bytes()) } {
                        Ok(symbol) => Some(*symbol),
                        Err(_) => {
                            missing.push($name);
                            None
                        }
                    };
                )*
                $(let Some($field) = $field else { return Err(missing) };)*
                Ok(Self { $($field,)* })
            }
        }
    };
}

/// A loaded FMU binary, its bound function table `F` (FMI 2.0 or 3.0) and the folder it was
/// unpacked to.
///
/// Field order is drop order: the function pointers, then the library is unloaded, then the
/// folder is deleted.
pub(crate) struct Library<F> {
    pub(crate) functions: F,
    /// Set once any call returned `fmi2Fatal`/`fmi3Fatal`: no function is called again.
    fatal: AtomicBool,
    /// Set while an instance exists (for `canBeInstantiatedOnlyOncePerProcess`).
    pub(crate) instantiated: AtomicBool,
    path: PathBuf,
    _library: libloading::Library,
    _folder: Option<tempfile::TempDir>,
}

impl<F> std::fmt::Debug for Library<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Library")
            .field("path", &self.path)
            .field("fatal", &self.is_fatal())
            .finish_non_exhaustive()
    }
}

impl<F> Library<F> {
    /// Loads the binary `path` (`dlopen` with `RTLD_LAZY | RTLD_LOCAL`, libloading's default),
    /// checks that it exports every symbol of `required` and binds the table with `resolve`;
    /// the error lists every missing symbol of `required`. `folder` is deleted after the
    /// library is unloaded.
    pub(crate) fn open(
        path: &Path,
        folder: Option<tempfile::TempDir>,
        required: impl Iterator<Item = &'static str>,
        resolve: impl FnOnce(&libloading::Library) -> std::result::Result<F, Vec<&'static str>>,
    ) -> Result<Self> {
        // SAFETY: loading runs the binary's initialisers: the FMU is trusted to that extent, as
        // by every importer. RTLD_LOCAL keeps its symbols out of the global namespace.
        let library =
            unsafe { libloading::Library::new(path) }.map_err(|source| Fmi2Error::LoadLibrary {
                path: path.to_owned(),
                source,
            })?;
        let missing: Vec<&'static str> = required
            // SAFETY: only the presence of the symbol is tested; the pointer is not used.
            .filter(|name| unsafe { library.get::<*const c_void>(name.as_bytes()) }.is_err())
            .collect();
        let functions = match resolve(&library) {
            Ok(functions) if missing.is_empty() => functions,
            _ => {
                return Err(Fmi2Error::MissingSymbols {
                    library: path.to_owned(),
                    missing,
                })
            }
        };
        Ok(Self {
            functions,
            fatal: AtomicBool::new(false),
            instantiated: AtomicBool::new(false),
            path: path.to_owned(),
            _library: library,
            _folder: folder,
        })
    }

    /// [`Library::open`] for an FMU binary of the version whose function names are `table`
    /// (`fmi_ffi`'s): every common and Co-Simulation function of it is required.
    pub(crate) fn open_co_simulation(
        path: &Path,
        folder: Option<tempfile::TempDir>,
        table: &'static [FunctionName],
        resolve: impl FnOnce(&libloading::Library) -> std::result::Result<F, Vec<&'static str>>,
    ) -> Result<Self> {
        let required =
            names_of(table, Interface::Common).chain(names_of(table, Interface::CoSimulation));
        Self::open(path, folder, required, resolve)
    }

    /// The static string that the table's function without arguments that `function` picks
    /// returns (`fmi2GetVersion`, `fmi2GetTypesPlatform`, `fmi3GetVersion`), copied; `None` for
    /// NULL.
    pub(crate) fn static_string(
        &self,
        function: impl FnOnce(&F) -> unsafe extern "C" fn() -> *const c_char,
    ) -> Option<String> {
        // SAFETY: no arguments; the FMU returns a static NUL-terminated string (NULL checked).
        unsafe { copy_fmu_string(function(&self.functions)()) }
    }

    /// The shared library's path.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    pub(crate) fn is_fatal(&self) -> bool {
        self.fatal.load(Ordering::Acquire)
    }

    pub(crate) fn set_fatal(&self) {
        self.fatal.store(true, Ordering::Release);
    }

    /// For `canBeInstantiatedOnlyOncePerProcess` (`once`): takes the `instantiated` flag,
    /// refused if taken.
    pub(crate) fn claim_once(&self, once: bool, model_identifier: &str) -> Result<()> {
        if once && self.instantiated.swap(true, Ordering::AcqRel) {
            return Err(Fmi2Error::InstantiatedOnlyOnce {
                model_identifier: model_identifier.to_owned(),
            });
        }
        Ok(())
    }

    /// Gives the flag back after a failed instantiation.
    pub(crate) fn release_once(&self, once: bool) {
        if once {
            self.instantiated.store(false, Ordering::Release);
        }
    }
}

pub(crate) use fmi_ffi::c_string::copy as copy_fmu_string;

/// A string argument of an instantiate call as C wants it; `what` names it in the error.
pub(crate) fn c_string(what: &'static str, value: &str) -> Result<CString> {
    CString::new(value).map_err(|_| Fmi2Error::NulInString {
        what,
        value: value.to_owned(),
    })
}

/// The three strings (instance name first) and the log sink of an instantiate call of either
/// version, before the FMU has answered.
pub(crate) struct PendingInstance {
    pub(crate) strings: [CString; 3],
    pub(crate) sink: Box<LogSink>,
}

impl PendingInstance {
    /// The strings checked for NUL bytes in order (`(what, value)`), then a new sink.
    pub(crate) fn new(strings: [(&'static str, &str); 3]) -> Result<Self> {
        let [a, b, c] = strings;
        let strings = [
            c_string(a.0, a.1)?,
            c_string(b.0, b.1)?,
            c_string(c.0, c.1)?,
        ];
        Ok(Self {
            strings,
            sink: LogSink::new(),
        })
    }

    /// The FMU's answer: a live handle with the instance's bookkeeping (the next id of `ids`),
    /// or, for NULL, the failure with the FMU's log.
    pub(crate) fn finish(
        self,
        handle: *mut c_void,
        ids: &AtomicU64,
    ) -> Result<(NonNull<c_void>, InstanceCore)> {
        match NonNull::new(handle) {
            Some(handle) => Ok((
                handle,
                InstanceCore {
                    id: ids.fetch_add(1, Ordering::Relaxed),
                    sink: self.sink,
                    strings: self.strings,
                },
            )),
            None => Err(Fmi2Error::InstantiationFailed {
                instance_name: self.strings[0].to_string_lossy().into_owned(),
                last_message: self.sink.message_since(0),
            }),
        }
    }
}

/// What a live raw instance of either version keeps besides the FMU's handle: the id an
/// `FmuState` is matched against, the sink the FMU logs into and the strings it may point to.
/// Dropped after the FMU instance is freed (a field after the handle's owner).
pub(crate) struct InstanceCore {
    id: u64,
    sink: Box<LogSink>,
    strings: [CString; 3],
}

impl InstanceCore {
    pub(crate) fn sink(&self) -> &LogSink {
        &self.sink
    }

    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    pub(crate) fn name(&self) -> &CStr {
        &self.strings[0]
    }
}
