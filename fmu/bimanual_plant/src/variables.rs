//! The declaration of `BimanualPlant`'s variables: the one source of its
//! value references, of the layer's get/set tables and of its FMI 2.0 and
//! FMI 3.0 model descriptions (see `fmi2::Variable`). Add a variable here
//! (one line) and read or write it in `lib.rs` with [`vr!`].

use fmi2::{input, output, param, variable, Causality, VarType, Variable, JOINTS};
use kinematics::BAXTER_TORQUE_LIMIT;
use plant::PlantParams;
use std::f64::consts::PI;

/// Value reference of the first scalar of a variable, checked at compile time.
#[macro_export]
macro_rules! vr {
    ($name:literal) => {
        const { fmi2::value_reference($crate::VARIABLES, $name) }
    };
}

fn d() -> PlantParams {
    PlantParams::default()
}

const FORCE: [&str; 3] = ["x force", "y force", "moment about z at the object origin"];

/// The variables of `BimanualPlant`, in value-reference order.
pub const VARIABLES: &[Variable] = &[
    input("left.tau", 3, &["N.m"], "Commanded torque of left {c} (saturated to tau_max[{k}] by the plant)").labels(&JOINTS),
    input("right.tau", 3, &["N.m"], "Commanded torque of right {c} (saturated to tau_max[{k}] by the plant)").labels(&JOINTS),
    output("left.q", 3, &["rad"], "Measured angle of left {c}, q_1,{k}").labels(&JOINTS),
    output("right.q", 3, &["rad"], "Measured angle of right {c}, q_2,{k}").labels(&JOINTS),
    output("left.qd", 3, &["rad/s"], "Velocity of left {c}").labels(&JOINTS),
    output("right.qd", 3, &["rad/s"], "Velocity of right {c}").labels(&JOINTS),
    output("object.x", 1, &["m"], "True object position x (world frame)"),
    output("object.y", 1, &["m"], "True object position y (world frame)"),
    output("object.theta", 1, &["rad"], "True object heading theta about z"),
    output("object.vx", 1, &["m/s"], "True object velocity along x"),
    output("object.vy", 1, &["m/s"], "True object velocity along y"),
    output("object.omega", 1, &["rad/s"], "True object angular velocity about z"),
    output("left.f", 3, &["N", "N", "N.m"], "Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), {c} (N, N, N.m)").labels(&FORCE),
    output("right.f", 3, &["N", "N", "N.m"], "Internal force f_2 = -f_1, {c} (N, N, N.m)").labels(&FORCE),
    output("left.tau_applied", 3, &["N.m"], "Torque applied at left {c} after saturation").labels(&JOINTS).feedthrough("left.tau"),
    output("right.tau_applied", 3, &["N.m"], "Torque applied at right {c} after saturation").labels(&JOINTS).feedthrough("right.tau"),
    output("energy", 1, &["J"], "Kinetic energy of arms and object plus elastic energy of the grasps"),
    param("object.x0", 1, &["m"], |_| 0.55, "Initial object position x; joints start at its inverse kinematics"),
    param("object.y0", 1, &["m"], |_| 0.2, "Initial object position y"),
    param("object.theta0", 1, &["rad"], |_| 0.2, "Initial object heading").min(-PI).max(PI),
    param("object.mass", 1, &["kg"], |_| d().object_mass, "Object mass (M_o of eq. (3)), > 0").min(0.0),
    param("object.inertia", 1, &["kg.m2"], |_| d().object_inertia, "Object inertia about z (M_o of eq. (3)), > 0").min(0.0),
    param("grasp.k_lin", 1, &["N/m"], |_| d().k_lin, "Grasp translational stiffness, > 0").min(0.0),
    param("grasp.d_lin", 1, &["N.s/m"], |_| d().d_lin, "Grasp translational damping").min(0.0),
    param("grasp.k_rot", 1, &["N.m/rad"], |_| d().k_rot, "Grasp rotational stiffness, > 0").min(0.0),
    param("grasp.d_rot", 1, &["N.m.s/rad"], |_| d().d_rot, "Grasp rotational damping").min(0.0),
    param("friction.viscous", 3, &["N.m.s/rad"], |k| d().viscous[k], "Viscous friction b of {c} (both arms)").labels(&JOINTS).min(0.0),
    param("friction.coulomb", 3, &["N.m"], |k| d().coulomb[k], "Coulomb friction tau_c of {c}: tau_c tanh(qd/v_coulomb)").labels(&JOINTS).min(0.0),
    param("friction.v_coulomb", 1, &["rad/s"], |_| d().v_coulomb, "Velocity scale of the smoothed Coulomb friction, > 0").min(0.0),
    param("tau_max", 3, &["N.m"], |k| BAXTER_TORQUE_LIMIT[k], "Torque limit of {c} (both arms), > 0").labels(&JOINTS).min(0.0),
    variable("encoder.quantize", VarType::Boolean, Causality::Parameter, 1, &[], "Quantize the measured joint angles to the encoder resolution"),
    variable("encoder.bits", VarType::Integer, Causality::Parameter, 1, &[], "Encoder resolution in bits per turn (Baxter: 14)").start(|_| 14.0).min(1.0).max(31.0),
    param("h_internal", 1, &["s"], |_| d().h_internal, "Longest internal RK4 step; each communication step is split into equal substeps").min(1e-6).max(0.01),
    param("object.vx0", 1, &["m/s"], |_| 0.0, "Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)"),
    param("object.vy0", 1, &["m/s"], |_| 0.0, "Initial object velocity along y"),
    param("object.omega0", 1, &["rad/s"], |_| 0.0, "Initial object angular velocity about z"),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Parameter start values are the plant crate's defaults.
    #[test]
    fn defaults_match_plant_crate() {
        let got = crate::BimanualPlant::params_from(&fmi2::start_values::<crate::BimanualPlant>());
        assert_eq!(got, PlantParams::default());
    }
}
