//! Baxter data of docs/model.md §2 (from baxter_description's URDF), in the
//! horizontal-plane pose of the paper's experiment.

use crate::chain::{Link, PlanarArm};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::FRAC_PI_2;
use std::f64::consts::FRAC_PI_4;

/// Joint torque limits of s0, e1, w1 (N·m).
pub const BAXTER_TORQUE_LIMIT: [f64; 3] = [50.0, 50.0, 15.0];
/// Joint velocity limits of s0, e1, w1 (rad/s).
pub const BAXTER_VELOCITY_LIMIT: [f64; 3] = [1.5, 1.5, 4.0];
/// URDF viscous joint damping (N·m·s/rad).
pub const BAXTER_JOINT_DAMPING: f64 = 0.7;
/// Resolution of the joint encoders, bits per turn.
pub const BAXTER_ENCODER_BITS: u32 = 14;
/// Joint position limits `[lower, upper]` of s0, e1, w1 (rad), the same for both arms.
#[allow(clippy::approx_constant)] // -1.5708 is the URDF's w1 limit as published, not π/2
pub const BAXTER_POSITION_LIMIT: [[f64; 3]; 2] = [[-1.70168, -0.05, -1.5708], [1.70168, 2.618, 2.094]];

/// One link as plain numbers in its own frame (x along the heading, y to the
/// left of it): the form in which the plant exposes it as parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkData {
    /// Component of the link vector (joint to next joint or grasp point) along the heading, m.
    pub length: f64,
    /// Lateral component of the link vector, m.
    pub offset: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass from the joint, along the heading, m.
    pub com_along: f64,
    /// Centre of mass from the joint, lateral, m.
    pub com_lateral: f64,
    /// Inertia about the centre of mass, kg·m².
    pub izz: f64,
}

impl LinkData {
    /// The chain's [`Link`] with these numbers.
    pub const fn link(&self) -> Link {
        Link {
            vector: Vector2::new(self.length, self.offset),
            mass: self.mass,
            com: Vector2::new(self.com_along, self.com_lateral),
            izz: self.izz,
        }
    }
}

/// `side = +1` for the left arm, `-1` for the right arm: the right arm's links are
/// the left arm's mirrored about their headings.
const fn baxter_links(side: f64) -> [LinkData; 3] {
    [
        LinkData {
            length: 0.43342,
            offset: -side * 0.069,
            mass: 13.24024,
            com_along: 0.15579,
            com_lateral: 0.0,
            izz: 0.367794,
        },
        LinkData {
            length: 0.37429,
            offset: -side * 0.010,
            mass: 4.31891,
            com_along: 0.13900,
            com_lateral: 0.0,
            izz: 0.076794,
        },
        LinkData {
            length: 0.254525,
            offset: 0.0,
            mass: 2.15237,
            com_along: 0.08619,
            com_lateral: -side * 0.00651,
            izz: 0.011053,
        },
    ]
}

/// Links s0, e1, w1 of Baxter's left arm (index 0) and right arm (index 1).
pub const BAXTER_LINKS: [[LinkData; 3]; 2] = [baxter_links(1.0), baxter_links(-1.0)];

/// `side = +1` for the left arm, `-1` for the right arm: the right arm is the
/// left arm mirrored about the x axis.
fn baxter_arm(side: f64) -> PlanarArm {
    let [lower, upper] = BAXTER_POSITION_LIMIT;
    PlanarArm {
        base: Vector2::new(0.064027, side * 0.259027),
        heading_offset: side * FRAC_PI_4,
        joint_signs: Vector3::new(1.0, -side, -side),
        links: baxter_links(side).map(|l| l.link()),
        grasp_point: Vector2::new(0.0, side * 0.05),
        grip_heading: -side * FRAC_PI_2,
        elbow_positive: true,
        q_min: Vector3::from(lower),
        q_max: Vector3::from(upper),
    }
}

/// Baxter's left arm (s0, e1, w1) holding the object at its +y grasp point.
pub fn baxter_left() -> PlanarArm {
    baxter_arm(1.0)
}

/// Baxter's right arm (s0, e1, w1) holding the object at its -y grasp point.
pub fn baxter_right() -> PlanarArm {
    baxter_arm(-1.0)
}
