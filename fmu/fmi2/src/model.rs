//! What a model declares to the FMI layer: its variables and its behaviour.
//!
//! A model is pure Rust: it never sees a C pointer. The layer owns the value
//! buffer (`values[vr]`, one `f64` per variable, Integer and Boolean stored as
//! whole numbers and 0/1) and calls the model at the points the FMI 2.0
//! co-simulation state machine defines.

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// FMI causality. Parameters are `variability="fixed"`, `initial="exact"`;
/// inputs have a start value; outputs are `initial="calculated"` (the model
/// computes them in `initialize`) and have no direct feedthrough.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// One scalar variable. Its value reference is its index in
/// [`Model::variables`].
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    /// Structured name, e.g. `left.q[1]`.
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    /// Start value of parameters and inputs (ignored for outputs).
    pub start: f64,
    /// Unit name from [`Model::units`], or `""` for none.
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

/// A `UnitDefinitions` entry: SI exponents (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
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

/// A co-simulation model. `do_step`, `initialize` and `deserialize` are
/// atomic: when they return `Err`, neither `self` nor `values` has changed.
/// No allocation is expected in `do_step`.
pub trait Model: Send + Sized + 'static {
    /// `modelName` and `modelIdentifier` (name of the shared library).
    const MODEL_IDENTIFIER: &'static str;
    /// `guid`, checked by `fmi2Instantiate`.
    const GUID: &'static str;
    /// `description` attribute of the model description.
    const DESCRIPTION: &'static str;
    /// `DefaultExperiment stopTime` of the model description.
    const DEFAULT_STOP_TIME: f64 = 20.0;
    /// `DefaultExperiment stepSize` of the model description.
    const DEFAULT_STEP: f64 = 1e-3;

    fn variables() -> &'static [Variable];
    fn units() -> &'static [Unit];

    /// A fresh model in its default state (after instantiate / reset).
    fn new() -> Self;

    /// `fmi2ExitInitializationMode`: validate the parameters (messages name
    /// the parameter and its value) and compute the initial outputs.
    /// `start_time` is the `startTime` of `fmi2SetupExperiment`.
    fn initialize(
        &mut self,
        values: &mut [f64],
        start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), String>;

    /// `fmi2DoStep` from `t` to `t + h` (`h > 0`, finite; checked by the layer).
    fn do_step(
        &mut self,
        values: &mut [f64],
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), String>;

    /// Append the model's internal state (not the value buffer, which the
    /// layer saves itself) to `out`, pointer-free.
    fn serialize(&self, out: &mut Vec<u8>);

    /// Restore what `serialize` wrote. Validate everything before changing
    /// anything. Only primary state belongs in the bytes: anything derived
    /// from it (norms, cached factors) is recomputed here, never read.
    fn deserialize(&mut self, bytes: &[u8]) -> Result<(), String>;

    /// After a successful `deserialize`: rewrite the outputs in the restored
    /// value buffer that are functions of the model's state alone, so that
    /// they agree with it.
    fn refresh_outputs(&self, _values: &mut [f64]) {}
}
