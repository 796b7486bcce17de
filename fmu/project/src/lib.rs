//! What every FMU of this project declares alike, passed to the FMI layer
//! through [`fmi_layer::Model`]: the authorship and licence of the model
//! descriptions, the one unit catalogue, and the component labels of joint
//! vectors and object poses.

use fmi_layer::{About, Unit};

/// `author`, `copyright` and `license` of every model description (the
/// workspace's licence).
pub const ABOUT: About = About {
    author: "The GANN bimanual FMU authors",
    copyright: "Copyright (c) 2026 The GANN bimanual FMU authors",
    license: "MIT",
};

/// Component labels of a joint vector (s0, e1, w1).
pub const JOINTS: [&str; 3] = ["s0", "e1", "w1"];
/// Component labels of an object pose (x, y, θ).
pub const POSE: [&str; 3] = ["x", "y", "theta"];

/// The unit catalogue of every FMU, in the order of the descriptions'
/// `<UnitDefinitions>`: a description defines the units its variables use
/// (and `s`, the unit of FMI 3.0 time).
pub const UNITS: &[Unit] = &[
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("rad", 0, 0, 0, 1),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("m/s2", 0, 1, -2, 0),
    Unit::new("rad/s2", 0, 0, -2, 1),
    Unit::new("1/s", 0, 0, -1, 0),
    Unit::new("1/s2", 0, 0, -2, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("kg", 1, 0, 0, 0),
    Unit::new("kg.m2", 1, 2, 0, 0),
    Unit::new("N", 1, 1, -2, 0),
    Unit::new("N.m", 1, 2, -2, 0),
    Unit::new("N/s", 1, 1, -3, 0),
    Unit::new("N.m/s", 1, 2, -3, 0),
    Unit::new("J", 1, 2, -2, 0),
    Unit::new("N/m", 1, 0, -2, 0),
    Unit::new("N.s/m", 1, 0, -1, 0),
    Unit::new("N.m/rad", 1, 2, -2, -1),
    Unit::new("N.m.s/rad", 1, 2, -1, -1),
    Unit::new("N.m.s2/rad", 1, 2, 0, -1),
    Unit::new("N.m.s2/rad2", 1, 2, 0, -2),
    Unit::new("N.m.rad/s", 1, 2, -3, 1),
];

/// `DefaultExperiment stopTime` of every FMU: the circle task's 20 s.
pub const DEFAULT_STOP_TIME: f64 = 20.0;
/// `DefaultExperiment stepSize` of every FMU: 1 ms.
pub const DEFAULT_STEP: f64 = 1e-3;
