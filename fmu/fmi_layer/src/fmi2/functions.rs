//! The FMI 2.0 co-simulation functions of an instance's life and of its
//! FMU state, each a translation to the core.

use crate::core::lifecycle as life;
use crate::core::{access, fmu_state, machine::Api};
use crate::ffi::*;
use crate::guards;
use crate::log::Logger;
use crate::model::Model;
use libc::size_t;

const API: Api = Api::Fmi2;

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// See [`life::set_debug_logging`].
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers are as the FMI 2.0 standard requires (module doc).
    unsafe { life::set_debug_logging::<M>((API, "fmi2SetDebugLogging"), c, logging_on, n_categories, categories) }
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
    // SAFETY: `functions` is null or the importer's callbacks (FMI 2.0 standard).
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    // SAFETY: `instance_name` is null or a C string.
    let name = unsafe { access::instance_name(instance_name) };
    let log = Logger::new(name, functions, logging_on != 0);
    log.call("fmi2Instantiate", format_args!("fmuType = {fmu_type}, loggingOn = {logging_on}"));
    let checks = || {
        if fmu_type != fmi2CoSimulation {
            return Err(format!("fmuType = {fmu_type}: this FMU supports only fmi2CoSimulation ({fmi2CoSimulation})"));
        }
        guards::boolean_arg("visible", visible)?;
        guards::boolean_arg("loggingOn", logging_on).map(|_| ())
    };
    let token = (guid, ("fmuGUID", "GUID"));
    // SAFETY: `instance_name` and `guid` are null or C strings.
    unsafe { life::instantiate::<M>(API, "fmi2Instantiate", log, instance_name, token, checks) }
}

/// Allowed in every state, fatal included; ignores a null or foreign pointer.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: `c` is null or a component, not used afterwards (FMI 2.0 standard).
    unsafe { life::free_instance::<M>(API, "fmi2FreeInstance", c) }
}

/// See [`life::set_up_experiment`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let (tolerance, stop) = ((tolerance_defined, tolerance), (stop_time_defined, stop_time));
    // SAFETY: `c` is null or a component.
    unsafe { life::set_up_experiment::<M>((API, "fmi2SetupExperiment"), c, tolerance, start_time, stop, false) }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::enter_initialization_mode::<M>((API, "fmi2EnterInitializationMode"), c) }
}

/// See [`life::exit_initialization_mode`].
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::exit_initialization_mode::<M>((API, "fmi2ExitInitializationMode"), c) }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::terminate::<M>((API, "fmi2Terminate"), c) }
}

/// See [`life::reset`].
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::reset::<M>((API, "fmi2Reset"), c) }
}

/// See [`life::do_step`].
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior_state: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::do_step::<M>((API, "fmi2DoStep"), c, (t, h), no_set_prior_state, |_| ()) }
}

/// See [`fmu_state::get_fmu_state`].
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and `state` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::get_fmu_state::<M>((API, "fmi2GetFMUstate"), c, state) }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and `state` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::set_fmu_state::<M>((API, "fmi2SetFMUstate"), c, state) }
}

/// See [`fmu_state::free_fmu_state`].
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and `state` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::free_fmu_state::<M>((API, "fmi2FreeFMUstate"), c, state) }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    // SAFETY: `c`, `state` and `size` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::serialized_fmu_state_size::<M>((API, "fmi2SerializedFMUstateSize"), c, state, size) }
}

/// `size` must be what `fmi2SerializedFMUstateSize` gave.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    let name = (API, "fmi2SerializeFMUstate");
    // SAFETY: `c`, `state` and `serialized` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::serialize_fmu_state::<M>(name, c, state, serialized.cast(), size) }
}

/// See [`fmu_state::deserialize_fmu_state`].
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: size_t,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let name = (API, "fmi2DeSerializeFMUstate");
    // SAFETY: `c`, `serialized` and `state` are null or as the FMI 2.0 standard requires.
    unsafe { fmu_state::deserialize_fmu_state::<M>(name, c, (serialized.cast(), size), state) }
}

/// A function this FMU does not provide: `fmi2Error` saying why.
pub(crate) unsafe fn unsupported<M: Model>(c: fmi2Component, name: &str, why: &str) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { life::unsupported::<M>((API, name), c, why) }
}

pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown_refs: *const fmi2ValueReference,
    _n_unknown: size_t,
    _known_refs: *const fmi2ValueReference,
    _n_known: size_t,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { unsupported::<M>(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative=\"false\"") }
}

pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { unsupported::<M>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs=\"false\"") }
}

pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` is null or a component.
    unsafe { unsupported::<M>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=\"0\"") }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    let why = "fmi2DoStep never returns fmi2Pending: canRunAsynchronuously=\"false\"";
    // SAFETY: `c` is null or a component.
    unsafe { unsupported::<M>(c, "fmi2CancelStep", why) }
}
