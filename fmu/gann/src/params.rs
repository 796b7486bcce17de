//! Controller parameters, their paper defaults (docs/model.md §5) and their
//! validation. Error messages name each parameter by its FMI variable name
//! (docs/variables.md), so the FMU can report them verbatim.

use crate::encoder::EncoderParams;
use crate::internal_force::{ForceLoopParams, Tracking};
use kinematics::{baxter_left, baxter_right, PlanarArm, BAXTER_TORQUE_LIMIT};
use nalgebra::Vector3;
pub use paramtable::ParamError;
use paramtable::{place, Param};
use std::f64::consts::TAU;

const POSE: [&str; 3] = ["x", "y", "theta"];
const JOINTS: [&str; 3] = ["s0", "e1", "w1"];
const XY: [&str; 2] = ["x", "y"];
const LINK: [&str; 2] = ["along", "lateral"];
const FORCE: [&str; 3] = ["x", "y", "moment"];
const PU: &[&str] = &["m", "m", "rad"];

/// Every controller parameter, declared once: FMI name, size, unit, allowed
/// values, paper symbol, description and its place in [`Params`]. The FMU's
/// variables, its value mappings and the range checks of
/// [`Params::validate`] are derived from it. Each range, in the FMI unit, is
/// physically meaningful for a planar Baxter arm pair and keeps every
/// intermediate result of a step finite (docs/reliability.md, "Declared
/// ranges"); the relations between parameters are [`Params::validate`]'s.
#[rustfmt::skip]
pub const PARAMS: &[Param<Params>] = &[
    Param::choice("mode", Mode::CHOICE, place!(Params, mode)).doc("u, u_1, u_2 of Fig. 7", "Controller: 0 = GANN eqs. (32)-(34); 1 = u1 (no NN, no robust term, no adaptation); 2 = u2 (u1 and P = 0, sigma = 0); paper Fig. 7"),
    Param::real("K1", 3, &["1/s"], 1e-2..=1e3, place!(Params, k1)).labels(&POSE).doc("K_1, eq. (19)", "K_1 diagonal, eq. (19), {c}"),
    Param::real("left.K2", 3, &["N.m.s/rad"], 1e-2..=1e4, place!(Params, arms[0].k2)).labels(&JOINTS).doc("K_21, eq. (32)", "K_21 diagonal, eq. (32), left {c}"),
    Param::real("right.K2", 3, &["N.m.s/rad"], 1e-2..=1e4, place!(Params, arms[1].k2)).labels(&JOINTS).doc("K_22, eq. (32)", "K_22 diagonal, eq. (32), right {c}"),
    Param::real("rho0", 3, PU, 1e-4..=10.0, place!(Params, funnel.rho0)).labels(&POSE).doc("ρ_0k, eq. (9)", "rho_0 of the performance function phi, eq. (9), {c} (m, m, rad)"),
    Param::real("rho_inf", 3, PU, 1e-5..=1.0, place!(Params, funnel.rho_inf)).labels(&POSE).doc("ρ_∞k, eq. (9)", "rho_inf of eq. (9), {c} (0 < rho_inf < rho0; m, m, rad)"),
    Param::real("a", 3, &["1/s"], 1e-3..=100.0, place!(Params, funnel.a)).labels(&POSE).doc("a_k, eq. (9)", "Convergence rate a of eq. (9), {c}"),
    Param::real("beta1", 3, &[], 1e-2..=100.0, place!(Params, funnel.beta1)).labels(&POSE).doc("β_1k, eq. (9)", "beta_1 of phi_a = -beta_1 phi, eq. (9), {c}"),
    Param::real("beta2", 3, &[], 1e-2..=100.0, place!(Params, funnel.beta2)).labels(&POSE).doc("β_2k, eq. (9)", "beta_2 of phi_b = beta_2 phi, eq. (9), {c}"),
    Param::real("k_a", 1, &["1/s2"], 1e-6..=1e4, place!(Params, k_a)).doc("k_a, eq. (19)", "k_a of sigma_k = sqrt((dphi_a/phi_a)^2 + (dphi_b/phi_b)^2 + k_a), eq. (19)"),
    Param::real("left.Theta", 1, &[], 1e-6..=1e4, place!(Params, arms[0].theta)).doc("Θ_1, eq. (34)", "Adaptation gain Theta_1 (Theta_1 = diag(Theta), scalar) of eq. (34), left arm"),
    Param::real("left.gamma", 1, &[], 1e-6..=1e3, place!(Params, arms[0].gamma)).doc("γ_1, eq. (34)", "Leakage gamma_1 of the adaptation law eq. (34), left arm"),
    Param::real("right.Theta", 1, &[], 1e-6..=1e4, place!(Params, arms[1].theta)).doc("Θ_2, eq. (34)", "Adaptation gain Theta_2 (Theta_2 = diag(Theta), scalar) of eq. (34), right arm"),
    Param::real("right.gamma", 1, &[], 1e-6..=1e3, place!(Params, arms[1].gamma)).doc("γ_2, eq. (34)", "Leakage gamma_2 of the adaptation law eq. (34), right arm"),
    Param::real("varpi", 1, &["N.m.rad/s"], 1e-6..=1e3, place!(Params, varpi)).doc("ϖ, eq. (33)", "varpi of the robust term Phi^b = f^U tanh(f^U z / varpi), eq. (33)"),
    Param::real("left.fd", 3, &["N", "N", "N.m"], -1e3..=1e3, place!(Params, arms[0].fd)).labels(&POSE).doc("f_d1, eq. (32)", "Desired internal force f_d1 of eq. (32), {c} (object coordinates; N, N, N.m)"),
    Param::real("right.fd", 3, &["N", "N", "N.m"], -1e3..=1e3, place!(Params, arms[1].fd)).labels(&POSE).doc("f_d2, eq. (32)", "Desired internal force f_d2 of eq. (32), {c} (object coordinates; N, N, N.m)"),
    Param::integer("nn.centres", 2.0..=4.0, place!(Params, nn.centres)).doc("RBF nodes, eqs. (23)-(24)", "RBF centres per input dimension, eqs. (23)-(24): n^6 + n^9 nodes per arm (20412 for n = 3)"),
    Param::real("nn.q_min", 3, &["rad"], -TAU..=TAU, place!(Params, nn.q_min)).labels(&JOINTS).doc("RBF centres μ, eq. (24)", "Lower end of the NN range (first centre) of the joint angle {c}, both arms"),
    Param::real("nn.q_max", 3, &["rad"], -TAU..=TAU, place!(Params, nn.q_max)).labels(&JOINTS).doc("RBF centres μ, eq. (24)", "Upper end of the NN range (last centre) of the joint angle {c}, both arms"),
    Param::real("nn.v_max", 1, &["rad/s"], 1e-2..=100.0, place!(Params, nn.v_max)).doc("RBF centres μ, eq. (24)", "NN range [-v_max, v_max] of every velocity-like input (dq/dt, alpha, dalpha/dt)"),
    Param::real("nn.width_scale", 1, &[], 0.1..=10.0, place!(Params, nn.width_scale)).doc("ϑ, eq. (24)", "Gaussian width vartheta of eq. (24) = centre spacing x width_scale"),
    Param::real("switch.d1_scale", 1, &[], 1e-2..=100.0, place!(Params, switch.d1_scale)).doc("d_1, eq. (31)", "d_1 of eq. (31) = d1_scale x half-width of each input's NN range (< d2_scale)"),
    Param::real("switch.d2_scale", 1, &[], 1e-2..=100.0, place!(Params, switch.d2_scale)).doc("d_2, eq. (31)", "d_2 of eq. (31) = d2_scale x half-width of each input's NN range"),
    Param::real("switch.omega", 1, &[], 1.0..=100.0, place!(Params, switch.omega)).doc("ω, eq. (31)", "omega of eq. (31) (>= 1)"),
    Param::real("fU.c0", 3, &["N.m"], 1e-3..=1e3, place!(Params, robust.c0)).labels(&JOINTS).doc("f^U, eq. (33)", "c0 (> 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}"),
    Param::real("fU.c1", 3, &["N.m.s2/rad"], 0.0..=1e3, place!(Params, robust.c1)).labels(&JOINTS).doc("f^U, eq. (33)", "c1 (>= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}"),
    Param::real("fU.c2", 3, &["N.m.s2/rad2"], 0.0..=1e3, place!(Params, robust.c2)).labels(&JOINTS).doc("f^U, eq. (33)", "c2 (>= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint {c}"),
    Param::real("tau_max", 3, &["N.m"], 1e-3..=1e3, place!(Params, tau_max)).labels(&JOINTS).doc("-", "Joint torque limit of {c} (both arms): the torque of eq. (32) is saturated to +-tau_max"),
    Param::real("xi_max", 1, &[], 1e-3..=0.999_999, place!(Params, xi_max)).doc("-", "Largest xi used in eq. (15) (0 < xi_max < 1): outside the funnel xi is clamped to it"),
    Param::real("kin.left.base", 2, &["m"], -2.0..=2.0, place!(Params, arms[0].kinematics.base)).labels(&XY).doc("p_1(q_1), J_1, eq. (1)", "Position of the left s0 axis in the base frame, {c} (controller's kinematics p_1(q), eq. (1))"),
    Param::real("kin.left.heading_offset", 1, &["rad"], -TAU..=TAU, place!(Params, arms[0].kinematics.heading_offset)).doc("p_1(q_1), eq. (1)", "Heading psi_0 of the left link 1 at s0 = 0"),
    Param::real("kin.left.link1", 2, &["m"], -2.0..=2.0, place!(Params, arms[0].kinematics.links[0].vector)).labels(&LINK).doc("p_1(q_1), eq. (1)", "left link 1 vector to the e1 axis in the link's frame, {c}"),
    Param::real("kin.left.link2", 2, &["m"], -2.0..=2.0, place!(Params, arms[0].kinematics.links[1].vector)).labels(&LINK).doc("p_1(q_1), eq. (1)", "left link 2 vector to the w1 axis in the link's frame, {c}"),
    Param::real("kin.left.link3", 2, &["m"], -2.0..=2.0, place!(Params, arms[0].kinematics.links[2].vector)).labels(&LINK).doc("p_1(q_1), eq. (1)", "left link 3 vector to the grasp point in the link's frame, {c}"),
    Param::real("kin.left.grasp", 2, &["m"], -1.0..=1.0, place!(Params, arms[0].kinematics.grasp_point)).labels(&XY).doc("p_1(q_1), eq. (1)", "left grasp point in the object frame, {c}"),
    Param::real("kin.left.grip_heading", 1, &["rad"], -TAU..=TAU, place!(Params, arms[0].kinematics.grip_heading)).doc("p_1(q_1), eq. (1)", "left gripper heading minus object heading"),
    Param::real("kin.right.base", 2, &["m"], -2.0..=2.0, place!(Params, arms[1].kinematics.base)).labels(&XY).doc("p_2(q_2), J_2, eq. (1)", "Position of the right s0 axis in the base frame, {c} (controller's kinematics p_2(q), eq. (1))"),
    Param::real("kin.right.heading_offset", 1, &["rad"], -TAU..=TAU, place!(Params, arms[1].kinematics.heading_offset)).doc("p_2(q_2), eq. (1)", "Heading psi_0 of the right link 1 at s0 = 0"),
    Param::real("kin.right.link1", 2, &["m"], -2.0..=2.0, place!(Params, arms[1].kinematics.links[0].vector)).labels(&LINK).doc("p_2(q_2), eq. (1)", "right link 1 vector to the e1 axis in the link's frame, {c}"),
    Param::real("kin.right.link2", 2, &["m"], -2.0..=2.0, place!(Params, arms[1].kinematics.links[1].vector)).labels(&LINK).doc("p_2(q_2), eq. (1)", "right link 2 vector to the w1 axis in the link's frame, {c}"),
    Param::real("kin.right.link3", 2, &["m"], -2.0..=2.0, place!(Params, arms[1].kinematics.links[2].vector)).labels(&LINK).doc("p_2(q_2), eq. (1)", "right link 3 vector to the grasp point in the link's frame, {c}"),
    Param::real("kin.right.grasp", 2, &["m"], -1.0..=1.0, place!(Params, arms[1].kinematics.grasp_point)).labels(&XY).doc("p_2(q_2), eq. (1)", "right grasp point in the object frame, {c}"),
    Param::real("kin.right.grip_heading", 1, &["rad"], -TAU..=TAU, place!(Params, arms[1].kinematics.grip_heading)).doc("p_2(q_2), eq. (1)", "right gripper heading minus object heading"),
    Param::choice("profile", Profile::CHOICE, place!(Params, profile)).doc("-", "Control law: 0 = sampled-data law (robust-term slope limited by the step, saturation-aware funnel; docs/robustness.md); 1 = the paper's law eqs. (32)-(34) exactly"),
    Param::choice("pose.source", PoseSource::CHOICE, place!(Params, pose_source)).doc("-", "Object pose: 0 = rigid-grasp kinematics eq. (1); 1 = measured (inputs object.x, object.y, object.theta): e, xi, outside_funnel report x_m - x_d; in profile 0 the law runs on the kinematics plus the low-passed gap to the measurement with the relative-motion term of the two grippers (docs/model.md section 8)"),
    Param::real("pose.fusion_time", 1, &["s"], 1e-4..=100.0, place!(Params, fusion_time)).doc("T_f", "Time constant T_f of the low-pass (two stages of T_f / 2) of the gap between measured and kinematic pose (pose.source = 1, profile 0)"),
    Param::real("sampled.slope_margin", 1, &[], 1e-3..=1.0, place!(Params, sampled.slope_margin)).doc("g", "g in (0, 1]: in profile 0 the slope of the robust term of eq. (33) on joint j is at most g m_jj(q) / h"),
    Param::real("sampled.barrier_step", 1, &["s"], 1e-5..=1.0, place!(Params, sampled.barrier_step)).doc("h_P", "h_P: in profile 0 the transient control P of eq. (15) acts with the weight min(1, (h_P / h)^2) at step h (docs/robustness.md)"),
    Param::real("sampled.adot_scale", 1, &[], 1.0..=10.0, place!(Params, sampled.adot_scale)).doc("-", "In profile 0 the network's alpha-dot inputs and their switching band (31) span adot_scale * nn.v_max (1: the paper's nn.v_max)"),
    Param::boolean("force.feedback", place!(Params, force.feedback)).doc("-", "Internal-force loop on (profile 0; ignored in profile 1): PI law on f~ = (left.f - right.f)/2 - (f_d1 - f_d2)/2, applied in the null space of the grasp map (docs/internal_force.md)"),
    Param::real("force.kp", 3, &[], 0.0..=100.0, place!(Params, force.kp)).labels(&FORCE).doc("K_F,P", "Proportional gain K_F,P of the internal-force loop, {c} (N/N, >= 0)"),
    Param::real("force.ki", 3, &["1/s"], 0.0..=1e4, place!(Params, force.ki)).labels(&FORCE).doc("K_F,I", "Integral gain K_F,I of the internal-force loop, {c} (>= 0)"),
    Param::real("force.limit", 3, &["N", "N", "N.m"], 1e-3..=1e3, place!(Params, force.limit)).labels(&FORCE).doc("L", "Bound L of the integrator and of the correction u of the internal-force loop, {c} (> 0)"),
    Param::real("force.kp_step", 1, &["s"], 1e-5..=1.0, place!(Params, force.kp_step)).doc("h_FP", "h_FP: in profile 0 at step h the internal-force loop's proportional gain acts scaled by min(1, sqrt(h_FP / h)) (docs/robustness.md)"),
    Param::real("force.ki_step", 1, &["s"], 1e-5..=1.0, place!(Params, force.ki_step)).doc("h_FI", "h_FI: in profile 0 at step h the internal-force loop's integral gain acts scaled by min(1, h_FI / h) (docs/robustness.md)"),
    Param::real("force.kp_filter", 1, &[], 0.0..=1.9, place!(Params, force.kp_filter)).doc("r_F", "r_F: in profile 0 the internal-force loop's proportional path acts on f~ low-passed with coefficient min(1, r_F / (1 + c_P K_F,P)), the pole 1 - r_F on a rigid grasp; 0 = no filter (docs/internal_force.md)"),
    Param::real("force.gate_time", 1, &["s"], 0.0..=10.0, place!(Params, force.gate_time)).doc("T_g", "T_g: in profile 0 the internal-force loop's gate, at most min(M_1, M_2), rises by at most h / T_g per step and falls at once, so that the correction engages smoothly where the arms (re-)enter the NN domain; 0 = the gate is min(M_1, M_2) (docs/internal_force.md)"),
    Param::choice("tracking", Tracking::CHOICE, place!(Params, tracking)).doc("e or e_{i}, eq. (8)", "Tracking error of each arm: 0 = shared e = xhat - x_d (paper); 1 = per arm e_i = p_i(q_i) - x_d -+ delta_0/2 (docs/internal_force.md)"),
    Param::real("tracking.offset_time", 1, &["s"], 0.0..=100.0, place!(Params, offset_time)).doc("T_δ", "Time constant T_delta of the internal offset delta_0 (low-pass of p_1 - p_2) removed from the per-arm errors; 0 = none (tracking = 1 only)"),
    Param::integer("threads", 1.0..=2.0, place!(Params, threads)).doc("-", "Cores the two arms' network passes run on: 1 = one after the other; 2 = the right arm's on a persistent worker thread of this instance (bit-identical results; for a single run on an otherwise idle core, not for sweeps that fill the cores)"),
    Param::boolean("encoder.quantize", place!(Params, encoder.quantize)).doc("-", "The measured joint angles come quantized from encoders of encoder.bits per turn (as the plant's encoder.quantize): in profile 0 the law then uses their estimate between ticks from the measured velocities, kept within the reported tick (docs/model.md section 7.7); false = exact angles, used as they are"),
    Param::integer("encoder.bits", 1.0..=31.0, place!(Params, encoder.bits)).doc("-", "Encoder resolution in bits per turn (Baxter: 14), with encoder.quantize"),
    Param::real("force.reference_rate", 3, &["N/s", "N/s", "N.m/s"], 0.0..=1e6, place!(Params, force.reference_rate)).labels(&FORCE).doc("R_f", "Rate R_f of the internal-force loop's reference, {c}: in profile 0, until the loop first acts on a measurement, the reference is the measured internal force (error 0: the loop engages without a jump), then it walks to f_d by at most R_f h per step; 0 = the reference is f_d at every step, as in the paper (docs/internal_force.md)"),
];

