//! Torque bursts of the circle task (docs/robustness.md §7): per 50 ms window the RMS
//! of the second difference of the left elbow torque τ_1[2] (FMI `plant.left.tau_applied[2]`), against the NN's
//! regressor norm ‖S‖², the adaptation's per-step gain h Θ ‖S‖² and the
//! velocity gain ∂τ/∂q̇ of the law (the eigenvalues of I + h M⁻¹ ∂τ/∂q̇).
//! `cargo run --release -p gann_controller --example burst -- h=0.002 theta=2 profile=1 jacobi=1 coulomb=0 freeze=14.5`
//! (`theta`, `coulomb`, `v_coulomb`, `grasp` (stiffnesses), `rho_inf`, `v_max`, `width` (`nn.width_scale`): factors; `freeze`: from that time on (34) runs with Θ = 1e-6;
//! `u1=1`: no network; `verbose=1`: every window; `DUMP=t0,t1`: every step in [t0, t1); `CIRCULATORY=1`: every 5 steps the circulatory share of the stiffness;
//! `modes=T`: at time T the eigenvalues of the linearised loop, each route into F̂ kept or cut).

use gann::{Arm, Controller, Params};
use nalgebra::{Matrix3, Vector3};
use plant::pose;
use testkit::{ClosedLoop, Coupling, Step};

