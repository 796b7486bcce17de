//! Builds the variable table of `GannController` (`src/builder.rs`) and
//! writes it as Rust statics to `$OUT_DIR/variables_table.rs`, which
//! `src/variables.rs` includes:
//!
//! * `pub static VARIABLES: [fmi2::Variable; N]`, value reference = index;
//! * `pub static LAYOUT: Layout`, its `parameters` a static array.
//!
//! Strings are written with `{:?}` (a Rust string literal) and numbers with
//! `{:?}` of `f64` (shortest representation that reads back to the same
//! bits); non-finite numbers are refused.

#[path = "src/layout.rs"]
#[allow(dead_code)]
mod layout;

#[path = "src/builder.rs"]
mod builder;

use builder::Var;
use layout::{ForceLayout, KinLayout, Layout};
use std::fmt::Write;

fn num(x: f64, what: &str) -> String {
    assert!(x.is_finite(), "{what} = {x} is not finite");
    format!("{x:?}")
}

fn opt(x: Option<f64>, what: &str) -> String {
    match x {
        Some(x) => format!("Some({})", num(x, what)),
        None => "None".into(),
    }
}

fn write_variable(out: &mut String, v: &Var) {
    let Var { name, ty, causality, start, unit, min, max, description } = v;
    writeln!(
        out,
        "    fmi2::Variable {{ name: {name:?}, ty: fmi2::VarType::{ty:?}, causality: fmi2::Causality::{causality:?}, \
         start: {}, unit: {unit:?}, min: {}, max: {}, description: {description:?} }},",
        num(*start, &format!("{name}: start")),
        opt(*min, &format!("{name}: min")),
        opt(*max, &format!("{name}: max")),
    )
    .unwrap();
}

fn kin_layout(k: &KinLayout) -> String {
    let KinLayout { base, heading_offset, link, grasp, grip_heading } = k;
    format!(
        "crate::layout::KinLayout {{ base: {base}, heading_offset: {heading_offset}, link: {link:?}, grasp: {grasp}, \
         grip_heading: {grip_heading} }}"
    )
}

fn force_layout(f: &ForceLayout) -> String {
    let ForceLayout { wrench, correction, feedback, kp, ki, limit, tracking, offset_time } = f;
    format!(
        "crate::layout::ForceLayout {{ wrench: {wrench:?}, correction: {correction}, feedback: {feedback}, kp: {kp}, \
         ki: {ki}, limit: {limit}, tracking: {tracking}, offset_time: {offset_time} }}"
    )
}

/// `Layout { ... }` with `parameters`; the destructuring is exhaustive, so a
/// new field of `Layout` must be written here too.
fn write_layout(out: &mut String, l: &Layout, parameters: &[usize]) {
    let Layout {
        q, qd, xd, xd_dot, xd_ddot, tau, e, bound_lower, bound_upper, xi, xhat, switch_weight, weight_norm,
        outside_funnel, saturated, outside_nn_domain, near_singular, mode, k1, k2, rho0, rho_inf, a, beta1, beta2,
        k_a, theta, gamma, varpi, fd, nn_centres, nn_q_min, nn_q_max, nn_v_max, nn_width_scale, d1_scale, d2_scale,
        omega, c0, c1, c2, tau_max, xi_max, kin, force, parameters: _,
    } = l;
    macro_rules! fields {
        ($($f:ident),* $(,)?) => {
            $( writeln!(out, "    {}: {:?},", stringify!($f), $f).unwrap(); )*
        };
    }
    out.push_str("pub static LAYOUT: crate::layout::Layout = crate::layout::Layout {\n");
    fields!(
        q, qd, xd, xd_dot, xd_ddot, tau, e, bound_lower, bound_upper, xi, xhat, switch_weight, weight_norm,
        outside_funnel, saturated, outside_nn_domain, near_singular, mode, k1, k2, rho0, rho_inf, a, beta1, beta2,
        k_a, theta, gamma, varpi, fd, nn_centres, nn_q_min, nn_q_max, nn_v_max, nn_width_scale, d1_scale, d2_scale,
        omega, c0, c1, c2, tau_max, xi_max,
    );
    writeln!(out, "    kin: [{}, {}],", kin_layout(&kin[0]), kin_layout(&kin[1])).unwrap();
    writeln!(out, "    force: {},", force_layout(force)).unwrap();
    writeln!(out, "    parameters: &PARAMETERS,\n}};").unwrap();
    writeln!(out, "\n/// All parameter value references, in table order.").unwrap();
    writeln!(out, "pub static PARAMETERS: [usize; {}] = {parameters:?};", parameters.len()).unwrap();
}

fn main() {
    for file in ["build.rs", "src/builder.rs", "src/layout.rs"] {
        println!("cargo:rerun-if-changed={file}");
    }
    let table = builder::build();
    let mut out = String::from("// Written by fmu/gann_controller/build.rs from src/builder.rs: do not edit.\n\n");
    writeln!(out, "/// The variables, value reference = index.").unwrap();
    // Exact start values such as π/4 print as digits, which clippy would flag.
    out.push_str("#[allow(clippy::approx_constant)]\n");
    writeln!(out, "pub static VARIABLES: [fmi2::Variable; {}] = [", table.vars.len()).unwrap();
    for v in &table.vars {
        write_variable(&mut out, v);
    }
    out.push_str("];\n\n/// Where each group lives in the value buffer.\n");
    write_layout(&mut out, &table.layout, &table.parameters);
    let path = std::path::Path::new(&std::env::var_os("OUT_DIR").expect("OUT_DIR")).join("variables_table.rs");
    std::fs::write(&path, out).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}
