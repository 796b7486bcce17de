//! `modelDescription.xml`, and the checks of what a model declares.

use crate::bytes::fnv1a64;
use crate::log::LOG_CATEGORIES;
use crate::model::{scalar_count, value_reference, Causality, Enumeration, Model, Unit, VarType, Variable, UNITS};
use std::collections::HashSet;
use std::fmt::Write;

/// `author` of every model description.
pub const AUTHOR: &str = "The GANN bimanual FMU authors";
/// `copyright` of every model description.
pub const COPYRIGHT: &str = "Copyright (c) 2026 The GANN bimanual FMU authors";
/// `license` of every model description (the workspace's licence).
pub const LICENSE: &str = "MIT";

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

/// Checks the model's declaration: scalar count fits a value reference;
/// names non-empty and unique; sizes ≥ 1; units in [`UNITS`], used only by
/// Reals, one or one per component; labels none or one per component;
/// start, min and max finite with `min <= max`; start within min/max for
/// parameters and inputs; Integer values whole and within `i32`; Boolean
/// start 0 or 1 and no min/max; feedthrough only from an output to an input
/// of the same size; default stop time and step size positive.
pub fn validate_variables<M: Model>() -> Result<(), String> {
    let vars = M::VARIABLES;
    let n = scalar_count(vars);
    if u32::try_from(n).is_err() {
        return Err(format!("{n} scalars do not fit 32-bit value references"));
    }
    let mut names = HashSet::new();
    for var in vars {
        check_variable(var, vars)
            .and_then(|()| match names.insert(var.name) {
                true => Ok(()),
                false => Err("the name is used twice".into()),
            })
            .map_err(|e| format!("variable `{}`: {e}", var.name))?;
    }
    if M::scalars().len() != n {
        return Err("Model::scalars() is not scalar_table!(VARIABLES)".into());
    }
    for (what, x) in [("DEFAULT_STOP_TIME", M::DEFAULT_STOP_TIME), ("DEFAULT_STEP", M::DEFAULT_STEP)] {
        if !(x.is_finite() && x > 0.0) {
            return Err(format!("{what} = {x:?} must be finite and > 0"));
        }
    }
    Ok(())
}

fn check_variable(var: &Variable, vars: &[Variable]) -> Result<(), String> {
    if var.name.is_empty() {
        return Err("empty name".into());
    }
    if var.size == 0 {
        return Err("size 0".into());
    }
    if !(var.units.len() <= 1 || var.units.len() == var.size) {
        return Err(format!("{} units for {} components", var.units.len(), var.size));
    }
    if !(var.labels.is_empty() || var.labels.len() == var.size) {
        return Err(format!("{} labels for {} components", var.labels.len(), var.size));
    }
    for &unit in var.units.iter().filter(|u| !u.is_empty()) {
        if var.ty != VarType::Real {
            return Err(format!("an {:?} variable cannot have a unit", var.ty));
        }
        if !UNITS.iter().any(|u| u.name == unit) {
            return Err(format!("unit \"{unit}\" is not in the unit catalogue UNITS"));
        }
    }
    if (var.ty == VarType::Enumeration) != var.enumeration.is_some() {
        return Err("an Enumeration variable, and only one, has an enumeration type".into());
    }
    if var.enumeration.is_some_and(|e| e.items.is_empty()) {
        return Err("an enumeration type without items".into());
    }
    if let Some(input) = var.feedthrough {
        let ok = vars.iter().any(|v| v.name == input && v.causality == Causality::Input && v.size == var.size);
        if var.causality != Causality::Output || !ok {
            return Err(format!("feedthrough from `{input}`: needs an output and an input of the same size"));
        }
    }
    if let (Some(min), Some(max)) = (var.min, var.max) {
        if min > max {
            return Err(format!("min = {min:?} > max = {max:?}"));
        }
    }
    for k in 0..var.size {
        let start = (var.start)(k);
        let bounds = [("start", Some(start)), ("min", var.min), ("max", var.max)];
        for (what, x) in bounds.iter().filter_map(|&(w, x)| x.map(|x| (w, x))) {
            let whole_i32 = x.fract() == 0.0 && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&x);
            let whole = matches!(var.ty, VarType::Integer | VarType::Enumeration);
            if !x.is_finite() || (whole && !whole_i32) {
                return Err(format!("{what} = {x:?} is not a valid {:?} value", var.ty));
            }
        }
        if var.ty == VarType::Boolean && (var.min.is_some() || var.max.is_some() || !(start == 0.0 || start == 1.0)) {
            return Err("a Boolean has start 0 or 1 and no min/max".into());
        }
        let outside = var.min.is_some_and(|min| start < min) || var.max.is_some_and(|max| start > max);
        if var.causality != Causality::Output && outside {
            return Err(format!("start = {start:?} of component {} is outside min/max", k + 1));
        }
    }
    Ok(())
}

