//! The declaration of `GannController`'s variables (names:
//! docs/variables.md): the one source of its value references, of the
//! layer's get/set tables and of its FMI 2.0 and FMI 3.0 model descriptions
//! (see `fmi2::Variable`). Start values are derived, not re-typed: the
//! controller defaults from [`Params::default`], the kinematic parameters
//! from its arms (`kinematics::baxter_left` / `baxter_right`), the torque
//! limits from `kinematics::BAXTER_TORQUE_LIMIT` (as the plant's); every
//! parameter's min/max from `gann::range`, the ranges `Params::validate`
//! checks (docs/reliability.md). Add a
//! variable here (one line) and read or write it in `lib.rs` with [`fmi2::vr!`].

use fmi2::{input, output, param, variable, Causality, VarType, Variable, JOINTS, POSE};
use gann::{range, Params};
use kinematics::BAXTER_TORQUE_LIMIT;

/// `[left, right]` value references of `<arm>.<what>` ([`fmi2::vr!`]).
#[macro_export]
macro_rules! arms {
    ($what:literal) => {
        [fmi2::vr!($crate::VARIABLES, concat!("left.", $what)), fmi2::vr!($crate::VARIABLES, concat!("right.", $what))]
    };
}

fn d() -> Params {
    Params::default()
}

const XY: [&str; 2] = ["x", "y"];
const LINK: [&str; 2] = ["along", "lateral"];
const PU: &[&str] = &["m", "m", "rad"];
const FORCE: [&str; 3] = ["x", "y", "moment"];

/// A Boolean output.
const fn flag(name: &'static str, description: &'static str) -> Variable {
    variable(name, VarType::Boolean, Causality::Output, 1, &[], description)
}

/// An Integer parameter.
const fn integer(name: &'static str, start: fn(usize) -> f64, description: &'static str) -> Variable {
    variable(name, VarType::Integer, Causality::Parameter, 1, &[], description).start(start)
}

