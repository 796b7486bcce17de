//! Plant parameters (SPEC sections 3-4) and their validation.

use kinematics::{BAXTER_JOINT_DAMPING, BAXTER_TORQUE_LIMIT};
use nalgebra::Vector3;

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
        }
    }
}

/// An invalid parameter: its FMI name, value and what it must be.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: String,
    pub value: f64,
    pub requirement: &'static str,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "parameter {} = {} is invalid: it must be {}", self.name, self.value, self.requirement)
    }
}

fn check(name: &str, value: f64, ok: bool, requirement: &'static str) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError { name: name.to_string(), value, requirement })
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
        check("h_internal", self.h_internal, self.h_internal > 0.0 && self.h_internal <= 0.01, "in (0, 0.01] s")
    }
}
