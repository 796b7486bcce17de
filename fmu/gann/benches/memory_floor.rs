//! Memory floors of the controller step (`cargo bench -p gann --bench
//! memory_floor`): passes over 2 × 20412 × 3 values (both arms' weights,
//! 957 KiB in f64; L2-resident where a core's L2 holds them) that do nothing
//! but move them: read-modify-write with SSE2, AVX2 and AVX-512 loops (the
//! wider ones only where the CPU has them), with software prefetch,
//! misaligned by 16 B, read only and write only (the write-back to L2 is what
//! bounds the floor of any step that rewrites every weight); the deferred
//! step's floors on AVX2 (every value read, one ninth of the lines also given
//! 9 multiply-adds per value, in runs of 1, 9 or 81 lines); and the RMW floor
//! and the NN pass with `f32` weights (half the bytes; benchmark only — the
//! controller keeps `f64`).
//! Medians, quartiles and bandwidths are printed; compare them with the step
//! (`--bench controller_step`) measured in the same session.
//!
//! `cargo bench -p gann -- WORD` runs only the cases whose name contains WORD.

#![allow(clippy::needless_range_loop)]
// Off x86-64 only the baseline loop runs; the SIMD floors' buffers go unused.
#![cfg_attr(not(target_arch = "x86_64"), allow(unused))]

mod common;

