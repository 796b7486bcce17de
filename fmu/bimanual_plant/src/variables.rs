//! The declaration of `BimanualPlant`'s variables: the one source of its
//! value references, of the layer's get/set tables and of its FMI 2.0 and
//! FMI 3.0 model descriptions (see `fmi_layer::Variable`). Add a variable here
//! (one line) and read or write it in `lib.rs` with [`fmi_layer::vr!`].

use fmi_layer::{input, output, param, variable, Causality, VarType, Variable};
use kinematics::{BAXTER_LINKS, BAXTER_POSITION_LIMIT, BAXTER_TORQUE_LIMIT, BAXTER_VELOCITY_LIMIT};
use plant::{range, JointLimits, PlantParams};
use project::JOINTS;

fn d() -> PlantParams {
    PlantParams::default()
}

const FORCE: [&str; 3] = ["x force", "y force", "moment about z at the object origin"];

/// The variables of `BimanualPlant`, in value-reference order.
pub const VARIABLES: &[Variable] = &[
    input("left.tau", 3, &["N.m"], "Commanded torque of left {c} (saturated to tau_max[{k}] by the plant)")
        .labels(&JOINTS),
    input("right.tau", 3, &["N.m"], "Commanded torque of right {c} (saturated to tau_max[{k}] by the plant)")
        .labels(&JOINTS),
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
    output("left.f", 3, &["N", "N", "N.m"], "Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), {c} (N, N, N.m)")
        .labels(&FORCE),
    output("right.f", 3, &["N", "N", "N.m"], "Internal force f_2 = -f_1, {c} (N, N, N.m)").labels(&FORCE),
    output("left.tau_applied", 3, &["N.m"], "Torque applied at left {c} after saturation")
        .labels(&JOINTS)
        .feedthrough("left.tau"),
    output("right.tau_applied", 3, &["N.m"], "Torque applied at right {c} after saturation")
        .labels(&JOINTS)
        .feedthrough("right.tau"),
    output("energy", 1, &["J"], "Kinetic energy of arms and object plus elastic energy of the grasps"),
    param("object.x0", 1, &["m"], |_| 0.55, "Initial object position x; joints start at its inverse kinematics")
        .range(&range::POSITION0),
    param("object.y0", 1, &["m"], |_| 0.2, "Initial object position y").range(&range::POSITION0),
    param("object.theta0", 1, &["rad"], |_| 0.2, "Initial object heading").range(&range::HEADING0),
    param("object.mass", 1, &["kg"], |_| d().object_mass, "Object mass (M_o of eq. (3)), > 0").range(&range::MASS),
    param("object.inertia", 1, &["kg.m2"], |_| d().object_inertia, "Object inertia about z (M_o of eq. (3)), > 0")
        .range(&range::INERTIA),
    param("grasp.k_lin", 1, &["N/m"], |_| d().k_lin, "Grasp translational stiffness, > 0").range(&range::K_LIN),
    param("grasp.d_lin", 1, &["N.s/m"], |_| d().d_lin, "Grasp translational damping").range(&range::D_LIN),
    param("grasp.k_rot", 1, &["N.m/rad"], |_| d().k_rot, "Grasp rotational stiffness, > 0").range(&range::K_ROT),
    param("grasp.d_rot", 1, &["N.m.s/rad"], |_| d().d_rot, "Grasp rotational damping").range(&range::D_ROT),
    param("friction.viscous", 3, &["N.m.s/rad"], |k| d().viscous[k], "Viscous friction b of {c} (both arms)")
        .labels(&JOINTS)
        .range(&range::VISCOUS),
    param(
        "friction.coulomb",
        3,
        &["N.m"],
        |k| d().coulomb[k],
        "Coulomb friction tau_c of {c}: tau_c tanh(qd/v_coulomb)",
    )
    .labels(&JOINTS)
    .range(&range::COULOMB),
    param(
        "friction.v_coulomb",
        1,
        &["rad/s"],
        |_| d().v_coulomb,
        "Velocity scale of the smoothed Coulomb friction, > 0",
    )
    .range(&range::V_COULOMB),
    param("tau_max", 3, &["N.m"], |k| BAXTER_TORQUE_LIMIT[k], "Torque limit of {c} (both arms), > 0")
        .labels(&JOINTS)
        .range(&range::TAU_MAX),
    variable(
        "encoder.quantize",
        VarType::Boolean,
        Causality::Parameter,
        1,
        &[],
        "Quantize the measured joint angles to the encoder resolution",
    ),
    variable(
        "encoder.bits",
        VarType::Integer,
        Causality::Parameter,
        1,
        &[],
        "Encoder resolution in bits per turn (Baxter: 14)",
    )
    .start(|_| 14.0)
    .min(1.0)
    .max(31.0),
    param(
        "h_internal",
        1,
        &["s"],
        |_| d().h_internal,
        "Longest internal RK4 step; each communication step is split into equal substeps",
    )
    .range(&range::H_INTERNAL),
    param(
        "object.vx0",
        1,
        &["m/s"],
        |_| 0.0,
        "Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)",
    )
    .range(&range::VELOCITY0),
    param("object.vy0", 1, &["m/s"], |_| 0.0, "Initial object velocity along y").range(&range::VELOCITY0),
    param("object.omega0", 1, &["rad/s"], |_| 0.0, "Initial object angular velocity about z").range(&range::OMEGA0),
    // Uncertainty: link geometry and inertia per arm and link (docs/model.md §2), joint limits
    param(
        "left.link1.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][0].length,
        "Link vector of left link 1 (s0 to e1), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "left.link1.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][0].offset,
        "Link vector of left link 1, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("left.link1.mass", 1, &["kg"], |_| BAXTER_LINKS[0][0].mass, "Mass of left link 1 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "left.link1.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][0].com_along,
        "Centre of mass of left link 1 from joint s0, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "left.link1.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][0].com_lateral,
        "Centre of mass of left link 1 from joint s0, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "left.link1.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[0][0].izz,
        "Inertia of left link 1 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    param(
        "left.link2.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][1].length,
        "Link vector of left link 2 (e1 to w1), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "left.link2.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][1].offset,
        "Link vector of left link 2, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("left.link2.mass", 1, &["kg"], |_| BAXTER_LINKS[0][1].mass, "Mass of left link 2 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "left.link2.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][1].com_along,
        "Centre of mass of left link 2 from joint e1, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "left.link2.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][1].com_lateral,
        "Centre of mass of left link 2 from joint e1, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "left.link2.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[0][1].izz,
        "Inertia of left link 2 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    param(
        "left.link3.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][2].length,
        "Link vector of left link 3 (w1 to the grasp point), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "left.link3.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][2].offset,
        "Link vector of left link 3, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("left.link3.mass", 1, &["kg"], |_| BAXTER_LINKS[0][2].mass, "Mass of left link 3 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "left.link3.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][2].com_along,
        "Centre of mass of left link 3 from joint w1, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "left.link3.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[0][2].com_lateral,
        "Centre of mass of left link 3 from joint w1, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "left.link3.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[0][2].izz,
        "Inertia of left link 3 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    param(
        "right.link1.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][0].length,
        "Link vector of right link 1 (s0 to e1), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "right.link1.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][0].offset,
        "Link vector of right link 1, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("right.link1.mass", 1, &["kg"], |_| BAXTER_LINKS[1][0].mass, "Mass of right link 1 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "right.link1.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][0].com_along,
        "Centre of mass of right link 1 from joint s0, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "right.link1.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][0].com_lateral,
        "Centre of mass of right link 1 from joint s0, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "right.link1.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[1][0].izz,
        "Inertia of right link 1 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    param(
        "right.link2.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][1].length,
        "Link vector of right link 2 (e1 to w1), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "right.link2.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][1].offset,
        "Link vector of right link 2, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("right.link2.mass", 1, &["kg"], |_| BAXTER_LINKS[1][1].mass, "Mass of right link 2 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "right.link2.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][1].com_along,
        "Centre of mass of right link 2 from joint e1, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "right.link2.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][1].com_lateral,
        "Centre of mass of right link 2 from joint e1, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "right.link2.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[1][1].izz,
        "Inertia of right link 2 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    param(
        "right.link3.length",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][2].length,
        "Link vector of right link 3 (w1 to the grasp point), component along the link heading, > 0",
    )
    .range(&range::LINK_LENGTH),
    param(
        "right.link3.offset",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][2].offset,
        "Link vector of right link 3, lateral component (to the left of the heading)",
    )
    .range(&range::LINK_OFFSET),
    param("right.link3.mass", 1, &["kg"], |_| BAXTER_LINKS[1][2].mass, "Mass of right link 3 (in M_i of eq. (2)), > 0")
        .range(&range::LINK_MASS),
    param(
        "right.link3.com_along",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][2].com_along,
        "Centre of mass of right link 3 from joint w1, along the heading",
    )
    .range(&range::LINK_COM_ALONG),
    param(
        "right.link3.com_lateral",
        1,
        &["m"],
        |_| BAXTER_LINKS[1][2].com_lateral,
        "Centre of mass of right link 3 from joint w1, lateral",
    )
    .range(&range::LINK_COM_LATERAL),
    param(
        "right.link3.inertia",
        1,
        &["kg.m2"],
        |_| BAXTER_LINKS[1][2].izz,
        "Inertia of right link 3 about its centre of mass (z), > 0",
    )
    .range(&range::LINK_INERTIA),
    variable(
        "limits.position",
        VarType::Boolean,
        Causality::Parameter,
        1,
        &[],
        "Enforce the joint position limits limits.q_min/q_max with a stiff, damped stop (off: no stop)",
    ),
    variable(
        "limits.velocity",
        VarType::Boolean,
        Causality::Parameter,
        1,
        &[],
        "Brake joints faster than limits.qd_max (off: no speed limit)",
    ),
    param(
        "limits.q_min",
        3,
        &["rad"],
        |k| BAXTER_POSITION_LIMIT[0][k],
        "Lower position limit of {c} (both arms; URDF)",
    )
    .labels(&JOINTS)
    .range(&range::Q_LIMIT),
    param(
        "limits.q_max",
        3,
        &["rad"],
        |k| BAXTER_POSITION_LIMIT[1][k],
        "Upper position limit of {c} (both arms; URDF), > limits.q_min[{k}]",
    )
    .labels(&JOINTS)
    .range(&range::Q_LIMIT),
    param("limits.qd_max", 3, &["rad/s"], |k| BAXTER_VELOCITY_LIMIT[k], "Speed limit of {c} (both arms; URDF), > 0")
        .labels(&JOINTS)
        .range(&range::QD_MAX),
    param(
        "limits.stiffness",
        1,
        &["N.m/rad"],
        |_| JointLimits::DEFAULT.stiffness,
        "Stiffness of the position stops, > 0",
    )
    .range(&range::STOP_STIFFNESS),
    param(
        "limits.damping",
        1,
        &["N.m.s/rad"],
        |_| JointLimits::DEFAULT.damping,
        "Damping of the position stops while in contact",
    )
    .range(&range::STOP_DAMPING),
    param(
        "limits.velocity_damping",
        1,
        &["N.m.s/rad"],
        |_| JointLimits::DEFAULT.velocity_damping,
        "Braking torque per rad/s of speed above limits.qd_max, > 0",
    )
    .range(&range::VELOCITY_DAMPING),
    variable(
        "grasp.released",
        VarType::Boolean,
        Causality::Parameter,
        1,
        &[],
        "The grippers have let go: no grasp wrench, the object moves on by itself (off: held)",
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Parameter start values are the plant crate's defaults.
    #[test]
    fn defaults_match_plant_crate() {
        let got = crate::BimanualPlant::params_from(&fmi_layer::start_values::<crate::BimanualPlant>());
        assert_eq!(got, PlantParams::default());
    }
}
