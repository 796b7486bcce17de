//! The circle task in pure Rust (no FMI): controller and plant coupled in the
//! bench's Gauss-Seidel order at 1 ms (`testkit::ClosedLoop`). Prints max |e|/bound per axis on the true
//! object pose, for a quick look at the physics: `cargo run --release -p testkit --example circle [u1|u2]`
//! (`DIAG=1` also prints every step after 1.5 s in which an arm's switch weight is below 1).

use gann::{Controller, Mode, Params};
use nalgebra::Vector3;
use plant::pose;
use testkit::{ClosedLoop, Step};

fn main() {
    let mode = match std::env::args().nth(1).as_deref() {
        Some("u1") => Mode::U1,
        Some("u2") => Mode::U2,
        _ => Mode::Gann,
    };
    let mut circle = ClosedLoop::circle_task(Controller::new(Params { mode, ..Params::default() }).unwrap());
    let mut worst = Vector3::<f64>::zeros();
    let mut late = Vector3::<f64>::zeros();
    let mut fmax = 0.0f64;
    for k in 0..20_000 {
        let step = circle.step().unwrap();
        let ratio = step.true_funnel_ratio();
        let Step { t, state: s, inputs, outputs: out } = step;
        let e = pose(&s) - inputs.xd;
        if std::env::var_os("DIAG").is_some() && t > 1.5 {
            for i in 0..2 {
                let a = &out.arms[i];
                if a.switch_weight < 1.0 {
                    println!(
                        "t={t:.3} arm {i} M={:.2} q={:.2?} qd={:.2?} alpha={:.2?} alpha_dot={:.2?}",
                        a.switch_weight,
                        inputs.q[i].as_slice(),
                        inputs.qd[i].as_slice(),
                        a.alpha.as_slice(),
                        a.alpha_dot.as_slice()
                    );
                }
            }
        }
        for j in 0..3 {
            worst[j] = worst[j].max(ratio[j]);
            if t >= 15.0 {
                late[j] = late[j].max(e[j].abs());
            }
        }
        if t >= 15.0 {
            fmax = fmax.max((circle.plant.internal_force(&s) - Vector3::new(0.0, 3.0, 0.0)).norm());
        }
        if k % 2000 == 0 {
            println!(
                "t={t:5.1} e=({:+.4},{:+.4},{:+.4}) M=({:.2},{:.2}) |W|={:.3} tau_l=({:+.1},{:+.1},{:+.1}) f1={:+.2}",
                e.x,
                e.y,
                e.z,
                out.arms[0].switch_weight,
                out.arms[1].switch_weight,
                out.arms[0].weight_norm.norm(),
                out.arms[0].tau.x,
                out.arms[0].tau.y,
                out.arms[0].tau.z,
                circle.plant.internal_force(&s).y
            );
        }
    }
    println!("{mode:?}: max |e|/bound per axis {worst:.3?}; max |e| over the last 5 s {late:.4?}; max |f1 - fd| last 5 s {fmax:.3}");
}
