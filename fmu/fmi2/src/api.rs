//! The FMI 2.0 co-simulation functions, generic over the model. The
//! `fmi2...` symbols that [`export_fmi2!`](crate::export_fmi2) defines call
//! these one to one, with the same arguments.
//!
//! Every function returns `fmi2Error` for a null or foreign component and,
//! with a logged message, for a call in a state that does not allow it, for
//! a null pointer where data is needed, and for an invalid argument; then
//! nothing has changed. A panic in the model gives `fmi2Fatal`.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the C API: each must be null
//! or valid for the use the FMI 2.0 standard describes (arrays of the given
//! length, NUL-terminated strings, components and FMU states this FMU
//! returned and has not freed), and an instance must not be used by two
//! threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use crate::description::{fmt_value, validate_variables};
use crate::ffi::*;
use crate::guards;
use crate::instance::{call, call_api, check, outcome, Api, Instance, Run, Snapshot, State};
use crate::log::{Category, Logger};
use crate::model::{Causality, Model, VarType, Variable};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

pub(crate) const INST: u8 = State::Instantiated as u8;
pub(crate) const INIT: u8 = State::InitializationMode as u8;
pub(crate) const STEP: u8 = State::StepComplete as u8;
pub(crate) const TERM: u8 = State::Terminated as u8;
pub(crate) const ERR: u8 = State::Error as u8;
/// Every state but error and fatal.
pub(crate) const LIVE: u8 = INST | INIT | STEP | TERM;
/// States that allow `fmi2Get{Real,Integer,Boolean,String}`.
pub(crate) const GET: u8 = INIT | STEP | TERM | ERR;
/// States that allow `fmi2Set{Real,Integer,Boolean,String}`.
pub(crate) const SET: u8 = INST | INIT | STEP;

/// `n` elements at `p` (`p` may be anything when `n == 0`).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    match n {
        0 => Ok(&[]),
        _ if p.is_null() => Err(format!("{what} is a null pointer, but {n} elements are expected")),
        _ => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    match n {
        0 => Ok(&mut []),
        _ if p.is_null() => Err(format!("{what} is a null pointer, but {n} elements are expected")),
        _ => Ok(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

pub(crate) unsafe fn target<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    unsafe { p.as_mut() }.ok_or_else(|| format!("{what} is a null pointer"))
}

pub(crate) unsafe fn c_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| format!("{what} is not UTF-8"))
}

/// `vr[0..nvr]`, with at most as many entries as there are scalars.
pub(crate) unsafe fn refs<'a, M: Model>(vr: *const u32, nvr: usize) -> Result<&'a [u32], String> {
    let n = M::scalars().len();
    if nvr > n {
        return Err(format!("nvr = {nvr} exceeds the number of variables ({n})"));
    }
    unsafe { slice(vr, nvr, "vr") }
}

/// A scalar addressed by a value reference: its variable and component.
#[derive(Clone, Copy)]
pub(crate) struct Target {
    pub(crate) var: &'static Variable,
    pub(crate) k: usize,
    pub(crate) vr: u32,
}

impl Target {
    pub(crate) fn name(&self) -> String {
        self.var.scalar_name(self.k)
    }
}

pub(crate) fn variable<M: Model>(vr: u32) -> Result<Target, String> {
    let scalars = M::scalars();
    let s = scalars
        .get(vr as usize)
        .ok_or_else(|| format!("unknown value reference {vr} (the model has {} variables)", scalars.len()))?;
    Ok(Target { var: &M::VARIABLES[s.var as usize], k: s.k as usize, vr })
}

pub(crate) fn wrong_type(t: Target, wanted: &str) -> String {
    format!("`{}` (vr {}) is of type {:?}, not {wanted}", t.name(), t.vr, t.var.ty)
}

