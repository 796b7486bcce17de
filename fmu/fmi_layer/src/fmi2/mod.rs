//! The FMI 2.0 co-simulation shim, in the role of the Reference FMUs'
//! `fmi2Functions.c`: the `fmi2...` symbols that
//! [`export_fmi2!`](crate::export_fmi2) defines call these one to one, and
//! each translates its arguments to the version-independent [`core`](crate::core).
//!
//! Every function returns `fmi2Error` for a null or foreign component and,
//! with a logged message, for a call in a state that does not allow it, for
//! a null pointer where data is needed, and for an invalid argument; then
//! nothing has changed. A panic in the model gives `fmi2Fatal`. The
//! unsupported functions (directional derivatives, input and output
//! derivatives, `fmi2CancelStep`) return `fmi2Error` saying so.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the C API: each must be null
//! or valid for the use the FMI 2.0 standard describes (arrays of the given
//! length, NUL-terminated strings, components and FMU states this FMU
//! returned and has not freed), and an instance must not be used by two
//! threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

mod export;
mod functions;
mod values;

pub use functions::*;
pub use values::*;
