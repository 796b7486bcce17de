//! FMI 2.0 co-simulation export layer: a [`Model`] plus [`export_fmi2!`]
//! make a cdylib that is an FMU binary, and [`model_description`] makes its
//! `modelDescription.xml`.
//!
//! ```ignore
//! // lib.rs of a model crate (crate-type = ["cdylib", "rlib"])
//! pub struct MyModel { /* ... */ }
//! impl fmi2::Model for MyModel { /* ... */ }
//! fmi2::export_fmi2!(MyModel);
//! // and, in a build tool or test:
//! std::fs::write("modelDescription.xml", fmi2::model_description::<MyModel>())?;
//! ```
//!
//! # What the layer does
//!
//! It owns the value buffer (`values[vr]`, value reference = index in
//! [`Model::variables`]), checks every argument and the FMI 2.0
//! co-simulation state machine, and calls the model only with valid data:
//!
//! | state | allowed calls (besides `fmi2GetTypesPlatform`, `fmi2GetVersion`, `fmi2FreeInstance`) |
//! |---|---|
//! | instantiated | SetDebugLogging, SetupExperiment, EnterInitializationMode, Set*, Reset, FMU state functions |
//! | initializationMode | SetDebugLogging, ExitInitializationMode, Get*, Set*, Reset, FMU state functions |
//! | stepComplete | SetDebugLogging, DoStep, Terminate, Get*, Set* (inputs only), Get*Status, Reset, FMU state functions |
//! | terminated | SetDebugLogging, Get*, Get*Status, Reset, FMU state functions |
//! | error (a step left an output non-finite) | SetDebugLogging, Get*, Get*Status, Reset, FMU state functions but GetFMUstate |
//! | fatal (after a panic) | only `fmi2FreeInstance` |
//!
//! The same table as data: `fmi2_state_machine.txt` (read by the fuzz tests).
//!
//! Parameters can be set in instantiated and initializationMode, inputs
//! also in stepComplete, outputs never. A call that returns `fmi2Error`
//! (bad argument, illegal call, a failed `Model::initialize` / `do_step` /
//! `deserialize`) changes nothing, so the instance stays usable: the
//! standard's `error` state is entered only when a model's `do_step`
//! succeeds but leaves an output non-finite (docs/reliability.md: the layer's
//! output guard; no call returns `fmi2OK` with a non-finite output). `stepFailed`, `stepInProgress` and `stepCanceled` need
//! `fmi2Discard` / `fmi2Pending` from `fmi2DoStep`, which never happen. The
//! unsupported functions (directional derivatives, input and output
//! derivatives, `fmi2CancelStep`) return `fmi2Error` saying so.
//!
//! * No global state: each `fmi2Component` is a `Box` of its own instance,
//!   tagged with a magic number checked on every call (null or foreign
//!   pointers give `fmi2Error`); instances may live on different threads.
//! * Memory is Rust's; the importer's `allocateMemory` / `freeMemory` are
//!   never called (`canNotUseMemoryManagementFunctions="true"`).
//! * Panics are caught (do not build with `panic = "abort"`): `fmi2Fatal`.
//! * Messages go to the importer's logger as `logger(env, name, status,
//!   category, "%s", message)`; errors always, the rest per
//!   [`LOG_CATEGORIES`] and `loggingOn` / `fmi2SetDebugLogging`.
//!
//! # What a model must know
//!
//! * `initialize` runs in `fmi2ExitInitializationMode` and must set every
//!   output; before that, outputs read in initialization mode hold their
//!   `start` field. Parameters are range-checked by the layer (min/max);
//!   Integer values always; Real inputs only for finiteness (they may leave
//!   their nominal range). Relations between parameters are the model's to
//!   check, with messages naming parameter and value.
//! * `do_step` gets `t` (the current time, checked) and `h` longer than the
//!   time resolution at `t`; `initialize`, `do_step` and `deserialize` must be
//!   atomic: on `Err` nothing changed. They must return `Err` rather than
//!   leave an output non-finite (the layer checks: [`non_finite_output_message`]).
//! * `serialize` / `deserialize` cover the model's internal state only; use
//!   [`bytes::Writer`] / [`bytes::Reader`]. `deserialize` is also run on a
//!   fresh `Model::new()` to validate bytes in `fmi2DeSerializeFMUstate`.
//! * Call [`validate_variables`] in the model's tests; `fmi2Instantiate`
//!   refuses a model whose table is invalid.
//!
//! # Serialized FMU state
//!
//! `"FMI2RS"`, format version ([`FORMAT_VERSION`], u32), total length
//! (u64), GUID (length-prefixed), machine state (u32), start time, stop time
//! (u32 flag, f64; 0 when undefined), current time, the value buffer
//! (length-prefixed f64s; parameters within min/max, Booleans 0/1),
//! the model's bytes (length-prefixed), then the FNV-1a 64 checksum of all
//! that. Integers little-endian, `f64` bit-exact. Truncated, padded,
//! corrupted, other-version or other-GUID bytes are refused.

