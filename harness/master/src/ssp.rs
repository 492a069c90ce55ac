//! SSP 1.0 system structure descriptions (`.ssd`, inside or outside an `.ssp` archive) and
//! parameter values (`.ssv`, or inline), as typed Rust read with quick-xml.
//!
//! What is read: components with their FMU source, connectors and parameter bindings;
//! connections; the default experiment with the OSP fixed-step annotation libcosim uses for the
//! step size. Every other annotation is named in one warning ([`SystemFile::warnings`]), and a
//! connection that transforms its value is refused, since passing the value unchanged would be
//! wrong. Namespace prefixes are not significant to the reader.

use crate::error::{Error, Result, Within, fail};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The `<ssd:SystemStructureDescription>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct SystemStructureDescription {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `version` attribute.
    #[serde(rename = "@version")]
    pub version: String,
    /// Its `System` child element(s).
    #[serde(rename = "System")]
    pub system: SsdSystem,
    /// Its `DefaultExperiment` child element(s).
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

/// The `<ssd:System>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct SsdSystem {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `Connectors` child element: the system's own connectors, which connections without
    /// a start or end element join to its components.
    #[serde(rename = "Connectors", default)]
    pub connectors: Connectors,
    /// Its `Elements` child element(s).
    #[serde(rename = "Elements", default)]
    pub elements: Elements,
    /// Its `Connections` child element(s).
    #[serde(rename = "Connections", default)]
    pub connections: Connections,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

/// The `<ssd:Elements>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Elements {
    /// Its `Component` child element(s).
    #[serde(rename = "Component", default)]
    pub components: Vec<SsdComponent>,
    /// Its `System` child element(s).
    #[serde(rename = "System", default)]
    pub subsystems: Vec<serde::de::IgnoredAny>,
}

/// The `<ssd:Component>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct SsdComponent {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `source` attribute.
    #[serde(rename = "@source")]
    pub source: String,
    /// Its `type` attribute.
    #[serde(rename = "@type", default)]
    pub kind: Option<String>,
    /// Its `Connectors` child element(s).
    #[serde(rename = "Connectors", default)]
    pub connectors: Connectors,
    /// Its `ParameterBindings` child element(s).
    #[serde(rename = "ParameterBindings", default)]
    pub parameter_bindings: ParameterBindings,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

/// The `<ssd:Connectors>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Connectors {
    /// Its `Connector` child element(s).
    #[serde(rename = "Connector", default)]
    pub connectors: Vec<Connector>,
}

/// The `<ssd:Connector>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Connector {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `kind` attribute.
    #[serde(rename = "@kind")]
    pub kind: String,
    /// Its `Real` child element(s).
    #[serde(rename = "Real", default)]
    pub real: Option<serde::de::IgnoredAny>,
    /// Its `Integer` child element(s).
    #[serde(rename = "Integer", default)]
    pub integer: Option<serde::de::IgnoredAny>,
    /// Its `Boolean` child element(s).
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<serde::de::IgnoredAny>,
    /// Its `String` child element(s).
    #[serde(rename = "String", default)]
    pub string: Option<serde::de::IgnoredAny>,
    /// Its `Enumeration` child element(s).
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<serde::de::IgnoredAny>,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

impl Connector {
    /// The declared type: "Real", "Integer", "Boolean", "String", "Enumeration", or none.
    pub fn declared_type(&self) -> Option<&'static str> {
        [
            (self.real.is_some(), "Real"),
            (self.integer.is_some(), "Integer"),
            (self.boolean.is_some(), "Boolean"),
            (self.string.is_some(), "String"),
            (self.enumeration.is_some(), "Enumeration"),
        ]
        .into_iter()
        .find_map(|(present, t)| present.then_some(t))
    }
}

/// The `<ssd:ParameterBindings>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct ParameterBindings {
    /// Its `ParameterBinding` child element(s).
    #[serde(rename = "ParameterBinding", default)]
    pub bindings: Vec<ParameterBinding>,
}

