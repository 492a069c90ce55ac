//! Turns one `modeldescriptions/<modelIdentifier>.xml` into Rust: a variables struct with a
//! field per variable, its start values, value-reference constants and the table the FMI export
//! layer checks calls against. The XML stays the single source of truth; a description that is
//! inconsistent fails the build with every problem named.

#![forbid(unsafe_code)]
pub mod fmi3;

use model_description::{BaseType, ModelDescription, ScalarVariable, Start};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Log categories the export layer writes in, so every description must declare them.
const REQUIRED_CATEGORIES: [&str; 2] = ["logStatusError", "logCalls"];

/// Generates `$OUT_DIR/variables.rs` for the model `model_identifier` from
/// `modeldescriptions/<model_identifier>.xml`: the variables struct, its start values, the
/// value-reference constants, the table the export layer checks calls against, and the files
/// packaging puts into the `.fmu`, with the FMI 3.0 description derived from the FMI 2.0 one
/// ([`fmi3`]) in `$OUT_DIR/modelDescription3.xml`. Called from a build script; a description that breaks a rule
/// of the standard or of this project panics with every problem named, which fails the build.
pub fn variables(model_identifier: &str) {
    // The descriptions live at the workspace root, beside the FMUs' documentation fragments.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../modeldescriptions")
        .canonicalize()
        .expect("modeldescriptions/ at the workspace root");
    let file = dir.join(format!("{model_identifier}.xml"));
    println!("cargo:rerun-if-changed={}", file.display());
    let xml = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()));
    let md = ModelDescription::parse_checked(&xml).map_err(|e| e.problems()).and_then(|md| {
        let mut p = project_rules(&md, &file);
        match fmi3::Extension::parse(&xml, &md) {
            Ok(ext) if p.is_empty() => return Ok((md, ext)),
            Ok(_) => {}
            Err(problems) => p.extend(problems),
        }
        Err(p)
    });
    let (md, ext) = md.unwrap_or_else(|problems| {
        panic!("inconsistent model description {}:\n  - {}", file.display(), problems.join("\n  - "))
    });
    let doc = dir.join(format!("{model_identifier}.html"));
    println!("cargo:rerun-if-changed={}", doc.display());
    let mut code = generate(&md, &ext);
    let doc_expr =
        if doc.exists() { format!("include_str!({:?})", doc.display().to_string()) } else { "\"\"".to_string() };
    writeln!(code, "\n/// `modeldescriptions/{model_identifier}.xml`, verbatim.").unwrap();
    writeln!(code, "pub const MODEL_DESCRIPTION: &str = include_str!({:?});", file.display().to_string()).unwrap();
    writeln!(code, "/// `modeldescriptions/{model_identifier}.html`, the model's documentation fragment.").unwrap();
    writeln!(code, "pub const DOCUMENTATION: &str = {doc_expr};").unwrap();
    writeln!(code, "/// The cdylib cargo builds for the model crate, named after the identifier in snake case.")
        .unwrap();
    writeln!(code, "pub const LIBRARY: &str = \"lib{}.so\";", snake_case(model_identifier)).unwrap();
    writeln!(code, "/// The FMI 3.0 modelDescription.xml, derived from `modeldescriptions/{model_identifier}.xml`.")
        .unwrap();
    writeln!(
        code,
        "pub const MODEL_DESCRIPTION_3: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/modelDescription3.xml\"));"
    )
    .unwrap();
    writeln!(code, "/// The value reference of the independent variable `time` in the FMI 3.0 description.").unwrap();
    writeln!(code, "pub const TIME_VALUE_REFERENCE_3: u32 = {};", fmi3::independent_value_reference(&md, &ext))
        .unwrap();
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    std::fs::write(out.join("modelDescription3.xml"), fmi3::model_description(&md, &ext))
        .expect("write FMI 3.0 description");
    std::fs::write(out.join("variables.rs"), code).expect("write generated code");
}

