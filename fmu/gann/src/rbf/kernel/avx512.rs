//! The AVX-512F kernel, explicit intrinsics.
//!
//! Network pass: 8 doubles per vector, 48 doubles per iteration (6
//! accumulators), and every block's head peeled with a masked vector so that
//! the loads and stores of `w` are 64-byte aligned (one cache line each; split
//! lines cost ≈ 10 % of the L2 bandwidth). A vector starting at weight `e`
//! holds outputs `(e + m) mod 3` in lane `m`, so the gain vectors and the
//! folding of the accumulators follow `e mod 3`. Software prefetch 2 KiB
//! ahead; one call per group.
//!
//! # Safety (every function)
//! The CPU has AVX-512F (`Kernel::Avx512.available()`), plus what each
//! function states about its pointers.

use super::super::{Factors, MAX_HISTORY, MAX_INNER};
use super::{portable, FoldSlice, History, Slicing};
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

/// Lane `m` of a vector whose first weight `e` has `e mod 3 = r` holds
/// output `(r + m) mod 3`: the 3 patterns of `g`.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn patterns(g: [f64; 3]) -> [__m512d; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        std::array::from_fn(|r| {
            let a: [f64; 8] = std::array::from_fn(|m| g[(r + m) % 3]);
            _mm512_loadu_pd(a.as_ptr())
        })
    }
}

/// `out[N·i + k] = prefix[i]·last[k / 3]`, `N = 3·|last|` ≤ 16. For 3
/// centres and `out` starting a cache line, 8 prefix values at a time make
/// 72 values, 9 aligned vectors (lane `m` of vector `r`: prefix value
/// `(8r + m) / 9`, centre `((8r + m) mod 9) / 3`, by one permute each),
/// instead of two masked stores per prefix value that straddle cache lines.
///
/// # Safety
/// AVX-512F available; `out` writable for `N·|prefix|` values.
#[target_feature(enable = "avx512f")]
pub unsafe fn expand3(prefix: &[f64], last: &[f64], out: *mut f64) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let n = 3 * last.len();
        let mut start = 0;
        if n == 9 && (out as usize).is_multiple_of(64) {
            let l: [f64; 8] = std::array::from_fn(|k| if k < 3 { last[k] } else { 0.0 });
            let lv = _mm512_loadu_pd(l.as_ptr());
            let lane = |r: usize, f: fn(usize) -> usize| -> __m512i {
                let idx: [i64; 8] = std::array::from_fn(|m| f(8 * r + m) as i64);
                _mm512_loadu_epi64(idx.as_ptr())
            };
            let value: [__m512i; 9] = std::array::from_fn(|r| lane(r, |x| x / 9));
            let pattern: [__m512d; 9] = std::array::from_fn(|r| _mm512_permutexvar_pd(lane(r, |x| x % 9 / 3), lv));
            let chunks = prefix.len() / 8;
            for q in 0..chunks {
                let p = _mm512_loadu_pd(prefix.as_ptr().add(8 * q));
                let o = out.add(72 * q);
                for r in 0..9 {
                    _mm512_store_pd(o.add(8 * r), _mm512_mul_pd(_mm512_permutexvar_pd(value[r], p), pattern[r]));
                }
            }
            start = 8 * chunks;
        }
        let pattern: [f64; 16] = std::array::from_fn(|k| if k < n { last[k / 3] } else { 0.0 });
        let (p0, p1) = (_mm512_loadu_pd(pattern.as_ptr()), _mm512_loadu_pd(pattern.as_ptr().add(8)));
        let m0 = ((1u32 << n.min(8)) - 1) as __mmask8;
        let m1 = ((1u32 << n.saturating_sub(8)) - 1) as __mmask8;
        for (i, &v) in prefix.iter().enumerate().skip(start) {
            let v = _mm512_set1_pd(v);
            let o = out.add(n * i);
            _mm512_mask_storeu_pd(o, m0, _mm512_mul_pd(v, p0));
            _mm512_mask_storeu_pd(o.wrapping_add(8), m1, _mm512_mul_pd(v, p1));
        }
    }
}

/// Software prefetch distance (bytes ahead of the loads of `w`) of the
/// read-modify-write pass: the L2 streamer alone leaves ≈ 10 % of the L2
/// bandwidth unused there (the read-only pass is faster without it).
const PREFETCH: usize = 2048;

