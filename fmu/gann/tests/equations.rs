//! One test (or a few) per equation of the controller (paper section III, docs/model.md §5).

#![allow(clippy::needless_range_loop, clippy::field_reassign_with_default)]

use gann::funnel;
use gann::rbf::{self, Kernel, Rbf};
use gann::robust::{self, KAPPA};
use gann::switching::m;
use gann::{Arm, Controller, Inputs, Mode, Params, Profile, StepError};
use nalgebra::Vector3;
use testkit::circle;

/// Both arms at object pose `x` with object velocity `xdot`, plus a small
/// per-arm joint offset so that `p_1 ≠ p_2`.
fn inputs_at(params: &Params, x: Vector3<f64>, xdot: Vector3<f64>, t: f64) -> Inputs {
    let [xd, xd_dot, xd_ddot] = circle(t);
    let mut inp = Inputs { xd, xd_dot, xd_ddot, ..Inputs::default() };
    for i in 0..2 {
        let kin = &params.arms[i].kinematics;
        let q = kin.inverse_kinematics(&x).expect("reachable");
        let j = kin.object_jacobian(&q);
        inp.q[i] = q + Vector3::new(0.002, -0.001, 0.003) * (i as f64 * 2.0 - 1.0);
        inp.qd[i] = j.try_inverse().unwrap() * xdot;
    }
    inp
}

/// Close to the reference at `t`, moving with it.
fn near_reference(params: &Params, t: f64) -> Inputs {
    let [xd, xd_dot, _] = circle(t);
    inputs_at(params, xd + Vector3::new(0.01, -0.01, 0.02), xd_dot + Vector3::new(0.01, 0.02, -0.03), t)
}

fn initial_inputs(params: &Params) -> Inputs {
    inputs_at(params, Vector3::new(0.55, 0.2, 0.2), Vector3::zeros(), 0.0)
}

fn finite_outputs(o: &gann::Outputs) -> bool {
    let mut v: Vec<f64> = Vec::new();
    for a in &o.arms {
        v.extend(a.tau.iter().chain(&a.tau_unsaturated).chain(&a.alpha).chain(&a.alpha_dot).chain(&a.z));
        v.extend(a.f_hat.iter().chain(&a.phi_b).chain(&a.weight_norm));
        v.push(a.switch_weight);
    }
    v.extend(o.e.iter().chain(&o.xi).chain(&o.p).chain(&o.sigma).chain(&o.bound_lower).chain(&o.bound_upper));
    v.iter().all(|x| x.is_finite())
}

// ---------------------------------------------------------------- funnel (9)-(11), (15), σ (19)

#[test]
fn xi_and_sigma_match_hand_computed_values() {
    let p = Params::default().funnel;
    // t = 0.4: φ = (ρ0 − ρ∞) e^{−1} + ρ∞; φ̇ = −2.5 (ρ0 − ρ∞) e^{−1}.
    let b = funnel::bounds(&p, 0.4);
    let (phi12, phi3) = (0.08116133494023116, 0.16295479043929087);
    assert!((b.phi_b[0] - phi12).abs() < 1e-15 && (b.phi_a[1] + phi12).abs() < 1e-15);
    assert!((b.phi_b[2] - phi3).abs() < 1e-15);
    assert!((b.phi_b_dot[0] + 0.1729033373505779).abs() < 1e-15);
    let e = Vector3::new(0.03, -0.02, -0.1);
    let xi = funnel::xi(&e, &b);
    assert!((xi[0] - 0.03 / phi12).abs() < 1e-15);
    assert!((xi[1] - 0.02 / phi12).abs() < 1e-15);
    assert!((xi[2] - 0.1 / phi3).abs() < 1e-15);
    let (sigma, _) = funnel::sigma(&b, 0.1);
    // σ = sqrt(2 (φ̇/φ)² + k_a) for a symmetric funnel.
    assert!((sigma[0] - 3.0293427373447708).abs() < 1e-13);
    assert!((sigma[2] - 3.0097822604686164).abs() < 1e-13);
    // Far in the future, φ̇ → 0 and σ → sqrt(k_a).
    let (s_inf, sd_inf) = funnel::sigma(&funnel::bounds(&p, 100.0), 0.1);
    assert!((s_inf[0] - 0.1f64.sqrt()).abs() < 1e-12 && sd_inf[0].abs() < 1e-12);
    // At t = 0, ξ = e/ρ0.
    let b0 = funnel::bounds(&p, 0.0);
    let xi0 = funnel::xi(&Vector3::new(-0.1, 0.08, 0.2), &b0);
    assert!((xi0 - Vector3::new(0.5, 0.4, 0.5)).norm() < 1e-15);
}

