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
//!
//! The parameters are declared once, in [`PARAMS`].

pub use paramtable::ParamError;
use paramtable::{place, Param};
use std::f64::consts::PI;
use std::ops::RangeInclusive;

/// Any real number (the FMI layer admits only finite ones).
const ANY: RangeInclusive<f64> = f64::NEG_INFINITY..=f64::INFINITY;

/// Every parameter of the reference (the `CircleReference` FMU), declared
/// once: FMI name, size, unit, allowed values, paper symbol, description and
/// its place in [`Path`]. The FMU's variables, its value mapping and the
/// range checks of [`Path::validate`] are derived from it; defaults are
/// [`Path::CIRCLE`].
#[rustfmt::skip]
pub const PARAMS: &[Param<Path>] = &[
    Param::real("centre.x", 1, &["m"], ANY, place!(Path, centre[0])).doc("centre of eq. (45)", "Centre c_x of the path"),
    Param::real("centre.y", 1, &["m"], ANY, place!(Path, centre[1])).doc("centre of eq. (45)", "Centre c_y of the path"),
    Param::real("amplitude.x", 1, &["m"], ANY, place!(Path, amplitude[0])).doc("amplitude of eq. (45)", "Amplitude a_x along x"),
    Param::real("amplitude.y", 1, &["m"], ANY, place!(Path, amplitude[1])).doc("amplitude of eq. (45)", "Amplitude a_y along y (unused by the line)"),
    // Positive and finite: the strict bounds are [`Path::validate`]'s (a range includes its ends).
    Param::real("period", 1, &["s"], 0.0..=f64::INFINITY, place!(Path, period)).doc("2π/ω of eq. (45)", "Period 2 pi / omega of one lap, > 0"),
    Param::real("heading", 1, &["rad"], -PI..=PI, place!(Path, heading)).doc("θ_d of eq. (45)", "Constant desired heading theta_d"),
    Param::choice("shape", Shape::CHOICE, place!(Path, shape)).doc("- (eq. (45) is shape 0)", "0 = circle of eq. (45), 1 = line along x, 2 = figure-eight (y = c_y + a_y sin 2 omega t)"),
];

/// Path of the reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Line,
    FigureEight,
}

paramtable::choice!(Shape = "Shape" for "shape" {
    Circle: "circle", "the circle of eq. (45)",
    Line: "line", "a line along x",
    FigureEight: "figure_eight", "a figure-eight, y = c_y + a_y sin 2 omega t",
});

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

impl Default for Path {
    fn default() -> Self {
        Path::CIRCLE
    }
}

/// x_d, dx_d/dt, d2x_d/dt2 at one time.
pub type Reference = [[f64; 3]; 3];

impl Path {
    /// The circle of eq. (45) (docs/model.md §6): centre (0.65, 0) m,
    /// amplitudes (0.10, 0.12) m, period 5 s, heading 0.
    pub const CIRCLE: Path =
        Path { centre: [0.65, 0.0], amplitude: [0.10, 0.12], period: 5.0, heading: 0.0, shape: Shape::Circle };

    /// Every parameter within its declared values ([`PARAMS`]), and the
    /// period finite and positive; the error names the first that is not.
    pub fn validate(&self) -> Result<(), ParamError> {
        paramtable::check(PARAMS, self)?;
        if !(self.period > 0.0 && self.period.is_finite()) {
            return Err(ParamError::new("period", self.period, "finite and > 0"));
        }
        Ok(())
    }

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
