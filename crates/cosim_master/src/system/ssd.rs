//! `SystemStructure.ssd` (SSP 1.0): written by [`SystemSpec::to_ssd_xml`], read by
//! [`SystemSpec::from_ssd`] over the raw serde layer (`raw.rs`).

use std::fmt::Write as _;

use super::*;
use fmi_import::xml::escape;

impl SystemSpec {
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
            escape(&self.name)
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
        let _ = writeln!(x, r#"  <ssd:System name="{}">"#, escape(&self.name));
        let _ = writeln!(x, "    <ssd:Elements>");
        for c in &self.components {
            let _ = writeln!(
                x,
                r#"      <ssd:Component name="{}" type="{FMU_COMPONENT_TYPE}" source="{}">"#,
                escape(&c.name),
                escape(&c.source)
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
                        escape(name),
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
                        escape(&s.variable),
                        escape(&s.value.text()),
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
                    escape(&c.from.component),
                    escape(&c.from.variable),
                    escape(&c.to.component),
                    escape(&c.to.variable)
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

    /// Reads a `SystemStructure.ssd` (the text): one system of FMU components, inline
    /// parameter sets, connections and the default experiment. `file` names it in errors.
    ///
    /// Prefixes are matched as written by [`SystemSpec::to_ssd_xml`] and libcosim's examples
    /// (`ssd:`, `ssc:`, `ssv:`, `osp:`), or without a prefix.
    pub fn from_ssd(text: &str, file: &str) -> Result<Self, CosimError> {
        let r = SsdReader { file };
        let raw: raw::Ssd = quick_xml::de::from_str(text)
            .map_err(|e| r.malformed("ssd:SystemStructureDescription", None, e.to_string()))?;
        let system = raw
            .system
            .ok_or_else(|| r.malformed("ssd:System", None, "missing".into()))?;
        let name = raw.name.or(system.name).ok_or_else(|| {
            r.malformed(
                "ssd:SystemStructureDescription",
                Some("name"),
                "missing".into(),
            )
        })?;
        let mut components = Vec::new();
        let mut connector_types: Vec<(String, String, ValueType)> = Vec::new();
        for c in system.elements.map(|e| e.components).unwrap_or_default() {
            components.push(r.component(c, &mut connector_types)?);
        }
        let mut connections = Vec::new();
        for c in system
            .connections
            .map(|c| c.connections)
            .unwrap_or_default()
        {
            connections.push(r.connection(c, &components, &connector_types)?);
        }
        let (start_s, stop_s, step_s) = r.experiment(raw.default_experiment)?;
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
}

/// Reads the elements of one `.ssd`; every error names the file, the element and the attribute.
struct SsdReader<'a> {
    file: &'a str,
}

impl SsdReader<'_> {
    fn malformed(&self, element: &str, attribute: Option<&str>, reason: String) -> CosimError {
        CosimError::MalformedSystem {
            file: self.file.to_owned(),
            element: element.to_owned(),
            attribute: attribute.map(str::to_owned),
            reason,
        }
    }

    fn required(
        &self,
        v: Option<String>,
        element: &str,
        attribute: &str,
    ) -> Result<String, CosimError> {
        v.ok_or_else(|| self.malformed(element, Some(attribute), "missing".into()))
    }

    fn number(&self, v: Option<String>, element: &str, attribute: &str) -> Result<f64, CosimError> {
        let text = self.required(v, element, attribute)?;
        text.trim()
            .parse::<f64>()
            .map_err(|e| self.malformed(element, Some(attribute), format!("`{text}`: {e}")))
    }

    /// One `ssd:Component` (an FMU): its connectors' types go to `connector_types`.
    fn component(
        &self,
        c: raw::Component,
        connector_types: &mut Vec<(String, String, ValueType)>,
    ) -> Result<Component, CosimError> {
        let cname = self.required(c.name, "ssd:Component", "name")?;
        let source = self.required(c.source, "ssd:Component", "source")?;
        // SSP 1.0's default type is an FMU; any other (a nested SSP, a model) is not run here.
        if let Some(ty) = c.component_type.filter(|t| t != FMU_COMPONENT_TYPE) {
            return Err(self.malformed(
                "ssd:Component",
                Some("type"),
                format!("`{ty}` of component `{cname}`: only `{FMU_COMPONENT_TYPE}` (an FMU) can be run"),
            ));
        }
        for k in c.connectors.map(|k| k.connectors).unwrap_or_default() {
            let kname = self.required(k.name, "ssd:Connector", "name")?;
            let ty = match (k.real, k.integer, k.boolean) {
                (Some(_), None, None) => ValueType::Real,
                (None, Some(_), None) => ValueType::Integer,
                (None, None, Some(_)) => ValueType::Boolean,
                _ => {
                    return Err(self.malformed(
                        &format!("ssd:Connector name=\"{kname}\""),
                        None,
                        "needs exactly one type element: ssc:Real, ssc:Integer or ssc:Boolean"
                            .into(),
                    ))
                }
            };
            connector_types.push((cname.clone(), kname, ty));
        }
        let mut start_values = Vec::new();
        for b in c.bindings.map(|b| b.bindings).unwrap_or_default() {
            if let Some(src) = b.source {
                return Err(self.malformed(
                    "ssd:ParameterBinding",
                    Some("source"),
                    format!("external parameter file `{src}` of component `{cname}` is not supported (use inline ssd:ParameterValues)"),
                ));
            }
            let Some(set) = b.values.and_then(|v| v.set) else {
                continue;
            };
            for p in set.parameters.map(|p| p.parameters).unwrap_or_default() {
                start_values.push(self.parameter(p)?);
            }
        }
        Ok(Component {
            name: cname,
            source,
            start_values,
        })
    }

    /// One inline `ssv:Parameter`: a start value.
    fn parameter(&self, p: raw::Parameter) -> Result<StartValue, CosimError> {
        let pname = self.required(p.name, "ssv:Parameter", "name")?;
        let pel = format!("ssv:Parameter name=\"{pname}\"");
        let value = match (p.real, p.integer, p.boolean) {
            (Some(v), None, None) => {
                Value::Real(self.number(v.value, &format!("{pel}/ssv:Real"), "value")?)
            }
            (None, Some(v), None) => {
                let t = self.required(v.value, &pel, "value")?;
                Value::Integer(t.trim().parse().map_err(|e| {
                    self.malformed(
                        &format!("{pel}/ssv:Integer"),
                        Some("value"),
                        format!("`{t}`: {e}"),
                    )
                })?)
            }
            (None, None, Some(v)) => {
                let t = self.required(v.value, &pel, "value")?;
                Value::Boolean(match t.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    other => {
                        return Err(self.malformed(
                            &format!("{pel}/ssv:Boolean"),
                            Some("value"),
                            format!("`{other}` is not true/false"),
                        ))
                    }
                })
            }
            _ => {
                return Err(self.malformed(
                    &pel,
                    None,
                    "needs exactly one value element: ssv:Real, ssv:Integer or ssv:Boolean".into(),
                ))
            }
        };
        Ok(StartValue {
            variable: pname,
            value,
        })
    }

    /// One `ssd:Connection` between declared connectors of the same type.
    fn connection(
        &self,
        c: raw::Connection,
        components: &[Component],
        connector_types: &[(String, String, ValueType)],
    ) -> Result<Connection, CosimError> {
        let end =
            |e: Option<String>, k: Option<String>, which: &str| -> Result<Endpoint, CosimError> {
                Ok(Endpoint {
                    component: self.required(e, "ssd:Connection", &format!("{which}Element"))?,
                    variable: self.required(k, "ssd:Connection", &format!("{which}Connector"))?,
                })
            };
        let from = end(c.start_element, c.start_connector, "start")?;
        let to = end(c.end_element, c.end_connector, "end")?;
        for e in [&from, &to] {
            if !components.iter().any(|k| k.name == e.component) {
                return Err(CosimError::UnknownComponent {
                    context: format!("{}: ssd:Connection {from} -> {to}", self.file),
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
            return Err(self.malformed(
                "ssd:Connection",
                None,
                format!(
                    "{from} -> {to}: `{missing}` is not a declared ssd:Connector of its component"
                ),
            ));
        };
        if a != b {
            return Err(self.malformed(
                "ssd:Connection",
                None,
                format!(
                    "{from} -> {to}: connector types differ ({} vs {})",
                    a.name(),
                    b.name()
                ),
            ));
        }
        Ok(Connection {
            from,
            to,
            value_type: a,
        })
    }

    /// `ssd:DefaultExperiment`: (start, stop, step) in s, the step from the OSP fixed-step
    /// annotation.
    fn experiment(
        &self,
        experiment: Option<raw::DefaultExperiment>,
    ) -> Result<(f64, f64, f64), CosimError> {
        let experiment = experiment.ok_or_else(|| {
            self.malformed(
                "ssd:DefaultExperiment",
                None,
                "missing (it carries the stop time and step size)".into(),
            )
        })?;
        let start_s = match experiment.start_time {
            Some(t) => self.number(Some(t), "ssd:DefaultExperiment", "startTime")?,
            None => 0.0,
        };
        let stop_s = self.number(experiment.stop_time, "ssd:DefaultExperiment", "stopTime")?;
        let step = experiment
            .annotations
            .into_iter()
            .flat_map(|a| a.annotations)
            .filter(|a| a.kind.as_deref() == Some("com.opensimulationplatform"))
            .filter_map(|a| a.algorithm.and_then(|al| al.fixed_step))
            .next()
            .ok_or_else(|| {
                self.malformed(
                    "ssd:DefaultExperiment",
                    None,
                    "no step size: expected ssd:Annotations/ssc:Annotation[type=com.opensimulationplatform]/osp:Algorithm/osp:FixedStepAlgorithm".into(),
                )
            })?;
        let step_s = self.number(
            step.base_step_size,
            "osp:FixedStepAlgorithm",
            "baseStepSize",
        )?;
        Ok((start_s, stop_s, step_s))
    }
}
