//! The NN-pass kernels (portable, AVX2+FMA, AVX-512F, whichever this CPU
//! runs; a kernel named in `GANN_REQUIRE_KERNELS` that cannot run fails the
//! tests) against the explicit regressor, and against each other, for every
//! grid size (blocks of 96, 729 and 3072 weights) and every alignment of the
//! weight slice (the AVX-512 kernel peels each block up to a cache line).

mod common;

use gann::rbf::Kernel;
use gann::{Arm, Controller, Inputs, Params};
use nalgebra::Vector3;

fn weights(len: usize, seed: usize) -> Vec<f64> {
    (0..len).map(|k| (((k + seed) * 7919 % 1000) as f64 / 500.0 - 1.0) * 0.3).collect()
}

#[test]
fn every_kernel_matches_the_explicit_regressor_at_every_alignment() {
    let kernels = common::kernels();
    for centres in [2, 3, 4] {
        let mut params = Params::default();
        params.nn.centres = centres;
        let rbf = *Controller::new(params).unwrap().rbf();
        let l = rbf.weight_len();
        let f = rbf.factors(&[0.1, 0.5, 0.2, 0.3, -0.2, 0.1], &[0.1, 0.5, 0.2, 0.0, 0.4, -1.0, 0.3, 0.2, 0.1]);
        let mut s = vec![0.0; rbf.nodes()];
        rbf.regressor(&f, &mut s);
        let (decay, gain) = (0.999_98, Vector3::new(1e-3, -2e-3, 5e-4));
        for offset in 0..8 {
            let w0 = weights(l, offset);
            let mut expect_f = Vector3::zeros();
            let mut expect_w = w0.clone();
            for n in 0..rbf.nodes() {
                for j in 0..3 {
                    expect_f[j] += w0[3 * n + j] * s[n];
                    expect_w[3 * n + j] = decay * w0[3 * n + j] + gain[j] * s[n];
                }
            }
            let mut updated: Vec<(Kernel, Vec<f64>)> = Vec::new();
            for &kernel in &kernels {
                let mut r = rbf;
                assert!(r.set_kernel(kernel));
                // The slice starts `offset` doubles into the buffer.
                let mut buf = vec![0.0; l + 8];
                buf[offset..offset + l].copy_from_slice(&w0);
                let w = &mut buf[offset..offset + l];
                let read = r.output(&f, w);
                assert!(
                    (read - expect_f).norm() < 1e-12 * expect_f.norm().max(1.0),
                    "{kernel:?} n={centres} +{offset}: {read} vs {expect_f}"
                );
                let got = r.output_and_update(&f, w, decay, &gain);
                assert!(
                    (got - expect_f).norm() < 1e-12 * expect_f.norm().max(1.0),
                    "{kernel:?} n={centres} +{offset}: {got} vs {expect_f}"
                );
                let d = w.iter().zip(&expect_w).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(d < 1e-15, "{kernel:?} n={centres} +{offset}: weights off by {d}");
                assert!(
                    buf[..offset].iter().chain(&buf[offset + l..]).all(|&x| x == 0.0),
                    "{kernel:?} wrote outside the slice"
                );
                updated.push((kernel, buf[offset..offset + l].to_vec()));
            }
            // Both vector kernels compute fma(g_j s_o, I_i, decay·w): the same bits.
            let vector: Vec<_> = updated.iter().filter(|(k, _)| *k != Kernel::Portable).collect();
            for pair in vector.windows(2) {
                assert!(pair[0].1 == pair[1].1, "{:?} and {:?} updated differently", pair[0].0, pair[1].0);
            }
        }
    }
}

