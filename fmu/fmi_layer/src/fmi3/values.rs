//! The FMI 3.0 getters and setters, each a translation to [`values`] of
//! the core: an array variable has one value reference (that of its first
//! scalar) and moves all its elements, `nValues` being the total;
//! `fmi3Boolean` is a C `bool`. Types without variables here succeed only
//! for `nValueReferences = 0`.
//!
//! # Safety
//! As [`crate::fmi3`].
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use crate::core::access::{refs, variable};
use crate::core::call::call;
use crate::core::machine::{Api, GET, SET};
use crate::core::values::{self, Fmi3};
use crate::ffi::*;
use crate::model::Model;
use crate::variable::VarType;
use libc::size_t;

const API: Api = Api::Fmi3;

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
    unsafe { values::get::<M, Fmi3, _>(c, "fmi3GetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn get_int32<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut i32, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { values::get::<M, Fmi3, _>(c, "fmi3GetInt32", VarType::Integer, (vr, nvr, v, n), |x| x as i32) }
}
pub unsafe fn get_boolean<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut u8, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { values::get::<M, Fmi3, _>(c, "fmi3GetBoolean", VarType::Boolean, (vr, nvr, v, n), |x| u8::from(x != 0.0)) }
}
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const f64,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { values::set::<M, Fmi3, _>(c, "fmi3SetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: size_t,
    v: *const i32,
    n: size_t,
) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { values::set::<M, Fmi3, _>(c, "fmi3SetInt32", VarType::Integer, (vr, nvr, v, n), f64::from) }
}
/// Enumerations (FMI 3.0 reads and writes them as `Int64`).
pub unsafe fn get_int64<M: Model>(c: fmi3Instance, vr: *const u32, nvr: size_t, v: *mut i64, n: size_t) -> fmi3Status {
    // SAFETY: the caller's pointers are null or as the FMI 3.0 standard requires.
    unsafe { values::get::<M, Fmi3, _>(c, "fmi3GetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as i64) }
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
    unsafe { values::set::<M, Fmi3, _>(c, "fmi3SetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as f64) }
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
    unsafe { values::set::<M, Fmi3, _>(c, "fmi3SetBoolean", VarType::Boolean, (vr, nvr, v, n), f64::from) }
}

/// States in which getters and setters of [`absent_type`] run.
pub const GET_STATES: u8 = GET;
pub const SET_STATES: u8 = SET;
