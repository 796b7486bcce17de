//! The AVX2 + FMA kernel: the portable loops with fused multiply-adds,
//! compiled for those features, and the deferred updates' fold in register
//! tiles of intrinsics (docs/performance.md §3, "Kernels").
//!
//! # Safety (every function)
//! The CPU has AVX2 and FMA (`Kernel::Avx2Fma.available()`).

use super::super::{Factors, MAX_HISTORY};
use super::portable::{self, Fused};
use super::{FoldSlice, History, Slicing};
use std::arch::x86_64::*;
use std::ops::Range;

#[target_feature(enable = "avx2,fma")]
pub unsafe fn read_group(w: &[f64], outer: &[f64], inner3: &[f64], acc: &mut [f64; 12]) {
    portable::read_group::<Fused>(w, outer, inner3, acc)
}

#[target_feature(enable = "avx2,fma")]
pub unsafe fn update_group(w: &mut [f64], outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3], acc: &mut [f64; 12]) {
    portable::update_group::<Fused>(w, outer, inner3, decay, g, acc)
}

/// [`portable::read_fold`] with fused multiply-adds and the fold of
/// [`fold_positions`].
///
/// # Safety
/// AVX2 and FMA available; the layout and `fold` checked by the caller.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn read_fold(w: &mut [f64], outer: &[f64], inner3: &[f64], fold: &FoldSlice) -> [f64; 3] {
    // SAFETY: the closure runs with AVX2 and FMA available, as this function does.
    portable::read_fold::<Fused, 4>(w, outer, inner3, fold, |w, f, vs| unsafe { fold_positions(w, f, vs) })
}

/// [`portable::read_all`] with fused multiply-adds.
///
/// # Safety
/// AVX2 and FMA available; the layout checked by the caller.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn read_all(w: &[f64], outer: &[f64], inner3: &[f64]) -> [f64; 3] {
    portable::read_all::<Fused, 4>(w, outer, inner3)
}

/// [`portable::fold_slice`]: every position of the slice.
///
/// # Safety
/// AVX2 and FMA available; `fold` checked by the caller.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn fold_slice(w: &mut [f64], fold: &FoldSlice) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let (w, _) = w.as_chunks_mut::<8>();
        fold_positions(w, fold, fold.v0..fold.v0 + fold.vecs);
    }
}

/// [`portable::fold_positions`] in register tiles of 4 blocks × 2 vectors
/// of 4 (8 multiply-add chains; per update 2 loads of the slice row and 4
/// broadcasts), or of 2 positions × all blocks in a group of fewer than 4
/// (group A), the same arithmetic per weight.
///
/// # Safety
/// AVX2 and FMA available; `fold` within bounds for `w` and `vs`.
#[target_feature(enable = "avx2,fma")]
unsafe fn fold_positions(w: &mut [[f64; 8]], fold: &FoldSlice, vs: Range<usize>) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let blocks = fold.blocks;
        let k = fold.k;
        let vs = match blocks {
            2 => pairs::<2>(w, fold, vs),
            3 => pairs::<3>(w, fold, vs),
            _ => vs,
        };
        for v in vs {
            let tp = fold.t.as_ptr().add(8 + 8 * (v - fold.v0) - fold.shift);
            let row = w.as_mut_ptr().add(v * blocks) as *mut f64;
            let mut o = 0;
            while o + 4 <= blocks {
                tile::<1, 4>(row.add(8 * o), 0, tp, fold.a.as_ptr().add(o * k), fold);
                o += 4;
            }
            while o < blocks {
                tile::<1, 1>(row.add(8 * o), 0, tp, fold.a.as_ptr().add(o * k), fold);
                o += 1;
            }
        }
    }
}

/// The positions of `vs` two at a time for a group of `B < 4` blocks
/// (4`B` multiply-add chains instead of 2`B`); returns the position left over.
///
/// # Safety
/// As [`fold_positions`].
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn pairs<const B: usize>(w: &mut [[f64; 8]], fold: &FoldSlice, vs: Range<usize>) -> Range<usize> {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let mut v = vs.start;
        while v + 2 <= vs.end {
            let tp = fold.t.as_ptr().add(8 + 8 * (v - fold.v0) - fold.shift);
            tile::<2, B>(w.as_mut_ptr().add(v * B) as *mut f64, 8 * B, tp, fold.a.as_ptr(), fold);
            v += 2;
        }
        v..vs.end
    }
}