/// The parameter called `name` of [`PARAMS`].
///
/// # Panics
/// If there is none.
pub fn param(name: &str) -> &'static Param<Params> {
    paramtable::find(PARAMS, name)
}

/// Which controller runs (paper Fig. 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// Full GANN law (32) with adaptation (34).
    #[default]
    Gann = 0,
    /// `u1`: no neural network: no `F̂`, no robust term, no adaptation.
    U1 = 1,
    /// `u2`: `u1` and no transient control (`P = 0`, `σ = 0`).
    U2 = 2,
}

paramtable::choice!(Mode = "Mode" for "mode" {
    Gann: "gann", "GANN eqs. (32)-(34)",
    U1: "u1", "no NN, no robust term, no adaptation",
    U2: "u2", "u1 and P = 0, sigma = 0",
});

impl Mode {
    /// The NN part (`F̂`, `Φ^b`, adaptation) is active.
    pub fn uses_network(self) -> bool {
        self == Mode::Gann
    }

    /// The transient control (`P`, `σ`) is active.
    pub fn uses_transient_control(self) -> bool {
        self != Mode::U2
    }
}

/// Which form of the law runs (docs/robustness.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Profile {
    /// The sampled-data law: the paper's law with the changes of
    /// docs/robustness.md §2, which vanish as the step `h → 0`.
    #[default]
    Sampled = 0,
    /// The paper's law (32)-(34) exactly.
    Paper = 1,
}

