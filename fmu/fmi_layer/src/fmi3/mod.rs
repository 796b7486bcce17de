//! The FMI 3.0 co-simulation shim, in the role of the Reference FMUs'
//! `fmi3Functions.c`: the `fmi3...` symbols that
//! [`export_fmi3!`](crate::export_fmi3) defines call these one to one, and
//! each translates its arguments to the version-independent [`core`](crate::core).
//!
//! Differences from FMI 2.0, all from the standard: the start and stop time
//! come with `fmi3EnterInitializationMode`; `fmi3ExitInitializationMode`
//! enters step mode directly (no event mode: `hasEventMode="false"`, and
//! `eventModeUsed = true` is refused); an array variable has one value
//! reference (that of its first scalar) and `fmi3Get/SetFloat64` move all
//! its elements, `nValues` being the total; `fmi3Boolean` is a C `bool`;
//! the logger has no instance-name argument. Clocks, event mode,
//! configuration mode, directional and adjoint derivatives, output
//! derivatives, intermediate update and the Float32/(U)IntN/String/Binary
//! types are not provided: their functions return `fmi3Error` saying why
//! (or, for a type without variables, succeed only for `nValueReferences =
//! 0`).
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the C API: each is null or
//! valid for the use the FMI 3.0 standard describes, and an instance is not
//! used by two threads at once.

mod export;
mod functions;
mod values;

pub use functions::*;
pub use values::*;
