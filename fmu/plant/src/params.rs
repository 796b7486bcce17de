//! Plant parameters (docs/model.md §3–§4, `docs/uncertainty.md`) and their validation.

use kinematics::{LinkData, BAXTER_JOINT_DAMPING, BAXTER_LINKS, BAXTER_POSITION_LIMIT, BAXTER_TORQUE_LIMIT, BAXTER_VELOCITY_LIMIT};
use nalgebra::Vector3;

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
        }
    }
}

/// Range of a link parameter: `(FMI name suffix, minimum, maximum, minimum allowed)`.
/// Mass, inertia and length must be strictly above their minimum, zero.
pub const LINK_RANGES: [(&str, f64, f64, bool); 6] = [
    ("length", 0.0, 2.0, false),
    ("offset", -1.0, 1.0, true),
    ("mass", 0.0, 200.0, false),
    ("com_along", -2.0, 2.0, true),
    ("com_lateral", -1.0, 1.0, true),
    ("inertia", 0.0, 50.0, false),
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

impl PlantParams {
    /// Every parameter finite and physical; names as in the FMU.
    pub fn validate(&self) -> Result<(), ParamError> {
        const POS: &str = "positive";
        const NONNEG: &str = "non-negative";
        check("object.mass", self.object_mass, self.object_mass > 0.0, POS)?;
        check("object.inertia", self.object_inertia, self.object_inertia > 0.0, POS)?;
        check("grasp.k_lin", self.k_lin, self.k_lin > 0.0, POS)?;
        check("grasp.d_lin", self.d_lin, self.d_lin >= 0.0, NONNEG)?;
        check("grasp.k_rot", self.k_rot, self.k_rot > 0.0, POS)?;
        check("grasp.d_rot", self.d_rot, self.d_rot >= 0.0, NONNEG)?;
        for k in 0..3 {
            check(&format!("friction.viscous[{}]", k + 1), self.viscous[k], self.viscous[k] >= 0.0, NONNEG)?;
            check(&format!("friction.coulomb[{}]", k + 1), self.coulomb[k], self.coulomb[k] >= 0.0, NONNEG)?;
            check(&format!("tau_max[{}]", k + 1), self.tau_max[k], self.tau_max[k] > 0.0, POS)?;
        }
        check("friction.v_coulomb", self.v_coulomb, self.v_coulomb > 0.0, POS)?;
        check("h_internal", self.h_internal, self.h_internal > 0.0 && self.h_internal <= 0.01, "in (0, 0.01] s")?;
        for (side, links) in ["left", "right"].iter().zip(&self.links) {
            for (k, link) in links.iter().enumerate() {
                for ((what, lo, hi, closed), v) in LINK_RANGES.iter().zip(link_values(link)) {
                    let ok = (if *closed { v >= *lo } else { v > *lo }) && v <= *hi;
                    let requirement = if *closed { format!("in [{lo}, {hi}]") } else { format!("positive and at most {hi}") };
                    check(&format!("{side}.link{}.{what}", k + 1), v, ok, &requirement)?;
                }
            }
        }
        self.limits.validate()
    }
}

impl JointLimits {
    fn validate(&self) -> Result<(), ParamError> {
        for k in 0..3 {
            check(&format!("limits.q_min[{}]", k + 1), self.q_min[k], self.q_min[k] < self.q_max[k], "below limits.q_max")?;
            check(&format!("limits.q_max[{}]", k + 1), self.q_max[k], true, "finite")?;
            check(&format!("limits.qd_max[{}]", k + 1), self.qd_max[k], self.qd_max[k] > 0.0, "positive")?;
        }
        check("limits.stiffness", self.stiffness, self.stiffness > 0.0, "positive")?;
        check("limits.damping", self.damping, self.damping >= 0.0, "non-negative")?;
        check("limits.velocity_damping", self.velocity_damping, self.velocity_damping > 0.0, "positive")
    }
}
