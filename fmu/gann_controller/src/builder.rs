//! The builder of the variable table of `GannController` (names:
//! docs/variables.md): the one source of its variables, their order (value
//! reference = index), names, descriptions, units, ranges and start values,
//! and of the value references of every group ([`Layout`]).
//!
//! It runs at build time: `build.rs` includes this file, calls [`build`] and
//! writes the result as the statics `VARIABLES` and `LAYOUT` that the crate
//! includes (`variables.rs`), so the library holds no heap data in a static
//! and a load / unload of it leaks nothing. The start values are derived,
//! not re-typed: the controller defaults from [`Params::default`], the
//! kinematic parameters from its arms (`kinematics::baxter_left` /
//! `baxter_right`). The crate's unit tests also include this file, to check
//! that the statics equal a fresh build.

use crate::layout::{KinLayout, Layout};
use fmi2::{Causality, VarType};
use gann::{range, Params};
use std::ops::RangeInclusive;
use kinematics::PlanarArm;

/// One variable, as `fmi2::Variable` with owned strings.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub ty: VarType,
    pub causality: Causality,
    pub start: f64,
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
}

/// The result of [`build`].
pub struct Table {
    /// The variables, value reference = index.
    pub vars: Vec<Var>,
    /// The value references of every group; `parameters` is left empty (the
    /// build script writes [`Table::parameters`] there as a static array).
    pub layout: Layout,
    /// All parameter value references, in table order.
    pub parameters: Vec<usize>,
}

const POSE: [&str; 3] = ["x", "y", "theta"];
const JOINT: [&str; 3] = ["s0", "e1", "w1"];
const XY: [&str; 2] = ["x", "y"];
const LINK: [&str; 2] = ["along", "lateral"];
const ARM: [&str; 2] = ["left", "right"];
/// Paper index of each arm (`q_1`, `K_21`, ...).
const ARM_NO: [&str; 2] = ["1", "2"];
/// `(min, max)` of a variable.
type Bounds = (Option<f64>, Option<f64>);
const POS: Bounds = (Some(0.0), None);
const FREE: Bounds = (None, None);

/// The bounds of a declared parameter range.
fn declared(r: &RangeInclusive<f64>) -> Bounds {
    (Some(*r.start()), Some(*r.end()))
}

struct Builder {
    vars: Vec<Var>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn scalar(&mut self, name: String, ty: VarType, causality: Causality, start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>, description: String) -> usize {
        self.vars.push(Var { name, ty, causality, start, unit, min, max, description });
        self.vars.len() - 1
    }

    fn real(&mut self, name: &str, causality: Causality, start: f64, unit: &'static str, (min, max): Bounds, description: &str) -> usize {
        self.scalar(name.into(), VarType::Real, causality, start, unit, min, max, description.into())
    }

