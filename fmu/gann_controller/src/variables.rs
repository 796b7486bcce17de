//! The variable table of `GannController` (names: docs/variables.md), the
//! one source of the model description (value reference = index), and the
//! value references of every group ([`Layout`]).
//!
//! The table is built at build time by `src/builder.rs` (run by `build.rs`,
//! so the kinematic parameters' start values come from
//! [`kinematics::baxter_left`] / `baxter_right` and the controller defaults
//! from [`gann::Params::default`], not re-typed numbers) and included here as
//! plain statics: nothing is allocated at run time, so unloading the library
//! (`dlclose`) leaks nothing.

use crate::layout::Layout;
use fmi2::{Unit, Variable};

pub static UNITS: [Unit; 12] = [
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0 },
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1 },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0 },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1 },
    Unit { name: "m/s2", kg: 0, m: 1, s: -2, rad: 0 },
    Unit { name: "rad/s2", kg: 0, m: 0, s: -2, rad: 1 },
    Unit { name: "1/s", kg: 0, m: 0, s: -1, rad: 0 },
    Unit { name: "1/s2", kg: 0, m: 0, s: -2, rad: 0 },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0 },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1 },
    Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0 },
];

// `pub static VARIABLES: [fmi2::Variable; N]` and `pub static LAYOUT: Layout`,
// written by build.rs.
include!(concat!(env!("OUT_DIR"), "/variables_table.rs"));

/// The variables, value reference = index.
pub fn variables() -> &'static [Variable] {
    &VARIABLES
}

/// Where each group lives in the value buffer.
pub fn layout() -> &'static Layout {
    &LAYOUT
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builder;

    /// The statics written by build.rs are exactly a fresh build (strings,
    /// bit patterns of the numbers, layout).
    #[test]
    fn statics_equal_the_builder() {
        let t = builder::build();
        assert_eq!(t.vars.len(), VARIABLES.len());
        for (vr, (b, v)) in t.vars.iter().zip(&VARIABLES).enumerate() {
            let bits = |x: Option<f64>| x.map(f64::to_bits);
            assert!(
                b.name == v.name
                    && b.ty == v.ty
                    && b.causality == v.causality
                    && b.start.to_bits() == v.start.to_bits()
                    && b.unit == v.unit
                    && bits(b.min) == bits(v.min)
                    && bits(b.max) == bits(v.max)
                    && b.description == v.description,
                "variable {vr}: built {b:?}, static {v:?}"
            );
        }
        assert_eq!(LAYOUT.parameters, &t.parameters[..]);
        assert_eq!(Layout { parameters: &[], ..LAYOUT }, t.layout);
    }
}
