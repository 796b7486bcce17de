//! Cost of one GANN controller step (both arms, 2 × 20412 nodes, weight update
//! included), measured along the real circle-task trajectory of the plant, and
//! the memory-traffic floor of the same step: one read-modify-write pass over
//! the 2 × 20412 × 3 weights (957 KiB, L2-resident), with SSE2, AVX2 and
//! AVX-512 loops (the wider ones only where the CPU has them, detected at run
//! time). `cargo bench -p gann` prints medians, quartiles and the ratios.
//!
//! All measurements run round-robin (one batch of each per round), so that
//! the noise of a shared machine hits all of them alike; medians over rounds.
//!
//! The step runs with the weight updates deferred (folded every
//! `rbf::deferred::HISTORY` steps, the default), with N = 4, 8, 32, and with
//! today's direct kernel (N = 0, one read-modify-write pass per step), each
//! on its own copy of the controller and the same recorded inputs; the ratios
//! printed at the end compare the step with the direct kernel and with the
//! read-only pass.
//!
//! Also measured, for information: the NN pass alone, the step without the
//! network (mode `u1`), the 90 exps of the RBF factors, the step with 512 KiB
//! of other memory traffic between steps (as a co-simulation host causes),
//! read-only and write-only passes over the 957 KiB (the write-back to L2 is
//! what bounds the floor), and the NN pass and floor with `f32` weights (half
//! the bytes; benchmark only — the controller keeps `f64`).
//!
//! `cargo bench -p gann -- WORD` runs only the cases whose name contains WORD
//! (and the controller step).

#![allow(clippy::needless_range_loop, clippy::field_reassign_with_default)]

use gann::rbf::deferred::HISTORY;
use gann::{Arm, Controller, Mode, Params};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Instant;
use testkit::ClosedLoop;

/// Minimum, quartiles (µs).
fn quantiles(mut xs: Vec<f64>) -> [f64; 4] {
    xs.sort_by(f64::total_cmp);
    [0.0, 0.25, 0.5, 0.75].map(|p| xs[((xs.len() - 1) as f64 * p) as usize] * 1e6)
}

/// A 64-byte aligned buffer of `len` values starting `offset` values after
/// an aligned address (offset 0: every 64-byte vector is one cache line).
struct Buf<T: Copy> {
    store: Vec<Line>,
    offset: usize,
    len: usize,
    _t: std::marker::PhantomData<T>,
}

#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line([u8; 64]);

impl<T: Copy> Buf<T> {
    fn new(len: usize, offset: usize, value: T) -> Buf<T> {
        let bytes = (len + offset) * std::mem::size_of::<T>();
        let mut b = Buf { store: vec![Line([0; 64]); bytes.div_ceil(64)], offset, len, _t: std::marker::PhantomData };
        b.slice().fill(value);
        b
    }
    fn slice(&mut self) -> &mut [T] {
        // SAFETY: the store holds at least (offset + len) values of T, and T is plain data.
        unsafe { std::slice::from_raw_parts_mut((self.store.as_mut_ptr() as *mut T).add(self.offset), self.len) }
    }
}

/// The floors: `acc += w; w = d·w + g` over `w`, nothing else.
mod floor {
    /// Baseline x86-64 code (SSE2, 2 doubles per vector).
    #[inline(never)]
    pub fn rmw_sse2(w: &mut [f64], d: f64, g: f64) -> f64 {
        let mut acc = [0.0; 8];
        for chunk in w.chunks_exact_mut(8) {
            for (a, x) in acc.iter_mut().zip(chunk) {
                *a += *x;
                *x = d * *x + g;
            }
        }
        acc.iter().sum()
    }

    #[cfg(target_arch = "x86_64")]
    pub use x86::*;

    #[cfg(target_arch = "x86_64")]
    mod x86 {
        use std::arch::x86_64::*;

