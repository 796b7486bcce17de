//! The variable table of `BimanualPlant`: the one source of the model
//! description (value reference = index).

use fmi2::{Causality, Unit, VarType, Variable};
use kinematics::{BAXTER_LINKS, BAXTER_POSITION_LIMIT, BAXTER_VELOCITY_LIMIT};
use plant::JointLimits;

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
/// Link parameters: arm (left, right) × link (1..3) × the fields of [`plant::LINK_RANGES`].
pub const P_LINKS: usize = 62;
pub const P_LIMITS_POSITION: usize = 98;
pub const P_LIMITS_VELOCITY: usize = 99;
pub const P_LIMITS_Q_MIN: usize = 100;
pub const P_LIMITS_Q_MAX: usize = 103;
pub const P_LIMITS_QD_MAX: usize = 106;
pub const P_LIMITS_STIFFNESS: usize = 109;
pub const P_LIMITS_DAMPING: usize = 110;
pub const P_LIMITS_VELOCITY_DAMPING: usize = 111;
/// Number of parameters per link.
pub const LINK_FIELDS: usize = 6;

const fn var(name: &'static str, causality: Causality, unit: &'static str, description: &'static str) -> Variable {
    Variable { name, ty: VarType::Real, causality, start: 0.0, unit, min: None, max: None, description }
}

const fn input(name: &'static str, description: &'static str) -> Variable {
    var(name, Causality::Input, "N.m", description)
}

const fn output(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    var(name, Causality::Output, unit, description)
}

/// A Real parameter with its default and range.
const fn param(name: &'static str, start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>, description: &'static str) -> Variable {
    Variable { name, ty: VarType::Real, causality: Causality::Parameter, start, unit, min, max, description }
}

const POS: Option<f64> = Some(0.0);

/// A Boolean parameter, off by default.
const fn switch(name: &'static str, description: &'static str) -> Variable {
    Variable { name, ty: VarType::Boolean, causality: Causality::Parameter, start: 0.0, unit: "", min: None, max: None, description }
}

/// The six parameters of each link, in the order of [`plant::LINK_RANGES`]
/// (ranges as there; the plant validates them again).
macro_rules! link_params {
    ($(($arm:literal, $i:literal, $k:literal, $link:literal, $joint:literal, $to:literal)),* $(,)?) => {
        [$(
            param(concat!($arm, ".link", $link, ".length"), BAXTER_LINKS[$i][$k].length, "m", POS, Some(2.0),
                concat!("Link vector of ", $arm, " link ", $link, " (", $joint, " to ", $to, "), component along the link heading, > 0")),
            param(concat!($arm, ".link", $link, ".offset"), BAXTER_LINKS[$i][$k].offset, "m", Some(-1.0), Some(1.0),
                concat!("Link vector of ", $arm, " link ", $link, ", lateral component (to the left of the heading)")),
            param(concat!($arm, ".link", $link, ".mass"), BAXTER_LINKS[$i][$k].mass, "kg", POS, Some(200.0),
                concat!("Mass of ", $arm, " link ", $link, " (in M_i of eq. (2)), > 0")),
            param(concat!($arm, ".link", $link, ".com_along"), BAXTER_LINKS[$i][$k].com_along, "m", Some(-2.0), Some(2.0),
                concat!("Centre of mass of ", $arm, " link ", $link, " from joint ", $joint, ", along the heading")),
            param(concat!($arm, ".link", $link, ".com_lateral"), BAXTER_LINKS[$i][$k].com_lateral, "m", Some(-1.0), Some(1.0),
                concat!("Centre of mass of ", $arm, " link ", $link, " from joint ", $joint, ", lateral")),
            param(concat!($arm, ".link", $link, ".inertia"), BAXTER_LINKS[$i][$k].izz, "kg.m2", POS, Some(50.0),
                concat!("Inertia of ", $arm, " link ", $link, " about its centre of mass (z), > 0")),
        )*]
    };
}

const LINKS: [Variable; 36] = link_params![
    ("left", 0, 0, "1", "s0", "e1"),
    ("left", 0, 1, "2", "e1", "w1"),
    ("left", 0, 2, "3", "w1", "the grasp point"),
    ("right", 1, 0, "1", "s0", "e1"),
    ("right", 1, 1, "2", "e1", "w1"),
    ("right", 1, 2, "3", "w1", "the grasp point"),
];

const DEFAULT_LIMITS: JointLimits = JointLimits::DEFAULT;

const LIMITS: [Variable; 14] = [
    switch("limits.position", "Enforce the joint position limits limits.q_min/q_max with a stiff, damped stop (off: no stop)"),
    switch("limits.velocity", "Brake joints faster than limits.qd_max (off: no speed limit)"),
    param("limits.q_min[1]", BAXTER_POSITION_LIMIT[0][0], "rad", None, None, "Lower position limit of s0 (both arms; URDF)"),
    param("limits.q_min[2]", BAXTER_POSITION_LIMIT[0][1], "rad", None, None, "Lower position limit of e1 (both arms; URDF)"),
    param("limits.q_min[3]", BAXTER_POSITION_LIMIT[0][2], "rad", None, None, "Lower position limit of w1 (both arms; URDF)"),
    param("limits.q_max[1]", BAXTER_POSITION_LIMIT[1][0], "rad", None, None, "Upper position limit of s0 (both arms; URDF), > limits.q_min[1]"),
    param("limits.q_max[2]", BAXTER_POSITION_LIMIT[1][1], "rad", None, None, "Upper position limit of e1 (both arms; URDF), > limits.q_min[2]"),
    param("limits.q_max[3]", BAXTER_POSITION_LIMIT[1][2], "rad", None, None, "Upper position limit of w1 (both arms; URDF), > limits.q_min[3]"),
    param("limits.qd_max[1]", BAXTER_VELOCITY_LIMIT[0], "rad/s", POS, None, "Speed limit of s0 (both arms; URDF), > 0"),
    param("limits.qd_max[2]", BAXTER_VELOCITY_LIMIT[1], "rad/s", POS, None, "Speed limit of e1 (both arms; URDF), > 0"),
    param("limits.qd_max[3]", BAXTER_VELOCITY_LIMIT[2], "rad/s", POS, None, "Speed limit of w1 (both arms; URDF), > 0"),
    param("limits.stiffness", DEFAULT_LIMITS.stiffness, "N.m/rad", POS, Some(1.0e6), "Stiffness of the position stops, > 0"),
    param("limits.damping", DEFAULT_LIMITS.damping, "N.m.s/rad", POS, Some(1.0e3), "Damping of the position stops while in contact"),
    param(
        "limits.velocity_damping",
        DEFAULT_LIMITS.velocity_damping,
        "N.m.s/rad",
        POS,
        Some(1.0e3),
        "Braking torque per rad/s of speed above limits.qd_max, > 0",
    ),
];

