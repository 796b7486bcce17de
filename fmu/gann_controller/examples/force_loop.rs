//! The circle task in pure Rust with the internal-force options
//! (docs/internal_force.md): prints the internal-force error and tracking
//! metrics of the last 5 s on the true object pose, as `./run circle` does.
//!
//! `cargo run --release -p gann_controller --example force_loop -- [key=value ...]`
//! keys: `feedback` (0/1), `tracking` (0/1), `coulomb` (scale of the plant's
//! Coulomb friction), `kp`, `ki`, `limit` (all three components alike),
//! `estimate` (0/1: wrench estimated from the joint torques and the rigid model
//! instead of the measured grasp wrench), `seconds`.

use gann::{Controller, Inputs, Params, Tracking};
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams};
use std::f64::consts::PI;

fn main() {
    let mut arg = std::collections::HashMap::new();
    for a in std::env::args().skip(1) {
        let (k, v) = a.split_once('=').expect("arguments are key=value");
        arg.insert(k.to_string(), v.parse::<f64>().expect("numeric value"));
    }
    let get = |k: &str, d: f64| *arg.get(k).unwrap_or(&d);
    let mut pp = PlantParams::default();
    pp.coulomb *= get("coulomb", 1.0);
    let plant = Plant::new(pp).unwrap();
    let mut params = Params::default();
    params.force.feedback = get("feedback", 0.0) != 0.0;
    params.tracking = if get("tracking", 0.0) != 0.0 { Tracking::PerArm } else { Tracking::Shared };
    params.force.kp = Vector3::repeat(get("kp", params.force.kp.x));
    params.force.ki = Vector3::repeat(get("ki", params.force.ki.x));
    params.force.limit = Vector3::new(get("limit", params.force.limit.x), get("limit", params.force.limit.y), get("mlimit", params.force.limit.z));
    params.offset_time = get("offset_time", params.offset_time);
    let seconds = get("seconds", 20.0);
    let mut s = plant.initial_state(&Vector3::new(0.55, 0.2, 0.2), &Vector3::zeros()).unwrap();
    let mut c = Controller::new(params).unwrap();
    let fd = params.arms[0].fd;
    let h = 1e-3;
    let w = 2.0 * PI / 5.0;
    let steps = (seconds / h).round() as usize;
    let window = steps.saturating_sub(5000);
    let mut worst = Vector3::<f64>::zeros();
    let (mut e2, mut fsum, mut f2, mut n) = (Vector3::<f64>::zeros(), Vector3::<f64>::zeros(), Vector3::<f64>::zeros(), 0.0);
    for k in 0..=steps {
        let t = k as f64 * h;
        let xd = Vector3::new(0.65 + 0.1 * (w * t).sin(), 0.12 * (w * t).cos(), 0.0);
        let xd_dot = Vector3::new(0.1 * w * (w * t).cos(), -0.12 * w * (w * t).sin(), 0.0);
        let xd_ddot = Vector3::new(-0.1 * w * w * (w * t).sin(), -0.12 * w * w * (w * t).cos(), 0.0);
        let f1 = plant.internal_force(&s);
        let inputs = Inputs { q: [q(&s, 0), q(&s, 1)], qd: [qd(&s, 0), qd(&s, 1)], xd, xd_dot, xd_ddot, wrench: [f1, -f1] };
        let out = c.step(&inputs, t, h).unwrap();
        let e = pose(&s) - xd;
        if arg.contains_key("trace") && k % (get("trace", 1000.0) as usize) == 0 {
            println!("t={t:4.1} u=({:+.2}, {:+.2}, {:+.3}) f1-fd=({:+.2}, {:+.2}, {:+.3}) |W|=({:.2}, {:.2}) sat=({}, {})", out.force_correction.x,
                out.force_correction.y, out.force_correction.z, (f1 - fd).x, (f1 - fd).y, (f1 - fd).z,
                out.arms[0].weight_norm.norm(), out.arms[1].weight_norm.norm(), out.arms[0].saturated, out.arms[1].saturated);
        }
        for j in 0..3 {
            let b = if e[j] >= 0.0 { out.bound_upper[j] } else { -out.bound_lower[j] };
            worst[j] = worst[j].max(e[j].abs() / b);
        }
        if k >= window {
            let fe = f1 - fd;
            e2 += e.component_mul(&e);
            fsum += fe;
            f2 += fe.component_mul(&fe);
            n += 1.0;
        }
        if k < steps {
            s = plant.advance(&s, &[out.arms[0].tau, out.arms[1].tau], h);
        }
    }
    let rms = |x: Vector3<f64>| (x / n).map(f64::sqrt);
    let (fm, fr, er) = (fsum / n, rms(f2), rms(e2));
    println!(
        "f err mean {:+.3} / {:+.3} / {:+.4}  RMS {:.3} / {:.3} / {:.4}  | e RMS {:.3} mm / {:.3} mm / {:.2} mrad | max |e|/bound {:.3} / {:.3} / {:.3}",
        fm.x, fm.y, fm.z, fr.x, fr.y, fr.z, er.x * 1e3, er.y * 1e3, er.z * 1e3, worst.x, worst.y, worst.z
    );
}
