//! Plant parameters (docs/model.md §3–§4, `docs/uncertainty.md`), declared
//! once in [`PARAMS`], and their validation. Error messages name each
//! parameter by its FMI variable name (docs/variables.md), so the FMU can
//! report them verbatim.

use kinematics::{
    LinkData, BAXTER_JOINT_DAMPING, BAXTER_LINKS, BAXTER_POSITION_LIMIT, BAXTER_TORQUE_LIMIT, BAXTER_VELOCITY_LIMIT,
};
use nalgebra::Vector3;
pub use paramtable::ParamError;
use paramtable::{place, Param};
use std::f64::consts::{PI, TAU};

const JOINTS: [&str; 3] = ["s0", "e1", "w1"];
/// The paper symbol of the joint stops and speed limits.
const LIMITS: &str = "- (plant model: joint stops and speed limits)";

/// The table of [`PARAMS`]: the `head` entries, then for each `(arm, i, k,
/// joint, span)` the six parameters `<arm>.link<k>.*` of link `k` of arm `i`
/// (1 left, 2 right, as in the paper), which starts at joint `joint` and
/// spans `span`, then the `tail` entries.
macro_rules! with_links {
    (
        head: [$($head:expr,)*]
        links: [$(($arm:literal, $i:literal, $k:literal, $joint:literal, $span:literal),)*]
        tail: [$($tail:expr,)*]
    ) => {
        &[
            $($head,)*
            $(
                Param::real(concat!($arm, ".link", $k, ".length"), 1, &["m"], 1e-3..=2.0, place!(PlantSetup, params.links[$i - 1][$k - 1].length))
                    .doc(concat!("p_", $i, "(q_", $i, "), eq. (1); M_", $i, ", C_", $i, ", eq. (2)"), concat!("Link vector of ", $arm, " link ", $k, " (", $span, "), component along the link heading, > 0")),
                Param::real(concat!($arm, ".link", $k, ".offset"), 1, &["m"], -1.0..=1.0, place!(PlantSetup, params.links[$i - 1][$k - 1].offset))
                    .doc(concat!("p_", $i, "(q_", $i, "), eq. (1); M_", $i, ", C_", $i, ", eq. (2)"), concat!("Link vector of ", $arm, " link ", $k, ", lateral component (to the left of the heading)")),
                Param::real(concat!($arm, ".link", $k, ".mass"), 1, &["kg"], 1e-3..=200.0, place!(PlantSetup, params.links[$i - 1][$k - 1].mass))
                    .doc(concat!("M_", $i, ", C_", $i, ", eq. (2)"), concat!("Mass of ", $arm, " link ", $k, " (in M_i of eq. (2)), > 0")),
                Param::real(concat!($arm, ".link", $k, ".com_along"), 1, &["m"], -2.0..=2.0, place!(PlantSetup, params.links[$i - 1][$k - 1].com_along))
                    .doc(concat!("M_", $i, ", C_", $i, ", eq. (2)"), concat!("Centre of mass of ", $arm, " link ", $k, " from joint ", $joint, ", along the heading")),
                Param::real(concat!($arm, ".link", $k, ".com_lateral"), 1, &["m"], -1.0..=1.0, place!(PlantSetup, params.links[$i - 1][$k - 1].com_lateral))
                    .doc(concat!("M_", $i, ", C_", $i, ", eq. (2)"), concat!("Centre of mass of ", $arm, " link ", $k, " from joint ", $joint, ", lateral")),
                Param::real(concat!($arm, ".link", $k, ".inertia"), 1, &["kg.m2"], 1e-6..=50.0, place!(PlantSetup, params.links[$i - 1][$k - 1].izz))
                    .doc(concat!("M_", $i, ", eq. (2)"), concat!("Inertia of ", $arm, " link ", $k, " about its centre of mass (z), > 0")),
            )*
            $($tail,)*
        ]
    };
}