#[test]
fn transient_control_is_finite_odd_and_zero_at_zero() {
    let p = Params::default();
    let b = funnel::bounds(&p.funnel, 0.7);
    let p_of = |e: Vector3<f64>| funnel::transient_control(&e, &funnel::xi(&e, &b), &b, p.xi_max);
    assert_eq!(p_of(Vector3::zeros()), Vector3::zeros());
    assert_eq!(p_of(Vector3::new(-0.0, 0.0, -0.0)), Vector3::zeros());
    for n in -200..=200 {
        let s = n as f64 / 200.0; // fraction of the funnel, inside
        let e = Vector3::new(s * 0.99 * b.phi_b[0], -s * 0.5 * b.phi_b[1], s * 0.9 * b.phi_b[2]);
        let (pp, pm) = (p_of(e), p_of(-e));
        assert!(pp.iter().all(|x| x.is_finite()));
        assert!((pp + pm).norm() <= 1e-12 * pp.norm(), "P not odd at {e}");
        // Same as the paper's form ξ²/((1 − ξ²) e) wherever e ≠ 0.
        let xi = funnel::xi(&e, &b);
        for k in 0..3 {
            if e[k] != 0.0 {
                let paper = xi[k] * xi[k] / ((1.0 - xi[k] * xi[k]) * e[k]);
                assert!((pp[k] - paper).abs() <= 1e-12 * paper.abs().max(1.0));
                assert!(pp[k].signum() == e[k].signum());
            }
        }
    }
    // Outside the funnel: clamped to xi_max, finite, and the largest value.
    let big = Vector3::new(3.0 * b.phi_b[0], -10.0 * b.phi_b[1], 1e6);
    let pb = p_of(big);
    assert!(pb.iter().all(|x| x.is_finite()));
    let x = p.xi_max;
    assert!((pb[0] - x / ((1.0 - x * x) * b.phi_b[0])).abs() < 1e-9);
    assert!((pb[1] + x / ((1.0 - x * x) * b.phi_b[1])).abs() < 1e-9);
}

// ---------------------------------------------------------------- α (19) and α̇

fn alpha_dot_against_finite_differences(mode: Mode) {
    let mut params = Params::default();
    params.mode = mode;
    let c = Controller::new(params).unwrap();
    let q0 = [
        params.arms[0].kinematics.inverse_kinematics(&Vector3::new(0.6, 0.1, 0.05)).unwrap(),
        params.arms[1].kinematics.inverse_kinematics(&Vector3::new(0.61, 0.09, 0.04)).unwrap(),
    ];
    // Smooth joint trajectories with analytic velocities.
    let traj = |t: f64| -> Inputs {
        let [xd, xd_dot, xd_ddot] = circle(t);
        let mut inp = Inputs { xd, xd_dot, xd_ddot, ..Inputs::default() };
        for i in 0..2 {
            for k in 0..3 {
                let (a, w, ph) = (0.05 + 0.01 * k as f64, 1.3 + 0.4 * k as f64 + 0.2 * i as f64, 0.3 * k as f64);
                inp.q[i][k] = q0[i][k] + a * (w * t + ph).sin();
                inp.qd[i][k] = a * w * (w * t + ph).cos();
            }
        }
        inp
    };
    let h = 1e-5;
    for &t in &[0.05, 0.3, 0.9, 2.4] {
        let o = c.evaluate(&traj(t), t).unwrap();
        let (op, om) = (c.evaluate(&traj(t + h), t + h).unwrap(), c.evaluate(&traj(t - h), t - h).unwrap());
        // ė is the exact derivative of e.
        let fd_e = (op.e - om.e) / (2.0 * h);
        assert!((fd_e - o.e_dot).norm() < 1e-8, "e_dot: {} vs {}", o.e_dot, fd_e);
        for i in 0..2 {
            let fd = (op.arms[i].alpha - om.arms[i].alpha) / (2.0 * h);
            let an = o.arms[i].alpha_dot;
            assert!(
                (fd - an).norm() < 1e-6 * an.norm().max(1.0),
                "mode {mode:?} t {t} arm {i}: analytic {an} vs fd {fd}"
            );
        }
    }
}