/// One vector of 8 weights at `p` against the inner values at `s`:
/// `acc += w·s`; with `UPDATE`, `w ← fma(g, s, d·w)`. Lanes outside
/// `mask` are neither read nor written.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn masked<const UPDATE: bool>(
    p: *mut f64,
    s: *const f64,
    mask: __mmask8,
    g: __m512d,
    d: __m512d,
    acc: &mut __m512d,
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let x = _mm512_maskz_loadu_pd(mask, p);
        let s = _mm512_maskz_loadu_pd(mask, s);
        *acc = _mm512_fmadd_pd(x, s, *acc);
        if UPDATE {
            _mm512_mask_storeu_pd(p, mask, _mm512_fmadd_pd(g, s, _mm512_mul_pd(d, x)));
        }
    }
}

/// As `masked`, all 8 lanes, `p` 64-byte aligned.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn aligned<const UPDATE: bool>(p: *mut f64, s: *const f64, g: __m512d, d: __m512d, acc: &mut __m512d) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let x = _mm512_load_pd(p);
        let s = _mm512_loadu_pd(s);
        *acc = _mm512_fmadd_pd(x, s, *acc);
        if UPDATE {
            _mm512_store_pd(p, _mm512_fmadd_pd(g, s, _mm512_mul_pd(d, x)));
        }
    }
}

/// The part of one block from its first 64-byte boundary (`head`
/// weights in, `head mod 3 = R`) to its end: 6 aligned vectors (48
/// weights) per iteration, then 3 more, then 3 masked ones. Vector k
/// starts at weight `head + 8k`, so it has the lane pattern
/// `(R + 2k) mod 3` (see `patterns`); `R` is a constant so that
/// every accumulator stays in a register. Returns the sums per
/// pattern (`[r]` = pattern `r`).
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn block<const UPDATE: bool, const R: usize>(
    wb: *mut f64,
    ip: *const f64,
    len: usize,
    head: usize,
    gs: &[__m512d; 3],
    d: __m512d,
) -> [__m512d; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let g = [gs[R], gs[(R + 2) % 3], gs[(R + 1) % 3]];
        let mut acc = [_mm512_setzero_pd(); 6];
        let mut e = head;
        while e + 48 <= len {
            for k in 0..6 {
                _mm_prefetch::<_MM_HINT_T0>((wb.add(e + 8 * k) as *const i8).wrapping_add(PREFETCH));
            }
            for k in 0..6 {
                aligned::<UPDATE>(wb.add(e + 8 * k), ip.add(e + 8 * k), g[k % 3], d, &mut acc[k]);
            }
            e += 48;
        }
        if e + 24 <= len {
            for k in 0..3 {
                aligned::<UPDATE>(wb.add(e + 8 * k), ip.add(e + 8 * k), g[k], d, &mut acc[k]);
            }
            e += 24;
        }
        for k in 0..3 {
            let lanes = len.saturating_sub(e + 8 * k).min(8);
            let mask = ((1u32 << lanes) - 1) as __mmask8;
            masked::<UPDATE>(wb.wrapping_add(e + 8 * k), ip.wrapping_add(e + 8 * k), mask, g[k], d, &mut acc[k + 3]);
        }
        let mut out = [_mm512_setzero_pd(); 3];
        out[R] = _mm512_add_pd(acc[0], acc[3]);
        out[(R + 2) % 3] = _mm512_add_pd(acc[1], acc[4]);
        out[(R + 1) % 3] = _mm512_add_pd(acc[2], acc[5]);
        out
    }
}

