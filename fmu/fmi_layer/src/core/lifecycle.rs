//! The version-independent operations of an instance's life: instantiate,
//! logging, experiment set-up, initialization, steps, terminate, reset,
//! free. Each FMI shim calls these with its API, the name of its function
//! and its arguments widened to the C types of FMI 2.0.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the C API: each must be null
//! or valid for the use the FMI standards describe (arrays of the given
//! length, NUL-terminated strings, instances this FMU returned and has not
//! freed), and an instance must not be used by two threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use super::access::{c_str, slice};
use super::call::{call, outcome};
use super::instance::{Instance, Run};
use super::machine::{Api, State, ERR, INIT, INST, LIVE, STEP};
use crate::declaration::{guid, validate_variables};
use crate::ffi::{fmi2Boolean, fmi2OK, fmi2Status, fmi2String};
use crate::guards;
use crate::log::Logger;
use crate::model::Model;
use libc::{c_char, c_void, size_t};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

/// How an API names the token that ties a description to its binary:
/// the argument and the noun (`fmuGUID`, `GUID`; `instantiationToken`, `token`).
pub(crate) type TokenName = (&'static str, &'static str);

/// Instantiates `M` for `api` in function `function`, logging to `log`:
/// refuses a null instance name, then whatever `checks` refuses, then a
/// `token` other than this binary's and an invalid declaration. Errors are
/// logged and give a null pointer.
pub(crate) unsafe fn instantiate<M: Model>(
    api: Api,
    function: &str,
    mut log: Logger,
    instance_name: *const c_char,
    (token, (arg, noun)): (*const c_char, TokenName),
    checks: impl FnOnce() -> Result<(), String>,
) -> *mut c_void {
    let created = catch_unwind(AssertUnwindSafe(|| {
        if instance_name.is_null() {
            return Err("instanceName is a null pointer".to_string());
        }
        checks()?;
        // SAFETY: `token` is null or a C string (the caller's contract).
        let token = unsafe { c_str(token, arg)? };
        validate_variables::<M>()?;
        let own = guid::<M>();
        if token != own {
            return Err(format!(
                "{arg} \"{token}\" does not match the {noun} of this FMU \"{own}\": the model description is not this binary's"
            ));
        }
        Ok(M::new())
    }));
    match outcome(function, created) {
        Ok(model) => Instance::into_raw(model, log, api),
        Err((status, message)) => {
            log.error(status, message);
            null_mut()
        }
    }
}

/// Allowed in every state, fatal included; ignores a null or foreign pointer.
pub(crate) unsafe fn free_instance<M: Model>(api: Api, name: &str, c: *mut c_void) {
    // SAFETY: `c` is null or an instance pointer not used afterwards (the caller's contract).
    unsafe { Instance::<M>::free(c, api, name) }
}

/// `loggingOn` enables exactly the listed categories (all if none are
/// listed); `!loggingOn` disables the listed ones (all if none). Errors are
/// always reported. An unknown category is an error and changes nothing.
pub(crate) unsafe fn set_debug_logging<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    logging_on: fmi2Boolean,
    n_categories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    let args = format_args!("loggingOn = {logging_on}, nCategories = {n_categories}");
    // SAFETY: `c` and `categories` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, args, |inst| {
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

/// Records `start` (finite) and `stop` if defined (finite and greater than
/// `start`) as the run's times; on `Err` nothing changed.
/// Both must be times at which steps can be taken ([`guards::representable_time`]).
fn set_times<M: Model>(run: &mut Run, start: f64, stop: Option<f64>) -> Result<(), String> {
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

/// The experiment (FMI 2.0 `SetupExperiment`, FMI 3.0
/// `EnterInitializationMode`): records `startTime` (finite) and `stopTime`
/// if defined (finite and greater than `startTime`), then enters
/// initialization mode if `enter`; the tolerance, if defined, must be
/// finite and > 0 but is not used.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_up_experiment<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    (tolerance_defined, tolerance): (fmi2Boolean, f64),
    start_time: f64,
    (stop_time_defined, stop_time): (fmi2Boolean, f64),
    enter: bool,
) -> fmi2Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let args = format_args!("startTime = {start_time:?}, stopTime = {stop:?}");
    // SAFETY: `c` is as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, INST, args, |inst| {
            guards::tolerance(guards::boolean_arg("toleranceDefined", tolerance_defined)?, tolerance)?;
            guards::boolean_arg("stopTimeDefined", stop_time_defined)?;
            set_times::<M>(&mut inst.run, start_time, stop)?;
            if enter {
                inst.run.state = State::InitializationMode;
            }
            Ok(fmi2OK)
        })
    }
}

/// Moves the instance from state `from` to state `to`, running `on_entry`
/// first; on `Err` nothing changed.
unsafe fn transition<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    (from, to): (u8, State),
    on_entry: impl FnOnce(&mut Instance<M>) -> Result<(), String>,
) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, from, format_args!(""), |inst| {
            on_entry(inst)?;
            inst.run.state = to;
            Ok(fmi2OK)
        })
    }
}

/// FMI 2.0 `EnterInitializationMode` (the experiment is set up before).
pub(crate) unsafe fn enter_initialization_mode<M: Model>(api: (Api, &str), c: *mut c_void) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe { transition::<M>(api, c, (INST, State::InitializationMode), |_| Ok(())) }
}

/// Runs [`Model::initialize`] and enters step mode; if it fails, the
/// instance stays in initialization mode (parameters can be corrected and
/// the call repeated).
pub(crate) unsafe fn exit_initialization_mode<M: Model>(api: (Api, &str), c: *mut c_void) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe {
        transition::<M>(api, c, (INIT, State::StepComplete), |inst| {
            inst.guarded_initialize()?;
            inst.run.time = inst.run.start_time;
            Ok(())
        })
    }
}

pub(crate) unsafe fn terminate<M: Model>(api: (Api, &str), c: *mut c_void) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe { transition::<M>(api, c, (STEP, State::Terminated), |_| Ok(())) }
}

/// Back to instantiated with `Model::new()` and the start values, keeping the
/// logging settings.
pub(crate) unsafe fn reset<M: Model>((api, name): (Api, &str), c: *mut c_void) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!(""), |inst| {
            inst.reset();
            Ok(fmi2OK)
        })
    }
}

/// Steps from `t` (the current time, within `1e-9·max(1,|t|) + 1e-12`) to
/// `t + h` (`h` longer than that tolerance, not beyond a defined stop time by
/// more than it), then passes the new time to `done`. If the model fails,
/// nothing changes; if it leaves an output non-finite, the outputs are put
/// back and the instance enters state error.
pub(crate) unsafe fn do_step<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    (t, h): (f64, f64),
    no_set_prior_state: fmi2Boolean,
    done: impl FnOnce(f64),
) -> fmi2Status {
    let args = format_args!("currentCommunicationPoint = {t:?}, communicationStepSize = {h:?}");
    // SAFETY: `c` is as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, STEP, args, |inst| {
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
            done(inst.run.time);
            Ok(fmi2OK)
        })
    }
}

/// For functions whose capability flag says they are absent: an error
/// saying why, in every live state.
pub(crate) unsafe fn unsupported<M: Model>((api, name): (Api, &str), c: *mut c_void, why: &str) -> fmi2Status {
    // SAFETY: `c` is as the caller's contract requires.
    unsafe { call::<M>(api, c, name, LIVE, format_args!(""), |_| Err(format!("not supported by this FMU ({why})"))) }
}