/// The `<ssd:ParameterBinding>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct ParameterBinding {
    /// Its `source` attribute.
    #[serde(rename = "@source", default)]
    pub source: Option<String>,
    /// Its `ParameterValues` child element(s).
    #[serde(rename = "ParameterValues", default)]
    pub values: Option<ParameterValues>,
}

/// The `<ssd:ParameterValues>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct ParameterValues {
    /// Its `ParameterSet` child element(s).
    #[serde(rename = "ParameterSet")]
    pub set: ParameterSet,
}

/// The `<ssv:ParameterSet>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct ParameterSet {
    /// Its `name` attribute.
    #[serde(rename = "@name", default)]
    pub name: Option<String>,
    /// Its `Parameters` child element(s).
    #[serde(rename = "Parameters", default)]
    pub parameters: Parameters,
}

/// The `<ssv:Parameters>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Parameters {
    /// Its `Parameter` child element(s).
    #[serde(rename = "Parameter", default)]
    pub parameters: Vec<Parameter>,
}

/// The `<ssv:Parameter>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Parameter {
    /// Its `name` attribute.
    #[serde(rename = "@name")]
    pub name: String,
    /// Its `Real` child element(s).
    #[serde(rename = "Real", default)]
    pub real: Option<Valued<f64>>,
    /// Its `Integer` child element(s).
    #[serde(rename = "Integer", default)]
    pub integer: Option<Valued<i32>>,
    /// Its `Boolean` child element(s).
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<Valued<bool>>,
    /// Its `String` child element(s).
    #[serde(rename = "String", default)]
    pub string: Option<Valued<String>>,
}

/// The `<ssv:Real (or Integer, Boolean, String)>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Valued<T> {
    /// Its `value` attribute.
    #[serde(rename = "@value")]
    pub value: T,
}

/// One value of a variable, of any type of either standard.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An FMI 2.0 Real, an FMI 3.0 Float64.
    Real(f64),
    /// An FMI 3.0 Float32.
    Float32(f32),
    /// An FMI 3.0 Int8.
    Int8(i8),
    /// An FMI 3.0 UInt8.
    UInt8(u8),
    /// An FMI 3.0 Int16.
    Int16(i16),
    /// An FMI 3.0 UInt16.
    UInt16(u16),
    /// An FMI 2.0 Integer or Enumeration, an FMI 3.0 Int32.
    Integer(i32),
    /// An FMI 3.0 UInt32.
    UInt32(u32),
    /// An FMI 3.0 Int64 or Enumeration.
    Int64(i64),
    /// An FMI 3.0 UInt64.
    UInt64(u64),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// An FMI 3.0 Binary.
    Binary(Vec<u8>),
}

impl Parameter {
    /// Its one value; a parameter with none or several is refused.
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
            Err(_) => fail!(
                SystemFile,
                "parameter '{}' must have exactly one Real, Integer, Boolean or String value",
                self.name
            ),
        }
    }
}

/// The `<ssd:Connections>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Connections {
    /// Its `Connection` child element(s).
    #[serde(rename = "Connection", default)]
    pub connections: Vec<SsdConnection>,
}

impl SsdConnection {
    /// `start.connector -> end.connector`, the system's own connectors without an element, for
    /// messages.
    pub fn shown(&self) -> String {
        let end = |element: &Option<String>, connector: &str| match element {
            Some(e) => format!("{e}.{connector}"),
            None => connector.to_string(),
        };
        format!(
            "{} -> {}",
            end(&self.start_element, &self.start_connector),
            end(&self.end_element, &self.end_connector)
        )
    }
}