    /// `name[1..n]`; `description` has `{c}` replaced by the component label.
    #[allow(clippy::too_many_arguments)]
    fn vector(&mut self, name: &str, causality: Causality, start: &[f64], units: &[&'static str], labels: &[&str], (min, max): Bounds, description: &str) -> usize {
        let first = self.vars.len();
        for k in 0..start.len() {
            let unit = units[k.min(units.len() - 1)];
            let d = description.replace("{c}", labels[k]);
            self.scalar(format!("{name}[{}]", k + 1), VarType::Real, causality, start[k], unit, min, max, d);
        }
        first
    }

    fn boolean(&mut self, name: &str, causality: Causality, description: &str) -> usize {
        self.scalar(name.into(), VarType::Boolean, causality, 0.0, "", None, None, description.into())
    }

    fn integer(&mut self, name: &str, start: f64, min: f64, max: f64, description: &str) -> usize {
        self.scalar(name.into(), VarType::Integer, Causality::Parameter, start, "", Some(min), Some(max), description.into())
    }
}

/// The variable table (value reference = index) and its layout.
pub fn build() -> Table {
    use Causality::{Input, Output, Parameter};
    let d = Params::default();
    let mut b = Builder { vars: Vec::new() };
    let zeros = [0.0; 3];
    let pose_units: &[&'static str] = &["m", "m", "rad"];

    // ---------------------------------------------------------------- inputs
    let mut q = [0; 2];
    let mut qd = [0; 2];
    for i in 0..2 {
        let (arm, n) = (ARM[i], ARM_NO[i]);
        q[i] = b.vector(&format!("{arm}.q"), Input, &zeros, &["rad"], &JOINT, FREE,
            &format!("Measured angle of the {arm} {{c}}, a component of q_{n} (arm {n} of the paper), sampled at the communication point"));
        qd[i] = b.vector(&format!("{arm}.qd"), Input, &zeros, &["rad/s"], &JOINT, FREE,
            &format!("Measured velocity of the {arm} {{c}}, a component of dq_{n}/dt, sampled at the communication point"));
    }
    let xd = b.vector("xd", Input, &zeros, pose_units, &POSE, FREE, "Desired object pose x_d, eq. (45), {c}");
    let xd_dot = b.vector("xd_dot", Input, &zeros, &["m/s", "m/s", "rad/s"], &POSE, FREE,
        "Desired object velocity dx_d/dt (analytic), {c}");
    let xd_ddot = b.vector("xd_ddot", Input, &zeros, &["m/s2", "m/s2", "rad/s2"], &POSE, FREE,
        "Desired object acceleration d2x_d/dt2 (analytic), {c}");

    // ---------------------------------------------------------------- outputs
    let mut tau = [0; 2];
    for i in 0..2 {
        let (arm, n) = (ARM[i], ARM_NO[i]);
        tau[i] = b.vector(&format!("{arm}.tau"), Output, &zeros, &["N.m"], &JOINT, FREE, &format!(
            "Joint torque tau_{n} of the control law eq. (32), {arm} {{c}}, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)"));
    }
    let e = b.vector("e", Output, &zeros, pose_units, &POSE, FREE, "Tracking error e = xhat - x_d, eq. (8), {c}");
    let bound_lower = b.vector("bound_lower", Output, &zeros, pose_units, &POSE, FREE,
        "Lower funnel bound phi_a = -beta1 phi, eq. (9), {c}");
    let bound_upper = b.vector("bound_upper", Output, &zeros, pose_units, &POSE, FREE,
        "Upper funnel bound phi_b = beta2 phi, eq. (9), {c}");
    let xi = b.vector("xi", Output, &zeros, &[""], &POSE, POS,
        "Transformed error xi, eqs. (10)-(11), {c}: e/phi_b if e >= 0 else e/phi_a; >= 1 outside the funnel (reported unclamped)");
    let xhat = b.vector("xhat", Output, &zeros, pose_units, &POSE, FREE,
        "Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), {c}");
    let mut switch_weight = [0; 2];
    let mut weight_norm = [0; 2];
    for i in 0..2 {
        let (arm, n) = (ARM[i], ARM_NO[i]);
        switch_weight[i] = b.scalar(format!("{arm}.switch_weight"), VarType::Real, Output, 0.0, "", Some(0.0), Some(1.0), format!(
            "Switching weight M_{n} of eq. (30) (Q_{n} = M_{n} I): 1 inside the NN region, 0 outside, {arm} arm"));
        weight_norm[i] = b.vector(&format!("{arm}.weight_norm"), Output, &zeros, &[""], &JOINT, POS, &format!(
            "Norm of the NN weight column ||W_{n},j|| of eq. (34) for joint {{c}} of the {arm} arm, after the step's update"));
    }
    let outside_funnel = b.boolean("outside_funnel", Output,
        "Some xi_k >= 1: the error is outside the funnel (P of eq. (15) uses xi clamped to xi_max; one warning per exit)");
    let mut saturated = [0; 2];
    let mut outside_nn_domain = [0; 2];
    let mut near_singular = [0; 2];
    for i in 0..2 {
        let (arm, n) = (ARM[i], ARM_NO[i]);
        saturated[i] = b.boolean(&format!("{arm}.saturated"), Output,
            &format!("Some torque of the {arm} arm exceeded tau_max and was clipped"));
        outside_nn_domain[i] = b.boolean(&format!("{arm}.outside_nn_domain"), Output, &format!(
            "M_{n} < 1: Z_{n} = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part"));
        near_singular[i] = b.boolean(&format!("{arm}.near_singular"), Output, &format!(
            "J_{n} is ill conditioned: J_{n}^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse"));
    }

    // ---------------------------------------------------------------- parameters
    let p0 = b.vars.len();
    let mode = b.integer("mode", d.mode.index() as f64, 0.0, 2.0,
        "Controller: 0 = GANN eqs. (32)-(34); 1 = u1 (no NN, no robust term, no adaptation); 2 = u2 (u1 and P = 0, sigma = 0); paper Fig. 7");
    let k1 = b.vector("K1", Parameter, d.k1.as_slice(), &["1/s"], &POSE, declared(&range::K1), "K_1 diagonal, eq. (19), {c}");
    let mut k2 = [0; 2];
    for i in 0..2 {
        k2[i] = b.vector(&format!("{}.K2", ARM[i]), Parameter, d.arms[i].k2.as_slice(), &["N.m.s/rad"], &JOINT, declared(&range::K2),
            &format!("K_2{} diagonal, eq. (32), {} {{c}}", ARM_NO[i], ARM[i]));
    }
    let f = &d.funnel;
    let rho0 = b.vector("rho0", Parameter, f.rho0.as_slice(), pose_units, &POSE, declared(&range::RHO0),
        "rho_0 of the performance function phi, eq. (9), {c}");
    let rho_inf = b.vector("rho_inf", Parameter, f.rho_inf.as_slice(), pose_units, &POSE, declared(&range::RHO_INF),
        "rho_inf of eq. (9), {c} (0 < rho_inf < rho0)");
    let a = b.vector("a", Parameter, f.a.as_slice(), &["1/s"], &POSE, declared(&range::A), "Convergence rate a of eq. (9), {c}");
    let beta1 = b.vector("beta1", Parameter, f.beta1.as_slice(), &[""], &POSE, declared(&range::BETA), "beta_1 of phi_a = -beta_1 phi, eq. (9), {c}");
    let beta2 = b.vector("beta2", Parameter, f.beta2.as_slice(), &[""], &POSE, declared(&range::BETA), "beta_2 of phi_b = beta_2 phi, eq. (9), {c}");
    let k_a = b.real("k_a", Parameter, d.k_a, "1/s2", declared(&range::K_A), "k_a of sigma_k = sqrt((dphi_a/phi_a)^2 + (dphi_b/phi_b)^2 + k_a), eq. (19)");
    let mut theta = [0; 2];
    let mut gamma = [0; 2];
    for i in 0..2 {
        let (arm, n) = (ARM[i], ARM_NO[i]);
        theta[i] = b.real(&format!("{arm}.Theta"), Parameter, d.arms[i].theta, "", declared(&range::THETA),
            &format!("Adaptation gain Theta_{n} (Theta_{n} = diag(Theta), scalar) of eq. (34), {arm} arm"));
        gamma[i] = b.real(&format!("{arm}.gamma"), Parameter, d.arms[i].gamma, "", declared(&range::GAMMA),
            &format!("Leakage gamma_{n} of the adaptation law eq. (34), {arm} arm"));
    }
    let varpi = b.real("varpi", Parameter, d.varpi, "", declared(&range::VARPI), "varpi of the robust term Phi^b = f^U tanh(f^U z / varpi), eq. (33)");
    let mut fd = [0; 2];
    for i in 0..2 {
        fd[i] = b.vector(&format!("{}.fd", ARM[i]), Parameter, d.arms[i].fd.as_slice(), &["N", "N", "N.m"], &POSE, declared(&range::FD),
            &format!("Desired internal force f_d{} of eq. (32), {{c}} (object coordinates)", ARM_NO[i]));
    }
    let nn = &d.nn;
    let nn_centres = b.integer("nn.centres", nn.centres as f64, 2.0, 4.0,
        "RBF centres per input dimension, eqs. (23)-(24): n^6 + n^9 nodes per arm (20412 for n = 3)");
    let nn_q_min = b.vector("nn.q_min", Parameter, nn.q_min.as_slice(), &["rad"], &JOINT, declared(&range::NN_Q),
        "Lower end of the NN range (first centre) of the joint angle {c}, both arms");
    let nn_q_max = b.vector("nn.q_max", Parameter, nn.q_max.as_slice(), &["rad"], &JOINT, declared(&range::NN_Q),
        "Upper end of the NN range (last centre) of the joint angle {c}, both arms");
    let nn_v_max = b.real("nn.v_max", Parameter, nn.v_max, "rad/s", declared(&range::NN_V_MAX),
        "NN range [-v_max, v_max] of every velocity-like input (dq/dt, alpha, dalpha/dt)");
    let nn_width_scale = b.real("nn.width_scale", Parameter, nn.width_scale, "", declared(&range::NN_WIDTH_SCALE),
        "Gaussian width vartheta of eq. (24) = centre spacing x width_scale");
    let s = &d.switch;
    let d1_scale = b.real("switch.d1_scale", Parameter, s.d1_scale, "", declared(&range::SWITCH_SCALE),
        "d_1 of eq. (31) = d1_scale x half-width of each input's NN range (< d2_scale)");
    let d2_scale = b.real("switch.d2_scale", Parameter, s.d2_scale, "", declared(&range::SWITCH_SCALE),
        "d_2 of eq. (31) = d2_scale x half-width of each input's NN range");
    let omega = b.real("switch.omega", Parameter, s.omega, "", declared(&range::SWITCH_OMEGA), "omega of eq. (31) (>= 1)");
    let r = &d.robust;
    let bound = "of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}";
    let c0 = b.vector("fU.c0", Parameter, r.c0.as_slice(), &["N.m"], &JOINT, declared(&range::C0), &format!("c0 (> 0) {bound}"));
    let c1 = b.vector("fU.c1", Parameter, r.c1.as_slice(), &[""], &JOINT, declared(&range::C12), &format!("c1 (>= 0, N.m.s/rad) {bound}"));
    let c2 = b.vector("fU.c2", Parameter, r.c2.as_slice(), &[""], &JOINT, declared(&range::C12), &format!("c2 (>= 0, N.m.s2/rad2) {bound}"));
    let tau_max = b.vector("tau_max", Parameter, d.tau_max.as_slice(), &["N.m"], &JOINT, declared(&range::TAU_MAX),
        "Joint torque limit of {c} (both arms): the torque of eq. (32) is saturated to +-tau_max");
    let (xi_min, xi_top) = declared(&range::XI_MAX);
    let xi_max = b.scalar("xi_max".into(), VarType::Real, Parameter, d.xi_max, "", xi_min, xi_top,
        "Largest xi used in eq. (15) (0 < xi_max < 1): outside the funnel xi is clamped to it".into());
    let mut kin = [KinLayout { base: 0, heading_offset: 0, link: [0; 3], grasp: 0, grip_heading: 0 }; 2];
    for i in 0..2 {
        let (arm, k): (&str, &PlanarArm) = (ARM[i], &d.arms[i].kinematics);
        let p = format!("kin.{arm}");
        kin[i].base = b.vector(&format!("{p}.base"), Parameter, k.base.as_slice(), &["m"], &XY, declared(&range::KIN_LENGTH),
            &format!("Position of the {arm} s0 axis in the base frame, {{c}} (controller's kinematics p_{}(q), eq. (1))", ARM_NO[i]));
        kin[i].heading_offset = b.real(&format!("{p}.heading_offset"), Parameter, k.heading_offset, "rad", declared(&range::KIN_ANGLE),
            &format!("Heading psi_0 of the {arm} link 1 at s0 = 0"));
        for l in 0..3 {
            let next = ["e1 axis", "w1 axis", "grasp point"][l];
            kin[i].link[l] = b.vector(&format!("{p}.link{}", l + 1), Parameter, k.links[l].vector.as_slice(), &["m"], &LINK, declared(&range::KIN_LENGTH),
                &format!("{arm} link {} vector to the {next} in the link's frame, {{c}}", l + 1));
        }
        kin[i].grasp = b.vector(&format!("{p}.grasp"), Parameter, k.grasp_point.as_slice(), &["m"], &XY, declared(&range::KIN_GRASP),
            &format!("{arm} grasp point in the object frame, {{c}}"));
        kin[i].grip_heading = b.real(&format!("{p}.grip_heading"), Parameter, k.grip_heading, "rad", declared(&range::KIN_ANGLE),
            &format!("{arm} gripper heading minus object heading"));
    }
    let parameters: Vec<usize> = (p0..b.vars.len()).collect();
    let layout = Layout {
        q,
        qd,
        xd,
        xd_dot,
        xd_ddot,
        tau,
        e,
        bound_lower,
        bound_upper,
        xi,
        xhat,
        switch_weight,
        weight_norm,
        outside_funnel,
        saturated,
        outside_nn_domain,
        near_singular,
        mode,
        k1,
        k2,
        rho0,
        rho_inf,
        a,
        beta1,
        beta2,
        k_a,
        theta,
        gamma,
        varpi,
        fd,
        nn_centres,
        nn_q_min,
        nn_q_max,
        nn_v_max,
        nn_width_scale,
        d1_scale,
        d2_scale,
        omega,
        c0,
        c1,
        c2,
        tau_max,
        xi_max,
        kin,
        parameters: &[], // see `Table::parameters`
    };
    Table { vars: b.vars, layout, parameters }
}
