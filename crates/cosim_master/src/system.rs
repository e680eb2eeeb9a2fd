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

use std::fmt::Write as _;
use std::io::Write as _;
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

/// XML text with `& < > " '` escaped (for attributes and text alike).
fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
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

    /// `OspSystemStructure.xml` (version 0.1, `<Connections><VariableConnection>`, FMU paths
    /// relative to the file), as libcosim's `from_osp_config_file` reads it. OSP 0.1 has no stop
    /// time: the host chooses where to stop.
    pub fn to_osp_xml(&self) -> String {
        let mut x = String::new();
        let h = self.step_s;
        // Writing to a String cannot fail.
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            x,
            r#"<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">"#
        );
        let _ = writeln!(x, "  <StartTime>{}</StartTime>", self.start_s);
        let _ = writeln!(x, "  <BaseStepSize>{h}</BaseStepSize>");
        let _ = writeln!(x, "  <Algorithm>fixedStep</Algorithm>");
        let _ = writeln!(x, "  <Simulators>");
        for c in &self.components {
            let head = format!(
                r#"    <Simulator name="{}" source="{}" stepSize="{h}""#,
                esc(&c.name),
                esc(&c.source)
            );
            if c.start_values.is_empty() {
                let _ = writeln!(x, "{head}/>");
                continue;
            }
            let _ = writeln!(x, "{head}>");
            let _ = writeln!(x, "      <InitialValues>");
            for s in &c.start_values {
                let _ = writeln!(
                    x,
                    r#"        <InitialValue variable="{}"><{ty} value="{}"/></InitialValue>"#,
                    esc(&s.variable),
                    esc(&s.value.text()),
                    ty = s.value.value_type().name()
                );
            }
            let _ = writeln!(x, "      </InitialValues>");
            let _ = writeln!(x, "    </Simulator>");
        }
        let _ = writeln!(x, "  </Simulators>");
        let _ = writeln!(x, "  <Connections>");
        for c in &self.connections {
            let _ = writeln!(
                x,
                r#"    <VariableConnection><Variable simulator="{}" name="{}"/><Variable simulator="{}" name="{}"/></VariableConnection>"#,
                esc(&c.from.component),
                esc(&c.from.variable),
                esc(&c.to.component),
                esc(&c.to.variable)
            );
        }
        let _ = writeln!(x, "  </Connections>");
        let _ = writeln!(x, "</OspSystemStructure>");
        x
    }

    /// `SystemStructure.ssd` (SSP 1.0, fmi.md appendix B): components with their connectors
    /// (kind and type from the connections) and start values as an inline `ssv:ParameterSet`,
    /// the connections, and `<ssd:DefaultExperiment>` with start/stop time and the OSP
    /// fixed-step annotation carrying the step size.
    pub fn to_ssd_xml(&self) -> String {
        let mut x = String::new();
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            x,
            r#"<ssd:SystemStructureDescription name="{}" version="1.0""#,
            esc(&self.name)
        );
        let _ = writeln!(
            x,
            r#"    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription""#
        );
        let _ = writeln!(
            x,
            r#"    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon""#
        );
        let _ = writeln!(
            x,
            r#"    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues""#
        );
        let _ = writeln!(
            x,
            r#"    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations""#
        );
        let _ = writeln!(x, r#"    xmlns:oms="{OMS_NAMESPACE}">"#);
        let _ = writeln!(x, r#"  <ssd:System name="{}">"#, esc(&self.name));
        let _ = writeln!(x, "    <ssd:Elements>");
        for c in &self.components {
            let _ = writeln!(
                x,
                r#"      <ssd:Component name="{}" type="{FMU_COMPONENT_TYPE}" source="{}">"#,
                esc(&c.name),
                esc(&c.source)
            );
            // Connectors: every connected variable once, outputs and inputs in connection order.
            let mut connectors: Vec<(&str, &str, ValueType)> = Vec::new();
            for conn in &self.connections {
                for (end, kind) in [(&conn.from, "output"), (&conn.to, "input")] {
                    if end.component == c.name
                        && !connectors.iter().any(|(n, _, _)| *n == end.variable)
                    {
                        connectors.push((&end.variable, kind, conn.value_type));
                    }
                }
            }
            if !connectors.is_empty() {
                let _ = writeln!(x, "        <ssd:Connectors>");
                for (name, kind, ty) in connectors {
                    let _ = writeln!(
                        x,
                        r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{}/></ssd:Connector>"#,
                        esc(name),
                        ty.name()
                    );
                }
                let _ = writeln!(x, "        </ssd:Connectors>");
            }
            if !c.start_values.is_empty() {
                let _ = writeln!(
                    x,
                    "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>"
                );
                let _ = writeln!(
                    x,
                    r#"          <ssv:ParameterSet version="1.0" name="initialValues"><ssv:Parameters>"#
                );
                for s in &c.start_values {
                    let _ = writeln!(
                        x,
                        r#"            <ssv:Parameter name="{}"><ssv:{ty} value="{}"/></ssv:Parameter>"#,
                        esc(&s.variable),
                        esc(&s.value.text()),
                        ty = s.value.value_type().name()
                    );
                }
                let _ = writeln!(x, "          </ssv:Parameters></ssv:ParameterSet>");
                let _ = writeln!(
                    x,
                    "        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
                );
            }
            let _ = writeln!(x, "      </ssd:Component>");
        }
        let _ = writeln!(x, "    </ssd:Elements>");
        if !self.connections.is_empty() {
            let _ = writeln!(x, "    <ssd:Connections>");
            for c in &self.connections {
                let _ = writeln!(
                    x,
                    r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                    esc(&c.from.component),
                    esc(&c.from.variable),
                    esc(&c.to.component),
                    esc(&c.to.variable)
                );
            }
            let _ = writeln!(x, "    </ssd:Connections>");
        }
        // The step again in the form OMSimulator writes and reads (its SSD export: the system's
        // org.openmodelica annotation); without it OMSimulator steps at its default 1e-3 s.
        let _ = writeln!(
            x,
            r#"    <ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation><oms:FixedStepMaster description="oms-ma" stepSize="{}"/></oms:SimulationInformation></oms:Annotations></ssc:Annotation></ssd:Annotations>"#,
            self.step_s
        );
        let _ = writeln!(x, "  </ssd:System>");
        let _ = writeln!(
            x,
            r#"  <ssd:DefaultExperiment startTime="{}" stopTime="{}">"#,
            self.start_s, self.stop_s
        );
        let _ = writeln!(
            x,
            r#"    <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{}"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>"#,
            self.step_s
        );
        let _ = writeln!(x, "  </ssd:DefaultExperiment>");
        let _ = writeln!(x, "</ssd:SystemStructureDescription>");
        x
    }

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

    /// Reads a `SystemStructure.ssd` (the text): one system of FMU components, inline
    /// parameter sets, connections and the default experiment. `file` names it in errors.
    ///
    /// Prefixes are matched as written by [`SystemSpec::to_ssd_xml`] and libcosim's examples
    /// (`ssd:`, `ssc:`, `ssv:`, `osp:`), or without a prefix.
    pub fn from_ssd(text: &str, file: &str) -> Result<Self, CosimError> {
        let malformed =
            |element: &str, attribute: Option<&str>, reason: String| CosimError::MalformedSystem {
                file: file.to_owned(),
                element: element.to_owned(),
                attribute: attribute.map(str::to_owned),
                reason,
            };
        let raw: raw::Ssd = quick_xml::de::from_str(text)
            .map_err(|e| malformed("ssd:SystemStructureDescription", None, e.to_string()))?;
        let required = |v: Option<String>, element: &str, attribute: &str| {
            v.ok_or_else(|| malformed(element, Some(attribute), "missing".into()))
        };
        let number =
            |v: Option<String>, element: &str, attribute: &str| -> Result<f64, CosimError> {
                let text = required(v, element, attribute)?;
                text.trim()
                    .parse::<f64>()
                    .map_err(|e| malformed(element, Some(attribute), format!("`{text}`: {e}")))
            };
        let system = raw
            .system
            .ok_or_else(|| malformed("ssd:System", None, "missing".into()))?;
        let name = raw.name.or(system.name).ok_or_else(|| {
            malformed(
                "ssd:SystemStructureDescription",
                Some("name"),
                "missing".into(),
            )
        })?;

        let mut components = Vec::new();
        let mut connector_types: Vec<(String, String, ValueType)> = Vec::new();
        for c in system.elements.map(|e| e.components).unwrap_or_default() {
            let cname = required(c.name, "ssd:Component", "name")?;
            let source = required(c.source, "ssd:Component", "source")?;
            // SSP 1.0's default type is an FMU; any other (a nested SSP, a model) is not run here.
            if let Some(ty) = c.component_type.filter(|t| t != FMU_COMPONENT_TYPE) {
                return Err(malformed(
                    "ssd:Component",
                    Some("type"),
                    format!("`{ty}` of component `{cname}`: only `{FMU_COMPONENT_TYPE}` (an FMU) can be run"),
                ));
            }
            for k in c.connectors.map(|k| k.connectors).unwrap_or_default() {
                let kname = required(k.name, "ssd:Connector", "name")?;
                let ty =
                    match (k.real, k.integer, k.boolean) {
                        (Some(_), None, None) => ValueType::Real,
                        (None, Some(_), None) => ValueType::Integer,
                        (None, None, Some(_)) => ValueType::Boolean,
                        _ => return Err(malformed(
                            &format!("ssd:Connector name=\"{kname}\""),
                            None,
                            "needs exactly one type element: ssc:Real, ssc:Integer or ssc:Boolean"
                                .into(),
                        )),
                    };
                connector_types.push((cname.clone(), kname, ty));
            }
            let mut start_values = Vec::new();
            for b in c.bindings.map(|b| b.bindings).unwrap_or_default() {
                if let Some(src) = b.source {
                    return Err(malformed(
                        "ssd:ParameterBinding",
                        Some("source"),
                        format!("external parameter file `{src}` of component `{cname}` is not supported (use inline ssd:ParameterValues)"),
                    ));
                }
                let Some(set) = b.values.and_then(|v| v.set) else {
                    continue;
                };
                for p in set.parameters.map(|p| p.parameters).unwrap_or_default() {
                    let pname = required(p.name, "ssv:Parameter", "name")?;
                    let pel = format!("ssv:Parameter name=\"{pname}\"");
                    let value = match (p.real, p.integer, p.boolean) {
                        (Some(v), None, None) => {
                            Value::Real(number(v.value, &format!("{pel}/ssv:Real"), "value")?)
                        }
                        (None, Some(v), None) => {
                            let t = required(v.value, &pel, "value")?;
                            Value::Integer(t.trim().parse().map_err(|e| {
                                malformed(
                                    &format!("{pel}/ssv:Integer"),
                                    Some("value"),
                                    format!("`{t}`: {e}"),
                                )
                            })?)
                        }
                        (None, None, Some(v)) => {
                            let t = required(v.value, &pel, "value")?;
                            Value::Boolean(match t.trim() {
                                "true" | "1" => true,
                                "false" | "0" => false,
                                other => {
                                    return Err(malformed(
                                        &format!("{pel}/ssv:Boolean"),
                                        Some("value"),
                                        format!("`{other}` is not true/false"),
                                    ))
                                }
                            })
                        }
                        _ => return Err(malformed(
                            &pel,
                            None,
                            "needs exactly one value element: ssv:Real, ssv:Integer or ssv:Boolean"
                                .into(),
                        )),
                    };
                    start_values.push(StartValue {
                        variable: pname,
                        value,
                    });
                }
            }
            components.push(Component {
                name: cname,
                source,
                start_values,
            });
        }

        let mut connections = Vec::new();
        for c in system
            .connections
            .map(|c| c.connections)
            .unwrap_or_default()
        {
            let end = |e: Option<String>,
                       k: Option<String>,
                       which: &str|
             -> Result<Endpoint, CosimError> {
                Ok(Endpoint {
                    component: required(e, "ssd:Connection", &format!("{which}Element"))?,
                    variable: required(k, "ssd:Connection", &format!("{which}Connector"))?,
                })
            };
            let from = end(c.start_element, c.start_connector, "start")?;
            let to = end(c.end_element, c.end_connector, "end")?;
            for e in [&from, &to] {
                if !components.iter().any(|k: &Component| k.name == e.component) {
                    return Err(CosimError::UnknownComponent {
                        context: format!("{file}: ssd:Connection {from} -> {to}"),
                        component: e.component.clone(),
                    });
                }
            }
            let type_of = |e: &Endpoint| {
                connector_types
                    .iter()
                    .find(|(c, k, _)| *c == e.component && *k == e.variable)
                    .map(|(_, _, t)| *t)
            };
            let (Some(a), Some(b)) = (type_of(&from), type_of(&to)) else {
                let missing = if type_of(&from).is_none() { &from } else { &to };
                return Err(malformed(
                    "ssd:Connection",
                    None,
                    format!("{from} -> {to}: `{missing}` is not a declared ssd:Connector of its component"),
                ));
            };
            if a != b {
                return Err(malformed(
                    "ssd:Connection",
                    None,
                    format!(
                        "{from} -> {to}: connector types differ ({} vs {})",
                        a.name(),
                        b.name()
                    ),
                ));
            }
            connections.push(Connection {
                from,
                to,
                value_type: a,
            });
        }

        let experiment = raw.default_experiment.ok_or_else(|| {
            malformed(
                "ssd:DefaultExperiment",
                None,
                "missing (it carries the stop time and step size)".into(),
            )
        })?;
        let start_s = match experiment.start_time {
            Some(t) => number(Some(t), "ssd:DefaultExperiment", "startTime")?,
            None => 0.0,
        };
        let stop_s = number(experiment.stop_time, "ssd:DefaultExperiment", "stopTime")?;
        let step = experiment
            .annotations
            .into_iter()
            .flat_map(|a| a.annotations)
            .filter(|a| a.kind.as_deref() == Some("com.opensimulationplatform"))
            .filter_map(|a| a.algorithm.and_then(|al| al.fixed_step))
            .next()
            .ok_or_else(|| {
                malformed(
                    "ssd:DefaultExperiment",
                    None,
                    "no step size: expected ssd:Annotations/ssc:Annotation[type=com.opensimulationplatform]/osp:Algorithm/osp:FixedStepAlgorithm".into(),
                )
            })?;
        let step_s = number(
            step.base_step_size,
            "osp:FixedStepAlgorithm",
            "baseStepSize",
        )?;
        let spec = SystemSpec {
            name,
            components,
            connections,
            step_s,
            start_s,
            stop_s,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// Reads `SystemStructure.ssd` from a file.
    pub fn from_ssd_file(path: &Path) -> Result<Self, CosimError> {
        let text = std::fs::read_to_string(path).map_err(|source| CosimError::Io {
            action: "read",
            path: path.to_owned(),
            source,
        })?;
        Self::from_ssd(&text, &path.display().to_string())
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

mod raw {
    //! What quick-xml deserializes: strings only, everything optional, unknown items ignored.
    use serde::de::IgnoredAny;

    use super::Deserialize;

    #[derive(Debug, Deserialize)]
    pub(super) struct Ssd {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssd:System", alias = "System")]
        pub system: Option<System>,
        #[serde(rename = "ssd:DefaultExperiment", alias = "DefaultExperiment")]
        pub default_experiment: Option<DefaultExperiment>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct System {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssd:Elements", alias = "Elements")]
        pub elements: Option<Elements>,
        #[serde(rename = "ssd:Connections", alias = "Connections")]
        pub connections: Option<Connections>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Elements {
        #[serde(rename = "ssd:Component", alias = "Component", default)]
        pub components: Vec<Component>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Component {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "@type")]
        pub component_type: Option<String>,
        #[serde(rename = "ssd:Connectors", alias = "Connectors")]
        pub connectors: Option<Connectors>,
        #[serde(rename = "ssd:ParameterBindings", alias = "ParameterBindings")]
        pub bindings: Option<Bindings>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Connectors {
        #[serde(rename = "ssd:Connector", alias = "Connector", default)]
        pub connectors: Vec<Connector>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Connector {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssc:Real", alias = "Real")]
        pub real: Option<IgnoredAny>,
        #[serde(rename = "ssc:Integer", alias = "Integer")]
        pub integer: Option<IgnoredAny>,
        #[serde(rename = "ssc:Boolean", alias = "Boolean")]
        pub boolean: Option<IgnoredAny>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Bindings {
        #[serde(rename = "ssd:ParameterBinding", alias = "ParameterBinding", default)]
        pub bindings: Vec<Binding>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Binding {
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "ssd:ParameterValues", alias = "ParameterValues")]
        pub values: Option<ParameterValues>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ParameterValues {
        #[serde(rename = "ssv:ParameterSet", alias = "ParameterSet")]
        pub set: Option<ParameterSet>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ParameterSet {
        #[serde(rename = "ssv:Parameters", alias = "Parameters")]
        pub parameters: Option<Parameters>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Parameters {
        #[serde(rename = "ssv:Parameter", alias = "Parameter", default)]
        pub parameters: Vec<Parameter>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Parameter {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssv:Real", alias = "Real")]
        pub real: Option<ValueAttr>,
        #[serde(rename = "ssv:Integer", alias = "Integer")]
        pub integer: Option<ValueAttr>,
        #[serde(rename = "ssv:Boolean", alias = "Boolean")]
        pub boolean: Option<ValueAttr>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct ValueAttr {
        #[serde(rename = "@value")]
        pub value: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Connections {
        #[serde(rename = "ssd:Connection", alias = "Connection", default)]
        pub connections: Vec<Connection>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Connection {
        #[serde(rename = "@startElement")]
        pub start_element: Option<String>,
        #[serde(rename = "@startConnector")]
        pub start_connector: Option<String>,
        #[serde(rename = "@endElement")]
        pub end_element: Option<String>,
        #[serde(rename = "@endConnector")]
        pub end_connector: Option<String>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct DefaultExperiment {
        #[serde(rename = "@startTime")]
        pub start_time: Option<String>,
        #[serde(rename = "@stopTime")]
        pub stop_time: Option<String>,
        #[serde(rename = "ssd:Annotations", alias = "Annotations")]
        pub annotations: Option<Annotations>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Annotations {
        #[serde(rename = "ssc:Annotation", alias = "Annotation", default)]
        pub annotations: Vec<Annotation>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Annotation {
        #[serde(rename = "@type")]
        pub kind: Option<String>,
        #[serde(rename = "osp:Algorithm", alias = "Algorithm")]
        pub algorithm: Option<Algorithm>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct Algorithm {
        #[serde(rename = "osp:FixedStepAlgorithm", alias = "FixedStepAlgorithm")]
        pub fixed_step: Option<FixedStep>,
    }

    #[derive(Debug, Deserialize)]
    pub(super) struct FixedStep {
        #[serde(rename = "@baseStepSize")]
        pub base_step_size: Option<String>,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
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
        let mut spec = closed_loop("a&b.fmu", "p<l>ant \"x\".fmu", 0.1, 2.5);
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
