//! [`export_fmi3!`]: the `fmi3...` symbols of a cdylib.

/// Defines every `fmi3...` function of the FMI 3.0 co-simulation C API for
/// the model type `$model`, each a call of [`fmi3`](crate::fmi3). Use it once per cdylib,
/// next to [`export_fmi2!`] (the two APIs share one binary).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        type __Fmi3Model = $model;

        #[doc(hidden)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub mod __fmi3_exports {
            use $crate::ffi::*;
            use $crate::fmi3 as a;
            type M = super::__Fmi3Model;
            type Vr = *const fmi3ValueReference;

            /// FMI 3.0 `fmi3GetVersion`: `"3.0"`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> fmi3String {
                a::get_version()
            }

            $crate::__export_fmi3! {
                fmi3SetDebugLogging(c: fmi3Instance, on: fmi3Boolean, n: size_t, cats: *const fmi3String) -> fmi3Status
                    => a::set_debug_logging::<M>(c, on, n, cats);
                fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                    logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return: fmi3Boolean, req: Vr, n_req: size_t,
                    env: fmi3InstanceEnvironment, log: Option<fmi3LogMessageCallback>, update: fmi3IntermediateUpdateCallback)
                    -> fmi3Instance
                    => a::instantiate_co_simulation::<M>(name, token, res, visible, logging_on, event_mode_used,
                        early_return, req, n_req, env, log, update);
                fmi3InstantiateModelExchange(name: fmi3String, _token: fmi3String, _res: fmi3String, _visible: fmi3Boolean,
                    _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: Option<fmi3LogMessageCallback>) -> fmi3Instance
                    => a::instantiate_other("fmi3InstantiateModelExchange", name, env, log);
                fmi3InstantiateScheduledExecution(name: fmi3String, _token: fmi3String, _res: fmi3String,
                    _visible: fmi3Boolean, _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment,
                    log: Option<fmi3LogMessageCallback>, _clock_update: *const c_void,
                    _lock: *const c_void, _unlock: *const c_void) -> fmi3Instance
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
                fmi3GetFloat64(c: fmi3Instance, vr: Vr, nvr: size_t, v: *mut f64, n: size_t) -> fmi3Status
                    => a::get_float64::<M>(c, vr, nvr, v, n);
                fmi3GetInt32(c: fmi3Instance, vr: Vr, nvr: size_t, v: *mut i32, n: size_t) -> fmi3Status
                    => a::get_int32::<M>(c, vr, nvr, v, n);
                fmi3GetInt64(c: fmi3Instance, vr: Vr, nvr: size_t, v: *mut i64, n: size_t) -> fmi3Status
                    => a::get_int64::<M>(c, vr, nvr, v, n);
                fmi3GetBoolean(c: fmi3Instance, vr: Vr, nvr: size_t, v: *mut fmi3Boolean, n: size_t) -> fmi3Status
                    => a::get_boolean::<M>(c, vr, nvr, v, n);
                fmi3SetFloat64(c: fmi3Instance, vr: Vr, nvr: size_t, v: *const f64, n: size_t) -> fmi3Status
                    => a::set_float64::<M>(c, vr, nvr, v, n);
                fmi3SetInt32(c: fmi3Instance, vr: Vr, nvr: size_t, v: *const i32, n: size_t) -> fmi3Status
                    => a::set_int32::<M>(c, vr, nvr, v, n);
                fmi3SetInt64(c: fmi3Instance, vr: Vr, nvr: size_t, v: *const i64, n: size_t) -> fmi3Status
                    => a::set_int64::<M>(c, vr, nvr, v, n);
                fmi3SetBoolean(c: fmi3Instance, vr: Vr, nvr: size_t, v: *const fmi3Boolean, n: size_t) -> fmi3Status
                    => a::set_boolean::<M>(c, vr, nvr, v, n);
                fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status => a::get_fmu_state::<M>(c, s);
                fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status => a::set_fmu_state::<M>(c, s);
                fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status => a::free_fmu_state::<M>(c, s);
                fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, size: *mut size_t) -> fmi3Status
                    => a::serialized_fmu_state_size::<M>(c, s, size);
                fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, b: *mut fmi3Byte, size: size_t) -> fmi3Status
                    => a::serialize_fmu_state::<M>(c, s, b, size);
                fmi3DeserializeFMUState(c: fmi3Instance, b: *const fmi3Byte, size: size_t, s: *mut fmi3FMUState)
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
                fmi3GetBinary(c: fmi3Instance, vr: Vr, nvr: size_t, _sizes: *mut size_t, _v: *mut *const u8, _n: size_t)
                    -> fmi3Status => a::absent_type::<M>(c, "fmi3GetBinary", a::GET_STATES, vr, nvr);
                fmi3SetBinary(c: fmi3Instance, vr: Vr, nvr: size_t, _sizes: *const size_t, _v: *const *const u8,
                    _n: size_t) -> fmi3Status => a::absent_type::<M>(c, "fmi3SetBinary", a::SET_STATES, vr, nvr);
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
                fmi3GetNumberOfVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut size_t)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3GetNumberOfVariableDependencies",
                        "the model description's ModelStructure lists the dependencies");
                fmi3GetVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _e: *mut size_t, _i: *mut u32,
                    _ei: *mut size_t, _k: *mut c_int, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetVariableDependencies",
                        "the model description's ModelStructure lists the dependencies");
                fmi3GetDirectionalDerivative(c: fmi3Instance, _u: Vr, _nu: size_t, _k: Vr, _nk: size_t, _s: *const f64,
                    _ns: size_t, _d: *mut f64, _nd: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives=\"false\"");
                fmi3GetAdjointDerivative(c: fmi3Instance, _u: Vr, _nu: size_t, _k: Vr, _nk: size_t, _s: *const f64,
                    _ns: size_t, _d: *mut f64, _nd: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetAdjointDerivative", "providesAdjointDerivatives=\"false\"");
                fmi3GetOutputDerivatives(c: fmi3Instance, _vr: Vr, _nvr: size_t, _o: *const i32, _v: *mut f64, _n: size_t)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder=\"0\"");
                fmi3GetIntervalDecimal(c: fmi3Instance, _vr: Vr, _nvr: size_t, _i: *mut f64, _q: *mut c_int) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetIntervalDecimal", "the FMU has no clocks");
                fmi3GetIntervalFraction(c: fmi3Instance, _vr: Vr, _nvr: size_t, _i: *mut u64, _r: *mut u64,
                    _q: *mut c_int) -> fmi3Status => a::not_provided::<M>(c, "fmi3GetIntervalFraction", "the FMU has no clocks");
                fmi3GetShiftDecimal(c: fmi3Instance, _vr: Vr, _nvr: size_t, _s: *mut f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetShiftDecimal", "the FMU has no clocks");
                fmi3GetShiftFraction(c: fmi3Instance, _vr: Vr, _nvr: size_t, _s: *mut u64, _r: *mut u64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetShiftFraction", "the FMU has no clocks");
                fmi3SetIntervalDecimal(c: fmi3Instance, _vr: Vr, _nvr: size_t, _i: *const f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetIntervalDecimal", "the FMU has no clocks");
                fmi3SetIntervalFraction(c: fmi3Instance, _vr: Vr, _nvr: size_t, _i: *const u64, _r: *const u64)
                    -> fmi3Status => a::not_provided::<M>(c, "fmi3SetIntervalFraction", "the FMU has no clocks");
                fmi3SetShiftDecimal(c: fmi3Instance, _vr: Vr, _nvr: size_t, _s: *const f64) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetShiftDecimal", "the FMU has no clocks");
                fmi3SetShiftFraction(c: fmi3Instance, _vr: Vr, _nvr: size_t, _s: *const u64, _r: *const u64)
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
                fmi3SetContinuousStates(c: fmi3Instance, _x: *const f64, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3SetContinuousStates", "co-simulation only");
                fmi3GetContinuousStateDerivatives(c: fmi3Instance, _x: *mut f64, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetContinuousStateDerivatives", "co-simulation only");
                fmi3GetEventIndicators(c: fmi3Instance, _x: *mut f64, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetEventIndicators", "co-simulation only");
                fmi3GetContinuousStates(c: fmi3Instance, _x: *mut f64, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetContinuousStates", "co-simulation only");
                fmi3GetNominalsOfContinuousStates(c: fmi3Instance, _x: *mut f64, _n: size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetNominalsOfContinuousStates", "co-simulation only");
                fmi3GetNumberOfEventIndicators(c: fmi3Instance, _n: *mut size_t) -> fmi3Status
                    => a::not_provided::<M>(c, "fmi3GetNumberOfEventIndicators", "co-simulation only");
                fmi3GetNumberOfContinuousStates(c: fmi3Instance, _n: *mut size_t) -> fmi3Status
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
        #[doc = concat!("FMI 3.0 `", stringify!($name), "`: see `fmi_layer::fmi3`.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: the importer's pointers are as the FMI 3.0 standard requires.
            unsafe { $call }
        }
    )*};
}

/// Getters / setters of the FMI 3.0 types without variables here.
#[doc(hidden)]
#[macro_export]
macro_rules! __absent_fmi3_types {
    ($($states:ident: $($name:ident($ty:ty)),*;)*) => {$($(
        #[doc = concat!("FMI 3.0 `", stringify!($name), "`: no variables of this type (see `fmi_layer::fmi3::absent_type`).")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi3Instance, vr: Vr, nvr: size_t, _values: *mut $ty, _n: size_t) -> fmi3Status {
            // SAFETY: the importer's pointers are as the FMI 3.0 standard requires.
            unsafe { a::absent_type::<M>(c, stringify!($name), a::$states, vr, nvr) }
        }
    )*)*};
}