/// The GUID (FMI 2.0) and instantiation token (FMI 3.0) of `M`: two FNV-1a
/// 64 hashes of a canonical text of the model identifier and of everything
/// declared about each variable (order, names, types, causalities, sizes,
/// units, start values, ranges, descriptions, dependencies, enumeration
/// types), as
/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`. A model description that is not
/// the binary's therefore carries another GUID and is refused at
/// instantiation.
pub fn guid<M: Model>() -> String {
    let mut text = format!("{}\n", M::MODEL_IDENTIFIER);
    for v in M::VARIABLES {
        let starts: Vec<u64> = (0..v.size).map(|k| (v.start)(k).to_bits()).collect();
        let bits = |x: Option<f64>| x.map(f64::to_bits);
        let _ = writeln!(
            text,
            "{}|{:?}|{:?}|{}|{:?}|{starts:?}|{:?}|{:?}|{:?}|{:?}|{:?}{}",
            v.name,
            v.ty,
            v.causality,
            v.size,
            v.units,
            bits(v.min),
            bits(v.max),
            v.description,
            v.labels,
            v.feedthrough,
            v.enumeration.map_or(String::new(), |e| format!("|{e:?}")),
        );
    }
    let _ = write!(text, "{}", M::INITIAL_OUTPUTS_FROM_INPUTS);
    let a = fnv1a64(text.as_bytes());
    let b = fnv1a64(&[text.as_bytes(), &a.to_le_bytes()].concat());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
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
            ("declaredType", var.enumeration.map(|e| e.name.to_string())),
            ("unit", (!unit.is_empty()).then(|| unit.to_string())),
            ("min", show(var.min)),
            ("max", show(var.max)),
            ("start", start),
        ]);
        let (head, ty) = (attrs(head), format!("{:?}", var.ty));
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

/// `<TypeDefinitions>`: each enumeration type the variables use, once, in
/// order of first use.
fn type_definitions(w: &mut String, vars: &[Variable], version: FmiVersion) {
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
        let (open, close) = match version {
            FmiVersion::Fmi2 => (
                format!("    <SimpleType name=\"{}\">\n      <Enumeration>", esc(e.name)),
                "      </Enumeration>\n    </SimpleType>",
            ),
            FmiVersion::Fmi3 => (format!("    <EnumerationType name=\"{}\">", esc(e.name)), "    </EnumerationType>"),
        };
        let indent = if version == FmiVersion::Fmi2 { "        " } else { "      " };
        put!(w, "{open}");
        for (value, &(name, description)) in e.items.iter().enumerate() {
            let item = attrs([
                ("name", Some(name.to_string())),
                ("value", Some(value.to_string())),
                ("description", Some(description.to_string()).filter(|d| !d.is_empty())),
            ]);
            put!(w, "{indent}<Item{item}/>");
        }
        put!(w, "{close}");
    }
    put!(w, "  </TypeDefinitions>");
}

/// The contents of `<ModelStructure>`: each output with the inputs it
/// depends on directly, in steps and at initialization.
fn model_structure<M: Model>(w: &mut String, version: FmiVersion) {
    let vars = M::VARIABLES;
    let fmi3 = version == FmiVersion::Fmi3;
    let outputs: Vec<&Variable> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    if fmi3 {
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
}

/// The attributes of `<CoSimulation>`: the model identifier and the
/// capabilities of the layer.
fn capability_flags<M: Model>(fmi3: bool) -> String {
    let fixed = |list: &[(&'static str, &str)]| attrs(list.iter().map(|&(n, v)| (n, Some(v.to_string()))));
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
    let guid = guid::<M>();
    let fixed = |list: &[(&'static str, &str)]| attrs(list.iter().map(|&(n, v)| (n, Some(v.to_string()))));
    let head = attrs([
        ("fmiVersion", Some(if fmi3 { "3.0" } else { "2.0" }.to_string())),
        ("modelName", Some(M::MODEL_IDENTIFIER.to_string())),
        (if fmi3 { "instantiationToken" } else { "guid" }, Some(guid)),
        ("description", Some(M::DESCRIPTION.to_string())),
        ("author", Some(AUTHOR.to_string())),
        ("version", Some(M::VERSION.to_string())),
        ("copyright", Some(COPYRIGHT.to_string())),
        ("license", Some(LICENSE.to_string())),
        ("generationTool", Some(format!("fmi2-rs {}", env!("CARGO_PKG_VERSION")))),
        ("generationDateAndTime", generated.map(str::to_string)),
        ("variableNamingConvention", Some("structured".to_string())),
        ("numberOfEventIndicators", (!fmi3).then(|| "0".to_string())),
    ]);
    let flags = capability_flags::<M>(fmi3);
    let vars = M::VARIABLES;
    let mut x = String::new();
    let w = &mut x;
    put!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    put!(w, "<fmiModelDescription{head}>\n  <CoSimulation{flags}/>");
    let used: Vec<&Unit> =
        UNITS.iter().filter(|u| vars.iter().any(|v| v.units.contains(&u.name)) || (fmi3 && u.name == "s")).collect();
    if !used.is_empty() {
        put!(w, "  <UnitDefinitions>");
        for u in used {
            let exponents = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
            let base = attrs(exponents.map(|(n, e)| (n, (e != 0).then(|| e.to_string()))));
            let base = if base.is_empty() { String::new() } else { format!("<BaseUnit{base}/>") };
            put!(w, "    <Unit name=\"{}\">{base}</Unit>", esc(u.name));
        }
        put!(w, "  </UnitDefinitions>");
    }
    type_definitions(w, vars, version);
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
    put!(w, "  </ModelVariables>\n  <ModelStructure>");
    model_structure::<M>(w, version);
    put!(w, "  </ModelStructure>\n</fmiModelDescription>");
    x
}

/// The reviewed copies `<dir>/<id>.xml` (FMI 2.0) and `<dir>/fmi3/<id>.xml`
/// (FMI 3.0) of `M`'s model descriptions, without generation date: `Ok` if
/// both equal what the declaration gives. With `UPDATE_MODEL_DESCRIPTION=1`
/// in the environment they are rewritten first.
pub fn check_reviewed_copies<M: Model>(dir: &std::path::Path) -> Result<(), String> {
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (version, sub) in [(FmiVersion::Fmi2, ""), (FmiVersion::Fmi3, "fmi3")] {
        let path = dir.join(sub).join(format!("{}.xml", M::MODEL_IDENTIFIER));
        let xml = model_description::<M>(version, None);
        if update {
            std::fs::create_dir_all(path.parent().expect("a file has a parent"))
                .and_then(|()| std::fs::write(&path, &xml))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        if std::fs::read_to_string(&path).ok().as_deref() != Some(xml.as_str()) {
            stale.push(path.display().to_string());
        }
    }
    match stale.is_empty() {
        true => Ok(()),
        false => Err(format!(
            "stale: {}; rewrite with `UPDATE_MODEL_DESCRIPTION=1 cargo test` of the model crate",
            stale.join(", ")
        )),
    }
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