paramtable::choice!(Profile = "Profile" for "profile" {
    Sampled: "sampled", "the sampled-data law (docs/robustness.md)",
    Paper: "paper", "the paper's law eqs. (32)-(34) exactly",
});

impl Profile {
    /// The largest communication step, s, at which the validation
    /// (docs/robustness.md §1: 20 s circle, nominal plant and under uncertainty, Gauss-Seidel)
    /// holds the true-pose funnel with this profile.
    pub fn validated_step(self) -> f64 {
        match self {
            Profile::Sampled => 5e-3,
            Profile::Paper => 1e-3,
        }
    }
}

/// Where the object pose in `e` of (8) comes from (docs/model.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PoseSource {
    /// `x̂ = ½ (p_1(q_1) + p_2(q_2))`, the rigid-grasp kinematics (1).
    #[default]
    Kinematics = 0,
    /// The measured pose `x_m` (inputs `object.x`, `object.y`, `object.theta`):
    /// the reported error is `x_m − x_d`; in profile 0 the law runs on the
    /// complementary estimate with the relative-motion term (docs/model.md §8),
    /// in profile 1 on `x_m` itself.
    Measured = 1,
}

paramtable::choice!(PoseSource = "PoseSource" for "pose.source" {
    Kinematics: "kinematics", "rigid-grasp kinematics eq. (1)",
    Measured: "measured", "the inputs object.x, object.y, object.theta",
});

