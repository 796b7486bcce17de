//! Controller parameters, their paper defaults (docs/model.md §5) and their
//! validation. Error messages name each parameter by its FMI variable name
//! (docs/variables.md), so the FMU can report them verbatim.

use crate::internal_force::{ForceLoopParams, Tracking};
use kinematics::{baxter_left, baxter_right, PlanarArm, BAXTER_TORQUE_LIMIT};
use nalgebra::Vector3;
use std::f64::consts::TAU;
use std::fmt;
use std::ops::RangeInclusive;

/// The declared range (FMI `min` / `max`, both inclusive) of every Real
/// parameter, in its FMI unit: the one definition used by the variable table
/// and by [`Params::validate`]. Each is physically meaningful for a planar
/// Baxter arm pair and keeps every intermediate result of a step finite
/// (docs/reliability.md, "Declared ranges").
pub mod range {
    use super::*;
    type R = RangeInclusive<f64>;
    /// `K1`, 1/s: error convergence rate of (19).
    pub const K1: R = 1e-2..=1e3;
    /// `left.K2`, `right.K2`, N·m·s/rad: joint velocity gain of (32).
    pub const K2: R = 1e-2..=1e4;
    /// `rho0`, m or rad: initial funnel half-width of (9).
    pub const RHO0: R = 1e-4..=10.0;
    /// `rho_inf`, m or rad: final funnel half-width of (9) (< `rho0`).
    pub const RHO_INF: R = 1e-5..=1.0;
    /// `a`, 1/s: funnel convergence rate of (9).
    pub const A: R = 1e-3..=100.0;
    /// `beta1`, `beta2`: funnel asymmetry of (9).
    pub const BETA: R = 1e-2..=100.0;
    /// `k_a`, 1/s²: offset of σ in (19).
    pub const K_A: R = 1e-6..=1e4;
    /// `left.Theta`, `right.Theta`: adaptation gain of (34).
    pub const THETA: R = 1e-6..=1e4;
    /// `left.gamma`, `right.gamma`: leakage of (34).
    pub const GAMMA: R = 1e-6..=1e3;
    /// `varpi`: smoothing of the robust term (33).
    pub const VARPI: R = 1e-6..=1e3;
    /// `left.fd`, `right.fd`, N or N·m: desired internal force of (32).
    pub const FD: R = -1e3..=1e3;
    /// `nn.q_min`, `nn.q_max`, rad: joint-angle range of the RBF grid.
    pub const NN_Q: R = -TAU..=TAU;
    /// `nn.v_max`, rad/s: range of the velocity-like NN inputs.
    pub const NN_V_MAX: R = 1e-2..=100.0;
    /// `nn.width_scale`: Gaussian width per centre spacing, (24).
    pub const NN_WIDTH_SCALE: R = 0.1..=10.0;
    /// `switch.d1_scale`, `switch.d2_scale`: switching band of (31).
    pub const SWITCH_SCALE: R = 1e-2..=100.0;
    /// `switch.omega`: exponent of (31).
    pub const SWITCH_OMEGA: R = 1.0..=100.0;
    /// `fU.c0`, N·m: constant part of the known bound (33).
    pub const C0: R = 1e-3..=1e3;
    /// `fU.c1`, `fU.c2`: velocity parts of the known bound (33).
    pub const C12: R = 0.0..=1e3;
    /// `tau_max`, N·m: joint torque limit.
    pub const TAU_MAX: R = 1e-3..=1e3;
    /// `xi_max`: clamp of ξ in (15), inside (0, 1).
    pub const XI_MAX: R = 1e-3..=0.999_999;
    /// `kin.*.base`, `kin.*.link*`, m: the arm's geometry in the base frame.
    pub const KIN_LENGTH: R = -2.0..=2.0;
    /// `kin.*.grasp`, m: grasp point in the object frame.
    pub const KIN_GRASP: R = -1.0..=1.0;
    /// `kin.*.heading_offset`, `kin.*.grip_heading`, rad.
    pub const KIN_ANGLE: R = -TAU..=TAU;
    /// `sampled.slope_margin`: fraction `g` of the largest stable slope of the
    /// robust term in profile 0 (1: the full `m_jj / h`).
    pub const SLOPE_MARGIN: R = 1e-3..=1.0;
    /// `sampled.barrier_step`, `force.kp_step`, `force.ki_step`, s: the step up to which a
    /// loop acts with its full gain.
    pub const STEP_SCALE: R = 1e-5..=1.0;
    /// `sampled.adot_scale`: span of the network's `α̇` axes in units of `nn.v_max`.
    pub const ADOT_SCALE: R = 1.0..=10.0;
    /// `pose.fusion_time`, s: time constant of the measured pose's low-pass
    /// (from a fraction of a millisecond step to minutes).
    pub const FUSION_TIME: R = 1e-4..=100.0;
    /// `tracking.offset_time`, s: time constant of the internal offset `δ_0`
    /// (0: no offset).
    pub const OFFSET_TIME: R = 0.0..=100.0;
    /// `force.kp`, N/N: proportional gain of the internal-force loop.
    pub const FORCE_KP: R = 0.0..=100.0;
    /// `force.ki`, 1/s: integral gain of the internal-force loop.
    pub const FORCE_KI: R = 0.0..=1e4;
    /// `force.limit`, N or N·m: bound of the loop's correction (at most the
    /// internal-force scale of `left.fd` / `right.fd`).
    pub const FORCE_LIMIT: R = 1e-3..=1e3;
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

impl Mode {
    /// The FMI Integer `mode` (0 gann, 1 u1, 2 u2).
    pub fn from_index(index: i64) -> Result<Mode, ParamError> {
        match index {
            0 => Ok(Mode::Gann),
            1 => Ok(Mode::U1),
            2 => Ok(Mode::U2),
            _ => Err(ParamError::new("mode", index as f64, "0 (gann), 1 (u1) or 2 (u2)")),
        }
    }

