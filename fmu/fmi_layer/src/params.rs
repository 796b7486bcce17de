//! A model crate's parameter table ([`paramtable::Param`]) as FMI
//! variables, and the value buffer ↔ parameter struct mappings derived from
//! it: the FMU declares its inputs and outputs, the table its parameters.

use crate::reviewed::check_reviewed;
use crate::variable::{value_reference, variable, Causality, VarType, Variable};
use crate::Model;
use paramtable::{Kind, Param, ParamError};

/// The parameter `p` as an FMI variable: a Real or Integer with the table's
/// range as min/max (an infinite end: none), a choice as an Enumeration of
/// its items.
pub const fn parameter<P>(p: &Param<P>) -> Variable {
    let ty = match p.kind {
        Kind::Real => VarType::Real,
        Kind::Integer => VarType::Integer,
        Kind::Boolean => VarType::Boolean,
        Kind::Choice(_) => VarType::Enumeration,
    };
    let mut v = variable(p.name, ty, Causality::Parameter, p.size, p.units, p.description).labels(p.labels);
    v.start = p.default;
    match p.kind {
        Kind::Real | Kind::Integer => {
            let (min, max) = (*p.range.start(), *p.range.end());
            if min.is_finite() {
                v.min = Some(min);
            }
            if max.is_finite() {
                v.max = Some(max);
            }
            v
        }
        Kind::Boolean => v,
        Kind::Choice(c) => v.enumeration(c),
    }
}

/// The declaration of an FMU: `io` (its inputs and outputs), then every
/// parameter of `params` in table order; `N` is `io.len() + params.len()`.
///
/// # Panics
/// If `N` is not (at compile time in a `const`).
pub const fn declaration<P, const N: usize>(io: &[Variable], params: &[Param<P>]) -> [Variable; N] {
    assert!(N == io.len() + params.len(), "N must be io.len() + params.len()");
    let mut out = [io[0]; N];
    let mut i = 0;
    while i < io.len() {
        out[i] = io[i];
        i += 1;
    }
    let mut j = 0;
    while j < params.len() {
        out[io.len() + j] = parameter(&params[j]);
        j += 1;
    }
    out
}

/// The parameters held in the value buffer `values` of the declaration
/// `vars`, each component checked against the table; the relations between
/// parameters are the model's to check.
pub fn params_from<P: Default>(vars: &[Variable], params: &[Param<P>], values: &[f64]) -> Result<P, ParamError> {
    let mut p = P::default();
    for param in params {
        let first = value_reference(vars, param.name);
        for k in 0..param.size {
            let x = values[first + k];
            param.check(k, x)?;
            (param.set)(&mut p, k, x);
        }
    }
    Ok(p)
}

/// Writes `p` into the parameter slots of `values` (inverse of [`params_from`]).
pub fn params_into<P>(vars: &[Variable], params: &[Param<P>], p: &P, values: &mut [f64]) {
    for param in params {
        let first = value_reference(vars, param.name);
        for k in 0..param.size {
            values[first + k] = (param.get)(p, k);
        }
    }
}

/// The reviewed copy `<dir>/<id>.symbols` of the paper symbols of `M`'s
/// parameter table `params` ([`paramtable::symbols`], shown by
/// docs/variables.md): `Ok` if it is current. With
/// `UPDATE_MODEL_DESCRIPTION=1` in the environment it is rewritten first.
pub fn check_reviewed_symbols<M: Model, P>(dir: &std::path::Path, params: &[Param<P>]) -> Result<(), String> {
    check_reviewed(&[(dir.join(format!("{}.symbols", M::MODEL_IDENTIFIER)), paramtable::symbols(params))])
}
