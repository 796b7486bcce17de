//! C types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`)
//! and the FMI 3.0 ones, spelled as there. The platform-dependent C types
//! come from `libc`; FMI 3.0's fixed-width ones are Rust's (`uint32_t` is
//! `u32`, and a C `bool` is received as a byte so that any value is safe).
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

pub use libc::{c_char, c_int, c_uint, c_void, size_t};

/// Pointer to an FMU instance (here a `Box<Instance<M>>`).
pub type fmi2Component = *mut c_void;
/// The importer's pointer, passed back unchanged to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Pointer to a saved FMU state (here a `Box` of serialized bytes).
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// Result of every FMI function (a C `int` enum).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2Status {
    fmi2OK,
    fmi2Warning,
    fmi2Discard,
    fmi2Error,
    fmi2Fatal,
    fmi2Pending,
}
pub use fmi2Status::*;

/// `fmi2Type` enum, received as a plain `int` so that any value is safe.
pub type fmi2Type = c_int;
pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind` enum, received as a plain `int` so that any value is safe.
pub type fmi2StatusKind = c_int;
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `logger(componentEnvironment, instanceName, status, category, message, ...)`:
/// `message` is a printf format. This layer always passes `"%s"` and the text
/// as its one argument.
pub type fmi2CallbackLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(size_t, size_t) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// The importer's callbacks. Null function pointers are `None`. Only `logger`
/// and `componentEnvironment` are used (copied at instantiation); memory is
/// allocated by Rust (`canNotUseMemoryManagementFunctions="true"`) and no step
/// runs asynchronously.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`).

/// Pointer to an FMI 3.0 instance (a `Box<Instance<M>>` of its own tag).
pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float64 = f64;
pub type fmi3Float32 = f32;
pub type fmi3Int32 = i32;
/// C `bool`, received as a byte so that any value is safe.
pub type fmi3Boolean = u8;
pub type fmi3String = *const c_char;
pub type fmi3Byte = u8;
/// `fmi3Status` has the values 0..=4 of `fmi2Status` (no `Pending`).
pub type fmi3Status = fmi2Status;

/// `logMessage(instanceEnvironment, status, category, message)`.
pub type fmi3LogMessageCallback = unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
/// Never called: `providesIntermediateUpdate="false"`.
pub type fmi3IntermediateUpdateCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, f64, u8, u8, u8, u8, *mut u8, *mut f64)>;
