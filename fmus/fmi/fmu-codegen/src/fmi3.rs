//! The FMI 3.0 modelDescription.xml of a model, derived from its checked FMI 2.0 description so
//! that `modeldescriptions/<modelIdentifier>.xml` stays the one source of both.
//!
//! What changes (FMI 3.0 sections 2.4.1 to 2.4.8 against FMI 2.0 sections 2.2.1 to 2.2.8):
//! - `guid` becomes `instantiationToken`; `numberOfEventIndicators` is gone (a Co-Simulation
//!   FMU without event mode has none).
//! - CoSimulation: the `FMUstate` capabilities are spelled `FMUState`,
//!   `providesDirectionalDerivative` is plural; `canInterpolateInputs` (FMI 3.0 has no input
//!   derivatives: intermediate update takes their place), `canRunAsynchronuously` and
//!   `canNotUseMemoryManagementFunctions` are gone; `hasEventMode` and
//!   `providesIntermediateUpdate` are written, both false.
//! - TypeDefinitions: `SimpleType` with a `Real`, `Integer`, `Boolean`, `String` or
//!   `Enumeration` becomes `Float64Type`, `Int32Type`, `BooleanType`, `StringType` or
//!   `EnumerationType`.
//! - ModelVariables: `ScalarVariable` and its type element become one element, `Float64`,
//!   `Int32`, `Boolean`, `String` (whose start is a `<Start value=".."/>` child) or
//!   `Enumeration`; `derivative` names the state by value reference instead of by index.
//!   FMI 2.0's implicit independent variable (`time`, unit `s`) is written explicitly, as FMI 3.0
//!   requires exactly one, with the value reference after the largest one used
//!   ([`independent_value_reference`]).
//! - ModelStructure: `Outputs`, `Derivatives` and `InitialUnknowns` lists of 1-based indices
//!   become `Output`, `ContinuousStateDerivative` and `InitialUnknown` elements naming value
//!   references, dependencies too.
//! - VendorAnnotations are not carried: packaging writes our tool's one (the platform of the
//!   binaries, whose folder FMI 3.0 names differently).
//!
//! Value references must be unique over all variables in FMI 3.0, where FMI 2.0 lets aliases
//! share one; a description with aliases is refused here (ours have none: their references run
//! 0..N-1).

use model_description::{Causality, IntegerType, ModelDescription, RealType, ScalarVariable, SimpleType, Unknowns};
use std::collections::HashMap;
use std::fmt::Write as _;

/// One XML element: its name, its attributes in order, its children.
struct Element {
    name: &'static str,
    attributes: Vec<(&'static str, String)>,
    children: Vec<Element>,
}

impl Element {
    fn new(name: &'static str) -> Self {
        Element { name, attributes: Vec::new(), children: Vec::new() }
    }

    fn attr(mut self, name: &'static str, value: impl ToString) -> Self {
        self.attributes.push((name, value.to_string()));
        self
    }

    fn opt(self, name: &'static str, value: Option<impl ToString>) -> Self {
        match value {
            Some(v) => self.attr(name, v),
            None => self,
        }
    }

    fn opt_float(self, name: &'static str, value: Option<f64>) -> Self {
        self.opt(name, value.map(double))
    }

    fn child(mut self, child: Element) -> Self {
        self.children.push(child);
        self
    }

    fn children(mut self, children: impl IntoIterator<Item = Element>) -> Self {
        self.children.extend(children);
        self
    }

    fn write(&self, out: &mut String, depth: usize) {
        let indent = "  ".repeat(depth);
        write!(out, "{indent}<{}", self.name).unwrap();
        for (name, value) in &self.attributes {
            write!(out, " {name}=\"{}\"", escape(value)).unwrap();
        }
        if self.children.is_empty() {
            out.push_str("/>\n");
            return;
        }
        out.push_str(">\n");
        for c in &self.children {
            c.write(out, depth + 1);
        }
        writeln!(out, "{indent}</{}>", self.name).unwrap();
    }
}

/// Attribute text in double quotes: the XML specials, and the whitespace an attribute's normalisation
/// would turn into spaces, as character references.
fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\n' => s.push_str("&#10;"),
            '\r' => s.push_str("&#13;"),
            '\t' => s.push_str("&#9;"),
            c => s.push(c),
        }
    }
    s
}

/// An `xs:double`: Rust's shortest round-trip form, INF and NaN as XML Schema spells them.
fn double(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "INF".into() } else { "-INF".into() }
    } else {
        format!("{x:?}")
    }
}

/// The FMI spelling of a kind: its Rust name with the first letter in lower case.
fn kind(k: impl std::fmt::Debug) -> String {
    let name = format!("{k:?}");
    let mut chars = name.chars();
    chars.next().map(|c| c.to_ascii_lowercase().to_string() + chars.as_str()).unwrap_or_default()
}

