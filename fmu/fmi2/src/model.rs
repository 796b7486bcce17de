//! What a model declares to the FMI layer: its variables and its behaviour.
//!
//! A model is pure Rust: it never sees a C pointer. The layer owns the value
//! buffer (`values[vr]`, one `f64` per scalar, Integer and Boolean stored as
//! whole numbers and 0/1) and calls the model at the points the FMI
//! co-simulation state machine defines.
//!
//! # The declaration
//! [`Model::VARIABLES`] is the one declaration of an FMU's variables. Each
//! [`Variable`] is a scalar or an array of `size` components; the FMI 2.0
//! description lists an array as the scalars `name[1]` … `name[n]`, the FMI
//! 3.0 one as one array variable with a `<Dimension>`. Value references:
//! the scalars are numbered in declaration order from 0 (FMI 2.0), and an
//! FMI 3.0 variable has the value reference of its first scalar, so both
//! versions address the same buffer. [`value_reference`] finds a variable's
//! first scalar at compile time:
//!
//! ```
//! use fmi2::{input, output, value_reference, Variable, POSE};
//! const VARIABLES: &[Variable] = &[
//!     input("xd", 3, &["m", "m", "rad"], "Desired pose, {c}").labels(&POSE),
//!     output("e", 1, &["m"], "Error"),
//! ];
//! const E: usize = value_reference(VARIABLES, "e");
//! assert_eq!(E, 3);
//! ```

/// FMI base type of a variable (FMI 3.0: `Float64`, `Int32`, `Boolean`,
/// `Enumeration`). An Enumeration is a choice among the items of its
/// [`Variable::enumeration`], stored as the item's value; FMI 2.0 reads and
/// writes it with `fmi2Get/SetInteger`, FMI 3.0 with `fmi3Get/SetInt64`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration,
}

/// An enumeration type: its name (`declaredType`) and its items, `(name,
/// description)`, whose values are their positions 0, 1, ...
pub use paramtable::Choice as Enumeration;

/// FMI causality. Parameters are `variability="fixed"`, `initial="exact"`;
/// inputs have a start value; outputs are `initial="calculated"` (the model
/// computes them in `initialize`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// Component labels of a joint vector (s0, e1, w1).
pub const JOINTS: [&str; 3] = ["s0", "e1", "w1"];
/// Component labels of an object pose (x, y, θ).
pub const POSE: [&str; 3] = ["x", "y", "theta"];

/// Start of every component of inputs and outputs unless set otherwise.
const fn zero(_: usize) -> f64 {
    0.0
}

/// One declared variable: a scalar (`size == 1`) or an array.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    /// Structured name without index, e.g. `left.q`.
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    /// Number of components; 1 is a scalar (FMI 2.0 name without `[k]`).
    pub size: usize,
    /// Unit names from [`UNITS`]: none, one for all components, or one per
    /// component (then FMI 3.0, which has one unit per array, gives none and
    /// the description names them).
    pub units: &'static [&'static str],
    /// Start value of component `k` (0-based) of parameters and inputs.
    pub start: fn(usize) -> f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Description; `{c}` becomes the component's label, `{k}` its 1-based
    /// index (FMI 3.0: the labels joined by `/`, and `k`).
    pub description: &'static str,
    /// Labels for `{c}`, one per component (default: the index).
    pub labels: &'static [&'static str],
    /// Output whose component `k` depends directly on component `k` of this
    /// input (same size), in steps and at initialization.
    pub feedthrough: Option<&'static str>,
    /// The type of an Enumeration variable.
    pub enumeration: Option<Enumeration>,
}

/// A variable of causality `causality`; see [`param`], [`input`], [`output`].
pub const fn variable(
    name: &'static str,
    ty: VarType,
    causality: Causality,
    size: usize,
    units: &'static [&'static str],
    description: &'static str,
) -> Variable {
    Variable {
        name,
        ty,
        causality,
        size,
        units,
        start: zero,
        min: None,
        max: None,
        description,
        labels: &[],
        feedthrough: None,
        enumeration: None,
    }
}