/// The `<ssd:Connection>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct SsdConnection {
    /// Its `startElement` attribute; none where the connection starts at a connector of the
    /// system itself.
    #[serde(rename = "@startElement", default)]
    pub start_element: Option<String>,
    /// Its `startConnector` attribute.
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    /// Its `endElement` attribute; none where the connection ends at a connector of the system.
    #[serde(rename = "@endElement", default)]
    pub end_element: Option<String>,
    /// Its `endConnector` attribute.
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
    /// Its `LinearTransformation` child element.
    #[serde(rename = "LinearTransformation", default)]
    pub linear_transformation: Option<serde::de::IgnoredAny>,
    /// Its `BooleanMappingTransformation` child element.
    #[serde(rename = "BooleanMappingTransformation", default)]
    pub boolean_mapping: Option<serde::de::IgnoredAny>,
    /// Its `IntegerMappingTransformation` child element.
    #[serde(rename = "IntegerMappingTransformation", default)]
    pub integer_mapping: Option<serde::de::IgnoredAny>,
    /// Its `EnumerationMappingTransformation` child element.
    #[serde(rename = "EnumerationMappingTransformation", default)]
    pub enumeration_mapping: Option<serde::de::IgnoredAny>,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

impl SsdConnection {
    /// The transformation the connection applies to its value (SSP 1.0 section 5.3.3), if any.
    pub fn transformation(&self) -> Option<&'static str> {
        [
            (self.linear_transformation.is_some(), "LinearTransformation"),
            (self.boolean_mapping.is_some(), "BooleanMappingTransformation"),
            (self.integer_mapping.is_some(), "IntegerMappingTransformation"),
            (self.enumeration_mapping.is_some(), "EnumerationMappingTransformation"),
        ]
        .into_iter()
        .find_map(|(present, t)| present.then_some(t))
    }
}

/// The `<ssd:DefaultExperiment>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct DefaultExperiment {
    /// Its `startTime` attribute.
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    /// Its `stopTime` attribute.
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    /// Its `Annotations` child element(s).
    #[serde(rename = "Annotations", default)]
    pub annotations: Option<Annotations>,
}

/// The `<ssd:Annotations>` element.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Annotations {
    /// Its `Annotation` child element(s).
    #[serde(rename = "Annotation", default)]
    pub annotations: Vec<Annotation>,
}

/// The `<ssc:Annotation>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct Annotation {
    /// Its `type` attribute.
    #[serde(rename = "@type")]
    pub kind: String,
    /// Its `Algorithm` child element(s).
    #[serde(rename = "Algorithm", default)]
    pub algorithm: Option<AlgorithmAnnotation>,
}

/// The `<osp:Algorithm>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct AlgorithmAnnotation {
    /// Its `FixedStepAlgorithm` child element(s).
    #[serde(rename = "FixedStepAlgorithm", default)]
    pub fixed_step: Option<FixedStep>,
}

/// The `<osp:FixedStepAlgorithm>` element.
#[derive(Debug, Clone, Deserialize)]
pub struct FixedStep {
    /// Its `baseStepSize` attribute.
    #[serde(rename = "@baseStepSize")]
    pub base_step_size: f64,
}

impl DefaultExperiment {
    /// The step size of the OSP fixed-step annotation, if present.
    pub fn step_size(&self) -> Option<f64> {
        self.annotations
            .iter()
            .flat_map(|a| &a.annotations)
            .filter(|a| a.kind == OSP)
            .find_map(|a| a.algorithm.as_ref().and_then(|al| al.fixed_step.as_ref()).map(|f| f.base_step_size))
    }
}

impl SystemStructureDescription {
    /// Every annotation the master does not act on, as `type` and where it sits, in document
    /// order: all but the OSP fixed-step algorithm of the default experiment.
    pub fn ignored_annotations(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let mut add = |a: &Option<Annotations>, place: String| {
            for x in a.iter().flat_map(|a| &a.annotations) {
                out.push((x.kind.clone(), place.clone()));
            }
        };
        add(&self.annotations, "the description".into());
        let s = &self.system;
        add(&s.annotations, format!("system '{}'", s.name));
        for c in &s.elements.components {
            add(&c.annotations, format!("component '{}'", c.name));
            for k in &c.connectors.connectors {
                add(&k.annotations, format!("connector {}.{}", c.name, k.name));
            }
        }
        for k in &s.connections.connections {
            add(&k.annotations, format!("connection {}", k.shown()));
        }
        if let Some(e) = &self.default_experiment {
            for x in e.annotations.iter().flat_map(|a| &a.annotations) {
                if !(x.kind == OSP && x.algorithm.as_ref().is_some_and(|a| a.fixed_step.is_some())) {
                    out.push((x.kind.clone(), "DefaultExperiment".into()));
                }
            }
        }
        out
    }
}