fn main() {
    let (mut h, mut jacobi, mut tend, mut theta_scale, mut verbose, mut freeze, mut modes_at) =
        (1e-3, false, 20.0, 1.0, false, f64::INFINITY, f64::INFINITY);
    let mut cp = Params::default();
    let mut pp = plant::PlantParams::default();
    let circulatory = std::env::var_os("CIRCULATORY").is_some();
    let dump = std::env::var("DUMP").ok().map(|v| {
        let (a, b) = v.split_once(',').expect("DUMP=t0,t1");
        (a.parse::<f64>().expect("t0"), b.parse::<f64>().expect("t1"))
    });
    for a in std::env::args().skip(1) {
        let (k, v) = a.split_once('=').expect("key=value");
        let f: f64 = v.parse().expect("a number");
        match k {
            "h" => h = f,
            "jacobi" => jacobi = f != 0.0,
            "tend" => tend = f,
            "theta" => theta_scale = f,
            "profile" => cp.profile = gann::Profile::from_index(f as i64).expect("profile 0 or 1"),
            "verbose" => verbose = f != 0.0,
            "freeze" => freeze = f,
            "modes" => modes_at = f,
            "coulomb" => pp.coulomb *= f,
            "v_coulomb" => pp.v_coulomb *= f,
            "grasp" => {
                pp.k_lin *= f;
                pp.k_rot *= f;
            }
            "rho_inf" => cp.funnel.rho_inf *= f,
            "v_max" => cp.nn.v_max *= f,
            "width" => cp.nn.width_scale *= f,
            "u1" => cp.mode = if f != 0.0 { gann::Mode::U1 } else { gann::Mode::Gann },
            _ => panic!("unknown {k}"),
        }
    }
    for arm in &mut cp.arms {
        arm.theta *= theta_scale;
    }
    let theta = cp.arms[0].theta;
    let kin = cp.arms[0].kinematics;
    let mut frozen = cp;
    for arm in &mut frozen.arms {
        arm.theta = 1e-6;
    }
    let controller = Controller::new(cp).expect("valid parameters");
    let mut circle = ClosedLoop::new(
        plant::Plant::new(pp).expect("valid plant parameters"),
        controller,
        &testkit::start_pose(),
        &Vector3::zeros(),
        h,
    )
    .expect("reachable");
    if jacobi {
        circle.coupling = Coupling::Jacobi;
    }
    let n = (tend / h).round() as usize;
    let win = (0.05 / h).round() as usize;
    let mut worst = Vector3::<f64>::zeros();
    let (mut tau_hist, mut w_hist) = ([0.0f64; 2], [0.0f64; 2]);
    // per window: sum of (Δ²τ)², sum of (Δ²‖Ŵ‖)², max ‖S‖², min M, min eigenvalue of I − h M⁻¹ ∂τ/∂q̇
    let mut rows: Vec<[f64; 7]> = Vec::new();
    let mut acc = [0.0, 0.0, 0.0, f64::INFINITY, f64::INFINITY, 0.0, f64::INFINITY];
    for k in 0..n {
        if k == (freeze / h).round() as usize {
            // Freeze the learned map: the same weights and state, (34) with Θ = 1e-6.
            let mut c = Controller::new(frozen).expect("valid parameters");
            for arm in Arm::BOTH {
                c.set_weights(arm, &circle.controller.weights(arm)).expect("finite weights");
            }
            let state = circle.controller.dynamic_state();
            c.restore(state, |_, _| {});
            circle.controller = c;
        }
        if k == (modes_at / h).round() as usize {
            print_modes(&circle);
        }
        let probe = k % 5 == 0 && k > 0;
        if probe && circulatory {
            println!("t={:.3} circulatory {:.4}", circle.time(), circulatory_share(&circle));
        }
        let (eig, damp) = if probe { step_eigen_min(&circle, &kin, h) } else { (f64::INFINITY, f64::INFINITY) };
        let step = match circle.step() {
            Ok(step) => step,
            Err(e) => {
                println!("step error at t={}: {e}", circle.time());
                return;
            }
        };
        let ratio = step.true_funnel_ratio();
        let Step { t, inputs, outputs: out, .. } = step;
        for j in 0..3 {
            worst[j] = worst[j].max(ratio[j]);
        }
        let a = &out.arms[0];
        if let Some((t0, t1)) = dump {
            if (t0..t1).contains(&t) {
                println!(
                    "{t:.4} qd={:+.5?} z={:+.5?} tau={:+.4?} fhat={:+.4?} P={:+.3?}",
                    inputs.qd[0].as_slice(),
                    a.z.as_slice(),
                    a.tau.as_slice(),
                    a.f_hat.as_slice(),
                    out.p.as_slice()
                );
            }
        }
        let (tau, wn) = (a.tau[1], a.weight_norm[1]);
        if k >= 2 {
            acc[0] += (tau - 2.0 * tau_hist[1] + tau_hist[0]).powi(2);
            acc[1] += (wn - 2.0 * w_hist[1] + w_hist[0]).powi(2);
        }
        tau_hist = [tau_hist[1], tau];
        w_hist = [w_hist[1], wn];
        let f = circle.controller.rbf().factors(
            &gann::rbf::input_a(&inputs.q[0], &a.alpha_dot),
            &gann::rbf::input_b(&inputs.q[0], &inputs.qd[0], &a.alpha),
        );
        acc[2] = acc[2].max(circle.controller.rbf().regressor_norm_sq(&f));
        acc[3] = acc[3].min(a.switch_weight);
        acc[4] = acc[4].min(eig);
        acc[5] = t;
        acc[6] = acc[6].min(damp);
        if (k + 1) % win == 0 {
            rows.push([
                acc[5],
                (acc[0] / win as f64).sqrt(),
                (acc[1] / win as f64).sqrt(),
                acc[2],
                acc[3],
                acc[4],
                acc[6],
            ]);
            acc = [0.0, 0.0, 0.0, f64::INFINITY, f64::INFINITY, 0.0, f64::INFINITY];
        }
    }
    let late: Vec<&[f64; 7]> = rows.iter().filter(|r| r[0] >= 2.0).collect();
    let mut d2: Vec<f64> = late.iter().map(|r| r[1]).collect();
    d2.sort_by(f64::total_cmp);
    let median = d2[d2.len() / 2];
    let max = *d2.last().unwrap();
    let bursts: Vec<&&[f64; 7]> = late.iter().filter(|r| r[1] > 10.0 * median).collect();
    let s_all: Vec<f64> = late.iter().map(|r| r[3]).collect();
    let s_burst: Vec<f64> = bursts.iter().map(|r| r[3]).collect();
    let eig_all = late.iter().map(|r| r[5]).fold(f64::INFINITY, f64::min);
    let eig_quiet = late.iter().filter(|r| r[1] <= 10.0 * median).map(|r| r[5]).fold(f64::INFINITY, f64::min);
    let damping: Vec<f64> = late.iter().map(|r| r[6]).collect();
    let damping_burst: Vec<f64> = bursts.iter().map(|r| r[6]).collect();
    if verbose {
        for r in &late {
            println!(
                "t={:6.3} d2tau={:.5} d2w={:.2e} S2max={:7.2} hThetaS2={:.3} M={:.2} eig_min={:+.3} damping_min={:+.3}",
                r[0],
                r[1],
                r[2],
                r[3],
                h * theta * r[3],
                r[4],
                r[5],
                r[6]
            );
        }
    }
    for r in &bursts {
        println!("burst window ending t={:6.3}: d2tau {:.4} d2|W| {:.2e} max |S|^2 {:.2} (h Theta |S|^2 {:.3}) min M {:.2} min eig {:+.3} min damping {:+.3}", r[0], r[1], r[2], r[3], h * theta * r[3], r[4], r[5], r[6]);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "h={h} theta={theta} jacobi={jacobi}: after 2 s median window d2tau {median:.5}, max {max:.4} ({:.0}x), {} burst windows (>10x median); \
         mean max|S|^2 {:.2} in bursts vs {:.2} overall (max {:.2}); min eig of I+hM^-1 dtau/dqd {eig_all:+.3} (outside bursts {eig_quiet:+.3}); \
         least damping eigenvalue of -dtau/dqd: mean {:.3} in bursts, {:.3} overall, min {:.3} N m s/rad; \
         max |e|/bound true pose {:.3}/{:.3}/{:.3}",
        max / median,
        bursts.len(),
        mean(&s_burst),
        mean(&s_all),
        s_all.iter().cloned().fold(0.0, f64::max),
        mean(&damping_burst),
        mean(&damping),
        damping.iter().cloned().fold(f64::INFINITY, f64::min),
        worst.x,
        worst.y,
        worst.z
    );
}