/// Performance funnel (9): per pose axis `k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FunnelParams {
    /// `ρ0_k`, initial funnel half-width (FMI `rho0`).
    pub rho0: Vector3<f64>,
    /// `ρ∞_k`, final funnel half-width (FMI `rho_inf`).
    pub rho_inf: Vector3<f64>,
    /// `a_k`, convergence rate, 1/s (FMI `a`).
    pub a: Vector3<f64>,
    /// `β1_k`: `φ_a = −β1 φ` (FMI `beta1`).
    pub beta1: Vector3<f64>,
    /// `β2_k`: `φ_b = β2 φ` (FMI `beta2`).
    pub beta2: Vector3<f64>,
}

/// RBF network grid (23)-(24) of docs/model.md §5.9.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NnParams {
    /// Centres per input dimension (FMI `nn.centres`, 2..=4).
    pub centres: usize,
    /// Joint-angle range of the grid, rad (FMI `nn.q_min`, `nn.q_max`).
    pub q_min: Vector3<f64>,
    pub q_max: Vector3<f64>,
    /// Velocity-like inputs (`q̇`, `α`, `α̇`) span `[−v_max, v_max]` (FMI `nn.v_max`).
    pub v_max: f64,
    /// Gaussian width `ϑ_d` = centre spacing × `width_scale` (FMI `nn.width_scale`).
    pub width_scale: f64,
}