/// Block `wb` of `|inner3|` weights against the inner values at `ip`
/// (`inner3`, or a copy at the same offset within a cache line): a masked
/// head up to the next 64-byte boundary of `wb` (lane pattern 0), then
/// `block`; adds `s_o ×` its sums per lane pattern to `total`.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn one_block<const UPDATE: bool>(
    wb: *mut f64,
    ip: *const f64,
    len: usize,
    so: f64,
    base: &[__m512d; 3],
    d: __m512d,
    total: &mut [__m512d; 3],
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let sv = _mm512_set1_pd(so);
        // g_j·s_o, as the scalar product of the other kernels.
        let gs = [_mm512_mul_pd(base[0], sv), _mm512_mul_pd(base[1], sv), _mm512_mul_pd(base[2], sv)];
        let head = (((wb as usize).wrapping_neg() % 64) / 8).min(len);
        let mut head_sum = _mm512_setzero_pd();
        masked::<UPDATE>(wb, ip, ((1u32 << head) - 1) as __mmask8, gs[0], d, &mut head_sum);
        let mut b = match head % 3 {
            0 => block::<UPDATE, 0>(wb, ip, len, head, &gs, d),
            1 => block::<UPDATE, 1>(wb, ip, len, head, &gs, d),
            _ => block::<UPDATE, 2>(wb, ip, len, head, &gs, d),
        };
        b[0] = _mm512_add_pd(b[0], head_sum);
        for r in 0..3 {
            total[r] = _mm512_fmadd_pd(sv, b[r], total[r]);
        }
    }
}

/// `total[r]` (lane `m` holds output `(r + m) mod 3`) summed per output.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn outputs(total: &[__m512d; 3]) -> [f64; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe { outputs_of_pattern(total, 1) }
}

/// `total[r]`, whose lane `m` holds output `(step·r + m) mod 3`, summed per
/// output, lane by lane in order.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn outputs_of_pattern(total: &[__m512d; 3], step: usize) -> [f64; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let mut out = [0.0; 3];
        for (r, t) in total.iter().enumerate() {
            let mut a = [0.0; 8];
            _mm512_storeu_pd(a.as_mut_ptr(), *t);
            for (m, x) in a.iter().enumerate() {
                out[(step * r + m) % 3] += x;
            }
        }
        out
    }
}

/// The blocks `o` of `|inner3|` weights at `w`, in order, one
/// `one_block` each; the block sums are accumulated (× `s_o`) per lane
/// pattern and folded once at the end.
///
/// # Safety
/// AVX-512F available; `w` valid (writable if `UPDATE`) for
/// `|outer|·|inner3|` values and 8-byte aligned.
#[target_feature(enable = "avx512f")]
pub unsafe fn group<const UPDATE: bool>(
    w: *mut f64,
    outer: &[f64],
    inner3: &[f64],
    decay: f64,
    g: [f64; 3],
) -> [f64; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let len = inner3.len();
        let (d, base) = (_mm512_set1_pd(decay), patterns(g));
        // total[r]: Σ_o s_o (block sums of lane pattern r).
        let mut total = [_mm512_setzero_pd(); 3];
        for (o, &so) in outer.iter().enumerate() {
            one_block::<UPDATE>(w.add(o * len), inner3.as_ptr(), len, so, &base, d, &mut total);
        }
        outputs(&total)
    }
}

/// Room for the inner vector at any offset within a cache line.
#[repr(C, align(64))]
struct Shifted([f64; 3 * MAX_INNER + 8]);

/// Blocks of one cache-line class read together by [`read_group`]: each
/// inner vector feeds this many multiply-adds, one per block (`TILE + 1`
/// loads per `TILE` FMAs instead of 2 per FMA).
const TILE: usize = 4;
const _: () = assert!(TILE == 4, "the remainder match of `read_group` covers 1 to 3 blocks");

