//! The parts of one arm's deferred step (`cargo bench -p gann --bench
//! deferred_parts`), on the same weights and 64 sets of factors: the direct
//! step (read-modify-write), the network's read-only pass, the read with K
//! pending updates, the fold of K updates alone (load + fold, minus the
//! load), the deferred step with N = K, and the time of the fold's FMA count
//! at this core's peak (122 k independent vector FMAs in registers, the
//! count of a fold of 16 updates into 61 236 weights). µs per call, one arm;
//! docs/performance.md "Where the time went".

mod common;

use gann::rbf::{Kernel, Update, Weights};
use gann::{Controller, Params};
use nalgebra::Vector3;
use std::hint::black_box;

fn main() {
    let rbf = *Controller::new(Params::default()).unwrap().rbf();
    let factors: Vec<_> = (0..64)
        .map(|k| {
            let x = k as f64 * 0.01;
            rbf.factors(&[0.1 + x, 0.5, 0.2, 0.3, -0.2, 0.1], &[0.1, 0.5 - x, 0.2, 0.0, 0.4, -1.0, 0.3, 0.2, 0.1 + x])
        })
        .collect();
    let w0: Vec<f64> = (0..rbf.weight_len()).map(|k| (k % 13) as f64 * 1e-3).collect();
    let g = Vector3::new(1e-4, -2e-4, 1e-4);
    let (fs, w) = (&factors, &w0);
    let mut direct = w0.clone();
    let mut load_alone = Weights::zeros(&rbf);
    load_alone.set_capacity(&rbf, 32);
    let mut cases = common::Cases::default();
    cases.add("direct step (N = 0)", |k| {
        black_box(rbf.output_and_update(&factors[k % 64], &mut direct[..], 0.999_98, &g));
    });
    cases.add("read-only pass", |k| {
        black_box(rbf.output(&factors[k % 64], &w0[..]));
    });
    cases.add("load the weights alone", |_| {
        load_alone.load(&w0, 0.999, &[]);
        black_box(load_alone.stored()[0]);
    });
    for n in [4usize, 8, 16, 32] {
        // At most 31 pending: a 32nd update would fold.
        let pending: Vec<Update> = (0..n.min(31)).map(|e| Update { factors: fs[e], coef: g }).collect();
        let mut read = Weights::zeros(&rbf);
        read.set_capacity(&rbf, 32);
        read.load(&w0, 1.0, &pending);
        cases.add(&format!("read + {} pending products", pending.len()), move |k| {
            black_box(rbf.output(&fs[k % 64], &read));
        });
        let mut fold = Weights::zeros(&rbf);
        fold.set_capacity(&rbf, 32);
        cases.add(&format!("load + fold {} updates", pending.len()), move |_| {
            fold.load(w, 0.999, &pending);
            fold.fold(&rbf);
            black_box(fold.stored()[0]);
        });
        let mut step = Weights::zeros(&rbf);
        step.set_capacity(&rbf, n);
        step.set(&w0);
        cases.add(&format!("deferred step, N = {n}"), move |k| {
            black_box(rbf.output_and_update(&fs[k % 64], &mut step, 0.999_98, &g));
        });
    }
    #[cfg(target_arch = "x86_64")]
    if Kernel::Avx512.available() {
        // SAFETY: AVX-512F detected.
        cases.add("122 k vector FMAs in registers", |_| {
            black_box(unsafe { peak::fmas() });
        });
    }
    cases.filter_by_argument(0);
    println!("one arm: {} weights", rbf.weight_len());
    cases.run(21, 320);
}

#[cfg(target_arch = "x86_64")]
mod peak {
    use std::arch::x86_64::*;
    use std::hint::black_box;

    /// 122 k independent vector FMAs (12 chains), AVX-512F.
    #[target_feature(enable = "avx512f")]
    pub unsafe fn fmas() -> f64 {
        let mut acc = [_mm512_set1_pd(1.0); 12];
        let (x, y) = (_mm512_set1_pd(black_box(0.999)), _mm512_set1_pd(black_box(1e-9)));
        for _ in 0..122_000 / 12 {
            for a in acc.iter_mut() {
                *a = _mm512_fmadd_pd(*a, x, y);
            }
        }
        _mm512_reduce_add_pd(acc.iter().fold(_mm512_setzero_pd(), |s, a| _mm512_add_pd(s, *a)))
    }
}