/// A Real input, start 0.
pub const fn input(
    name: &'static str,
    size: usize,
    units: &'static [&'static str],
    description: &'static str,
) -> Variable {
    variable(name, VarType::Real, Causality::Input, size, units, description)
}

/// A Real output.
pub const fn output(
    name: &'static str,
    size: usize,
    units: &'static [&'static str],
    description: &'static str,
) -> Variable {
    variable(name, VarType::Real, Causality::Output, size, units, description)
}

/// A Real parameter with its start values.
pub const fn param(
    name: &'static str,
    size: usize,
    units: &'static [&'static str],
    start: fn(usize) -> f64,
    description: &'static str,
) -> Variable {
    let v = variable(name, VarType::Real, Causality::Parameter, size, units, description);
    Variable { start, ..v }
}

impl Variable {
    /// The same variable of another base type (no units).
    pub const fn typed(self, ty: VarType) -> Self {
        Variable { ty, units: &[], ..self }
    }
    pub const fn start(self, start: fn(usize) -> f64) -> Self {
        Variable { start, ..self }
    }
    pub const fn min(self, min: f64) -> Self {
        Variable { min: Some(min), ..self }
    }
    pub const fn max(self, max: f64) -> Self {
        Variable { max: Some(max), ..self }
    }
    /// `min` and `max` from a declared range (both inclusive).
    pub const fn range(self, r: &std::ops::RangeInclusive<f64>) -> Self {
        Variable { min: Some(*r.start()), max: Some(*r.end()), ..self }
    }
    pub const fn labels(self, labels: &'static [&'static str]) -> Self {
        Variable { labels, ..self }
    }
    pub const fn feedthrough(self, input: &'static str) -> Self {
        Variable { feedthrough: Some(input), ..self }
    }
    /// The same variable as an Enumeration of type `e` (no units, `min` and
    /// `max` the first and last item's values).
    pub const fn enumeration(self, e: Enumeration) -> Self {
        let max = Some(e.items.len() as f64 - 1.0);
        Variable { ty: VarType::Enumeration, units: &[], min: Some(0.0), max, enumeration: Some(e), ..self }
    }

    /// Unit of component `k` (`""` for none).
    pub fn unit(&self, k: usize) -> &'static str {
        match self.units {
            [] => "",
            [one] => one,
            many => many[k],
        }
    }

    /// The unit of the whole array if all components share one.
    pub fn common_unit(&self) -> &'static str {
        match self.units {
            [one] => one,
            many if many.iter().all(|u| *u == many[0]) && !many.is_empty() => many[0],
            _ => "",
        }
    }

    /// FMI 2.0 name of component `k`: `name[k+1]`, or `name` for a scalar.
    pub fn scalar_name(&self, k: usize) -> String {
        match self.size {
            1 => self.name.to_string(),
            _ => format!("{}[{}]", self.name, k + 1),
        }
    }

    /// The description of component `k`, or of the whole array (`None`).
    pub fn describe(&self, k: Option<usize>) -> String {
        let label = match (k, self.labels) {
            (Some(k), []) => (k + 1).to_string(),
            (Some(k), labels) => labels[k].to_string(),
            (None, []) => "k".to_string(),
            (None, labels) => labels.join("/"),
        };
        let index = k.map_or("k".to_string(), |k| (k + 1).to_string());
        self.description.replace("{c}", &label).replace("{k}", &index)
    }
}

/// Where a value reference (a scalar) lives: variable `var`, component `k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scalar {
    pub var: u32,
    pub k: u32,
}

/// Number of scalars (FMI 2.0 variables) of `vars`.
pub const fn scalar_count(vars: &[Variable]) -> usize {
    let (mut i, mut n) = (0, 0);
    while i < vars.len() {
        n += vars[i].size;
        i += 1;
    }
    n
}