/// Switching functions (30)-(31), docs/model.md §5.10.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchParams {
    /// `d1` = `d1_scale` × half-width of the input's NN range (FMI `switch.d1_scale`).
    pub d1_scale: f64,
    /// `d2` = `d2_scale` × half-width (FMI `switch.d2_scale`).
    pub d2_scale: f64,
    /// `ω ≥ 1` (FMI `switch.omega`).
    pub omega: f64,
}

/// Known bound of the robust term (33): `f^U_j = c0_j + c1_j ‖α̇‖ + c2_j ‖q̇‖ ‖α‖`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustParams {
    /// FMI `fU.c0` (> 0).
    pub c0: Vector3<f64>,
    /// FMI `fU.c1` (≥ 0).
    pub c1: Vector3<f64>,
    /// FMI `fU.c2` (≥ 0).
    pub c2: Vector3<f64>,
}

/// Parameters of the sampled-data law (docs/robustness.md §2); unused in profile 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledParams {
    /// `g`: the robust term's slope on joint `j` is at most `g m_jj(q) / h`
    /// (FMI `sampled.slope_margin`, in (0, 1]).
    pub slope_margin: f64,
    /// `h_P`, s: the barrier (15) acts with the weight `c = min(1, (h_P / h)²)`
    /// at step `h` (FMI `sampled.barrier_step`).
    pub barrier_step: f64,
    /// The network's `α̇` inputs span `adot_scale × nn.v_max` (FMI `sampled.adot_scale`).
    pub adot_scale: f64,
}