/// The annotation type of the Open Simulation Platform (libcosim).
const OSP: &str = "com.opensimulationplatform";

/// A parameter's name and the value bound to it.
pub type Binding = (String, Value);

/// A system description read from disk, with the directory every path it names must stay in.
#[derive(Debug)]
pub struct SystemFile {
    /// The parsed description.
    pub description: SystemStructureDescription,
    /// The root of the system: the unpacked `.ssp`, or the directory of a bare `.ssd`.
    pub root: PathBuf,
    /// Holds an unpacked `.ssp` for as long as the description is used.
    pub unpacked: Option<crate::archive::Unpacked>,
    /// The file as the user named it.
    pub path: PathBuf,
    /// The other `.ssd` files at the root of an `.ssp`, which are not run.
    pub other_descriptions: Vec<String>,
}

/// The largest `.ssd` or `.ssv` read, in bytes; real ones are a few hundred kilobytes.
const MAX_XML_BYTES: u64 = 64 << 20;

/// Reads a text file of at most `limit` bytes, the bound checked while reading.
pub fn read_bounded(path: &Path, limit: u64) -> Result<String> {
    let cannot_read = || Error::io(format!("cannot read {}", path.display()));
    let file = std::fs::File::open(path).map_err(cannot_read())?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut std::io::Read::take(file, limit + 1), &mut bytes).map_err(cannot_read())?;
    if bytes.len() as u64 > limit {
        fail!(SystemFile, "{} is larger than the {limit} bytes allowed", path.display());
    }
    String::from_utf8(bytes).map_err(|_| Error::SystemFile(format!("{} is not UTF-8 text", path.display())))
}

fn parse<'a, T: Deserialize<'a>>(xml: &'a str, what: &Path) -> Result<T> {
    // The reason names the construct that failed, never what the file holds.
    model_description::from_xml(xml)
        .map_err(|reason| Error::SystemFile(format!("{} is not a readable SSP 1.0 file: {reason}", what.display())))
}

/// Checks that `source`, the value of `attribute`, is a relative URI reference that stays inside
/// the system's root (SSP 1.0 section 4.3: relative references resolve against the `.ssd`),
/// and returns its path there. Absolute paths, URI schemes, `..` and symbolic links are refused.
pub fn confined(root: &Path, attribute: &str, source: &str) -> Result<PathBuf> {
    let refuse = |why: &str| Error::SystemFile(format!("{attribute}=\"{source}\" is refused: {why}"));
    let has_scheme = source.split_once(':').is_some_and(|(scheme, _)| {
        scheme.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && scheme.chars().all(|c| c.is_ascii_alphanumeric() || "+.-".contains(c))
    });
    if has_scheme {
        return Err(refuse("only relative references inside the system are followed, not URIs"));
    }
    if source.is_empty() || source.contains(['\\', '\0', '?', '#']) {
        return Err(refuse("not a plain relative path"));
    }
    let relative = Path::new(source);
    let mut clean = PathBuf::new();
    for part in relative.components() {
        match part {
            std::path::Component::Normal(p) => clean.push(p),
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => return Err(refuse("'..' would leave the system")),
            _ => return Err(refuse("an absolute path would leave the system")),
        }
    }
    let path = root.join(&clean);
    let mut at = root.to_path_buf();
    for part in clean.components() {
        at.push(part);
        if std::fs::symlink_metadata(&at).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(refuse("it passes through a symbolic link"));
        }
    }
    Ok(path)
}

/// Reads a system structure description (`.ssd`) from text.
pub fn parse_description(xml: &str, what: &Path) -> Result<SystemStructureDescription> {
    parse(xml, what)
}

/// Reads a parameter set (`.ssv`) from text.
pub fn parse_parameter_set(xml: &str, what: &Path) -> Result<ParameterSet> {
    parse(xml, what)
}