/// The read-only pass over one group, `Σ_o s_o Σ_i w[o][3i + j] I[i]`.
/// The blocks are taken by their offset `shift` (doubles) within a cache
/// line (8 classes). A block is read as the aligned vectors that cover it,
/// the first and the last masked, so vector `q` holds weights
/// `8q − shift + m` (lane `m`) and has the lane pattern `(2q − shift) mod 3`
/// (see `patterns`), the same in every block of the class. The inner vector
/// is copied once, aligned and zero-padded, and shifted the same way in
/// registers (one permute of two aligned vectors), so that no load
/// straddles two cache lines; no software prefetch. The blocks of a class
/// go in tiles of [`TILE`] (see [`read_tile`]). The sum order differs from
/// `group`'s.
///
/// # Safety
/// AVX-512F available; `w` valid for `|outer|·|inner3|` values and 8-byte
/// aligned; `|inner3| ≤ 3·MAX_INNER`.
#[target_feature(enable = "avx512f")]
pub unsafe fn read_group(w: *const f64, outer: &[f64], inner3: &[f64]) -> [f64; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let len = inner3.len();
        assert!(len <= 3 * MAX_INNER);
        // total[r]: the sums of lane pattern r.
        let mut total = [_mm512_setzero_pd(); 3];
        if len == 0 {
            return outputs(&total);
        }
        // `inner3`, then zeros up to a whole vector past its last one, which the
        // permutes may read (3·MAX_INNER is a multiple of 8, so this fits).
        let mut copy = MaybeUninit::<Shifted>::uninit();
        let ip = copy.as_mut_ptr() as *mut f64;
        std::ptr::copy_nonoverlapping(inner3.as_ptr(), ip, len);
        std::ptr::write_bytes(ip.add(len), 0, len.div_ceil(8) * 8 + 8 - len);
        for shift in 0..8 {
            let vecs = (len + shift).div_ceil(8);
            // Lane m of the shifted vector q: inner value 8q + m − shift, i.e.
            // lane m + 8 − shift of (vector q − 1, vector q).
            let idx: [i64; 8] = std::array::from_fn(|m| (m + 8 - shift) as i64);
            let class = Class {
                ip,
                vecs,
                first: (0xffu32 << shift) as __mmask8,
                last: ((1u32 << (len + shift - 8 * (vecs - 1))) - 1) as __mmask8,
                idx: _mm512_loadu_epi64(idx.as_ptr()),
                shift,
            };
            let mut tile = [(std::ptr::null::<f64>(), 0.0); TILE];
            let mut n = 0;
            for (o, &so) in outer.iter().enumerate() {
                let wb = w.add(o * len);
                if (wb as usize % 64) / 8 != shift {
                    continue;
                }
                // The aligned vector holding the block's first weight.
                tile[n] = (wb.wrapping_sub(shift), so);
                n += 1;
                if n == TILE {
                    read_tile::<TILE, 3>(&class, &tile, &mut total);
                    n = 0;
                }
            }
            match n {
                0 => {}
                1 => read_tile::<1, 6>(&class, &tile[..1], &mut total),
                2 => read_tile::<2, 6>(&class, &tile[..2], &mut total),
                // n < TILE = 4.
                _ => read_tile::<3, 3>(&class, &tile[..3], &mut total),
            }
        }
        outputs(&total)
    }
}

/// The blocks of one cache-line class, as [`read_group`] reads them.
struct Class {
    /// The aligned, zero-padded copy of the inner vector.
    ip: *const f64,
    /// Aligned vectors per block.
    vecs: usize,
    /// Lanes of the first vector in the block (`shift` and up).
    first: __mmask8,
    /// Lanes of the last vector in the block.
    last: __mmask8,
    /// The permute that shifts the inner vector by `shift` lanes.
    idx: __m512i,
    /// Offset of each block's first weight within its cache line, in doubles.
    shift: usize,
}

/// `B` blocks of a class at once (`(aligned start, s_o)`, `|blocks| = B`):
/// the shifted inner vector `q` is made once for all `B`. Accumulator `k`
/// of a block sums its vectors `q ≡ k + 1 (mod K)` (the loop runs from
/// `q = 1`), `K` a multiple of 3 with `B·K` enough chains for the FMA
/// latency; adds `s_o ×` them to `total` by lane pattern.
///
/// # Safety
/// AVX-512F available; every block valid for the lanes `class` selects of
/// its `class.vecs` aligned vectors, `class.ip` for `class.vecs` vectors.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn read_tile<const B: usize, const K: usize>(
    class: &Class,
    blocks: &[(*const f64, f64)],
    total: &mut [__m512d; 3],
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let wp: [*const f64; B] = std::array::from_fn(|b| blocks[b].0);
        let (ip, vecs, idx) = (class.ip, class.vecs, class.idx);
        let mut acc = [[_mm512_setzero_pd(); K]; B];
        // q = 0, in accumulator K − 1 (0 ≡ K − 1 + 1); vector −1 is zero.
        let m0 = if vecs == 1 { class.first & class.last } else { class.first };
        let mut prev = _mm512_load_pd(ip);
        let s = _mm512_permutex2var_pd(_mm512_setzero_pd(), idx, prev);
        for (a, p) in acc.iter_mut().zip(&wp) {
            a[K - 1] = _mm512_mul_pd(_mm512_maskz_load_pd(m0, *p), s);
        }
        let mut q = 1;
        while q + K < vecs {
            for k in 0..K {
                let next = _mm512_load_pd(ip.add(8 * (q + k)));
                let s = _mm512_permutex2var_pd(prev, idx, next);
                prev = next;
                for (a, p) in acc.iter_mut().zip(&wp) {
                    a[k] = _mm512_fmadd_pd(_mm512_load_pd(p.wrapping_add(8 * (q + k))), s, a[k]);
                }
            }
            q += K;
        }
        // At most K more vectors, the last one masked.
        for k in 0..K {
            if q >= vecs {
                break;
            }
            let mask = if q + 1 == vecs { class.last } else { 0xff };
            let next = _mm512_load_pd(ip.add(8 * q));
            let s = _mm512_permutex2var_pd(prev, idx, next);
            prev = next;
            for (a, p) in acc.iter_mut().zip(&wp) {
                a[k] = _mm512_fmadd_pd(_mm512_maskz_load_pd(mask, p.wrapping_add(8 * q)), s, a[k]);
            }
            q += 1;
        }
        for (a, &(_, so)) in acc.iter().zip(blocks) {
            let sv = _mm512_set1_pd(so);
            for (k, a) in a.iter().enumerate() {
                let r = (2 * (k + 1) + 9 - class.shift) % 3;
                total[r] = _mm512_fmadd_pd(sv, *a, total[r]);
            }
        }
    }
}