/// The scalar `vr` if it exists and is of type `ty`.
pub(crate) fn typed<M: Model>(vr: u32, ty: VarType) -> Result<Target, String> {
    let t = variable::<M>(vr)?;
    // FMI 2.0 reads and writes an Enumeration as an Integer.
    if t.var.ty == ty || (ty == VarType::Integer && t.var.ty == VarType::Enumeration) {
        Ok(t)
    } else {
        Err(wrong_type(t, &format!("{ty:?}")))
    }
}

/// May scalar `t` take the value `x` in `state`? Outputs never; parameters
/// not after initialization; Reals must be finite; declared min/max hold for
/// Integers and parameters (not for Real inputs, which may overshoot).
pub(crate) fn check_set(t: Target, state: State, x: f64) -> Result<(), String> {
    let (var, name, vr) = (t.var, || t.name(), t.vr);
    match var.causality {
        Causality::Output => return Err(format!("`{}` (vr {vr}) is an output and cannot be set", name())),
        Causality::Parameter if state == State::StepComplete => {
            return Err(format!("`{}` (vr {vr}) is a parameter and cannot be set after initialization", name()))
        }
        _ => {}
    }
    let shown = || fmt_value(var.ty, x);
    if !x.is_finite() {
        return Err(format!("`{}` = {} is not a finite number", name(), shown()));
    }
    if var.ty == VarType::Boolean {
        // The name is formatted only here: a set call builds no String per value.
        guards::boolean_value(var, &name(), vr, x)?;
    }
    if var.ty == VarType::Real && var.causality != Causality::Parameter {
        return Ok(());
    }
    if let Some(min) = var.min.filter(|&min| x < min) {
        return Err(format!("`{}` = {} is below its minimum {}", name(), shown(), fmt_value(var.ty, min)));
    }
    if let Some(max) = var.max.filter(|&max| x > max) {
        return Err(format!("`{}` = {} is above its maximum {}", name(), shown(), fmt_value(var.ty, max)));
    }
    Ok(())
}