#[test]
fn alpha_dot_matches_central_differences_gann() {
    alpha_dot_against_finite_differences(Mode::Gann);
}

#[test]
fn alpha_dot_matches_central_differences_u2() {
    alpha_dot_against_finite_differences(Mode::U2);
}

#[test]
fn alpha_is_the_virtual_control_19() {
    let p = Params::default();
    let c = Controller::new(p).unwrap();
    let inp = inputs_at(&p, Vector3::new(0.62, 0.1, 0.05), Vector3::new(0.02, -0.03, 0.01), 0.5);
    let o = c.evaluate(&inp, 0.5).unwrap();
    for i in 0..2 {
        let j = p.arms[i].kinematics.object_jacobian(&inp.q[i]);
        let v = inp.xd_dot - (p.k1 + o.sigma).component_mul(&o.e);
        assert!((j * o.arms[i].alpha - v).norm() < 1e-12);
        assert!((o.arms[i].z - (inp.qd[i] - o.arms[i].alpha)).norm() < 1e-15);
    }
    let pose = [0, 1].map(|i| p.arms[i].kinematics.object_pose(&inp.q[i]));
    assert!((o.xhat - 0.5 * (pose[0] + pose[1])).norm() < 1e-15);
    assert!((o.e - (o.xhat - inp.xd)).norm() < 1e-15);
}

// ---------------------------------------------------------------- RBF (23)-(24)

#[test]
fn kronecker_regressor_equals_direct_formula_for_all_nodes() {
    for (centres, width_scale) in [(3, 1.0), (3, 0.7), (2, 1.3), (4, 1.0)] {
        let mut nn = Params::default().nn;
        nn.width_scale = width_scale;
        nn.centres = centres;
        let rbf = Rbf::new(&nn, nn.v_max);
        assert_eq!(rbf.nodes(), centres.pow(6) + centres.pow(9));
        let za = rbf::input_a(&Vector3::new(0.3, 1.2, -0.4), &Vector3::new(0.2, -0.7, 1.1));
        let zb =
            rbf::input_b(&Vector3::new(0.3, 1.2, -0.4), &Vector3::new(-0.3, 0.5, 0.05), &Vector3::new(0.9, -1.4, 0.0));
        let f = rbf.factors(&za, &zb);
        let mut s = vec![0.0; rbf.nodes()];
        rbf.regressor(&f, &mut s);
        let mut max = 0.0f64;
        for (node, &sn) in s.iter().enumerate() {
            max = max.max((sn - rbf.regressor_direct(&za, &zb, node)).abs());
        }
        assert!(max <= 1e-12, "max abs diff {max}");
        let n2: f64 = s.iter().map(|x| x * x).sum();
        assert!((n2 - rbf.regressor_norm_sq(&f)).abs() < 1e-12 * n2);
    }
}

#[test]
fn grid_centres_and_widths() {
    let rbf = Rbf::new(&Params::default().nn, Params::default().alpha_dot_max());
    let a = rbf.axes_b[1];
    assert!(
        (a.centres[0] + 1.05).abs() < 1e-15
            && (a.centres[1] - 0.78).abs() < 1e-15
            && (a.centres[2] - 2.61).abs() < 1e-15
    );
    assert!((a.width - 1.83).abs() < 1e-15);
    let v = rbf.axes_b[5];
    assert_eq!(v.centres[..3], [-1.5, 0.0, 1.5]);
    assert_eq!(v.width, 1.5);
    for n in 2..=4 {
        let mut nn = Params::default().nn;
        nn.centres = n;
        let r = Rbf::new(&nn, nn.v_max);
        assert_eq!(r.nodes(), n.pow(6) + n.pow(9));
    }
}