/// Which routes of the state into the network's output `F̂` the linearisation keeps.
#[derive(Clone, Copy, Debug)]
struct Routes {
    /// Group A input: its `q` part and its `α̇` part.
    a_q: bool,
    a_alpha_dot: bool,
    /// Group B input `(q, q̇, α)`.
    b: bool,
}

/// The controller's inputs at plant state `s` and the loop's current time.
fn inputs_at(circle: &ClosedLoop, s: &plant::State) -> gann::Inputs {
    let [xd, xd_dot, xd_ddot] = testkit::circle(circle.time());
    let f1 = circle.plant.internal_force(s);
    gann::Inputs {
        q: [plant::q(s, 0), plant::q(s, 1)],
        qd: [plant::qd(s, 0), plant::qd(s, 1)],
        xd,
        xd_dot,
        xd_ddot,
        object_pose: pose(s),
        wrench: [f1, -f1],
    }
}

/// The one-step map `s ↦ plant.advance(s, τ(s), h)` with the current weights held,
/// where the network's output only sees the state through the kept `routes`
/// (the other group's inputs stay those of `s0`).
fn one_step(circle: &ClosedLoop, s0: &plant::State, s: &plant::State, routes: Routes) -> plant::State {
    let c = &circle.controller;
    let (o0, o) = (c.evaluate(&inputs_at(circle, s0), circle.time()), c.evaluate(&inputs_at(circle, s), circle.time()));
    let (o0, o) = (o0.expect("finite"), o.expect("finite"));
    let tau: [Vector3<f64>; 2] = std::array::from_fn(|i| {
        let pick = |keep: bool, at_s: Vector3<f64>, at_s0: Vector3<f64>| if keep { at_s } else { at_s0 };
        let (a, a0) = (&o.arms[i], &o0.arms[i]);
        let (q, q0) = (plant::q(s, i), plant::q(s0, i));
        let za = gann::rbf::input_a(&pick(routes.a_q, q, q0), &pick(routes.a_alpha_dot, a.alpha_dot, a0.alpha_dot));
        let zb = gann::rbf::input_b(
            &pick(routes.b, q, q0),
            &pick(routes.b, plant::qd(s, i), plant::qd(s0, i)),
            &pick(routes.b, a.alpha, a0.alpha),
        );
        let f_mix = c.rbf().output(&c.rbf().factors(&za, &zb), c.adaptive_weights(Arm::BOTH[i]));
        a.tau + a.switch_weight * (a.f_hat - f_mix)
    });
    circle.plant.advance(s, &tau, circle.h())
}