/// Per-arm gains and kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    /// `K_2i` diagonal of (32) (FMI `left.K2` / `right.K2`).
    pub k2: Vector3<f64>,
    /// `Θ_i` (scalar gain) of (34) (FMI `left.Theta`).
    pub theta: f64,
    /// `γ_i` of (34) (FMI `left.gamma`).
    pub gamma: f64,
    /// Desired internal force `f_di` of (32) (FMI `left.fd`).
    pub fd: Vector3<f64>,
    /// Rigid-grasp kinematics `p_i(q_i)` (1) (FMI `kin.left.*`).
    pub kinematics: PlanarArm,
}

/// Everything the controller needs. `Default` gives the paper's values
/// (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub mode: Mode,
    pub profile: Profile,
    /// Sampled-data law (profile 0), docs/robustness.md §2.
    pub sampled: SampledParams,
    /// Source of the object pose in `e` (FMI `pose.source`).
    pub pose_source: PoseSource,
    /// Time constant `T_f` of the complementary pose estimate's low-pass, s
    /// (FMI `pose.fusion_time`; `pose.source` = 1 in profile 0, docs/model.md §8).
    pub fusion_time: f64,
    /// `K_1` diagonal of (19) (FMI `K1`).
    pub k1: Vector3<f64>,
    pub funnel: FunnelParams,
    /// `k_a` of `σ_k` (19) (FMI `k_a`).
    pub k_a: f64,
    /// `ϖ` of (33) (FMI `varpi`).
    pub varpi: f64,
    pub nn: NnParams,
    pub switch: SwitchParams,
    pub robust: RobustParams,
    /// Joint torque limits, N·m (FMI `tau_max`).
    pub tau_max: Vector3<f64>,
    /// Largest `ξ_k` used in (15); larger values (outside the funnel) are clamped (FMI `xi_max`).
    pub xi_max: f64,
    /// `[left, right]`.
    pub arms: [ArmParams; 2],
    /// Internal-force loop (docs/internal_force.md; off by default).
    pub force: ForceLoopParams,
    /// Shared or per-arm tracking error (docs/internal_force.md; shared by default).
    pub tracking: Tracking,
    /// Time constant `T_δ` of the internal offset `δ_0` removed from the per-arm
    /// errors, s (FMI `tracking.offset_time`; 0: no offset; docs/internal_force.md).
    pub offset_time: f64,
    /// The joint encoders (FMI `encoder.quantize`, `encoder.bits`): with
    /// quantised angles the law estimates them between ticks ([`crate::encoder`]).
    pub encoder: EncoderParams,
    /// Cores the two arms' network passes run on (FMI `threads`): 1, or 2 (the
    /// right arm's on a persistent worker thread; docs/performance.md §5).
    pub threads: usize,
}

