//! Plant parameters (docs/model.md §3–§4, `docs/uncertainty.md`) and their validation.

use kinematics::{
    LinkData, BAXTER_JOINT_DAMPING, BAXTER_LINKS, BAXTER_POSITION_LIMIT, BAXTER_TORQUE_LIMIT, BAXTER_VELOCITY_LIMIT,
};
use nalgebra::Vector3;
use std::ops::RangeInclusive;

/// The declared range (FMI `min` / `max`, both inclusive) of every Real
/// parameter of the plant, SI units: the one definition used by the FMU's
/// variable table and by [`PlantParams::validate`] (docs/reliability.md,
/// "Declared ranges").
pub mod range {
    use super::RangeInclusive;
    use std::f64::consts::PI;
    type R = RangeInclusive<f64>;
    /// `object.x0`, `object.y0`, m: where two Baxter arms can hold an object.
    pub const POSITION0: R = -2.0..=2.0;
    /// `object.theta0`, rad.
    pub const HEADING0: R = -PI..=PI;
    /// `object.vx0`, `object.vy0`, m/s: above any speed Baxter's joints reach.
    pub const VELOCITY0: R = -10.0..=10.0;
    /// `object.omega0`, rad/s.
    pub const OMEGA0: R = -20.0..=20.0;
    /// `object.mass`, kg: 5 g to twice Baxter's two-arm payload. Lighter
    /// objects on the default grasp are unstable under RK4 at the default
    /// `h_internal` (the floor that runs is 3.6 g, docs/reliability.md).
    pub const MASS: R = 5e-3..=10.0;
    /// `object.inertia`, kg·m²: the floor that runs at the default grasp
    /// and `h_internal` is 1.7e-5.
    pub const INERTIA: R = 2.5e-5..=1.0;
    /// `grasp.k_lin`, N/m.
    pub const K_LIN: R = 1.0..=1e6;
    /// `grasp.d_lin`, N·s/m: up to 226 runs at the default `h_internal`.
    pub const D_LIN: R = 0.0..=150.0;
    /// `grasp.k_rot`, N·m/rad.
    pub const K_ROT: R = 1e-3..=1e4;
    /// `grasp.d_rot`, N·m·s/rad: up to 0.54 runs at the default `h_internal`.
    pub const D_ROT: R = 0.0..=0.35;
    /// `friction.viscous`, N·m·s/rad.
    pub const VISCOUS: R = 0.0..=100.0;
    /// `friction.coulomb`, N·m.
    pub const COULOMB: R = 0.0..=100.0;
    /// `friction.v_coulomb`, rad/s.
    pub const V_COULOMB: R = 1e-4..=10.0;
    /// `tau_max`, N·m.
    pub const TAU_MAX: R = 1e-3..=1e3;
    /// `h_internal`, s: the RK4 step; 2 ms is unstable on the defaults.
    pub const H_INTERNAL: R = 1e-6..=1e-3;
    /// `*.link*.length`, m: along-heading component of a link vector.
    pub const LINK_LENGTH: R = 1e-3..=2.0;
    /// `*.link*.offset`, m: lateral component of a link vector.
    pub const LINK_OFFSET: R = -1.0..=1.0;
    /// `*.link*.mass`, kg.
    pub const LINK_MASS: R = 1e-3..=200.0;
    /// `*.link*.com_along`, m.
    pub const LINK_COM_ALONG: R = -2.0..=2.0;
    /// `*.link*.com_lateral`, m.
    pub const LINK_COM_LATERAL: R = -1.0..=1.0;
    /// `*.link*.inertia`, kg·m² about the centre of mass.
    pub const LINK_INERTIA: R = 1e-6..=50.0;
    /// `limits.q_min`, `limits.q_max`, rad: one turn either way.
    pub const Q_LIMIT: R = -2.0 * PI..=2.0 * PI;
    /// `limits.qd_max`, rad/s.
    pub const QD_MAX: R = 1e-3..=100.0;
    /// `limits.stiffness`, N·m/rad: position stop.
    pub const STOP_STIFFNESS: R = 1.0..=1e6;
    /// `limits.damping`, N·m·s/rad: position stop in contact.
    pub const STOP_DAMPING: R = 0.0..=1e3;
    /// `limits.velocity_damping`, N·m·s/rad: braking above `limits.qd_max`.
    pub const VELOCITY_DAMPING: R = 1e-3..=1e3;
}

