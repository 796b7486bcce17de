//! [`export_fmi2!`]: the `fmi2...` symbols of a cdylib.

/// Defines every `fmi2...` function of the FMI 2.0 co-simulation C API
/// (`#[no_mangle] extern "C"`) for the model type `$model`, each a call of
/// the function of [`fmi2`](crate::fmi2) with the same arguments. Use it once per cdylib.
/// The functions live in a hidden module `__fmi2_exports` and are
/// re-exported where the macro is invoked, so Rust code can call them too.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        type __Fmi2Model = $model;

        #[doc(hidden)]
        #[allow(non_snake_case)]
        pub mod __fmi2_exports {
            use $crate::ffi::*;
            type M = super::__Fmi2Model;

            /// FMI 2.0 `fmi2GetTypesPlatform`: `"default"`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                $crate::fmi2::get_types_platform()
            }

            /// FMI 2.0 `fmi2GetVersion`: `"2.0"`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                $crate::fmi2::get_version()
            }

            /// The model description of this binary (see
            /// `fmi_layer::core::model_description_into`).
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi_rs_model_description(
                fmi_version: c_int,
                generated: *const c_char,
                buffer: *mut c_char,
                size: size_t,
            ) -> size_t {
                // SAFETY: the caller's pointers are as `model_description_into` requires.
                unsafe { $crate::core::model_description_into::<M>(fmi_version, generated, buffer, size) }
            }

            $crate::__export_fmi2! {
                fmi2SetDebugLogging = set_debug_logging(c: fmi2Component, logging_on: fmi2Boolean, n: size_t,
                    categories: *const fmi2String) -> fmi2Status;
                fmi2Instantiate = instantiate(name: fmi2String, fmu_type: fmi2Type, guid: fmi2String,
                    resources: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean,
                    logging_on: fmi2Boolean) -> fmi2Component;
                fmi2FreeInstance = free_instance(c: fmi2Component) -> ();
                fmi2SetupExperiment = setup_experiment(c: fmi2Component, tolerance_defined: fmi2Boolean,
                    tolerance: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status;
                fmi2EnterInitializationMode = enter_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2ExitInitializationMode = exit_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2Terminate = terminate(c: fmi2Component) -> fmi2Status;
                fmi2Reset = reset(c: fmi2Component) -> fmi2Status;
                fmi2GetReal = get_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2GetInteger = get_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBoolean = get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetString = get_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *mut fmi2String) -> fmi2Status;
                fmi2SetReal = set_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *const fmi2Real) -> fmi2Status;
                fmi2SetInteger = set_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *const fmi2Integer) -> fmi2Status;
                fmi2SetBoolean = set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *const fmi2Boolean) -> fmi2Status;
                fmi2SetString = set_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t,
                    value: *const fmi2String) -> fmi2Status;
                fmi2GetFMUstate = get_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate = set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate = free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize = serialized_fmu_state_size(c: fmi2Component, state: fmi2FMUstate,
                    size: *mut size_t) -> fmi2Status;
                fmi2SerializeFMUstate = serialize_fmu_state(c: fmi2Component, state: fmi2FMUstate,
                    bytes: *mut fmi2Byte, size: size_t) -> fmi2Status;
                fmi2DeSerializeFMUstate = de_serialize_fmu_state(c: fmi2Component, bytes: *const fmi2Byte,
                    size: size_t, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2GetDirectionalDerivative = get_directional_derivative(c: fmi2Component,
                    unknown: *const fmi2ValueReference, n_unknown: size_t, known: *const fmi2ValueReference,
                    n_known: size_t, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
                fmi2SetRealInputDerivatives = set_real_input_derivatives(c: fmi2Component,
                    vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer,
                    value: *const fmi2Real) -> fmi2Status;
                fmi2GetRealOutputDerivatives = get_real_output_derivatives(c: fmi2Component,
                    vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2DoStep = do_step(c: fmi2Component, t: fmi2Real, h: fmi2Real,
                    no_set_prior: fmi2Boolean) -> fmi2Status;
                fmi2CancelStep = cancel_step(c: fmi2Component) -> fmi2Status;
                fmi2GetStatus = get_status(c: fmi2Component, kind: fmi2StatusKind,
                    value: *mut fmi2Status) -> fmi2Status;
                fmi2GetRealStatus = get_real_status(c: fmi2Component, kind: fmi2StatusKind,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2GetIntegerStatus = get_integer_status(c: fmi2Component, kind: fmi2StatusKind,
                    value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBooleanStatus = get_boolean_status(c: fmi2Component, kind: fmi2StatusKind,
                    value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetStringStatus = get_string_status(c: fmi2Component, kind: fmi2StatusKind,
                    value: *mut fmi2String) -> fmi2Status;
            }
        }
        pub use __fmi2_exports::*;
    };
}

/// Implementation of [`export_fmi2!`]: one exported function per entry,
/// calling `fmi_layer::$f::<M>` with its arguments.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2 {
    ($($name:ident = $f:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {$(
        #[doc = concat!("FMI 2.0 `", stringify!($name), "`: see `fmi_layer::fmi2::", stringify!($f), "`.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: the importer's pointers are as the FMI 2.0 standard requires.
            unsafe { $crate::fmi2::$f::<M>($($arg),*) }
        }
    )*};
}
