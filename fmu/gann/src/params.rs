//! Controller parameters, their paper defaults (docs/model.md §5) and their
//! validation. Error messages name each parameter by its FMI variable name
//! (docs/variables.md), so the FMU can report them verbatim.

use crate::internal_force::{ForceLoopParams, Tracking};
use kinematics::{baxter_left, baxter_right, PlanarArm, BAXTER_TORQUE_LIMIT};
use nalgebra::Vector3;
use std::fmt;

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
    /// (docs/robustness.md §6: 20 s circle, nominal plant, Gauss-Seidel)
    /// holds the true-pose funnel with this profile.
    pub fn validated_step(self) -> f64 {
        match self {
            Profile::Sampled => 5e-3,
            Profile::Paper => 1e-3,
        }
    }
}

/// Where the object pose in `e` of (8) comes from (docs/robustness.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PoseSource {
    /// `x̂ = ½ (p_1(q_1) + p_2(q_2))`, the rigid-grasp kinematics (1).
    #[default]
    Kinematics = 0,
    /// `x̂ = x_m`, the measured pose (inputs `object.x`, `object.y`, `object.theta`).
    Measured = 1,
    /// Kinematics corrected by the low-passed gap to the measurement.
    Fused = 2,
}

impl PoseSource {
    /// The FMI Integer `pose.source` (0 kinematics, 1 measured, 2 fused).
    pub fn from_index(index: i64) -> Result<PoseSource, ParamError> {
        match index {
            0 => Ok(PoseSource::Kinematics),
            1 => Ok(PoseSource::Measured),
            2 => Ok(PoseSource::Fused),
            _ => Err(ParamError::new("pose.source", index as f64, "0 (kinematics), 1 (measured) or 2 (fused)")),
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
    /// Time constant `T_f` of the fused pose's low-pass filter, s (FMI `pose.fusion_time`).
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
            sampled: SampledParams { slope_margin: 0.25 },
            pose_source: PoseSource::Kinematics,
            fusion_time: 0.05,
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
        }
    }
}

/// FMI prefix of arm `i`.
pub const ARM_NAMES: [&str; 2] = ["left", "right"];

fn finite(name: &str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() { Ok(()) } else { Err(ParamError::new(name, v, "finite")) }
}

fn positive(name: &str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(ParamError::new(name, v, "finite and > 0")) }
}

fn nonnegative(name: &str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(ParamError::new(name, v, "finite and >= 0")) }
}

fn each3(name: &str, v: &Vector3<f64>, check: fn(&str, f64) -> Result<(), ParamError>) -> Result<(), ParamError> {
    for k in 0..3 {
        check(&format!("{name}[{}]", k + 1), v[k])?;
    }
    Ok(())
}

impl Params {
    /// Check every parameter (used at `fmi2ExitInitializationMode`). The error
    /// names the first offending parameter by its FMI name, with its value.
    pub fn validate(&self) -> Result<(), ParamError> {
        each3("K1", &self.k1, positive)?;
        let f = &self.funnel;
        each3("rho0", &f.rho0, positive)?;
        each3("rho_inf", &f.rho_inf, positive)?;
        for k in 0..3 {
            if f.rho_inf[k] >= f.rho0[k] {
                return Err(ParamError::new(
                    format!("rho_inf[{}]", k + 1),
                    f.rho_inf[k],
                    format!("< rho0[{}] = {}", k + 1, f.rho0[k]),
                ));
            }
        }
        each3("a", &f.a, positive)?;
        each3("beta1", &f.beta1, positive)?;
        each3("beta2", &f.beta2, positive)?;
        positive("k_a", self.k_a)?;
        positive("varpi", self.varpi)?;
        let g = self.sampled.slope_margin;
        if !(g > 0.0 && g <= 1.0) {
            return Err(ParamError::new("sampled.slope_margin", g, "in (0, 1]"));
        }
        positive("pose.fusion_time", self.fusion_time)?;

        let nn = &self.nn;
        if !(2..=4).contains(&nn.centres) {
            return Err(ParamError::new("nn.centres", nn.centres as f64, "an integer in 2..=4"));
        }
        each3("nn.q_min", &nn.q_min, finite)?;
        each3("nn.q_max", &nn.q_max, finite)?;
        for k in 0..3 {
            if nn.q_min[k] >= nn.q_max[k] {
                return Err(ParamError::new(
                    format!("nn.q_min[{}]", k + 1),
                    nn.q_min[k],
                    format!("< nn.q_max[{}] = {}", k + 1, nn.q_max[k]),
                ));
            }
        }
        positive("nn.v_max", nn.v_max)?;
        positive("nn.width_scale", nn.width_scale)?;

        let s = &self.switch;
        positive("switch.d1_scale", s.d1_scale)?;
        positive("switch.d2_scale", s.d2_scale)?;
        if s.d1_scale >= s.d2_scale {
            return Err(ParamError::new(
                "switch.d1_scale",
                s.d1_scale,
                format!("< switch.d2_scale = {}", s.d2_scale),
            ));
        }
        if !(s.omega.is_finite() && s.omega >= 1.0) {
            return Err(ParamError::new("switch.omega", s.omega, "finite and >= 1"));
        }

        each3("fU.c0", &self.robust.c0, positive)?;
        each3("fU.c1", &self.robust.c1, nonnegative)?;
        each3("fU.c2", &self.robust.c2, nonnegative)?;
        each3("tau_max", &self.tau_max, positive)?;
        if !(self.xi_max > 0.0 && self.xi_max < 1.0) {
            return Err(ParamError::new("xi_max", self.xi_max, "in the open interval (0, 1)"));
        }

        for (arm, name) in self.arms.iter().zip(ARM_NAMES) {
            each3(&format!("{name}.K2"), &arm.k2, positive)?;
            positive(&format!("{name}.Theta"), arm.theta)?;
            positive(&format!("{name}.gamma"), arm.gamma)?;
            each3(&format!("{name}.fd"), &arm.fd, finite)?;
            validate_kinematics(&arm.kinematics, name)?;
        }
        if !(self.offset_time.is_finite() && self.offset_time >= 0.0) {
            return Err(ParamError::new("tracking.offset_time", self.offset_time, "finite and >= 0"));
        }
        self.force.validate()
    }
}

fn validate_kinematics(k: &PlanarArm, arm: &str) -> Result<(), ParamError> {
    let p = format!("kin.{arm}");
    finite(&format!("{p}.base[1]"), k.base.x)?;
    finite(&format!("{p}.base[2]"), k.base.y)?;
    finite(&format!("{p}.heading_offset"), k.heading_offset)?;
    for (l, link) in k.links.iter().enumerate() {
        let n = format!("{p}.link{}", l + 1);
        finite(&format!("{n}[1]"), link.vector.x)?;
        finite(&format!("{n}[2]"), link.vector.y)?;
        if link.vector.norm() == 0.0 {
            return Err(ParamError::new(format!("{n}[1]"), link.vector.x, format!("such that {n} is a non-zero vector")));
        }
    }
    finite(&format!("{p}.grasp[1]"), k.grasp_point.x)?;
    finite(&format!("{p}.grasp[2]"), k.grasp_point.y)?;
    finite(&format!("{p}.grip_heading"), k.grip_heading)?;
    Ok(())
}