/// Positions read beside the fold of one slice position in [`read_fold`]'s
/// loop over the blocks (docs/performance.md §3, "Kernels").
const PAIRED: usize = 8;
/// Pending updates folded per sweep over a slice position: their slice
/// vectors stay in registers.
const SWEEP: usize = 9;

/// [`super::Kernel::read_positions`] (`fold` = `None`, nothing written) and
/// [`super::Kernel::read_fold`] on the position-major layout (see
/// [`FoldSlice`]). Each slice position is folded in one loop over the
/// blocks together with the read of its share (up to [`PAIRED`]) of the
/// other positions, so that the fold's multiply-adds are spread over the
/// read; the rest is read 4 positions at a time. Position `v` holds columns
/// `8v + m`, so its lane pattern is `v mod 3`.
///
/// # Safety
/// AVX-512F available; `w` 64-byte aligned and valid (writable if `fold`
/// is given) for `|outer|·|inner3|` values, `inner3` 64-byte aligned with
/// a multiple of 8 values; `fold` within bounds (`FoldSlice::check`).
#[target_feature(enable = "avx512f")]
pub unsafe fn read_fold(w: *mut f64, outer: &[f64], inner3: &[f64], fold: Option<&FoldSlice>) -> [f64; 3] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let positions = inner3.len() / 8;
        let ip = inner3.as_ptr();
        let mut total = [_mm512_setzero_pd(); 3];
        let Some(f) = fold.filter(|f| f.k > 0 && f.vecs > 0) else {
            read_list(w, outer, ip, 0..positions, |i| i, &mut total);
            return outputs_of_pattern(&total, 2);
        };
        let (v0, vecs) = (f.v0, f.vecs);
        let other = move |i: usize| if i < v0 { i } else { i + vecs };
        let others = positions - vecs;
        let mut next = 0;
        for j in 0..vecs {
            let share = (others - next) / (vecs - j);
            let paired = share.min(PAIRED);
            let list = next..next + paired;
            macro_rules! go {
            ($($n:literal)*) => {
                match (paired, f.k >= SWEEP) {
                    $(($n, true) => read_fold_position::<$n, true>(w, outer, ip, f, j, list, other, &mut total),
                    ($n, false) => read_fold_position::<$n, false>(w, outer, ip, f, j, list, other, &mut total),)*
                    _ => unreachable!("at most {PAIRED} paired positions"),
                }
            };
        }
            go!(0 1 2 3 4 5 6 7 8);
            read_list(w, outer, ip, next + paired..next + share, other, &mut total);
            next += share;
        }
        fold_sweeps(w, f, SWEEP);
        outputs_of_pattern(&total, 2)
    }
}

/// [`super::Kernel::fold_slice`]: the fold of [`read_fold`] alone.
///
/// # Safety
/// AVX-512F available; `w` valid and writable for the group's weights,
/// `fold` within bounds (`FoldSlice::check`).
#[target_feature(enable = "avx512f")]
pub unsafe fn fold_only(w: *mut f64, fold: &FoldSlice) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        fold_sweeps(w, fold, 0);
    }
}

