//! `modelDescription.xml`, and the checks of what a model declares.

use crate::log::LOG_CATEGORIES;
use crate::model::{Causality, Model, VarType, Variable};
use std::collections::HashSet;
use std::fmt::Write;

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
        VarType::Integer => format!("{}", x as i64),
        VarType::Boolean => (x != 0.0).to_string(),
    }
}

/// Checks the model's declarations: variable count fits a value reference;
/// names non-empty and unique; units declared once and used only by Reals;
/// start, min and max finite with `min <= max`; start within min/max for
/// parameters and inputs; Integer values whole and within `i32`; Boolean
/// start 0 or 1 and no min/max; default stop time and step size positive.
pub fn validate_variables<M: Model>() -> Result<(), String> {
    let (vars, units) = (M::variables(), M::units());
    if u32::try_from(vars.len()).is_err() {
        return Err(format!(
            "{} variables do not fit 32-bit value references",
            vars.len()
        ));
    }
    for (i, unit) in units.iter().enumerate() {
        if unit.name.is_empty() || units[..i].iter().any(|u| u.name == unit.name) {
            return Err(format!("unit \"{}\" is empty or declared twice", unit.name));
        }
    }
    let mut names = HashSet::new();
    for (vr, var) in vars.iter().enumerate() {
        check_variable(var, units.iter().any(|u| u.name == var.unit))
            .and_then(|()| match names.insert(var.name) {
                true => Ok(()),
                false => Err("the name is used twice".into()),
            })
            .map_err(|e| format!("variable `{}` (vr {vr}): {e}", var.name))?;
    }
    for (what, x) in [
        ("DEFAULT_STOP_TIME", M::DEFAULT_STOP_TIME),
        ("DEFAULT_STEP", M::DEFAULT_STEP),
    ] {
        if !(x.is_finite() && x > 0.0) {
            return Err(format!("{what} = {x:?} must be finite and > 0"));
        }
    }
    Ok(())
}

fn check_variable(var: &Variable, unit_declared: bool) -> Result<(), String> {
    if var.name.is_empty() {
        return Err("empty name".into());
    }
    match (var.ty, var.unit) {
        (_, "") => {}
        (VarType::Real, _) if unit_declared => {}
        (VarType::Real, unit) => return Err(format!("unit \"{unit}\" is not in Model::units()")),
        (ty, _) => return Err(format!("an {ty:?} variable cannot have a unit")),
    }
    let bounds = [
        ("start", Some(var.start)),
        ("min", var.min),
        ("max", var.max),
    ];
    for (what, x) in bounds.iter().filter_map(|&(w, x)| x.map(|x| (w, x))) {
        let whole_i32 =
            x.fract() == 0.0 && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&x);
        if !x.is_finite() || (var.ty == VarType::Integer && !whole_i32) {
            return Err(format!("{what} = {x:?} is not a valid {:?} value", var.ty));
        }
    }
    if var.ty == VarType::Boolean
        && (var.min.is_some() || var.max.is_some() || !(var.start == 0.0 || var.start == 1.0))
    {
        return Err("a Boolean has start 0 or 1 and no min/max".into());
    }
    if let (Some(min), Some(max)) = (var.min, var.max) {
        if min > max {
            return Err(format!("min = {min:?} > max = {max:?}"));
        }
    }
    let outside =
        var.min.is_some_and(|min| var.start < min) || var.max.is_some_and(|max| var.start > max);
    if var.causality != Causality::Output && outside {
        return Err(format!("start = {:?} is outside min/max", var.start));
    }
    Ok(())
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
    list.into_iter()
        .filter_map(|(name, value)| value.map(|v| format!(" {name}=\"{}\"", esc(&v))))
        .collect()
}

