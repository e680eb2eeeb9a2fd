//! A system of Co-Simulation FMUs ([`SystemSpec`]) and its files: the OSP system structure
//! (`OspSystemStructure.xml`, libcosim), the SSP system structure description
//! (`SystemStructure.ssd`) and the SSP archive (`.ssp`: a zip with `SystemStructure.ssd` at its
//! root and the FMUs under `resources/`).
//!
//! ```text
//! closed_loop(controller.fmu, plant.fmu, h, t_end) ─► SystemSpec ─┬─► to_osp_xml()  (libcosim)
//!                                                                 ├─► to_ssd_xml()  ◄─► from_ssd()
//!                                                                 └─► write_ssp()   ◄─► from_ssp_file()
//! ```
//!
//! Formats follow `shared/design/fmi.md` (§c and appendix B). The step size goes into the SSD as
//! the OSP annotation that libcosim's SSP parser reads (`<ssd:DefaultExperiment>` →
//! `<ssc:Annotation type="com.opensimulationplatform">` → `<osp:Algorithm>` →
//! `<osp:FixedStepAlgorithm baseStepSize=..>`), so `from_ssp_file` works there with or without
//! an explicit step size. Numbers are written in Rust's shortest round-trip form, so a spec
//! survives spec → SSD → spec exactly.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::CosimError;

/// The number of joints the closed loop connects.
const N_JOINTS: usize = exo_model::N_JOINTS;
/// Instance names used by [`closed_loop`].
pub const CONTROLLER: &str = "controller";
/// Instance name of the plant in [`closed_loop`].
pub const PLANT: &str = "plant";
/// The SSD's file name inside an `.ssp` archive (SSP standard).
pub const SSD_FILE: &str = "SystemStructure.ssd";
/// The OSP system structure's file name (libcosim looks for it in a directory).
pub const OSP_FILE: &str = "OspSystemStructure.xml";
/// Largest `.ssp` the reader unpacks (bytes, declared and inflated).
pub const MAX_SSP_UNPACKED_BYTES: u64 = 1 << 30;

/// The type of a start value or connection (the FMI 2 types the master can exchange).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ValueType {
    /// `Real` (f64).
    Real,
    /// `Integer` (i32; also Enumeration variables).
    Integer,
    /// `Boolean`.
    Boolean,
}

impl ValueType {
    /// The FMI / SSP element name (`Real`, `Integer`, `Boolean`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
        }
    }
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
}

impl Value {
    /// Its type.
    pub fn value_type(&self) -> ValueType {
        match self {
            Self::Real(_) => ValueType::Real,
            Self::Integer(_) => ValueType::Integer,
            Self::Boolean(_) => ValueType::Boolean,
        }
    }

    /// The `value` attribute text (shortest round-trip form for Reals).
    fn text(&self) -> String {
        match self {
            Self::Real(v) => v.to_string(),
            Self::Integer(v) => v.to_string(),
            Self::Boolean(v) => v.to_string(),
        }
    }
}

/// A start value of one variable of a component.
#[derive(Debug, Clone, PartialEq)]
pub struct StartValue {
    /// The variable's name in the FMU.
    pub variable: String,
    /// The value, set before initialization.
    pub value: Value,
}

/// One FMU instance of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name (unique in the system).
    pub name: String,
    /// The FMU file, relative to the system's directory (e.g. `exo_controller.fmu`).
    pub source: String,
    /// Start values, set in order in the Instantiated state.
    pub start_values: Vec<StartValue>,
}

/// One end of a connection: `component.variable`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Endpoint {
    /// Instance name.
    pub component: String,
    /// Variable name in that component's FMU.
    pub variable: String,
}

impl Endpoint {
    /// `component.variable`.
    pub fn new(component: &str, variable: &str) -> Self {
        Self {
            component: component.to_owned(),
            variable: variable.to_owned(),
        }
    }
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.component, self.variable)
    }
}

/// A connection: the output `from` feeds the input `to`.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    /// The output.
    pub from: Endpoint,
    /// The input.
    pub to: Endpoint,
    /// The type of both ends.
    pub value_type: ValueType,
}

impl std::fmt::Display for Connection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} -> {}", self.from, self.to)
    }
}