/// The updates `from..f.k` folded into every slice position, [`SWEEP`] at
/// a time (in order for every weight).
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn fold_sweeps(w: *mut f64, f: &FoldSlice, from: usize) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let mut e0 = from;
        while e0 < f.k {
            for j in 0..f.vecs {
                fold_position(w, f, j, e0..f.k.min(e0 + SWEEP));
            }
            e0 += SWEEP;
        }
    }
}

/// The slice vectors `t_e` of slice position `j` for the updates `es` (at
/// most [`SWEEP`]; zeros after them).
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn slice_vectors(f: &FoldSlice, j: usize, es: std::ops::Range<usize>) -> [__m512d; SWEEP] {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let tp = f.t.as_ptr().add(8 + 8 * j - f.shift);
        std::array::from_fn(|e| {
            if e < es.len() {
                _mm512_loadu_pd(tp.add(*f.rows.get_unchecked(es.start + e)))
            } else {
                _mm512_setzero_pd()
            }
        })
    }
}

/// The positions `pos(i)`, `i ∈ list`, read 4 at a time (two multiply-add
/// chains each, even and odd blocks), into `total` by lane pattern.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn read_list(
    w: *const f64,
    outer: &[f64],
    ip: *const f64,
    list: std::ops::Range<usize>,
    pos: impl Fn(usize) -> usize,
    total: &mut [__m512d; 3],
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let blocks = outer.len();
        let op = outer.as_ptr();
        let mut i = list.start;
        while i < list.end {
            let n = (list.end - i).min(4);
            // Past the last position of the list: repeat it (loaded, not summed).
            let p: [*const f64; 4] = std::array::from_fn(|k| w.add(8 * blocks * pos(i + k.min(n - 1))));
            let mut t = [[_mm512_setzero_pd(); 4]; 2];
            let mut b = 0;
            while b + 2 <= blocks {
                let o0 = _mm512_set1_pd(*op.add(b));
                let o1 = _mm512_set1_pd(*op.add(b + 1));
                for k in 0..4 {
                    t[0][k] = _mm512_fmadd_pd(o0, _mm512_load_pd(p[k].add(8 * b)), t[0][k]);
                    t[1][k] = _mm512_fmadd_pd(o1, _mm512_load_pd(p[k].add(8 * b + 8)), t[1][k]);
                }
                b += 2;
            }
            if b < blocks {
                let o0 = _mm512_set1_pd(*op.add(b));
                for k in 0..4 {
                    t[0][k] = _mm512_fmadd_pd(o0, _mm512_load_pd(p[k].add(8 * b)), t[0][k]);
                }
            }
            for k in 0..n {
                let v = pos(i + k);
                let s = _mm512_add_pd(t[0][k], t[1][k]);
                total[v % 3] = _mm512_fmadd_pd(s, _mm512_load_pd(ip.add(8 * v)), total[v % 3]);
            }
            i += n;
        }
    }
}

/// Blocks of one slice position folded together in [`read_fold_position`]:
/// per pending update, `FOLD_TILE` independent multiply-add chains, so the
/// fold's chains (one per weight, [`SWEEP`] long) interleave in program order
/// instead of waiting one behind the other.
const FOLD_TILE: usize = 4;

