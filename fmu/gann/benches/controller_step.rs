//! Cost of one GANN controller step (both arms, 2 × 20412 nodes, weight update
//! included), measured along the real circle-task trajectory of the plant, and
//! the memory-traffic floor of the same step: one read-modify-write pass over
//! the 2 × 20412 × 3 weights. `cargo bench -p gann` prints medians and the ratio.

use gann::{Controller, Inputs, Params};
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

fn circle(t: f64) -> [Vector3<f64>; 3] {
    let w = 2.0 * PI / 5.0;
    [
        Vector3::new(0.65 + 0.1 * (w * t).sin(), 0.12 * (w * t).cos(), 0.0),
        Vector3::new(0.1 * w * (w * t).cos(), -0.12 * w * (w * t).sin(), 0.0),
        Vector3::new(-0.1 * w * w * (w * t).sin(), -0.12 * w * w * (w * t).cos(), 0.0),
    ]
}

fn quantiles(mut xs: Vec<f64>) -> [f64; 3] {
    xs.sort_by(f64::total_cmp);
    [0.25, 0.5, 0.75].map(|p| xs[((xs.len() - 1) as f64 * p) as usize] * 1e6)
}

fn main() {
    // Record 4 s of the closed loop (inside the NN domain after ~0.5 s).
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut s = plant.initial_state(&Vector3::new(0.55, 0.2, 0.2), &Vector3::zeros()).unwrap();
    let mut c = Controller::new(Params::default()).unwrap();
    let h = 1e-3;
    let mut trajectory = Vec::new();
    for k in 0..4000 {
        let t = k as f64 * h;
        let [xd, xd_dot, xd_ddot] = circle(t);
        let inputs = Inputs { q: [q(&s, 0), q(&s, 1)], qd: [qd(&s, 0), qd(&s, 1)], xd, xd_dot, xd_ddot };
        let out = c.step(&inputs, t, h).unwrap();
        trajectory.push((t, inputs));
        s = plant.advance(&s, &[out.arms[0].tau, out.arms[1].tau], h);
    }
    let _ = pose(&s);

    // Replay the inside-the-domain part (t ≥ 1 s) through the step, batch by batch.
    let replay = &trajectory[1000..];
    let batch = replay.len();
    let mut step_times = Vec::new();
    for _ in 0..15 {
        let t0 = Instant::now();
        for (t, inputs) in replay {
            black_box(c.step(black_box(inputs), *t, h).unwrap());
        }
        step_times.push(t0.elapsed().as_secs_f64() / batch as f64);
    }

    // Floor: w = decay·w + g·s over the same amount of memory, nothing else.
    let n = 2 * c.weights(gann::Arm::Left).len();
    let mut w = vec![0.001f64; n];
    let mut floor_times = Vec::new();
    for _ in 0..15 {
        let t0 = Instant::now();
        for k in 0..batch {
            let g = black_box(1e-9 * k as f64);
            let mut acc = [0.0; 8];
            for chunk in w.chunks_exact_mut(8) {
                for (a, x) in acc.iter_mut().zip(chunk) {
                    *a += *x;
                    *x = 0.999_98 * *x + g;
                }
            }
            black_box(acc);
        }
        floor_times.push(t0.elapsed().as_secs_f64() / batch as f64);
    }
    let [s25, s50, s75] = quantiles(step_times);
    let [f25, f50, f75] = quantiles(floor_times);
    let bytes = n * 8;
    println!("controller step, both arms ({} weights, {:.0} KiB): median {s50:.1} µs (quartiles {s25:.1} / {s75:.1})", n, bytes as f64 / 1024.0);
    println!("read-modify-write floor over the same weights:   median {f50:.1} µs (quartiles {f25:.1} / {f75:.1})");
    println!(
        "ratio step / floor = {:.2}; effective bandwidth of the step {:.1} GB/s (read + write)",
        s50 / f50,
        2.0 * bytes as f64 / (s50 * 1e-6) / 1e9
    );
}
