//! Reading a system: its file, its FMUs and every value it binds, all checked before any FMU's
//! code runs; and the identity of what a run reads.

use super::*;
use crate::fmu::Declaration;

/// A component before its FMU's code is loaded: everything the system file says of it, checked.
struct Planned {
    name: String,
    fmu: Arc<Fmu>,
    parameters: Vec<(Variable, Value)>,
}

/// Checks a value for a variable against its type, causality and declared range, and adds it to
/// `parameters` (replacing an earlier value of the same variable).
fn bind_checked(
    parameters: &mut Vec<(Variable, Value)>,
    component: usize,
    component_name: &str,
    fmu: &Fmu,
    name: &str,
    value: Value,
) -> Result<()> {
    let v = fmu.variable(name).within(|| format!("parameter {component_name}.{name}"))?;
    let t = v.r#type;
    // A file's value is of its own type: SSP's Real for every float, Integer for every integer.
    let same_kind = |a: Type, b: Type| {
        a == b || (a.integer_range().is_some() && b.integer_range().is_some()) || (float(a) && float(b))
    };
    if !same_kind(value.natural_type(), t) {
        fail!(
            Setting,
            "parameter {component_name}.{name}: a {} value for a{} {} variable",
            value.natural_type().name(),
            setting::article(t),
            t.name()
        );
    }
    let value = value.to_type(t).within(|| format!("parameter {component_name}.{name}"))?;
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        fail!(Setting, "parameter {component_name}.{name}: a {:?} variable cannot be given a value", v.causality);
    }
    if v.structural {
        fail!(
            Setting,
            "parameter {component_name}.{name}: a structural parameter, which this master keeps at its start value \
             (it would be set in Configuration Mode)"
        );
    }
    if v.is_array() {
        fail!(Setting, "parameter {component_name}.{name}: an array; this master sets scalars only");
    }
    if !v.items.is_empty()
        && let Some(i) = value.integer()
        && !v.items.iter().any(|&item| i128::from(item) == i)
    {
        fail!(
            Setting,
            "parameter {component_name}.{name}: {i} is not an item of its enumeration type{} (items: {})",
            v.declared_type.as_deref().map(|d| format!(" '{}'", shown_name(d))).unwrap_or_default(),
            shown_items(&v.items)
        );
    }
    if let Some(x) = value.number().filter(|_| !matches!(value, Value::Boolean(_))) {
        let (min, max) = v.range;
        if !x.is_finite() || x < min || x > max {
            fail!(Setting, "parameter {component_name}.{name}: value {x} lies outside [{min}, {max}] or is not finite");
        }
    }
    let var = v.variable(component);
    parameters.retain(|(p, _)| *p != var);
    parameters.push((var, value));
    Ok(())
}

/// A name from a file, cut short for a message.
fn shown_name(name: &str) -> String {
    const MOST: usize = 64;
    match name.char_indices().nth(MOST) {
        Some((at, _)) => format!("{}... ({} bytes more)", &name[..at], name.len() - at),
        None => name.to_string(),
    }
}

/// An enumeration's item values for a message, the first few of many.
fn shown_items(items: &[i64]) -> String {
    const MOST: usize = 12;
    let first: Vec<String> = items.iter().take(MOST).map(i64::to_string).collect();
    match items.len().checked_sub(MOST).filter(|&more| more > 0) {
        Some(more) => format!("{} and {more} more", first.join(", ")),
        None => first.join(", "),
    }
}

/// [`bind_checked`] of a value a caller gives (a [`Setting`]), converted to the variable's type
/// where that is exact.
pub(super) fn bind_given(
    parameters: &mut Vec<(Variable, Value)>,
    component: usize,
    component_name: &str,
    fmu: &Fmu,
    name: &str,
    value: &Value,
) -> Result<()> {
    let t = fmu.variable(name)?.r#type;
    let value = value.to_type(t).within(|| format!("set {component_name}.{name}"))?;
    bind_checked(parameters, component, component_name, fmu, name, value)
}

