//! A generic FMI 2.0 and FMI 3.0 co-simulation export layer: a [`Model`]
//! with its one declaration [`Model::VARIABLES`] plus [`export_fmi2!`] and
//! [`export_fmi3!`] make a cdylib that is the binary of both an FMI 2.0 and
//! an FMI 3.0 FMU, and that returns its own model descriptions
//! ([`model_description`], exported as `fmi_rs_model_description`). The
//! layer knows no model: everything it writes about one (identifier,
//! authorship, units, variables, default experiment) comes through
//! [`Model`]. See docs/fmi.md.
//!
//! ```ignore
//! // lib.rs of a model crate (crate-type = ["cdylib", "rlib"])
//! pub const VARIABLES: &[fmi_layer::Variable] = &[fmi_layer::input("u", 3, &["m"], "input {c}")];
//! pub struct MyModel { /* ... */ }
//! impl fmi_layer::Model for MyModel {
//!     const VARIABLES: &'static [fmi_layer::Variable] = VARIABLES;
//!     fn scalars() -> &'static [fmi_layer::Scalar] { fmi_layer::scalar_table!(VARIABLES) }
//!     /* ... */
//! }
//! fmi_layer::export_fmi2!(MyModel);
//! fmi_layer::export_fmi3!(MyModel);
//! ```
//!
//! # Layout
//!
//! In the shape of the Reference FMUs' `fmi2Functions.c` / `fmi3Functions.c`
//! over one model API:
//!
//! * [`model`], [`variable`](Variable): what a model declares and does; pure
//!   Rust, no pointer.
//! * [`core`]: the version-independent instance, state machine (one bit mask
//!   of allowed states per function), argument access, shared operations and
//!   FMU state; with `guards.rs` (the model-independent checks), `log.rs`
//!   (the importer's logger), [`bytes`] and the description writer
//!   ([`model_description`], [`guid`], [`validate_variables`]).
//! * [`fmi2`], [`fmi3`]: thin shims from each C API to the core; [`ffi`] the
//!   C types of both. An instance answers only the API that made it.
//!
//! # What the layer guarantees
//!
//! It owns the value buffer (`values[vr]`, one per scalar, the value
//! reference being the scalar's position in the declaration), checks every
//! argument and the state machine, and calls the model only with valid
//! data. Parameters can be set in instantiated and initialization mode,
//! inputs also in step mode, outputs never. A call that returns an error
//! (bad argument, illegal call, a failed `Model::initialize` / `do_step` /
//! `deserialize`) changes nothing (docs/reliability.md: no call returns OK
//! with a non-finite output).
//!
//! * No global state: each instance is a `Box` of its own, tagged with a
//!   magic number checked on every call (null or foreign pointers give an
//!   error); instances may live on different threads.
//! * Memory is Rust's; the importer's `allocateMemory` / `freeMemory` are
//!   never called (`canNotUseMemoryManagementFunctions="true"`).
//! * Panics are caught (do not build with `panic = "abort"`): `fmi2Fatal`.
//! * Messages go to the importer's logger (FMI 2.0: `logger(env, name,
//!   status, category, "%s", message)`); errors always, the rest per
//!   [`LOG_CATEGORIES`] and `loggingOn` / `SetDebugLogging`.
//!
//! The C types come from `libc` (`size_t`, `c_char`, `c_int`, ...), so the
//! exported signatures are those of the FMI headers on every platform.

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod bytes;
pub mod core;
mod declaration;
mod description;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
mod guards;
mod log;
pub mod model;
pub mod params;
mod reviewed;
mod variable;

pub use crate::core::{last_error, start_values, FORMAT_VERSION};
pub use declaration::{guid, validate_variables};
pub use description::{model_description, FmiVersion};
pub use guards::{non_finite_output_message, suspects};
pub use log::LOG_CATEGORIES;
pub use model::*;
pub use reviewed::check_reviewed_copies;
pub use variable::*;