#![deny(unsafe_op_in_unsafe_fn)]

pub mod api;
pub mod bytes;
mod description;
pub mod ffi;
mod guards;
mod instance;
mod log;
mod model;

pub use description::{model_description, validate_variables};
pub use guards::{non_finite_output_message, suspects};
pub use instance::{last_error, FORMAT_VERSION};
pub use log::LOG_CATEGORIES;
pub use model::*;

/// Defines every `fmi2...` function of the FMI 2.0 co-simulation C API
/// (`#[no_mangle] extern "C"`) for the model type `$model`, each a call of
/// the function of [`api`] with the same arguments. Use it once per cdylib.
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
                $crate::api::get_types_platform()
            }

            /// FMI 2.0 `fmi2GetVersion`: `"2.0"`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                $crate::api::get_version()
            }

            $crate::__export_fmi2! {
                fmi2SetDebugLogging = set_debug_logging(c: fmi2Component, logging_on: fmi2Boolean, n: usize,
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
                fmi2GetReal = get_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2GetInteger = get_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBoolean = get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetString = get_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2String) -> fmi2Status;
                fmi2SetReal = set_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Real) -> fmi2Status;
                fmi2SetInteger = set_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Integer) -> fmi2Status;
                fmi2SetBoolean = set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Boolean) -> fmi2Status;
                fmi2SetString = set_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2String) -> fmi2Status;
                fmi2GetFMUstate = get_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate = set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate = free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize = serialized_fmu_state_size(c: fmi2Component, state: fmi2FMUstate,
                    size: *mut usize) -> fmi2Status;
                fmi2SerializeFMUstate = serialize_fmu_state(c: fmi2Component, state: fmi2FMUstate,
                    bytes: *mut fmi2Byte, size: usize) -> fmi2Status;
                fmi2DeSerializeFMUstate = de_serialize_fmu_state(c: fmi2Component, bytes: *const fmi2Byte,
                    size: usize, state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2GetDirectionalDerivative = get_directional_derivative(c: fmi2Component,
                    unknown: *const fmi2ValueReference, n_unknown: usize, known: *const fmi2ValueReference,
                    n_known: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
                fmi2SetRealInputDerivatives = set_real_input_derivatives(c: fmi2Component,
                    vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
                    value: *const fmi2Real) -> fmi2Status;
                fmi2GetRealOutputDerivatives = get_real_output_derivatives(c: fmi2Component,
                    vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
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
/// calling `api::$f::<M>` with its arguments.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2 {
    ($($name:ident = $f:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {$(
        #[doc = concat!("FMI 2.0 `", stringify!($name), "`: see `fmi2::api::", stringify!($f), "`.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            unsafe { $crate::api::$f::<M>($($arg),*) }
        }
    )*};
}