/// The value reference of the independent variable in the FMI 3.0 description: the one FMI 2.0
/// declares, or, where it leaves it implicit, the one after the largest value reference used.
pub fn independent_value_reference(md: &ModelDescription) -> u32 {
    let vars = md.variables();
    match vars.iter().find(|v| v.causality == Causality::Independent) {
        Some(v) => v.value_reference,
        None => vars.iter().map(|v| v.value_reference + 1).max().unwrap_or(0),
    }
}

/// The FMI 3.0 modelDescription.xml of a checked FMI 2.0 description with a CoSimulation
/// element. Panics on what FMI 3.0 cannot say the same way: aliases (value references shared).
pub fn model_description(md: &ModelDescription) -> String {
    let vars = md.variables();
    let mut seen = HashMap::new();
    for v in vars {
        if let Some(other) = seen.insert(v.value_reference, &v.name) {
            panic!(
                "'{other}' and '{}' share value reference {}: FMI 3.0 writes aliases as <Alias> of one variable, which this generator does not",
                v.name, v.value_reference
            );
        }
    }
    // FMI 2.0's 1-based index into ModelVariables becomes the variable's value reference.
    let vr = |index: usize| vars[index - 1].value_reference;
    let cs = md.co_simulation.as_ref().expect("checked: a CoSimulation element");

    let mut root = Element::new("fmiModelDescription")
        .attr("fmiVersion", "3.0")
        .attr("modelName", &md.model_name)
        .attr("instantiationToken", &md.guid)
        .opt("description", md.description.as_ref())
        .opt("author", md.author.as_ref())
        .opt("version", md.version.as_ref())
        .opt("copyright", md.copyright.as_ref())
        .opt("license", md.license.as_ref())
        .opt("generationTool", md.generation_tool.as_ref())
        .opt("generationDateAndTime", md.generation_date_and_time.as_ref())
        .opt("variableNamingConvention", md.variable_naming_convention.as_ref());
    root = root.child(
        Element::new("CoSimulation")
            .attr("modelIdentifier", &cs.model_identifier)
            .attr("needsExecutionTool", cs.needs_execution_tool)
            .attr("canBeInstantiatedOnlyOncePerProcess", cs.can_be_instantiated_only_once_per_process)
            .attr("canGetAndSetFMUState", cs.can_get_and_set_fmu_state)
            .attr("canSerializeFMUState", cs.can_serialize_fmu_state)
            .attr("providesDirectionalDerivatives", cs.provides_directional_derivative)
            .attr("canHandleVariableCommunicationStepSize", cs.can_handle_variable_communication_step_size)
            .attr("maxOutputDerivativeOrder", cs.max_output_derivative_order)
            .attr("providesIntermediateUpdate", false)
            .attr("hasEventMode", false),
    );
    let implicit_time = !md.variables().iter().any(|v| v.causality == Causality::Independent);
    let has_seconds = md.unit_definitions.iter().flat_map(|u| &u.units).any(|u| u.name == "s");
    let units = md.unit_definitions.iter().flat_map(|u| &u.units);
    let mut units: Vec<Element> = units
        .map(|u| {
            let base = u.base_unit.as_ref().map(|b| {
                let exponents = [
                    ("kg", b.kg),
                    ("m", b.m),
                    ("s", b.s),
                    ("A", b.a),
                    ("K", b.k),
                    ("mol", b.mol),
                    ("cd", b.cd),
                    ("rad", b.rad),
                ];
                let mut e = Element::new("BaseUnit");
                for (name, x) in exponents.into_iter().filter(|(_, x)| *x != 0) {
                    e = e.attr(name, x);
                }
                e.opt_float("factor", (b.factor != 1.0).then_some(b.factor))
                    .opt_float("offset", (b.offset != 0.0).then_some(b.offset))
            });
            let display = u.display_units.iter().map(|d| {
                Element::new("DisplayUnit")
                    .attr("name", &d.name)
                    .opt_float("factor", (d.factor != 1.0).then_some(d.factor))
                    .opt_float("offset", (d.offset != 0.0).then_some(d.offset))
            });
            Element::new("Unit").attr("name", &u.name).children(base).children(display)
        })
        .collect();
    // The independent variable written below is in seconds, a unit the FMI 2.0 description need
    // not define when none of its own variables uses it.
    if implicit_time && !has_seconds {
        units.push(Element::new("Unit").attr("name", "s").child(Element::new("BaseUnit").attr("s", 1)));
    }
    if !units.is_empty() {
        root = root.child(Element::new("UnitDefinitions").children(units));
    }
    let types: Vec<Element> = md.type_definitions.iter().flat_map(|t| &t.simple_types).map(simple_type).collect();
    if !types.is_empty() {
        root = root.child(Element::new("TypeDefinitions").children(types));
    }
    let categories: Vec<Element> = md
        .log_categories
        .iter()
        .flat_map(|c| &c.categories)
        .map(|c| Element::new("Category").attr("name", &c.name).opt("description", c.description.as_ref()))
        .collect();
    if !categories.is_empty() {
        root = root.child(Element::new("LogCategories").children(categories));
    }
    if let Some(d) = &md.default_experiment {
        root = root.child(
            Element::new("DefaultExperiment")
                .opt_float("startTime", d.start_time)
                .opt_float("stopTime", d.stop_time)
                .opt_float("tolerance", d.tolerance)
                .opt_float("stepSize", d.step_size),
        );
    }
    let mut variables: Vec<Element> = vars.iter().map(|v| variable(v, &vr)).collect();
    if implicit_time {
        assert!(
            md.variable("time").is_none(),
            "a variable is called 'time' but is not the independent variable, which FMI 3.0 needs declared (FMI 2.0 calls the implicit one 'time')"
        );
        variables.push(
            Element::new("Float64")
                .attr("name", "time")
                .attr("valueReference", independent_value_reference(md))
                .attr("description", "Simulation time: the independent variable, implicit in the FMI 2.0 description")
                .attr("causality", "independent")
                .attr("variability", "continuous")
                .attr("unit", "s"),
        );
    }
    root = root.child(Element::new("ModelVariables").children(variables));
    let ms = &md.model_structure;
    let unknowns = |name: &'static str, list: &Option<Unknowns>| -> Vec<Element> {
        list.iter()
            .flat_map(|u| &u.unknowns)
            .map(|u| {
                let deps = u.dependencies.as_ref().map(|d| {
                    let refs: Vec<String> = d
                        .split_whitespace()
                        .map(|i| vr(i.parse().expect("checked: a variable index")).to_string())
                        .collect();
                    refs.join(" ")
                });
                Element::new(name)
                    .attr("valueReference", vr(u.index))
                    .opt("dependencies", deps)
                    .opt("dependenciesKind", u.dependencies_kind.as_ref())
            })
            .collect()
    };
    root = root.child(
        Element::new("ModelStructure")
            .children(unknowns("Output", &ms.outputs))
            .children(unknowns("ContinuousStateDerivative", &ms.derivatives))
            .children(unknowns("InitialUnknown", &ms.initial_unknowns)),
    );
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    root.write(&mut out, 0);
    out
}

