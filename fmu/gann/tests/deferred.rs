//! The deferred weight updates (`rbf::Weights`) against the direct kernel
//! (flat weights, one read-modify-write pass per step): random steps with
//! `M = 0` spells, scheme changes and a save/restore in the middle of a
//! history, for every kernel this CPU runs (a kernel named in
//! `GANN_REQUIRE_KERNELS` that cannot run fails the tests); and the 20 s
//! closed-loop circle.

mod common;

use gann::rbf::deferred::default_slices;
use gann::rbf::MAX_HISTORY;
use gann::rbf::{Factors, Kernel, Update, UpdateScheme, Weights};
use gann::{Arm, Controller, Inputs, Params, Rbf};
use nalgebra::Vector3;
use testkit::{ClosedLoop, Step};

/// xorshift64*: reproducible numbers without a dependency.
struct Rng(u64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn rbf(centres: usize, kernel: Kernel) -> Rbf {
    let mut p = Params::default();
    p.nn.centres = centres;
    let mut r = *Controller::new(p).unwrap().rbf();
    assert!(r.set_kernel(kernel), "{kernel:?} cannot run here");
    r
}

/// Factors at a random `Z` inside (and a little outside) the grid.
fn random_factors(rbf: &Rbf, rng: &mut Rng) -> Factors {
    let z = |axes: &[gann::rbf::Axis], rng: &mut Rng| -> Vec<f64> {
        axes.iter().map(|a| rng.uniform(a.lo - 0.2 * a.half_width(), a.hi + 0.2 * a.half_width())).collect()
    };
    let za: [f64; 6] = z(&rbf.axes_a, rng).try_into().unwrap();
    let zb: [f64; 9] = z(&rbf.axes_b, rng).try_into().unwrap();
    rbf.factors(&za, &zb)
}

fn max_abs(w: &[f64]) -> f64 {
    w.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// `steps` random steps of the deferred and the direct update from the same
/// random weights. Every 97 steps a spell of `M = 0` (zero gain) of up to 40
/// steps; at step `steps / 3` the scheme changes (to direct and back); at
/// `steps / 2` the deferred weights are saved and loaded into a fresh
/// instance, which must then replay the original bit for bit.
fn agree(centres: usize, kernel: Kernel, slices: usize, steps: usize) {
    let scheme = UpdateScheme::Deferred { slices };
    let rbf = rbf(centres, kernel);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ (centres * 131 + slices) as u64);
    let w0: Vec<f64> = (0..rbf.weight_len()).map(|_| rng.uniform(-0.3, 0.3)).collect();
    let mut direct = w0.clone();
    let mut deferred = Weights::zeros(&rbf);
    deferred.set_scheme(&rbf, scheme).unwrap();
    deferred.set(&w0);
    let mut restored: Option<Weights> = None;
    let mut zero_until = 0;
    let mut pending_seen = 0;
    for k in 0..steps {
        let f = random_factors(&rbf, &mut rng);
        let decay = 1.0 - rng.uniform(0.0, 0.05);
        if k % 97 == 50 {
            zero_until = k + (rng.uniform(1.0, 40.0) as usize);
        }
        let gain = if k < zero_until { Vector3::zeros() } else { Vector3::from_fn(|_, _| rng.uniform(-0.02, 0.02)) };
        if k == steps / 3 {
            deferred.set_scheme(&rbf, UpdateScheme::Direct).unwrap();
        }
        if k == steps / 3 + 5 {
            deferred.set_scheme(&rbf, scheme).unwrap();
        }
        if k == steps / 2 {
            let pending: Vec<Update> = deferred.pending().collect();
            let mut fresh = Weights::zeros(&rbf);
            fresh.set_scheme(&rbf, scheme).unwrap();
            fresh.load(&deferred.stored(), deferred.scale(), deferred.cursor(), &pending);
            restored = Some(fresh);
        }
        let expect = rbf.output_and_update(&f, &mut direct[..], decay, &gain);
        let got = rbf.output_and_update(&f, &mut deferred, decay, &gain);
        pending_seen = pending_seen.max(deferred.pending().count());
        let scale = expect.norm().max(1e-3);
        assert!((got - expect).norm() < 1e-11 * scale, "{kernel:?} n={centres} N={slices} step {k}: {got} vs {expect}");
        if let Some(r) = &mut restored {
            let again = rbf.output_and_update(&f, r, decay, &gain);
            assert_eq!(
                again, got,
                "{kernel:?} n={centres} N={slices} step {k}: the restored weights replay differently"
            );
        }
        if k % 211 == 0 || k + 1 == steps {
            let exact = deferred.folded(&rbf);
            let d = max_diff(&exact, &direct);
            assert!(d < 1e-13 * max_abs(&direct), "{kernel:?} n={centres} N={slices} step {k}: weights off by {d}");
        }
    }
    assert!(restored.is_some());
    assert_eq!(pending_seen, slices, "{kernel:?} n={centres}: the history never filled up");
}

#[test]
fn deferred_and_direct_updates_agree_over_random_steps() {
    for kernel in common::kernels() {
        for slices in [1, 3, 9, 27] {
            agree(3, kernel, slices, 3000);
        }
        agree(2, kernel, 4, 2000);
        agree(2, kernel, MAX_HISTORY, 2000);
        agree(4, kernel, 16, 120);
    }
}

#[test]
fn output_without_update_includes_the_pending_updates() {
    for kernel in common::kernels() {
        let rbf = rbf(3, kernel);
        let mut rng = Rng(7);
        let mut w = Weights::zeros(&rbf);
        let mut direct = vec![0.0; rbf.weight_len()];
        for _ in 0..default_slices(3) / 2 {
            let f = random_factors(&rbf, &mut rng);
            let g = Vector3::new(0.01, -0.02, 0.005);
            rbf.output_and_update(&f, &mut direct[..], 0.999, &g);
            rbf.output_and_update(&f, &mut w, 0.999, &g);
        }
        assert!(w.pending().count() > 0);
        let f = random_factors(&rbf, &mut rng);
        let (a, b) = (rbf.output(&f, &w), rbf.output(&f, &direct[..]));
        assert!((a - b).norm() < 1e-12 * b.norm() && b.norm() > 0.0, "{kernel:?}: {a} vs {b}");
    }
}

/// A copy of `c` built from what the FMU state holds (dynamic state, and per
/// arm the stored weights, scale and pending updates).
fn restored_copy(c: &Controller) -> Controller {
    let mut fresh = Controller::new(*c.params()).unwrap();
    let [l, r] = [Arm::Left, Arm::Right].map(|a| c.adaptive_weights(a));
    let (pl, pr): (Vec<Update>, Vec<Update>) = (l.pending().collect(), r.pending().collect());
    fresh.restore(c.dynamic_state(), |wl, wr| {
        wl.load(&l.stored(), l.scale(), l.cursor(), &pl);
        wr.load(&r.stored(), r.scale(), r.cursor(), &pr);
    });
    fresh
}

/// The controller with deferred updates (default N) against the direct
/// kernel over 3000 steps of random joint states: spells far outside
/// the NN domain (switch weight 0: M = 0, nothing appended), back inside, a
/// change of N and back, and at step 1500, with updates pending, a copy
/// restored from the state, which must replay bit for bit.
#[test]
fn controller_steps_agree_with_the_direct_kernel_across_spells_outside_the_domain_and_a_restore() {
    let p = Params::default();
    let mut direct = Controller::new(p).unwrap();
    direct.set_update_scheme(UpdateScheme::Direct).unwrap();
    let mut deferred = Controller::new(p).unwrap();
    let mut rng = Rng(0x5EED);
    let mut copy: Option<Controller> = None;
    let (mut outside_seen, mut inside_seen) = (false, false);
    let x = Vector3::new(0.65, 0.1, 0.0);
    for k in 0..3000 {
        let t = k as f64 * 1e-3;
        let outside = (k / 250) % 3 == 1;
        let mut inp = Inputs { xd: x, ..Inputs::default() };
        for i in 0..2 {
            let q0 = p.arms[i].kinematics.inverse_kinematics(&x).expect("reachable");
            let spread = if outside { 3.0 } else { 0.05 };
            inp.q[i] = q0 + Vector3::from_fn(|_, _| rng.uniform(-spread, spread));
            inp.qd[i] = Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        }
        if k == 2000 {
            deferred.set_update_scheme(UpdateScheme::Deferred { slices: 3 }).unwrap();
        }
        if k == 2100 {
            deferred.set_update_scheme(UpdateScheme::Deferred { slices: default_slices(3) }).unwrap();
        }
        if k == 1500 {
            assert!(deferred.adaptive_weights(Arm::Left).pending().count() > 0, "nothing pending at the save");
            copy = Some(restored_copy(&deferred));
        }
        let (a, b) = (direct.step(&inp, t, 1e-3).unwrap(), deferred.step(&inp, t, 1e-3).unwrap());
        for i in 0..2 {
            outside_seen |= b.arms[i].switch_weight == 0.0;
            inside_seen |= b.arms[i].switch_weight == 1.0;
            let (ta, tb) = (a.arms[i].tau, b.arms[i].tau);
            assert!((ta - tb).norm() <= 1e-9 * ta.norm().max(1e-6), "step {k} arm {i}: {ta} vs {tb}");
            let (na, nb) = (a.arms[i].weight_norm, b.arms[i].weight_norm);
            assert!((na - nb).norm() <= 1e-9 * na.norm().max(1e-12), "step {k} arm {i}: weight norms {na} vs {nb}");
        }
        if let Some(c) = &mut copy {
            let again = c.step(&inp, t, 1e-3).unwrap();
            for i in 0..2 {
                assert_eq!(again.arms[i].tau, b.arms[i].tau, "step {k}: the restored copy replays differently");
            }
            if k == 1999 {
                copy = None;
            }
        }
    }
    assert!(outside_seen && inside_seen, "the inputs never left or never entered the NN domain");
    let (wa, wb) = (direct.weights(Arm::Right), deferred.weights(Arm::Right));
    let d = max_diff(&wa, &wb);
    assert!(max_abs(&wa) > 0.0 && d <= 1e-12 * max_abs(&wa), "weights differ by {d} (max |w| {})", max_abs(&wa));
}

/// The 20 s circle task in closed loop with the plant (1 ms steps): joint
/// angles, velocities, torques and weight norms of every step.
fn closed_loop(scheme: UpdateScheme, kernel: Kernel) -> Vec<[f64; 24]> {
    let mut c = Controller::new(Params::default()).unwrap();
    c.set_update_scheme(scheme).unwrap();
    assert!(c.rbf_mut().set_kernel(kernel));
    let mut circle = ClosedLoop::circle_task(c);
    let mut out = Vec::new();
    for _ in 0..20_000 {
        let Step { inputs, outputs: o, .. } = circle.step().unwrap();
        let mut row = [0.0; 24];
        for i in 0..2 {
            for j in 0..3 {
                row[12 * i + j] = inputs.q[i][j];
                row[12 * i + 3 + j] = inputs.qd[i][j];
                row[12 * i + 6 + j] = o.arms[i].tau[j];
                row[12 * i + 9 + j] = o.arms[i].weight_norm[j];
            }
        }
        out.push(row);
    }
    out
}

/// Largest difference of `b` from `a` over `steps`, each signal relative to
/// its largest magnitude in `a`.
fn trajectory_difference(a: &[[f64; 24]], b: &[[f64; 24]], steps: usize) -> f64 {
    let mut worst: f64 = 0.0;
    for col in 0..24 {
        let scale = a.iter().fold(0.0f64, |m, r| m.max(r[col].abs())).max(1e-300);
        for (x, y) in a[..steps].iter().zip(&b[..steps]) {
            worst = worst.max((x[col] - y[col]).abs() / scale);
        }
    }
    worst
}

/// The closed loop amplifies rounding differences from t ≈ 4.5 s on (by
/// ≈ 10⁷ within 2 s: torque chatter), so the kernels themselves (AVX-512,
/// AVX2, portable: the same sums in another order) differ by ≈ 1e-6 over the
/// 20 s. The deferred updates must agree within 1e-9 while the loop does not
/// amplify (the first 5 s), and over the 20 s differ no more than 10× as
/// much as the direct kernels differ among themselves.
#[test]
fn circle_trajectory_matches_the_direct_kernel() {
    let best = Kernel::best();
    let direct = closed_loop(UpdateScheme::Direct, best);
    let deferred = closed_loop(UpdateScheme::Deferred { slices: default_slices(3) }, best);
    assert!(direct[19_999][9] > 0.0, "the weights never adapted");
    let early = trajectory_difference(&direct, &deferred, 5000);
    let whole = trajectory_difference(&direct, &deferred, 20_000);
    println!("20 s circle, deferred vs direct ({best:?}): {early:.2e} over the first 5 s, {whole:.2e} over 20 s");
    assert!(early < 1e-9, "the deferred updates change the first 5 s of the closed loop by {early:e}");
    // Off x86-64 the portable kernel is the only one: nothing to compare with.
    let Some(other) = common::kernels().into_iter().find(|&k| k != best) else {
        println!("only the {best:?} kernel runs here: the 20 s difference is not compared with another kernel's");
        return;
    };
    let spread = trajectory_difference(&direct, &closed_loop(UpdateScheme::Direct, other), 20_000);
    println!("20 s circle, direct {other:?} vs direct {best:?}: {spread:.2e}");
    assert!(whole < 10.0 * spread, "deferred vs direct {whole:e}, the kernels among themselves {spread:e}");
}