fn scalar_variable(out: &mut String, vr: usize, var: &Variable) {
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
    let head = attrs([
        ("name", Some(var.name.to_string())),
        ("valueReference", Some(vr.to_string())),
        (
            "description",
            (!var.description.is_empty()).then(|| var.description.to_string()),
        ),
        ("causality", Some(causality.to_string())),
        ("variability", Some(variability.to_string())),
        ("initial", initial.map(str::to_string)),
    ]);
    let show = |x: Option<f64>| x.map(|x| fmt_value(var.ty, x));
    let start = show((var.causality != Causality::Output).then_some(var.start));
    let body = attrs([
        ("unit", (!var.unit.is_empty()).then(|| var.unit.to_string())),
        ("min", show(var.min)),
        ("max", show(var.max)),
        ("start", start),
    ]);
    let ty = format!("{:?}", var.ty);
    put!(
        out,
        "    <ScalarVariable{head}>\n      <{ty}{body}/>\n    </ScalarVariable>"
    );
}

/// The complete FMI 2.0 co-simulation `modelDescription.xml` of `M`.
///
/// # Panics
/// If [`validate_variables`] fails (a bug in the model's tables).
pub fn model_description<M: Model>() -> String {
    if let Err(e) = validate_variables::<M>() {
        panic!("invalid declarations of model {}: {e}", M::MODEL_IDENTIFIER);
    }
    let fixed =
        |list: &[(&'static str, &str)]| attrs(list.iter().map(|&(n, v)| (n, Some(v.to_string()))));
    let head = fixed(&[
        ("fmiVersion", "2.0"),
        ("modelName", M::MODEL_IDENTIFIER),
        ("guid", M::GUID),
        ("description", M::DESCRIPTION),
        ("generationTool", "fmi2-rs"),
        ("variableNamingConvention", "structured"),
        ("numberOfEventIndicators", "0"),
    ]);
    let flags = fixed(&[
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
    ]);
    let mut x = String::new();
    let w = &mut x;
    put!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    put!(w, "<fmiModelDescription{head}>\n  <CoSimulation{flags}/>");
    if !M::units().is_empty() {
        put!(w, "  <UnitDefinitions>");
        for u in M::units() {
            let exponents = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
            let base = attrs(exponents.map(|(n, e)| (n, (e != 0).then(|| e.to_string()))));
            let base = if base.is_empty() {
                String::new()
            } else {
                format!("<BaseUnit{base}/>")
            };
            put!(w, "    <Unit name=\"{}\">{base}</Unit>", esc(u.name));
        }
        put!(w, "  </UnitDefinitions>");
    }
    put!(w, "  <LogCategories>");
    for &(name, description) in LOG_CATEGORIES {
        put!(
            w,
            "    <Category{}/>",
            fixed(&[("name", name), ("description", description)])
        );
    }
    put!(w, "  </LogCategories>");
    let (stop, step) = (fmt_real(M::DEFAULT_STOP_TIME), fmt_real(M::DEFAULT_STEP));
    put!(
        w,
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{stop}\" stepSize=\"{step}\"/>"
    );
    put!(w, "  <ModelVariables>");
    for (vr, var) in M::variables().iter().enumerate() {
        scalar_variable(w, vr, var);
    }
    put!(w, "  </ModelVariables>\n  <ModelStructure>");
    let outputs: Vec<usize> = (M::variables().iter().enumerate())
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(vr, _)| vr + 1)
        .collect();
    if !outputs.is_empty() {
        for (element, deps) in [("Outputs", " dependencies=\"\""), ("InitialUnknowns", "")] {
            put!(w, "    <{element}>");
            for index in &outputs {
                put!(w, "      <Unknown index=\"{index}\"{deps}/>");
            }
            put!(w, "    </{element}>");
        }
    }
    put!(w, "  </ModelStructure>\n</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            20.0,
            0.001,
            1e-12,
            1e21,
            -2.5,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.1 + 0.2,
        ] {
            let s = fmt_real(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(fmt_real(20.0), "20");
        assert_eq!(fmt_value(VarType::Integer, -3.0), "-3");
        assert_eq!(fmt_value(VarType::Boolean, 1.0), "true");
    }

    #[test]
    fn escaping() {
        assert_eq!(
            esc("a<b & \"c\" 'd'>\n"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;&#10;"
        );
    }
}
