//! Model-independent guards of the layer (docs/reliability.md): argument
//! checks that hold for every model, and the output invariant — no call
//! returns `fmi2OK` or `fmi2Warning` while an output is non-finite.
//!
//! Each guard is one small function with a one-line call site in the core
//! or a shim. The cargo feature `negative-control` breaks exactly one of
//! them, [`non_finite_output`], so that the fuzz tests can show they catch
//! a missing guard (`tests/negative_control.rs`); never enable it otherwise.

use crate::description::fmt_value;
use crate::ffi::{fmi2Boolean, fmi2False, fmi2True};
use crate::model::Model;
use crate::variable::{Causality, VarType, Variable};

/// A Boolean argument `name` (an `fmi2Boolean`, or an FMI 3.0 C `bool`
/// widened): only true (1) and false (0).
pub(crate) fn boolean_arg(name: &str, b: fmi2Boolean) -> Result<bool, String> {
    match b {
        b if b == fmi2True => Ok(true),
        b if b == fmi2False => Ok(false),
        _ => Err(format!("{name} = {b} is neither true (1) nor false (0)")),
    }
}

/// The value `x` (an `fmi2Boolean` or FMI 3.0 `bool` as `f64`) set to
/// scalar `name` (value reference `vr`) of Boolean variable `var`:
/// only 0 or 1.
pub(crate) fn boolean_value(var: &Variable, name: &str, vr: u32, x: f64) -> Result<(), String> {
    if var.ty == VarType::Boolean && x != 0.0 && x != 1.0 {
        return Err(format!("`{name}` (vr {vr}) = {x} is neither true (1) nor false (0)"));
    }
    Ok(())
}

/// `fmi2SetupExperiment`'s tolerance, if defined: finite and > 0.
pub(crate) fn tolerance(defined: bool, tolerance: f64) -> Result<(), String> {
    if defined && !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(format!("tolerance = {tolerance:?} is defined but not a finite number > 0"));
    }
    Ok(())
}

/// Tolerance of time comparisons at `t`: communication points closer than
/// this are the same point.
pub(crate) fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0) + 1e-12
}

/// The communication step size `h` at `t`: finite and longer than the time
/// tolerance at `t` (so `t + h` is a new communication point; in particular
/// `t + h > t`).
pub(crate) fn step_size(t: f64, h: f64) -> Result<(), String> {
    if !(h.is_finite() && h > 0.0) {
        return Err(format!("communicationStepSize = {h:?} must be finite and > 0"));
    }
    let min = time_tolerance(t);
    if h <= min {
        return Err(format!(
            "communicationStepSize = {h:?} is not longer than the time resolution {min:?} s at t = {t:?} \
             (1e-9 max(1, |t|) + 1e-12 s): t + h would be the same communication point"
        ));
    }
    Ok(())
}

/// A start, stop or restored time `t` (`what` names it) of model `M`: finite, and
/// where the time resolution at `t` ([`time_tolerance`]) is shorter than the
/// model's default step, so that steps can be taken there (|t| below about
/// 1e6 s for a 1 ms default step).
pub(crate) fn representable_time<M: Model>(what: &str, t: f64) -> Result<(), String> {
    if !t.is_finite() {
        return Err(format!("{what} = {t:?} is not finite"));
    }
    let resolution = time_tolerance(t);
    if resolution >= M::DEFAULT_STEP {
        return Err(format!(
            "{what} = {t:?} is too far from 0: the time resolution there, {resolution:?} s \
             (1e-9 max(1, |t|) + 1e-12 s), is not shorter than the default step {:?} s, so no step could be taken; \
             use |t| < {:?} s",
            M::DEFAULT_STEP,
            (M::DEFAULT_STEP - 1e-12) / 1e-9
        ));
    }
    Ok(())
}

/// An unused `f64` field of a serialized state (the stop time when none is
/// defined) must hold the `0.0` the writer puts there.
pub(crate) fn unused_field(what: &str, x: f64) -> Result<(), String> {
    if x.to_bits() != 0 {
        return Err(format!("serialized FMU state corrupt: unused {what} holds {x:?} instead of 0"));
    }
    Ok(())
}

