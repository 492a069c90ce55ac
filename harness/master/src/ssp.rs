//! SSP 1.0 system structure descriptions (`.ssd`, inside or outside an `.ssp` archive) and
//! parameter values (`.ssv`, or inline), as typed Rust read with quick-xml.
//!
//! What is read: components with their FMU source, connectors and parameter bindings;
//! connections; the default experiment with the OSP fixed-step annotation libcosim uses for the
//! step size. Namespace prefixes are not significant to the reader.

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
pub struct SystemStructureDescription {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "System")]
    pub system: System,
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Elements", default)]
    pub elements: Elements,
    #[serde(rename = "Connections", default)]
    pub connections: Connections,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Elements {
    #[serde(rename = "Component", default)]
    pub components: Vec<Component>,
    #[serde(rename = "System", default)]
    pub subsystems: Vec<serde::de::IgnoredAny>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@source")]
    pub source: String,
    #[serde(rename = "@type", default)]
    pub kind: Option<String>,
    #[serde(rename = "Connectors", default)]
    pub connectors: Connectors,
    #[serde(rename = "ParameterBindings", default)]
    pub parameter_bindings: ParameterBindings,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Connectors {
    #[serde(rename = "Connector", default)]
    pub connectors: Vec<Connector>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Connector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: String,
    #[serde(rename = "Real", default)]
    pub real: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Integer", default)]
    pub integer: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<serde::de::IgnoredAny>,
    #[serde(rename = "String", default)]
    pub string: Option<serde::de::IgnoredAny>,
}

impl Connector {
    /// The declared type: "Real", "Integer", "Boolean", "String", or none.
    pub fn declared_type(&self) -> Option<&'static str> {
        [
            (self.real.is_some(), "Real"),
            (self.integer.is_some(), "Integer"),
            (self.boolean.is_some(), "Boolean"),
            (self.string.is_some(), "String"),
        ]
        .into_iter()
        .find_map(|(present, t)| present.then_some(t))
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct ParameterBindings {
    #[serde(rename = "ParameterBinding", default)]
    pub bindings: Vec<ParameterBinding>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct ParameterBinding {
    #[serde(rename = "@source", default)]
    pub source: Option<String>,
    #[serde(rename = "ParameterValues", default)]
    pub values: Option<ParameterValues>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct ParameterValues {
    #[serde(rename = "ParameterSet")]
    pub set: ParameterSet,
}

#[derive(Debug, Clone, Deserialize)]
pub struct ParameterSet {
    #[serde(rename = "@name", default)]
    pub name: Option<String>,
    #[serde(rename = "Parameters", default)]
    pub parameters: Parameters,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Parameters {
    #[serde(rename = "Parameter", default)]
    pub parameters: Vec<Parameter>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Parameter {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Real", default)]
    pub real: Option<Valued<f64>>,
    #[serde(rename = "Integer", default)]
    pub integer: Option<Valued<i32>>,
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<Valued<bool>>,
    #[serde(rename = "String", default)]
    pub string: Option<Valued<String>>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Valued<T> {
    #[serde(rename = "@value")]
    pub value: T,
}

/// A parameter value of any type.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Parameter {
    pub fn value(&self) -> Result<Value> {
        let found: Vec<Value> = [
            self.real.as_ref().map(|v| Value::Real(v.value)),
            self.integer.as_ref().map(|v| Value::Integer(v.value)),
            self.boolean.as_ref().map(|v| Value::Boolean(v.value)),
            self.string.as_ref().map(|v| Value::String(v.value.clone())),
        ]
        .into_iter()
        .flatten()
        .collect();
        match <[Value; 1]>::try_from(found) {
            Ok([v]) => Ok(v),
            Err(_) => bail!("parameter '{}' must have exactly one Real, Integer, Boolean or String value", self.name),
        }
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Connections {
    #[serde(rename = "Connection", default)]
    pub connections: Vec<Connection>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: String,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(rename = "@endElement")]
    pub end_element: String,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

#[derive(Debug, Clone, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Annotations {
    #[serde(rename = "Annotation", default)]
    pub annotations: Vec<Annotation>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Annotation {
    #[serde(rename = "@type")]
    pub kind: String,
    #[serde(rename = "Algorithm", default)]
    pub algorithm: Option<AlgorithmAnnotation>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct AlgorithmAnnotation {
    #[serde(rename = "FixedStepAlgorithm", default)]
    pub fixed_step: Option<FixedStep>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct FixedStep {
    #[serde(rename = "@baseStepSize")]
    pub base_step_size: f64,
}

impl DefaultExperiment {
    /// The step size of the OSP fixed-step annotation, if present.
    pub fn step_size(&self) -> Option<f64> {
        self.annotations
            .iter()
            .flat_map(|a| &a.annotations)
            .filter(|a| a.kind == "com.opensimulationplatform")
            .find_map(|a| a.algorithm.as_ref().and_then(|al| al.fixed_step.as_ref()).map(|f| f.base_step_size))
    }
}

/// A system description read from disk, with the directory its relative paths refer to.
#[derive(Debug)]
pub struct SystemFile {
    pub description: SystemStructureDescription,
    pub base: PathBuf,
    /// Holds an unpacked `.ssp` for as long as the description is used.
    pub unpacked: Option<tempfile::TempDir>,
}

fn parse<'a, T: Deserialize<'a>>(xml: &'a str, what: &Path) -> Result<T> {
    quick_xml::de::from_str(xml).with_context(|| format!("{} is not a readable SSP 1.0 file", what.display()))
}

impl SystemFile {
    /// Reads a `.ssd`, or the `SystemStructure.ssd` of a `.ssp` archive.
    pub fn open(path: &Path) -> Result<SystemFile> {
        let is_archive = path.extension().is_some_and(|e| e == "ssp");
        let (ssd_path, unpacked) = if is_archive {
            let dir = crate::archive::unpack(path, crate::archive::Limits::default())?;
            (dir.path().join("SystemStructure.ssd"), Some(dir))
        } else {
            (path.to_path_buf(), None)
        };
        let xml = std::fs::read_to_string(&ssd_path).with_context(|| format!("cannot read {}", ssd_path.display()))?;
        let description: SystemStructureDescription = parse(&xml, path)?;
        if description.version != "1.0" {
            bail!("{}: SSP version '{}' is not supported (1.0 is)", path.display(), description.version);
        }
        if !description.system.elements.subsystems.is_empty() {
            bail!("{}: nested systems are not supported", path.display());
        }
        let base = ssd_path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(SystemFile { description, base, unpacked })
    }

    /// The parameter values bound to a component, inline or from `.ssv` files, in document order.
    pub fn parameters(&self, component: &Component) -> Result<Vec<(String, Value)>> {
        let mut out = Vec::new();
        for binding in &component.parameter_bindings.bindings {
            let set = match (&binding.source, &binding.values) {
                (Some(source), None) => {
                    let path = self.base.join(source);
                    let xml = std::fs::read_to_string(&path).with_context(|| {
                        format!("component '{}': cannot read parameter file {}", component.name, path.display())
                    })?;
                    parse::<ParameterSet>(&xml, &path)?
                }
                (None, Some(values)) => values.set.clone(),
                _ => bail!(
                    "component '{}': a ParameterBinding needs either a source or inline ParameterValues",
                    component.name
                ),
            };
            for p in &set.parameters.parameters {
                out.push((p.name.clone(), p.value().with_context(|| format!("component '{}'", component.name))?));
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" name="t" version="1.0">
  <ssd:System name="t">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/A.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="a"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
            <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="10">
    <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform">
      <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.01"/></osp:Algorithm>
    </ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn reads_components_parameters_connections_and_experiment() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.ssd");
        std::fs::write(&path, SSD).unwrap();
        let f = SystemFile::open(&path).unwrap();
        let c = &f.description.system.elements.components[0];
        assert_eq!(c.source, "resources/A.fmu");
        assert_eq!(c.connectors.connectors[0].declared_type(), Some("Real"));
        let p = f.parameters(c).unwrap();
        assert_eq!(p, vec![("k".into(), Value::Real(2.5)), ("n".into(), Value::Integer(3))]);
        assert_eq!(f.description.system.connections.connections[0].end_connector, "u");
        let e = f.description.default_experiment.as_ref().unwrap();
        assert_eq!((e.stop_time, e.step_size()), (Some(10.0), Some(0.01)));
    }

    #[test]
    fn malformed_files_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.ssd");
        std::fs::write(&path, "<ssd:SystemStructureDescription name=\"x\" version=\"1.0\">").unwrap();
        let e = format!("{:#}", SystemFile::open(&path).unwrap_err());
        assert!(e.contains("bad.ssd is not a readable SSP 1.0 file"), "{e}");
    }
}