/// Conventions of this project on top of the standard's rules.
fn project_rules(md: &ModelDescription, file: &Path) -> Vec<String> {
    let mut p = Vec::new();
    let id = &md.co_simulation.as_ref().expect("checked").model_identifier;
    if file.file_stem().and_then(|s| s.to_str()) != Some(id.as_str()) {
        p.push(format!("file name must be the modelIdentifier: {id}.xml"));
    }
    for (i, v) in md.variables().iter().enumerate() {
        if v.value_reference as usize != i {
            p.push(format!(
                "variable '{}' has value reference {} but is variable {i} (0-based); value references must run 0..N-1 in document order",
                v.name, v.value_reference
            ));
        }
        let ident = v.name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && v.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !ident {
            p.push(format!("variable name '{}' must be a snake_case identifier", v.name));
        }
        if v.description.as_deref().unwrap_or("").trim().is_empty() {
            p.push(format!("variable '{}' has no description", v.name));
        }
        if v.real.as_ref().is_some_and(|r| r.unit.is_none() && r.declared_type.is_none()) {
            p.push(format!("Real variable '{}' has no unit (write unit=\"1\" for a ratio)", v.name));
        }
    }
    // A unit no variable uses is one a reader looks for and never finds (tool vendors flag it).
    let variable_units = md.variables().iter().filter_map(|v| v.real.as_ref()?.unit.as_deref());
    let type_units =
        md.type_definitions.iter().flat_map(|t| &t.simple_types).filter_map(|t| t.real.as_ref()?.unit.as_deref());
    let used: Vec<&str> = variable_units.chain(type_units).collect();
    for u in md.unit_definitions.iter().flat_map(|u| &u.units) {
        if !used.contains(&u.name.as_str()) {
            p.push(format!("unit '{}' is defined but used by no variable or type", u.name));
        }
    }
    let categories: Vec<&str> =
        md.log_categories.iter().flat_map(|c| c.categories.iter().map(|c| c.name.as_str())).collect();
    for c in REQUIRED_CATEGORIES {
        if !categories.contains(&c) {
            p.push(format!("LogCategories must declare '{c}'"));
        }
    }
    if md.default_experiment.is_none() {
        p.push("DefaultExperiment is missing".to_string());
    }
    p
}

fn snake_case(id: &str) -> String {
    let mut s = String::new();
    for (i, c) in id.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
    }
    s
}

fn rust_type(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "f64",
        BaseType::Integer | BaseType::Enumeration => "i32",
        BaseType::Boolean => "bool",
        BaseType::String => "String",
    }
}

fn float(x: f64) -> String {
    if x == f64::INFINITY {
        "f64::INFINITY".into()
    } else if x == f64::NEG_INFINITY {
        "f64::NEG_INFINITY".into()
    } else {
        format!("{x:?}")
    }
}

fn start_literal(v: &ScalarVariable, t: BaseType) -> String {
    match v.start() {
        Some(Start::Real(x)) => float(x),
        Some(Start::Integer(i)) => format!("{i}"),
        Some(Start::Boolean(b)) => format!("{b}"),
        Some(Start::String(s)) => format!("{s:?}.to_string()"),
        None => match t {
            BaseType::Real => "0.0".into(),
            BaseType::Integer | BaseType::Enumeration => "0".into(),
            BaseType::Boolean => "false".into(),
            BaseType::String => "String::new()".into(),
        },
    }
}

/// One field of the generated struct: an FMI 2.0 variable or one of FMI 3.0 alone.
struct Field {
    name: String,
    value_reference: u32,
    doc: String,
    base_type: BaseType,
    /// The struct field's type and start value.
    rust: (String, String),
    /// The TABLE entry.
    info: String,
    array: bool,
}