/// `fmi2Get<type>`: `value[i] = conv(values[vr[i]])`.
unsafe fn get<M: Model, T>(
    c: fmi2Component,
    name: &str,
    ty: VarType,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *mut T),
    conv: fn(f64) -> T,
) -> fmi2Status {
    unsafe {
        call::<M>(c, name, GET, format_args!("nvr = {nvr}"), |inst| {
            let vrs = refs::<M>(vr, nvr)?;
            let out = slice_mut(value, nvr, "value")?;
            for (o, &r) in out.iter_mut().zip(vrs) {
                typed::<M>(r, ty)?;
                *o = conv(inst.run.values[r as usize]);
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2Set<type>`: checks every pair, then `values[vr[i]] = conv(value[i])`.
unsafe fn set<M: Model, T: Copy>(
    c: fmi2Component,
    name: &str,
    ty: VarType,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *const T),
    conv: fn(T) -> f64,
) -> fmi2Status {
    unsafe {
        call::<M>(c, name, SET, format_args!("nvr = {nvr}"), |inst| {
            let vrs = refs::<M>(vr, nvr)?;
            let vals = slice(value, nvr, "value")?;
            for (&r, &v) in vrs.iter().zip(vals) {
                check_set(typed::<M>(r, ty)?, inst.run.state, conv(v))?;
            }
            for (&r, &v) in vrs.iter().zip(vals) {
                inst.run.values[r as usize] = conv(v);
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetString` / `fmi2SetString`: the models have no String variables,
/// so only `nvr = 0` succeeds.
unsafe fn strings<M: Model>(
    c: fmi2Component,
    name: &str,
    allowed: u8,
    vr: *const u32,
    nvr: usize,
    value_null: bool,
) -> fmi2Status {
    unsafe {
        call::<M>(c, name, allowed, format_args!("nvr = {nvr}"), |_| {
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

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// `loggingOn` enables exactly the listed categories (all if none are
/// listed); `!loggingOn` disables the listed ones (all if none). Errors are
/// always reported. An unknown category is an error and changes nothing.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe { set_debug_logging_as::<M>(Api::Fmi2, "fmi2SetDebugLogging", c, logging_on, n_categories, categories) }
}

/// [`set_debug_logging`] for the C API `api`, as function `name`.
pub(crate) unsafe fn set_debug_logging_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let args = format_args!("loggingOn = {logging_on}, nCategories = {n_categories}");
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, args, |inst| {
            let logging_on = guards::boolean_arg("loggingOn", logging_on)?;
            let names = slice(categories, n_categories, "categories")?
                .iter()
                .enumerate()
                .map(|(i, &p)| c_str(p, &format!("categories[{i}]")))
                .collect::<Result<Vec<_>, _>>()?;
            inst.log.set_debug_logging(logging_on, &names)?;
            Ok(fmi2OK)
        })
    }
}

/// Needs `fmuType = fmi2CoSimulation`, this FMU's GUID, a non-null instance
/// name and callbacks (the logger may be null). The resource location is
/// not used, nor is `visible` (the models have no user interface). Errors are
/// logged (if there is a logger) and give a null pointer.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return null_mut();
    };
    let name = match instance_name.is_null() {
        true => CString::default(),
        false => unsafe { CStr::from_ptr(instance_name) }.to_owned(),
    };
    let mut log = Logger::new(name, functions, logging_on != 0);
    log.call("fmi2Instantiate", format_args!("fmuType = {fmu_type}, loggingOn = {logging_on}"));
    let created = catch_unwind(AssertUnwindSafe(|| {
        if instance_name.is_null() {
            return Err("instanceName is a null pointer".to_string());
        }
        if fmu_type != fmi2CoSimulation {
            return Err(format!("fmuType = {fmu_type}: this FMU supports only fmi2CoSimulation ({fmi2CoSimulation})"));
        }
        guards::boolean_arg("visible", visible)?;
        guards::boolean_arg("loggingOn", logging_on)?;
        let guid = unsafe { c_str(guid, "fmuGUID")? };
        validate_variables::<M>()?;
        let own = crate::guid::<M>();
        if guid != own {
            return Err(format!(
                "fmuGUID \"{guid}\" does not match the GUID of this FMU \"{own}\": the model description is not this binary's"
            ));
        }
        Ok(M::new())
    }));
    match outcome("fmi2Instantiate", created) {
        Ok(model) => Instance::into_raw(model, log, Api::Fmi2),
        Err((status, message)) => {
            log.error(status, message);
            null_mut()
        }
    }
}

/// Allowed in every state, fatal included; ignores a null or foreign pointer.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    unsafe { Instance::<M>::free(c, Api::Fmi2) }
}

/// Records `start` (finite) and `stop` if defined (finite and greater than
/// `start`) as the run's times; on `Err` nothing changed.
/// Both must be times at which steps can be taken ([`guards::representable_time`]).
pub(crate) fn set_times<M: Model>(run: &mut Run, start: f64, stop: Option<f64>) -> Result<(), String> {
    guards::representable_time::<M>("startTime", start)?;
    if let Some(stop) = stop.filter(|&stop| !(stop.is_finite() && stop > start)) {
        return Err(format!("stopTime = {stop:?} must be finite and greater than startTime = {start:?}"));
    }
    if let Some(stop) = stop {
        guards::representable_time::<M>("stopTime", stop)?;
    }
    (run.start_time, run.stop_time, run.time) = (start, stop, start);
    Ok(())
}

/// Records `startTime` (finite) and `stopTime` if defined (finite and
/// greater than `startTime`); the tolerance, if defined, must be finite and
/// > 0 but is not used.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let args = format_args!("startTime = {start_time:?}, stopTime = {stop:?}");
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", INST, args, |inst| {
            guards::tolerance(guards::boolean_arg("toleranceDefined", tolerance_defined)?, tolerance)?;
            guards::boolean_arg("stopTimeDefined", stop_time_defined)?;
            set_times::<M>(&mut inst.run, start_time, stop)?;
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2EnterInitializationMode", INST, format_args!(""), |inst| {
            inst.run.state = State::InitializationMode;
            Ok(fmi2OK)
        })
    }
}

