//! FMI 2.0 and FMI 3.0 co-simulation export layer (crate name kept from
//! its FMI 2.0-only days): a [`Model`] with its one declaration
//! [`Model::VARIABLES`] plus [`export_fmi2!`] and [`export_fmi3!`] make a
//! cdylib that is the binary of both an FMI 2.0 and an FMI 3.0 FMU, and
//! that returns its own model descriptions ([`model_description`], exported
//! as `fmi_rs_model_description`). See docs/fmi.md.
//!
//! ```ignore
//! // lib.rs of a model crate (crate-type = ["cdylib", "rlib"])
//! pub const VARIABLES: &[fmi2::Variable] = &[fmi2::input("u", 3, &["m"], "input {c}")];
//! pub struct MyModel { /* ... */ }
//! impl fmi2::Model for MyModel {
//!     const VARIABLES: &'static [fmi2::Variable] = VARIABLES;
//!     fn scalars() -> &'static [fmi2::Scalar] { fmi2::scalar_table!(VARIABLES) }
//!     /* ... */
//! }
//! fmi2::export_fmi2!(MyModel);
//! fmi2::export_fmi3!(MyModel);
//! ```
//!
//! The FMI 3.0 functions ([`api3`]) run on the same instance type, state
//! machine (one bit mask of allowed states per function), guards, value
//! buffer and FMU state as the FMI 2.0 ones below; an instance answers only
//! the API that made it.
//!
//! # What the layer does
//!
//! It owns the value buffer (`values[vr]`, one per scalar, the value
//! reference being the scalar's position in the declaration, see
//! [`Variable`]), checks every argument and the FMI 2.0 co-simulation state
//! machine, and calls the model only with valid data:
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
//! * `deserialize` receives the saved value buffer: parameters are not
//!   saved twice.
//! * Call [`validate_variables`] and [`check_reviewed_copies`] in the
//!   model's tests; instantiation refuses a model whose declaration is
//!   invalid, and a GUID / instantiation token other than [`guid`] (a hash
//!   of the declaration).
//!
//! # Serialized FMU state
//!
//! `"FMI2RS"`, format version ([`FORMAT_VERSION`], u32), total length
//! (u64), GUID (length-prefixed; FMI 2.0 and 3.0 alike), machine state (u32), start time, stop time
//! (u32 flag, f64; 0 when undefined), current time, the value buffer
//! (length-prefixed f64s; parameters within min/max, Booleans 0/1),
//! the model's bytes (length-prefixed), then the FNV-1a 64 checksum of all
//! that. Integers little-endian, `f64` bit-exact. Truncated, padded,
//! corrupted, other-version or other-GUID bytes are refused.

#![deny(unsafe_op_in_unsafe_fn)]

pub mod api;
pub mod api3;
pub mod bytes;
mod description;
pub mod ffi;
mod guards;
mod instance;
mod log;
mod model;
pub mod params;