#[test]
fn network_output_is_w_transpose_s() {
    for centres in [2, 3, 4] {
        let mut params = Params::default();
        params.nn.centres = centres;
        let mut c = Controller::new(params).unwrap();
        let l = c.rbf().weight_len();
        let w: Vec<f64> = (0..l).map(|k| ((k * 7919 % 1000) as f64 / 500.0 - 1.0) * 0.3).collect();
        c.set_weights(Arm::Left, &w).unwrap();
        let rbf = *c.rbf();
        let f = rbf.factors(&[0.1, 0.5, 0.2, 0.3, -0.2, 0.1], &[0.1, 0.5, 0.2, 0.0, 0.4, -1.0, 0.3, 0.2, 0.1]);
        let mut s = vec![0.0; rbf.nodes()];
        rbf.regressor(&f, &mut s);
        let mut expect = Vector3::zeros();
        for n in 0..rbf.nodes() {
            for j in 0..3 {
                expect[j] += w[3 * n + j] * s[n];
            }
        }
        for kernel in [Kernel::best(), Kernel::Portable] {
            let mut r = rbf;
            assert!(r.set_kernel(kernel));
            let got = r.output(&f, &c.weights(Arm::Left)[..]);
            assert!((got - expect).norm() < 1e-12 * expect.norm().max(1.0), "{got} vs {expect}");
        }
    }
}

// ---------------------------------------------------------------- switching (30)-(31)

#[test]
fn switching_function_shape() {
    for (d1, d2, omega) in [(1.0, 1.5, 1.0), (0.3, 2.0, 1.0), (1.0, 1.1, 3.0)] {
        // 1 inside d1, 0 beyond d2.
        for k in 0..=100 {
            let z = d1 * k as f64 / 100.0;
            assert_eq!(m(z, d1, d2, omega), 1.0);
            assert_eq!(m(-z, d1, d2, omega), 1.0);
            let far = d2 * (1.0 + k as f64 / 10.0);
            assert_eq!(m(far, d1, d2, omega), 0.0);
            assert_eq!(m(-far, d1, d2, omega), 0.0);
        }
        // Continuous at d1 and d2.
        let eps = 1e-9;
        assert!((m(d1 + eps, d1, d2, omega) - 1.0).abs() < 1e-6);
        assert!(m(d2 - eps, d1, d2, omega).abs() < 1e-6);
        // Monotone (non-increasing in |z|) between.
        let mut prev = 1.0;
        for k in 0..=10000 {
            let z = d1 + (d2 - d1) * k as f64 / 10000.0;
            let v = m(z, d1, d2, omega);
            assert!((0.0..=1.0).contains(&v));
            assert!(v <= prev + 1e-15, "not monotone at z = {z}");
            prev = v;
        }
    }
}

#[test]
fn switch_weight_is_one_inside_and_zero_far_outside_the_nn_ranges() {
    // The paper's ranges (profile 1): the α̇ band is nn.v_max = 1.5.
    let p = Params { profile: Profile::Paper, ..Params::default() };
    let c = Controller::new(p).unwrap();
    let sw = c.switching();
    // Centres: middle of each range; d1, d2 from the half widths.
    assert!((sw.centre[1] - 0.78).abs() < 1e-15 && (sw.d1[1] - 1.83).abs() < 1e-15);
    assert!((sw.d2[4] - 2.25).abs() < 1e-15);
    let q = Vector3::new(0.1, 1.6, 0.8);
    let small = Vector3::new(0.1, -0.2, 0.3);
    assert_eq!(sw.weight(&q, &small, &small, &small), 1.0);
    assert_eq!(sw.weight(&q, &small, &small, &Vector3::new(0.0, 2.3, 0.0)), 0.0);
    let mid = sw.weight(&q, &small, &Vector3::new(1.8, 0.0, 0.0), &small);
    assert!(mid > 0.0 && mid < 1.0);
    assert!((mid - m(1.8, 1.5, 2.25, 1.0)).abs() < 1e-15);
}

#[test]
fn profile_0_widens_only_the_alpha_dot_band() {
    let paper = Controller::new(Params { profile: Profile::Paper, ..Params::default() }).unwrap();
    let p = Params::default();
    let scale = p.sampled.adot_scale;
    let sampled = Controller::new(p).unwrap();
    let (a, b) = (paper.switching(), sampled.switching());
    // Group A of (24) is q, q̇, α, α̇: α̇ is inputs 10..12 (1-based), index 9..12.
    for k in 0..9 {
        assert_eq!(a.d1[k], b.d1[k], "input {k}");
        assert_eq!(a.d2[k], b.d2[k], "input {k}");
    }
    for k in 9..12 {
        assert!((b.d1[k] - scale * a.d1[k]).abs() < 1e-12, "input {k}");
        assert!((b.d2[k] - scale * a.d2[k]).abs() < 1e-12, "input {k}");
    }
}

