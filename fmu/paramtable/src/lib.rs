//! Typed parameter tables: a model crate declares each of its parameters
//! once, as a [`Param`] of its parameter struct `P` (name, size, units, kind
//! and range, paper symbol, description, and the place in `P` its value
//! lives). The FMU's declaration, both value mappings (buffer → `P`, `P` →
//! buffer), the range checks with their messages and the documentation's
//! symbols are derived from the table; relations between parameters
//! (`ρ∞ < ρ0`, ...) stay with the model crate's own validation.
//!
//! ```
//! use paramtable::{place, Kind, Param};
//! #[derive(Default)]
//! struct P { gain: f64 }
//! const TABLE: &[Param<P>] = &[Param::real("gain", 1, &["1/s"], 0.0..=10.0, place!(P, gain)).doc("k", "A gain")];
//! let mut p = P::default();
//! assert!(paramtable::check(TABLE, &p).is_ok());
//! (TABLE[0].set)(&mut p, 0, 11.0);
//! assert_eq!(paramtable::check(TABLE, &p).unwrap_err().to_string(),
//!     "parameter gain = 11 is invalid: it must be in its declared range [0, 10]");
//! ```

use nalgebra::{Vector2, Vector3};
use std::fmt;
use std::ops::RangeInclusive;

/// A choice among named items, stored as the item's position 0, 1, ...
/// (an FMI Enumeration type).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Choice {
    /// Name of the type (FMI `declaredType`).
    pub name: &'static str,
    /// `(name, description)` of each item.
    pub items: &'static [(&'static str, &'static str)],
}

/// The values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number in the range.
    Real,
    /// A whole number in the range.
    Integer,
    /// 0 (false) or 1 (true).
    Boolean,
    /// The position of one of the items.
    Choice(Choice),
}

/// One parameter of the parameter struct `P`: a scalar (`size` 1) or a vector.
pub struct Param<P: 'static> {
    /// Structured FMI name without index, e.g. `left.K2`.
    pub name: &'static str,
    pub size: usize,
    /// Unit names: none, one for all components, or one per component.
    pub units: &'static [&'static str],
    /// Component labels for `{c}` in the description (default: the index).
    pub labels: &'static [&'static str],
    pub kind: Kind,
    /// Every component's allowed values (both ends inclusive).
    pub range: RangeInclusive<f64>,
    /// The paper's symbol (`-`: none).
    pub symbol: &'static str,
    /// Description; `{c}` is the component's label, `{k}` its 1-based index.
    pub description: &'static str,
    /// Component `k` of the value in `P`.
    pub get: fn(&P, usize) -> f64,
    /// Sets component `k` in `P` to a value that passed [`Param::check`].
    pub set: fn(&mut P, usize, f64),
    /// Component `k` of the default (`P::default()`).
    pub default: fn(usize) -> f64,
}

/// The accessors `(get, set, default)` of `P`'s field at `path` (a place
/// after `p.`: `k1`, `funnel.rho0`, `arms[0].kinematics.base`), a [`Value`].
#[macro_export]
macro_rules! place {
    ($P:ty, $($path:tt)+) => {
        (
            |p: &$P, k: usize| $crate::Value::get(&p.$($path)+, k),
            |p: &mut $P, k: usize, x: f64| $crate::Value::set(&mut p.$($path)+, k, x),
            |k: usize| $crate::Value::get(&<$P as ::core::default::Default>::default().$($path)+, k),
        )
    };
}

type Place<P> = (fn(&P, usize) -> f64, fn(&mut P, usize, f64), fn(usize) -> f64);

impl<P> Param<P> {
    const fn new(name: &'static str, size: usize, kind: Kind, range: RangeInclusive<f64>, at: Place<P>) -> Self {
        let (get, set, default) = at;
        Param { name, size, units: &[], labels: &[], kind, range, symbol: "-", description: "", get, set, default }
    }
    /// A Real parameter with `units` in `range`.
    pub const fn real(
        name: &'static str,
        size: usize,
        units: &'static [&'static str],
        range: RangeInclusive<f64>,
        at: Place<P>,
    ) -> Self {
        Param { units, ..Self::new(name, size, Kind::Real, range, at) }
    }
    /// A scalar whole number in `range`.
    pub const fn integer(name: &'static str, range: RangeInclusive<f64>, at: Place<P>) -> Self {
        Self::new(name, 1, Kind::Integer, range, at)
    }
    /// A scalar flag.
    pub const fn boolean(name: &'static str, at: Place<P>) -> Self {
        Self::new(name, 1, Kind::Boolean, 0.0..=1.0, at)
    }
    /// A scalar choice among `choice`'s items.
    pub const fn choice(name: &'static str, choice: Choice, at: Place<P>) -> Self {
        Self::new(name, 1, Kind::Choice(choice), 0.0..=(choice.items.len() as f64 - 1.0), at)
    }
    /// The paper symbol and the description.
    pub const fn doc(self, symbol: &'static str, description: &'static str) -> Self {
        Param { symbol, description, ..self }
    }
    pub const fn labels(self, labels: &'static [&'static str]) -> Self {
        Param { labels, ..self }
    }

    /// FMI 2.0 name of component `k`: `name[k+1]`, or `name` for a scalar.
    pub fn scalar_name(&self, k: usize) -> String {
        match self.size {
            1 => self.name.to_string(),
            _ => format!("{}[{}]", self.name, k + 1),
        }
    }

    /// `x` is an allowed value of component `k`; the error names the
    /// component and what it must be.
    pub fn check(&self, k: usize, x: f64) -> Result<(), ParamError> {
        let (lo, hi) = (*self.range.start(), *self.range.end());
        let whole = x.fract() == 0.0;
        let ok = self.range.contains(&x) && (self.kind == Kind::Real || whole);
        if ok {
            return Ok(());
        }
        let requirement = match self.kind {
            Kind::Real => format!("in its declared range [{lo}, {hi}]"),
            Kind::Integer => format!("an integer in {lo}..={hi}"),
            Kind::Boolean => "0 (false) or 1 (true)".to_string(),
            Kind::Choice(c) => {
                let items: Vec<String> = c.items.iter().enumerate().map(|(i, (n, _))| format!("{i} ({n})")).collect();
                format!("one of {}", items.join(", "))
            }
        };
        Err(ParamError::new(self.scalar_name(k), x, requirement))
    }
}

