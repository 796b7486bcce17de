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

use super::super::{deferred::MAX_HISTORY, Factors, MAX_INNER};
use super::{portable, FoldSlice, History, Slicing};
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

/// Lane `m` of a vector whose first weight `e` has `e mod 3 = r` holds
/// output `(r + m) mod 3`: the 3 patterns of `g`.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn patterns(g: [f64; 3]) -> [__m512d; 3] {
    std::array::from_fn(|r| {
        let a: [f64; 8] = std::array::from_fn(|m| g[(r + m) % 3]);
        _mm512_loadu_pd(a.as_ptr())
    })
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
    let x = _mm512_maskz_loadu_pd(mask, p);
    let s = _mm512_maskz_loadu_pd(mask, s);
    *acc = _mm512_fmadd_pd(x, s, *acc);
    if UPDATE {
        _mm512_mask_storeu_pd(p, mask, _mm512_fmadd_pd(g, s, _mm512_mul_pd(d, x)));
    }
}

/// As `masked`, all 8 lanes, `p` 64-byte aligned.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn aligned<const UPDATE: bool>(p: *mut f64, s: *const f64, g: __m512d, d: __m512d, acc: &mut __m512d) {
    let x = _mm512_load_pd(p);
    let s = _mm512_loadu_pd(s);
    *acc = _mm512_fmadd_pd(x, s, *acc);
    if UPDATE {
        _mm512_store_pd(p, _mm512_fmadd_pd(g, s, _mm512_mul_pd(d, x)));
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

/// `total[r]` (lane `m` holds output `(r + m) mod 3`) summed per output.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn outputs(total: &[__m512d; 3]) -> [f64; 3] {
    outputs_of_pattern(total, 1)
}

/// `total[r]`, whose lane `m` holds output `(step·r + m) mod 3`, summed per
/// output, lane by lane in order.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn outputs_of_pattern(total: &[__m512d; 3], step: usize) -> [f64; 3] {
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
    let len = inner3.len();
    let (d, base) = (_mm512_set1_pd(decay), patterns(g));
    // total[r]: Σ_o s_o (block sums of lane pattern r).
    let mut total = [_mm512_setzero_pd(); 3];
    for (o, &so) in outer.iter().enumerate() {
        one_block::<UPDATE>(w.add(o * len), inner3.as_ptr(), len, so, &base, d, &mut total);
    }
    outputs(&total)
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

/// Blocks read (and folded) together by [`read_fold`]: one load of the
/// inner vector feeds `FTILE + 1` multiply-adds.
const FTILE: usize = 4;
const _: () = assert!(FTILE == 4, "the matches of `read_fold` and `fold_blocks` cover 1 to 4 blocks");
/// Vectors per block in one register tile of the fold (`FTILE·FVECS`
/// accumulators hide the FMA latency).
const FVECS: usize = 4;

/// [`super::Kernel::read_padded`] (`fold` = `None`, nothing written) and
/// [`super::Kernel::read_fold`]: tiles of [`FTILE`] blocks, each read in
/// memory order (`t = Σ_b s_b w_b[v]`, then `acc += t·inner[v]`, 6
/// accumulators), then the tile's slice folded while its lines are in L1.
/// Vector `v` of a block holds columns `8v + m`, so its lane pattern is
/// `v mod 3` (see [`outputs_by_class`]).
///
/// # Safety
/// AVX-512F available; `w` 64-byte aligned and valid (writable if `fold`
/// is given) for `|outer|·stride` values, `stride` a multiple of 8,
/// `inner3` 64-byte aligned with `stride` values; `fold` within bounds
/// (`FoldSlice::check`).
#[target_feature(enable = "avx512f")]
pub unsafe fn read_fold(
    w: *mut f64,
    stride: usize,
    outer: &[f64],
    inner3: &[f64],
    fold: Option<&FoldSlice>,
) -> [f64; 3] {
    let nv = stride / 8;
    let ip = inner3.as_ptr();
    // total[c]: the sums of the vectors v ≡ c (mod 3).
    let mut total = [_mm512_setzero_pd(); 3];
    let mut o = 0;
    while o < outer.len() {
        let b = (outer.len() - o).min(FTILE);
        let wt = w.add(o * stride);
        let so = &outer[o..o + b];
        match b {
            1 => read_blocks::<1>(wt, stride, nv, ip, so, &mut total),
            2 => read_blocks::<2>(wt, stride, nv, ip, so, &mut total),
            3 => read_blocks::<3>(wt, stride, nv, ip, so, &mut total),
            _ => read_blocks::<FTILE>(wt, stride, nv, ip, so, &mut total),
        }
        if let Some(f) = fold {
            fold_blocks(wt, stride, o, b, f);
        }
        o += b;
    }
    outputs_by_class(&total)
}

