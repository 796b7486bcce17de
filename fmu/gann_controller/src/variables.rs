//! The declaration of `GannController`'s variables (names:
//! docs/variables.md): the one source of its value references, of the
//! layer's get/set tables and of its FMI 2.0 and FMI 3.0 model descriptions
//! (see `fmi_layer::Variable`). The inputs and outputs are declared here; the
//! parameters are the table [`gann::PARAMS`] (name, size, unit, range,
//! description, default from [`gann::Params::default`]), declared after
//! them. Add an input or output here (one line) and a parameter to the table,
//! and read or write it in `lib.rs` with [`fmi_layer::vr!`].

use fmi_layer::{input, output, variable, Causality, VarType, Variable};
use gann::PARAMS;
use project::{JOINTS, POSE};

/// `[left, right]` value references of `<arm>.<what>` ([`fmi_layer::vr!`]).
#[macro_export]
macro_rules! arms {
    ($what:literal) => {
        [
            fmi_layer::vr!($crate::VARIABLES, concat!("left.", $what)),
            fmi_layer::vr!($crate::VARIABLES, concat!("right.", $what)),
        ]
    };
}

const PU: &[&str] = &["m", "m", "rad"];
const FORCE: [&str; 3] = ["x", "y", "moment"];

/// A Boolean output.
const fn flag(name: &'static str, description: &'static str) -> Variable {
    variable(name, VarType::Boolean, Causality::Output, 1, &[], description)
}

/// The inputs and outputs of `GannController`.
const IO: &[Variable] = &[
    // Inputs
    input("left.q", 3, &["rad"], "Measured angle of the left {c}, a component of q_1 (arm 1 of the paper), sampled at the communication point").labels(&JOINTS),
    input("left.qd", 3, &["rad/s"], "Measured velocity of the left {c}, a component of dq_1/dt, sampled at the communication point").labels(&JOINTS),
    input("right.q", 3, &["rad"], "Measured angle of the right {c}, a component of q_2 (arm 2 of the paper), sampled at the communication point").labels(&JOINTS),
    input("right.qd", 3, &["rad/s"], "Measured velocity of the right {c}, a component of dq_2/dt, sampled at the communication point").labels(&JOINTS),
    input("xd", 3, PU, "Desired object pose x_d, eq. (45), {c} (m, m, rad)").labels(&POSE),
    input("xd_dot", 3, &["m/s", "m/s", "rad/s"], "Desired object velocity dx_d/dt (analytic), {c} (m/s, m/s, rad/s)").labels(&POSE),
    input("xd_ddot", 3, &["m/s2", "m/s2", "rad/s2"], "Desired object acceleration d2x_d/dt2 (analytic), {c} (m/s2, m/s2, rad/s2)").labels(&POSE),
    // Outputs
    output("left.tau", 3, &["N.m"], "Joint torque tau_1 of the control law eq. (32), left {c}, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)").labels(&JOINTS),
    output("right.tau", 3, &["N.m"], "Joint torque tau_2 of the control law eq. (32), right {c}, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)").labels(&JOINTS),
    output("e", 3, PU, "Tracking error e = xhat - x_d, eq. (8), {c} (m, m, rad)").labels(&POSE),
    output("bound_lower", 3, PU, "Lower funnel bound phi_a = -beta1 phi, eq. (9), {c} (m, m, rad)").labels(&POSE),
    output("bound_upper", 3, PU, "Upper funnel bound phi_b = beta2 phi, eq. (9), {c} (m, m, rad)").labels(&POSE),
    output("xi", 3, &[], "Transformed error xi, eqs. (10)-(11), {c}: e/phi_b if e >= 0 else e/phi_a; >= 1 outside the funnel (reported unclamped)").labels(&POSE).min(0.0),
    output("xhat", 3, PU, "Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), {c} (m, m, rad)").labels(&POSE),
    output("left.switch_weight", 1, &[], "Switching weight M_1 of eq. (30) (Q_1 = M_1 I): 1 inside the NN region, 0 outside, left arm").min(0.0).max(1.0),
    output("left.weight_norm", 3, &["N.m"], "Norm of the NN weight column ||W_1,j|| of eq. (34) for joint {c} of the left arm, after the step's update").labels(&JOINTS).min(0.0),
    output("right.switch_weight", 1, &[], "Switching weight M_2 of eq. (30) (Q_2 = M_2 I): 1 inside the NN region, 0 outside, right arm").min(0.0).max(1.0),
    output("right.weight_norm", 3, &["N.m"], "Norm of the NN weight column ||W_2,j|| of eq. (34) for joint {c} of the right arm, after the step's update").labels(&JOINTS).min(0.0),
    flag("outside_funnel", "Some xi_k >= 1: the error is outside the funnel (P of eq. (15) uses xi clamped to xi_max; one warning per exit)"),
    flag("left.saturated", "Some torque of the left arm exceeded tau_max and was clipped"),
    flag("left.outside_nn_domain", "M_1 < 1: Z_1 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part"),
    flag("left.near_singular", "J_1 is ill conditioned: J_1^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse"),
    flag("right.saturated", "Some torque of the right arm exceeded tau_max and was clipped"),
    flag("right.outside_nn_domain", "M_2 < 1: Z_2 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part"),
    flag("right.near_singular", "J_2 is ill conditioned: J_2^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse"),
    // Measured pose (docs/model.md §8) and the saturation-aware funnel (docs/robustness.md)
    input("object.x", 1, &["m"], "Measured object position x (connect the plant's object.x); used when pose.source is 1"),
    input("object.y", 1, &["m"], "Measured object position y (connect the plant's object.y); used when pose.source is 1"),
    input("object.theta", 1, &["rad"], "Measured object heading theta (connect the plant's object.theta); used when pose.source is 1"),
    output("funnel.relaxation", 3, PU, "Widening r of the funnel half-width over eq. (9), {c}: the bounds are -beta1 (phi + r), beta2 (phi + r); r > 0 after torques saturated (profile 0; 0 in profile 1)").labels(&POSE).min(0.0),
    flag("funnel.relaxing", "A torque saturated at this step, so the funnel clock stands still over it (profile 0; never in profile 1)"),
    // Internal-force loop and per-arm tracking (docs/internal_force.md)
    input("left.f", 3, &["N", "N", "N.m"], "Measured grasp wrench of the left arm, {c} (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant's internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)").labels(&FORCE),
    input("right.f", 3, &["N", "N", "N.m"], "Measured grasp wrench of the right arm, {c} (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant's internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)").labels(&FORCE),
    output("force.correction", 3, &["N", "N", "N.m"], "Internal-force loop correction u, {c}: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)").labels(&FORCE),
    flag("force.active", "The internal-force loop runs on a measurement: force.feedback is true, profile is 0 and left.f, right.f are not all at their start value 0"),
];

/// The variables of `GannController`, in value-reference order: the inputs
/// and outputs, then the parameters.
pub const VARIABLES: &[Variable] = &fmi_layer::params::declaration::<_, { IO.len() + PARAMS.len() }>(IO, PARAMS);
