//! The FMI 3.0 co-simulation functions, generic over the model, on the same
//! instance, state machine, guards, value buffer and FMU state as the FMI
//! 2.0 ones ([`crate::api`]): the `fmi3...` symbols that
//! [`export_fmi3!`](crate::export_fmi3) defines call these one to one.
//!
//! Differences from FMI 2.0, all from the standard: the start and stop time
//! come with `fmi3EnterInitializationMode`; `fmi3ExitInitializationMode`
//! enters step mode directly (no event mode: `hasEventMode="false"`, and
//! `eventModeUsed = true` is refused); an array variable has one value
//! reference (that of its first scalar) and `fmi3Get/SetFloat64` move all
//! its elements, `nValues` being the total; `fmi3Boolean` is a C `bool`;
//! the logger has no instance-name argument. Clocks, event mode,
//! configuration mode, directional and adjoint derivatives, output
//! derivatives, intermediate update and the Float32/(U)IntN/String/Binary
//! types are not provided: their functions return `fmi3Error` saying why
//! (or, for a type without variables, succeed only for `nValueReferences =
//! 0`).
//!
//! # Safety
//! As [`crate::api`]: every pointer is null or valid for the use the FMI 3.0
//! standard describes, and an instance is not used by two threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use crate::api::{c_str, check_set, slice, slice_mut, typed, unsupported, variable, GET, INST, LIVE, SET};
use crate::ffi::*;
use crate::guards;
use crate::instance::{call_api, outcome, Api, Instance, State};
use crate::log::Logger;
use crate::model::{Model, VarType, Variable};
use std::ffi::{CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

const API: Api = Api::Fmi3;

pub fn get_version() -> fmi3String {
    c"3.0".as_ptr()
}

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
        t => Err(crate::api::wrong_type(t, &format!("{ty:?}"))),
    }
}