impl SystemFile {
    /// Reads a `.ssd`, or the `SystemStructure.ssd` of a `.ssp` archive.
    pub fn open(path: &Path) -> Result<SystemFile> {
        let is_archive = path.extension().is_some_and(|e| e == "ssp");
        let mut other_descriptions = Vec::new();
        let (ssd_path, unpacked) = if is_archive {
            let dir = crate::archive::unpack(path, crate::archive::Limits::default())
                .map_err(|e| Error::SystemFile(e.to_string()))?;
            let cannot_list = || Error::io(format!("cannot list {}", path.display()));
            for entry in std::fs::read_dir(dir.path()).map_err(cannot_list())? {
                let name = entry.map_err(cannot_list())?.file_name().to_string_lossy().into_owned();
                if name.ends_with(".ssd") && name != "SystemStructure.ssd" {
                    other_descriptions.push(name);
                }
            }
            other_descriptions.sort();
            let ssd = dir.path().join("SystemStructure.ssd");
            if !ssd.is_file() {
                fail!(
                    SystemFile,
                    "{}: no SystemStructure.ssd, the system SSP 1.0 has every archive hold at its root{}",
                    path.display(),
                    if other_descriptions.is_empty() {
                        String::new()
                    } else {
                        format!(" (it holds {})", other_descriptions.join(", "))
                    }
                );
            }
            (ssd, Some(dir))
        } else {
            (path.to_path_buf(), None)
        };
        let xml = read_bounded(&ssd_path, MAX_XML_BYTES)?;
        let description = parse_description(&xml, path)?;
        if description.version != "1.0" {
            fail!(SystemFile, "{}: SSP version '{}' is not supported (1.0 is)", path.display(), description.version);
        }
        if !description.system.elements.subsystems.is_empty() {
            fail!(SystemFile, "{}: nested systems are not supported", path.display());
        }
        let root = match ssd_path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        for k in &description.system.connections.connections {
            if let Some(t) = k.transformation() {
                fail!(
                    SystemFile,
                    "{}: connection {} has an ssc:{t}, which this master does not apply (the value would pass \
                     unchanged, and the run would be wrong)",
                    path.display(),
                    k.shown()
                );
            }
        }
        Ok(SystemFile { description, root, unpacked, path: path.to_path_buf(), other_descriptions })
    }