// ---------------------------------------------------------------- robust term (33), (39)

#[test]
fn robust_inequality_39_on_a_dense_grid() {
    for varpi in [0.01, 0.1, 1.0, 7.0] {
        let mut worst = 0.0f64;
        for k in -200_000..=200_000 {
            let z = k as f64 * 1e-4 * varpi * 5.0; // |z| up to 100 ϖ
            let gap = z.abs() - z * (z / varpi).tanh();
            assert!(gap >= -1e-15 * z.abs().max(1.0), "negative at z = {z}");
            assert!(gap <= KAPPA * varpi, "gap {gap} > κϖ at z = {z}");
            worst = worst.max(gap / varpi);
        }
        // The bound is tight: the maximum is close to κ.
        assert!(worst > 0.278 && worst <= KAPPA);
    }
}

#[test]
fn robust_term_formula() {
    let p = Params::default();
    let (qd, alpha, alpha_dot) =
        (Vector3::new(0.3, -0.4, 0.0), Vector3::new(0.0, 1.0, 0.0), Vector3::new(2.0, 0.0, 0.0));
    let fu = robust::upper_bound(&p.robust, &qd, &alpha, &alpha_dot);
    assert!((fu - Vector3::repeat(2.0 + 2.0 + 0.5)).norm() < 1e-15);
    let z = Vector3::new(0.01, -0.02, 0.0);
    let pb = robust::phi_b(&fu, &z, p.varpi);
    for j in 0..3 {
        assert!((pb[j] - 4.5 * (4.5 * z[j] / 0.1).tanh()).abs() < 1e-15);
        // z_j f^U_j − z_j Φ^b_j ≤ κ ϖ, the step used in (37)-(40).
        assert!(z[j].abs() * fu[j] - z[j] * pb[j] <= KAPPA * p.varpi);
    }
}

// ---------------------------------------------------------------- control law (32), adaptation (34)

#[test]
fn one_adaptation_step_matches_closed_form_and_torque_uses_old_weights() {
    let p = Params::default();
    let mut c = Controller::new(p).unwrap();
    let l = c.rbf().weight_len();
    let w0: [Vec<f64>; 2] =
        [0, 1].map(|i| (0..l).map(|k| (((k + 31 * i) * 104729 % 2001) as f64 / 1000.0 - 1.0) * 0.05).collect());
    c.set_weights(Arm::Left, &w0[0]).unwrap();
    c.set_weights(Arm::Right, &w0[1]).unwrap();
    let inp = near_reference(&p, 0.0);
    let before = c.evaluate(&inp, 0.0).unwrap();
    let h = 1e-3;
    let o = c.step(&inp, 0.0, h).unwrap();
    assert_eq!(c.step_count(), 1);
    let rbf = *c.rbf();
    for i in 0..2 {
        let a = &o.arms[i];
        assert!(a.switch_weight > 0.0, "test needs an active network");
        let f = rbf.factors(&rbf::input_a(&inp.q[i], &a.alpha_dot), &rbf::input_b(&inp.q[i], &inp.qd[i], &a.alpha));
        let mut s = vec![0.0; rbf.nodes()];
        rbf.regressor(&f, &mut s);
        let (theta, gamma) = (p.arms[i].theta, p.arms[i].gamma);
        let mut f_old = Vector3::zeros();
        let w1 = c.weights(Arm::BOTH[i]);
        let mut norm2 = Vector3::zeros();
        for n in 0..rbf.nodes() {
            for j in 0..3 {
                let w = w0[i][3 * n + j];
                f_old[j] += w * s[n];
                let closed = w + h * theta * (a.switch_weight * s[n] * a.z[j] - gamma * w);
                assert!((w1[3 * n + j] - closed).abs() < 1e-15, "node {n} output {j}");
                norm2[j] += closed * closed;
            }
        }
        // F̂ and the torque used the weights before the update.
        assert!((a.f_hat - f_old).norm() < 1e-12 * f_old.norm().max(1.0));
        assert_eq!(a.f_hat, before.arms[i].f_hat);
        let j = p.arms[i].kinematics.object_jacobian(&inp.q[i]);
        let m = a.switch_weight;
        let tau = -p.arms[i].k2.component_mul(&a.z)
            - j.transpose() * o.p
            - j.transpose() * p.arms[i].fd
            - m * f_old
            - (1.0 - m) * a.phi_b;
        assert!((a.tau_unsaturated - tau).norm() < 1e-10, "{} vs {}", a.tau_unsaturated, tau);
        assert_eq!(a.tau_unsaturated, before.arms[i].tau_unsaturated);
        // The running weight norm equals the norm of the new weights.
        let norm = norm2.map(f64::sqrt);
        assert!((a.weight_norm - norm).norm() < 1e-12 * norm.norm());
    }
}

