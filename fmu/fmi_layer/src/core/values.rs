//! Getting and setting variables, for both APIs, in the role of the
//! Reference FMUs' one `getFloat64` / `setFloat64` per type under both
//! shims: each value reference is resolved to the scalars it addresses
//! (FMI 2.0: that scalar; FMI 3.0: every element of the variable whose
//! first scalar it is), a set checks every value before it writes any, and
//! a conversion maps between the C type and the `f64` of the run's values.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the C API: each must be null
//! or valid for the use the FMI standards describe (arrays of the given
//! length, instances this FMU returned and has not freed), and an instance
//! must not be used by two threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use super::access::{check_set, refs, slice, slice_mut, typed, variable, wrong_type, Target};
use super::call::call;
use super::machine::{Api, GET, SET};
use crate::ffi::{fmi2OK, fmi2Status};
use crate::model::Model;
use crate::variable::VarType;
use libc::c_void;
use std::fmt;

/// The value references, their count, the values and their count (in
/// FMI 2.0 the count of references) of a get or set call.
pub(crate) type Values<P> = (*const u32, usize, P, usize);

/// An API as a type parameter of [`get`] and [`set`], so that what differs
/// between the APIs is decided when they are compiled, not per value.
pub(crate) trait Version {
    const API: Api;
    /// The name of the values argument in messages.
    const VALUES: &'static str;
}

/// FMI 2.0: one value reference per scalar.
pub(crate) enum Fmi2 {}

/// FMI 3.0: one value reference per variable.
pub(crate) enum Fmi3 {}

impl Version for Fmi2 {
    const API: Api = Api::Fmi2;
    const VALUES: &'static str = "value";
}

impl Version for Fmi3 {
    const API: Api = Api::Fmi3;
    const VALUES: &'static str = "values";
}

/// The counts as `api` logs them.
struct Counts {
    api: Api,
    nvr: usize,
    n_values: usize,
}

impl fmt::Display for Counts {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self.api {
            Api::Fmi2 => write!(f, "nvr = {}", self.nvr),
            Api::Fmi3 => write!(f, "nValueReferences = {}, nValues = {}", self.nvr, self.n_values),
        }
    }
}

/// The first scalar that value reference `vr` addresses in API `V`, if
/// it is of type `ty` ([`count`] of them from it).
#[inline(always)]
fn resolve<M: Model, V: Version>(vr: u32, ty: VarType) -> Result<Target, String> {
    match V::API {
        Api::Fmi2 => typed::<M>(vr, ty),
        Api::Fmi3 => {
            let t = variable::<M>(vr)?;
            if t.k != 0 {
                return Err(format!(
                    "unknown value reference {vr} (it is element {} of the array `{}`, value reference {})",
                    t.k + 1,
                    t.var.name,
                    vr as usize - t.k
                ));
            }
            if t.var.ty != ty {
                return Err(wrong_type(t, &format!("{ty:?}")));
            }
            Ok(t)
        }
    }
}

/// How many scalars a value reference resolved to `t` addresses in API `V`.
#[inline(always)]
fn count<V: Version>(t: Target) -> usize {
    match V::API {
        Api::Fmi2 => 1,
        Api::Fmi3 => t.var.size,
    }
}

/// The first scalar of value reference `vr` in a call whose references
/// [`references`] accepted: FMI 2.0 resolves it here (it is checked one by
/// one, as it goes); FMI 3.0 only looks it up (its element and type were
/// checked there).
#[inline(always)]
fn resolved<M: Model, V: Version>(vr: u32, ty: VarType) -> Result<Target, String> {
    match V::API {
        Api::Fmi2 => resolve::<M, V>(vr, ty),
        Api::Fmi3 => variable::<M>(vr),
    }
}

/// [`count`] for the value reference `vr`, already resolved.
#[inline(always)]
fn width<M: Model, V: Version>(vr: u32) -> usize {
    match V::API {
        Api::Fmi2 => 1,
        Api::Fmi3 => M::VARIABLES[M::scalars()[vr as usize].var as usize].size,
    }
}

/// `vr[..nvr]`; in FMI 3.0 each resolved, their scalars counted against
/// `n_values` (FMI 2.0 resolves them one by one as it goes).
///
/// # Safety
/// `vr` is null or points to `nvr` value references.
unsafe fn references<'a, M: Model, V: Version>(
    vr: *const u32,
    nvr: usize,
    ty: VarType,
    n_values: usize,
) -> Result<&'a [u32], String> {
    // SAFETY: per this function's contract.
    let vrs = unsafe { refs::<M>(vr, nvr)? };
    if V::API == Api::Fmi3 {
        let mut total = 0;
        for &r in vrs {
            total += count::<V>(resolve::<M, V>(r, ty)?);
        }
        if total != n_values {
            return Err(format!("nValues = {n_values}, but the {nvr} variables have {total} elements"));
        }
    }
    Ok(vrs)
}

/// Function `name` of API `V` that gets variables of type `ty`: the scalars
/// of each value reference in turn, each `conv(x)`.
pub(crate) unsafe fn get<M: Model, V: Version, T>(
    c: *mut c_void,
    name: &str,
    ty: VarType,
    (vr, nvr, value, n_values): Values<*mut T>,
    conv: fn(f64) -> T,
) -> fmi2Status {
    let api = V::API;
    let counts = Counts { api, nvr, n_values };
    // SAFETY: the caller's pointers are null or as the FMI standards require.
    unsafe {
        call::<M>(api, c, name, GET, format_args!("{counts}"), |inst| {
            let vrs = references::<M, V>(vr, nvr, ty, n_values)?;
            let mut out = slice_mut(value, n_values, V::VALUES)?.iter_mut();
            let values = &inst.run.values[..];
            for &r in vrs {
                let n = count::<V>(resolved::<M, V>(r, ty)?);
                // The values first: `zip` takes from `out` only what they give.
                for (&x, o) in values[r as usize..r as usize + n].iter().zip(&mut out) {
                    *o = conv(x);
                }
            }
            Ok(fmi2OK)
        })
    }
}

/// Function `name` of API `V` that sets variables of type `ty`: checks every
/// value `conv(v)` ([`check_set`]), then writes them all.
pub(crate) unsafe fn set<M: Model, V: Version, T: Copy>(
    c: *mut c_void,
    name: &str,
    ty: VarType,
    (vr, nvr, value, n_values): Values<*const T>,
    conv: fn(T) -> f64,
) -> fmi2Status {
    let api = V::API;
    let counts = Counts { api, nvr, n_values };
    // SAFETY: the caller's pointers are null or as the FMI standards require.
    unsafe {
        call::<M>(api, c, name, SET, format_args!("{counts}"), |inst| {
            let vrs = references::<M, V>(vr, nvr, ty, n_values)?;
            let vals = slice(value, n_values, V::VALUES)?;
            let mut i = 0;
            for &r in vrs {
                let t = resolved::<M, V>(r, ty)?;
                let n = count::<V>(t);
                for k in 0..n {
                    check_set(t.element(k), inst.run.state, conv(vals[i + k]))?;
                }
                i += n;
            }
            let mut i = 0;
            for &r in vrs {
                let n = width::<M, V>(r);
                for k in 0..n {
                    inst.run.values[r as usize + k] = conv(vals[i + k]);
                }
                i += n;
            }
            Ok(fmi2OK)
        })
    }
}
