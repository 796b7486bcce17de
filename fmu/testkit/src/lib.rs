//! Test and research support of the workspace, never shipped (a
//! dev-dependency of the crates' tests and benchmarks only): the circle task's
//! reference of eq. (45) and the closed loop of the GANN controller with the
//! plant (docs/model.md §6). Its `examples/` are the research closed loops in
//! pure Rust: `circle` (the task per mode), `force_loop` (the internal-force
//! options and an unshipped momentum observer of the grasp wrench,
//! docs/internal_force.md §3) and `sweep` (step, coupling and plant variants,
//! docs/robustness.md).
//!
//! The reference is the `CircleReference` FMU's own model ([`Path::CIRCLE`]
//! of the `reference` crate), so the tests and the product cannot drift apart.
//! The FMU crates themselves are not linked here: their exported C symbols
//! would clash in a test binary of another FMU crate.
//!
//! `kinematics` and `gann` list this crate as a dev-dependency although it
//! depends on them: their integration tests and benchmarks link the one copy
//! of each crate, but a unit test inside their `src/` would see a second copy
//! of their types, so only their `tests/` and `benches/` use it.

mod closed_loop;
pub mod metrics;

pub use closed_loop::{ClosedLoop, Coupling, Step};
pub use reference::Path;

use nalgebra::Vector3;

/// Initial object pose (x, y, θ) of the circle task, at rest (docs/model.md §6), m, m, rad.
pub fn start_pose() -> Vector3<f64> {
    Vector3::new(0.55, 0.2, 0.2)
}

/// `[x_d, ẋ_d, ẍ_d]` of the circle of eq. (45) at `t`, as the
/// `CircleReference` FMU outputs it with its default parameters.
pub fn circle(t: f64) -> [Vector3<f64>; 3] {
    Path::CIRCLE.at(t).map(Vector3::from)
}
