//! The portable loops (plain Rust). With [`Fused`] arithmetic and compiled
//! for AVX2 + FMA they are also the AVX2 kernel ([`super::avx2`]).
//!
//! A block is `3·|I|` weights against the expanded inner vector, in chunks of
//! 24 doubles (a multiple of lcm(3, 4) = 12) so that lane `l` always holds
//! output `l mod 3`.

use super::super::deferred::MAX_HISTORY;
use super::super::{Factors, DIMS_A, DIMS_B, INNER_DIMS, MAX_CENTRES};
use super::{FoldSlice, History, Slicing};

/// `a·b + c`, fused or not.
pub trait Arith {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// Fused multiply-add (one rounding; the AVX2 kernel).
#[cfg(target_arch = "x86_64")]
pub struct Fused;

/// Multiply, then add (two roundings).
pub struct Plain;

#[cfg(target_arch = "x86_64")]
impl Arith for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

impl Arith for Plain {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// Returns `Σ_i w[3i + j] I[i]` in 12 lanes. Two interleaved sets of
/// accumulators (24 doubles per iteration) hide the add latency.
#[inline(always)]
fn read<A: Arith>(w: &[f64], inner3: &[f64]) -> [f64; 12] {
    let mut acc = [0.0; 24];
    let mut wc = w.chunks_exact(24);
    let mut ic = inner3.chunks_exact(24);
    for (wb, ib) in (&mut wc).zip(&mut ic) {
        for l in 0..24 {
            acc[l] = A::mul_add(wb[l], ib[l], acc[l]);
        }
    }
    for (l, (wv, iv)) in wc.remainder().iter().zip(ic.remainder()).enumerate() {
        acc[l] = A::mul_add(*wv, *iv, acc[l]);
    }
    std::array::from_fn(|l| acc[l] + acc[l + 12])
}

/// Returns `Σ_i w_old[3i + j] I[i]` in 12 lanes and sets
/// `w ← decay·w + gs_j I[i]`.
#[inline(always)]
fn update<A: Arith>(w: &mut [f64], inner3: &[f64], decay: f64, gs: &[f64; 12]) -> [f64; 12] {
    let mut acc = [0.0; 24];
    let gs24: [f64; 24] = std::array::from_fn(|l| gs[l % 12]);
    let mut wc = w.chunks_exact_mut(24);
    let mut ic = inner3.chunks_exact(24);
    for (wb, ib) in (&mut wc).zip(&mut ic) {
        for l in 0..24 {
            let old = wb[l];
            acc[l] = A::mul_add(old, ib[l], acc[l]);
            wb[l] = A::mul_add(gs24[l], ib[l], decay * old);
        }
    }
    for (l, (wv, iv)) in wc.into_remainder().iter_mut().zip(ic.remainder()).enumerate() {
        let old = *wv;
        acc[l] = A::mul_add(old, *iv, acc[l]);
        *wv = A::mul_add(gs24[l], *iv, decay * old);
    }
    std::array::from_fn(|l| acc[l] + acc[l + 12])
}

/// [`super::Kernel::read_group`].
#[inline(always)]
pub fn read_group<A: Arith>(w: &[f64], outer: &[f64], inner3: &[f64], acc: &mut [f64; 12]) {
    for (block, &so) in w.chunks_exact(inner3.len()).zip(outer) {
        let b = read::<A>(block, inner3);
        for l in 0..12 {
            acc[l] += so * b[l];
        }
    }
}

/// [`super::Kernel::update_group`].
#[inline(always)]
pub fn update_group<A: Arith>(
    w: &mut [f64],
    outer: &[f64],
    inner3: &[f64],
    decay: f64,
    g: [f64; 3],
    acc: &mut [f64; 12],
) {
    for (block, &so) in w.chunks_exact_mut(inner3.len()).zip(outer) {
        let gs: [f64; 12] = std::array::from_fn(|l| g[l % 3] * so);
        let b = update::<A>(block, inner3, decay, &gs);
        for l in 0..12 {
            acc[l] += so * b[l];
        }
    }
}

/// [`super::Kernel::fold_slice`] over the blocks in `w`, blocks `first..` of
/// the group: per weight, `w` plus one multiply-add per update `e` in order.
#[inline(always)]
pub fn fold_slice<A: Arith>(w: &mut [f64], stride: usize, fold: &FoldSlice, first: usize) {
    let len = 8 * fold.vecs;
    let mut blocks = w.chunks_exact_mut(stride);
    let mut o = first;
    // Two blocks at a time (the second may be absent), 8 columns each: 16
    // accumulators, in registers across the updates (a slice is whole
    // vectors of 8).
    while let Some(b0) = blocks.next() {
        let x0 = &mut b0[8 * fold.v0..][..len];
        let mut x1 = blocks.next().map(|b| &mut b[8 * fold.v0..][..len]);
        let a1 = |e: usize| if x1.is_some() { fold.a[e * fold.blocks + o + 1] } else { 0.0 };
        let a1: [f64; MAX_HISTORY] = std::array::from_fn(|e| if e < fold.k { a1(e) } else { 0.0 });
        for c in 0..fold.vecs {
            let cols = 8 * c..8 * c + 8;
            let mut acc0: [f64; 8] = x0[cols.clone()].try_into().unwrap();
            let mut acc1: [f64; 8] = x1.as_ref().map_or([0.0; 8], |x| x[cols.clone()].try_into().unwrap());
            for (e, &a1) in a1.iter().enumerate().take(fold.k) {
                let a0 = fold.a[e * fold.blocks + o];
                let t: &[f64; 8] = fold.row(e, len)[cols.clone()].try_into().unwrap();
                for l in 0..8 {
                    acc0[l] = A::mul_add(a0, t[l], acc0[l]);
                    acc1[l] = A::mul_add(a1, t[l], acc1[l]);
                }
            }
            x0[cols.clone()].copy_from_slice(&acc0);
            if let Some(x) = &mut x1 {
                x[cols].copy_from_slice(&acc1);
            }
        }
        o += 2;
    }
}

/// [`super::Kernel::pending_products`], 8 slots at a time (vector lanes
/// when compiled for AVX2 or AVX-512); chunks without a pending update are
/// skipped (their values are left 0).
#[inline(always)]
pub fn pending_products(
    hist: &History,
    unfolded: &[u32; MAX_HISTORY],
    f: &Factors,
    sl: &Slicing,
) -> [f64; MAX_HISTORY] {
    let mut out = [0.0; MAX_HISTORY];
    for chunk in 0..MAX_HISTORY / 8 {
        let r = 8 * chunk..8 * chunk + 8;
        let u: [u32; 8] = std::array::from_fn(|e| unfolded[r.start + e]);
        if u == [0; 8] {
            continue;
        }
        let mut total = [0.0; 8];
        for (g0, gd) in [(0, DIMS_A), (DIMS_A, DIMS_B)] {
            let first = g0 + gd - INNER_DIMS;
            // The slice dimensions' per-centre products, and the product of
            // every other dimension's inner products.
            let mut p = [[[0.0; 8]; MAX_CENTRES]; INNER_DIMS];
            let mut rest = [1.0; 8];
            for d in g0..g0 + gd {
                let fd = if d < DIMS_A { &f.a[d] } else { &f.b[d - DIMS_A] };
                let hd = &hist[d];
                if d >= first && d < first + sl.depth {
                    for c in 0..sl.n {
                        for (x, h) in p[d - first][c].iter_mut().zip(&hd[c][r.clone()]) {
                            *x = h * fd[c];
                        }
                    }
                } else {
                    let mut dot = [0.0; 8];
                    for c in 0..sl.n {
                        for (x, h) in dot.iter_mut().zip(&hd[c][r.clone()]) {
                            *x += h * fd[c];
                        }
                    }
                    for (x, y) in rest.iter_mut().zip(&dot) {
                        *x *= y;
                    }
                }
            }
            let mut sum = [0.0; 8];
            for (s, digits) in sl.digits.iter().enumerate().take(sl.slices) {
                let mut term: [f64; 8] = std::array::from_fn(|e| f64::from((u[e] >> s) & 1));
                for (pd, &c) in p.iter().zip(digits).take(sl.depth) {
                    for (x, y) in term.iter_mut().zip(&pd[usize::from(c)]) {
                        *x *= y;
                    }
                }
                for (x, y) in sum.iter_mut().zip(&term) {
                    *x += y;
                }
            }
            for e in 0..8 {
                total[e] += rest[e] * sum[e];
            }
        }
        out[r].copy_from_slice(&total);
    }
    out
}
