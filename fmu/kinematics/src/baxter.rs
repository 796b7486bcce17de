//! Baxter data of SPEC section 2 (from baxter_description's URDF), in the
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

/// `side = +1` for the left arm, `-1` for the right arm: the right arm is the
/// left arm mirrored about the x axis.
#[allow(clippy::approx_constant)] // -1.5708 is the URDF's w1 limit as published, not π/2
fn baxter_arm(side: f64) -> PlanarArm {
    PlanarArm {
        base: Vector2::new(0.064027, side * 0.259027),
        heading_offset: side * FRAC_PI_4,
        joint_signs: Vector3::new(1.0, -side, -side),
        links: [
            Link {
                vector: Vector2::new(0.43342, -side * 0.069),
                mass: 13.24024,
                com: Vector2::new(0.15579, 0.0),
                izz: 0.367794,
            },
            Link {
                vector: Vector2::new(0.37429, -side * 0.010),
                mass: 4.31891,
                com: Vector2::new(0.13900, 0.0),
                izz: 0.076794,
            },
            Link {
                vector: Vector2::new(0.254525, 0.0),
                mass: 2.15237,
                com: Vector2::new(0.08619, -side * 0.00651),
                izz: 0.011053,
            },
        ],
        grasp_point: Vector2::new(0.0, side * 0.05),
        grip_heading: -side * FRAC_PI_2,
        elbow_positive: true,
        q_min: Vector3::new(-1.70168, -0.05, -1.5708),
        q_max: Vector3::new(1.70168, 2.618, 2.094),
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
