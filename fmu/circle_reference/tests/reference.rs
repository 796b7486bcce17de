//! The reference FMU: eq. (45) and its derivatives, the time convention
//! (outputs at the end of the step), the shapes, the reviewed model
//! descriptions and parameter symbols.

use fmi_layer::{Log, LogLevel, Model};
use CircleReference::{CircleReference as Cr, Path, Shape, VARIABLES};

struct NoLog;
impl Log for NoLog {
    fn log(&mut self, _: LogLevel, _: &str) {}
}

fn vr(name: &str) -> usize {
    fmi_layer::value_reference(VARIABLES, name)
}

fn outputs(values: &[f64]) -> [[f64; 3]; 3] {
    ["xd", "xd_dot", "xd_ddot"].map(|n| [0, 1, 2].map(|k| values[vr(n) + k]))
}

#[test]
fn circle_of_eq_45_at_the_end_of_each_step() {
    let mut values = fmi_layer::start_values::<Cr>();
    let mut m = Cr::new();
    m.initialize(&mut values, 0.0, &mut NoLog).unwrap();
    // t = 0: x = (0.65, 0.12, 0), dx/dt = (a_x w, 0, 0), d2x/dt2 = (0, -a_y w^2, 0).
    let w = 2.0 * std::f64::consts::PI / 5.0;
    let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
    let [x, v, a] = outputs(&values);
    assert!(close(x, [0.65, 0.12, 0.0]) && close(v, [0.1 * w, 0.0, 0.0]) && close(a, [0.0, -0.12 * w * w, 0.0]));
    // After the step from 0 to 1.25 s (a quarter lap): x_d(1.25) = (0.75, 0, 0).
    m.do_step(&mut values, 0.0, 1.25, &mut NoLog).unwrap();
    let [x, v, a] = outputs(&values);
    assert!(close(x, [0.75, 0.0, 0.0]), "{x:?}");
    assert!(close(v, [0.0, -0.12 * w, 0.0]), "{v:?}");
    assert!(close(a, [-0.1 * w * w, 0.0, 0.0]), "{a:?}");
}

/// The derivatives are those of the pose: central differences agree.
#[test]
fn derivatives_match_finite_differences_for_every_shape() {
    for shape in [Shape::Circle, Shape::Line, Shape::FigureEight] {
        let p = Path { centre: [0.6, -0.1], amplitude: [0.1, 0.05], period: 3.0, heading: 0.3, shape };
        for t in [0.0, 0.4, 1.7, 2.9] {
            let d = 1e-5;
            let (minus, now, plus) = (p.at(t - d), p.at(t), p.at(t + d));
            for k in 0..3 {
                for order in 0..2 {
                    let fd = (plus[order][k] - minus[order][k]) / (2.0 * d);
                    assert!((fd - now[order + 1][k]).abs() < 1e-6, "{shape:?} t = {t} order {order} k = {k}");
                }
            }
            assert_eq!(now[0][2], 0.3);
        }
    }
    let eight =
        Path { centre: [0.0, 0.0], amplitude: [1.0, 1.0], period: 4.0, heading: 0.0, shape: Shape::FigureEight };
    assert!((eight.at(0.5)[0][1] - 1.0).abs() < 1e-15, "y = sin(2 w t) peaks at t = T/8");
    let line = Path { shape: Shape::Line, ..eight };
    assert_eq!(line.at(0.7)[0][1], 0.0);
}

#[test]
fn bad_parameters_are_named() {
    let mut values = fmi_layer::start_values::<Cr>();
    values[vr("period")] = 0.0;
    let e = Cr::new().initialize(&mut values, 0.0, &mut NoLog).unwrap_err();
    assert!(e.contains("period = 0"), "{e}");
}

#[test]
fn model_descriptions_are_current() {
    fmi_layer::validate_variables::<Cr>().unwrap();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::check_reviewed_copies::<Cr>(dir.as_ref()).unwrap();
}

#[test]
fn parameter_symbols_are_current() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::params::check_reviewed_symbols::<Cr, _>(dir.as_ref(), CircleReference::PARAMS).unwrap();
}

/// The parameters' defaults are the circle of eq. (45), `Path::CIRCLE`: the
/// FMU outputs what the workspace's tests use as the reference.
#[test]
fn defaults_are_the_circle_of_eq_45() {
    let mut values = fmi_layer::start_values::<Cr>();
    let mut m = Cr::new();
    m.initialize(&mut values, 0.7, &mut NoLog).unwrap();
    assert_eq!(outputs(&values), Path::CIRCLE.at(0.7));
    assert_eq!(Path::CIRCLE.shape, Shape::Circle);
}