    pub fn index(self) -> i64 {
        self as i64
    }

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

impl Profile {
    /// The FMI Integer `profile` (0 sampled, 1 paper).
    pub fn from_index(index: i64) -> Result<Profile, ParamError> {
        match index {
            0 => Ok(Profile::Sampled),
            1 => Ok(Profile::Paper),
            _ => Err(ParamError::new("profile", index as f64, "0 (sampled-data law) or 1 (the paper's law)")),
        }
    }

    pub fn index(self) -> i64 {
        self as i64
    }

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

impl PoseSource {
    /// The FMI Integer `pose.source` (0 kinematics, 1 measured).
    pub fn from_index(index: i64) -> Result<PoseSource, ParamError> {
        match index {
            0 => Ok(PoseSource::Kinematics),
            1 => Ok(PoseSource::Measured),
            _ => Err(ParamError::new("pose.source", index as f64, "0 (kinematics) or 1 (measured)")),
        }
    }

    pub fn index(self) -> i64 {
        self as i64
    }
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
            threads: 1,
        }
    }
}

/// FMI prefix of arm `i`.
pub const ARM_NAMES: [&str; 2] = ["left", "right"];

/// `v` within the declared range `r` of parameter `name`.
pub(crate) fn within(name: &str, v: f64, r: &RangeInclusive<f64>) -> Result<(), ParamError> {
    if r.contains(&v) {
        Ok(())
    } else {
        Err(ParamError::new(name, v, format!("in its declared range [{}, {}]", r.start(), r.end())))
    }
}

pub(crate) fn each3(name: &str, v: &Vector3<f64>, r: &RangeInclusive<f64>) -> Result<(), ParamError> {
    for k in 0..3 {
        within(&format!("{name}[{}]", k + 1), v[k], r)?;
    }
    Ok(())
}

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