use gann::rbf::Kernel;
use gann::{Controller, Params};
use std::hint::black_box;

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

        /// The sum of every lane of 4 AVX2 accumulators.
        #[target_feature(enable = "avx2,fma")]
        unsafe fn sum_avx2(acc: &[__m256d; 4]) -> f64 {
            let mut s = [0.0; 4];
            _mm256_storeu_pd(
                s.as_mut_ptr(),
                _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3])),
            );
            s.iter().sum()
        }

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
            let mut s = sum_avx2(&acc);
            for x in &mut w[n..] {
                s += *x;
                *x = d * *x + g;
            }
            s
        }

        /// AVX2 read only (`Σ w`): the read bandwidth where the weights live.
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn read_avx2(w: &[f64]) -> f64 {
            let mut acc = [_mm256_setzero_pd(); 4];
            let p = w.as_ptr();
            let n = w.len() / 16 * 16;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    acc[k] = _mm256_add_pd(acc[k], _mm256_loadu_pd(p.add(i + 4 * k)));
                }
                i += 16;
            }
            sum_avx2(&acc) + w[n..].iter().sum::<f64>()
        }

        /// The deferred step's floor, AVX2: every value read (`acc += w`),
        /// and one run of `RUN` lines in every `9·RUN` (the slice) also gets
        /// 9 multiply-adds per value, right after it is read, and is written
        /// back. The left-hand values are broadcast from memory, as the
        /// kernel's are; the slice row is held in registers, or loaded from
        /// memory with `TLOAD` (as the AVX2 kernel does). `RUN` = 1: the fold
        /// spread evenly over the read; 81: one position of a block group at
        /// a time.
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn read_fold_avx2<const RUN: usize, const TLOAD: bool>(w: &mut [f64], a: &[f64; 9]) -> f64 {
            let tm: [f64; 72] = std::array::from_fn(|i| 1e-9 * (i / 8 + 1) as f64);
            let t: [__m256d; 9] = std::array::from_fn(|e| _mm256_set1_pd(1e-9 * (e + 1) as f64));
            let mut acc = [_mm256_setzero_pd(); 4];
            let p = w.as_mut_ptr();
            let lines = w.len() / 8;
            let mut l = 0;
            while l + 9 * RUN <= lines {
                // Two lines at a time, so that the accumulators stay in registers.
                let q = p.add(8 * l);
                for k in 0..9 * RUN / 2 {
                    for h in 0..4 {
                        acc[h] = _mm256_add_pd(acc[h], _mm256_loadu_pd(q.add(16 * k + 4 * h)));
                    }
                }
                for h in 0..2 {
                    acc[h] = _mm256_add_pd(acc[h], _mm256_loadu_pd(q.add(8 * (9 * RUN - 1) + 4 * h)));
                }
                for k in 8 * RUN..9 * RUN {
                    let q = p.add(8 * (l + k));
                    let mut y = [_mm256_loadu_pd(q), _mm256_loadu_pd(q.add(4))];
                    for (e, t) in t.iter().enumerate() {
                        let x = _mm256_broadcast_sd(&*a.as_ptr().add(e));
                        if TLOAD {
                            let tp = std::hint::black_box(tm.as_ptr()).add(8 * e);
                            y[0] = _mm256_fmadd_pd(x, _mm256_loadu_pd(tp), y[0]);
                            y[1] = _mm256_fmadd_pd(x, _mm256_loadu_pd(tp.add(4)), y[1]);
                        } else {
                            y[0] = _mm256_fmadd_pd(x, *t, y[0]);
                            y[1] = _mm256_fmadd_pd(x, *t, y[1]);
                        }
                    }
                    _mm256_storeu_pd(q, y[0]);
                    _mm256_storeu_pd(q.add(4), y[1]);
                }
                l += 9 * RUN;
            }
            sum_avx2(&acc)
        }

        /// AVX2 write only (`w = g`, nothing read).
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn write_avx2(w: &mut [f64], g: f64) {
            let gv = _mm256_set1_pd(g);
            let p = w.as_mut_ptr();
            let n = w.len() / 16 * 16;
            let mut i = 0;
            while i < n {
                for k in 0..4 {
                    _mm256_storeu_pd(p.add(i + 4 * k), gv);
                }
                i += 16;
            }
            w[n..].fill(g);
        }

        /// AVX-512F, 8 doubles per vector, 4 vectors per iteration; with a
        /// software prefetch (to L1) `AHEAD` bytes ahead unless `AHEAD` = 0.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn rmw_avx512<const AHEAD: usize>(w: &mut [f64], d: f64, g: f64) -> f64 {
            let (dv, gv) = (_mm512_set1_pd(d), _mm512_set1_pd(g));
            let mut acc = [_mm512_setzero_pd(); 4];
            let p = w.as_mut_ptr();
            let n = w.len() / 32 * 32;
            let mut i = 0;
            while i < n {
                if AHEAD > 0 {
                    for k in 0..4 {
                        _mm_prefetch::<_MM_HINT_T0>((p.add(i + 8 * k) as *const i8).wrapping_add(AHEAD));
                    }
                }
                for k in 0..4 {
                    let x = _mm512_loadu_pd(p.add(i + 8 * k));
                    acc[k] = _mm512_add_pd(acc[k], x);
                    _mm512_storeu_pd(p.add(i + 8 * k), _mm512_fmadd_pd(dv, x, gv));
                }
                i += 32;
            }
            let mut s =
                _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])));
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
            _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])))
                + w[n..].iter().sum::<f64>()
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
            let mut s =
                _mm512_reduce_add_ps(_mm512_add_ps(_mm512_add_ps(acc[0], acc[1]), _mm512_add_ps(acc[2], acc[3])));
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
                    _mm512_mask_storeu_ps(
                        p.wrapping_add(e + 16 * k),
                        m,
                        _mm512_fmadd_ps(gs[k], s, _mm512_mul_ps(dv, x)),
                    );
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

/// Left-hand values of the read + fold floors (tiny: the weights stay bounded).
const FOLD_LHS: [f64; 9] = [1e-6, 2e-6, 3e-6, -1e-6, -2e-6, 1e-6, 2e-6, -3e-6, 1e-6];

