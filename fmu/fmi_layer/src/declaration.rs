//! The checks of what a model declares, and the token that ties a model
//! description to its binary.

use crate::bytes::fnv1a64;
use crate::model::Model;
use crate::variable::{scalar_count, Causality, Unit, VarType, Variable};
use std::collections::HashSet;
use std::fmt::Write;

/// Checks the model's declaration: scalar count fits a value reference;
/// names non-empty and unique; sizes ≥ 1; units in [`Model::UNITS`], used only by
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
        check_variable(var, vars, M::UNITS)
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

fn check_variable(var: &Variable, vars: &[Variable], units: &[Unit]) -> Result<(), String> {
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
    if (var.ty == VarType::Enumeration) != var.enumeration.is_some() {
        return Err("an Enumeration variable, and only one, has an enumeration type".into());
    }
    if var.enumeration.is_some_and(|e| e.items.is_empty()) {
        return Err("an enumeration type without items".into());
    }
    for &unit in var.units.iter().filter(|u| !u.is_empty()) {
        if var.ty != VarType::Real {
            return Err(format!("an {:?} variable cannot have a unit", var.ty));
        }
        if !units.iter().any(|u| u.name == unit) {
            return Err(format!("unit \"{unit}\" is not in the unit catalogue Model::UNITS"));
        }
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