/// Every scalar of `M`: value reference, its variable, component.
fn scalars<M: Model>() -> impl Iterator<Item = (usize, &'static Variable, usize)> {
    M::scalars().iter().enumerate().map(|(vr, s)| (vr, &M::VARIABLES[s.var as usize], s.k as usize))
}

/// The output invariant: `Err` naming the first non-finite output of
/// `values` and what led there (see [`non_finite_output_message`]).
pub(crate) fn non_finite_output<M: Model>(values: &[f64], after_step: bool) -> Result<(), String> {
    if cfg!(feature = "negative-control") {
        return Ok(());
    }
    match non_finite_output_message::<M>(values, after_step) {
        Some(message) => Err(message),
        None => Ok(()),
    }
}

/// If an output in `values` is non-finite: a message naming it and what led
/// there — the inputs of largest magnitude after a step (`after_step`), else
/// the parameters furthest from their start values. Models use it to refuse
/// a step before they commit it.
pub fn non_finite_output_message<M: Model>(values: &[f64], after_step: bool) -> Option<String> {
    let (vr, var, k) =
        scalars::<M>().find(|&(vr, v, _)| v.causality == Causality::Output && !values[vr].is_finite())?;
    Some(format!(
        "output `{}` (vr {vr}) = {} is not finite: the computation overflowed ({})",
        var.scalar_name(k),
        fmt_value(var.ty, values[vr]),
        suspects::<M>(values, after_step)
    ))
}

/// The inputs of largest magnitude (`inputs`), or the parameters furthest
/// (relatively) from their start values: the likely causes of an overflow.
pub fn suspects<M: Model>(values: &[f64], inputs: bool) -> String {
    let (causality, ranking) = match inputs {
        true => (Causality::Input, "inputs of largest magnitude"),
        false => (Causality::Parameter, "parameters furthest from their start values"),
    };
    let distance = |start: f64, x: f64| match inputs {
        true => x.abs(),
        false => (x - start).abs() / start.abs().max(f64::MIN_POSITIVE),
    };
    let mut ranked: Vec<(f64, String)> = scalars::<M>()
        .filter(|&(vr, v, k)| v.causality == causality && values[vr] != (v.start)(k))
        .map(|(vr, v, k)| {
            let shown = format!("`{}` = {}", v.scalar_name(k), fmt_value(v.ty, values[vr]));
            (distance((v.start)(k), values[vr]), shown)
        })
        .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let named: Vec<String> = ranked.into_iter().take(3).map(|(_, shown)| shown).collect();
    match named.is_empty() {
        true => format!("all {} are at their start values", if inputs { "inputs" } else { "parameters" }),
        false => format!("{ranking}: {}", named.join(", ")),
    }
}

/// The values of a restored value buffer: parameters within their declared
/// min/max, Integers whole, Booleans 0 or 1 (what setting them ensures), and
/// outputs within their declared min/max (what the model computes).
pub(crate) fn declared_values<M: Model>(values: &[f64]) -> Result<(), String> {
    for (vr, var, k) in scalars::<M>() {
        let x = values[vr];
        let whole = var.ty == VarType::Real || x.fract() == 0.0;
        let boolean = var.ty != VarType::Boolean || x == 0.0 || x == 1.0;
        let ranged = var.causality != Causality::Input || matches!(var.ty, VarType::Integer | VarType::Enumeration);
        let inside = !ranged || (var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m));
        if !(whole && boolean && inside) {
            let range = format!(
                "[{}, {}]",
                var.min.map_or("-inf".into(), |m| fmt_value(var.ty, m)),
                var.max.map_or("inf".into(), |m| fmt_value(var.ty, m))
            );
            let what = match var.causality {
                Causality::Output => format!("an output value outside its declared range {range}"),
                _ => "not a value it can be set to".to_string(),
            };
            return Err(format!("serialized FMU state corrupt: `{}` = {x:?} is {what}", var.scalar_name(k)));
        }
    }
    Ok(())
}
