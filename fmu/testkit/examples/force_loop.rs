//! The circle task in pure Rust with the internal-force options
//! (docs/internal_force.md): prints the internal-force error and tracking
//! metrics of the last 5 s on the true object pose, as `./run circle` does.
//!
//! `cargo run --release -p testkit --example force_loop -- [key=value ...]`
//! keys: `feedback` (0/1), `tracking` (0/1), `coulomb` (scale of the plant's
//! Coulomb friction), `kp`, `ki`, `limit` (all three components alike),
//! `estimate` (0/1: grasp wrench estimated by a momentum observer from the
//! joint torques and the rigid arm model instead of measured; `observer` its
//! gain K_O in 1/s, `tc_model` the scale of the Coulomb friction it assumes,
//! relative to the default plant's), `seconds`, `trace` (print every n steps).

use gann::{Controller, Params, Tracking};
use kinematics::BAXTER_JOINT_DAMPING;
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams};
use testkit::{ClosedLoop, Step};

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
    params.force.limit = Vector3::new(
        get("limit", params.force.limit.x),
        get("limit", params.force.limit.y),
        get("mlimit", params.force.limit.z),
    );
    params.offset_time = get("offset_time", params.offset_time);
    let seconds = get("seconds", 20.0);
    let mut circle = ClosedLoop::new(
        plant.clone(),
        Controller::new(params).unwrap(),
        &testkit::start_pose(),
        &Vector3::zeros(),
        1e-3,
    )
    .unwrap();
    let fd = params.arms[0].fd;
    let h = circle.h();
    let steps = (seconds / h).round() as usize;
    let window = steps.saturating_sub(5000);
    // Momentum observer r_i = K_O (M_i q̇_i − p̂_i), dp̂_i/dt = τ_i + C_iᵀ q̇_i − friction model + r_i,
    // so that r_i → J_iᵀ F_oe,i minus the friction the model misses; F̂_i = J_i⁻ᵀ r_i.
    let estimate = get("estimate", 0.0) != 0.0;
    let k_o = get("observer", 100.0);
    let tc_model = PlantParams::default().coulomb * get("tc_model", 0.0);
    let model_friction = |qd: &Vector3<f64>| {
        Vector3::from_fn(|j, _| {
            BAXTER_JOINT_DAMPING * qd[j] + tc_model[j] * (qd[j] / PlantParams::default().v_coulomb).tanh()
        })
    };
    let s = *circle.state();
    let mut p_hat = [0, 1].map(|i| plant.arms[i].mass_matrix(&q(&s, i)) * qd(&s, i));
    let (mut est_err2, mut est_n) = (Vector3::<f64>::zeros(), 0.0);
    let mut worst = Vector3::<f64>::zeros();
    let (mut e2, mut fsum, mut f2, mut n) =
        (Vector3::<f64>::zeros(), Vector3::<f64>::zeros(), Vector3::<f64>::zeros(), 0.0);
    for k in 0..=steps {
        let s = *circle.state();
        let f1 = plant.internal_force(&s);
        let r = [0, 1].map(|i| k_o * (plant.arms[i].mass_matrix(&q(&s, i)) * qd(&s, i) - p_hat[i]));
        let mut inputs = circle.inputs();
        if estimate {
            inputs.wrench =
                [0, 1].map(|i| plant.arms[i].object_jacobian(&q(&s, i)).transpose().try_inverse().unwrap() * r[i]);
        }
        let wrench = inputs.wrench;
        if k >= window {
            let d = 0.5 * (wrench[0] - wrench[1]) - f1;
            est_err2 += d.component_mul(&d);
            est_n += 1.0;
        }
        let step = circle.step_with(inputs).unwrap();
        let ratio = step.true_funnel_ratio();
        let Step { t, outputs: out, .. } = step;
        for i in 0..2 {
            let (qi, qdi) = (q(&s, i), qd(&s, i));
            let tau = plant.saturate(&out.arms[i].tau);
            p_hat[i] +=
                h * (tau + plant.arms[i].coriolis_matrix(&qi, &qdi).transpose() * qdi - model_friction(&qdi) + r[i]);
        }
        let e = pose(&s) - inputs.xd;
        if arg.contains_key("trace") && k % (get("trace", 1000.0) as usize) == 0 {
            println!(
                "t={t:4.1} u=({:+.2}, {:+.2}, {:+.3}) f1-fd=({:+.2}, {:+.2}, {:+.3}) |W|=({:.2}, {:.2}) sat=({}, {})",
                out.force_correction.x,
                out.force_correction.y,
                out.force_correction.z,
                (f1 - fd).x,
                (f1 - fd).y,
                (f1 - fd).z,
                out.arms[0].weight_norm.norm(),
                out.arms[1].weight_norm.norm(),
                out.arms[0].saturated,
                out.arms[1].saturated
            );
        }
        worst = worst.sup(&ratio);
        if k >= window {
            let fe = f1 - fd;
            e2 += e.component_mul(&e);
            fsum += fe;
            f2 += fe.component_mul(&fe);
            n += 1.0;
        }
    }
    let rms = |x: Vector3<f64>| (x / n).map(f64::sqrt);
    let (fm, fr, er) = (fsum / n, rms(f2), rms(e2));
    let est = (est_err2 / est_n).map(f64::sqrt);
    println!("wrench input minus the true internal force, RMS last 5 s: {:.3} / {:.3} / {:.4}", est.x, est.y, est.z);
    println!(
        "f err mean {:+.3} / {:+.3} / {:+.4}  RMS {:.3} / {:.3} / {:.4}  | e RMS {:.3} mm / {:.3} mm / {:.2} mrad | max |e|/bound {:.3} / {:.3} / {:.3}",
        fm.x, fm.y, fm.z, fr.x, fr.y, fr.z, er.x * 1e3, er.y * 1e3, er.z * 1e3, worst.x, worst.y, worst.z
    );
}
