//! What a model declares to the FMI layer besides its variables
//! ([`crate::variable`]): its behaviour, its metadata and its experiment.
//!
//! A model is pure Rust: it never sees a C pointer. The layer owns the value
//! buffer (`values[vr]`, one `f64` per scalar, Integer and Boolean stored as
//! whole numbers and 0/1) and calls the model at the points the FMI
//! co-simulation state machine defines.

use crate::variable::{Scalar, Unit, Variable};

/// `author`, `copyright` and `license` of the model descriptions (an empty
/// text omits its attribute).
#[derive(Clone, Copy, Debug)]
pub struct About {
    pub author: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
}

/// Severity of a message a model logs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogLevel {
    Info,
    Warning,
}

/// Sink for the model's messages; the layer forwards them to the importer's
/// logger under the categories `logInfo` / `logWarning`.
pub trait Log {
    fn log(&mut self, level: LogLevel, message: &str);
}

/// The layer's part of an FMU state being restored, for the model's checks
/// of its own state against it (docs/reliability.md, "State format rules").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Restoring {
    /// The start time of the experiment (`fmi2SetupExperiment`).
    pub start_time: f64,
    /// The communication point the state was saved at.
    pub time: f64,
    /// `fmi2ExitInitializationMode` had succeeded (step mode or terminated):
    /// the model's `initialize` has run.
    pub initialized: bool,
}

/// A co-simulation model. `do_step`, `initialize` and `deserialize` are
/// atomic: when they return `Err`, neither `self` nor `values` has changed.
/// No allocation is expected in `do_step`.
pub trait Model: Send + Sized + 'static {
    /// `modelName` and `modelIdentifier` (name of the shared library).
    const MODEL_IDENTIFIER: &'static str;
    /// `description` attribute of the model description.
    const DESCRIPTION: &'static str;
    /// `version` attribute: the model crate's version.
    const VERSION: &'static str;
    /// `author`, `copyright` and `license` of the model description.
    const ABOUT: About;
    /// The unit catalogue: every unit a variable names, in the order of
    /// `<UnitDefinitions>`.
    const UNITS: &'static [Unit];
    /// `DefaultExperiment stopTime` of the model description.
    const DEFAULT_STOP_TIME: f64;
    /// `DefaultExperiment stepSize` of the model description.
    const DEFAULT_STEP: f64;
    /// Whether `initialize` computes the outputs from the inputs (then every
    /// initial unknown depends on every input; in steps, outputs depend on
    /// inputs only as [`Variable::feedthrough`] says).
    const INITIAL_OUTPUTS_FROM_INPUTS: bool = false;
    /// The declaration (see the module doc).
    const VARIABLES: &'static [Variable];

    /// `fmi_layer::scalar_table!(VARIABLES)`.
    fn scalars() -> &'static [Scalar];

    /// A fresh model in its default state (after instantiate / reset).
    fn new() -> Self;

    /// Exit of initialization mode: validate the parameters (messages name
    /// the parameter and its value) and compute the initial outputs.
    /// `start_time` is the start time the importer set.
    fn initialize(&mut self, values: &mut [f64], start_time: f64, log: &mut dyn Log) -> Result<(), String>;

    /// A step from `t` to `t + h` (`h > 0`, finite; checked by the layer).
    fn do_step(&mut self, values: &mut [f64], t: f64, h: f64, log: &mut dyn Log) -> Result<(), String>;

    /// Append the model's internal state (not the value buffer, which the
    /// layer saves itself) to `out`, pointer-free.
    fn serialize(&self, out: &mut Vec<u8>);

    /// Restore what `serialize` wrote; `values` is the value buffer saved
    /// with it (parameters included), `run` the times and machine state saved
    /// with it. Validate everything before changing anything: every primary
    /// quantity finite, within its declared or physical range and consistent
    /// with `run` (a state a run can reach, that can step). Only primary
    /// state belongs in the bytes: anything derived from it (norms, cached
    /// factors) is recomputed here or checked against it, never trusted. The
    /// outputs in `values` that cannot be recomputed from the state must be
    /// checked against it (the layer has checked them against their
    /// declared min/max).
    fn deserialize(&mut self, values: &[f64], bytes: &[u8], run: &Restoring) -> Result<(), String>;

    /// After a successful `deserialize`: rewrite the outputs in the restored
    /// value buffer that are functions of the model's state (and of `run`)
    /// alone, so that they agree with it rather than with the saved buffer.
    fn refresh_outputs(&self, _values: &mut [f64], _run: &Restoring) {}
}
