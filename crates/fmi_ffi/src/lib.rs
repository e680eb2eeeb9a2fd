//! The C types of FMI 2.0 and FMI 3.0, written by hand from the standards' headers: one module per
//! version, no logic.
//!
//! The export layer (`fmi_export`) and the importer (`fmi_import`) both build on these types, so
//! both sides of the ABI share one definition. Names follow the standard's C names.
//!
//! Each module also carries `FUNCTION_NAMES`, the one table of that version's C function names
//! with the interface each belongs to; the exporter, the importer and the stress tests read it
//! instead of spelling the names again.
//!
//! [`c_string::copy`] is the one copy of a C string that crosses the ABI (the host's in the
//! exporter, the FMU's in the importer).
//!
//! [`xml::escape`] is the one XML escaper of the files written about FMUs (the exporter's model
//! description, the master's SSD and OSP files): a few lines of text logic, here because this is
//! the only crate below both writers.

pub mod c_string;
pub mod fmi2;
pub mod fmi3;
pub mod xml;

/// The interface of the standard a C function belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// Needed by every interface (instantiation of FMI 2.0, modes, get/set, FMU states, ...).
    Common,
    /// Co-Simulation only.
    CoSimulation,
    /// Model Exchange only.
    ModelExchange,
    /// Scheduled Execution only (FMI 3.0).
    ScheduledExecution,
}

/// One C function of a version's API: its exported symbol name and its interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FunctionName {
    /// The symbol, e.g. `fmi3DoStep`.
    pub name: &'static str,
    /// The interface it belongs to.
    pub interface: Interface,
}

impl FunctionName {
    /// A table row.
    pub const fn new(name: &'static str, interface: Interface) -> Self {
        Self { name, interface }
    }
}

/// The names of `table` that belong to `interface`, in table order.
pub fn names_of(
    table: &'static [FunctionName],
    interface: Interface,
) -> impl Iterator<Item = &'static str> {
    table
        .iter()
        .filter(move |f| f.interface == interface)
        .map(|f| f.name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// The tables are written by hand: a duplicate or a wrong prefix would go unnoticed by the
    /// compiler.
    #[test]
    fn tables_have_unique_prefixed_names() {
        for (table, prefix) in [
            (&fmi2::FUNCTION_NAMES[..], "fmi2"),
            (&fmi3::FUNCTION_NAMES[..], "fmi3"),
        ] {
            let mut seen = HashSet::new();
            for f in table {
                assert!(
                    f.name.starts_with(prefix),
                    "{} lacks prefix {prefix}",
                    f.name
                );
                assert!(seen.insert(f.name), "{} listed twice", f.name);
            }
        }
        assert_eq!(
            names_of(&fmi3::FUNCTION_NAMES, Interface::CoSimulation).count(),
            4
        );
        assert_eq!(
            names_of(&fmi2::FUNCTION_NAMES, Interface::ModelExchange).count(),
            10
        );
    }

    /// The FMI 3.0 spellings that differ from FMI 2.0 (`FMUState`, `Deserialize`, ...) are the
    /// easy ones to get wrong by analogy.
    #[test]
    fn fmi3_spellings_follow_the_header() {
        assert_eq!(fmi3::FUNCTION_NAMES.len(), 75);
        let names: HashSet<_> = fmi3::FUNCTION_NAMES.iter().map(|f| f.name).collect();
        for n in [
            "fmi3DeserializeFMUState",
            "fmi3GetFMUState",
            "fmi3GetContinuousStateDerivatives",
            "fmi3InstantiateCoSimulation",
        ] {
            assert!(names.contains(n), "{n} missing");
        }
    }
}
