//! The variable table of `BimanualPlant`: the one source of the model
//! description (value reference = index).

use fmi2::{Causality, Unit, VarType, Variable};
use plant::range;
use std::ops::RangeInclusive;

pub const IN_TAU: usize = 0;
pub const OUT_Q: usize = 6;
pub const OUT_QD: usize = 12;
pub const OUT_POSE: usize = 18;
pub const OUT_VELOCITY: usize = 21;
pub const OUT_F: usize = 24;
pub const OUT_TAU_APPLIED: usize = 30;
pub const OUT_ENERGY: usize = 36;
pub const P_POSE0: usize = 37;
pub const P_OBJECT_MASS: usize = 40;
pub const P_OBJECT_INERTIA: usize = 41;
pub const P_K_LIN: usize = 42;
pub const P_D_LIN: usize = 43;
pub const P_K_ROT: usize = 44;
pub const P_D_ROT: usize = 45;
pub const P_VISCOUS: usize = 46;
pub const P_COULOMB: usize = 49;
pub const P_V_COULOMB: usize = 52;
pub const P_TAU_MAX: usize = 53;
pub const P_ENCODER_QUANTIZE: usize = 56;
pub const P_ENCODER_BITS: usize = 57;
pub const P_H_INTERNAL: usize = 58;
pub const P_VELOCITY0: usize = 59;

const fn var(name: &'static str, causality: Causality, unit: &'static str, description: &'static str) -> Variable {
    Variable { name, ty: VarType::Real, causality, start: 0.0, unit, min: None, max: None, description }
}

const fn input(name: &'static str, description: &'static str) -> Variable {
    var(name, Causality::Input, "N.m", description)
}

const fn output(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    var(name, Causality::Output, unit, description)
}

/// A Real parameter with its default and declared range.
const fn param(name: &'static str, start: f64, unit: &'static str, range: RangeInclusive<f64>, description: &'static str) -> Variable {
    let (min, max) = (Some(*range.start()), Some(*range.end()));
    Variable { name, ty: VarType::Real, causality: Causality::Parameter, start, unit, min, max, description }
}

pub static UNITS: [Unit; 14] = [
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0 },
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1 },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0 },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1 },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0 },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0 },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0 },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0 },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1 },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1 },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0 },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0 },
    Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0 },
    Unit { name: "J", kg: 1, m: 2, s: -2, rad: 0 },
];