/// [`super::Kernel::fold_slice`]: the fold of [`read_fold`] alone.
///
/// # Safety
/// AVX-512F available; `w` valid and writable for `fold.blocks·stride`
/// values, `fold` within bounds (`FoldSlice::check`).
#[target_feature(enable = "avx512f")]
pub unsafe fn fold_only(w: *mut f64, stride: usize, fold: &FoldSlice) {
    let mut o = 0;
    while o < fold.blocks {
        let b = (fold.blocks - o).min(FTILE);
        fold_blocks(w.add(o * stride), stride, o, b, fold);
        o += b;
    }
}

/// `total[c]` (lane `m` of a vector `v ≡ c mod 3` holds column `8v + m`,
/// output `(2c + m) mod 3`) summed per output.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn outputs_by_class(total: &[__m512d; 3]) -> [f64; 3] {
    outputs_of_pattern(total, 2)
}

/// `B` consecutive blocks at `w` read against the inner vector at `ip`.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn read_blocks<const B: usize>(
    w: *const f64,
    stride: usize,
    nv: usize,
    ip: *const f64,
    outer: &[f64],
    total: &mut [__m512d; 3],
) {
    let so: [__m512d; B] = std::array::from_fn(|b| _mm512_set1_pd(outer[b]));
    let wp: [*const f64; B] = std::array::from_fn(|b| w.add(b * stride));
    let mut acc = [_mm512_setzero_pd(); 6];
    // (A macro, not a closure: closures do not inherit the target feature.)
    macro_rules! one {
        ($x:expr, $acc:expr) => {{
            let x = $x;
            let mut t = _mm512_mul_pd(so[0], _mm512_load_pd(wp[0].add(x)));
            for b in 1..B {
                t = _mm512_fmadd_pd(so[b], _mm512_load_pd(wp[b].add(x)), t);
            }
            *$acc = _mm512_fmadd_pd(t, _mm512_load_pd(ip.add(x)), *$acc);
        }};
    }
    let mut v = 0;
    while v + 6 <= nv {
        for (k, a) in acc.iter_mut().enumerate() {
            one!(8 * (v + k), a);
        }
        v += 6;
    }
    for (k, a) in acc.iter_mut().enumerate().take(nv - v) {
        one!(8 * (v + k), a);
    }
    for (k, a) in acc.iter().enumerate() {
        total[k % 3] = _mm512_add_pd(total[k % 3], *a);
    }
}

/// The slice of `fold` in the `b ≤ FTILE` blocks at `w` (blocks `o..o + b`
/// of the group), in register tiles of up to [`FVECS`] vectors.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn fold_blocks(w: *mut f64, stride: usize, o: usize, b: usize, f: &FoldSlice) {
    if f.k == 0 {
        return;
    }
    let mut q = 0;
    while q < f.vecs {
        let v = (f.vecs - q).min(FVECS);
        macro_rules! go {
            ($b:literal) => {
                match v {
                    1 => fold_tile::<$b, 1>(w, stride, o, q, f),
                    2 => fold_tile::<$b, 2>(w, stride, o, q, f),
                    3 => fold_tile::<$b, 3>(w, stride, o, q, f),
                    _ => fold_tile::<$b, FVECS>(w, stride, o, q, f),
                }
            };
        }
        match b {
            1 => go!(1),
            2 => go!(2),
            3 => go!(3),
            _ => go!(4),
        }
        q += FVECS;
    }
}

/// `B` blocks × `V` vectors (from vector `v0 + q`) of the slice: `w` plus
/// `a[e][o + b]·t_e` for every `e` in order (one FMA each).
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn fold_tile<const B: usize, const V: usize>(w: *mut f64, stride: usize, o: usize, q: usize, f: &FoldSlice) {
    let base = w.add(8 * (f.v0 + q));
    let mut acc: [[__m512d; V]; B] =
        std::array::from_fn(|b| std::array::from_fn(|v| _mm512_load_pd(base.add(b * stride + 8 * v))));
    let tp = f.t.as_ptr().add(8 + 8 * q - f.shift);
    let ap = f.a.as_ptr().add(o);
    for e in 0..f.k {
        let te = tp.add(*f.rows.get_unchecked(e));
        let tv: [__m512d; V] = std::array::from_fn(|v| _mm512_loadu_pd(te.add(8 * v)));
        let ae = ap.add(e * f.blocks);
        for (b, acc) in acc.iter_mut().enumerate() {
            let x = _mm512_set1_pd(*ae.add(b));
            for (acc, t) in acc.iter_mut().zip(&tv) {
                *acc = _mm512_fmadd_pd(x, *t, *acc);
            }
        }
    }
    for (b, acc) in acc.iter().enumerate() {
        for (v, acc) in acc.iter().enumerate() {
            _mm512_store_pd(base.add(b * stride + 8 * v), *acc);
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