/// Runs [`Model::initialize`]; if it fails, the instance stays in
/// initialization mode (parameters can be corrected and the call repeated).
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { exit_initialization_mode_as::<M>(Api::Fmi2, "fmi2ExitInitializationMode", c) }
}

/// [`exit_initialization_mode`] for the C API `api`, as function `name`.
pub(crate) unsafe fn exit_initialization_mode_as<M: Model>(api: Api, name: &str, c: fmi2Component) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, INIT, format_args!(""), |inst| {
            inst.guarded_initialize()?;
            let run = &mut inst.run;
            (run.time, run.state) = (run.start_time, State::StepComplete);
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { terminate_as::<M>(Api::Fmi2, "fmi2Terminate", c) }
}

/// [`terminate`] for the C API `api`, as function `name`.
pub(crate) unsafe fn terminate_as<M: Model>(api: Api, name: &str, c: fmi2Component) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, STEP, format_args!(""), |inst| {
            inst.run.state = State::Terminated;
            Ok(fmi2OK)
        })
    }
}

/// Back to instantiated with `Model::new()` and the start values, keeping the
/// logging settings.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { reset_as::<M>(Api::Fmi2, "fmi2Reset", c) }
}

/// [`reset`] for the C API `api`, as function `name`.
pub(crate) unsafe fn reset_as<M: Model>(api: Api, name: &str, c: fmi2Component) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!(""), |inst| {
            inst.reset();
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { get::<M, _>(c, "fmi2GetReal", VarType::Real, (vr, nvr, value), |x| x) }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { get::<M, _>(c, "fmi2GetInteger", VarType::Integer, (vr, nvr, value), |x| x as fmi2Integer) }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe { get::<M, _>(c, "fmi2GetBoolean", VarType::Boolean, (vr, nvr, value), |x| (x != 0.0).into()) }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe { strings::<M>(c, "fmi2GetString", GET, vr, nvr, value.is_null()) }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set::<M, _>(c, "fmi2SetReal", VarType::Real, (vr, nvr, value), |x| x) }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe { set::<M, _>(c, "fmi2SetInteger", VarType::Integer, (vr, nvr, value), f64::from) }
}

/// Only `fmi2True` and `fmi2False`.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe { set::<M, _>(c, "fmi2SetBoolean", VarType::Boolean, (vr, nvr, value), f64::from) }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe { strings::<M>(c, "fmi2SetString", SET, vr, nvr, value.is_null()) }
}

/// Saves the whole instance (machine state, times, values, model) except
/// the logging settings. Reuses `*state` if it is not null.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { get_fmu_state_as::<M>(Api::Fmi2, "fmi2GetFMUstate", c, state) }
}

/// [`get_fmu_state`] for the C API `api`, as function `name`.
pub(crate) unsafe fn get_fmu_state_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE, format_args!(""), |inst| {
            let slot = target(state, "FMUstate")?;
            let reused = match slot.is_null() {
                true => None,
                false => Some(Snapshot::from_ptr::<M>(*slot)?),
            };
            let bytes = inst.save();
            match reused {
                Some(snapshot) => snapshot.bytes = bytes,
                None => *slot = Snapshot::into_raw::<M>(bytes),
            }
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { set_fmu_state_as::<M>(Api::Fmi2, "fmi2SetFMUstate", c, state) }
}

/// [`set_fmu_state`] for the C API `api`, as function `name`.
pub(crate) unsafe fn set_fmu_state_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    state: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!(""), |inst| {
            inst.restore(&Snapshot::from_ptr::<M>(state)?.bytes)?;
            Ok(fmi2OK)
        })
    }
}