/// The variables `vr[..nvr]` of type `ty`, checked against `n_values`
/// (the total number of their elements).
unsafe fn resolve<'a, M: Model>(vr: *const u32, nvr: usize, ty: VarType, n_values: usize) -> Result<&'a [u32], String> {
    let vrs = unsafe { crate::api::refs::<M>(vr, nvr)? };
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
    (vr, nvr, value, n_values): (*const u32, usize, *mut T, usize),
    conv: fn(f64) -> T,
) -> fmi3Status {
    let args = format_args!("nValueReferences = {nvr}, nValues = {n_values}");
    unsafe {
        call_api::<M>(API, c, name, GET, args, |inst| {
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
    (vr, nvr, value, n_values): (*const u32, usize, *const T, usize),
    conv: fn(T) -> f64,
) -> fmi3Status {
    let args = format_args!("nValueReferences = {nvr}, nValues = {n_values}");
    unsafe {
        call_api::<M>(API, c, name, SET, args, |inst| {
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
    nvr: usize,
) -> fmi3Status {
    unsafe {
        call_api::<M>(API, c, name, allowed, format_args!("nValueReferences = {nvr}"), |_| {
            let vrs = crate::api::refs::<M>(vr, nvr)?;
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

/// `fmi3InstantiateCoSimulation`: needs this FMU's instantiation token and
/// a non-null instance name; the logger may be null. Event mode, early
/// return and intermediate variables are not offered; `visible` and the
/// resource path are not used.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate: *const u32,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let name = match instance_name.is_null() {
        true => CString::default(),
        false => unsafe { CStr::from_ptr(instance_name) }.to_owned(),
    };
    let mut log = Logger::new3(name, env, log_message, logging_on != 0);
    let function = "fmi3InstantiateCoSimulation";
    log.call(function, format_args!("loggingOn = {logging_on}, eventModeUsed = {event_mode_used}"));
    let created = catch_unwind(AssertUnwindSafe(|| {
        if instance_name.is_null() {
            return Err("instanceName is a null pointer".to_string());
        }
        guards::boolean_arg("visible", visible.into())?;
        guards::boolean_arg("loggingOn", logging_on.into())?;
        guards::boolean_arg("earlyReturnAllowed", early_return_allowed.into())?;
        if guards::boolean_arg("eventModeUsed", event_mode_used.into())? {
            return Err("eventModeUsed = true, but this FMU has no event mode (hasEventMode=\"false\")".into());
        }
        if n_required_intermediate != 0 {
            return Err(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate}, but this FMU provides no intermediate update"
            ));
        }
        let token = unsafe { c_str(token, "instantiationToken")? };
        crate::validate_variables::<M>()?;
        let own = crate::guid::<M>();
        if token != own {
            return Err(format!(
                "instantiationToken \"{token}\" does not match the token of this FMU \"{own}\": the model description is not this binary's"
            ));
        }
        Ok(M::new())
    }));
    match outcome(function, created) {
        Ok(model) => Instance::into_raw(model, log, API),
        Err((status, message)) => {
            log.error(status, message);
            null_mut()
        }
    }
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`:
/// this FMU is co-simulation only; logs why and returns null.
pub unsafe fn instantiate_other(
    function: &str,
    instance_name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let name = match instance_name.is_null() {
        true => CString::default(),
        false => unsafe { CStr::from_ptr(instance_name) }.to_owned(),
    };
    let mut log = Logger::new3(name, env, log_message, false);
    log.error(fmi2Error, format!("{function}: this FMU supports only co-simulation (fmi3InstantiateCoSimulation)"));
    null_mut()
}

pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    unsafe { Instance::<M>::free(c, API) }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        crate::api::set_debug_logging_as::<M>(API, "fmi3SetDebugLogging", c, i32::from(logging_on), n, categories)
    }
}

/// Records `startTime` (finite) and `stopTime` if defined (finite and
/// greater), then enters initialization mode; the tolerance, if defined,
/// must be finite and > 0 but is not used.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: fmi3Boolean,
    stop_time: f64,
) -> fmi3Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let args = format_args!("startTime = {start_time:?}, stopTime = {stop:?}");
    unsafe {
        call_api::<M>(API, c, "fmi3EnterInitializationMode", INST, args, |inst| {
            guards::tolerance(guards::boolean_arg("toleranceDefined", tolerance_defined.into())?, tolerance)?;
            guards::boolean_arg("stopTimeDefined", stop_time_defined.into())?;
            crate::api::set_times::<M>(&mut inst.run, start_time, stop)?;
            inst.run.state = State::InitializationMode;
            Ok(fmi2OK)
        })
    }
}

/// Runs `Model::initialize` and enters step mode.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { crate::api::exit_initialization_mode_as::<M>(API, "fmi3ExitInitializationMode", c) }
}

pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { crate::api::terminate_as::<M>(API, "fmi3Terminate", c) }
}

pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { crate::api::reset_as::<M>(API, "fmi3Reset", c) }
}

/// `fmi3DoStep`: as `fmi2DoStep`; never asks for event handling, never
/// terminates or returns early; `lastSuccessfulTime` is the new time.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: f64,
    h: f64,
    no_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut f64,
) -> fmi3Status {
    let outs = [event_handling_needed, terminate_simulation, early_return];
    if outs.iter().any(|p| p.is_null()) || last_successful_time.is_null() {
        return unsafe {
            call_api::<M>(API, c, "fmi3DoStep", LIVE, format_args!(""), |_| {
                Err("eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be null"
                    .into())
            })
        };
    }
    let status = unsafe { crate::api::do_step_as::<M>(API, "fmi3DoStep", c, t, h, i32::from(no_prior)) };
    if status == fmi2OK {
        for p in outs {
            unsafe { *p = 0 };
        }
        // SAFETY: checked above; the instance is alive (the step succeeded).
        unsafe { *last_successful_time = Instance::<M>::from_ptr(c, API).map_or(t + h, |i| i.run.time) };
    }
    status
}

pub unsafe fn get_float64<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut f64, n: usize) -> fmi3Status {
    unsafe { get::<M, _>(c, "fmi3GetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn get_int32<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut i32, n: usize) -> fmi3Status {
    unsafe { get::<M, _>(c, "fmi3GetInt32", VarType::Integer, (vr, nvr, v, n), |x| x as i32) }
}
pub unsafe fn get_boolean<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut u8, n: usize) -> fmi3Status {
    unsafe { get::<M, _>(c, "fmi3GetBoolean", VarType::Boolean, (vr, nvr, v, n), |x| u8::from(x != 0.0)) }
}
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *const f64,
    n: usize,
) -> fmi3Status {
    unsafe { set::<M, _>(c, "fmi3SetFloat64", VarType::Real, (vr, nvr, v, n), |x| x) }
}
pub unsafe fn set_int32<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const i32, n: usize) -> fmi3Status {
    unsafe { set::<M, _>(c, "fmi3SetInt32", VarType::Integer, (vr, nvr, v, n), f64::from) }
}
/// Enumerations (FMI 3.0 reads and writes them as `Int64`).
pub unsafe fn get_int64<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut i64, n: usize) -> fmi3Status {
    unsafe { get::<M, _>(c, "fmi3GetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as i64) }
}
/// Enumerations; a value is checked against the items' range after its
/// conversion to `f64`, exact for every value an item can have.
pub unsafe fn set_int64<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const i64, n: usize) -> fmi3Status {
    unsafe { set::<M, _>(c, "fmi3SetInt64", VarType::Enumeration, (vr, nvr, v, n), |x| x as f64) }
}
/// Only `false` (0) and `true` (1): other bytes are not a C `bool`.
pub unsafe fn set_boolean<M: Model>(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const u8, n: usize) -> fmi3Status {
    unsafe { set::<M, _>(c, "fmi3SetBoolean", VarType::Boolean, (vr, nvr, v, n), f64::from) }
}

/// The FMU state functions, as FMI 2.0's.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    unsafe { crate::api::get_fmu_state_as::<M>(API, "fmi3GetFMUState", c, s) }
}
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
    unsafe { crate::api::set_fmu_state_as::<M>(API, "fmi3SetFMUState", c, s) }
}
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    unsafe { crate::api::free_fmu_state_as::<M>(API, "fmi3FreeFMUState", c, s) }
}
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status {
    unsafe { crate::api::serialized_fmu_state_size_as::<M>(API, "fmi3SerializedFMUStateSize", c, s, size) }
}
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState, b: *mut u8, size: usize) -> fmi3Status {
    unsafe { crate::api::serialize_fmu_state_as::<M>(API, "fmi3SerializeFMUState", c, s, b.cast(), size) }
}
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    b: *const u8,
    size: usize,
    s: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe { crate::api::de_serialize_fmu_state_as::<M>(API, "fmi3DeserializeFMUState", c, b.cast(), size, s) }
}

/// A function of a capability this FMU does not have: `fmi3Error` with why.
pub unsafe fn not_provided<M: Model>(c: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    unsafe { unsupported::<M>(API, c, name, why) }
}

/// States in which getters and setters of [`absent_type`] run.
pub const GET_STATES: u8 = GET;
pub const SET_STATES: u8 = SET;
