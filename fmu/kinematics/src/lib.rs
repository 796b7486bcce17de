//! Planar kinematics and dynamics of a 3-joint serial arm that holds an object
//! rigidly (paper eq. (1)-(2), docs/model.md §2–§3).
//!
//! Angles are absolute link headings `psi_k = psi_0 + sum_{j<=k} s_j q_j`. Every
//! quantity is computed from one [`ChainState`], so the plant and the
//! controller share the same code and the same Baxter data.

mod baxter;
mod chain;

pub use baxter::{
    baxter_left, baxter_right, LinkData, BAXTER_ENCODER_BITS, BAXTER_JOINT_DAMPING, BAXTER_LINKS,
    BAXTER_POSITION_LIMIT, BAXTER_TORQUE_LIMIT, BAXTER_VELOCITY_LIMIT,
};
pub use chain::{ChainState, IkError, Link, ObjectMotion, PlanarArm};

use nalgebra::{Matrix2, Vector2};

/// The width of one tick of a joint encoder with `bits` per turn (clamped
/// to 1..=31), rad: the plant quantises the angles it reports to it, and the
/// controller's estimate between ticks stays within it (docs/model.md §7.7).
pub fn encoder_tick(bits: u32) -> f64 {
    std::f64::consts::TAU / f64::from(bits.clamp(1, 31)).exp2()
}

/// Rotation by `angle` in the plane.
#[inline]
pub fn rot(angle: f64) -> Matrix2<f64> {
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// `v` turned by +90 degrees: `d/dpsi (R(psi) v) = perp(R(psi) v)`.
#[inline]
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// Planar cross product `a x b` (z component).
#[inline]
pub fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Angle wrapped to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if r <= -std::f64::consts::PI {
        r + two_pi
    } else {
        r
    }
}