/// The attributes a Float64 variable shares with a Float64Type.
fn real(e: Element, r: &RealType) -> Element {
    e.opt("quantity", r.quantity.as_ref())
        .opt("unit", r.unit.as_ref())
        .opt("displayUnit", r.display_unit.as_ref())
        .opt("relativeQuantity", r.relative_quantity)
        .opt("unbounded", r.unbounded)
        .opt_float("min", r.min)
        .opt_float("max", r.max)
        .opt_float("nominal", r.nominal)
}

/// The attributes an Int32 or Enumeration variable shares with an Int32Type.
fn integer(e: Element, i: &IntegerType) -> Element {
    e.opt("quantity", i.quantity.as_ref()).opt("min", i.min).opt("max", i.max)
}

/// A 2.0 `SimpleType` as the 3.0 type definition of the same base type.
fn simple_type(t: &SimpleType) -> Element {
    let named = |name| Element::new(name).attr("name", &t.name).opt("description", t.description.as_ref());
    if let Some(r) = &t.real {
        real(named("Float64Type"), r)
    } else if let Some(i) = &t.integer {
        integer(named("Int32Type"), i)
    } else if t.boolean.is_some() {
        named("BooleanType")
    } else if t.string.is_some() {
        named("StringType")
    } else if let Some(e) = &t.enumeration {
        named("EnumerationType").opt("quantity", e.quantity.as_ref()).children(e.items.iter().map(|i| {
            Element::new("Item").attr("name", &i.name).attr("value", i.value).opt("description", i.description.as_ref())
        }))
    } else {
        panic!("SimpleType '{}' declares no type element", t.name)
    }
}

/// A 2.0 `ScalarVariable` as the 3.0 variable element of its base type.
fn variable(v: &ScalarVariable, vr: &impl Fn(usize) -> u32) -> Element {
    let common = |name| {
        Element::new(name)
            .attr("name", &v.name)
            .attr("valueReference", v.value_reference)
            .opt("description", v.description.as_ref())
            .attr("causality", kind(v.causality))
            .attr("variability", kind(v.variability))
            .opt("initial", v.initial.map(kind))
    };
    if let Some(r) = &v.real {
        real(common("Float64").opt("declaredType", r.declared_type.as_ref()), r)
            .opt_float("start", r.start)
            .opt("derivative", r.derivative.map(|state| vr(state as usize)))
    } else if let Some(i) = &v.integer {
        integer(common("Int32").opt("declaredType", i.declared_type.as_ref()), i).opt("start", i.start)
    } else if let Some(b) = &v.boolean {
        common("Boolean").opt("declaredType", b.declared_type.as_ref()).opt("start", b.start)
    } else if let Some(s) = &v.string {
        let start = s.start.as_ref().map(|s| Element::new("Start").attr("value", s));
        common("String").opt("declaredType", s.declared_type.as_ref()).children(start)
    } else if let Some(e) = &v.enumeration {
        integer(common("Enumeration").opt("declaredType", e.declared_type.as_ref()), e).opt("start", e.start)
    } else {
        panic!("checked: variable '{}' has a type element", v.name)
    }
}