fn main() {
    let rbf = *Controller::new(Params::default()).unwrap().rbf();
    let n = 2 * rbf.weight_len();
    let bytes = n * 8;
    let mut floor_sse2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_pf = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_mis = Buf::new(n, 2, 0.001f64);
    let mut read256 = Buf::new(n, 0, 0.001f64);
    let mut fold_1 = Buf::new(n, 0, 0.001f64);
    let mut fold_9 = Buf::new(n, 0, 0.001f64);
    let mut fold_81 = Buf::new(n, 0, 0.001f64);
    let mut fold_1_loaded = Buf::new(n, 0, 0.001f64);
    let mut write256 = Buf::new(n, 0, 0.001f64);
    let mut read512 = Buf::new(n, 0, 0.001f64);
    let mut write512 = Buf::new(n, 0, 0.001f64);
    let mut floor_f32 = Buf::new(n, 0, 0.001f32);
    let mut pass32 = Buf::new(n, 0, 0.001f32);
    let ni = rbf.centres().pow(5);
    let inner3_32: Vec<f32> = (0..3 * ni).map(|k| 0.5 + 0.4 * ((k / 3) as f32 / ni as f32)).collect();
    let outer32: Vec<f32> = (0..81).map(|o| 0.3 + 0.01 * o as f32).collect();
    let mut cases = common::Cases::default();
    cases.add("RMW floor, SSE2 (baseline x86-64)", |k| {
        black_box(floor::rmw_sse2(floor_sse2.slice(), 0.999_98, black_box(1e-9 * k as f64)));
    });
    #[cfg(target_arch = "x86_64")]
    {
        if Kernel::Avx2Fma.available() {
            // SAFETY: AVX2 and FMA detected.
            cases.add("RMW floor, AVX2+FMA", |k| {
                unsafe { black_box(floor::rmw_avx2(floor_avx2.slice(), 0.999_98, black_box(1e-9 * k as f64))) };
            });
            cases.add("read-only pass, AVX2", |_k| {
                unsafe { black_box(floor::read_avx2(black_box(read256.slice()))) };
            });
            cases.add("read + fold floor, AVX2, 1 line in 9 folded", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<1, false>(fold_1.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 1 line in 9, slice row loaded", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<1, true>(fold_1_loaded.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 9 lines in 81", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<9, false>(fold_9.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 81 lines in 729", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<81, false>(fold_81.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("write-only pass, AVX2", |k| {
                unsafe { floor::write_avx2(write256.slice(), black_box(1e-9 * k as f64)) };
                black_box(write256.slice()[0]);
            });
        }
        if Kernel::Avx512.available() {
            // SAFETY (all of them): AVX-512F detected.
            cases.add("RMW floor, AVX-512 (64-byte aligned)", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<0>(floor_avx512.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("RMW floor, AVX-512 + prefetch 2 KiB ahead", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<2048>(floor_avx512_pf.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("RMW floor, AVX-512 (misaligned by 16 B)", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<0>(floor_avx512_mis.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("read-only pass, AVX-512", |_k| {
                unsafe { black_box(floor::read_avx512(black_box(read512.slice()))) };
            });
            cases.add("write-only pass, AVX-512", |k| {
                unsafe { floor::write_avx512(write512.slice(), black_box(1e-9 * k as f64)) };
                black_box(write512.slice()[0]);
            });
            cases.add("f32 (info): RMW floor, AVX-512, 479 KiB", |k| {
                unsafe { black_box(floor::rmw_avx512_f32(floor_f32.slice(), 0.999_98, black_box(1e-9 * k as f32))) };
            });
            cases.add("f32 (info): NN pass, AVX-512, both arms", |k| {
                let g = [1e-9, -2e-9, (k % 7) as f32 * 1e-9];
                let (wa, wb) = pass32.slice().split_at_mut(n / 2);
                for w in [wa, wb] {
                    black_box(unsafe { floor::pass_f32(w, &inner3_32, &outer32, 0.999_98, g) });
                }
            });
        }
    }
    cases.filter_by_argument(0);
    println!("both weight matrices: {n} values = {:.0} KiB in f64", bytes as f64 / 1024.0);
    for (name, m) in cases.run(31, 1000) {
        if name.starts_with("RMW floor") {
            let gbs = 2.0 * bytes as f64 / (m * 1e-6) / 1e9;
            println!("{:<44} moves {gbs:.0} GB/s read + write", name);
        } else if name.starts_with("read-only") || name.starts_with("write-only") {
            println!("{:<44} moves {:.0} GB/s", name, bytes as f64 / (m * 1e-6) / 1e9);
        }
    }
}
