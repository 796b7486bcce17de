//! The FMI 3.0 getters and setters: an array variable has one value
//! reference (that of its first scalar) and moves all its elements,
//! `nValues` being the total; `fmi3Boolean` is a C `bool`. Types without
//! variables here succeed only for `nValueReferences = 0`.
//!
//! # Safety
//! As [`crate::fmi3`].
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use crate::core::access::{check_set, refs, slice, slice_mut, typed, variable, wrong_type};
use crate::core::machine::{call, Api, GET, SET};
use crate::ffi::*;
use crate::model::Model;
use crate::variable::{VarType, Variable};
use libc::size_t;

const API: Api = Api::Fmi3;

/// The variable whose FMI 3.0 value reference is `vr` (its first scalar's).
fn variable3<M: Model>(vr: u32, ty: VarType) -> Result<&'static Variable, String> {
    let t = variable::<M>(vr)?;
    if t.k != 0 {
        return Err(format!(
            "unknown value reference {vr} (it is element {} of the array `{}`, value reference {})",
            t.k + 1,
            t.var.name,
            vr as usize - t.k
        ));
    }
    match typed::<M>(vr, ty)? {
        t if t.var.ty == ty => Ok(t.var),
        t => Err(wrong_type(t, &format!("{ty:?}"))),
    }
}

/// The variables `vr[..nvr]` of type `ty`, checked against `n_values`
/// (the total number of their elements).
unsafe fn resolve<'a, M: Model>(
    vr: *const u32,
    nvr: size_t,
    ty: VarType,
    n_values: size_t,
) -> Result<&'a [u32], String> {
    // SAFETY: `vr` is null or `nvr` value references (the caller's contract).
    let vrs = unsafe { refs::<M>(vr, nvr)? };
    let mut total = 0;
    for &r in vrs {
        total += variable3::<M>(r, ty)?.size;
    }
    if total != n_values {
        return Err(format!("nValues = {n_values}, but the {nvr} variables have {total} elements"));
    }
    Ok(vrs)
}

/// `fmi3Get<type>`: the elements of each variable in turn.
unsafe fn get<M: Model, T>(
    c: fmi3Instance,
    name: &str,
    ty: VarType,
    (vr, nvr, value, n_values): (*const u32, size_t, *mut T, size_t),
    conv: fn(f64) -> T,
) -> fmi3Status {
    let args = format_args!("nValueReferences = {nvr}, nValues = {n_values}");
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe {
        call::<M>(API, c, name, GET, args, |inst| {
            let vrs = resolve::<M>(vr, nvr, ty, n_values)?;
            let out = slice_mut(value, n_values, "values")?;
            let mut i = 0;
            for &r in vrs {
                for k in 0..variable3::<M>(r, ty)?.size {
                    out[i] = conv(inst.run.values[r as usize + k]);
                    i += 1;
                }
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi3Set<type>`: checks every element, then sets them all.
unsafe fn set<M: Model, T: Copy>(
    c: fmi3Instance,
    name: &str,
    ty: VarType,
    (vr, nvr, value, n_values): (*const u32, size_t, *const T, size_t),
    conv: fn(T) -> f64,
) -> fmi3Status {
    let args = format_args!("nValueReferences = {nvr}, nValues = {n_values}");
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe {
        call::<M>(API, c, name, SET, args, |inst| {
            let vrs = resolve::<M>(vr, nvr, ty, n_values)?;
            let vals = slice(value, n_values, "values")?;
            let mut i = 0;
            for &r in vrs {
                for k in 0..variable3::<M>(r, ty)?.size {
                    check_set(variable::<M>(r + k as u32)?, inst.run.state, conv(vals[i]))?;
                    i += 1;
                }
            }
            let mut i = 0;
            for &r in vrs {
                for k in 0..variable3::<M>(r, ty)?.size {
                    inst.run.values[r as usize + k] = conv(vals[i]);
                    i += 1;
                }
            }
            Ok(fmi2OK)
        })
    }
}

/// Get/set of a type this layer has no variables of: only `nvr = 0`.
pub unsafe fn absent_type<M: Model>(
    c: fmi3Instance,
    name: &str,
    allowed: u8,
    vr: *const u32,
    nvr: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe {
        call::<M>(API, c, name, allowed, format_args!("nValueReferences = {nvr}"), |_| {
            let vrs = refs::<M>(vr, nvr)?;
            match vrs.first() {
                None => Ok(fmi2OK),
                Some(&r) => Err(format!(
                    "`{}` (vr {r}) is of type {:?}: this FMU has no variables of the type of {name}",
                    variable::<M>(r)?.var.name,
                    variable::<M>(r)?.var.ty
                )),
            }
        })
    }
}

pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *mut f64,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { get::<M, _>(c, "fmi3GetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn get_int32<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut i32, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { get::<M, _>(c, "fmi3GetInt32", VarType::Integer, (vr, nvr, v, n), |x| x as i32) }
}
pub unsafe fn get_boolean<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut u8, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { get::<M, _>(c, "fmi3GetBoolean", VarType::Boolean, (vr, nvr, v, n), |x| u8::from(x != 0.0)) }
}
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const f64,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { set::<M, _>(c, "fmi3SetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const i32,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { set::<M, _>(c, "fmi3SetInt32", VarType::Integer, (vr, nvr, v, n), f64::from) }
}
/// Enumerations (FMI 3.0 reads and writes them as `Int64`).
pub unsafe fn get_int64<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut i64, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { get::<M, _>(c, "fmi3GetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as i64) }
}
/// Enumerations; a value is checked against the items' range after its
/// conversion to `f64`, exact for every value an item can have.
pub unsafe fn set_int64<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const i64,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { set::<M, _>(c, "fmi3SetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as f64) }
}
/// Only `false` (0) and `true` (1): other bytes are not a C `bool`.
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const u8,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { set::<M, _>(c, "fmi3SetBoolean", VarType::Boolean, (vr, nvr, v, n), f64::from) }
}

/// States in which getters and setters of [`absent_type`] run.
pub const GET_STATES: u8 = GET;
pub const SET_STATES: u8 = SET;
