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

use super::super::{deferred::MAX_HISTORY, Factors};
use super::{portable, History, PANEL};
use std::arch::x86_64::*;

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

/// `out[N·i + k] = prefix[i]·last[k / 3]`, `N = 3·|last|` ≤ 16.
///
/// # Safety
/// AVX-512F available; `out` writable for `N·|prefix|` values.
#[target_feature(enable = "avx512f")]
pub unsafe fn expand3(prefix: &[f64], last: &[f64], out: *mut f64) {
    let n = 3 * last.len();
    let pattern: [f64; 16] = std::array::from_fn(|k| if k < n { last[k / 3] } else { 0.0 });
    let (p0, p1) = (_mm512_loadu_pd(pattern.as_ptr()), _mm512_loadu_pd(pattern.as_ptr().add(8)));
    let m0 = ((1u32 << n.min(8)) - 1) as __mmask8;
    let m1 = ((1u32 << n.saturating_sub(8)) - 1) as __mmask8;
    for (i, &v) in prefix.iter().enumerate() {
        let v = _mm512_set1_pd(v);
        let o = out.add(n * i);
        _mm512_mask_storeu_pd(o, m0, _mm512_mul_pd(v, p0));
        _mm512_mask_storeu_pd(o.wrapping_add(8), m1, _mm512_mul_pd(v, p1));
    }
}

/// Software prefetch distance (bytes ahead of the loads of `w`): the
/// L2 streamer alone leaves ≈ 10 % of the L2 bandwidth unused here.
const PREFETCH: usize = 2048;

/// One vector of 8 weights at `p` against the inner values at `s`:
/// `acc += w·s`; with `UPDATE`, `w ← fma(g, s, d·w)`. Lanes outside
/// `mask` are neither read nor written.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn masked<const UPDATE: bool>(p: *mut f64, s: *const f64, mask: __mmask8, g: __m512d, d: __m512d, acc: &mut __m512d) {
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

/// The blocks `o` of `|inner3|` weights at `w`. Per block: a masked
/// head up to the next 64-byte boundary of `w` (lane pattern 0), then
/// `block`. The block sums are accumulated (× `s_o`) per lane
/// pattern and folded once at the end.
///
/// # Safety
/// AVX-512F available; `w` valid (writable if `UPDATE`) for
/// `|outer|·|inner3|` values and 8-byte aligned.
#[target_feature(enable = "avx512f")]
pub unsafe fn group<const UPDATE: bool>(w: *mut f64, outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3]) -> [f64; 3] {
    let len = inner3.len();
    let ip = inner3.as_ptr();
    let d = _mm512_set1_pd(decay);
    let base = patterns(g);
    // total[r]: Σ_o s_o (block sums of lane pattern r).
    let mut total = [_mm512_setzero_pd(); 3];
    for (o, &so) in outer.iter().enumerate() {
        let wb = w.add(o * len);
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
    let mut out = [0.0; 3];
    for (r, t) in total.iter().enumerate() {
        let mut a = [0.0; 8];
        _mm512_storeu_pd(a.as_mut_ptr(), *t);
        for (m, x) in a.iter().enumerate() {
            out[(r + m) % 3] += x;
        }
    }
    out
}

/// [`portable::pending_products`] compiled for AVX-512F.
#[target_feature(enable = "avx512f")]
pub unsafe fn pending_products(hist: &History, f: &Factors, n: usize, len: usize) -> [f64; MAX_HISTORY] {
    portable::pending_products(hist, f, n, len)
}


/// Blocks per register tile: `2·ROWS` accumulators hide the FMA latency.
const ROWS: usize = 6;

/// [`super::Kernel::fold_rows`] with AVX-512F, tiles of [`ROWS`] blocks × one panel.
///
/// # Safety
/// AVX-512F available.
#[target_feature(enable = "avx512f")]
pub unsafe fn fold_rows(w: &mut [f64], l: usize, scale: f64, a: &[f64], k: usize, b: &[f64]) {
    let rows = w.len() / l;
    assert!(a.len() >= rows * k && b.len() >= l.div_ceil(PANEL) * k * PANEL);
    let (wp, ap, sv) = (w.as_mut_ptr(), a.as_ptr(), _mm512_set1_pd(scale));
    for p in 0..l.div_ceil(PANEL) {
        let c0 = p * PANEL;
        let t = PANEL.min(l - c0);
        let masks = [((1u32 << t.min(8)) - 1) as __mmask8, ((1u32 << t.saturating_sub(8)) - 1) as __mmask8];
        let bp = b.as_ptr().add(p * k * PANEL);
        let mut o = 0;
        while o < rows {
            let tile = wp.add(o * l + c0);
            let at = ap.add(o * k);
            match rows - o {
                1 => self::tile::<1>(tile, l, masks, sv, at, k, bp),
                2 => self::tile::<2>(tile, l, masks, sv, at, k, bp),
                3 => self::tile::<3>(tile, l, masks, sv, at, k, bp),
                4 => self::tile::<4>(tile, l, masks, sv, at, k, bp),
                5 => self::tile::<5>(tile, l, masks, sv, at, k, bp),
                _ => self::tile::<ROWS>(tile, l, masks, sv, at, k, bp),
            }
            o += ROWS;
        }
    }
}

/// `R` blocks (stride `l`) × the panel's `t` columns at `w` (`masks`):
/// `w ← scale·w + Σ_e a[r·k + e] b[e]`.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn tile<const R: usize>(w: *mut f64, l: usize, masks: [__mmask8; 2], scale: __m512d, a: *const f64, k: usize, b: *const f64) {
    let mut acc = [[_mm512_setzero_pd(); 2]; R];
    for (r, acc) in acc.iter_mut().enumerate() {
        let p = w.add(r * l);
        _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(2 * PANEL) as *const i8);
        _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(2 * PANEL + 8) as *const i8);
        for (v, acc) in acc.iter_mut().enumerate() {
            *acc = _mm512_mul_pd(scale, _mm512_maskz_loadu_pd(masks[v], p.wrapping_add(8 * v)));
        }
    }
    for e in 0..k {
        let b0 = _mm512_loadu_pd(b.add(e * PANEL));
        let b1 = _mm512_loadu_pd(b.add(e * PANEL + 8));
        for (r, acc) in acc.iter_mut().enumerate() {
            let x = _mm512_set1_pd(*a.add(r * k + e));
            acc[0] = _mm512_fmadd_pd(x, b0, acc[0]);
            acc[1] = _mm512_fmadd_pd(x, b1, acc[1]);
        }
    }
    for (r, acc) in acc.iter().enumerate() {
        let p = w.add(r * l);
        for (v, acc) in acc.iter().enumerate() {
            _mm512_mask_storeu_pd(p.wrapping_add(8 * v), masks[v], *acc);
        }
    }
}