/// `N` variables: `base`, then `links`, then `limits`.
const fn concat<const N: usize>(base: &[Variable], links: &[Variable], limits: &[Variable]) -> [Variable; N] {
    let mut out = [base[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = if i < base.len() {
            base[i]
        } else if i < base.len() + links.len() {
            links[i - base.len()]
        } else {
            limits[i - base.len() - links.len()]
        };
        i += 1;
    }
    out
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

const BASE: [Variable; 62] = [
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
    param("object.x0", 0.55, "m", None, None, "Initial object position x; joints start at its inverse kinematics"),
    param("object.y0", 0.2, "m", None, None, "Initial object position y"),
    param("object.theta0", 0.2, "rad", Some(-std::f64::consts::PI), Some(std::f64::consts::PI), "Initial object heading"),
    param("object.mass", 0.1, "kg", POS, None, "Object mass (M_o of eq. (3)), > 0"),
    param("object.inertia", 1.06e-4, "kg.m2", POS, None, "Object inertia about z (M_o of eq. (3)), > 0"),
    param("grasp.k_lin", 2000.0, "N/m", POS, None, "Grasp translational stiffness, > 0"),
    param("grasp.d_lin", 20.0, "N.s/m", POS, None, "Grasp translational damping"),
    param("grasp.k_rot", 5.0, "N.m/rad", POS, None, "Grasp rotational stiffness, > 0"),
    param("grasp.d_rot", 0.05, "N.m.s/rad", POS, None, "Grasp rotational damping"),
    param("friction.viscous[1]", 0.7, "N.m.s/rad", POS, None, "Viscous friction b of s0 (both arms)"),
    param("friction.viscous[2]", 0.7, "N.m.s/rad", POS, None, "Viscous friction b of e1 (both arms)"),
    param("friction.viscous[3]", 0.7, "N.m.s/rad", POS, None, "Viscous friction b of w1 (both arms)"),
    param("friction.coulomb[1]", 1.0, "N.m", POS, None, "Coulomb friction tau_c of s0: tau_c tanh(qd/v_coulomb)"),
    param("friction.coulomb[2]", 1.0, "N.m", POS, None, "Coulomb friction tau_c of e1"),
    param("friction.coulomb[3]", 0.3, "N.m", POS, None, "Coulomb friction tau_c of w1"),
    param("friction.v_coulomb", 0.01, "rad/s", POS, None, "Velocity scale of the smoothed Coulomb friction, > 0"),
    param("tau_max[1]", 50.0, "N.m", POS, None, "Torque limit of s0 (both arms), > 0"),
    param("tau_max[2]", 50.0, "N.m", POS, None, "Torque limit of e1 (both arms), > 0"),
    param("tau_max[3]", 15.0, "N.m", POS, None, "Torque limit of w1 (both arms), > 0"),
    switch("encoder.quantize", "Quantize the measured joint angles to the encoder resolution"),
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
    param("h_internal", 0.25e-3, "s", Some(1e-6), Some(0.01), "Longest internal RK4 step; each communication step is split into equal substeps"),
    param("object.vx0", 0.0, "m/s", None, None, "Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)"),
    param("object.vy0", 0.0, "m/s", None, None, "Initial object velocity along y"),
    param("object.omega0", 0.0, "rad/s", None, None, "Initial object angular velocity about z"),
];

pub static VARIABLES: [Variable; 112] = concat(&BASE, &LINKS, &LIMITS);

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
        for (i, side) in ["left", "right"].iter().enumerate() {
            for k in 0..3 {
                for (f, (what, ..)) in plant::LINK_RANGES.iter().enumerate() {
                    let vr = P_LINKS + LINK_FIELDS * (3 * i + k) + f;
                    assert_eq!(VARIABLES[vr].name, format!("{side}.link{}.{what}", k + 1));
                }
            }
        }
        assert_eq!(P_LINKS + 2 * 3 * LINK_FIELDS, P_LIMITS_POSITION);
        assert_eq!(names(P_LIMITS_Q_MIN, 3)[0], "limits.q_min[1]");
        assert_eq!(names(P_LIMITS_Q_MAX, 3)[2], "limits.q_max[3]");
        assert_eq!(names(P_LIMITS_QD_MAX, 3)[1], "limits.qd_max[2]");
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
            (P_LIMITS_POSITION, "limits.position"),
            (P_LIMITS_VELOCITY, "limits.velocity"),
            (P_LIMITS_STIFFNESS, "limits.stiffness"),
            (P_LIMITS_DAMPING, "limits.damping"),
            (P_LIMITS_VELOCITY_DAMPING, "limits.velocity_damping"),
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