/// Every parameter of the `BimanualPlant` FMU, declared once: FMI name,
/// size, unit, allowed values, paper symbol, description and its place in
/// [`PlantSetup`]. The FMU's variables, its value mappings and the range
/// checks of [`PlantParams::validate`] are derived from it. Each range (FMI
/// `min` / `max`, both inclusive, SI units) is a physical bound for two
/// planar Baxter arms, wide enough for studies and narrow enough that no
/// intermediate result of a step overflows (docs/reliability.md, "Declared
/// ranges"); the relations between parameters are [`PlantParams::validate`]'s.
pub const PARAMS: &[Param<PlantSetup>] = with_links! {
    head: [
        // Where two Baxter arms can hold an object.
        Param::real("object.x0", 1, &["m"], -2.0..=2.0, place!(PlantSetup, x0.x)).doc("x(0)", "Initial object position x; joints start at its inverse kinematics"),
        Param::real("object.y0", 1, &["m"], -2.0..=2.0, place!(PlantSetup, x0.y)).doc("x(0)", "Initial object position y"),
        Param::real("object.theta0", 1, &["rad"], -PI..=PI, place!(PlantSetup, x0.z)).doc("x(0)", "Initial object heading"),
        // 5 g to twice Baxter's two-arm payload. Lighter objects on the default
        // grasp are unstable under RK4 at the default `h_internal` (the floor
        // that runs is 3.6 g, docs/reliability.md).
        Param::real("object.mass", 1, &["kg"], 5e-3..=10.0, place!(PlantSetup, params.object_mass)).doc("M_o, eq. (3)", "Object mass (M_o of eq. (3)), > 0"),
        // The floor that runs at the default grasp and `h_internal` is 1.7e-5.
        Param::real("object.inertia", 1, &["kg.m2"], 2.5e-5..=1.0, place!(PlantSetup, params.object_inertia)).doc("M_o, eq. (3)", "Object inertia about z (M_o of eq. (3)), > 0"),
        Param::real("grasp.k_lin", 1, &["N/m"], 1.0..=1e6, place!(PlantSetup, params.k_lin)).doc("- (plant model: compliant grasp)", "Grasp translational stiffness, > 0"),
        // Up to 226 runs at the default `h_internal`.
        Param::real("grasp.d_lin", 1, &["N.s/m"], 0.0..=150.0, place!(PlantSetup, params.d_lin)).doc("-", "Grasp translational damping"),
        Param::real("grasp.k_rot", 1, &["N.m/rad"], 1e-3..=1e4, place!(PlantSetup, params.k_rot)).doc("-", "Grasp rotational stiffness, > 0"),
        // Up to 0.54 runs at the default `h_internal`.
        Param::real("grasp.d_rot", 1, &["N.m.s/rad"], 0.0..=0.35, place!(PlantSetup, params.d_rot)).doc("-", "Grasp rotational damping"),
        Param::real("friction.viscous", 3, &["N.m.s/rad"], 0.0..=100.0, place!(PlantSetup, params.viscous)).labels(&JOINTS).doc("- (plant model: joint friction)", "Viscous friction b of {c} (both arms)"),
        Param::real("friction.coulomb", 3, &["N.m"], 0.0..=100.0, place!(PlantSetup, params.coulomb)).labels(&JOINTS).doc("-", "Coulomb friction tau_c of {c}: tau_c tanh(qd/v_coulomb)"),
        Param::real("friction.v_coulomb", 1, &["rad/s"], 1e-4..=10.0, place!(PlantSetup, params.v_coulomb)).doc("-", "Velocity scale of the smoothed Coulomb friction, > 0"),
        Param::real("tau_max", 3, &["N.m"], 1e-3..=1e3, place!(PlantSetup, params.tau_max)).labels(&JOINTS).doc("-", "Torque limit of {c} (both arms), > 0"),
        Param::boolean("encoder.quantize", place!(PlantSetup, encoder.quantize)).doc("-", "Quantize the measured joint angles to the encoder resolution"),
        Param::integer("encoder.bits", 1.0..=31.0, place!(PlantSetup, encoder.bits)).doc("-", "Encoder resolution in bits per turn (Baxter: 14)"),
        // The RK4 step: 2 ms is unstable on the defaults.
        Param::real("h_internal", 1, &["s"], 1e-6..=1e-3, place!(PlantSetup, params.h_internal)).doc("-", "Longest internal RK4 step; each communication step is split into equal substeps"),
        // Above any speed Baxter's joints reach.
        Param::real("object.vx0", 1, &["m/s"], -10.0..=10.0, place!(PlantSetup, v0.x)).doc("ẋ(0)", "Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)"),
        Param::real("object.vy0", 1, &["m/s"], -10.0..=10.0, place!(PlantSetup, v0.y)).doc("ẋ(0)", "Initial object velocity along y"),
        Param::real("object.omega0", 1, &["rad/s"], -20.0..=20.0, place!(PlantSetup, v0.z)).doc("ẋ(0)", "Initial object angular velocity about z"),
    ]
    // Uncertainty: link geometry and inertia per arm and link (docs/model.md §2).
    links: [
        ("left", 1, 1, "s0", "s0 to e1"),
        ("left", 1, 2, "e1", "e1 to w1"),
        ("left", 1, 3, "w1", "w1 to the grasp point"),
        ("right", 2, 1, "s0", "s0 to e1"),
        ("right", 2, 2, "e1", "e1 to w1"),
        ("right", 2, 3, "w1", "w1 to the grasp point"),
    ]
    tail: [
        Param::boolean("limits.position", place!(PlantSetup, params.limits.position)).doc(LIMITS, "Enforce the joint position limits limits.q_min/q_max with a stiff, damped stop (off: no stop)"),
        Param::boolean("limits.velocity", place!(PlantSetup, params.limits.velocity)).doc(LIMITS, "Brake joints faster than limits.qd_max (off: no speed limit)"),
        // One turn either way.
        Param::real("limits.q_min", 3, &["rad"], -TAU..=TAU, place!(PlantSetup, params.limits.q_min)).labels(&JOINTS).doc(LIMITS, "Lower position limit of {c} (both arms; URDF)"),
        Param::real("limits.q_max", 3, &["rad"], -TAU..=TAU, place!(PlantSetup, params.limits.q_max)).labels(&JOINTS).doc(LIMITS, "Upper position limit of {c} (both arms; URDF), > limits.q_min[{k}]"),
        Param::real("limits.qd_max", 3, &["rad/s"], 1e-3..=100.0, place!(PlantSetup, params.limits.qd_max)).labels(&JOINTS).doc(LIMITS, "Speed limit of {c} (both arms; URDF), > 0"),
        Param::real("limits.stiffness", 1, &["N.m/rad"], 1.0..=1e6, place!(PlantSetup, params.limits.stiffness)).doc(LIMITS, "Stiffness of the position stops, > 0"),
        Param::real("limits.damping", 1, &["N.m.s/rad"], 0.0..=1e3, place!(PlantSetup, params.limits.damping)).doc(LIMITS, "Damping of the position stops while in contact"),
        Param::real("limits.velocity_damping", 1, &["N.m.s/rad"], 1e-3..=1e3, place!(PlantSetup, params.limits.velocity_damping)).doc(LIMITS, "Braking torque per rad/s of speed above limits.qd_max, > 0"),
        Param::boolean("grasp.released", place!(PlantSetup, params.released)).doc("- (plant model: the grasp let go, docs/engines.md §3)", "The grippers have let go: no grasp wrench, the object moves on by itself (off: held)"),
    ]
};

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

