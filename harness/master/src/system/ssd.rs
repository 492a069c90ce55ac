//! Writing a system back: the description of the system as it stands, and the `.ssp` with its
//! FMUs.

use super::*;

impl System {
    /// The system as it stands (components, connections, the system's own connectors, every
    /// parameter bound, the time settings) as an SSP 1.0 description whose components take their FMUs from `resources/`
    /// under their file names; [`System::write_ssp`] packs it with the FMUs.
    pub fn to_ssd(&self, step: f64) -> String {
        use std::fmt::Write as _;
        let esc = |t: &str| quick_xml::escape::escape(t).into_owned();
        let variable_name =
            |v: &Variable| self.name_of(v).split_once('.').map(|(_, n)| n.to_string()).unwrap_or_default();
        let connector_type = |v: &Variable| -> String {
            match v.base_type {
                Type::Enumeration32 | Type::Enumeration64 => {
                    let name = variable_name(v);
                    let declared = self.components[v.component]
                        .fmu
                        .variable(&name)
                        .ok()
                        .and_then(|s| s.declared_type.clone())
                        .unwrap_or_default();
                    format!("<ssc:Enumeration name=\"{}\"/>", esc(&declared))
                }
                t => format!("<ssc:{}/>", load::connector_type(t)),
            }
        };
        let mut x = String::new();
        let _ = writeln!(
            x,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription \
             xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
             xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
             xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
             xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" name=\"{0}\" version=\"1.0\">\n  \
             <ssd:System name=\"{0}\">",
            esc(&self.name)
        );
        let kind = |c: Causality| match c {
            Causality::Input => "input",
            Causality::Output => "output",
            _ => "parameter",
        };
        if !self.boundary.is_empty() {
            let _ = writeln!(x, "    <ssd:Connectors>");
            for b in &self.boundary {
                let typed = b.variables.first().map(&connector_type).unwrap_or_default();
                let _ = writeln!(
                    x,
                    "      <ssd:Connector name=\"{}\" kind=\"{}\">{typed}</ssd:Connector>",
                    esc(&b.name),
                    kind(b.causality)
                );
            }
            let _ = writeln!(x, "    </ssd:Connectors>");
        }
        let _ = writeln!(x, "    <ssd:Elements>");
        for (ci, c) in self.components.iter().enumerate() {
            let file = c.fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let _ = writeln!(
                x,
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\">\n        \
                 <ssd:Connectors>",
                esc(&c.name),
                esc(&file)
            );
            let joined = self.boundary.iter().flat_map(|b| b.variables.iter().map(|v| (*v, kind(b.causality))));
            let ends = self.connections.iter().flat_map(|k| [(k.from, "output"), (k.to, "input")]).chain(joined);
            let mut declared = Vec::new();
            for (v, kind) in ends.filter(|(v, _)| v.component == ci) {
                if !declared.contains(&v) {
                    declared.push(v);
                    let _ = writeln!(
                        x,
                        "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{}</ssd:Connector>",
                        esc(&variable_name(&v)),
                        connector_type(&v)
                    );
                }
            }
            let _ = writeln!(x, "        </ssd:Connectors>");
            if !c.parameters.is_empty() {
                let _ = writeln!(
                    x,
                    "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n          \
                     <ssv:ParameterSet version=\"1.0\" name=\"initialValues\"><ssv:Parameters>"
                );
                for (v, value) in &c.parameters {
                    let (kind, text) = match value {
                        Value::Real(r) => ("Real", r.to_string()),
                        Value::Float32(r) => ("Real", r.to_string()),
                        Value::Boolean(b) => ("Boolean", b.to_string()),
                        Value::String(s) => ("String", s.clone()),
                        Value::Binary(b) => ("Binary", hex(b)),
                        integer => ("Integer", integer.integer().unwrap_or_default().to_string()),
                    };
                    let _ = writeln!(
                        x,
                        "            <ssv:Parameter name=\"{}\"><ssv:{kind} value=\"{}\"/></ssv:Parameter>",
                        esc(&variable_name(v)),
                        esc(&text)
                    );
                }
                let _ = writeln!(
                    x,
                    "          </ssv:Parameters></ssv:ParameterSet>\n        \
                     </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
                );
            }
            let _ = writeln!(x, "      </ssd:Component>");
        }
        let _ = writeln!(x, "    </ssd:Elements>\n    <ssd:Connections>");
        for k in &self.connections {
            let _ = writeln!(
                x,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>",
                esc(&self.components[k.from.component].name),
                esc(&variable_name(&k.from)),
                esc(&self.components[k.to.component].name),
                esc(&variable_name(&k.to))
            );
        }
        for b in &self.boundary {
            for v in &b.variables {
                let (component, connector) = (esc(&self.components[v.component].name), esc(&variable_name(v)));
                // A system output is fed by its component; an input or parameter sets it.
                let ends = match b.causality {
                    Causality::Output => format!(
                        "startElement=\"{component}\" startConnector=\"{connector}\" endConnector=\"{}\"",
                        esc(&b.name)
                    ),
                    _ => format!(
                        "startConnector=\"{}\" endElement=\"{component}\" endConnector=\"{connector}\"",
                        esc(&b.name)
                    ),
                };
                let _ = writeln!(x, "      <ssd:Connection {ends}/>");
            }
        }
        let stop = self.stop_time.map_or(String::new(), |s| format!(" stopTime=\"{s}\""));
        let _ = write!(
            x,
            "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"{}\"{stop}>\n    \
             <ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm>\
             <osp:FixedStepAlgorithm baseStepSize=\"{step}\"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>\n  \
             </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
            self.start_time
        );
        x
    }

    /// Writes [`System::to_ssd`] and every FMU the system uses into an `.ssp` archive.
    pub fn write_ssp(&self, path: &Path, step: f64) -> Result<()> {
        Ok(output_files::write(path, self.to_ssp(step).within(|| path.display())?)?)
    }

    /// The `.ssp` of [`System::write_ssp`], in memory.
    pub fn to_ssp(&self, step: f64) -> Result<Vec<u8>> {
        use std::io::Write as _;
        let packing = |e: zip::result::ZipError| Error::io("cannot pack the system".to_string())(e.into());
        // Packed in memory (the zip writer seeks) and written whole, as every output is.
        let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        let stored = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        zip.start_file("SystemStructure.ssd", zip::write::SimpleFileOptions::default()).map_err(packing)?;
        zip.write_all(self.to_ssd(step).as_bytes()).map_err(|e| packing(e.into()))?;
        let mut packed = Vec::new();
        for c in &self.components {
            let name = c.fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if !packed.contains(&name) {
                zip.start_file(format!("resources/{name}"), stored).map_err(packing)?;
                let fmu =
                    std::fs::read(&c.fmu.path).map_err(Error::io(format!("cannot read {}", c.fmu.path.display())))?;
                zip.write_all(&fmu).map_err(|e| packing(e.into()))?;
                packed.push(name);
            }
        }
        Ok(zip.finish().map_err(packing)?.into_inner())
    }
}
