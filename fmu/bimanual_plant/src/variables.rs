//! The declaration of `BimanualPlant`'s variables: the one source of its
//! value references, of the layer's get/set tables and of its FMI 2.0 and
//! FMI 3.0 model descriptions (see `fmi_layer::Variable`). The inputs and
//! outputs are declared here; the parameters are the table [`plant::PARAMS`]
//! (name, size, unit, range, description, default from
//! [`plant::PlantSetup::default`]), declared after them. Add an input or
//! output here (one line) and a parameter to the table, and read or write it
//! in `lib.rs` with [`fmi_layer::vr!`].

use fmi_layer::{input, output, Variable};
use plant::PARAMS;
use project::JOINTS;

const FORCE: [&str; 3] = ["x force", "y force", "moment about z at the object origin"];

/// The inputs and outputs of `BimanualPlant`.
const IO: &[Variable] = &[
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
];

/// The variables of `BimanualPlant`, in value-reference order: the inputs
/// and outputs, then the parameters.
pub const VARIABLES: &[Variable] = &fmi_layer::params::declaration::<_, { IO.len() + PARAMS.len() }>(IO, PARAMS);

#[cfg(test)]
mod tests {
    use plant::PlantSetup;

    /// Parameter start values are the plant crate's defaults, read back
    /// through the table's places.
    #[test]
    fn defaults_match_plant_crate() {
        let got = crate::BimanualPlant::setup_from(&fmi_layer::start_values::<crate::BimanualPlant>());
        assert_eq!(got, Ok(PlantSetup::default()));
    }
}
