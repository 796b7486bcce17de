//! Plant parameters (SPEC sections 3-4) and their validation.

use kinematics::{BAXTER_JOINT_DAMPING, BAXTER_TORQUE_LIMIT};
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
    /// `object.mass`, kg: a gram to twice Baxter's two-arm payload.
    pub const MASS: R = 1e-3..=10.0;
    /// `object.inertia`, kg·m².
    pub const INERTIA: R = 1e-7..=1.0;
    /// `grasp.k_lin`, N/m.
    pub const K_LIN: R = 1.0..=1e6;
    /// `grasp.d_lin`, N·s/m.
    pub const D_LIN: R = 0.0..=1e4;
    /// `grasp.k_rot`, N·m/rad.
    pub const K_ROT: R = 1e-3..=1e4;
    /// `grasp.d_rot`, N·m·s/rad.
    pub const D_ROT: R = 0.0..=100.0;
    /// `friction.viscous`, N·m·s/rad.
    pub const VISCOUS: R = 0.0..=100.0;
    /// `friction.coulomb`, N·m.
    pub const COULOMB: R = 0.0..=100.0;
    /// `friction.v_coulomb`, rad/s.
    pub const V_COULOMB: R = 1e-4..=10.0;
    /// `tau_max`, N·m.
    pub const TAU_MAX: R = 1e-3..=1e3;
    /// `h_internal`, s: the RK4 step.
    pub const H_INTERNAL: R = 1e-6..=1e-2;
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
    pub range: RangeInclusive<f64>,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "parameter {} = {} is invalid: it must be in its declared range [{}, {}]",
            self.name,
            self.value,
            self.range.start(),
            self.range.end()
        )
    }
}

fn check(name: &str, value: f64, range: RangeInclusive<f64>) -> Result<(), ParamError> {
    if range.contains(&value) {
        Ok(())
    } else {
        Err(ParamError { name: name.to_string(), value, range })
    }
}

impl PlantParams {
    /// Every parameter within its declared range ([`range`]); names as in the FMU.
    pub fn validate(&self) -> Result<(), ParamError> {
        check("object.mass", self.object_mass, range::MASS)?;
        check("object.inertia", self.object_inertia, range::INERTIA)?;
        check("grasp.k_lin", self.k_lin, range::K_LIN)?;
        check("grasp.d_lin", self.d_lin, range::D_LIN)?;
        check("grasp.k_rot", self.k_rot, range::K_ROT)?;
        check("grasp.d_rot", self.d_rot, range::D_ROT)?;
        for k in 0..3 {
            check(&format!("friction.viscous[{}]", k + 1), self.viscous[k], range::VISCOUS)?;
            check(&format!("friction.coulomb[{}]", k + 1), self.coulomb[k], range::COULOMB)?;
            check(&format!("tau_max[{}]", k + 1), self.tau_max[k], range::TAU_MAX)?;
        }
        check("friction.v_coulomb", self.v_coulomb, range::V_COULOMB)?;
        check("h_internal", self.h_internal, range::H_INTERNAL)
    }
}
