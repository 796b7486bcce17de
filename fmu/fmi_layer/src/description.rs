//! `modelDescription.xml` of both FMI versions, written from the declaration.

use crate::declaration::{guid, validate_variables};
use crate::log::LOG_CATEGORIES;
use crate::model::Model;
use crate::variable::{scalar_count, value_reference, Causality, Enumeration, Unit, VarType, Variable};
use std::fmt::Write;

/// The unit of FMI 3.0 time, defined by every FMI 3.0 description: from the
/// model's catalogue if it has `s`, else this.
const SECOND: Unit = Unit::new("s", 0, 0, 1, 0);

/// `writeln!` into a `String`, which cannot fail.
macro_rules! put {
    ($out:expr, $($fmt:tt)*) => {
        writeln!($out, $($fmt)*).expect("writing to a String cannot fail")
    };
}

/// Shortest text that parses back to `x` (`1`, `0.001`, `1e-12`); non-finite
/// values (never in a valid description) print as Rust does.
fn fmt_real(x: f64) -> String {
    let s = format!("{x:?}");
    match s.strip_suffix(".0") {
        Some(whole) => whole.to_string(),
        None => s,
    }
}

/// `x` as a value of type `ty` (Integer whole, Boolean `true`/`false`).
pub(crate) fn fmt_value(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Real => fmt_real(x),
        VarType::Integer | VarType::Enumeration => format!("{}", x as i64),
        VarType::Boolean => (x != 0.0).to_string(),
    }
}

/// `s` escaped for an XML attribute value.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' | '\r' | '\t' => out.push_str(&format!("&#{};", ch as u32)),
            _ => out.push(ch),
        }
    }
    out
}

/// ` name="value"` for each present value.
fn attrs<'a>(list: impl IntoIterator<Item = (&'a str, Option<String>)>) -> String {
    list.into_iter().filter_map(|(name, value)| value.map(|v| format!(" {name}=\"{}\"", esc(&v)))).collect()
}

/// FMI version of a model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

/// Value references (FMI 2.0: 1-based scalar indices) of the inputs that
/// component `k` of `var` depends on directly, in steps (`initial = false`)
/// or at initialization.
fn dependencies<M: Model>(var: &Variable, k: usize, initial: bool, version: FmiVersion) -> String {
    let vars = M::VARIABLES;
    let index = |name: &str, k: usize| match version {
        FmiVersion::Fmi2 => value_reference(vars, name) + k + 1,
        FmiVersion::Fmi3 => value_reference(vars, name),
    };
    let list: Vec<String> = if initial && M::INITIAL_OUTPUTS_FROM_INPUTS {
        let inputs = vars.iter().filter(|v| v.causality == Causality::Input);
        match version {
            FmiVersion::Fmi2 => {
                inputs.flat_map(|v| (0..v.size).map(|j| index(v.name, j))).map(|i| i.to_string()).collect()
            }
            FmiVersion::Fmi3 => inputs.map(|v| index(v.name, 0).to_string()).collect(),
        }
    } else {
        var.feedthrough.iter().map(|input| index(input, k).to_string()).collect()
    };
    list.join(" ")
}