#[test]
fn closed_loop_steps_agree_across_kernels() {
    let p = Params::default();
    let mut runs = Vec::new();
    for kernel in common::kernels() {
        let mut c = Controller::new(p).unwrap();
        assert!(c.rbf_mut().set_kernel(kernel));
        let mut taus = Vec::new();
        for k in 0..300 {
            let t = k as f64 * 1e-3;
            let x = Vector3::new(0.6 + 0.01 * (3.0 * t).sin(), 0.1, 0.05);
            let mut inp = Inputs { xd: Vector3::new(0.6, 0.1, 0.0), ..Inputs::default() };
            for i in 0..2 {
                let q = p.arms[i].kinematics.inverse_kinematics(&x).expect("reachable");
                inp.q[i] = q + Vector3::new(0.002, -0.001, 0.003) * (i as f64 * 2.0 - 1.0);
                inp.qd[i] = Vector3::new(0.1, -0.2, 0.05) * (3.0 * t).cos();
            }
            let o = c.step(&inp, t, 1e-3).unwrap();
            taus.push([o.arms[0].tau, o.arms[1].tau]);
        }
        assert!(c.weights(Arm::Left).iter().any(|&x| x != 0.0), "the weights never adapted");
        runs.push((kernel, taus, c.weights(Arm::Left).to_vec()));
    }
    let (k0, t0, w0) = &runs[0];
    for (k, t, w) in &runs[1..] {
        for (a, b) in t0.iter().zip(t) {
            for i in 0..2 {
                assert!((a[i] - b[i]).norm() < 1e-10 * a[i].norm().max(1.0), "{k0:?} vs {k:?}: {} vs {}", a[i], b[i]);
            }
        }
        let d = w0.iter().zip(w).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let scale = w0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(d <= 1e-10 * scale.max(1e-300), "{k0:?} vs {k:?}: weights differ by {d} (max |w| {scale})");
    }
}

#[test]
fn weights_start_a_cache_line_so_that_runs_do_not_depend_on_the_allocator() {
    // The AVX-512 kernel's summation order follows the cache lines of the weights.
    let mut c = Controller::new(Params::default()).unwrap();
    let clone = c.clone();
    for arm in [Arm::Left, Arm::Right] {
        assert!(c.adaptive_weights(arm).starts_a_cache_line());
        assert!(clone.adaptive_weights(arm).starts_a_cache_line());
    }
    let w: Vec<f64> = (0..c.rbf().weight_len()).map(|k| (k % 17) as f64 * 1e-3).collect();
    c.set_weights(Arm::Left, &w).unwrap();
    assert_eq!(c.weights(Arm::Left), &w[..]);
    let half = vec![0.5; w.len()];
    c.restore(c.dynamic_state(), |l, r| {
        l.load(&half, 1.0, 0, &[]);
        r.load(&w, 1.0, 0, &[]);
    });
    assert!(c.weights(Arm::Left).iter().all(|&x| x == 0.5) && c.weights(Arm::Right) == w);
}

#[test]
fn a_required_kernel_that_cannot_run_fails_instead_of_being_skipped() {
    let portable_only = |k: Kernel| k == Kernel::Portable;
    for spec in ["avx2", "avx512", "portable,avx512", " avx2 , portable "] {
        let err = common::resolve(Some(spec), portable_only).unwrap_err();
        assert!(err.contains("cannot run"), "{spec}: {err}");
    }
    assert!(common::resolve(Some("avx1024"), |_| true).unwrap_err().contains("unknown kernel"));
    assert_eq!(common::resolve(Some("portable"), portable_only).unwrap(), vec![Kernel::Portable]);
    assert_eq!(common::resolve(Some("all-detected"), portable_only).unwrap(), vec![Kernel::Portable]);
    assert_eq!(common::resolve(None, |_| true).unwrap(), Kernel::ALL.to_vec());
    assert_eq!(common::resolve(Some("avx2,avx512"), |_| true).unwrap(), Kernel::ALL.to_vec());
    // This CPU: whatever it reports as runnable is what the tests run.
    assert!(common::resolve(None, Kernel::available).unwrap().contains(&Kernel::best()));
}