fn generate(md: &ModelDescription, ext: &fmi3::Extension) -> String {
    let cs = md.co_simulation.as_ref().expect("checked");
    let vars = md.variables();
    let mut fields: Vec<Field> = vars
        .iter()
        .map(|v| {
            let t = v.base_type().expect("checked");
            let unit = v.unit().map(|u| format!(" [{u}]")).unwrap_or_default();
            let (min, max) = match t {
                BaseType::Real => {
                    let r = v.real.as_ref().expect("real");
                    (r.min.unwrap_or(f64::NEG_INFINITY), r.max.unwrap_or(f64::INFINITY))
                }
                BaseType::Integer | BaseType::Enumeration => {
                    let i = v.integer.as_ref().or(v.enumeration.as_ref()).expect("integer");
                    (i.min.unwrap_or(i32::MIN) as f64, i.max.unwrap_or(i32::MAX) as f64)
                }
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            };
            let initial = match v.effective_initial() {
                Some(i) => format!("Some(::fmi2_export::Initial::{i:?})"),
                None => "None".into(),
            };
            let role = if ext.is_structural(v.value_reference) { "StructuralParameter" } else { "Same" };
            Field {
                name: v.name.clone(),
                value_reference: v.value_reference,
                doc: format!(
                    "{}{unit} (vr {}, {:?})",
                    v.description.as_deref().unwrap_or(""),
                    v.value_reference,
                    v.causality
                ),
                base_type: t,
                rust: (rust_type(t).to_string(), start_literal(v, t)),
                info: table_entry(
                    &v.name,
                    v.value_reference,
                    t,
                    &format!("{:?}", v.causality),
                    &format!("{:?}", v.variability),
                    &initial,
                    (min, max),
                    &format!("::fmi2_export::Fmi3Role::{role}"),
                ),
                array: false,
            }
        })
        .collect();
    for v in &ext.variables {
        let t = if v.float { BaseType::Real } else { BaseType::Integer };
        let dims: Vec<String> = v.dimensions.iter().map(|d| d.value_reference.to_string()).collect();
        let sizes: Vec<String> = v
            .dimensions
            .iter()
            .map(|d| {
                let s = vars
                    .iter()
                    .find(|s| s.value_reference == d.value_reference)
                    .expect("checked: a structural parameter");
                s.integer.as_ref().and_then(|i| i.start).expect("checked: a start").to_string()
            })
            .collect();
        let array = !dims.is_empty();
        let rust = match (array, v.float) {
            (true, _) => ("Vec<f64>".to_string(), format!("vec![0.0; {}]", sizes.join(" * "))),
            (false, true) => ("f64".to_string(), "0.0".to_string()),
            (false, false) => ("i32".to_string(), "0".to_string()),
        };
        let range = if v.float { (f64::NEG_INFINITY, f64::INFINITY) } else { (i32::MIN as f64, i32::MAX as f64) };
        let unit = v.unit.as_ref().map(|u| format!(" [{u}]")).unwrap_or_default();
        let shape = if array {
            format!(", FMI 3.0 only, {} values row-major", sizes.join(" x "))
        } else {
            ", FMI 3.0 only".into()
        };
        fields.push(Field {
            name: v.name.clone(),
            value_reference: v.value_reference,
            doc: format!("{}{unit} (vr {}, Output{shape})", v.description.as_deref().unwrap_or(""), v.value_reference),
            base_type: t,
            rust,
            info: table_entry(
                &v.name,
                v.value_reference,
                t,
                "Output",
                "Discrete",
                "Some(::fmi2_export::Initial::Calculated)",
                range,
                &format!(
                    "::fmi2_export::Fmi3Role::Only {{ dimensions: ::std::borrow::Cow::Borrowed(&[{}]) }}",
                    dims.join(", ")
                ),
            ),
            array,
        });
    }
    let mut s = String::new();
    writeln!(s, "// Generated by build.rs from modeldescriptions/{}.xml. Do not edit.", cs.model_identifier).unwrap();
    writeln!(
        s,
        "/// The variables of {}: one field per ScalarVariable and per FMI 3.0 variable of its annotation, initialised to its start value.",
        cs.model_identifier
    )
    .unwrap();
    writeln!(s, "#[derive(Debug, Clone, PartialEq, ::serde::Serialize, ::serde::Deserialize)]").unwrap();
    writeln!(s, "pub struct Variables {{").unwrap();
    for f in &fields {
        writeln!(s, "    /// {}", f.doc).unwrap();
        writeln!(s, "    pub {}: {},", f.name, f.rust.0).unwrap();
    }
    writeln!(s, "}}\n").unwrap();
    writeln!(s, "impl Default for Variables {{\n    fn default() -> Self {{\n        Variables {{").unwrap();
    for f in &fields {
        writeln!(s, "            {}: {},", f.name, f.rust.1).unwrap();
    }
    writeln!(s, "        }}\n    }}\n}}\n").unwrap();

    writeln!(s, "/// Value references, named after the variables.\npub mod vr {{").unwrap();
    for f in &fields {
        writeln!(s, "    /// The value reference of `{}`.", f.name).unwrap();
        writeln!(s, "    pub const {}: u32 = {};", f.name.to_ascii_uppercase(), f.value_reference).unwrap();
    }
    writeln!(s, "}}\n").unwrap();

    let categories: Vec<String> = md
        .log_categories
        .iter()
        .flat_map(|c| c.categories.iter().map(|c| format!("::std::borrow::Cow::Borrowed({:?})", c.name)))
        .collect();
    writeln!(
        s,
        "/// The Co-Simulation model identifier.\npub const MODEL_IDENTIFIER: &str = {:?};",
        cs.model_identifier
    )
    .unwrap();
    writeln!(
        s,
        "/// The description's GUID (the FMI 3.0 instantiationToken).\npub const GUID: &str = {:?};\n",
        md.guid
    )
    .unwrap();
    writeln!(
        s,
        "/// What the export layer knows of {}: its identity, variables and capabilities.",
        cs.model_identifier
    )
    .unwrap();
    writeln!(s, "pub static INTERFACE: ::fmi2_export::Interface = ::fmi2_export::Interface {{").unwrap();
    writeln!(s, "    model_identifier: ::std::borrow::Cow::Borrowed(MODEL_IDENTIFIER),").unwrap();
    writeln!(s, "    guid: ::std::borrow::Cow::Borrowed(GUID),").unwrap();
    writeln!(s, "    log_categories: ::std::borrow::Cow::Borrowed(&[{}]),", categories.join(", ")).unwrap();
    writeln!(s, "    can_interpolate_inputs: {},", cs.can_interpolate_inputs).unwrap();
    writeln!(s, "    max_output_derivative_order: {},", cs.max_output_derivative_order).unwrap();
    writeln!(s, "    table: ::std::borrow::Cow::Borrowed(&[").unwrap();
    for f in &fields {
        writeln!(s, "        {},", f.info).unwrap();
    }
    writeln!(s, "    ]),\n}};\n").unwrap();
    writeln!(s, "impl ::fmi2_export::Variables for Variables {{").unwrap();
    writeln!(s, "    fn interface(&self) -> &::fmi2_export::Interface {{\n        &INTERFACE\n    }}").unwrap();
    writeln!(
        s,
        "    fn instantiate(_: ::fmi2_export::Resources) -> Result<Self, ::fmi2_export::ModelError> {{\n        Ok(Self::default())\n    }}"
    )
    .unwrap();
    for (t, name, arg) in [
        (BaseType::Real, "real", "f64"),
        (BaseType::Integer, "integer", "i32"),
        (BaseType::Boolean, "boolean", "bool"),
        (BaseType::String, "string", "String"),
    ] {
        let of_type: Vec<&Field> = fields
            .iter()
            .filter(|f| !f.array)
            .filter(|f| f.base_type == t || (t == BaseType::Integer && f.base_type == BaseType::Enumeration))
            .collect();
        let ret = if t == BaseType::String { "&str" } else { arg };
        let borrow = if t == BaseType::String { "&" } else { "" };
        writeln!(
            s,
            "    #[allow(clippy::match_single_binding)]\n    fn get_{name}(&self, vr: u32) -> {ret} {{\n        match vr {{"
        )
        .unwrap();
        for f in &of_type {
            writeln!(s, "            {} => {borrow}self.{},", f.value_reference, f.name).unwrap();
        }
        writeln!(s, "            _ => unreachable!(\"vr {{vr}} is not a {t} variable\"),\n        }}\n    }}").unwrap();
        writeln!(
            s,
            "    #[allow(clippy::match_single_binding)]\n    fn set_{name}(&mut self, vr: u32, value: {arg}) {{\n        match vr {{"
        )
        .unwrap();
        for f in &of_type {
            writeln!(s, "            {} => self.{} = value,", f.value_reference, f.name).unwrap();
        }
        writeln!(s, "            _ => {{ let _ = value; unreachable!(\"vr {{vr}} is not a {t} variable\") }}\n        }}\n    }}").unwrap();
    }
    let arrays: Vec<&Field> = fields.iter().filter(|f| f.array).collect();
    if !arrays.is_empty() {
        writeln!(s, "    #[allow(clippy::match_single_binding)]\n    fn get_real_array(&self, vr: u32) -> &[f64] {{\n        match vr {{").unwrap();
        for f in arrays {
            writeln!(s, "            {} => &self.{},", f.value_reference, f.name).unwrap();
        }
        writeln!(s, "            _ => unreachable!(\"vr {{vr}} is not a Real array\"),\n        }}\n    }}").unwrap();
    }
    writeln!(s, "}}").unwrap();
    s
}

/// One `VariableInfo` of the generated table.
#[allow(clippy::too_many_arguments)]
fn table_entry(
    name: &str,
    value_reference: u32,
    t: BaseType,
    causality: &str,
    variability: &str,
    initial: &str,
    (min, max): (f64, f64),
    role: &str,
) -> String {
    format!(
        "::fmi2_export::VariableInfo {{ name: ::std::borrow::Cow::Borrowed({name:?}), value_reference: {value_reference}, base_type: ::fmi2_export::BaseType::{t:?}, causality: ::fmi2_export::Causality::{causality}, variability: ::fmi2_export::Variability::{variability}, initial: {initial}, min: {}, max: {}, fmi3: {role} }}",
        float(min),
        float(max)
    )
}