/// `causality`, `variability` and `initial` of `var`.
fn kind(var: &Variable) -> [(&'static str, Option<String>); 3] {
    let (causality, initial) = match var.causality {
        Causality::Parameter => ("parameter", Some("exact")),
        Causality::Input => ("input", None),
        Causality::Output => ("output", Some("calculated")),
    };
    let variability = match (var.causality, var.ty) {
        (Causality::Parameter, _) => "fixed",
        (_, VarType::Real) => "continuous",
        _ => "discrete",
    };
    [
        ("causality", Some(causality.to_string())),
        ("variability", Some(variability.to_string())),
        ("initial", initial.map(str::to_string)),
    ]
}

fn fmi2_variable(out: &mut String, var: &Variable, first_vr: usize) {
    for k in 0..var.size {
        let mut head = vec![
            ("name", Some(var.scalar_name(k))),
            ("valueReference", Some((first_vr + k).to_string())),
            ("description", Some(var.describe(Some(k))).filter(|d| !d.is_empty())),
        ];
        head.extend(kind(var));
        let show = |x: Option<f64>| x.map(|x| fmt_value(var.ty, x));
        let start = show((var.causality != Causality::Output).then(|| (var.start)(k)));
        let unit = var.unit(k);
        let body = attrs([
            ("unit", (!unit.is_empty()).then(|| unit.to_string())),
            ("min", show(var.min)),
            ("max", show(var.max)),
            ("start", start),
        ]);
        // FMI 2.0 declares a choice as an Integer (its items in the description): OSP libcosim, an
        // FMI 2.0 master, sets no SSP parameter value on an FMI 2.0 Enumeration (docs/fmi.md).
        let ty = if var.ty == VarType::Enumeration { "Integer".to_string() } else { format!("{:?}", var.ty) };
        let head = attrs(head);
        put!(out, "    <ScalarVariable{head}>\n      <{ty}{body}/>\n    </ScalarVariable>");
    }
}

fn fmi3_variable(out: &mut String, var: &Variable, vr: usize) {
    let element = match var.ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::Enumeration => "Enumeration",
    };
    let show = |x: Option<f64>| x.map(|x| fmt_value(var.ty, x));
    let start = (var.causality != Causality::Output)
        .then(|| (0..var.size).map(|k| fmt_value(var.ty, (var.start)(k))).collect::<Vec<_>>().join(" "));
    let unit = var.common_unit();
    let mut list = vec![
        ("name", Some(var.name.to_string())),
        ("valueReference", Some(vr.to_string())),
        ("description", Some(var.describe(None)).filter(|d| !d.is_empty())),
    ];
    list.extend(kind(var));
    list.extend([
        ("declaredType", var.enumeration.map(|e| e.name.to_string())),
        ("unit", (!unit.is_empty()).then(|| unit.to_string())),
        ("min", show(var.min)),
        ("max", show(var.max)),
        ("start", start),
    ]);
    let head = attrs(list);
    match var.size {
        1 => put!(out, "    <{element}{head}/>"),
        n => put!(out, "    <{element}{head}>\n      <Dimension start=\"{n}\"/>\n    </{element}>"),
    }
}