/// Slice position `j` of `f` read and folded (the first [`SWEEP`] updates;
/// `FULL`: `f.k ≥ SWEEP`) in one loop over the blocks, [`FOLD_TILE`] at a
/// time, with the read of the `N` positions `pos(i)`, `i ∈ list`; the read
/// sees the weights before the fold. Per weight the arithmetic is that of
/// [`fold_position`] (updates in order), per position the read sums the
/// blocks in order.
#[inline]
#[target_feature(enable = "avx512f")]
#[allow(clippy::too_many_arguments)]
unsafe fn read_fold_position<const N: usize, const FULL: bool>(
    w: *mut f64,
    outer: &[f64],
    ip: *const f64,
    f: &FoldSlice,
    j: usize,
    list: std::ops::Range<usize>,
    pos: impl Fn(usize) -> usize,
    total: &mut [__m512d; 3],
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let blocks = outer.len();
        let op = outer.as_ptr();
        let ap = f.a.as_ptr();
        let v = f.v0 + j;
        let ps = w.add(8 * blocks * v);
        let ke = if FULL { SWEEP } else { f.k.min(SWEEP) };
        let tv = slice_vectors(f, j, 0..ke);
        let p: [*const f64; N] = std::array::from_fn(|k| w.add(8 * blocks * pos(list.start + k)) as *const f64);
        let mut t = [_mm512_setzero_pd(); N];
        let mut ts = _mm512_setzero_pd();
        let mut b = 0;
        while b + FOLD_TILE <= blocks {
            let ob: [__m512d; FOLD_TILE] = std::array::from_fn(|i| _mm512_set1_pd(*op.add(b + i)));
            for i in 0..FOLD_TILE {
                for (t, p) in t.iter_mut().zip(&p) {
                    *t = _mm512_fmadd_pd(ob[i], _mm512_load_pd(p.add(8 * (b + i))), *t);
                }
            }
            let x: [__m512d; FOLD_TILE] = std::array::from_fn(|i| _mm512_load_pd(ps.add(8 * (b + i))));
            for i in 0..FOLD_TILE {
                ts = _mm512_fmadd_pd(ob[i], x[i], ts);
            }
            let mut y = x;
            for (e, t) in tv.iter().enumerate().take(ke) {
                for (i, y) in y.iter_mut().enumerate() {
                    *y = _mm512_fmadd_pd(_mm512_set1_pd(*ap.add((b + i) * f.k + e)), *t, *y);
                }
            }
            for (i, y) in y.iter().enumerate() {
                _mm512_store_pd(ps.add(8 * (b + i)), *y);
            }
            b += FOLD_TILE;
        }
        while b < blocks {
            let ob = _mm512_set1_pd(*op.add(b));
            let ab = ap.add(b * f.k);
            for (t, p) in t.iter_mut().zip(&p) {
                *t = _mm512_fmadd_pd(ob, _mm512_load_pd(p.add(8 * b)), *t);
            }
            let x = _mm512_load_pd(ps.add(8 * b));
            ts = _mm512_fmadd_pd(ob, x, ts);
            let mut y = x;
            for (e, t) in tv.iter().enumerate().take(ke) {
                y = _mm512_fmadd_pd(_mm512_set1_pd(*ab.add(e)), *t, y);
            }
            _mm512_store_pd(ps.add(8 * b), y);
            b += 1;
        }
        for (k, t) in t.iter().enumerate() {
            let u = pos(list.start + k);
            total[u % 3] = _mm512_fmadd_pd(*t, _mm512_load_pd(ip.add(8 * u)), total[u % 3]);
        }
        total[v % 3] = _mm512_fmadd_pd(ts, _mm512_load_pd(ip.add(8 * v)), total[v % 3]);
    }
}

/// Slice position `j` of `f` folded with the updates `es` (at most
/// [`SWEEP`]), in order.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn fold_position(w: *mut f64, f: &FoldSlice, j: usize, es: std::ops::Range<usize>) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        if es.len() == SWEEP {
            fold_position_n::<true>(w, f, j, es)
        } else {
            fold_position_n::<false>(w, f, j, es)
        }
    }
}

/// [`fold_position`]; `FULL`: `es` holds [`SWEEP`] updates.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn fold_position_n<const FULL: bool>(w: *mut f64, f: &FoldSlice, j: usize, es: std::ops::Range<usize>) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let blocks = f.blocks;
        let ps = w.add(8 * blocks * (f.v0 + j));
        let ke = if FULL { SWEEP } else { es.len() };
        let tv = slice_vectors(f, j, es.clone());
        let ap = f.a.as_ptr().add(es.start);
        for b in 0..blocks {
            let mut y = _mm512_load_pd(ps.add(8 * b));
            let ab = ap.add(b * f.k);
            for (e, t) in tv.iter().enumerate().take(ke) {
                y = _mm512_fmadd_pd(_mm512_set1_pd(*ab.add(e)), *t, y);
            }
            _mm512_store_pd(ps.add(8 * b), y);
        }
    }
}

/// [`portable::pending_products`] compiled for AVX-512F.
#[target_feature(enable = "avx512f")]
pub unsafe fn pending_products(
    hist: &History,
    unfolded: &[u32; MAX_HISTORY],
    f: &Factors,
    sl: &Slicing,
) -> [f64; MAX_HISTORY] {
    portable::pending_products(hist, unfolded, f, sl)
}