    /// What of the file the master does not act on, one line each: the other `.ssd` files of an
    /// archive, and the annotations it does not understand (by type, with where they sit).
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        let file = self.path.display();
        if !self.other_descriptions.is_empty() {
            out.push(format!(
                "{file}: runs SystemStructure.ssd, the archive's system as SSP 1.0 names it; not run: {}",
                self.other_descriptions.join(", ")
            ));
        }
        let ignored = self.description.ignored_annotations();
        if !ignored.is_empty() {
            let mut kinds: Vec<(String, Vec<String>)> = Vec::new();
            for (kind, place) in ignored {
                match kinds.iter_mut().find(|(k, _)| *k == kind) {
                    Some((_, places)) => places.push(place),
                    None => kinds.push((kind, vec![place])),
                }
            }
            let named: Vec<String> = kinds
                .iter()
                .map(|(kind, places)| {
                    let more = if places.len() > 3 { format!(" and {} more", places.len() - 3) } else { String::new() };
                    let kind: String = kind.chars().take(80).collect();
                    format!("\"{kind}\" on {}{more}", places[..places.len().min(3)].join(", "))
                })
                .collect();
            out.push(format!("{file}: annotations not understood, ignored: {}", named.join("; ")));
        }
        out
    }

    /// The parameter values bound to a component, inline or from `.ssv` files inside the system,
    /// in document order, with the files they were read from.
    pub fn parameters(&self, component: &SsdComponent) -> Result<(Vec<Binding>, Vec<PathBuf>)> {
        let mut out = Vec::new();
        let mut files = Vec::new();
        for binding in &component.parameter_bindings.bindings {
            let set = match (&binding.source, &binding.values) {
                (Some(source), None) => {
                    let path = confined(&self.root, "ParameterBinding source", source)
                        .within(|| format!("component '{}'", component.name))?;
                    let xml = read_bounded(&path, MAX_XML_BYTES)
                        .within(|| format!("component '{}': parameter file '{source}'", component.name))?;
                    files.push(path);
                    parse_parameter_set(&xml, Path::new(source))?
                }
                (None, Some(values)) => values.set.clone(),
                _ => fail!(
                    SystemFile,
                    "component '{}': a ParameterBinding needs either a source or inline ParameterValues",
                    component.name
                ),
            };
            // A set that gives one parameter twice means two systems to two readers.
            let mut names = std::collections::HashSet::new();
            for p in &set.parameters.parameters {
                if !names.insert(p.name.as_str()) {
                    fail!(
                        SystemFile,
                        "component '{}': the parameter set {} gives '{}' twice; give each parameter once",
                        component.name,
                        binding.source.as_deref().map_or("inline in the system".to_string(), |s| format!("'{s}'")),
                        p.name
                    );
                }
                out.push((p.name.clone(), p.value().within(|| format!("component '{}'", component.name))?));
            }
        }
        Ok((out, files))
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
        let (p, files) = f.parameters(c).unwrap();
        assert_eq!(p, vec![("k".into(), Value::Real(2.5)), ("n".into(), Value::Integer(3))]);
        assert!(files.is_empty());
        assert_eq!(f.description.system.connections.connections[0].end_connector, "u");
        let e = f.description.default_experiment.as_ref().unwrap();
        assert_eq!((e.stop_time, e.step_size()), (Some(10.0), Some(0.01)));
    }

    #[test]
    fn a_parameter_set_giving_one_parameter_twice_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.ssd");
        let twice = SSD.replace(
            r#"<ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>"#,
            r#"<ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
            <ssv:Parameter name="k"><ssv:Real value="7"/></ssv:Parameter>"#,
        );
        std::fs::write(&path, twice).unwrap();
        let f = SystemFile::open(&path).unwrap();
        let e = f.parameters(&f.description.system.elements.components[0]).unwrap_err().to_string();
        assert_eq!(
            e,
            "component 'a': the parameter set inline in the system gives 'k' twice; give each parameter once"
        );
    }

    #[test]
    fn a_system_file_with_characters_xml_forbids_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.ssd");
        for (escape, said) in [("&#27;", "character reference &#27; (U+001B)"), ("\x1b", "character U+001B")] {
            std::fs::write(&path, SSD.replacen("name=\"a\"", &format!("name=\"a{escape}[2J\""), 1)).unwrap();
            let e = SystemFile::open(&path).unwrap_err().to_string();
            assert!(e.contains("is not a readable SSP 1.0 file: line "), "{e}");
            assert!(e.ends_with(&format!("{said} is not allowed in XML 1.0")) && !e.contains('\x1b'), "{e}");
        }
    }

    #[test]
    fn errors_show_what_they_quote_escaped_and_cut() {
        let e = Error::Setting(format!("'a\x1b[2Jb\r\n' {}", "x".repeat(100_000)));
        let shown = e.to_string();
        assert!(shown.starts_with("'a\\x1b[2Jb\\r\\n' xxx") && !shown.contains(['\x1b', '\r', '\n']), "{shown:.40}");
        assert!(shown.len() < crate::error::MAX_MESSAGE_BYTES + 40 && shown.ends_with("more bytes cut]"));
    }

    #[test]
    fn annotations_not_understood_are_named_and_transformations_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.ssd");
        let annotated = SSD.replace(
            "</ssd:ParameterBindings>",
            "</ssd:ParameterBindings><ssd:Annotations><ssc:Annotation type=\"com.example.layout\"><x/></ssc:Annotation>\
             <ssc:Annotation type=\"com.opensimulationplatform\"><osp:StepSizeHint value=\"0.1\"/></ssc:Annotation>\
             </ssd:Annotations>",
        );
        std::fs::write(&path, &annotated).unwrap();
        let warnings = SystemFile::open(&path).unwrap().warnings();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].ends_with(
                "annotations not understood, ignored: \"com.example.layout\" on component 'a'; \
                 \"com.opensimulationplatform\" on component 'a'"
            ),
            "{warnings:?}"
        );
        let transformed = SSD.replace(
            "endConnector=\"u\"/>",
            "endConnector=\"u\"><ssc:LinearTransformation factor=\"2\"/></ssd:Connection>",
        );
        std::fs::write(&path, transformed).unwrap();
        let e = SystemFile::open(&path).unwrap_err().to_string();
        assert!(
            e.contains("connection a.y -> b.u has an ssc:LinearTransformation, which this master does not apply"),
            "{e}"
        );
    }

    #[test]
    fn an_archive_runs_system_structure_ssd_and_names_the_others() {
        let dir = tempfile::tempdir().unwrap();
        let ssp = dir.path().join("t.ssp");
        let write = |names: &[&str]| {
            let mut zip = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
            for name in names {
                zip.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
                std::io::Write::write_all(&mut zip, SSD.as_bytes()).unwrap();
            }
            zip.finish().unwrap();
        };
        write(&["SystemStructure.ssd", "Variant.ssd"]);
        let f = SystemFile::open(&ssp).unwrap();
        assert_eq!(f.other_descriptions, ["Variant.ssd"]);
        assert!(
            f.warnings()[0]
                .ends_with("runs SystemStructure.ssd, the archive's system as SSP 1.0 names it; not run: Variant.ssd")
        );
        write(&["Variant.ssd"]);
        let e = SystemFile::open(&ssp).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "no SystemStructure.ssd, the system SSP 1.0 has every archive hold at its root (it holds Variant.ssd)"
            ),
            "{e}"
        );
    }

    #[test]
    fn malformed_files_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.ssd");
        std::fs::write(&path, "<ssd:SystemStructureDescription name=\"x\" version=\"1.0\">").unwrap();
        let e = format!("{:#}", SystemFile::open(&path).unwrap_err());
        assert!(e.contains("bad.ssd is not a readable SSP 1.0 file"), "{e}");
    }

    #[test]
    fn references_that_leave_the_system_are_refused_naming_the_attribute() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("resources")).unwrap();
        std::os::unix::fs::symlink("/etc", dir.path().join("resources/etc")).unwrap();
        for (bad, why) in [
            ("/etc/passwd", "absolute path"),
            ("../x.ssv", "'..'"),
            ("resources/../../x.ssv", "'..'"),
            ("file:///etc/passwd", "not URIs"),
            ("http://example.com/x.fmu", "not URIs"),
            ("resources/etc/passwd", "symbolic link"),
            ("", "not a plain relative path"),
        ] {
            let e = confined(dir.path(), "ParameterBinding source", bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("ParameterBinding source=\"{bad}\" is refused")), "{e}");
            assert!(e.contains(why), "{bad}: {e}");
        }
        let ok = confined(dir.path(), "source", "./resources/A.fmu").unwrap();
        assert_eq!(ok, dir.path().join("resources/A.fmu"));
    }

    #[test]
    fn a_parameter_file_outside_the_system_is_never_read_or_echoed() {
        let dir = tempfile::tempdir().unwrap();
        let secret = dir.path().join("secret.txt");
        std::fs::write(&secret, "root:x:0:0:root").unwrap();
        let sys = dir.path().join("sys");
        std::fs::create_dir(&sys).unwrap();
        for source in [secret.display().to_string(), "../secret.txt".to_string()] {
            let ssd = SSD.replace(
                "<ssd:ParameterBinding><ssd:ParameterValues>",
                &format!("<ssd:ParameterBinding source=\"{source}\"/><ssd:ParameterBinding><ssd:ParameterValues>"),
            );
            std::fs::write(sys.join("t.ssd"), ssd).unwrap();
            let f = SystemFile::open(&sys.join("t.ssd")).unwrap();
            let e = format!("{:#}", f.parameters(&f.description.system.elements.components[0]).unwrap_err());
            assert!(e.contains("is refused") && !e.contains("root:x"), "{e}");
        }
    }
}
