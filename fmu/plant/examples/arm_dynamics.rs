//! Prints what an external dynamics oracle compares (docs/engines.md §1): for each line of
//! stdin, one arm of the plant built by `Plant::new` from the given link parameters, evaluated
//! at the given state. Not part of any FMU.
//!
//! Input line (whitespace-separated, 28 numbers): `arm` (0 left, 1 right), the 18 link parameters
//! `<arm>.link<k>.*` of that arm in the order of `plant::PARAMS` (links 1-3, each length, offset,
//! mass, com_along, com_lateral, inertia), `q` (3), `q̇` (3), `τ` (3).
//! Output line (44 numbers): `M(q)` (9, row-major), `C(q, q̇) q̇` (3), `q̈ = M⁻¹ (τ − C q̇)` (3),
//! the object pose `p_i(q)` of (1) (3), its Jacobian `J_i` (9, row-major), the grasp point (2)
//! and the pose Jacobian of the gripper frame at the grasp point (9, row-major).

use nalgebra::{Matrix3, Vector3};
use plant::{Plant, PlantSetup, PARAMS};
use std::io::{BufRead, Write};

fn main() {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for (n, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.expect("stdin is readable");
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse().unwrap_or_else(|e| panic!("line {}: {w:?} is not a number: {e}", n + 1)))
            .collect();
        assert_eq!(v.len(), 28, "line {}: expected 28 numbers, got {}", n + 1, v.len());
        let arm = v[0] as usize;
        let mut setup = PlantSetup::default();
        let links = PARAMS.iter().filter(|p| p.name.starts_with(["left.link", "right.link"][arm]));
        links.zip(&v[1..19]).for_each(|(p, &x)| (p.set)(&mut setup, 0, x));
        let plant = Plant::new(setup.params).unwrap_or_else(|e| panic!("line {}: {e}", n + 1));
        let arm = &plant.arms[arm];
        let [q, qd, tau] = [19, 22, 25].map(|i| Vector3::new(v[i], v[i + 1], v[i + 2]));
        let cs = arm.state(&q, &qd);
        let (m, bias) = arm.mass_and_bias(&cs);
        let qdd = arm.forward_dynamics(&cs, &tau).expect("M(q) is positive definite");
        let grip = arm.grasp_position(&cs);
        let row_major = |a: &Matrix3<f64>| a.transpose().as_slice().to_vec();
        let numbers = [
            row_major(&m),
            bias.as_slice().to_vec(),
            qdd.as_slice().to_vec(),
            arm.object_pose(&q).as_slice().to_vec(),
            row_major(&arm.object_jacobian(&q)),
            grip.as_slice().to_vec(),
            row_major(&cs.rigid_jacobian(grip, 2)),
        ]
        .concat();
        let text: Vec<String> = numbers.iter().map(|x| format!("{x:e}")).collect();
        writeln!(out, "{}", text.join(" ")).expect("stdout is writable");
    }
}