pub use description::{
    check_reviewed_copies, guid, model_description, validate_variables, FmiVersion, AUTHOR, LICENSE,
};
pub use guards::{non_finite_output_message, suspects};
pub use instance::{last_error, start_values, FORMAT_VERSION};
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

            /// The model description of this binary (see
            /// `fmi2::api::model_description_into`).
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi_rs_model_description(
                fmi_version: std::ffi::c_int,
                generated: *const std::ffi::c_char,
                buffer: *mut std::ffi::c_char,
                size: usize,
            ) -> usize {
                unsafe { $crate::api::model_description_into::<M>(fmi_version, generated, buffer, size) }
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

/// Defines every `fmi3...` function of the FMI 3.0 co-simulation C API for
/// the model type `$model`, each a call of [`api3`]. Use it once per cdylib,
/// next to [`export_fmi2!`] (the two APIs share one binary).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        type __Fmi3Model = $model;

        #[doc(hidden)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub mod __fmi3_exports {
            use $crate::ffi::*;
            use $crate::api3 as a;
            use std::ffi::c_int;
            type M = super::__Fmi3Model;
            type Vr = *const fmi3ValueReference;

            /// FMI 3.0 `fmi3GetVersion`: `"3.0"`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> fmi3String {
                a::get_version()
            }

            $crate::__export_fmi3! {
                fmi3SetDebugLogging(c: fmi3Instance, on: fmi3Boolean, n: usize, cats: *const fmi3String) -> fmi3Status
                    => a::set_debug_logging::<M>(c, on, n, cats);
                fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                    logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return: fmi3Boolean, req: Vr, n_req: usize,
                    env: fmi3InstanceEnvironment, log: Option<fmi3LogMessageCallback>, update: fmi3IntermediateUpdateCallback)
                    -> fmi3Instance
                    => a::instantiate_co_simulation::<M>(name, token, res, visible, logging_on, event_mode_used,
                        early_return, req, n_req, env, log, update);
                fmi3InstantiateModelExchange(name: fmi3String, _token: fmi3String, _res: fmi3String, _visible: fmi3Boolean,
                    _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: Option<fmi3LogMessageCallback>) -> fmi3Instance
                    => a::instantiate_other("fmi3InstantiateModelExchange", name, env, log);
                fmi3InstantiateScheduledExecution(name: fmi3String, _token: fmi3String, _res: fmi3String,
                    _visible: fmi3Boolean, _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment,
                    log: Option<fmi3LogMessageCallback>, _clock_update: *const std::ffi::c_void,
                    _lock: *const std::ffi::c_void, _unlock: *const std::ffi::c_void) -> fmi3Instance
                    => a::instantiate_other("fmi3InstantiateScheduledExecution", name, env, log);
                fmi3FreeInstance(c: fmi3Instance) -> () => a::free_instance::<M>(c);
                fmi3EnterInitializationMode(c: fmi3Instance, tol_defined: fmi3Boolean, tol: f64, start: f64,
                    stop_defined: fmi3Boolean, stop: f64) -> fmi3Status
                    => a::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop);
                fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status => a::exit_initialization_mode::<M>(c);
                fmi3Terminate(c: fmi3Instance) -> fmi3Status => a::terminate::<M>(c);
                fmi3Reset(c: fmi3Instance) -> fmi3Status => a::reset::<M>(c);
                fmi3DoStep(c: fmi3Instance, t: f64, h: f64, no_prior: fmi3Boolean, event: *mut fmi3Boolean,
                    terminate: *mut fmi3Boolean, early: *mut fmi3Boolean, last: *mut f64) -> fmi3Status
                    => a::do_step::<M>(c, t, h, no_prior, event, terminate, early, last);
                fmi3GetFloat64(c: fmi3Instance, vr: Vr, nvr: usize, v: *mut f64, n: usize) -> fmi3Status
                    => a::get_float64::<M>(c, vr, nvr, v, n);
                fmi3GetInt32(c: fmi3Instance, vr: Vr, nvr: usize, v: *mut i32, n: usize) -> fmi3Status
                    => a::get_int32::<M>(c, vr, nvr, v, n);
                fmi3GetInt64(c: fmi3Instance, vr: Vr, nvr: usize, v: *mut i64, n: usize) -> fmi3Status
                    => a::get_int64::<M>(c, vr, nvr, v, n);
                fmi3GetBoolean(c: fmi3Instance, vr: Vr, nvr: usize, v: *mut fmi3Boolean, n: usize) -> fmi3Status
                    => a::get_boolean::<M>(c, vr, nvr, v, n);
                fmi3SetFloat64(c: fmi3Instance, vr: Vr, nvr: usize, v: *const f64, n: usize) -> fmi3Status
                    => a::set_float64::<M>(c, vr, nvr, v, n);
                fmi3SetInt32(c: fmi3Instance, vr: Vr, nvr: usize, v: *const i32, n: usize) -> fmi3Status
                    => a::set_int32::<M>(c, vr, nvr, v, n);
                fmi3SetInt64(c: fmi3Instance, vr: Vr, nvr: usize, v: *const i64, n: usize) -> fmi3Status
                    => a::set_int64::<M>(c, vr, nvr, v, n);
                fmi3SetBoolean(c: fmi3Instance, vr: Vr, nvr: usize, v: *const fmi3Boolean, n: usize) -> fmi3Status
                    => a::set_boolean::<M>(c, vr, nvr, v, n);
                fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status => a::get_fmu_state::<M>(c, s);
                fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status => a::set_fmu_state::<M>(c, s);
                fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status => a::free_fmu_state::<M>(c, s);
                fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status
                    => a::serialized_fmu_state_size::<M>(c, s, size);
                fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, b: *mut fmi3Byte, size: usize) -> fmi3Status
                    => a::serialize_fmu_state::<M>(c, s, b, size);
                fmi3DeserializeFMUState(c: fmi3Instance, b: *const fmi3Byte, size: usize, s: *mut fmi3FMUState)
                    -> fmi3Status => a::deserialize_fmu_state::<M>(c, b, size, s);
            }
            $crate::__absent_fmi3_types! {
                GET_STATES: fmi3GetFloat32(f32), fmi3GetInt8(i8), fmi3GetUInt8(u8), fmi3GetInt16(i16),
                    fmi3GetUInt16(u16), fmi3GetUInt32(u32), fmi3GetUInt64(u64),
                    fmi3GetString(fmi3String), fmi3GetClock(fmi3Boolean);
                SET_STATES: fmi3SetFloat32(f32), fmi3SetInt8(i8), fmi3SetUInt8(u8), fmi3SetInt16(i16),
                    fmi3SetUInt16(u16), fmi3SetUInt32(u32), fmi3SetUInt64(u64),
                    fmi3SetString(fmi3String), fmi3SetClock(fmi3Boolean);
            }
            $crate::__export_fmi3! {
                fmi3GetBinary(c: fmi3Instance, vr: Vr, nvr: usize, _sizes: *mut usize, _v: *mut *const u8, _n: usize)
                    -> fmi3Status => a::absent_type::<M>(c, "fmi3GetBinary", a::GET_STATES, vr, nvr);
                fmi3SetBinary(c: fmi3Instance, vr: Vr, nvr: usize, _sizes: *const usize, _v: *const *const u8,
                    _n: usize) -> fmi3Status => a::absent_type::<M>(c, "fmi3SetBinary", a::SET_STATES, vr, nvr);
                fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3EnterEventMode", "hasEventMode=\"false\"");
                fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3EnterStepMode", "without event mode, fmi3ExitInitializationMode enters step mode");
                fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3EvaluateDiscreteStates", "hasEventMode=\"false\"");
                fmi3UpdateDiscreteStates(c: fmi3Instance, _update: *mut fmi3Boolean, _stop: *mut fmi3Boolean,
                    _nominals: *mut fmi3Boolean, _states: *mut fmi3Boolean, _next: *mut fmi3Boolean, _t: *mut f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3UpdateDiscreteStates", "hasEventMode=\"false\"");
                fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3EnterConfigurationMode", "the FMU has no structural parameters");
                fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3ExitConfigurationMode", "the FMU has no structural parameters");
                fmi3GetNumberOfVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut usize)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3GetNumberOfVariableDependencies",
                        "the model description's ModelStructure lists the dependencies");
                fmi3GetVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _e: *mut usize, _i: *mut u32,
                    _ei: *mut usize, _k: *mut c_int, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetVariableDependencies",
                        "the model description's ModelStructure lists the dependencies");
                fmi3GetDirectionalDerivative(c: fmi3Instance, _u: Vr, _nu: usize, _k: Vr, _nk: usize, _s: *const f64,
                    _ns: usize, _d: *mut f64, _nd: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives=\"false\"");
                fmi3GetAdjointDerivative(c: fmi3Instance, _u: Vr, _nu: usize, _k: Vr, _nk: usize, _s: *const f64,
                    _ns: usize, _d: *mut f64, _nd: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetAdjointDerivative", "providesAdjointDerivatives=\"false\"");
                fmi3GetOutputDerivatives(c: fmi3Instance, _vr: Vr, _nvr: usize, _o: *const i32, _v: *mut f64, _n: usize)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder=\"0\"");
                fmi3GetIntervalDecimal(c: fmi3Instance, _vr: Vr, _nvr: usize, _i: *mut f64, _q: *mut c_int) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetIntervalDecimal", "the FMU has no clocks");
                fmi3GetIntervalFraction(c: fmi3Instance, _vr: Vr, _nvr: usize, _i: *mut u64, _r: *mut u64,
                    _q: *mut c_int) -> fmi3Status => a::not_provided::<M>(c, "fmi3GetIntervalFraction", "the FMU has no clocks");
                fmi3GetShiftDecimal(c: fmi3Instance, _vr: Vr, _nvr: usize, _s: *mut f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetShiftDecimal", "the FMU has no clocks");
                fmi3GetShiftFraction(c: fmi3Instance, _vr: Vr, _nvr: usize, _s: *mut u64, _r: *mut u64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetShiftFraction", "the FMU has no clocks");
                fmi3SetIntervalDecimal(c: fmi3Instance, _vr: Vr, _nvr: usize, _i: *const f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetIntervalDecimal", "the FMU has no clocks");
                fmi3SetIntervalFraction(c: fmi3Instance, _vr: Vr, _nvr: usize, _i: *const u64, _r: *const u64)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3SetIntervalFraction", "the FMU has no clocks");
                fmi3SetShiftDecimal(c: fmi3Instance, _vr: Vr, _nvr: usize, _s: *const f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetShiftDecimal", "the FMU has no clocks");
                fmi3SetShiftFraction(c: fmi3Instance, _vr: Vr, _nvr: usize, _s: *const u64, _r: *const u64)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3SetShiftFraction", "the FMU has no clocks");
                fmi3ActivateModelPartition(c: fmi3Instance, _clock: fmi3ValueReference, _t: f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3ActivateModelPartition", "co-simulation only");
                fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3EnterContinuousTimeMode", "co-simulation only");
                fmi3CompletedIntegratorStep(c: fmi3Instance, _no_prior: fmi3Boolean, _event: *mut fmi3Boolean,
                    _terminate: *mut fmi3Boolean) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3CompletedIntegratorStep", "co-simulation only");
                fmi3SetTime(c: fmi3Instance, _t: f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetTime", "co-simulation only");
                fmi3SetContinuousStates(c: fmi3Instance, _x: *const f64, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetContinuousStates", "co-simulation only");
                fmi3GetContinuousStateDerivatives(c: fmi3Instance, _x: *mut f64, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetContinuousStateDerivatives", "co-simulation only");
                fmi3GetEventIndicators(c: fmi3Instance, _x: *mut f64, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetEventIndicators", "co-simulation only");
                fmi3GetContinuousStates(c: fmi3Instance, _x: *mut f64, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetContinuousStates", "co-simulation only");
                fmi3GetNominalsOfContinuousStates(c: fmi3Instance, _x: *mut f64, _n: usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetNominalsOfContinuousStates", "co-simulation only");
                fmi3GetNumberOfEventIndicators(c: fmi3Instance, _n: *mut usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetNumberOfEventIndicators", "co-simulation only");
                fmi3GetNumberOfContinuousStates(c: fmi3Instance, _n: *mut usize) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetNumberOfContinuousStates", "co-simulation only");
            }
        }
        pub use __fmi3_exports::*;
    };
}

/// Implementation of [`export_fmi3!`]: one exported function per entry.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty => $call:expr;)*) => {$(
        #[doc = concat!("FMI 3.0 `", stringify!($name), "`: see `fmi2::api3`.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            unsafe { $call }
        }
    )*};
}

/// Getters / setters of the FMI 3.0 types without variables here.
#[doc(hidden)]
#[macro_export]
macro_rules! __absent_fmi3_types {
    ($($states:ident: $($name:ident($ty:ty)),*;)*) => {$($(
        #[doc = concat!("FMI 3.0 `", stringify!($name), "`: no variables of this type (see `fmi2::api3::absent_type`).")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi3Instance, vr: Vr, nvr: usize, _values: *mut $ty, _n: usize) -> fmi3Status {
            unsafe { a::absent_type::<M>(c, stringify!($name), a::$states, vr, nvr) }
        }
    )*)*};
}