impl Default for Params {
    fn default() -> Self {
        let k2 = Vector3::new(9.0, 4.5, 1.2);
        let arm = |fd_y: f64, kinematics: PlanarArm| ArmParams {
            k2,
            theta: 2.0,
            gamma: 0.01,
            fd: Vector3::new(0.0, fd_y, 0.0),
            kinematics,
        };
        Params {
            mode: Mode::Gann,
            profile: Profile::Sampled,
            sampled: SampledParams { slope_margin: 0.15, barrier_step: 1e-3, adot_scale: 3.0 },
            pose_source: PoseSource::Kinematics,
            fusion_time: 1.0,
            k1: Vector3::new(10.0, 9.0, 9.0),
            funnel: FunnelParams {
                rho0: Vector3::new(0.2, 0.2, 0.4),
                rho_inf: Vector3::new(0.012, 0.012, 0.025),
                a: Vector3::repeat(2.5),
                beta1: Vector3::repeat(1.0),
                beta2: Vector3::repeat(1.0),
            },
            k_a: 0.1,
            varpi: 0.1,
            nn: NnParams {
                centres: 3,
                q_min: Vector3::new(-1.7, -1.05, -1.57),
                q_max: Vector3::new(1.7, 2.61, 2.09),
                v_max: 1.5,
                width_scale: 1.0,
            },
            switch: SwitchParams { d1_scale: 1.0, d2_scale: 1.5, omega: 1.0 },
            robust: RobustParams { c0: Vector3::repeat(2.0), c1: Vector3::repeat(1.0), c2: Vector3::repeat(1.0) },
            tau_max: Vector3::from(BAXTER_TORQUE_LIMIT),
            xi_max: 0.999,
            arms: [arm(3.0, baxter_left()), arm(-3.0, baxter_right())],
            force: ForceLoopParams::default(),
            tracking: Tracking::Shared,
            offset_time: 1.0,
            encoder: EncoderParams::default(),
            threads: 1,
        }
    }
}

