//! The parts of one arm's deferred step (`cargo bench -p gann --bench
//! deferred_parts`), on the same weights and 64 sets of factors: the direct
//! step (read-modify-write), the network's read-only pass over flat weights
//! (the direct kernel's read) and over the position-major layout of
//! `rbf::Weights`, that read with P pending updates (their products `S_k|ᵀS|`), the
//! deferred step with P slices (read, one slice folded in the same pass, the
//! update appended), the same three (direct, read, deferred step)
//! with every other kernel this CPU runs, both arms' deferred steps and
//! both arms' read-only passes one after the other (twice the weights:
//! against twice one arm, what the L2 costs when the step's bookkeeping is
//! added to both arms' weights), and the time of 122 k
//! independent vector FMAs at this core's peak (the fold's FMA count for 16
//! updates into 61 236 weights).
//! µs per call, one arm; docs/performance.md §2.

mod common;

use gann::rbf::{Kernel, Update, UpdateScheme, Weights};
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
    let fs = &factors;
    let mut direct = w0.clone();
    let mut weights = Weights::zeros(&rbf);
    weights.set(&w0);
    let mut cases = common::Cases::default();
    cases.add("direct step", |k| {
        black_box(rbf.output_and_update(&factors[k % 64], &mut direct[..], 0.999_98, &g));
    });
    cases.add("read-only pass, flat weights", |k| {
        black_box(rbf.output(&factors[k % 64], &w0[..]));
    });
    cases.add("read-only pass, deferred weights", |k| {
        black_box(rbf.output(&factors[k % 64], &weights));
    });
    for p in [1usize, 3, 9, 27] {
        // Update e was appended e steps after the oldest: the slices
        // folded since then are done for it.
        let pending: Vec<Update> = (0..p)
            .map(|e| Update { factors: fs[e], coef: g, unfolded: (((1u64 << p) - 1) & !((1u64 << e) - 1)) as u32 })
            .collect();
        let mut read = Weights::zeros(&rbf);
        read.set_scheme(&rbf, UpdateScheme::Deferred { slices: p }).unwrap();
        read.load(&w0, 1.0, 0, &pending);
        cases.add(&format!("read + {p} pending products"), move |k| {
            black_box(rbf.output(&fs[k % 64], &read));
        });
        let mut step = Weights::zeros(&rbf);
        step.set_scheme(&rbf, UpdateScheme::Deferred { slices: p }).unwrap();
        step.set(&w0);
        cases.add(&format!("deferred step, {p} slices"), move |k| {
            black_box(rbf.output_and_update(&fs[k % 64], &mut step, 0.999_98, &g));
        });
    }
    let mut arms = [weights.clone(), weights.clone()];
    cases.add("both arms' deferred steps, 9 slices", move |k| {
        for w in &mut arms {
            black_box(rbf.output_and_update(&fs[k % 64], w, 0.999_98, &g));
        }
    });
    let arms = [weights.clone(), weights.clone()];
    cases.add("both arms' read-only passes, deferred weights", move |k| {
        for w in &arms {
            black_box(rbf.output(&fs[k % 64], w));
        }
    });
    // The other kernels this CPU runs (the FMUs choose the fastest; the
    // others are what a CPU without AVX-512, or off x86-64, runs).
    for kernel in Kernel::ALL.into_iter().filter(|&k| k.available() && k != rbf.kernel()) {
        let mut rbf = rbf;
        rbf.set_kernel(kernel);
        let name = kernel.name();
        let mut direct = w0.clone();
        cases.add(&format!("{name} kernel: direct step"), move |k| {
            black_box(rbf.output_and_update(&fs[k % 64], &mut direct[..], 0.999_98, &g));
        });
        let read = weights.clone();
        cases.add(&format!("{name} kernel: read-only pass, deferred weights"), move |k| {
            black_box(rbf.output(&fs[k % 64], &read));
        });
        let mut step = weights.clone();
        cases.add(&format!("{name} kernel: deferred step, 9 slices"), move |k| {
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
    let medians = cases.run(21, 320);
    let median = |name: &str| common::median(&medians, name);
    let pairs = [
        ("deferred steps", "both arms' deferred steps, 9 slices", "deferred step, 9 slices"),
        ("read-only passes", "both arms' read-only passes, deferred weights", "read-only pass, deferred weights"),
    ];
    for (what, both, one) in pairs {
        if let (Some(both), Some(one)) = (median(both), median(one)) {
            println!("both arms / one arm, {what}: {:.2} (2 while both arms' working set fits the L2)", both / one);
        }
    }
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
