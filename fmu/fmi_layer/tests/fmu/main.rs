//! Drives the `fmi2...` functions that `export_fmi2!(Lag)` defines in this
//! test binary the way an importer does, through the C ABI.

mod calls;
mod description;
// With `negative-control` its test is off (tests/negative_control.rs runs the fuzz instead).
#[cfg_attr(feature = "negative-control", allow(dead_code))]
mod fuzz;
mod guards;
mod harness;
mod lag;
mod panics;
mod state;

fmi_layer::export_fmi2!(lag::Lag);