/// The SSD component type of an FMU. SSP 1.0 makes it the default, but OMSimulator's importer
/// drops components without it (silently, simulating an empty system), so it is written out.
pub const FMU_COMPONENT_TYPE: &str = "application/x-fmu-sharedlibrary";

/// The namespace of OMSimulator's SSD annotations (`oms:`), as its own export writes it.
const OMS_NAMESPACE: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// A fixed-step system of Co-Simulation FMUs.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSpec {
    /// The system's name (SSD `name` of the description and of its system).
    pub name: String,
    /// The FMU instances.
    pub components: Vec<Component>,
    /// The connections, output → input.
    pub connections: Vec<Connection>,
    /// Communication step h (s).
    pub step_s: f64,
    /// Start time (s).
    pub start_s: f64,
    /// Stop time (s).
    pub stop_s: f64,
}

/// Controller + plant in a loop: `controller.tau[i] → plant.tau[i]`, `plant.q[i] →
/// controller.q[i]`, `plant.qd[i] → controller.qd[i]`, the controller on its internal reference
/// (`use_internal_reference = true`, so no reference source is needed). Both FMUs keep their
/// other defaults, which are scenario 4.1's.
pub fn closed_loop(controller_fmu: &str, plant_fmu: &str, step_s: f64, stop_s: f64) -> SystemSpec {
    let mut connections = Vec::with_capacity(3 * N_JOINTS);
    let joint = |base: &str, i: usize| format!("{base}[{}]", i + 1);
    for i in 0..N_JOINTS {
        connections.push(Connection {
            from: Endpoint::new(CONTROLLER, &joint("tau", i)),
            to: Endpoint::new(PLANT, &joint("tau", i)),
            value_type: ValueType::Real,
        });
    }
    for base in ["q", "qd"] {
        for i in 0..N_JOINTS {
            connections.push(Connection {
                from: Endpoint::new(PLANT, &joint(base, i)),
                to: Endpoint::new(CONTROLLER, &joint(base, i)),
                value_type: ValueType::Real,
            });
        }
    }
    SystemSpec {
        name: "exo_closed_loop".to_owned(),
        components: vec![
            Component {
                name: CONTROLLER.to_owned(),
                source: controller_fmu.to_owned(),
                start_values: vec![StartValue {
                    variable: "use_internal_reference".to_owned(),
                    value: Value::Boolean(true),
                }],
            },
            Component {
                name: PLANT.to_owned(),
                source: plant_fmu.to_owned(),
                start_values: Vec::new(),
            },
        ],
        connections,
        step_s,
        start_s: 0.0,
        stop_s,
    }
}