/// The joint encoders: whether the measured angles are quantized, and to
/// what resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoder {
    pub quantize: bool,
    /// Resolution in bits per turn.
    pub bits: u32,
}

impl Encoder {
    /// The resolution in bits if quantization is on.
    pub fn bits(&self) -> Option<u32> {
        self.quantize.then_some(self.bits)
    }
}

/// Every parameter of the `BimanualPlant` FMU ([`PARAMS`]): the plant's, the
/// object's initial motion (the arms start at its inverse kinematics, moving
/// with it) and the encoders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantSetup {
    pub params: PlantParams,
    /// Initial object pose (x, y, θ), m, m, rad.
    pub x0: Vector3<f64>,
    /// Initial object velocity (ẋ, ẏ, θ̇), m/s, m/s, rad/s.
    pub v0: Vector3<f64>,
    pub encoder: Encoder,
}

impl Default for PlantSetup {
    /// The default plant holding the object at the start of the circle task
    /// (docs/model.md §6), at rest; Baxter's 14-bit encoders, quantization off.
    fn default() -> Self {
        PlantSetup {
            params: PlantParams::default(),
            x0: Vector3::new(0.55, 0.2, 0.2),
            v0: Vector3::zeros(),
            encoder: Encoder { quantize: false, bits: kinematics::BAXTER_ENCODER_BITS },
        }
    }
}

impl PlantParams {
    /// Every parameter within its declared values ([`PARAMS`]; the table's
    /// initial motion and encoder at their defaults), then the relations
    /// between them. The error names the first offending parameter by its
    /// FMI name, with its value.
    pub fn validate(&self) -> Result<(), ParamError> {
        paramtable::check(PARAMS, &PlantSetup { params: *self, ..PlantSetup::default() })?;
        let l = &self.limits;
        for k in 0..3 {
            if l.q_min[k] >= l.q_max[k] {
                return Err(ParamError::new(format!("limits.q_min[{}]", k + 1), l.q_min[k], "below limits.q_max"));
            }
        }
        Ok(())
    }
}