        /// AVX2 + FMA, 4 doubles per vector, 4 vectors per iteration.
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn rmw_avx2(w: &mut [f64], d: f64, g: f64) -> f64 {
            let (dv, gv) = (_mm256_set1_pd(d), _mm256_set1_pd(g));
            let mut acc = [_mm256_setzero_pd(); 4];
            let p = w.as_mut_ptr();
            let n = w.len() / 16 * 16;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    let x = _mm256_loadu_pd(p.add(i + 4 * k));
                    acc[k] = _mm256_add_pd(acc[k], x);
                    _mm256_storeu_pd(p.add(i + 4 * k), _mm256_fmadd_pd(dv, x, gv));
                }
                i += 16;
            }
            let mut s = [0.0; 4];
            _mm256_storeu_pd(s.as_mut_ptr(), _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3])));
            for x in &mut w[n..] {
                s[0] += *x;
                *x = d * *x + g;
            }
            s.iter().sum()
        }

        /// AVX-512F, 8 doubles per vector, 4 vectors per iteration.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn rmw_avx512(w: &mut [f64], d: f64, g: f64) -> f64 {
            let (dv, gv) = (_mm512_set1_pd(d), _mm512_set1_pd(g));
            let mut acc = [_mm512_setzero_pd(); 4];
            let p = w.as_mut_ptr();
            let n = w.len() / 32 * 32;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    let x = _mm512_loadu_pd(p.add(i + 8 * k));
                    acc[k] = _mm512_add_pd(acc[k], x);
                    _mm512_storeu_pd(p.add(i + 8 * k), _mm512_fmadd_pd(dv, x, gv));
                }
                i += 32;
            }
            let mut s = _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])));
            for x in &mut w[n..] {
                s += *x;
                *x = d * *x + g;
            }
            s
        }

        /// As `rmw_avx512`, with a software prefetch (to L1) `ahead` bytes ahead.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn rmw_avx512_prefetch(w: &mut [f64], d: f64, g: f64, ahead: usize) -> f64 {
            let (dv, gv) = (_mm512_set1_pd(d), _mm512_set1_pd(g));
            let mut acc = [_mm512_setzero_pd(); 4];
            let p = w.as_mut_ptr();
            let n = w.len() / 32 * 32;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    _mm_prefetch::<_MM_HINT_T0>((p.add(i + 8 * k) as *const i8).wrapping_add(ahead));
                }
                for k in 0..4 {
                    let x = _mm512_loadu_pd(p.add(i + 8 * k));
                    acc[k] = _mm512_add_pd(acc[k], x);
                    _mm512_storeu_pd(p.add(i + 8 * k), _mm512_fmadd_pd(dv, x, gv));
                }
                i += 32;
            }
            let mut s = _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])));
            for x in &mut w[n..] {
                s += *x;
                *x = d * *x + g;
            }
            s
        }

        /// AVX-512F read only (`Σ w`): the L2 → core read bandwidth.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn read_avx512(w: &[f64]) -> f64 {
            let mut acc = [_mm512_setzero_pd(); 4];
            let p = w.as_ptr();
            let n = w.len() / 32 * 32;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    acc[k] = _mm512_add_pd(acc[k], _mm512_loadu_pd(p.add(i + 8 * k)));
                }
                i += 32;
            }
            _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3]))) + w[n..].iter().sum::<f64>()
        }

        /// AVX-512F write only (`w = g`, nothing read): the core → L2 write-back bandwidth.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn write_avx512(w: &mut [f64], g: f64) {
            let gv = _mm512_set1_pd(g);
            let p = w.as_mut_ptr();
            let n = w.len() / 32 * 32;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    _mm512_storeu_pd(p.add(i + 8 * k), gv);
                }
                i += 32;
            }
            w[n..].fill(g);
        }

        /// AVX-512F read-modify-write of `f32` values (16 per vector).
        #[target_feature(enable = "avx512f")]
        pub unsafe fn rmw_avx512_f32(w: &mut [f32], d: f32, g: f32) -> f32 {
            let (dv, gv) = (_mm512_set1_ps(d), _mm512_set1_ps(g));
            let mut acc = [_mm512_setzero_ps(); 4];
            let p = w.as_mut_ptr();
            let n = w.len() / 64 * 64;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    let x = _mm512_loadu_ps(p.add(i + 16 * k));
                    acc[k] = _mm512_add_ps(acc[k], x);
                    _mm512_storeu_ps(p.add(i + 16 * k), _mm512_fmadd_ps(dv, x, gv));
                }
                i += 64;
            }
            let mut s = _mm512_reduce_add_ps(_mm512_add_ps(_mm512_add_ps(acc[0], acc[1]), _mm512_add_ps(acc[2], acc[3])));
            for x in &mut w[n..] {
                s += *x;
                *x = d * *x + g;
            }
            s
        }

        /// The controller's NN pass with `f32` weights (one arm: blocks of
        /// `3·ni` weights against the expanded inner vector, `acc += w·I`,
        /// `w ← d·w + g_j s_o I`), AVX-512 intrinsics (16 lanes, 3 vectors per
        /// iteration, prefetch as in the f64 kernel, unaligned, masked tail):
        /// an estimate of what an f32 mode would cost. Benchmark only.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn pass_f32(w: &mut [f32], inner3: &[f32], outer: &[f32], d: f32, g: [f32; 3]) -> [f32; 3] {
            let len = inner3.len();
            let ip = inner3.as_ptr();
            // Vector k of a block starts at weight 16k: lane m holds output (k + m) mod 3.
            let pattern: [[f32; 16]; 3] = std::array::from_fn(|r| std::array::from_fn(|m| g[(r + m) % 3]));
            let base = pattern.map(|p| _mm512_loadu_ps(p.as_ptr()));
            let dv = _mm512_set1_ps(d);
            let mut total = [_mm512_setzero_ps(); 3];
            for (o, block) in w.chunks_exact_mut(len).enumerate() {
                let sv = _mm512_set1_ps(outer[o % outer.len()]);
                let gs = base.map(|b| _mm512_mul_ps(b, sv));
                let p = block.as_mut_ptr();
                let mut acc = [_mm512_setzero_ps(); 3];
                let mut e = 0;
                while e + 48 <= len {
                    for k in 0..3 {
                        _mm_prefetch::<_MM_HINT_T0>((p.add(e + 16 * k) as *const i8).wrapping_add(2048));
                        let x = _mm512_loadu_ps(p.add(e + 16 * k));
                        let s = _mm512_loadu_ps(ip.add(e + 16 * k));
                        acc[k] = _mm512_fmadd_ps(x, s, acc[k]);
                        _mm512_storeu_ps(p.add(e + 16 * k), _mm512_fmadd_ps(gs[k], s, _mm512_mul_ps(dv, x)));
                    }
                    e += 48;
                }
                for k in 0..3 {
                    let lanes = len.saturating_sub(e + 16 * k).min(16);
                    let m = ((1u32 << lanes) - 1) as __mmask16;
                    let x = _mm512_maskz_loadu_ps(m, p.wrapping_add(e + 16 * k));
                    let s = _mm512_maskz_loadu_ps(m, ip.wrapping_add(e + 16 * k));
                    acc[k] = _mm512_fmadd_ps(x, s, acc[k]);
                    _mm512_mask_storeu_ps(p.wrapping_add(e + 16 * k), m, _mm512_fmadd_ps(gs[k], s, _mm512_mul_ps(dv, x)));
                }
                for k in 0..3 {
                    total[k] = _mm512_fmadd_ps(sv, acc[k], total[k]);
                }
            }
            let mut out = [0.0f32; 3];
            for (k, t) in total.iter().enumerate() {
                let mut a = [0.0f32; 16];
                _mm512_storeu_ps(a.as_mut_ptr(), *t);
                for (m, x) in a.iter().enumerate() {
                    out[(k + m) % 3] += x;
                }
            }
            out
        }
    }
}

