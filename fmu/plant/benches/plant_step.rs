//! Cost of one 1 ms communication step of the plant (4 RK4 substeps of 0.25 ms).
//! `cargo bench -p plant` prints the median and quartiles over repeated batches.

use nalgebra::Vector3;
use plant::{Plant, PlantParams};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut s = plant.initial_state(&Vector3::new(0.55, 0.2, 0.2), &Vector3::zeros()).unwrap();
    let tau = [Vector3::new(3.0, -2.0, 0.5), Vector3::new(-2.0, 1.0, -0.3)];
    let batch = 200;
    let mut per_step: Vec<f64> = (0..200)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..batch {
                s = plant.advance(black_box(&s), black_box(&tau), 1e-3);
                if s[0].abs() > 1.0 {
                    s = plant.initial_state(&Vector3::new(0.55, 0.2, 0.2), &Vector3::zeros()).unwrap();
                }
            }
            t0.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    per_step.sort_by(f64::total_cmp);
    let q = |p: f64| per_step[((per_step.len() - 1) as f64 * p) as usize] * 1e6;
    println!(
        "plant 1 ms communication step: median {:.2} µs (quartiles {:.2} / {:.2} µs), {} batches of {batch}",
        q(0.5),
        q(0.25),
        q(0.75),
        per_step.len()
    );
}