/// Frees `*state` and sets it to null; a null `*state` is ignored.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { free_fmu_state_as::<M>(Api::Fmi2, "fmi2FreeFMUstate", c, state) }
}

/// [`free_fmu_state`] for the C API `api`, as function `name`.
pub(crate) unsafe fn free_fmu_state_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!(""), |_| {
            let slot = target(state, "FMUstate")?;
            if !slot.is_null() {
                Snapshot::free::<M>(*slot)?;
                *slot = null_mut();
            }
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe { serialized_fmu_state_size_as::<M>(Api::Fmi2, "fmi2SerializedFMUstateSize", c, state, size) }
}

/// [`serialized_fmu_state_size`] for the C API `api`, as function `name`.
pub(crate) unsafe fn serialized_fmu_state_size_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!(""), |_| {
            let bytes = &Snapshot::from_ptr::<M>(state)?.bytes;
            *target(size, "size")? = bytes.len();
            Ok(fmi2OK)
        })
    }
}

/// `size` must be what `fmi2SerializedFMUstateSize` gave.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe { serialize_fmu_state_as::<M>(Api::Fmi2, "fmi2SerializeFMUstate", c, state, serialized, size) }
}

/// [`serialize_fmu_state`] for the C API `api`, as function `name`.
pub(crate) unsafe fn serialize_fmu_state_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!("size = {size}"), |_| {
            let bytes = &Snapshot::from_ptr::<M>(state)?.bytes;
            if size != bytes.len() {
                return Err(format!("size = {size}, but the serialized FMU state has {} bytes", bytes.len()));
            }
            slice_mut(serialized.cast::<u8>(), size, "serializedState")?.copy_from_slice(bytes);
            Ok(fmi2OK)
        })
    }
}

/// Checks the bytes completely (format, version, GUID, length, checksum, and
/// the model's part) before making or overwriting `*state`.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe { de_serialize_fmu_state_as::<M>(Api::Fmi2, "fmi2DeSerializeFMUstate", c, serialized, size, state) }
}

/// [`de_serialize_fmu_state`] for the C API `api`, as function `name`.
pub(crate) unsafe fn de_serialize_fmu_state_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE | ERR, format_args!("size = {size}"), |inst| {
            let bytes = slice(serialized.cast::<u8>(), size, "serializedState")?;
            let slot = target(state, "FMUstate")?;
            let reused = match slot.is_null() {
                true => None,
                false => Some(Snapshot::from_ptr::<M>(*slot)?),
            };
            check::<M>(bytes, &inst.guid)?;
            match reused {
                Some(snapshot) => snapshot.bytes = bytes.to_vec(),
                None => *slot = Snapshot::into_raw::<M>(bytes.to_vec()),
            }
            Ok(fmi2OK)
        })
    }
}

/// For functions whose capability flag says they are absent.
pub(crate) unsafe fn unsupported<M: Model>(api: Api, c: fmi2Component, name: &str, why: &str) -> fmi2Status {
    unsafe {
        call_api::<M>(api, c, name, LIVE, format_args!(""), |_| Err(format!("not supported by this FMU ({why})")))
    }
}

pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown_refs: *const fmi2ValueReference,
    _n_unknown: usize,
    _known_refs: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe { unsupported::<M>(Api::Fmi2, c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative=\"false\"") }
}

pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe { unsupported::<M>(Api::Fmi2, c, "fmi2SetRealInputDerivatives", "canInterpolateInputs=\"false\"") }
}

pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { unsupported::<M>(Api::Fmi2, c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=\"0\"") }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        unsupported::<M>(
            Api::Fmi2,
            c,
            "fmi2CancelStep",
            "fmi2DoStep never returns fmi2Pending: canRunAsynchronuously=\"false\"",
        )
    }
}