/// The variables of `GannController`, in value-reference order.
pub const VARIABLES: &[Variable] = &[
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
    // Parameters
    integer("mode", |_| d().mode.index() as f64, "Controller: 0 = GANN eqs. (32)-(34); 1 = u1 (no NN, no robust term, no adaptation); 2 = u2 (u1 and P = 0, sigma = 0); paper Fig. 7").min(0.0).max(2.0),
    param("K1", 3, &["1/s"], |k| d().k1[k], "K_1 diagonal, eq. (19), {c}").labels(&POSE).range(&range::K1),
    param("left.K2", 3, &["N.m.s/rad"], |k| d().arms[0].k2[k], "K_21 diagonal, eq. (32), left {c}").labels(&JOINTS).range(&range::K2),
    param("right.K2", 3, &["N.m.s/rad"], |k| d().arms[1].k2[k], "K_22 diagonal, eq. (32), right {c}").labels(&JOINTS).range(&range::K2),
    param("rho0", 3, PU, |k| d().funnel.rho0[k], "rho_0 of the performance function phi, eq. (9), {c} (m, m, rad)").labels(&POSE).range(&range::RHO0),
    param("rho_inf", 3, PU, |k| d().funnel.rho_inf[k], "rho_inf of eq. (9), {c} (0 < rho_inf < rho0; m, m, rad)").labels(&POSE).range(&range::RHO_INF),
    param("a", 3, &["1/s"], |k| d().funnel.a[k], "Convergence rate a of eq. (9), {c}").labels(&POSE).range(&range::A),
    param("beta1", 3, &[], |k| d().funnel.beta1[k], "beta_1 of phi_a = -beta_1 phi, eq. (9), {c}").labels(&POSE).range(&range::BETA),
    param("beta2", 3, &[], |k| d().funnel.beta2[k], "beta_2 of phi_b = beta_2 phi, eq. (9), {c}").labels(&POSE).range(&range::BETA),
    param("k_a", 1, &["1/s2"], |_| d().k_a, "k_a of sigma_k = sqrt((dphi_a/phi_a)^2 + (dphi_b/phi_b)^2 + k_a), eq. (19)").range(&range::K_A),
    param("left.Theta", 1, &[], |_| d().arms[0].theta, "Adaptation gain Theta_1 (Theta_1 = diag(Theta), scalar) of eq. (34), left arm").range(&range::THETA),
    param("left.gamma", 1, &[], |_| d().arms[0].gamma, "Leakage gamma_1 of the adaptation law eq. (34), left arm").range(&range::GAMMA),
    param("right.Theta", 1, &[], |_| d().arms[1].theta, "Adaptation gain Theta_2 (Theta_2 = diag(Theta), scalar) of eq. (34), right arm").range(&range::THETA),
    param("right.gamma", 1, &[], |_| d().arms[1].gamma, "Leakage gamma_2 of the adaptation law eq. (34), right arm").range(&range::GAMMA),
    param("varpi", 1, &["N.m.rad/s"], |_| d().varpi, "varpi of the robust term Phi^b = f^U tanh(f^U z / varpi), eq. (33)").range(&range::VARPI),
    param("left.fd", 3, &["N", "N", "N.m"], |k| d().arms[0].fd[k], "Desired internal force f_d1 of eq. (32), {c} (object coordinates; N, N, N.m)").labels(&POSE).range(&range::FD),
    param("right.fd", 3, &["N", "N", "N.m"], |k| d().arms[1].fd[k], "Desired internal force f_d2 of eq. (32), {c} (object coordinates; N, N, N.m)").labels(&POSE).range(&range::FD),
    integer("nn.centres", |_| d().nn.centres as f64, "RBF centres per input dimension, eqs. (23)-(24): n^6 + n^9 nodes per arm (20412 for n = 3)").min(2.0).max(4.0),
    param("nn.q_min", 3, &["rad"], |k| d().nn.q_min[k], "Lower end of the NN range (first centre) of the joint angle {c}, both arms").labels(&JOINTS).range(&range::NN_Q),
    param("nn.q_max", 3, &["rad"], |k| d().nn.q_max[k], "Upper end of the NN range (last centre) of the joint angle {c}, both arms").labels(&JOINTS).range(&range::NN_Q),
    param("nn.v_max", 1, &["rad/s"], |_| d().nn.v_max, "NN range [-v_max, v_max] of every velocity-like input (dq/dt, alpha, dalpha/dt)").range(&range::NN_V_MAX),
    param("nn.width_scale", 1, &[], |_| d().nn.width_scale, "Gaussian width vartheta of eq. (24) = centre spacing x width_scale").range(&range::NN_WIDTH_SCALE),
    param("switch.d1_scale", 1, &[], |_| d().switch.d1_scale, "d_1 of eq. (31) = d1_scale x half-width of each input's NN range (< d2_scale)").range(&range::SWITCH_SCALE),
    param("switch.d2_scale", 1, &[], |_| d().switch.d2_scale, "d_2 of eq. (31) = d2_scale x half-width of each input's NN range").range(&range::SWITCH_SCALE),
    param("switch.omega", 1, &[], |_| d().switch.omega, "omega of eq. (31) (>= 1)").range(&range::SWITCH_OMEGA),
    param("fU.c0", 3, &["N.m"], |k| d().robust.c0[k], "c0 (> 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}").labels(&JOINTS).range(&range::C0),
    param("fU.c1", 3, &["N.m.s2/rad"], |k| d().robust.c1[k], "c1 (>= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}").labels(&JOINTS).range(&range::C12),
    param("fU.c2", 3, &["N.m.s2/rad2"], |k| d().robust.c2[k], "c2 (>= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}").labels(&JOINTS).range(&range::C12),
    param("tau_max", 3, &["N.m"], |k| BAXTER_TORQUE_LIMIT[k], "Joint torque limit of {c} (both arms): the torque of eq. (32) is saturated to +-tau_max").labels(&JOINTS).range(&range::TAU_MAX),
    param("xi_max", 1, &[], |_| d().xi_max, "Largest xi used in eq. (15) (0 < xi_max < 1): outside the funnel xi is clamped to it").range(&range::XI_MAX),
    param("kin.left.base", 2, &["m"], |k| d().arms[0].kinematics.base[k], "Position of the left s0 axis in the base frame, {c} (controller's kinematics p_1(q), eq. (1))").labels(&XY).range(&range::KIN_LENGTH),
    param("kin.left.heading_offset", 1, &["rad"], |_| d().arms[0].kinematics.heading_offset, "Heading psi_0 of the left link 1 at s0 = 0").range(&range::KIN_ANGLE),
    param("kin.left.link1", 2, &["m"], |k| d().arms[0].kinematics.links[0].vector[k], "left link 1 vector to the e1 axis in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.left.link2", 2, &["m"], |k| d().arms[0].kinematics.links[1].vector[k], "left link 2 vector to the w1 axis in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.left.link3", 2, &["m"], |k| d().arms[0].kinematics.links[2].vector[k], "left link 3 vector to the grasp point in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.left.grasp", 2, &["m"], |k| d().arms[0].kinematics.grasp_point[k], "left grasp point in the object frame, {c}").labels(&XY).range(&range::KIN_GRASP),
    param("kin.left.grip_heading", 1, &["rad"], |_| d().arms[0].kinematics.grip_heading, "left gripper heading minus object heading").range(&range::KIN_ANGLE),
    param("kin.right.base", 2, &["m"], |k| d().arms[1].kinematics.base[k], "Position of the right s0 axis in the base frame, {c} (controller's kinematics p_2(q), eq. (1))").labels(&XY).range(&range::KIN_LENGTH),
    param("kin.right.heading_offset", 1, &["rad"], |_| d().arms[1].kinematics.heading_offset, "Heading psi_0 of the right link 1 at s0 = 0").range(&range::KIN_ANGLE),
    param("kin.right.link1", 2, &["m"], |k| d().arms[1].kinematics.links[0].vector[k], "right link 1 vector to the e1 axis in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.right.link2", 2, &["m"], |k| d().arms[1].kinematics.links[1].vector[k], "right link 2 vector to the w1 axis in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.right.link3", 2, &["m"], |k| d().arms[1].kinematics.links[2].vector[k], "right link 3 vector to the grasp point in the link's frame, {c}").labels(&LINK).range(&range::KIN_LENGTH),
    param("kin.right.grasp", 2, &["m"], |k| d().arms[1].kinematics.grasp_point[k], "right grasp point in the object frame, {c}").labels(&XY).range(&range::KIN_GRASP),
    param("kin.right.grip_heading", 1, &["rad"], |_| d().arms[1].kinematics.grip_heading, "right gripper heading minus object heading").range(&range::KIN_ANGLE),
    // Robustness additions (docs/robustness.md): measured pose, saturation-aware funnel, profiles
    input("object.x", 1, &["m"], "Measured object position x (connect the plant's object.x); used when pose.source is 1"),
    input("object.y", 1, &["m"], "Measured object position y (connect the plant's object.y); used when pose.source is 1"),
    input("object.theta", 1, &["rad"], "Measured object heading theta (connect the plant's object.theta); used when pose.source is 1"),
    output("funnel.relaxation", 3, PU, "Widening r of the funnel half-width over eq. (9), {c}: the bounds are -beta1 (phi + r), beta2 (phi + r); r > 0 after torques saturated (profile 0; 0 in profile 1)").labels(&POSE).min(0.0),
    flag("funnel.relaxing", "A torque saturated at this step, so the funnel clock stands still over it (profile 0; never in profile 1)"),
    integer("profile", |_| d().profile.index() as f64, "Control law: 0 = sampled-data law (robust-term slope limited by the step, saturation-aware funnel; docs/robustness.md); 1 = the paper's law eqs. (32)-(34) exactly").min(0.0).max(1.0),
    integer("pose.source", |_| d().pose_source.index() as f64, "Object pose: 0 = rigid-grasp kinematics eq. (1); 1 = measured (inputs object.x, object.y, object.theta): e, xi, outside_funnel report x_m - x_d; in profile 0 the law runs on the kinematics plus the low-passed gap to the measurement with the relative-motion term of the two grippers (docs/model.md section 8)").min(0.0).max(1.0),
    param("pose.fusion_time", 1, &["s"], |_| d().fusion_time, "Time constant T_f of the low-pass filter of the gap between measured and kinematic pose (pose.source = 1, profile 0)").range(&range::FUSION_TIME),
    param("sampled.slope_margin", 1, &[], |_| d().sampled.slope_margin, "g in (0, 1]: in profile 0 the slope of the robust term of eq. (33) on joint j is at most g m_jj(q) / h").range(&range::SLOPE_MARGIN),
    param("sampled.barrier_step", 1, &["s"], |_| d().sampled.barrier_step, "h_P: in profile 0 the transient control P of eq. (15) acts with the weight min(1, (h_P / h)^2) at step h (docs/robustness.md)").range(&range::STEP_SCALE),
    param("sampled.adot_scale", 1, &[], |_| d().sampled.adot_scale, "In profile 0 the network's alpha-dot inputs and their switching band (31) span adot_scale * nn.v_max (1: the paper's nn.v_max)").range(&range::ADOT_SCALE),
    // Internal-force loop and per-arm tracking (docs/internal_force.md)
    input("left.f", 3, &["N", "N", "N.m"], "Measured grasp wrench of the left arm, {c} (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant's internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)").labels(&FORCE),
    input("right.f", 3, &["N", "N", "N.m"], "Measured grasp wrench of the right arm, {c} (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant's internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)").labels(&FORCE),
    output("force.correction", 3, &["N", "N", "N.m"], "Internal-force loop correction u, {c}: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)").labels(&FORCE),
    variable("force.feedback", VarType::Boolean, Causality::Parameter, 1, &[], "Internal-force loop on (profile 0; ignored in profile 1): PI law on f~ = (left.f - right.f)/2 - (f_d1 - f_d2)/2, applied in the null space of the grasp map (docs/internal_force.md)").start(|_| if d().force.feedback { 1.0 } else { 0.0 }),
    param("force.kp", 3, &[], |k| d().force.kp[k], "Proportional gain K_F,P of the internal-force loop, {c} (N/N, >= 0)").labels(&FORCE).range(&range::FORCE_KP),
    param("force.ki", 3, &["1/s"], |k| d().force.ki[k], "Integral gain K_F,I of the internal-force loop, {c} (>= 0)").labels(&FORCE).range(&range::FORCE_KI),
    param("force.limit", 3, &["N", "N", "N.m"], |k| d().force.limit[k], "Bound L of the integrator and of the correction u of the internal-force loop, {c} (> 0)").labels(&FORCE).range(&range::FORCE_LIMIT),
    param("force.kp_step", 1, &["s"], |_| d().force.kp_step, "h_FP: in profile 0 at step h the internal-force loop's proportional gain acts scaled by min(1, sqrt(h_FP / h)) (docs/robustness.md)").range(&range::STEP_SCALE),
    param("force.ki_step", 1, &["s"], |_| d().force.ki_step, "h_FI: in profile 0 at step h the internal-force loop's integral gain acts scaled by min(1, h_FI / h) (docs/robustness.md)").range(&range::STEP_SCALE),
    flag("force.active", "The internal-force loop runs on a measurement: force.feedback is true, profile is 0 and left.f, right.f are not all at their start value 0"),
    integer("tracking", |_| d().tracking.index() as f64, "Tracking error of each arm: 0 = shared e = xhat - x_d (paper); 1 = per arm e_i = p_i(q_i) - x_d -+ delta_0/2 (docs/internal_force.md)").min(0.0).max(1.0),
    param("tracking.offset_time", 1, &["s"], |_| d().offset_time, "Time constant T_delta of the internal offset delta_0 (low-pass of p_1 - p_2) removed from the per-arm errors; 0 = none (tracking = 1 only)").range(&range::OFFSET_TIME),
    // Execution (docs/performance.md §5)
    integer("threads", |_| d().threads as f64, "Cores the two arms' network passes run on: 1 = one after the other; 2 = the right arm's on a persistent worker thread of this instance (bit-identical results; for a single run on an otherwise idle core, not for sweeps that fill the cores)").min(1.0).max(2.0),
];
