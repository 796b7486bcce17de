//! The portable loops (plain Rust). With [`Fused`] arithmetic and compiled
//! for AVX2 + FMA they are also the AVX2 kernel ([`super::avx2`]).
//!
//! A block is `3·|I|` weights against the expanded inner vector, in chunks of
//! 24 doubles (a multiple of lcm(3, 4) = 12) so that lane `l` always holds
//! output `l mod 3`.

use super::super::{Factors, DIMS_A, DIMS_B, INNER_DIMS, MAX_CENTRES, MAX_HISTORY};
use super::{FoldSlice, History, Slicing};
use std::ops::Range;

/// `a·b + c`, fused or not.
pub trait Arith {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// Fused multiply-add (one rounding): the AVX2 kernel, and the portable
/// kernel on aarch64, where every CPU has it.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
pub struct Fused;

/// Multiply, then add (two roundings): the portable kernel elsewhere.
#[cfg(not(target_arch = "aarch64"))]
pub struct Plain;

#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
impl Arith for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

#[cfg(not(target_arch = "aarch64"))]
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

/// Positions `vs` of the position-major weights `w` read against `outer`
/// and `inner3`: per position `v`, the 8 lanes of `Σ_o s_o w[v][o]`, times
/// lanes `8v..8v + 8` of `inner3`, into `acc[v mod 3]` (the lane pattern);
/// `P` positions at a time (`8P` independent multiply-add chains).
#[inline(always)]
fn read_positions<A: Arith, const P: usize>(
    w: &[[f64; 8]],
    outer: &[f64],
    inner3: &[[f64; 8]],
    vs: Range<usize>,
    acc: &mut [[f64; 8]; 3],
) {
    let blocks = outer.len();
    match blocks {
        2 => return read_positions_few::<A, 2>(w, outer, inner3, vs, acc),
        3 => return read_positions_few::<A, 3>(w, outer, inner3, vs, acc),
        4 => return read_positions_few::<A, 4>(w, outer, inner3, vs, acc),
        _ => {}
    }
    let mut v = vs.start;
    while v < vs.end {
        let n = (vs.end - v).min(P);
        let rows: [&[[f64; 8]]; P] = std::array::from_fn(|i| &w[(v + i.min(n - 1)) * blocks..][..blocks]);
        let mut t = [[0.0; 8]; P];
        for (o, &so) in outer.iter().enumerate() {
            for (t, row) in t.iter_mut().zip(&rows) {
                for m in 0..8 {
                    t[m] = A::mul_add(so, row[o][m], t[m]);
                }
            }
        }
        for (i, t) in t.iter().enumerate().take(n) {
            let a = &mut acc[(v + i) % 3];
            for m in 0..8 {
                a[m] = A::mul_add(t[m], inner3[v + i][m], a[m]);
            }
        }
        v += n;
    }
}

/// [`read_positions`] for a group of `B ≤ 4` blocks (group A: one outer
/// dimension): one position at a time with the outer values held in
/// registers, the same operations in the same order.
#[inline(always)]
fn read_positions_few<A: Arith, const B: usize>(
    w: &[[f64; 8]],
    outer: &[f64],
    inner3: &[[f64; 8]],
    vs: Range<usize>,
    acc: &mut [[f64; 8]; 3],
) {
    let s: [f64; B] = outer.try_into().unwrap();
    for v in vs {
        let row: &[[f64; 8]; B] = w[v * B..][..B].try_into().unwrap();
        let mut t = [0.0; 8];
        for (so, x) in s.iter().zip(row) {
            for m in 0..8 {
                t[m] = A::mul_add(*so, x[m], t[m]);
            }
        }
        let a = &mut acc[v % 3];
        for m in 0..8 {
            a[m] = A::mul_add(t[m], inner3[v][m], a[m]);
        }
    }
}

/// The slice positions `vs` (within `fold.v0..fold.v0 + fold.vecs`) of the
/// position-major weights `w` folded: per weight, one multiply-add per
/// update `e` in order; 2 blocks at a time (16 accumulators).
#[inline(always)]
pub fn fold_positions<A: Arith>(w: &mut [[f64; 8]], fold: &FoldSlice, vs: Range<usize>) {
    let (blocks, k) = (fold.blocks, fold.k);
    let len = 8 * fold.vecs;
    if k == 0 {
        return;
    }
    const ZEROS: [f64; 8] = [0.0; 8];
    for v in vs {
        let j = v - fold.v0;
        // Position j of each update's slice row, read in place (no copy).
        let at = |e: usize| -> &[f64; 8] { fold.row(e, len)[8 * j..8 * j + 8].try_into().unwrap() };
        let t: [&[f64; 8]; MAX_HISTORY] = std::array::from_fn(|e| if e < k { at(e) } else { &ZEROS });
        let row = &mut w[v * blocks..][..blocks];
        let (pairs, rest) = row.as_chunks_mut::<2>();
        for (x, a) in pairs.iter_mut().zip(fold.a.chunks_exact(2 * k)) {
            let (a0, a1) = a.split_at(k);
            let mut acc = *x;
            for ((t, &a0), &a1) in t[..k].iter().zip(a0).zip(a1) {
                for m in 0..8 {
                    acc[0][m] = A::mul_add(a0, t[m], acc[0][m]);
                    acc[1][m] = A::mul_add(a1, t[m], acc[1][m]);
                }
            }
            *x = acc;
        }
        if let Some(x) = rest.first_mut() {
            let a = &fold.a[(blocks - 1) * k..][..k];
            for (t, &a) in t.iter().zip(a) {
                for m in 0..8 {
                    x[m] = A::mul_add(a, t[m], x[m]);
                }
            }
        }
    }
}

/// [`super::Kernel::read_fold`] on the position-major layout: `P` positions
/// at a time, and the slice positions among them folded by `fold_positions`
/// right after they are read (their lines still in L1).
#[inline(always)]
pub fn read_fold<A: Arith, const P: usize>(
    w: &mut [f64],
    outer: &[f64],
    inner3: &[f64],
    fold: &FoldSlice,
    fold_positions: impl Fn(&mut [[f64; 8]], &FoldSlice, Range<usize>),
) -> [f64; 3] {
    let (w, _) = w.as_chunks_mut::<8>();
    let (inner3, _) = inner3.as_chunks::<8>();
    let positions = inner3.len();
    let mut acc = [[0.0; 8]; 3];
    let mut v = 0;
    while v < positions {
        let end = (v + P).min(positions);
        read_positions::<A, P>(w, outer, inner3, v..end, &mut acc);
        let vs = v.max(fold.v0)..end.min(fold.v0 + fold.vecs);
        if !vs.is_empty() {
            fold_positions(w, fold, vs);
        }
        v = end;
    }
    pattern_outputs(&acc)
}

/// [`super::Kernel::read_positions`]: the read of [`read_fold`] alone.
#[inline(always)]
pub fn read_all<A: Arith, const P: usize>(w: &[f64], outer: &[f64], inner3: &[f64]) -> [f64; 3] {
    let (w, _) = w.as_chunks::<8>();
    let (inner3, _) = inner3.as_chunks::<8>();
    let mut acc = [[0.0; 8]; 3];
    read_positions::<A, P>(w, outer, inner3, 0..inner3.len(), &mut acc);
    pattern_outputs(&acc)
}

/// [`super::Kernel::fold_slice`]: the fold of [`read_fold`] alone.
#[inline(always)]
pub fn fold_slice<A: Arith>(w: &mut [f64], fold: &FoldSlice) {
    let (w, _) = w.as_chunks_mut::<8>();
    fold_positions::<A>(w, fold, fold.v0..fold.v0 + fold.vecs);
}

/// `acc[c]` (lane `m` of a position `v ≡ c mod 3` holds column `8v + m`,
/// output `(2c + m) mod 3`) summed per output.
fn pattern_outputs(acc: &[[f64; 8]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (c, a) in acc.iter().enumerate() {
        for (m, x) in a.iter().enumerate() {
            out[(2 * c + m) % 3] += x;
        }
    }
    out
}

/// [`super::Kernel::left_hand_values`]: update by update into each block's row.
#[inline(always)]
pub fn left_hand_values(outer: &[&[f64]; MAX_HISTORY], sigma: &[f64; MAX_HISTORY], k: usize, out: &mut [f64]) {
    if k == 0 {
        return;
    }
    for (e, (o, &sigma)) in outer.iter().zip(sigma).take(k).enumerate() {
        for (x, a) in o.iter().zip(out.chunks_exact_mut(k)) {
            a[e] = x * sigma;
        }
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
