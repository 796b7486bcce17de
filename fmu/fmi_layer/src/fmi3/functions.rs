//! The FMI 3.0 co-simulation functions of an instance's life and of its
//! FMU state, each a translation to the core.
//!
//! # Safety
//! As [`crate::fmi3`].
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use crate::core::call::call;
use crate::core::lifecycle as life;
use crate::core::machine::{Api, LIVE};
use crate::core::{access, fmu_state};
use crate::ffi::*;
use crate::guards;
use crate::log::Logger;
use crate::model::Model;
use libc::size_t;

const API: Api = Api::Fmi3;

pub fn get_version() -> fmi3String {
    c"3.0".as_ptr()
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
    n_required_intermediate: size_t,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // SAFETY: `instance_name` is null or a C string.
    let name = unsafe { access::instance_name(instance_name) };
    let log = Logger::new3(name, env, log_message, logging_on != 0);
    let function = "fmi3InstantiateCoSimulation";
    log.call(function, format_args!("loggingOn = {logging_on}, eventModeUsed = {event_mode_used}"));
    let checks = || {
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
        Ok(())
    };
    let token = (token, ("instantiationToken", "token"));
    // SAFETY: `instance_name` and `token` are null or C strings.
    unsafe { life::instantiate::<M>(API, function, log, instance_name, token, checks) }
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`:
/// this FMU is co-simulation only; logs why and returns null.
pub unsafe fn instantiate_other(
    function: &str,
    instance_name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    // SAFETY: `instance_name` is null or a C string.
    let name = unsafe { access::instance_name(instance_name) };
    let mut log = Logger::new3(name, env, log_message, false);
    log.error(fmi2Error, format!("{function}: this FMU supports only co-simulation (fmi3InstantiateCoSimulation)"));
    std::ptr::null_mut()
}

pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: `c` is null or an instance, not used afterwards (FMI 3.0 standard).
    unsafe { life::free_instance::<M>(API, "fmi3FreeInstance", c) }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    let on = i32::from(logging_on);
    // SAFETY: `c` and `categories` are null or as the FMI 3.0 standard requires.
    unsafe { life::set_debug_logging::<M>((API, "fmi3SetDebugLogging"), c, on, n, categories) }
}

/// Records the experiment's times and enters initialization mode (see
/// [`life::set_up_experiment`]).
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: fmi3Boolean,
    stop_time: f64,
) -> fmi3Status {
    let (tolerance, stop) = ((tolerance_defined.into(), tolerance), (stop_time_defined.into(), stop_time));
    let name = (API, "fmi3EnterInitializationMode");
    // SAFETY: `c` is null or an instance.
    unsafe { life::set_up_experiment::<M>(name, c, tolerance, start_time, stop, true) }
}

/// Runs `Model::initialize` and enters step mode.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is null or an instance.
    unsafe { life::exit_initialization_mode::<M>((API, "fmi3ExitInitializationMode"), c) }
}

pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is null or an instance.
    unsafe { life::terminate::<M>((API, "fmi3Terminate"), c) }
}

pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is null or an instance.
    unsafe { life::reset::<M>((API, "fmi3Reset"), c) }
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
    let flags = [event_handling_needed, terminate_simulation, early_return];
    if flags.iter().any(|p| p.is_null()) || last_successful_time.is_null() {
        let why = "eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be null";
        // SAFETY: `c` is null or an instance.
        return unsafe { call::<M>(API, c, "fmi3DoStep", LIVE, format_args!(""), |_| Err(why.into())) };
    }
    let done = |time: f64| {
        for p in flags {
            // SAFETY: checked non-null above; the importer's writable `bool`s.
            unsafe { *p = 0 };
        }
        // SAFETY: checked non-null above; the importer's writable `double`.
        unsafe { *last_successful_time = time };
    };
    // SAFETY: `c` is null or an instance.
    unsafe { life::do_step::<M>((API, "fmi3DoStep"), c, (t, h), i32::from(no_prior), done) }
}

/// The FMU state functions, as FMI 2.0's.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` and `s` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::get_fmu_state::<M>((API, "fmi3GetFMUState"), c, s) }
}
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` and `s` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::set_fmu_state::<M>((API, "fmi3SetFMUState"), c, s) }
}
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` and `s` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::free_fmu_state::<M>((API, "fmi3FreeFMUState"), c, s) }
}
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi3Instance, s: fmi3FMUState, size: *mut size_t) -> fmi3Status {
    // SAFETY: `c`, `s` and `size` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::serialized_fmu_state_size::<M>((API, "fmi3SerializedFMUStateSize"), c, s, size) }
}
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState, b: *mut u8, size: size_t) -> fmi3Status {
    // SAFETY: `c`, `s` and `b` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::serialize_fmu_state::<M>((API, "fmi3SerializeFMUState"), c, s, b, size) }
}
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    b: *const u8,
    size: size_t,
    s: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: `c`, `b` and `s` are null or as the FMI 3.0 standard requires.
    unsafe { fmu_state::deserialize_fmu_state::<M>((API, "fmi3DeserializeFMUState"), c, (b, size), s) }
}

/// A function of a capability this FMU does not have: `fmi3Error` with why.
pub unsafe fn not_provided<M: Model>(c: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    // SAFETY: `c` is null or an instance.
    unsafe { life::unsupported::<M>((API, name), c, why) }
}