/// Joint position stops and speed limits (`docs/uncertainty.md` §2), both off by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Enforce `q_min ≤ q ≤ q_max` with a stiff, damped, one-sided stop.
    pub position: bool,
    /// Brake joints that move faster than `qd_max`.
    pub velocity: bool,
    /// Lower joint limits, rad.
    pub q_min: Vector3<f64>,
    /// Upper joint limits, rad.
    pub q_max: Vector3<f64>,
    /// Joint speed limits, rad/s.
    pub qd_max: Vector3<f64>,
    /// Stop stiffness, N·m/rad.
    pub stiffness: f64,
    /// Stop damping while in contact, N·m·s/rad.
    pub damping: f64,
    /// Braking coefficient on the speed in excess of `qd_max`, N·m·s/rad.
    pub velocity_damping: f64,
}

impl JointLimits {
    /// Baxter's URDF limits, both off; a stop that holds 50 N·m within 5 mrad and
    /// brakes 100 N·m per rad/s of excess speed (stable under RK4 at the default h_internal).
    pub const DEFAULT: JointLimits = {
        let [lower, upper] = BAXTER_POSITION_LIMIT;
        let v = BAXTER_VELOCITY_LIMIT;
        JointLimits {
            position: false,
            velocity: false,
            q_min: Vector3::new(lower[0], lower[1], lower[2]),
            q_max: Vector3::new(upper[0], upper[1], upper[2]),
            qd_max: Vector3::new(v[0], v[1], v[2]),
            stiffness: 1.0e4,
            damping: 20.0,
            velocity_damping: 100.0,
        }
    };
}

impl Default for JointLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Physical parameters of the plant, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantParams {
    /// Object mass, kg.
    pub object_mass: f64,
    /// Object inertia about z, kg·m².
    pub object_inertia: f64,
    /// Grasp translational stiffness, N/m.
    pub k_lin: f64,
    /// Grasp translational damping, N·s/m.
    pub d_lin: f64,
    /// Grasp rotational stiffness, N·m/rad.
    pub k_rot: f64,
    /// Grasp rotational damping, N·m·s/rad.
    pub d_rot: f64,
    /// Viscous joint friction `b`, N·m·s/rad.
    pub viscous: Vector3<f64>,
    /// Coulomb joint friction `τ_c`, N·m.
    pub coulomb: Vector3<f64>,
    /// Velocity scale of the smoothed Coulomb term, rad/s.
    pub v_coulomb: f64,
    /// Joint torque limits, N·m.
    pub tau_max: Vector3<f64>,
    /// Longest internal RK4 step, s.
    pub h_internal: f64,
    /// Links s0, e1, w1 of the left (0) and right (1) arm.
    pub links: [[LinkData; 3]; 2],
    /// Joint stops and speed limits.
    pub limits: JointLimits,
    /// The grippers have let go: no grasp wrench, the object moves on by itself (docs/model.md §3).
    pub released: bool,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            object_mass: 0.1,
            object_inertia: 1.06e-4,
            k_lin: 2000.0,
            d_lin: 20.0,
            k_rot: 5.0,
            d_rot: 0.05,
            viscous: Vector3::repeat(BAXTER_JOINT_DAMPING),
            coulomb: Vector3::new(1.0, 1.0, 0.3),
            v_coulomb: 0.01,
            tau_max: Vector3::from(BAXTER_TORQUE_LIMIT),
            h_internal: 0.25e-3,
            links: BAXTER_LINKS,
            limits: JointLimits::DEFAULT,
            released: false,
        }
    }
}