/// FMI prefix of arm `i`.
pub const ARM_NAMES: [&str; 2] = ["left", "right"];

impl Params {
    /// Half-width of the network's `α̇` axes (group A of (24)) and of their
    /// switching band (31): `nn.v_max` in profile 1, `sampled.adot_scale ×
    /// nn.v_max` in profile 0 (docs/model.md §7).
    pub fn alpha_dot_max(&self) -> f64 {
        match self.profile {
            Profile::Paper => self.nn.v_max,
            Profile::Sampled => self.sampled.adot_scale * self.nn.v_max,
        }
    }

    /// `pose.source` = 1 in profile 0: the law runs on the complementary
    /// estimate of docs/model.md §8, the outputs report the measured error.
    pub fn measured_pose_law(&self) -> bool {
        self.pose_source == PoseSource::Measured && self.profile == Profile::Sampled
    }

    /// The arms' errors in (15) and (19) carry the relative-motion term
    /// `s_i ½ (δ − δ_0)`: per-arm tracking (docs/internal_force.md), or the
    /// measured pose in profile 0 (docs/model.md §8).
    pub fn relative_motion(&self) -> bool {
        self.tracking == Tracking::PerArm || self.measured_pose_law()
    }

    /// The tick of the joint encoders whose angles the law estimates between
    /// ticks ([`crate::encoder`]): `encoder.quantize` in profile 0; else 0
    /// (the measured angles as they are; profile 1 is the paper's law).
    pub fn encoder_tick(&self) -> f64 {
        match (self.profile, self.encoder.quantize) {
            (Profile::Sampled, true) => kinematics::encoder_tick(self.encoder.bits),
            _ => 0.0,
        }
    }

    /// The internal-force loop runs: `force.feedback` and profile 0 (profile 1
    /// is the paper's law, whose squeeze is the feed-forward of (32) alone).
    pub fn force_loop_runs(&self) -> bool {
        self.force.feedback && self.profile == Profile::Sampled
    }

    /// Check every parameter (used at `fmi2ExitInitializationMode`): each
    /// within its declared values ([`PARAMS`]), then the relations between
    /// them. The error names the first offending parameter by its FMI name,
    /// with its value.
    pub fn validate(&self) -> Result<(), ParamError> {
        paramtable::check(PARAMS, self)?;
        let (f, nn, s) = (&self.funnel, &self.nn, &self.switch);
        for k in 0..3 {
            if f.rho_inf[k] >= f.rho0[k] {
                return Err(ParamError::new(
                    format!("rho_inf[{}]", k + 1),
                    f.rho_inf[k],
                    format!("< rho0[{}] = {}", k + 1, f.rho0[k]),
                ));
            }
            if nn.q_min[k] >= nn.q_max[k] {
                return Err(ParamError::new(
                    format!("nn.q_min[{}]", k + 1),
                    nn.q_min[k],
                    format!("< nn.q_max[{}] = {}", k + 1, nn.q_max[k]),
                ));
            }
        }
        if s.d1_scale >= s.d2_scale {
            return Err(ParamError::new("switch.d1_scale", s.d1_scale, format!("< switch.d2_scale = {}", s.d2_scale)));
        }
        for (arm, name) in self.arms.iter().zip(ARM_NAMES) {
            for (l, link) in arm.kinematics.links.iter().enumerate() {
                if link.vector.norm() == 0.0 {
                    let n = format!("kin.{name}.link{}", l + 1);
                    return Err(ParamError::new(
                        format!("{n}[1]"),
                        link.vector.x,
                        format!("such that {n} is a non-zero vector"),
                    ));
                }
            }
        }
        Ok(())
    }
}