/// `J` slice positions × `B` consecutive blocks at `p` (position `j`'s
/// blocks at `p + stride·j`, its slice rows 8 values after position
/// `j − 1`'s, those of the first at `tp`): per update `e`,
/// `p[j][b] += a[b·k + e]·t_e[j]` (the slice row at `tp + rows[e]`).
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn tile<const J: usize, const B: usize>(
    p: *mut f64,
    stride: usize,
    tp: *const f64,
    a: *const f64,
    f: &FoldSlice,
) {
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let at = |j: usize, b: usize| p.add(stride * j + 8 * b);
        let mut acc: [[[__m256d; 2]; B]; J] = std::array::from_fn(|j| {
            std::array::from_fn(|b| [_mm256_loadu_pd(at(j, b)), _mm256_loadu_pd(at(j, b).add(4))])
        });
        for e in 0..f.k {
            let te = tp.add(*f.rows.get_unchecked(e));
            for (j, acc) in acc.iter_mut().enumerate() {
                let t = [_mm256_loadu_pd(te.add(8 * j)), _mm256_loadu_pd(te.add(8 * j + 4))];
                for (b, acc) in acc.iter_mut().enumerate() {
                    let x = _mm256_broadcast_sd(&*a.add(b * f.k + e));
                    acc[0] = _mm256_fmadd_pd(x, t[0], acc[0]);
                    acc[1] = _mm256_fmadd_pd(x, t[1], acc[1]);
                }
            }
        }
        for (j, acc) in acc.iter().enumerate() {
            for (b, acc) in acc.iter().enumerate() {
                _mm256_storeu_pd(at(j, b), acc[0]);
                _mm256_storeu_pd(at(j, b).add(4), acc[1]);
            }
        }
    }
}

/// [`portable::left_hand_values`] for 9 pending updates: 4 blocks at a
/// time, the 9 products of each as vectors over the blocks, turned into
/// block rows by two 4 × 4 transposes and one lane per block (the same
/// products).
///
/// # Safety
/// AVX2 available; `out` holds 9 values per block and every `outer[e]`, `e < 9`, at least as many blocks.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn left_hand_values_9(outer: &[&[f64]; MAX_HISTORY], sigma: &[f64; MAX_HISTORY], out: &mut [f64]) {
    const K: usize = 9;
    let blocks = out.len() / K;
    // SAFETY: the caller upholds this function's contract: its target features are available and every pointer and index stays within the bounds its doc states.
    unsafe {
        let s: [__m256d; K] = std::array::from_fn(|e| _mm256_set1_pd(sigma[e]));
        let mut b = 0;
        while b + 4 <= blocks {
            let v: [__m256d; K] =
                std::array::from_fn(|e| _mm256_mul_pd(_mm256_loadu_pd(outer[e].as_ptr().add(b)), s[e]));
            let o = out.as_mut_ptr().add(K * b);
            for h in [0, 4] {
                let lo = _mm256_unpacklo_pd(v[h], v[h + 1]);
                let hi = _mm256_unpackhi_pd(v[h], v[h + 1]);
                let lo2 = _mm256_unpacklo_pd(v[h + 2], v[h + 3]);
                let hi2 = _mm256_unpackhi_pd(v[h + 2], v[h + 3]);
                _mm256_storeu_pd(o.add(h), _mm256_permute2f128_pd::<0x20>(lo, lo2));
                _mm256_storeu_pd(o.add(K + h), _mm256_permute2f128_pd::<0x20>(hi, hi2));
                _mm256_storeu_pd(o.add(2 * K + h), _mm256_permute2f128_pd::<0x31>(lo, lo2));
                _mm256_storeu_pd(o.add(3 * K + h), _mm256_permute2f128_pd::<0x31>(hi, hi2));
            }
            let mut last = [0.0; 4];
            _mm256_storeu_pd(last.as_mut_ptr(), v[8]);
            for (i, x) in last.iter().enumerate() {
                *o.add(K * i + 8) = *x;
            }
            b += 4;
        }
        for (b, a) in out.chunks_exact_mut(K).enumerate().skip(b) {
            for (e, a) in a.iter_mut().enumerate() {
                *a = outer[e][b] * sigma[e];
            }
        }
    }
}

#[target_feature(enable = "avx2,fma")]
pub unsafe fn pending_products(
    hist: &History,
    unfolded: &[u32; MAX_HISTORY],
    f: &Factors,
    sl: &Slicing,
) -> [f64; MAX_HISTORY] {
    portable::pending_products(hist, unfolded, f, sl)
}