    /// Check every parameter (used at `fmi2ExitInitializationMode`). The error
    /// names the first offending parameter by its FMI name, with its value.
    pub fn validate(&self) -> Result<(), ParamError> {
        each3("K1", &self.k1, &range::K1)?;
        let f = &self.funnel;
        each3("rho0", &f.rho0, &range::RHO0)?;
        each3("rho_inf", &f.rho_inf, &range::RHO_INF)?;
        for k in 0..3 {
            if f.rho_inf[k] >= f.rho0[k] {
                return Err(ParamError::new(
                    format!("rho_inf[{}]", k + 1),
                    f.rho_inf[k],
                    format!("< rho0[{}] = {}", k + 1, f.rho0[k]),
                ));
            }
        }
        each3("a", &f.a, &range::A)?;
        each3("beta1", &f.beta1, &range::BETA)?;
        each3("beta2", &f.beta2, &range::BETA)?;
        within("k_a", self.k_a, &range::K_A)?;
        within("varpi", self.varpi, &range::VARPI)?;
        within("sampled.slope_margin", self.sampled.slope_margin, &range::SLOPE_MARGIN)?;
        within("sampled.barrier_step", self.sampled.barrier_step, &range::STEP_SCALE)?;
        within("sampled.adot_scale", self.sampled.adot_scale, &range::ADOT_SCALE)?;
        within("pose.fusion_time", self.fusion_time, &range::FUSION_TIME)?;

        let nn = &self.nn;
        if !(2..=4).contains(&nn.centres) {
            return Err(ParamError::new("nn.centres", nn.centres as f64, "an integer in 2..=4"));
        }
        each3("nn.q_min", &nn.q_min, &range::NN_Q)?;
        each3("nn.q_max", &nn.q_max, &range::NN_Q)?;
        for k in 0..3 {
            if nn.q_min[k] >= nn.q_max[k] {
                return Err(ParamError::new(
                    format!("nn.q_min[{}]", k + 1),
                    nn.q_min[k],
                    format!("< nn.q_max[{}] = {}", k + 1, nn.q_max[k]),
                ));
            }
        }
        within("nn.v_max", nn.v_max, &range::NN_V_MAX)?;
        within("nn.width_scale", nn.width_scale, &range::NN_WIDTH_SCALE)?;

        let s = &self.switch;
        within("switch.d1_scale", s.d1_scale, &range::SWITCH_SCALE)?;
        within("switch.d2_scale", s.d2_scale, &range::SWITCH_SCALE)?;
        if s.d1_scale >= s.d2_scale {
            return Err(ParamError::new("switch.d1_scale", s.d1_scale, format!("< switch.d2_scale = {}", s.d2_scale)));
        }
        within("switch.omega", s.omega, &range::SWITCH_OMEGA)?;

        each3("fU.c0", &self.robust.c0, &range::C0)?;
        each3("fU.c1", &self.robust.c1, &range::C12)?;
        each3("fU.c2", &self.robust.c2, &range::C12)?;
        each3("tau_max", &self.tau_max, &range::TAU_MAX)?;
        within("xi_max", self.xi_max, &range::XI_MAX)?;

        for (arm, name) in self.arms.iter().zip(ARM_NAMES) {
            each3(&format!("{name}.K2"), &arm.k2, &range::K2)?;
            within(&format!("{name}.Theta"), arm.theta, &range::THETA)?;
            within(&format!("{name}.gamma"), arm.gamma, &range::GAMMA)?;
            each3(&format!("{name}.fd"), &arm.fd, &range::FD)?;
            validate_kinematics(&arm.kinematics, name)?;
        }
        within("tracking.offset_time", self.offset_time, &range::OFFSET_TIME)?;
        if !(1..=2).contains(&self.threads) {
            return Err(ParamError::new("threads", self.threads as f64, "1 or 2"));
        }
        self.force.validate()
    }
}

fn validate_kinematics(k: &PlanarArm, arm: &str) -> Result<(), ParamError> {
    let p = format!("kin.{arm}");
    within(&format!("{p}.base[1]"), k.base.x, &range::KIN_LENGTH)?;
    within(&format!("{p}.base[2]"), k.base.y, &range::KIN_LENGTH)?;
    within(&format!("{p}.heading_offset"), k.heading_offset, &range::KIN_ANGLE)?;
    for (l, link) in k.links.iter().enumerate() {
        let n = format!("{p}.link{}", l + 1);
        within(&format!("{n}[1]"), link.vector.x, &range::KIN_LENGTH)?;
        within(&format!("{n}[2]"), link.vector.y, &range::KIN_LENGTH)?;
        if link.vector.norm() == 0.0 {
            return Err(ParamError::new(
                format!("{n}[1]"),
                link.vector.x,
                format!("such that {n} is a non-zero vector"),
            ));
        }
    }
    within(&format!("{p}.grasp[1]"), k.grasp_point.x, &range::KIN_GRASP)?;
    within(&format!("{p}.grasp[2]"), k.grasp_point.y, &range::KIN_GRASP)?;
    within(&format!("{p}.grip_heading"), k.grip_heading, &range::KIN_ANGLE)?;
    Ok(())
}
