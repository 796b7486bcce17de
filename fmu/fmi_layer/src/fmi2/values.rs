//! The FMI 2.0 getters and setters of variables and statuses: one value
//! reference per scalar, each call a translation to [`values`] of the core.

use crate::core::access::{refs, target, variable, wrong_type};
use crate::core::call::call;
use crate::core::machine::{Api, GET, SET, STATUS};
use crate::core::values::{self, Fmi2};
use crate::ffi::*;
use crate::log::Category;
use crate::model::Model;
use crate::variable::VarType;
use libc::size_t;

const API: Api = Api::Fmi2;

/// `fmi2GetString` / `fmi2SetString`: the models have no String variables,
/// so only `nvr = 0` succeeds.
unsafe fn strings<M: Model>(
    c: fmi2Component,
    name: &str,
    allowed: u8,
    vr: *const u32,
    nvr: size_t,
    value_null: bool,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe {
        call::<M>(API, c, name, allowed, format_args!("nvr = {nvr}"), |_| {
            let vrs = refs::<M>(vr, nvr)?;
            if nvr > 0 && value_null {
                return Err(format!("value is a null pointer, but {nvr} elements are expected"));
            }
            match vrs.first() {
                None => Ok(fmi2OK),
                Some(&r) => {
                    Err(format!("{} (this FMU has no String variables)", wrong_type(variable::<M>(r)?, "String")))
                }
            }
        })
    }
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { values::get::<M, Fmi2, _>(c, "fmi2GetReal", VarType::Real, (vr, nvr, value, nvr), |x| x) }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe {
        values::get::<M, Fmi2, _>(c, "fmi2GetInteger", VarType::Integer, (vr, nvr, value, nvr), |x| x as fmi2Integer)
    }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe {
        values::get::<M, Fmi2, _>(c, "fmi2GetBoolean", VarType::Boolean, (vr, nvr, value, nvr), |x| (x != 0.0).into())
    }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { strings::<M>(c, "fmi2GetString", GET, vr, nvr, value.is_null()) }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { values::set::<M, Fmi2, _>(c, "fmi2SetReal", VarType::Real, (vr, nvr, value, nvr), |x| x) }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { values::set::<M, Fmi2, _>(c, "fmi2SetInteger", VarType::Integer, (vr, nvr, value, nvr), f64::from) }
}

/// Only `fmi2True` and `fmi2False`.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { values::set::<M, Fmi2, _>(c, "fmi2SetBoolean", VarType::Boolean, (vr, nvr, value, nvr), f64::from) }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { strings::<M>(c, "fmi2SetString", SET, vr, nvr, value.is_null()) }
}

/// Name of each `fmi2StatusKind`, and why a function without it lacks it.
const STATUS_KINDS: [(&str, &str); 4] = [
    ("fmi2DoStepStatus", "it exists only after fmi2DoStep returned fmi2Pending, which this FMU never does"),
    ("fmi2PendingStatus", "it exists only after fmi2DoStep returned fmi2Pending, which this FMU never does"),
    ("fmi2LastSuccessfulTime", "it is a Real status, see fmi2GetRealStatus"),
    ("fmi2Terminated", "it is a Boolean status, see fmi2GetBooleanStatus"),
];

/// `fmi2Get<type>Status`: `*value = available(time)` if the kind is
/// available from this function, else `fmi2Discard` (logged under
/// `logStatusDiscard`). An unknown kind is an error.
unsafe fn status<M: Model, T>(
    c: fmi2Component,
    name: &str,
    kind: fmi2StatusKind,
    value: *mut T,
    available: impl FnOnce(f64) -> Option<T>,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe {
        call::<M>(API, c, name, STATUS, format_args!("s = {kind}"), |inst| {
            let known = usize::try_from(kind).ok().and_then(|k| STATUS_KINDS.get(k));
            let (kind_name, why) = known.ok_or_else(|| format!("unknown status kind {kind}"))?;
            let out = target(value, "value")?;
            if let Some(v) = available(inst.run.time) {
                *out = v;
                return Ok(fmi2OK);
            }
            let message = format!("{name}: {kind_name} is not available: {why}");
            inst.log.debug(fmi2Discard, Category::StatusDiscard, &message);
            Ok(fmi2Discard)
        })
    }
}

pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { status::<M, _>(c, "fmi2GetStatus", kind, value, |_| None) }
}

/// `fmi2LastSuccessfulTime`: the current time.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe {
        status::<M, _>(c, "fmi2GetRealStatus", kind, value, |time| (kind == fmi2LastSuccessfulTime).then_some(time))
    }
}

pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { status::<M, _>(c, "fmi2GetIntegerStatus", kind, value, |_| None) }
}

/// `fmi2Terminated`: always false (the models never ask to stop).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { status::<M, _>(c, "fmi2GetBooleanStatus", kind, value, |_| (kind == fmi2Terminated).then_some(fmi2False)) }
}

pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers are null or as the FMI 2.0 standard requires.
    unsafe { status::<M, _>(c, "fmi2GetStringStatus", kind, value, |_| None) }
}
