//! The declaration of a model's variables.
//!
//! [`Model::VARIABLES`](crate::Model::VARIABLES) is the one declaration of an FMU's variables. Each
//! [`Variable`] is a scalar or an array of `size` components; the FMI 2.0
//! description lists an array as the scalars `name[1]` … `name[n]`, the FMI
//! 3.0 one as one array variable with a `<Dimension>`. Value references:
//! the scalars are numbered in declaration order from 0 (FMI 2.0), and an
//! FMI 3.0 variable has the value reference of its first scalar, so both
//! versions address the same buffer. [`value_reference`] finds a variable's
//! first scalar at compile time:
//!
//! ```
//! use fmi_layer::{input, output, value_reference, Variable};
//! const VARIABLES: &[Variable] = &[
//!     input("xd", 3, &["m", "m", "rad"], "Desired pose, {c}").labels(&["x", "y", "theta"]),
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
    /// Unit names from [`Model::UNITS`](crate::Model::UNITS): none, one for all components, or one per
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
/// [`Model::scalars`](crate::Model::scalars).
#[macro_export]
macro_rules! scalar_table {
    ($vars:path) => {{
        static SCALARS: [$crate::Scalar; $crate::scalar_count($vars)] = $crate::scalars($vars);
        &SCALARS
    }};
}

/// A unit: name and exponents of the SI base units and rad. A model passes
/// its catalogue as [`Model::UNITS`](crate::Model::UNITS).
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

impl Unit {
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
        Unit { name, kg, m, s, rad }
    }
}