/// Scalar `vr` of `vars` for every value reference `vr < N`.
///
/// # Panics
/// If `N` is not [`scalar_count`] (at compile time in a `static`).
pub const fn scalars<const N: usize>(vars: &[Variable]) -> [Scalar; N] {
    assert!(N == scalar_count(vars), "N must be scalar_count(vars)");
    let mut out = [Scalar { var: 0, k: 0 }; N];
    let (mut i, mut vr) = (0, 0);
    while i < vars.len() {
        let mut k = 0;
        while k < vars[i].size {
            out[vr] = Scalar { var: i as u32, k: k as u32 };
            vr += 1;
            k += 1;
        }
        i += 1;
    }
    out
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Value reference of the first scalar of the variable `name`.
///
/// # Panics
/// If there is no such variable (at compile time in a `const`).
pub const fn value_reference(vars: &[Variable], name: &str) -> usize {
    let (mut i, mut vr) = (0, 0);
    while i < vars.len() {
        if same(vars[i].name, name) {
            return vr;
        }
        vr += vars[i].size;
        i += 1;
    }
    panic!("no variable of this name in the declaration")
}

/// Value reference of the first scalar of the variable `name`, checked at
/// compile time: `vr!(VARS, name)` in the declaration `VARS`, `vr!(name)` in
/// the declaration `VARIABLES` in scope at the call. Components of an array
/// variable are `vr!(name) + k`; distinct variables are always addressed by
/// their own names, never by their position in the declaration.
#[macro_export]
macro_rules! vr {
    ($vars:path, $name:expr) => {
        const { $crate::value_reference($vars, $name) }
    };
    ($name:expr) => {
        const { $crate::value_reference(VARIABLES, $name) }
    };
}

/// FMI 2.0 name of the scalar `vr` of `vars` (`?` if there is none).
pub fn scalar_name(vars: &[Variable], vr: usize) -> String {
    let mut first = 0;
    for v in vars {
        if vr < first + v.size {
            return v.scalar_name(vr - first);
        }
        first += v.size;
    }
    "?".into()
}

/// `&'static [Scalar]` of a declaration (a `const` path): the body of
/// [`Model::scalars`].
#[macro_export]
macro_rules! scalar_table {
    ($vars:path) => {{
        static SCALARS: [$crate::Scalar; $crate::scalar_count($vars)] = $crate::scalars($vars);
        &SCALARS
    }};
}

/// A unit: name and exponents of the SI base units and rad.
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
    Unit { name, kg, m, s, rad }
}

/// The one unit catalogue of every FMU; a description defines the units its
/// variables use.
pub const UNITS: &[Unit] = &[
    unit("m", 0, 1, 0, 0),
    unit("rad", 0, 0, 0, 1),
    unit("m/s", 0, 1, -1, 0),
    unit("rad/s", 0, 0, -1, 1),
    unit("m/s2", 0, 1, -2, 0),
    unit("rad/s2", 0, 0, -2, 1),
    unit("1/s", 0, 0, -1, 0),
    unit("1/s2", 0, 0, -2, 0),
    unit("s", 0, 0, 1, 0),
    unit("kg", 1, 0, 0, 0),
    unit("kg.m2", 1, 2, 0, 0),
    unit("N", 1, 1, -2, 0),
    unit("N.m", 1, 2, -2, 0),
    unit("J", 1, 2, -2, 0),
    unit("N/m", 1, 0, -2, 0),
    unit("N.s/m", 1, 0, -1, 0),
    unit("N.m/rad", 1, 2, -2, -1),
    unit("N.m.s/rad", 1, 2, -1, -1),
    unit("N.m.s2/rad", 1, 2, 0, -1),
    unit("N.m.s2/rad2", 1, 2, 0, -2),
    unit("N.m.rad/s", 1, 2, -3, 1),
];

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
    /// `DefaultExperiment stopTime` of the model description.
    const DEFAULT_STOP_TIME: f64 = 20.0;
    /// `DefaultExperiment stepSize` of the model description.
    const DEFAULT_STEP: f64 = 1e-3;
    /// Whether `initialize` computes the outputs from the inputs (then every
    /// initial unknown depends on every input; in steps, outputs depend on
    /// inputs only as [`Variable::feedthrough`] says).
    const INITIAL_OUTPUTS_FROM_INPUTS: bool = false;
    /// The declaration (see the module doc).
    const VARIABLES: &'static [Variable];

    /// `fmi2::scalar_table!(VARIABLES)`.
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