#[test]
fn weights_start_at_zero_and_learn_from_the_first_step() {
    let p = Params::default();
    let mut c = Controller::new(p).unwrap();
    assert!(c.weights(Arm::Left).iter().all(|&w| w == 0.0));
    let inp = near_reference(&p, 0.0);
    let o = c.step(&inp, 0.0, 1e-3).unwrap();
    assert_eq!(o.arms[0].f_hat, Vector3::zeros());
    assert!(o.arms[0].weight_norm.norm() > 0.0);
    let exact = gann::column_norm_sq(&c.weights(Arm::Left)).map(f64::sqrt);
    assert!((exact - o.arms[0].weight_norm).norm() < 1e-14);
}

#[test]
fn portable_and_fused_kernels_agree() {
    let p = Params::default();
    let mut a = Controller::new(p).unwrap();
    let mut b = a.clone();
    assert!(b.rbf_mut().set_kernel(Kernel::Portable));
    let inp = near_reference(&p, 0.0);
    for k in 0..20 {
        let t = k as f64 * 1e-3;
        let (oa, ob) = (a.step(&inp, t, 1e-3).unwrap(), b.step(&inp, t, 1e-3).unwrap());
        for i in 0..2 {
            assert!((oa.arms[i].tau - ob.arms[i].tau).norm() < 1e-12);
        }
    }
    let d = a.weights(Arm::Left).iter().zip(b.weights(Arm::Left)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(d < 1e-14, "{d}");
}

#[test]
fn modes_u1_and_u2_drop_exactly_their_terms() {
    let base = Params::default();
    let inp = near_reference(&base, 0.0);
    let mut g = Controller::new(base).unwrap();
    let l = g.rbf().weight_len();
    let w: Vec<f64> = (0..l).map(|k| (k % 13) as f64 * 0.01).collect();
    g.set_weights(Arm::Left, &w).unwrap();
    let og = g.evaluate(&inp, 0.0).unwrap();
    for mode in [Mode::U1, Mode::U2] {
        let mut p = base;
        p.mode = mode;
        let mut c = Controller::new(p).unwrap();
        c.set_weights(Arm::Left, &w).unwrap();
        let o = c.step(&inp, 0.0, 1e-3).unwrap();
        assert_eq!(c.weights(Arm::Left), &w[..], "no adaptation in {mode:?}");
        assert!(c.weights(Arm::Right).iter().all(|&x| x == 0.0));
        for i in 0..2 {
            let a = &o.arms[i];
            assert_eq!(a.f_hat, Vector3::zeros());
            assert_eq!(a.phi_b, Vector3::zeros());
            let j = p.arms[i].kinematics.object_jacobian(&inp.q[i]);
            let tau = -p.arms[i].k2.component_mul(&a.z) - j.transpose() * o.p - j.transpose() * p.arms[i].fd;
            assert!((a.tau_unsaturated - tau).norm() < 1e-12);
        }
        if mode == Mode::U1 {
            assert_eq!(o.p, og.p);
            assert_eq!(o.sigma, og.sigma);
            assert_eq!(o.arms[0].alpha, og.arms[0].alpha);
            // GANN = u1 − M F̂ − (1 − M) Φ^b.
            let a = &og.arms[0];
            let diff = o.arms[0].tau_unsaturated - a.switch_weight * a.f_hat - (1.0 - a.switch_weight) * a.phi_b;
            assert!((diff - a.tau_unsaturated).norm() < 1e-12);
        } else {
            assert_eq!(o.p, Vector3::zeros());
            assert_eq!(o.sigma, Vector3::zeros());
            for i in 0..2 {
                let j = p.arms[i].kinematics.object_jacobian(&inp.q[i]);
                let alpha = j.try_inverse().unwrap() * (inp.xd_dot - p.k1.component_mul(&o.e));
                assert!((o.arms[i].alpha - alpha).norm() < 1e-12);
            }
            // The funnel is still monitored.
            assert_eq!(o.xi, og.xi);
        }
    }
}

#[test]
fn torque_saturation_is_flagged() {
    let mut p = Params::default();
    let inp = inputs_at(&p, Vector3::new(0.6, 0.15, 0.1), Vector3::new(0.3, -0.3, 0.5), 0.0);
    let o = Controller::new(p).unwrap().evaluate(&inp, 0.0).unwrap();
    assert!(!o.arms[0].saturated || o.arms[0].tau_unsaturated.iter().zip(&p.tau_max).any(|(t, m)| t.abs() > *m));
    p.tau_max = Vector3::repeat(0.5);
    let o = Controller::new(p).unwrap().evaluate(&inp, 0.0).unwrap();
    for a in &o.arms {
        assert!(a.saturated);
        for j in 0..3 {
            assert!(a.tau[j].abs() <= 0.5);
            if a.tau_unsaturated[j].abs() > 0.5 {
                assert_eq!(a.tau[j], 0.5 * a.tau_unsaturated[j].signum());
            } else {
                assert_eq!(a.tau[j], a.tau_unsaturated[j]);
            }
        }
    }
    p.tau_max = Vector3::repeat(*gann::param("tau_max").range.end());
    let o = Controller::new(p).unwrap().evaluate(&inp, 0.0).unwrap();
    assert!(!o.arms[0].saturated && !o.arms[1].saturated);
    assert_eq!(o.arms[0].tau, o.arms[0].tau_unsaturated);
}

// ---------------------------------------------------------------- funnel violation and the first step

#[test]
fn outside_the_funnel_outputs_stay_finite_and_the_flag_is_raised_once_per_entry() {
    let p = Params::default();
    let mut c = Controller::new(p).unwrap();
    let inside = initial_inputs(&p);
    c.step(&inside, 0.0, 1e-3).unwrap();
    // Far off: e ≈ 0.15 on y at t = 2 s where φ ≈ 0.013.
    let t = 2.0;
    let [xd, _, _] = circle(t);
    let far = inputs_at(&p, xd + Vector3::new(0.0, 0.15, 0.0), Vector3::zeros(), t);
    let o1 = c.step(&far, t, 1e-3).unwrap();
    assert!(o1.outside_funnel && o1.outside_axes[1] && o1.left_funnel_now);
    assert!(o1.xi[1] > 1.0, "xi is reported unclamped");
    assert!(finite_outputs(&o1));
    let o2 = c.step(&far, t + 1e-3, 1e-3).unwrap();
    assert!(o2.outside_funnel && !o2.left_funnel_now, "warn once per entry");
    // Back inside, then out again: a new entry.
    let [xd, _, _] = circle(t + 2e-3);
    let back = inputs_at(&p, xd, Vector3::zeros(), t + 2e-3);
    let o3 = c.step(&back, t + 2e-3, 1e-3).unwrap();
    assert!(!o3.outside_funnel && !o3.left_funnel_now, "xi = {}", o3.xi);
    let o4 = c.step(&far, t + 3e-3, 1e-3).unwrap();
    assert!(o4.outside_funnel && o4.left_funnel_now);
    // Extremely far (ξ ≫ 1) and exactly on the bound (ξ = 1): still finite.
    let huge = inputs_at(&p, xd + Vector3::new(-0.2, 0.1, 0.6), Vector3::new(1.0, 1.0, 1.0), t);
    assert!(finite_outputs(&c.step(&huge, t + 4e-3, 1e-3).unwrap()));
    assert!(finite_outputs(&c.evaluate(&huge, t).unwrap()));
}

#[test]
fn first_step_refuses_an_initial_error_outside_the_funnel_and_changes_nothing() {
    let p = Params::default();
    let mut c = Controller::new(p).unwrap();
    // e_y(0) = 0.25 > ρ0 = 0.2.
    let [xd, _, _] = circle(0.0);
    let bad = inputs_at(&p, xd + Vector3::new(0.0, 0.25, 0.0), Vector3::zeros(), 0.0);
    let before = c.weights(Arm::Left).to_vec();
    let err = c.step(&bad, 0.0, 1e-3).unwrap_err();
    assert!(matches!(err, StepError::InitialErrorOutsideFunnel { .. }));
    let msg = err.to_string();
    assert!(msg.contains("e(0)") && msg.contains("0.2000") && msg.contains("-0.2000"), "{msg}");
    assert_eq!(c.step_count(), 0);
    assert_eq!(c.weights(Arm::Left), &before[..]);
    // The start time shifts the funnel clock: e(0) inside at a later start.
    c.set_start_time(10.0);
    let good = initial_inputs(&p);
    let mut good10 = good;
    let [xd10, xdd10, xddd10] = circle(0.0);
    good10.xd = xd10;
    good10.xd_dot = xdd10;
    good10.xd_ddot = xddd10;
    assert!(c.step(&good10, 10.0, 1e-3).is_ok());
    // Later steps accept e outside (it is reported, not refused).
    assert!(c.step(&bad, 10.001, 1e-3).unwrap().outside_funnel);
    // Evaluate never checks.
    let fresh = Controller::new(p).unwrap();
    assert!(fresh.evaluate(&bad, 0.0).is_ok());
}

#[test]
fn invalid_inputs_and_step_sizes_are_refused() {
    let p = Params::default();
    let mut c = Controller::new(p).unwrap();
    let mut inp = initial_inputs(&p);
    inp.qd[1][2] = f64::NAN;
    let e = c.step(&inp, 0.0, 1e-3).unwrap_err();
    assert!(e.to_string().contains("right.qd[3]"), "{e}");
    let inp = initial_inputs(&p);
    assert!(matches!(c.step(&inp, 0.0, 0.0), Err(StepError::BadStepSize { .. })));
    assert!(matches!(c.step(&inp, 0.0, f64::INFINITY), Err(StepError::BadStepSize { .. })));
    assert_eq!(c.step_count(), 0);
}

#[test]
fn evaluate_changes_nothing() {
    let p = Params::default();
    let c = Controller::new(p).unwrap();
    let inp = initial_inputs(&p);
    let a = c.evaluate(&inp, 0.0).unwrap();
    let b = c.evaluate(&inp, 0.0).unwrap();
    assert_eq!(a, b);
    assert_eq!(c.step_count(), 0);
    assert!(!a.left_funnel_now);
}

#[test]
fn singular_jacobian_keeps_outputs_finite() {
    let p = Params::default();
    let c = Controller::new(p).unwrap();
    let kin = p.arms[0].kinematics;
    // The planar chain is singular where joints 1, 2, 3 are collinear: find
    // that elbow angle by bisection on det J.
    let det = |e1: f64| kin.object_jacobian(&Vector3::new(0.1, e1, 0.3)).determinant();
    let (mut lo, mut hi) = (-0.5, 0.8);
    assert!(det(lo) * det(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(lo) * det(mid) <= 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let mut inp = initial_inputs(&p);
    inp.q[0] = Vector3::new(0.1, 0.5 * (lo + hi), 0.3);
    inp.qd[0] = Vector3::new(0.1, -0.2, 0.3);
    let o = c.evaluate(&inp, 0.0).unwrap();
    assert!(o.arms[0].pseudo_inverse_svd && !o.arms[1].pseudo_inverse_svd);
    assert!(finite_outputs(&o));
}

/// A step so long that the Euler leakage `1 − hΘγ` would turn negative is refused,
/// and nothing changes.
#[test]
fn step_too_long_for_the_adaptation_is_refused() {
    let mut c = gann::Controller::new(gann::Params::default()).unwrap();
    let limit = 1.0 / (2.0 * 0.01);
    let before = c.weights(gann::Arm::Left).to_vec();
    let inputs = gann::Inputs::default();
    match c.step(&inputs, 0.0, limit) {
        Err(gann::StepError::StepTooLongForAdaptation { h, limit: l }) => assert_eq!((h, l), (limit, limit)),
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert_eq!(c.step_count(), 0);
    assert_eq!(c.weights(gann::Arm::Left), &before[..]);
}