/// The variable `name` of `fmu` that a system file names (a connector).
/// An element of an array (`name[i,j]`) is a connector too.
fn connector_variable<'f>(fmu: &'f Fmu, name: &str) -> Result<std::borrow::Cow<'f, Declaration>> {
    fmu.variable_or_element(name).map_err(|e| match e {
        Error::Setting(m) => Error::SystemFile(m),
        other => other,
    })
}

fn float(t: Type) -> bool {
    matches!(t, Type::Float64 | Type::Float32)
}

/// The SSP connector type of a variable type: SSP 1.0 has Real, Integer, Boolean, String,
/// Enumeration and Binary, and FMI 3.0's floats and integers of every width are its Real and Integer.
pub(super) fn connector_type(t: Type) -> &'static str {
    if float(t) {
        "Real"
    } else if t.integer_range().is_some() && !matches!(t, Type::Enumeration32 | Type::Enumeration64) {
        "Integer"
    } else {
        t.name()
    }
}

/// Applies the callers' settings, checked as the file's own values are. A variable given two
/// values (`--set p=1 --set p=2`, or a name and its alias) is refused: which was meant is not
/// for the master to guess.
fn apply(planned: &mut [Planned], settings: &[Setting]) -> Result<()> {
    let mut given: Vec<(Variable, String)> = Vec::new();
    for s in settings {
        let Some(ci) = planned.iter().position(|p| p.name == s.component) else {
            fail!(Setting, "set {}: the system has no component '{}'", s.path(), s.component)
        };
        let p = &mut planned[ci];
        bind_given(&mut p.parameters, ci, &p.name, &p.fmu, &s.variable, &s.value)?;
        let var = p.fmu.variable(&s.variable)?.variable(ci);
        if let Some((_, first)) = given.iter().find(|(v, _)| *v == var) {
            fail!(Setting, "set {}: given twice (first as {first}); give each variable one value", s.path());
        }
        given.push((var, shown_name(&s.to_string())));
    }
    Ok(())
}

/// Loads the binaries of checked components (their code runs from here on) and instantiates them.
fn instantiate(planned: Vec<Planned>) -> Result<Vec<Component>> {
    planned
        .into_iter()
        .map(|p| {
            p.fmu.load().within(|| format!("component '{}'", p.name))?;
            let instance = p.fmu.instantiate(&p.name, false).within(|| format!("component '{}'", p.name))?;
            Ok(Component { name: p.name, fmu: p.fmu, instance, parameters: p.parameters })
        })
        .collect()
}