pub static VARIABLES: [Variable; 62] = [
    input("left.tau[1]", "Commanded torque of left s0 (saturated to tau_max[1] by the plant)"),
    input("left.tau[2]", "Commanded torque of left e1 (saturated to tau_max[2] by the plant)"),
    input("left.tau[3]", "Commanded torque of left w1 (saturated to tau_max[3] by the plant)"),
    input("right.tau[1]", "Commanded torque of right s0 (saturated to tau_max[1] by the plant)"),
    input("right.tau[2]", "Commanded torque of right e1 (saturated to tau_max[2] by the plant)"),
    input("right.tau[3]", "Commanded torque of right w1 (saturated to tau_max[3] by the plant)"),
    output("left.q[1]", "rad", "Measured angle of left s0, q_1,1"),
    output("left.q[2]", "rad", "Measured angle of left e1, q_1,2"),
    output("left.q[3]", "rad", "Measured angle of left w1, q_1,3"),
    output("right.q[1]", "rad", "Measured angle of right s0, q_2,1"),
    output("right.q[2]", "rad", "Measured angle of right e1, q_2,2"),
    output("right.q[3]", "rad", "Measured angle of right w1, q_2,3"),
    output("left.qd[1]", "rad/s", "Velocity of left s0"),
    output("left.qd[2]", "rad/s", "Velocity of left e1"),
    output("left.qd[3]", "rad/s", "Velocity of left w1"),
    output("right.qd[1]", "rad/s", "Velocity of right s0"),
    output("right.qd[2]", "rad/s", "Velocity of right e1"),
    output("right.qd[3]", "rad/s", "Velocity of right w1"),
    output("object.x", "m", "True object position x (world frame)"),
    output("object.y", "m", "True object position y (world frame)"),
    output("object.theta", "rad", "True object heading theta about z"),
    output("object.vx", "m/s", "True object velocity along x"),
    output("object.vy", "m/s", "True object velocity along y"),
    output("object.omega", "rad/s", "True object angular velocity about z"),
    output("left.f[1]", "N", "Internal force f_1 = (F_oe,1 - F_oe,2)/2, eq. (5), x component"),
    output("left.f[2]", "N", "Internal force f_1, y component"),
    output("left.f[3]", "N.m", "Internal force f_1, moment about z at the object origin"),
    output("right.f[1]", "N", "Internal force f_2 = -f_1, x component"),
    output("right.f[2]", "N", "Internal force f_2, y component"),
    output("right.f[3]", "N.m", "Internal force f_2, moment about z at the object origin"),
    output("left.tau_applied[1]", "N.m", "Torque applied at left s0 after saturation"),
    output("left.tau_applied[2]", "N.m", "Torque applied at left e1 after saturation"),
    output("left.tau_applied[3]", "N.m", "Torque applied at left w1 after saturation"),
    output("right.tau_applied[1]", "N.m", "Torque applied at right s0 after saturation"),
    output("right.tau_applied[2]", "N.m", "Torque applied at right e1 after saturation"),
    output("right.tau_applied[3]", "N.m", "Torque applied at right w1 after saturation"),
    output("energy", "J", "Kinetic energy of arms and object plus elastic energy of the grasps"),
    param("object.x0", 0.55, "m", range::POSITION0, "Initial object position x; joints start at its inverse kinematics"),
    param("object.y0", 0.2, "m", range::POSITION0, "Initial object position y"),
    param("object.theta0", 0.2, "rad", range::HEADING0, "Initial object heading"),
    param("object.mass", 0.1, "kg", range::MASS, "Object mass (M_o of eq. (3)), > 0"),
    param("object.inertia", 1.06e-4, "kg.m2", range::INERTIA, "Object inertia about z (M_o of eq. (3)), > 0"),
    param("grasp.k_lin", 2000.0, "N/m", range::K_LIN, "Grasp translational stiffness, > 0"),
    param("grasp.d_lin", 20.0, "N.s/m", range::D_LIN, "Grasp translational damping"),
    param("grasp.k_rot", 5.0, "N.m/rad", range::K_ROT, "Grasp rotational stiffness, > 0"),
    param("grasp.d_rot", 0.05, "N.m.s/rad", range::D_ROT, "Grasp rotational damping"),
    param("friction.viscous[1]", 0.7, "N.m.s/rad", range::VISCOUS, "Viscous friction b of s0 (both arms)"),
    param("friction.viscous[2]", 0.7, "N.m.s/rad", range::VISCOUS, "Viscous friction b of e1 (both arms)"),
    param("friction.viscous[3]", 0.7, "N.m.s/rad", range::VISCOUS, "Viscous friction b of w1 (both arms)"),
    param("friction.coulomb[1]", 1.0, "N.m", range::COULOMB, "Coulomb friction tau_c of s0: tau_c tanh(qd/v_coulomb)"),
    param("friction.coulomb[2]", 1.0, "N.m", range::COULOMB, "Coulomb friction tau_c of e1"),
    param("friction.coulomb[3]", 0.3, "N.m", range::COULOMB, "Coulomb friction tau_c of w1"),
    param("friction.v_coulomb", 0.01, "rad/s", range::V_COULOMB, "Velocity scale of the smoothed Coulomb friction, > 0"),
    param("tau_max[1]", 50.0, "N.m", range::TAU_MAX, "Torque limit of s0 (both arms), > 0"),
    param("tau_max[2]", 50.0, "N.m", range::TAU_MAX, "Torque limit of e1 (both arms), > 0"),
    param("tau_max[3]", 15.0, "N.m", range::TAU_MAX, "Torque limit of w1 (both arms), > 0"),
    Variable {
        name: "encoder.quantize",
        ty: VarType::Boolean,
        causality: Causality::Parameter,
        start: 0.0,
        unit: "",
        min: None,
        max: None,
        description: "Quantize the measured joint angles to the encoder resolution",
    },
    Variable {
        name: "encoder.bits",
        ty: VarType::Integer,
        causality: Causality::Parameter,
        start: 14.0,
        unit: "",
        min: Some(1.0),
        max: Some(31.0),
        description: "Encoder resolution in bits per turn (Baxter: 14)",
    },
    param("h_internal", 0.25e-3, "s", range::H_INTERNAL, "Longest internal RK4 step; each communication step is split into equal substeps"),
    param("object.vx0", 0.0, "m/s", range::VELOCITY0, "Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)"),
    param("object.vy0", 0.0, "m/s", range::VELOCITY0, "Initial object velocity along y"),
    param("object.omega0", 0.0, "rad/s", range::OMEGA0, "Initial object angular velocity about z"),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The index constants point at the variables they name.
    #[test]
    fn indices_match_names() {
        for (i, side) in ["left", "right"].iter().enumerate() {
            for k in 0..3 {
                let at = |base: usize, what: &str| {
                    assert_eq!(VARIABLES[base + 3 * i + k].name, format!("{side}.{what}[{}]", k + 1));
                };
                at(IN_TAU, "tau");
                at(OUT_Q, "q");
                at(OUT_QD, "qd");
                at(OUT_F, "f");
                at(OUT_TAU_APPLIED, "tau_applied");
            }
        }
        let names = |base: usize, n: usize| VARIABLES[base..base + n].iter().map(|v| v.name).collect::<Vec<_>>();
        assert_eq!(names(OUT_POSE, 3), ["object.x", "object.y", "object.theta"]);
        assert_eq!(names(OUT_VELOCITY, 3), ["object.vx", "object.vy", "object.omega"]);
        assert_eq!(names(P_POSE0, 3), ["object.x0", "object.y0", "object.theta0"]);
        assert_eq!(names(P_VELOCITY0, 3), ["object.vx0", "object.vy0", "object.omega0"]);
        assert_eq!(names(P_VISCOUS, 3)[0], "friction.viscous[1]");
        assert_eq!(names(P_COULOMB, 3)[2], "friction.coulomb[3]");
        assert_eq!(names(P_TAU_MAX, 3)[0], "tau_max[1]");
        for (vr, name) in [
            (OUT_ENERGY, "energy"),
            (P_OBJECT_MASS, "object.mass"),
            (P_OBJECT_INERTIA, "object.inertia"),
            (P_K_LIN, "grasp.k_lin"),
            (P_D_LIN, "grasp.d_lin"),
            (P_K_ROT, "grasp.k_rot"),
            (P_D_ROT, "grasp.d_rot"),
            (P_V_COULOMB, "friction.v_coulomb"),
            (P_ENCODER_QUANTIZE, "encoder.quantize"),
            (P_ENCODER_BITS, "encoder.bits"),
            (P_H_INTERNAL, "h_internal"),
        ] {
            assert_eq!(VARIABLES[vr].name, name);
        }
    }

    /// Parameter start values are the plant crate's defaults.
    #[test]
    fn defaults_match_plant_crate() {
        let p = plant::PlantParams::default();
        let starts: Vec<f64> = VARIABLES.iter().map(|v| v.start).collect();
        let got = crate::BimanualPlant::params_from(&starts);
        assert_eq!(got, p);
    }
}
