//! Design bench for the sampled-data law: the circle task in pure Rust under a
//! chosen step, coupling and plant variant. `cargo run --release --example sweep -- h=0.002 jacobi=1 plant=coulomb3`.

use gann::{Controller, Params};
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams};
use testkit::{ClosedLoop, Coupling, Step};

fn main() {
    let mut h = 1e-3;
    let mut jacobi = false;
    let mut pp = PlantParams::default();
    let mut cp = Params::default();
    let mut x0 = Vector3::new(0.55, 0.2, 0.2);
    let mut v0 = Vector3::zeros();
    let mut tend = 20.0;
    for a in std::env::args().skip(1) {
        let (k, v) = a.split_once('=').expect("key=value");
        let f: f64 = v.parse().unwrap_or(f64::NAN);
        match k {
            "h" => h = f,
            "jacobi" => jacobi = f != 0.0,
            "coulomb" => pp.coulomb *= f,
            "viscous" => pp.viscous *= f,
            "grasp" => {
                pp.k_lin *= f;
                pp.k_rot *= f;
                pp.d_lin *= f;
                pp.d_rot *= f;
            }
            "mass" => pp.object_mass = f,
            "varpi" => cp.varpi = f,
            "c0" => cp.robust.c0 = Vector3::repeat(f),
            "c1" => cp.robust.c1 = Vector3::repeat(f),
            "c2" => cp.robust.c2 = Vector3::repeat(f),
            "vmax" => cp.nn.v_max = f,
            "profile" => cp.profile = gann::Profile::from_index(f as i64).unwrap(),
            "pose" => cp.pose_source = gann::PoseSource::from_index(f as i64).unwrap(),
            "tf" => cp.fusion_time = f,
            "g" => cp.sampled.slope_margin = f,
            "x0" => x0.x = f,
            "y0" => x0.y = f,
            "th0" => x0.z = f,
            "vx0" => v0.x = f,
            "tend" => tend = f,
            _ => panic!("unknown {k}"),
        }
    }
    let plant = Plant::new(pp).unwrap();
    let mut circle = ClosedLoop::new(plant.clone(), Controller::new(cp).unwrap(), &x0, &v0, h).unwrap();
    if jacobi {
        circle.coupling = Coupling::Jacobi;
    }
    let n = (tend / h).round() as usize;
    let mut worst = Vector3::<f64>::zeros();
    let mut worst_relaxed = Vector3::<f64>::zeros();
    let (mut sat_start, mut relaxing, mut relax_max) = (0usize, 0usize, 0.0f64);
    let mut worst_est = Vector3::<f64>::zeros();
    let mut t_out = f64::NAN;
    let (mut sat, mut dips, mut late_steps) = (0usize, 0usize, 0usize);
    let mut d2 = [0.0f64; 6];
    let mut hist: [[f64; 6]; 2] = [[0.0; 6]; 2];
    for k in 0..n {
        let Step { t, state: s, inputs, outputs: out } = match circle.step() {
            Ok(step) => step,
            Err(e) => {
                println!("step error at t={}: {e}", circle.time());
                return;
            }
        };
        let e = pose(&s) - inputs.xd;
        if std::env::var_os("TRACE").is_some() && k % ((0.02 / h) as usize).max(1) == 0 {
            let kin = 0.5 * (out.arms[0].pose + out.arms[1].pose);
            let g: Vec<nalgebra::Vector2<f64>> = (0..2)
                .map(|i| {
                    let a = &plant.arms[i];
                    a.grasp_position(&a.state(&q(&s, i), &qd(&s, i)))
                })
                .collect();
            let nom = plant.arms[1].grasp_point - plant.arms[0].grasp_point;
            let d = g[1] - g[0];
            let line = d.y.atan2(d.x) - nom.y.atan2(nom.x);
            print!("line_gap={:+.5} ", pose(&s).z - line);
            println!("t={t:.3} e_true=({:+.4},{:+.4},{:+.4}) gap=({:+.5},{:+.5},{:+.5}) tauL=({:+.1},{:+.1},{:+.1}) M=({:.2},{:.2})",
                e.x, e.y, e.z, pose(&s).x - kin.x, pose(&s).y - kin.y, pose(&s).z - kin.z,
                out.arms[0].tau.x, out.arms[0].tau.y, out.arms[0].tau.z, out.arms[0].switch_weight, out.arms[1].switch_weight);
        }
        for j in 0..3 {
            let b = if e[j] >= 0.0 { out.bound_upper[j] } else { -out.bound_lower[j] };
            let r = e[j].abs() / b;
            if r >= 1.0 && t_out.is_nan() {
                t_out = t;
            }
            worst[j] = worst[j].max(r);
            worst_est[j] = worst_est[j].max(out.xi[j]);
            let r0 = b - out.funnel_relaxation[j];
            worst[j] = worst[j].max(e[j].abs() / r0);
            worst_relaxed[j] = worst_relaxed[j].max(r);
            relax_max = relax_max.max(out.funnel_relaxation[j] / r0);
        }
        let tau = [out.arms[0].tau, out.arms[1].tau];
        let cur: [f64; 6] = std::array::from_fn(|m| tau[m / 3][m % 3]);
        if out.funnel_relaxing {
            relaxing += 1;
        }
        if t < 2.0 && out.arms.iter().any(|a| a.saturated) {
            sat_start += 1;
        }
        if t >= 2.0 {
            late_steps += 1;
            if out.arms.iter().any(|a| a.saturated) {
                sat += 1;
            }
            if out.arms.iter().any(|a| a.outside_nn_domain) {
                dips += 1;
            }
            for m in 0..6 {
                let dd = cur[m] - 2.0 * hist[1][m] + hist[0][m];
                d2[m] += dd * dd;
            }
        }
        hist[0] = hist[1];
        hist[1] = cur;
        if !circle.state().iter().all(|x| x.is_finite()) {
            println!("diverged at t={t}");
            return;
        }
    }
    let d2max = d2.iter().map(|x| (x / late_steps as f64).sqrt()).fold(0.0, f64::max);
    print!(
        "relaxed {:.3}/{:.3}/{:.3} relax_max {:.3} relaxing_steps {relaxing} sat_start {sat_start} | ",
        worst_relaxed.x, worst_relaxed.y, worst_relaxed.z, relax_max
    );
    println!(
        "true {:.3}/{:.3}/{:.3} est {:.3}/{:.3}/{:.3} out_at {:.3} sat {:.2}% dips {:.2}% d2tau {:.4}",
        worst.x,
        worst.y,
        worst.z,
        worst_est.x,
        worst_est.y,
        worst_est.z,
        t_out,
        100.0 * sat as f64 / late_steps as f64,
        100.0 * dips as f64 / late_steps as f64,
        d2max
    );
}