/// The eigenvalues of the linearised one-step map at the loop's current state, the
/// weights held (central differences), with each route into `F̂` kept or cut: the
/// largest modulus and the eigenvalue nearest 24.5 Hz, as growth rate (1/s) and frequency (Hz).
fn print_modes(circle: &ClosedLoop) {
    let s0 = *circle.state();
    let h = circle.h();
    for (name, routes) in [
        ("all routes", Routes { a_q: true, a_alpha_dot: true, b: true }),
        ("no route A (q, alpha_dot)", Routes { a_q: false, a_alpha_dot: false, b: true }),
        ("no route A's alpha_dot", Routes { a_q: true, a_alpha_dot: false, b: true }),
        ("no route A's q", Routes { a_q: false, a_alpha_dot: true, b: true }),
        ("no route B (q, qd, alpha)", Routes { a_q: true, a_alpha_dot: true, b: false }),
        ("F_hat held", Routes { a_q: false, a_alpha_dot: false, b: false }),
    ] {
        let mut jac = nalgebra::SMatrix::<f64, 18, 18>::zeros();
        for c in 0..18 {
            let d = 1e-7 * s0[c].abs().max(1.0);
            let (mut up, mut dn) = (s0, s0);
            up[c] += d;
            dn[c] -= d;
            jac.set_column(c, &((one_step(circle, &s0, &up, routes) - one_step(circle, &s0, &dn, routes)) / (2.0 * d)));
        }
        let eig = jac.complex_eigenvalues();
        let as_rate = |l: &nalgebra::Complex<f64>| (l.norm().ln() / h, l.arg().abs() / (std::f64::consts::TAU * h));
        let top = eig.iter().max_by(|x, y| x.norm().total_cmp(&y.norm())).expect("18 eigenvalues");
        let near = eig
            .iter()
            .filter(|l| l.im.abs() > 0.0)
            .min_by(|x, y| (as_rate(x).1 - 24.5).abs().total_cmp(&(as_rate(y).1 - 24.5).abs()))
            .expect("a complex pair");
        let ((rt, ft), (rn, fn_)) = (as_rate(top), as_rate(near));
        println!("t={:.3} {name}: largest |lambda| {:.5} (rate {rt:+.1}/s at {ft:.1} Hz); nearest 24.5 Hz: rate {rn:+.1}/s at {fn_:.1} Hz", circle.time(), top.norm());
    }
}

/// `‖K − Kᵀ‖ / ‖K + Kᵀ‖` (Frobenius) of the law's joint stiffness `K = −∂(τ_1, τ_2)/∂(q_1, q_2)`
/// (central differences through `evaluate`): the circulatory share of the stiffness.
fn circulatory_share(circle: &ClosedLoop) -> f64 {
    let base = circle.inputs();
    let t = circle.time();
    let d = 1e-6;
    let mut k = nalgebra::Matrix6::<f64>::zeros();
    for c in 0..6 {
        let (mut up, mut dn) = (base, base);
        up.q[c / 3][c % 3] += d;
        dn.q[c / 3][c % 3] -= d;
        let (Ok(ou), Ok(od)) = (circle.controller.evaluate(&up, t), circle.controller.evaluate(&dn, t)) else {
            return f64::NAN;
        };
        for r in 0..6 {
            k[(r, c)] = -(ou.arms[r / 3].tau_unsaturated[r % 3] - od.arms[r / 3].tau_unsaturated[r % 3]) / (2.0 * d);
        }
    }
    (k - k.transpose()).norm() / (k + k.transpose()).norm()
}

/// The smallest real part of the eigenvalues of `I + h M(q)⁻¹ ∂τ_1/∂q̇_1` (left arm,
/// central differences of the unsaturated torque through `evaluate`, which changes
/// nothing): below −1 a one-step velocity loop oscillates at the Nyquist frequency.
fn step_eigen_min(circle: &ClosedLoop, kin: &kinematics::PlanarArm, h: f64) -> (f64, f64) {
    let base = circle.inputs();
    let t = circle.time();
    let d = 1e-5;
    let mut jac = Matrix3::zeros();
    for c in 0..3 {
        let mut up = base;
        up.qd[0][c] += d;
        let mut dn = base;
        dn.qd[0][c] -= d;
        let tu = circle.controller.evaluate(&up, t).map(|o| o.arms[Arm::Left.index()].tau_unsaturated);
        let td = circle.controller.evaluate(&dn, t).map(|o| o.arms[Arm::Left.index()].tau_unsaturated);
        let (Ok(tu), Ok(td)) = (tu, td) else { return (f64::INFINITY, f64::INFINITY) };
        jac.set_column(c, &((tu - td) / (2.0 * d)));
    }
    let m = kin.mass_matrix(&base.q[0]);
    let a = Matrix3::identity() + h * m.try_inverse().expect("M is positive definite") * jac;
    let nyquist = a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::INFINITY, f64::min);
    let damping = (-0.5 * (jac + jac.transpose())).symmetric_eigenvalues().min();
    (nyquist, damping)
}
