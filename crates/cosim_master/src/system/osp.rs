//! `OspSystemStructure.xml`, the OSP system structure libcosim reads.

use std::fmt::Write as _;

use super::*;
use fmi_import::xml::escape;

impl SystemSpec {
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
                escape(&c.name),
                escape(&c.source)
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
                    escape(&s.variable),
                    escape(&s.value.text()),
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
                escape(&c.from.component),
                escape(&c.from.variable),
                escape(&c.to.component),
                escape(&c.to.variable)
            );
        }
        let _ = writeln!(x, "  </Connections>");
        let _ = writeln!(x, "</OspSystemStructure>");
        x
    }
}