/// Steps from `t` (the current time, within `1e-9·max(1,|t|) + 1e-12`) to
/// `t + h` (`h` longer than that tolerance, not beyond a defined stop time by
/// more than it). If the model fails, nothing changes; if it leaves an output
/// non-finite, the outputs are put back and the instance enters state error.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior_state: fmi2Boolean,
) -> fmi2Status {
    unsafe { do_step_as::<M>(Api::Fmi2, "fmi2DoStep", c, t, h, no_set_prior_state) }
}

/// [`do_step`] for the C API `api`, as function `name`.
pub(crate) unsafe fn do_step_as<M: Model>(
    api: Api,
    name: &str,
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior_state: fmi2Boolean,
) -> fmi2Status {
    let args = format_args!("currentCommunicationPoint = {t:?}, communicationStepSize = {h:?}");
    unsafe {
        call_api::<M>(api, c, name, STEP, args, |inst| {
            guards::boolean_arg("noSetFMUStatePriorToCurrentPoint", no_set_prior_state)?;
            let run = &mut inst.run;
            if !(t.is_finite() && (t - run.time).abs() <= guards::time_tolerance(t)) {
                return Err(format!("currentCommunicationPoint = {t:?} differs from the FMU's time {:?}", run.time));
            }
            guards::step_size(t, h)?;
            if let Some(stop) = run.stop_time.filter(|&stop| t + h > stop + guards::time_tolerance(stop)) {
                return Err(format!("the step ends at t + h = {:?}, after stopTime = {stop:?}", t + h));
            }
            inst.guarded_step(t, h)?;
            inst.run.time = t + h;
            Ok(fmi2OK)
        })
    }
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
    unsafe {
        call::<M>(c, name, STEP | TERM | ERR, format_args!("s = {kind}"), |inst| {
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
    unsafe { status::<M, _>(c, "fmi2GetStatus", kind, value, |_| None) }
}

/// `fmi2LastSuccessfulTime`: the current time.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        status::<M, _>(c, "fmi2GetRealStatus", kind, value, |time| (kind == fmi2LastSuccessfulTime).then_some(time))
    }
}

pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { status::<M, _>(c, "fmi2GetIntegerStatus", kind, value, |_| None) }
}

/// `fmi2Terminated`: always false (the models never ask to stop).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe { status::<M, _>(c, "fmi2GetBooleanStatus", kind, value, |_| (kind == fmi2Terminated).then_some(fmi2False)) }
}

pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe { status::<M, _>(c, "fmi2GetStringStatus", kind, value, |_| None) }
}

/// `fmi_rs_model_description(fmiVersion, generationDateAndTime, buffer,
/// size)`, the extra symbol of every FMU binary of this layer: the
/// model description for FMI `fmiVersion` (2 or 3), with the attribute
/// `generationDateAndTime` if not null, as a NUL-terminated UTF-8 string.
/// Returns the size it needs (length + 1), and writes the string if `size`
/// is at least that; returns 0 for an unknown version, a non-UTF-8 date or a
/// panic.
pub unsafe fn model_description_into<M: Model>(
    fmi_version: std::ffi::c_int,
    generated: *const c_char,
    buffer: *mut c_char,
    size: usize,
) -> usize {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let version = match fmi_version {
            2 => crate::FmiVersion::Fmi2,
            3 => crate::FmiVersion::Fmi3,
            _ => return None,
        };
        let date = match generated.is_null() {
            true => None,
            false => Some(unsafe { CStr::from_ptr(generated) }.to_str().ok()?),
        };
        Some(crate::model_description::<M>(version, date))
    }));
    let Ok(Some(xml)) = made else { return 0 };
    let needed = xml.len() + 1;
    if !buffer.is_null() && size >= needed {
        let out = unsafe { std::slice::from_raw_parts_mut(buffer.cast::<u8>(), needed) };
        out[..xml.len()].copy_from_slice(xml.as_bytes());
        out[xml.len()] = 0;
    }
    needed
}
