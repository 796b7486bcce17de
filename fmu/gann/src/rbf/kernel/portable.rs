//! The portable loops (plain Rust). With [`Fused`] arithmetic and compiled
//! for AVX2 + FMA they are also the AVX2 kernel ([`super::avx2`]).
//!
//! A block is `3·|I|` weights against the expanded inner vector, in chunks of
//! 24 doubles (a multiple of lcm(3, 4) = 12) so that lane `l` always holds
//! output `l mod 3`.

use super::super::{deferred::MAX_HISTORY, Factors, DIMS_A};
use super::History;

/// `a·b + c`, fused or not.
pub trait Arith {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// Fused multiply-add (one rounding).
pub struct Fused;

/// Multiply, then add (two roundings).
pub struct Plain;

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

/// [`super::Kernel::pending_products`], in whole chunks of 8 updates (vector
/// lanes when compiled for AVX2 or AVX-512).
#[inline(always)]
pub fn pending_products(hist: &History, f: &Factors, n: usize, len: usize) -> [f64; MAX_HISTORY] {
    let mut out = [0.0; MAX_HISTORY];
    for chunk in 0..len.div_ceil(8) {
        let r = 8 * chunk..8 * chunk + 8;
        let mut prod = [[1.0; 8]; 2];
        for (d, hd) in hist.iter().enumerate() {
            let (g, fd) = if d < DIMS_A { (0, &f.a[d]) } else { (1, &f.b[d - DIMS_A]) };
            let mut dot = [0.0; 8];
            for c in 0..n {
                for (x, h) in dot.iter_mut().zip(&hd[c][r.clone()]) {
                    *x += h * fd[c];
                }
            }
            for (p, x) in prod[g].iter_mut().zip(&dot) {
                *p *= x;
            }
        }
        for (o, (a, b)) in out[r].iter_mut().zip(prod[0].iter().zip(&prod[1])) {
            *o = a + b;
        }
    }
    out
}

/// Columns of `w` the portable fold keeps in registers at a time.
const PANEL: usize = 16;

/// [`super::Kernel::fold_rows`], one block (row) at a time, [`PANEL`]
/// columns at a time.
#[inline(always)]
pub fn fold_rows<A: Arith>(w: &mut [f64], l: usize, scale: f64, a: &[f64], k: usize, b: &[f64], lb: usize) {
    for (o, row) in w.chunks_exact_mut(l).enumerate() {
        let ao = &a[o * k..o * k + k];
        for (p, seg) in row.chunks_mut(PANEL).enumerate() {
            let c0 = p * PANEL;
            let mut acc = [0.0; PANEL];
            for (x, y) in acc.iter_mut().zip(seg.iter()) {
                *x = scale * y;
            }
            for (e, &ae) in ao.iter().enumerate() {
                for (x, y) in acc.iter_mut().zip(&b[e * lb + c0..e * lb + c0 + seg.len()]) {
                    *x = A::mul_add(ae, *y, *x);
                }
            }
            seg.copy_from_slice(&acc[..seg.len()]);
        }
    }
}
