//! The floors of the weights' passes, shared by `memory_floor` (the memory
//! floors) and `controller_step` (per kernel the raw read, the read + fold
//! floor and the arithmetic floor, beside the step in the same run): passes
//! over a 64-byte aligned buffer that do nothing but move the values, and the
//! step's count of multiply-adds on registers alone.

#![allow(dead_code)] // each bench uses its own subset
#![allow(clippy::needless_range_loop)]
// Off x86-64 only the baseline loops exist.
#![cfg_attr(not(target_arch = "x86_64"), allow(unused))]

/// Left-hand values of the read + fold floors (tiny: the weights stay bounded).
pub const FOLD_LHS: [f64; 9] = [1e-6, 2e-6, 3e-6, -1e-6, -2e-6, 1e-6, 2e-6, -3e-6, 1e-6];

/// A 64-byte aligned buffer of `len` values starting `offset` values after
/// an aligned address (offset 0: every 64-byte vector is one cache line).
pub struct Buf<T: Copy> {
    store: Vec<Line>,
    offset: usize,
    len: usize,
    _t: std::marker::PhantomData<T>,
}

#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line([u8; 64]);

impl<T: Copy> Buf<T> {
    pub fn new(len: usize, offset: usize, value: T) -> Buf<T> {
        let bytes = (len + offset) * std::mem::size_of::<T>();
        let mut b = Buf { store: vec![Line([0; 64]); bytes.div_ceil(64)], offset, len, _t: std::marker::PhantomData };
        b.slice().fill(value);
        b
    }
    pub fn slice(&mut self) -> &mut [T] {
        // SAFETY: the store holds at least (offset + len) values of T, and T is plain data.
        unsafe { std::slice::from_raw_parts_mut((self.store.as_mut_ptr() as *mut T).add(self.offset), self.len) }
    }
}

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

/// Baseline code, read only (`Σ w`): the portable kernel's raw read.
#[inline(never)]
pub fn read_portable(w: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    for chunk in w.chunks_exact(8) {
        for (a, x) in acc.iter_mut().zip(chunk) {
            *a += *x;
        }
    }
    acc.iter().sum()
}

/// The deferred step's floor in baseline code: every value read, and one
/// line in 9 (the slice) also given 9 multiply-adds per value right after it
/// is read and written back (the fold of 9 pending updates).
#[inline(never)]
pub fn read_fold_portable(w: &mut [f64], a: &[f64; 9]) -> f64 {
    let t: [f64; 9] = std::array::from_fn(|e| 1e-9 * (e + 1) as f64);
    let mut acc = [0.0; 8];
    for group in w.chunks_exact_mut(72) {
        let (read, slice) = group.split_at_mut(64);
        for chunk in read.chunks_exact(8) {
            for (s, x) in acc.iter_mut().zip(chunk) {
                *s += *x;
            }
        }
        for (s, x) in acc.iter_mut().zip(slice.iter_mut()) {
            *s += *x;
            let mut y = *x;
            for (ae, te) in a.iter().zip(&t) {
                y += ae * te;
            }
            *x = y;
        }
    }
    acc.iter().sum()
}

/// The arithmetic floor in baseline code off x86-64: `n` multiply-adds as
/// a multiply and an add each, in independent chains, on registers only.
#[cfg(not(target_arch = "x86_64"))]
#[inline(never)]
pub fn madd_portable(n: usize, x: f64) -> f64 {
    let (mut product, mut sum) = ([1.0; 8], [0.0; 8]);
    for _ in 0..n / 8 {
        for (p, s) in product.iter_mut().zip(&mut sum) {
            *p *= x;
            *s += x;
        }
    }
    product.iter().chain(&sum).sum()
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
        _mm256_storeu_pd(s.as_mut_ptr(), _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3])));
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

    /// The arithmetic floor in baseline x86-64 code (SSE2, 2 doubles per
    /// vector, no fused multiply-add): `n` multiply-adds as a multiply and an
    /// add each, in 6 independent multiply chains and 6 add chains, on
    /// registers only: the core's peak rate, no memory.
    #[inline(never)]
    pub fn madd_portable(n: usize, x: f64) -> f64 {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe {
            let xv = _mm_set1_pd(x);
            let (mut product, mut sum) = ([_mm_set1_pd(1.0); 6], [_mm_setzero_pd(); 6]);
            for _ in 0..n / 12 {
                for (p, s) in product.iter_mut().zip(&mut sum) {
                    *p = _mm_mul_pd(*p, xv);
                    *s = _mm_add_pd(*s, xv);
                }
            }
            let total = product.iter().chain(&sum).fold(_mm_setzero_pd(), |t, v| _mm_add_pd(t, *v));
            let mut out = [0.0; 2];
            _mm_storeu_pd(out.as_mut_ptr(), total);
            out[0] + out[1]
        }
    }

    /// The arithmetic floor, AVX2 + FMA: `n` fused multiply-adds of 4
    /// doubles in 12 independent chains, on registers only.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn fma_avx2(n: usize, x: f64) -> f64 {
        let (xv, yv) = (_mm256_set1_pd(x), _mm256_set1_pd(1e-9));
        let mut acc = [_mm256_setzero_pd(); 12];
        for _ in 0..n / 12 {
            for a in &mut acc {
                *a = _mm256_fmadd_pd(*a, xv, yv);
            }
        }
        let mut s = [0.0; 4];
        let total = acc.iter().fold(_mm256_setzero_pd(), |t, a| _mm256_add_pd(t, *a));
        _mm256_storeu_pd(s.as_mut_ptr(), total);
        s.iter().sum()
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
        _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])))
            + w[n..].iter().sum::<f64>()
    }

    /// The deferred step's floor, AVX-512F: every value read, and one line
    /// in 9 (the slice) also given 9 multiply-adds per value right after it
    /// is read and written back (the fold of 9 pending updates).
    #[target_feature(enable = "avx512f")]
    pub unsafe fn read_fold_avx512(w: &mut [f64], a: &[f64; 9]) -> f64 {
        let t: [__m512d; 9] = std::array::from_fn(|e| _mm512_set1_pd(1e-9 * (e + 1) as f64));
        let mut acc = [_mm512_setzero_pd(); 4];
        let p = w.as_mut_ptr();
        let mut l = 0;
        while l + 9 <= w.len() / 8 {
            let q = p.add(8 * l);
            for k in 0..8 {
                acc[k % 4] = _mm512_add_pd(acc[k % 4], _mm512_loadu_pd(q.add(8 * k)));
            }
            let mut y = _mm512_loadu_pd(q.add(64));
            acc[0] = _mm512_add_pd(acc[0], y);
            for (e, t) in t.iter().enumerate() {
                y = _mm512_fmadd_pd(_mm512_set1_pd(*a.as_ptr().add(e)), *t, y);
            }
            _mm512_storeu_pd(q.add(64), y);
            l += 9;
        }
        _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])))
    }

    /// The arithmetic floor, AVX-512F: `n` fused multiply-adds of 8
    /// doubles in 12 independent chains, on registers only.
    #[target_feature(enable = "avx512f")]
    pub unsafe fn fma_avx512(n: usize, x: f64) -> f64 {
        let (xv, yv) = (_mm512_set1_pd(x), _mm512_set1_pd(1e-9));
        let mut acc = [_mm512_setzero_pd(); 12];
        for _ in 0..n / 12 {
            for a in &mut acc {
                *a = _mm512_fmadd_pd(*a, xv, yv);
            }
        }
        _mm512_reduce_add_pd(acc.iter().fold(_mm512_setzero_pd(), |t, a| _mm512_add_pd(t, *a)))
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
