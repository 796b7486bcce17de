//! The AVX2 + FMA kernel: the portable loops with fused multiply-adds,
//! compiled for those features, and the deferred updates' fold in register
//! tiles of intrinsics (docs/performance.md, "The deferred step on the
//! other kernels").
//!
//! # Safety (every function)
//! The CPU has AVX2 and FMA (`Kernel::Avx2Fma.available()`).

use super::super::{deferred::MAX_HISTORY, Factors};
use super::portable::{self, Fused};
use super::{FoldSlice, History, Slicing};
use std::arch::x86_64::*;

#[target_feature(enable = "avx2,fma")]
pub unsafe fn read_group(w: &[f64], outer: &[f64], inner3: &[f64], acc: &mut [f64; 12]) {
    portable::read_group::<Fused>(w, outer, inner3, acc)
}

#[target_feature(enable = "avx2,fma")]
pub unsafe fn update_group(w: &mut [f64], outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3], acc: &mut [f64; 12]) {
    portable::update_group::<Fused>(w, outer, inner3, decay, g, acc)
}

/// [`portable::fold_slice`] in register tiles of 2 blocks × 4 vectors of 4
/// (8 multiply-add chains), the same arithmetic per weight.
///
/// # Safety
/// AVX2 and FMA available; `fold` within bounds (`FoldSlice::check`) for the
/// blocks `first..` of the group that `w` holds.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn fold_slice(w: &mut [f64], stride: usize, fold: &FoldSlice, first: usize) {
    let blocks = w.len() / stride;
    // Vectors of 4 (a slice is whole vectors of 8).
    let quads = 2 * fold.vecs;
    let wp = w.as_mut_ptr();
    let mut b = 0;
    while b < blocks {
        let nb = (blocks - b).min(2);
        let mut q = 0;
        while q < quads {
            // `quads` is even: the last tile has 2 or 4 vectors.
            let nq = (quads - q).min(4);
            let p = wp.add(b * stride + 8 * fold.v0 + 4 * q);
            match (nb, nq) {
                (1, 2) => tile::<1, 2>(p, stride, fold, first + b, q),
                (1, _) => tile::<1, 4>(p, stride, fold, first + b, q),
                (_, 2) => tile::<2, 2>(p, stride, fold, first + b, q),
                _ => tile::<2, 4>(p, stride, fold, first + b, q),
            }
            q += 4;
        }
        b += 2;
    }
}

/// `B` blocks (the first at `p`, block `o` of the group) × `V` vectors
/// from vector `q` (of 4 doubles) of the slice.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn tile<const B: usize, const V: usize>(p: *mut f64, stride: usize, f: &FoldSlice, o: usize, q: usize) {
    let mut acc: [[__m256d; V]; B] =
        std::array::from_fn(|b| std::array::from_fn(|v| _mm256_loadu_pd(p.add(b * stride + 4 * v))));
    let tp = f.t.as_ptr().add(8 + 4 * q - f.shift);
    for e in 0..f.k {
        let te = tp.add(*f.rows.get_unchecked(e));
        let tv: [__m256d; V] = std::array::from_fn(|v| _mm256_loadu_pd(te.add(4 * v)));
        let ae = f.a.as_ptr().add(e * f.blocks + o);
        for (b, acc) in acc.iter_mut().enumerate() {
            let x = _mm256_broadcast_sd(&*ae.add(b));
            for (acc, t) in acc.iter_mut().zip(&tv) {
                *acc = _mm256_fmadd_pd(x, *t, *acc);
            }
        }
    }
    for (b, acc) in acc.iter().enumerate() {
        for (v, acc) in acc.iter().enumerate() {
            _mm256_storeu_pd(p.add(b * stride + 4 * v), *acc);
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