/// Every component of every parameter of `p` is an allowed value; the error
/// names the first that is not.
pub fn check<P>(table: &[Param<P>], p: &P) -> Result<(), ParamError> {
    for param in table {
        for k in 0..param.size {
            param.check(k, (param.get)(p, k))?;
        }
    }
    Ok(())
}

/// The paper symbol of each parameter, one `name<TAB>symbol` line each, in
/// table order: the documentation's symbols (docs/variables.md).
pub fn symbols<P>(table: &[Param<P>]) -> String {
    table.iter().map(|p| format!("{}\t{}\n", p.name, p.symbol)).collect()
}

/// The parameter called `name`.
///
/// # Panics
/// If there is none.
pub fn find<P>(table: &'static [Param<P>], name: &str) -> &'static Param<P> {
    table.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("no parameter `{name}` in the table"))
}

/// A parameter that violates its requirement.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// FMI variable name, e.g. `rho_inf[2]`.
    pub name: String,
    pub value: f64,
    /// What the value must satisfy.
    pub requirement: String,
}

impl ParamError {
    pub fn new(name: impl Into<String>, value: f64, requirement: impl Into<String>) -> Self {
        ParamError { name: name.into(), value, requirement: requirement.into() }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is invalid: it must be {}", self.name, self.value, self.requirement)
    }
}

impl std::error::Error for ParamError {}

/// A field a parameter lives in, read and written component by component as
/// `f64` (Integer, Boolean and choices as whole numbers).
pub trait Value {
    fn get(&self, k: usize) -> f64;
    fn set(&mut self, k: usize, x: f64);
}

impl Value for f64 {
    fn get(&self, _: usize) -> f64 {
        *self
    }
    fn set(&mut self, _: usize, x: f64) {
        *self = x;
    }
}

impl Value for bool {
    fn get(&self, _: usize) -> f64 {
        f64::from(u8::from(*self))
    }
    fn set(&mut self, _: usize, x: f64) {
        *self = x != 0.0;
    }
}

impl Value for usize {
    fn get(&self, _: usize) -> f64 {
        *self as f64
    }
    fn set(&mut self, _: usize, x: f64) {
        *self = x as usize;
    }
}

impl Value for u32 {
    fn get(&self, _: usize) -> f64 {
        f64::from(*self)
    }
    fn set(&mut self, _: usize, x: f64) {
        *self = x as u32;
    }
}

impl Value for Vector3<f64> {
    fn get(&self, k: usize) -> f64 {
        self[k]
    }
    fn set(&mut self, k: usize, x: f64) {
        self[k] = x;
    }
}

impl Value for Vector2<f64> {
    fn get(&self, k: usize) -> f64 {
        self[k]
    }
    fn set(&mut self, k: usize, x: f64) {
        self[k] = x;
    }
}

impl<const N: usize> Value for [f64; N] {
    fn get(&self, k: usize) -> f64 {
        self[k]
    }
    fn set(&mut self, k: usize, x: f64) {
        self[k] = x;
    }
}

/// A fieldless enum as the [`Choice`] of the parameter `param`:
/// `choice!(Mode = "Mode" for "mode" { Gann: "gann", "description", ... })`
/// gives `Mode::CHOICE`, `Mode::ALL`, `index`, `from_index` and [`Value`]
/// (the variants in the order of their values 0, 1, ...).
#[macro_export]
macro_rules! choice {
    ($ty:ident = $name:literal for $param:literal { $($variant:ident: $item:literal, $doc:literal),+ $(,)? }) => {
        impl $ty {
            /// The variants in the order of their values.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];
            /// The FMI Enumeration type.
            pub const CHOICE: $crate::Choice = $crate::Choice { name: $name, items: &[$(($item, $doc)),+] };

            /// The value of the variant (its position).
            pub fn index(self) -> i64 {
                Self::ALL.iter().position(|&v| v == self).expect("every variant is listed") as i64
            }

            /// The variant of value `index`; the error names the parameter.
            pub fn from_index(index: i64) -> Result<$ty, $crate::ParamError> {
                usize::try_from(index).ok().and_then(|i| Self::ALL.get(i)).copied().ok_or_else(|| {
                    let items: Vec<String> =
                        Self::CHOICE.items.iter().enumerate().map(|(i, (n, _))| format!("{i} ({n})")).collect();
                    $crate::ParamError::new($param, index as f64, format!("one of {}", items.join(", ")))
                })
            }
        }

        impl $crate::Value for $ty {
            fn get(&self, _: usize) -> f64 {
                self.index() as f64
            }
            fn set(&mut self, _: usize, x: f64) {
                if let Some(&v) = Self::ALL.get(x as usize) {
                    *self = v;
                }
            }
        }
    };
}
