//! The AVX2 + FMA kernel: the portable loops with fused multiply-adds,
//! compiled for those features.
//!
//! # Safety (every function)
//! The CPU has AVX2 and FMA (`Kernel::Avx2Fma.available()`).

use super::super::{deferred::MAX_HISTORY, Factors};
use super::portable::{self, Fused};
use super::{FoldSlice, History, Slicing};

#[target_feature(enable = "avx2,fma")]
pub unsafe fn read_group(w: &[f64], outer: &[f64], inner3: &[f64], acc: &mut [f64; 12]) {
    portable::read_group::<Fused>(w, outer, inner3, acc)
}

#[target_feature(enable = "avx2,fma")]
pub unsafe fn update_group(w: &mut [f64], outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3], acc: &mut [f64; 12]) {
    portable::update_group::<Fused>(w, outer, inner3, decay, g, acc)
}

#[target_feature(enable = "avx2,fma")]
pub unsafe fn fold_slice(w: &mut [f64], stride: usize, fold: &FoldSlice) {
    portable::fold_slice::<Fused>(w, stride, fold)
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
