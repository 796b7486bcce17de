//! The version-independent core of the layer, in the role of the Reference
//! FMUs' `cosimulation.c`: the instance and its state machine, argument
//! access, the operations both APIs share (the getters and setters of
//! variables among them), and the FMU state. The shims
//! [`crate::fmi2`] and [`crate::fmi3`] translate their C signatures to these.

pub(crate) mod access;
pub(crate) mod call;
pub(crate) mod fmu_state;
pub(crate) mod instance;
pub(crate) mod lifecycle;
pub(crate) mod machine;
pub(crate) mod snapshot;
mod symbol;
pub(crate) mod values;

pub use instance::{last_error, start_values};
pub use snapshot::FORMAT_VERSION;
pub use symbol::model_description_into;