impl System {
    /// Loads a `.ssd` or `.ssp` with the callers' `settings` over the values the file binds.
    ///
    /// Everything is checked before any FMU's code runs: every path the file names stays inside
    /// the system, every model description is read, and connectors, connections, parameter names,
    /// types and ranges are checked against them; only then are the binaries loaded and
    /// instantiated. A component whose FMU is missing from the system is an error, unless
    /// `fmu_dirs` (the user's `--fmu-dir`) holds a file of that name, which is then used and
    /// named on stderr.
    ///
    /// With [`Conformance::Lenient`] an FMU whose description breaks only rules the master does
    /// not act on runs, and each rule is one line of [`System::warnings`].
    pub fn load(path: &Path, fmu_dirs: &[PathBuf], settings: &[Setting], conformance: Conformance) -> Result<System> {
        let file = SystemFile::open(path)?;
        let d = &file.description;
        let mut warnings = file.warnings();
        let mut fmus: HashMap<PathBuf, Arc<Fmu>> = HashMap::new();
        let mut planned: Vec<Planned> = Vec::new();
        let mut index = HashMap::new();
        for c in &d.system.elements.components {
            if index.insert(c.name.clone(), planned.len()).is_some() {
                fail!(SystemFile, "{}: component name '{}' is used twice", path.display(), c.name);
            }
            if c.kind.as_deref().is_some_and(|k| k != "application/x-fmu-sharedlibrary") {
                fail!(SystemFile, "component '{}': type '{}' is not an FMU", c.name, c.kind.as_deref().unwrap_or(""));
            }
            let source = resolve(&file.root, &c.source, fmu_dirs).within(|| format!("component '{}'", c.name))?;
            let fmu = match fmus.get(&source) {
                Some(f) => f.clone(),
                None => {
                    // An FMU unpacked from the archive is named by its place there, not its temporary path.
                    let shown = match (&file.unpacked, source.strip_prefix(&file.root)) {
                        (Some(_), Ok(inside)) => format!("{}:{}", path.display(), inside.display()),
                        _ => source.display().to_string(),
                    };
                    let f = Arc::new(
                        Fmu::read_as(&source, &shown, conformance).within(|| format!("component '{}'", c.name))?,
                    );
                    warnings.extend(f.warning_lines());
                    fmus.insert(source.clone(), f.clone());
                    f
                }
            };
            planned.push(Planned { name: c.name.clone(), fmu, parameters: Vec::new() });
        }

        // Connectors: each must be a variable of the FMU with that causality and type.
        // Every declared input connector, with the value it sets (aliases set one value).
        let mut inputs: Vec<(usize, String, (Type, u32))> = Vec::new();
        for (ci, c) in d.system.elements.components.iter().enumerate() {
            for k in &c.connectors.connectors {
                let v = connector_variable(&planned[ci].fmu, &k.name)
                    .within(|| format!("connector {}.{}", c.name, k.name))?;
                let causality = match k.kind.as_str() {
                    "input" => Causality::Input,
                    "output" => Causality::Output,
                    "parameter" => Causality::Parameter,
                    "calculatedParameter" => Causality::CalculatedParameter,
                    other => fail!(SystemFile, "connector {}.{}: kind '{other}' is not supported", c.name, k.name),
                };
                if v.causality != causality {
                    fail!(
                        SystemFile,
                        "connector {}.{} is declared {}, but the FMU's variable is {:?}",
                        c.name,
                        k.name,
                        k.kind,
                        v.causality
                    );
                }
                if let Some(declared) = k.declared_type() {
                    let actual = connector_type(v.r#type);
                    if declared != actual {
                        fail!(
                            SystemFile,
                            "connector {}.{} is declared {declared}, but the FMU's variable is {actual}",
                            c.name,
                            k.name,
                        );
                    }
                }
                if causality == Causality::Input {
                    inputs.push((ci, k.name.clone(), (v.r#type.reference_space(), v.value_reference)));
                }
            }
        }
        let mut connections = Vec::new();
        let mut connected: HashMap<(usize, Type, u32), String> = HashMap::new();
        // The system's own connectors, each with the component variables it joins.
        let mut boundary: Vec<Boundary> = Vec::new();
        for k in &d.system.connectors.connectors {
            let causality = match k.kind.as_str() {
                "input" => Causality::Input,
                "output" => Causality::Output,
                "parameter" => Causality::Parameter,
                other => fail!(SystemFile, "system connector {}: kind '{other}' is not supported", k.name),
            };
            if boundary.iter().any(|b| b.name == k.name) {
                fail!(SystemFile, "system connector {} is declared twice", k.name);
            }
            boundary.push(Boundary { name: k.name.clone(), causality, variables: Vec::new() });
        }
        for conn in &d.system.connections.connections {
            let what = format!("connection {}", conn.shown());
            let endpoint = |element: &str, connector: &str| -> Result<(usize, std::borrow::Cow<'_, Declaration>)> {
                let Some(&ci) = index.get(element) else { fail!(SystemFile, "{what}: no component '{element}'") };
                let declared =
                    d.system.elements.components[ci].connectors.connectors.iter().any(|k| k.name == connector);
                if !declared {
                    fail!(SystemFile, "{what}: {element} declares no connector '{connector}'");
                }
                connector_variable(&planned[ci].fmu, connector).map(|v| (ci, v))
            };
            let (start, end) = match (&conn.start_element, &conn.end_element) {
                (Some(start), Some(end)) => (start, end),
                (None, None) => fail!(SystemFile, "{what}: joins two of the system's own connectors"),
                (None, Some(end)) => {
                    // A system input or parameter into the components' own.
                    let Some(b) = boundary.iter_mut().find(|b| b.name == conn.start_connector) else {
                        fail!(SystemFile, "{what}: the system declares no connector '{}'", conn.start_connector)
                    };
                    let (ti, tv) = endpoint(end, &conn.end_connector)?;
                    if b.causality == Causality::Output || tv.causality != b.causality || tv.element.is_some() {
                        fail!(
                            SystemFile,
                            "{what}: a system {:?} connector can only set a whole component {:?} ({} is {:?})",
                            b.causality,
                            b.causality,
                            conn.end_connector,
                            tv.causality
                        );
                    }
                    if let Some(first) =
                        connected.insert((ti, tv.r#type.reference_space(), tv.value_reference), what.clone())
                    {
                        fail!(SystemFile, "{what}: {end}.{} is already set by {first}", conn.end_connector);
                    }
                    b.variables.push(tv.variable(ti));
                    continue;
                }
                (Some(start), None) => {
                    // A component output out of the system.
                    let Some(b) = boundary.iter_mut().find(|b| b.name == conn.end_connector) else {
                        fail!(SystemFile, "{what}: the system declares no connector '{}'", conn.end_connector)
                    };
                    let (fi, fv) = endpoint(start, &conn.start_connector)?;
                    if b.causality != Causality::Output || fv.causality != Causality::Output {
                        fail!(SystemFile, "{what}: only a component output can feed a system output connector");
                    }
                    if !b.variables.is_empty() {
                        fail!(SystemFile, "{what}: system output {} is already fed by another output", b.name);
                    }
                    b.variables.push(fv.variable(fi));
                    continue;
                }
            };
            let (fi, fv) = endpoint(start, &conn.start_connector)?;
            let (ti, tv) = endpoint(end, &conn.end_connector)?;
            if !matches!(fv.causality, Causality::Output | Causality::CalculatedParameter) {
                fail!(
                    SystemFile,
                    "{what}: the start must be an output, {} is {:?}",
                    conn.start_connector,
                    fv.causality
                );
            }
            if tv.causality != Causality::Input {
                fail!(SystemFile, "{what}: the end must be an input, {} is {:?}", conn.end_connector, tv.causality);
            }
            if tv.element.is_some() {
                // FMI 3.0 sets an array whole (section 2.2.6.2): one element alone cannot be set.
                fail!(SystemFile, "{what}: the end is one element of an array input; connect the whole array");
            }
            let (ft, tt) = (fv.r#type, tv.r#type);
            if !ft.converts_exactly_to(tt) {
                let lossy = connector_type(ft) == connector_type(tt);
                fail!(
                    SystemFile,
                    "{what}: type mismatch, {} to {}{}",
                    ft.name(),
                    tt.name(),
                    if lossy {
                        " (not every value of the first is one of the second, and SSP allows only exact conversions)"
                    } else {
                        ""
                    }
                );
            }
            if fv.shape != tv.shape {
                fail!(SystemFile, "{what}: the ends hold {:?} and {:?} values", fv.shape, tv.shape);
            }
            // Aliases are one value: connecting two of their names sets it twice.
            if let Some(first) = connected.insert((ti, tt.reference_space(), tv.value_reference), what.clone()) {
                fail!(SystemFile, "{what}: input {end}.{} is already set by {first}", conn.end_connector);
            }
            let (fv, tv) = (&*fv, &*tv);
            let continuous_real = |v: &Declaration| {
                v.r#type == Type::Float64
                    && !v.is_array()
                    && v.variability == model_description::Variability::Continuous
            };
            let derivatives = continuous_real(fv)
                && continuous_real(tv)
                && planned[fi].fmu.max_output_derivative_order >= 1
                && planned[ti].fmu.can_interpolate_inputs;
            connections.push(Connection { from: fv.variable(fi), to: tv.variable(ti), derivatives });
        }
        let joined_nothing: Vec<&str> =
            boundary.iter().filter(|b| b.variables.is_empty()).map(|b| b.name.as_str()).collect();
        if !joined_nothing.is_empty() {
            warnings.push(format!(
                "{}: system connectors joined to no component: {}",
                path.display(),
                joined_nothing.join(", ")
            ));
        }
        let mut unconnected: Vec<String> = inputs
            .iter()
            .filter(|(ci, _, (t, vr))| !connected.contains_key(&(*ci, *t, *vr)))
            .map(|(ci, name, _)| format!("{}.{name}", planned[*ci].name))
            .collect();
        // SSP 1.0 lets an input connector stay unconnected (it keeps its start value); said, since
        // it is more often a wiring slip than meant.
        if !unconnected.is_empty() {
            unconnected.sort();
            warnings.push(format!(
                "{}: input connectors without a connection keep their start values: {}",
                path.display(),
                unconnected.join(", ")
            ));
        }

        let mut read: Vec<PathBuf> = vec![path.to_path_buf()];
        read.extend(fmus.keys().cloned());
        for (ci, c) in d.system.elements.components.iter().enumerate() {
            let (values, files) = file.parameters(c)?;
            read.extend(files);
            for (name, value) in values {
                let p = &mut planned[ci];
                bind_checked(&mut p.parameters, ci, &p.name, &p.fmu, &name, value)?;
            }
        }
        apply(&mut planned, settings)?;
        let components = instantiate(planned)?;
        let experiment = d.default_experiment.as_ref();
        Ok(System {
            name: d.system.name.clone(),
            components,
            connections,
            boundary,
            start_time: experiment.and_then(|e| e.start_time).unwrap_or(0.0),
            stop_time: experiment.and_then(|e| e.stop_time),
            step_size: experiment.and_then(|e| e.step_size()),
            input_derivatives: false,
            warnings: warnings.iter().map(|w| crate::bounded(w)).collect(),
            inputs: read,
            _archive: file.unpacked,
        })
    }

    /// A system of one FMU, named after its model identifier, with the FMU's default experiment
    /// and the `settings` (their component the model identifier), checked before it is loaded.
    pub fn single(path: &Path, settings: &[Setting], conformance: Conformance) -> Result<System> {
        let fmu = Arc::new(Fmu::read(path, conformance)?);
        let warnings = fmu.warning_lines();
        let name = fmu.model_identifier.clone();
        let experiment = fmu.default_experiment.clone();
        let mut planned = vec![Planned { name: name.clone(), fmu, parameters: Vec::new() }];
        apply(&mut planned, settings)?;
        Ok(System {
            name,
            components: instantiate(planned)?,
            connections: Vec::new(),
            boundary: Vec::new(),
            start_time: experiment.start_time.unwrap_or(0.0),
            stop_time: experiment.stop_time,
            step_size: experiment.step_size,
            input_derivatives: false,
            warnings: warnings.iter().map(|w| crate::bounded(w)).collect(),
            inputs: vec![path.to_path_buf()],
            _archive: None,
        })
    }
}

/// What defines a system's runs, as a text that differs whenever they may: the SHA-256 of every
/// file it is read from, in order (the `.ssp`, which holds its FMUs; or the `.ssd` with each FMU
/// and parameter file it names, as [`System::load`] would take them), read without loading any
/// FMU. A campaign's results file records it, and a resume with another system is refused.
pub fn identity(path: &Path, fmu_dirs: &[PathBuf]) -> Result<String> {
    use sha2::Digest as _;
    let mut files = vec![path.to_path_buf()];
    // What is not an archive is read as a bare .ssd, as System::load reads it.
    if !path.extension().is_some_and(|e| e == "ssp" || e == "fmu") {
        let file = SystemFile::open(path)?;
        for c in &file.description.system.elements.components {
            files.push(resolve_quietly(&file.root, &c.source, fmu_dirs).within(|| format!("component '{}'", c.name))?);
            for b in &c.parameter_bindings.bindings {
                if let Some(source) = &b.source {
                    files.push(crate::ssp::confined(&file.root, "ParameterBinding source", source)?);
                }
            }
        }
    }
    let mut all = sha2::Sha256::new();
    for f in &files {
        let mut hasher = sha2::Sha256::new();
        let cannot_read = || Error::io(format!("cannot read {}", f.display()));
        let mut reader = std::fs::File::open(f).map_err(cannot_read())?;
        std::io::copy(&mut reader, &mut hasher).map_err(cannot_read())?;
        all.update(hasher.finalize());
    }
    Ok(format!("sha256:{:x}", all.finalize()))
}

/// [`resolve`] without saying where a component's FMU came from.
fn resolve_quietly(root: &Path, source: &str, fmu_dirs: &[PathBuf]) -> Result<PathBuf> {
    let inside = crate::ssp::confined(root, "Component source", source)?;
    if inside.is_file() {
        return Ok(inside);
    }
    let Some(name) = Path::new(source).file_name() else { fail!(SystemFile, "source '{source}' names no file") };
    fmu_dirs.iter().map(|d| d.join(name)).find(|p| p.is_file()).ok_or_else(|| {
        Error::SystemFile(format!("FMU '{source}' is not in the system (give --fmu-dir to take it from a directory)"))
    })
}

/// The FMU a component's `source` names: inside the system, or (only when the user gave
/// `fmu_dirs`) a file of the same name there, which is then said on stderr.
fn resolve(root: &Path, source: &str, fmu_dirs: &[PathBuf]) -> Result<PathBuf> {
    let found = resolve_quietly(root, source, fmu_dirs)?;
    if !found.starts_with(root) {
        eprintln!("note: '{source}' is not in the system; using {} from --fmu-dir", found.display());
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An FMI 2.0 FMU whose binary is never loaded (the settings are refused before): a Real
    /// parameter `p` and an Enumeration parameter `mode` of items 1 and 3.
    fn fmu(dir: &Path) -> PathBuf {
        const MD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{m}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="M"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="a" value="1"/><Item name="c" value="3"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
        let path = dir.join("M.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        for (name, bytes) in [("modelDescription.xml", MD.as_bytes()), ("binaries/linux64/M.so", b"not loaded")] {
            zip.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
            std::io::Write::write_all(&mut zip, bytes).unwrap();
        }
        zip.finish().unwrap();
        path
    }

    fn refused(path: &Path, settings: &[&str]) -> String {
        let settings: Vec<Setting> = settings.iter().map(|s| s.parse().unwrap()).collect();
        match System::single(path, &settings, Conformance::Lenient) {
            Err(Error::Setting(m)) => m,
            Err(other) => panic!("{settings:?}: not a setting's error: {other}"),
            Ok(_) => panic!("{settings:?} accepted"),
        }
    }

    #[test]
    fn an_enumeration_takes_only_its_items() {
        let dir = tempfile::tempdir().unwrap();
        let path = fmu(dir.path());
        let e = refused(&path, &["M.mode=2"]);
        assert_eq!(e, "parameter M.mode: 2 is not an item of its enumeration type 'Mode' (items: 1, 3)");
        // An item passes the settings, and the run goes on to the binary (not one here).
        let settings = ["M.mode=3".parse().unwrap()];
        let e = System::single(&path, &settings, Conformance::Lenient).err().unwrap();
        assert!(matches!(e, Error::Fmu(_) | Error::Call { .. }), "{e}");
    }

    #[test]
    fn a_variable_set_twice_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = fmu(dir.path());
        let e = refused(&path, &["M.p=1", "M.mode=1", "M.p=2"]);
        assert_eq!(e, "set M.p: given twice (first as M.p=1); give each variable one value");
    }
}