fn has(feature: &str) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        match feature {
            "avx2" => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
            "avx512" => std::is_x86_feature_detected!("avx512f"),
            _ => false,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = feature;
        false
    }
}

struct Case<'a> {
    name: String,
    run: Box<dyn FnMut(usize) + 'a>,
    times: Vec<f64>,
}

fn add<'a>(cases: &mut Vec<Case<'a>>, name: &str, run: Box<dyn FnMut(usize) + 'a>) {
    cases.push(Case { name: name.into(), run, times: Vec::new() });
}

fn main() {
    // Record 4 s of the closed loop (inside the NN domain after ~0.5 s).
    let mut circle = ClosedLoop::circle_task(Controller::new(Params::default()).unwrap());
    let trajectory: Vec<_> = (0..4000).map(|_| circle.step().unwrap()).map(|step| (step.t, step.inputs)).collect();
    let (h, mut c) = (circle.h(), circle.controller);

    // Replay the inside-the-domain part (t ≥ 1 s) through the step.
    let replay = &trajectory[1000..];
    let batch = 1000;
    let rounds = 31;
    let mut cursor = 0usize;
    let mut next_inputs = move || {
        cursor = (cursor + 1) % replay.len();
        &replay[cursor]
    };

    let mut u1 = {
        let mut p = Params::default();
        p.mode = Mode::U1;
        Controller::new(p).unwrap()
    };
    let u1_inputs: Vec<_> = replay.iter().take(batch).cloned().collect();

    // The NN pass alone (both arms), at the factors of one real sample.
    let rbf = *c.rbf();
    let (_, inp) = &replay[0];
    let f = rbf.factors(
        &[inp.q[0][0], inp.q[0][1], inp.q[0][2], 0.1, -0.2, 0.05],
        &[inp.q[0][0], inp.q[0][1], inp.q[0][2], 0.1, 0.2, -0.1, 0.0, 0.1, 0.2],
    );
    let mut nn_w = [c.weights(Arm::Left), c.weights(Arm::Right)];

    let n = 2 * rbf.weight_len();
    let bytes = n * 8;
    let mut floor_sse2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_pf = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_mis = Buf::new(n, 2, 0.001f64);
    let mut read512 = Buf::new(n, 0, 0.001f64);
    let mut write512 = Buf::new(n, 0, 0.001f64);
    let mut floor_f32 = Buf::new(n, 0, 0.001f32);
    let mut pass32 = Buf::new(n, 0, 0.001f32);
    let ni = rbf.centres().pow(5);
    let inner3_32: Vec<f32> = (0..3 * ni).map(|k| 0.5 + 0.4 * ((k / 3) as f32 / ni as f32)).collect();
    let outer32: Vec<f32> = (0..81).map(|o| 0.3 + 0.01 * o as f32).collect();

    // A co-simulation host runs other code between two controller steps (the
    // plant, the master): here 512 KiB of other memory traffic, which pushes
    // part of the weights out of L2. Step + traffic minus traffic alone.
    let mut polluted = c.clone();
    let mut polluted_cursor = 0usize;
    let mut other = vec![1.0f64; 1 << 16];
    let mut other_alone = vec![1.0f64; 1 << 16];
    // The same step with the updates folded every N steps (N = 0: today's
    // direct kernel, one read-modify-write pass per step), same inputs.
    let history_cases: Vec<(usize, Controller)> = [0, 4, 8, 32]
        .into_iter()
        .map(|n| {
            let mut ctl = c.clone();
            ctl.set_update_history(n);
            (n, ctl)
        })
        .collect();
    let mut cases: Vec<Case> = Vec::new();
    add(
        &mut cases,
        &format!("controller step, both arms (gann, N = {HISTORY})"),
        Box::new(|_k| {
            let (t, inputs) = next_inputs();
            black_box(c.step(black_box(inputs), *t, h).unwrap());
        }),
    );
    for (n, mut ctl) in history_cases {
        let mut cur = 0usize;
        let name = if n == 0 { "  step, direct kernel (today's, N = 0)".to_string() } else { format!("  step, deferred, N = {n}") };
        add(
            &mut cases,
            &name,
            Box::new(move |_k| {
                cur = (cur + 1) % replay.len();
                let (t, inputs) = &replay[cur];
                black_box(ctl.step(black_box(inputs), *t, h).unwrap());
            }),
        );
    }
    add(
        &mut cases,
        "  step + 512 KiB of other traffic",
        Box::new(move |_k| {
            polluted_cursor = (polluted_cursor + 1) % replay.len();
            let (t, inputs) = &replay[polluted_cursor];
            black_box(polluted.step(black_box(inputs), *t, h).unwrap());
            for x in other.iter_mut().step_by(8) {
                *x += 1.0;
            }
            black_box(&other);
        }),
    );
    add(
        &mut cases,
        "  512 KiB of other traffic alone",
        Box::new(move |_k| {
            for x in other_alone.iter_mut().step_by(8) {
                *x += 1.0;
            }
            black_box(&other_alone);
        }),
    );
    add(
        &mut cases,
        "  of which the NN pass alone (both arms)",
        Box::new(|k| {
            let g = Vector3::new(1e-9, -2e-9, 1e-9) * (k % 7) as f64;
            for w in &mut nn_w {
                black_box(rbf.output_and_update(black_box(&f), &mut w[..], 0.999_98, &g));
            }
        }),
    );
    add(
        &mut cases,
        "  step without the network (mode u1)",
        Box::new(|k| {
            let (t, inputs) = &u1_inputs[k % u1_inputs.len()];
            black_box(u1.step(black_box(inputs), *t, h).unwrap());
        }),
    );
    add(
        &mut cases,
        "  the RBF factors (2 × 45 exps)",
        Box::new(|k| {
            let (_, inp) = &u1_inputs[k % u1_inputs.len()];
            for i in 0..2 {
                let (q, qd) = (inp.q[i], inp.qd[i]);
                black_box(rbf.factors(
                    black_box(&[q[0], q[1], q[2], qd[0], qd[1], qd[2]]),
                    black_box(&[q[0], q[1], q[2], qd[0], qd[1], qd[2], 0.1, 0.2, 0.3]),
                ));
            }
        }),
    );
    add(
        &mut cases,
        "RMW floor, SSE2 (baseline x86-64)",
        Box::new(|k| {
            black_box(floor::rmw_sse2(floor_sse2.slice(), 0.999_98, black_box(1e-9 * k as f64)));
        }),
    );
    #[cfg(target_arch = "x86_64")]
    {
        if has("avx2") {
            // SAFETY: AVX2 and FMA detected.
            add(
                &mut cases,
                "RMW floor, AVX2+FMA",
                Box::new(|k| {
                    unsafe { black_box(floor::rmw_avx2(floor_avx2.slice(), 0.999_98, black_box(1e-9 * k as f64))) };
                }),
            );
        }
        if has("avx512") {
            // SAFETY (all of them): AVX-512F detected.
            add(
                &mut cases,
                "RMW floor, AVX-512 (64-byte aligned)",
                Box::new(|k| {
                    unsafe { black_box(floor::rmw_avx512(floor_avx512.slice(), 0.999_98, black_box(1e-9 * k as f64))) };
                }),
            );
            add(
                &mut cases,
                "RMW floor, AVX-512 + prefetch 2 KiB ahead",
                Box::new(|k| {
                    unsafe { black_box(floor::rmw_avx512_prefetch(floor_avx512_pf.slice(), 0.999_98, black_box(1e-9 * k as f64), 2048)) };
                }),
            );
            add(
                &mut cases,
                "RMW floor, AVX-512 (misaligned by 16 B)",
                Box::new(|k| {
                    unsafe { black_box(floor::rmw_avx512(floor_avx512_mis.slice(), 0.999_98, black_box(1e-9 * k as f64))) };
                }),
            );
            add(
                &mut cases,
                "read-only pass, AVX-512",
                Box::new(|_k| {
                    unsafe { black_box(floor::read_avx512(black_box(read512.slice()))) };
                }),
            );
            add(
                &mut cases,
                "write-only pass, AVX-512",
                Box::new(|k| {
                    unsafe { floor::write_avx512(write512.slice(), black_box(1e-9 * k as f64)) };
                    black_box(write512.slice()[0]);
                }),
            );
            add(
                &mut cases,
                "f32 (info): RMW floor, AVX-512, 479 KiB",
                Box::new(|k| {
                    unsafe { black_box(floor::rmw_avx512_f32(floor_f32.slice(), 0.999_98, black_box(1e-9 * k as f32))) };
                }),
            );
            add(
                &mut cases,
                "f32 (info): NN pass, AVX-512, both arms",
                Box::new(|k| {
                    let g = [1e-9, -2e-9, (k % 7) as f32 * 1e-9];
                    let (wa, wb) = pass32.slice().split_at_mut(n / 2);
                    for w in [wa, wb] {
                        black_box(unsafe { floor::pass_f32(w, &inner3_32, &outer32, 0.999_98, g) });
                    }
                }),
            );
        }
    }

    // `cargo bench -p gann -- WORD`: only the cases whose name contains WORD
    // (the controller step is always kept: the ratios refer to it).
    if let Some(word) = std::env::args().skip(1).find(|a| !a.starts_with("--")) {
        let mut first = true;
        cases.retain(|c| std::mem::take(&mut first) || c.name.contains(&word));
    }
    for _ in 0..rounds {
        for case in cases.iter_mut() {
            let t0 = Instant::now();
            for k in 0..batch {
                (case.run)(k);
            }
            case.times.push(t0.elapsed().as_secs_f64() / batch as f64);
        }
    }

    println!(
        "both weight matrices: {} f64 = {:.0} KiB; {rounds} rounds of {batch} calls, round-robin; µs per call",
        n,
        bytes as f64 / 1024.0
    );
    let mut medians = Vec::new();
    for case in &cases {
        let [min, q25, q50, q75] = quantiles(case.times.clone());
        medians.push((case.name.clone(), q50));
        println!("{:<44} median {q50:6.2} µs  (quartiles {q25:.2} / {q75:.2}, fastest round {min:.2})", case.name);
    }
    let step = medians[0].1;
    for (name, m) in &medians[1..] {
        if name.starts_with("RMW floor") {
            let gbs = 2.0 * bytes as f64 / (m * 1e-6) / 1e9;
            println!("step / {:<38} = {:.2}  (floor moves {gbs:.0} GB/s read + write)", name.trim_start_matches("RMW floor, "), step / m);
        }
    }
    for (name, m) in &medians[1..] {
        if name.contains("direct kernel") || name.starts_with("read-only") {
            println!("step / {:<38} = {:.2}", name.trim(), step / m);
        }
    }
    println!("effective bandwidth of the step: {:.1} GB/s (read + write)", 2.0 * bytes as f64 / (step * 1e-6) / 1e9);
}