/// A file-system error on `path` while doing `action`, for `map_err`.
fn io(action: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> CosimError {
    let path = path.to_owned();
    move |source| CosimError::Io {
        action,
        path,
        source,
    }
}

impl SystemSpec {
    /// The component with this instance name.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// Checks what can be checked without the FMUs: unique component names, connections and
    /// start values naming existing components, each input fed once, a usable time grid.
    /// (Variables, causalities and types are checked against the FMUs by [`crate::master`].)
    pub fn validate(&self) -> Result<(), CosimError> {
        for (i, c) in self.components.iter().enumerate() {
            if self.components[..i].iter().any(|d| d.name == c.name) {
                return Err(CosimError::DuplicateComponent {
                    name: c.name.clone(),
                });
            }
        }
        for (i, c) in self.connections.iter().enumerate() {
            for end in [&c.from, &c.to] {
                if self.component(&end.component).is_none() {
                    return Err(CosimError::UnknownComponent {
                        context: format!("connection {c}"),
                        component: end.component.clone(),
                    });
                }
            }
            if let Some(first) = self.connections[..i].iter().find(|d| d.to == c.to) {
                return Err(CosimError::InputConnectedTwice {
                    input: c.to.to_string(),
                    first: first.to_string(),
                    second: c.to_string(),
                });
            }
        }
        self.grid_steps().map(|_| ())
    }

    /// The number of steps N with `start + N·h = stop` (N rounded; refused unless the stop
    /// time lies on the grid to 1e-9 of a step).
    pub fn grid_steps(&self) -> Result<u64, CosimError> {
        let bad = |reason: String| Err(CosimError::InvalidExperiment { reason });
        if !(self.step_s.is_finite() && self.step_s > 0.0) {
            return bad(format!("step size {} s is not positive", self.step_s));
        }
        if !(self.start_s.is_finite() && self.stop_s.is_finite() && self.stop_s >= self.start_s) {
            return bad(format!(
                "stop time {} s is before start time {} s",
                self.stop_s, self.start_s
            ));
        }
        let n = ((self.stop_s - self.start_s) / self.step_s).round();
        if ((self.start_s + n * self.step_s) - self.stop_s).abs() > 1e-9 * self.step_s {
            return bad(format!(
                "stop time {} s is not start {} s + a whole number of steps of {} s",
                self.stop_s, self.start_s, self.step_s
            ));
        }
        Ok(n as u64)
    }
}

mod osp;
mod raw;
mod ssd;
mod ssp;

pub use ssp::SspFile;

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use std::io::Write as _;

    use super::*;

    #[test]
    fn closed_loop_round_trips_through_the_ssd() {
        let spec = closed_loop("exo_controller.fmu", "exo_plant_paper.fmu", 1.25e-4, 1.0);
        spec.validate().unwrap();
        let back = SystemSpec::from_ssd(&spec.to_ssd_xml(), "test").unwrap();
        assert_eq!(spec, back);
    }

    #[test]
    fn every_value_type_and_awkward_names_round_trip() {
        let mut spec = closed_loop("a&b.fmu", "p<l>ant \"x\" 'y'.fmu", 0.1, 2.5);
        spec.name = "it's <a> \"loop\" & more".into();
        spec.start_s = 0.5;
        spec.components[1].start_values = vec![
            StartValue {
                variable: "q0[1]".into(),
                value: Value::Real(0.1 + 0.2),
            },
            StartValue {
                variable: "n".into(),
                value: Value::Integer(-7),
            },
            StartValue {
                variable: "flag".into(),
                value: Value::Boolean(false),
            },
            StartValue {
                variable: "tiny".into(),
                value: Value::Real(-1e-300),
            },
        ];
        spec.connections.push(Connection {
            from: Endpoint::new(PLANT, "mode"),
            to: Endpoint::new(CONTROLLER, "observer_kind"),
            value_type: ValueType::Integer,
        });
        let back = SystemSpec::from_ssd(&spec.to_ssd_xml(), "test").unwrap();
        assert_eq!(spec, back);
    }

    #[test]
    fn the_osp_file_has_the_schema_form() {
        let osp = closed_loop("c.fmu", "p.fmu", 1.25e-4, 1.0).to_osp_xml();
        assert!(osp.contains(r#"version="0.1""#), "{osp}");
        assert!(
            osp.contains("<BaseStepSize>0.000125</BaseStepSize>"),
            "{osp}"
        );
        assert!(osp.contains(r#"<InitialValue variable="use_internal_reference"><Boolean value="true"/></InitialValue>"#), "{osp}");
        assert!(osp.contains(r#"<VariableConnection><Variable simulator="controller" name="tau[1]"/><Variable simulator="plant" name="tau[1]"/></VariableConnection>"#), "{osp}");
        assert_eq!(osp.matches("<VariableConnection>").count(), 15);
    }

    #[test]
    fn the_ssd_names_the_component_type_and_carries_the_step_for_omsimulator() {
        let ssd = closed_loop("c.fmu", "p.fmu", 1.25e-4, 1.0).to_ssd_xml();
        for name in ["controller", "plant"] {
            let tag =
                format!(r#"<ssd:Component name="{name}" type="application/x-fmu-sharedlibrary""#);
            assert!(ssd.contains(&tag), "{ssd}");
        }
        // OMSimulator's step (its own export's form) and the OSP one, both h.
        assert!(
            ssd.contains(r#"<oms:FixedStepMaster description="oms-ma" stepSize="0.000125"/>"#),
            "{ssd}"
        );
        assert!(ssd.contains(r#"baseStepSize="0.000125""#), "{ssd}");
        assert!(ssd.contains(r#"xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd""#));
        // SSP's default (no type) still reads; another type is refused by name.
        let untyped = ssd.replace(r#" type="application/x-fmu-sharedlibrary""#, "");
        assert_eq!(
            SystemSpec::from_ssd(&untyped, "x.ssd")
                .unwrap()
                .components
                .len(),
            2
        );
        let e = err(&ssd.replacen(
            r#"type="application/x-fmu-sharedlibrary""#,
            r#"type="application/x-ssp-package""#,
            1,
        ));
        assert!(
            e.contains("`application/x-ssp-package` of component `controller`: only `application/x-fmu-sharedlibrary`"),
            "{e}"
        );
    }

    fn err(ssd: &str) -> String {
        SystemSpec::from_ssd(ssd, "x.ssd").unwrap_err().to_string()
    }

    #[test]
    fn reader_errors_name_the_element_and_attribute() {
        let good = closed_loop("c.fmu", "p.fmu", 0.1, 1.0).to_ssd_xml();
        let e = err(&good.replace(r#"endElement="plant""#, r#"endElement="plnat""#));
        assert!(e.contains("no component `plnat`"), "{e}");
        let e = err(&good.replace(r#"stopTime="1""#, r#"stopTime="soon""#));
        assert!(
            e.contains("ssd:DefaultExperiment> attribute `stopTime`"),
            "{e}"
        );
        let e = err(&good.replace(r#"baseStepSize="0.1""#, ""));
        assert!(e.contains("attribute `baseStepSize`: missing"), "{e}");
        let e = err(&good.replace(r#"endConnector="q[2]""#, r#"endConnector="q[9]""#));
        assert!(
            e.contains("controller.q[9]` is not a declared ssd:Connector"),
            "{e}"
        );
        let e = err(&good.replace(
            r#"<ssv:Boolean value="true"/>"#,
            r#"<ssv:Boolean value="yes"/>"#,
        ));
        assert!(e.contains("`yes` is not true/false"), "{e}");
        let e = err(&good.replace(r#"stopTime="1""#, r#"stopTime="1.05""#));
        assert!(e.contains("not start 0 s + a whole number of steps"), "{e}");
        let e = err("<not-xml");
        assert!(e.contains("x.ssd"), "{e}");
    }

    #[test]
    fn validate_refuses_duplicates_and_double_inputs() {
        let mut spec = closed_loop("c.fmu", "p.fmu", 0.1, 1.0);
        spec.components.push(spec.components[0].clone());
        assert!(matches!(
            spec.validate(),
            Err(CosimError::DuplicateComponent { .. })
        ));
        let mut spec = closed_loop("c.fmu", "p.fmu", 0.1, 1.0);
        let mut c = spec.connections[0].clone();
        c.from = Endpoint::new(PLANT, "q[1]");
        spec.connections.push(c);
        let e = spec.validate().unwrap_err().to_string();
        assert!(
            e.contains("input `plant.tau[1]` is fed by two connections"),
            "{e}"
        );
    }

    #[test]
    fn ssp_archive_round_trips_and_refuses_escaping_entries() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("c.fmu"), b"controller bytes").unwrap();
        std::fs::write(dir.path().join("p.fmu"), b"plant bytes").unwrap();
        let spec = closed_loop("c.fmu", "p.fmu", 0.1, 1.0);
        let ssp = dir.path().join("loop.ssp");
        spec.write_ssp(dir.path(), &ssp).unwrap();
        let first = std::fs::read(&ssp).unwrap();
        spec.write_ssp(dir.path(), &ssp).unwrap();
        assert_eq!(first, std::fs::read(&ssp).unwrap(), "deterministic archive");
        let loaded = SystemSpec::from_ssp_file(&ssp).unwrap();
        assert_eq!(loaded.spec.components[0].source, "resources/c.fmu");
        assert_eq!(
            std::fs::read(loaded.dir().join("resources/p.fmu")).unwrap(),
            b"plant bytes"
        );
        let mut expected = spec.clone();
        for c in &mut expected.components {
            c.source = format!("resources/{}", c.source);
        }
        assert_eq!(loaded.spec, expected);

        let evil = dir.path().join("evil.ssp");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&evil).unwrap());
        zip.start_file("../outside.txt", zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(b"x").unwrap();
        zip.finish().unwrap();
        let e = SystemSpec::from_ssp_file(&evil).unwrap_err().to_string();
        assert!(e.contains("escapes the extraction folder"), "{e}");
    }
}