/// `name="value"` pairs of fixed texts.
fn fixed(list: &[(&'static str, &str)]) -> String {
    attrs(list.iter().map(|&(n, v)| (n, Some(v.to_string()))))
}

/// The attributes of `<fmiModelDescription>`.
fn header<M: Model>(fmi3: bool, generated: Option<&str>) -> String {
    let about = M::ABOUT;
    let given = |text: &str| Some(text.to_string()).filter(|t| !t.is_empty());
    attrs([
        ("fmiVersion", Some(if fmi3 { "3.0" } else { "2.0" }.to_string())),
        ("modelName", Some(M::MODEL_IDENTIFIER.to_string())),
        (if fmi3 { "instantiationToken" } else { "guid" }, Some(guid::<M>())),
        ("description", Some(M::DESCRIPTION.to_string())),
        ("author", given(about.author)),
        ("version", Some(M::VERSION.to_string())),
        ("copyright", given(about.copyright)),
        ("license", given(about.license)),
        ("generationTool", Some(format!("fmi2-rs {}", env!("CARGO_PKG_VERSION")))),
        ("generationDateAndTime", generated.map(str::to_string)),
        ("variableNamingConvention", Some("structured".to_string())),
        ("numberOfEventIndicators", (!fmi3).then(|| "0".to_string())),
    ])
}

/// The capability flags of `<CoSimulation>`.
fn capabilities<M: Model>(fmi3: bool) -> String {
    if fmi3 {
        fixed(&[
            ("modelIdentifier", M::MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            ("providesDirectionalDerivatives", "false"),
            ("providesAdjointDerivatives", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
        ])
    } else {
        fixed(&[
            ("modelIdentifier", M::MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ])
    }
}

/// FMI 3.0 `<TypeDefinitions>`: each enumeration type the variables use,
/// once, in order of first use (FMI 2.0 declares a choice as an Integer).
fn type_definitions(w: &mut String, vars: &[Variable]) {
    let mut types: Vec<Enumeration> = Vec::new();
    for e in vars.iter().filter_map(|v| v.enumeration) {
        if !types.iter().any(|t| t.name == e.name) {
            types.push(e);
        }
    }
    if types.is_empty() {
        return;
    }
    put!(w, "  <TypeDefinitions>");
    for e in types {
        put!(w, "    <EnumerationType name=\"{}\">", esc(e.name));
        for (value, &(name, description)) in e.items.iter().enumerate() {
            let item = attrs([
                ("name", Some(name.to_string())),
                ("value", Some(value.to_string())),
                ("description", Some(description.to_string()).filter(|d| !d.is_empty())),
            ]);
            put!(w, "      <Item{item}/>");
        }
        put!(w, "    </EnumerationType>");
    }
    put!(w, "  </TypeDefinitions>");
}

/// `<UnitDefinitions>`: the catalogue's units the variables use, and in
/// FMI 3.0 the unit of time.
fn unit_definitions<M: Model>(w: &mut String, fmi3: bool) {
    let vars = M::VARIABLES;
    let mut used: Vec<&Unit> =
        M::UNITS.iter().filter(|u| vars.iter().any(|v| v.units.contains(&u.name)) || (fmi3 && u.name == "s")).collect();
    if fmi3 && !used.iter().any(|u| u.name == "s") {
        used.push(&SECOND);
    }
    if used.is_empty() {
        return;
    }
    put!(w, "  <UnitDefinitions>");
    for u in used {
        let exponents = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
        let base = attrs(exponents.map(|(n, e)| (n, (e != 0).then(|| e.to_string()))));
        let base = if base.is_empty() { String::new() } else { format!("<BaseUnit{base}/>") };
        put!(w, "    <Unit name=\"{}\">{base}</Unit>", esc(u.name));
    }
    put!(w, "  </UnitDefinitions>");
}

/// `<ModelStructure>`: outputs and initial unknowns with their dependencies.
fn model_structure<M: Model>(w: &mut String, version: FmiVersion) {
    let vars = M::VARIABLES;
    put!(w, "  <ModelStructure>");
    let outputs: Vec<&Variable> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    if version == FmiVersion::Fmi3 {
        for (element, initial) in [("Output", false), ("InitialUnknown", true)] {
            for var in &outputs {
                let vr = value_reference(vars, var.name);
                let deps = dependencies::<M>(var, 0, initial, version);
                put!(w, "    <{element} valueReference=\"{vr}\" dependencies=\"{deps}\"/>");
            }
        }
    } else if !outputs.is_empty() {
        for (element, initial) in [("Outputs", false), ("InitialUnknowns", true)] {
            put!(w, "    <{element}>");
            for var in &outputs {
                for k in 0..var.size {
                    let index = value_reference(vars, var.name) + k + 1;
                    let deps = dependencies::<M>(var, k, initial, version);
                    put!(w, "      <Unknown index=\"{index}\" dependencies=\"{deps}\"/>");
                }
            }
            put!(w, "    </{element}>");
        }
    }
    put!(w, "  </ModelStructure>");
}

/// The complete co-simulation `modelDescription.xml` of `M` for `version`,
/// with `generationDateAndTime` if given.
///
/// # Panics
/// If [`validate_variables`] fails (a bug in the declaration).
pub fn model_description<M: Model>(version: FmiVersion, generated: Option<&str>) -> String {
    if let Err(e) = validate_variables::<M>() {
        panic!("invalid declarations of model {}: {e}", M::MODEL_IDENTIFIER);
    }
    let fmi3 = version == FmiVersion::Fmi3;
    let vars = M::VARIABLES;
    let mut x = String::new();
    let w = &mut x;
    put!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    put!(w, "<fmiModelDescription{}>\n  <CoSimulation{}/>", header::<M>(fmi3, generated), capabilities::<M>(fmi3));
    unit_definitions::<M>(w, fmi3);
    if fmi3 {
        type_definitions(w, vars);
    }
    put!(w, "  <LogCategories>");
    for &(name, description) in LOG_CATEGORIES {
        put!(w, "    <Category{}/>", fixed(&[("name", name), ("description", description)]));
    }
    put!(w, "  </LogCategories>");
    let (stop, step) = (fmt_real(M::DEFAULT_STOP_TIME), fmt_real(M::DEFAULT_STEP));
    put!(w, "  <DefaultExperiment startTime=\"0\" stopTime=\"{stop}\" stepSize=\"{step}\"/>");
    put!(w, "  <ModelVariables>");
    if fmi3 {
        let vr = scalar_count(vars);
        put!(w, "    <Float64 name=\"time\" valueReference=\"{vr}\" description=\"Simulation time (the FMI 3.0 independent variable; not readable by fmi3GetFloat64)\" causality=\"independent\" variability=\"continuous\" unit=\"s\"/>");
    }
    for var in vars {
        let vr = value_reference(vars, var.name);
        match version {
            FmiVersion::Fmi2 => fmi2_variable(w, var, vr),
            FmiVersion::Fmi3 => fmi3_variable(w, var, vr),
        }
    }
    put!(w, "  </ModelVariables>");
    model_structure::<M>(w, version);
    put!(w, "</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [0.0, -0.0, 1.0, 20.0, 0.001, 1e-12, 1e21, -2.5, f64::MAX, f64::MIN_POSITIVE, 0.1 + 0.2] {
            let s = fmt_real(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(fmt_real(20.0), "20");
        assert_eq!(fmt_value(VarType::Integer, -3.0), "-3");
        assert_eq!(fmt_value(VarType::Boolean, 1.0), "true");
    }

    #[test]
    fn escaping() {
        assert_eq!(esc("a<b & \"c\" 'd'>\n"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;&#10;");
    }
}
