//! The desired object pose x_d(t) of the task, eq. (45) (docs/model.md §6),
//! with its analytic first and second time derivatives: the model of the
//! `CircleReference` FMU, and the reference of the workspace's tests.
//!
//! With ω = 2π / `period`, centre (c_x, c_y), amplitudes (a_x, a_y) and the
//! constant heading θ_d:
//!
//! | `shape` | x_d | y_d |
//! |---|---|---|
//! | circle, eq. (45) | c_x + a_x sin ωt | c_y + a_y cos ωt |
//! | line along x | c_x + a_x sin ωt | c_y |
//! | figure-eight | c_x + a_x sin ωt | c_y + a_y sin 2ωt |

use std::f64::consts::PI;

/// Path of the reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Line,
    FigureEight,
}

/// The parameters of the reference: centre and amplitudes in m, period in s,
/// heading in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    pub centre: [f64; 2],
    pub amplitude: [f64; 2],
    pub period: f64,
    pub heading: f64,
    pub shape: Shape,
}

/// x_d, dx_d/dt, d2x_d/dt2 at one time.
pub type Reference = [[f64; 3]; 3];

impl Path {
    /// The circle of eq. (45) (docs/model.md §6): centre (0.65, 0) m,
    /// amplitudes (0.10, 0.12) m, period 5 s, heading 0.
    pub const CIRCLE: Path =
        Path { centre: [0.65, 0.0], amplitude: [0.10, 0.12], period: 5.0, heading: 0.0, shape: Shape::Circle };

    /// The reference at time `t` (table of the crate doc).
    pub fn at(&self, t: f64) -> Reference {
        let w = 2.0 * PI / self.period;
        let ([cx, cy], [ax, ay]) = (self.centre, self.amplitude);
        let (s, c) = (w * t).sin_cos();
        let (y, vy, ay_) = match self.shape {
            Shape::Circle => (cy + ay * c, -ay * w * s, -ay * w * w * c),
            Shape::Line => (cy, 0.0, 0.0),
            Shape::FigureEight => {
                let (s2, c2) = (2.0 * w * t).sin_cos();
                (cy + ay * s2, 2.0 * ay * w * c2, -4.0 * ay * w * w * s2)
            }
        };
        [[cx + ax * s, y, self.heading], [ax * w * c, vy, 0.0], [-ax * w * w * s, ay_, 0.0]]
    }
}