/// Declared range of each link parameter: `(FMI name suffix, range)`.
pub const LINK_RANGES: [(&str, RangeInclusive<f64>); 6] = [
    ("length", range::LINK_LENGTH),
    ("offset", range::LINK_OFFSET),
    ("mass", range::LINK_MASS),
    ("com_along", range::LINK_COM_ALONG),
    ("com_lateral", range::LINK_COM_LATERAL),
    ("inertia", range::LINK_INERTIA),
];

/// The values of one link in the order of [`LINK_RANGES`].
pub fn link_values(l: &LinkData) -> [f64; 6] {
    [l.length, l.offset, l.mass, l.com_along, l.com_lateral, l.izz]
}

/// A link from its values in the order of [`LINK_RANGES`] (the inverse of [`link_values`]).
pub fn link_from_values(v: &[f64; 6]) -> LinkData {
    LinkData { length: v[0], offset: v[1], mass: v[2], com_along: v[3], com_lateral: v[4], izz: v[5] }
}

/// An invalid parameter: its FMI name, value and what it must be.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: String,
    pub value: f64,
    pub requirement: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "parameter {} = {} is invalid: it must be {}", self.name, self.value, self.requirement)
    }
}

fn check(name: &str, value: f64, ok: bool, requirement: &str) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError { name: name.to_string(), value, requirement: requirement.to_string() })
    }
}

/// `value` within the declared range `range`.
fn within(name: &str, value: f64, range: &RangeInclusive<f64>) -> Result<(), ParamError> {
    let requirement = format!("in its declared range [{}, {}]", range.start(), range.end());
    check(name, value, range.contains(&value), &requirement)
}

impl PlantParams {
    /// Every parameter within its declared range ([`range`]); names as in the FMU.
    pub fn validate(&self) -> Result<(), ParamError> {
        within("object.mass", self.object_mass, &range::MASS)?;
        within("object.inertia", self.object_inertia, &range::INERTIA)?;
        within("grasp.k_lin", self.k_lin, &range::K_LIN)?;
        within("grasp.d_lin", self.d_lin, &range::D_LIN)?;
        within("grasp.k_rot", self.k_rot, &range::K_ROT)?;
        within("grasp.d_rot", self.d_rot, &range::D_ROT)?;
        for k in 0..3 {
            within(&format!("friction.viscous[{}]", k + 1), self.viscous[k], &range::VISCOUS)?;
            within(&format!("friction.coulomb[{}]", k + 1), self.coulomb[k], &range::COULOMB)?;
            within(&format!("tau_max[{}]", k + 1), self.tau_max[k], &range::TAU_MAX)?;
        }
        within("friction.v_coulomb", self.v_coulomb, &range::V_COULOMB)?;
        within("h_internal", self.h_internal, &range::H_INTERNAL)?;
        for (side, links) in ["left", "right"].iter().zip(&self.links) {
            for (k, link) in links.iter().enumerate() {
                for ((what, r), v) in LINK_RANGES.iter().zip(link_values(link)) {
                    within(&format!("{side}.link{}.{what}", k + 1), v, r)?;
                }
            }
        }
        self.limits.validate()
    }
}

impl JointLimits {
    fn validate(&self) -> Result<(), ParamError> {
        for k in 0..3 {
            within(&format!("limits.q_min[{}]", k + 1), self.q_min[k], &range::Q_LIMIT)?;
            within(&format!("limits.q_max[{}]", k + 1), self.q_max[k], &range::Q_LIMIT)?;
            check(
                &format!("limits.q_min[{}]", k + 1),
                self.q_min[k],
                self.q_min[k] < self.q_max[k],
                "below limits.q_max",
            )?;
            within(&format!("limits.qd_max[{}]", k + 1), self.qd_max[k], &range::QD_MAX)?;
        }
        within("limits.stiffness", self.stiffness, &range::STOP_STIFFNESS)?;
        within("limits.damping", self.damping, &range::STOP_DAMPING)?;
        within("limits.velocity_damping", self.velocity_damping, &range::VELOCITY_DAMPING)
    }
}
