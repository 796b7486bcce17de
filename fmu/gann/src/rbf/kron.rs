//! Kronecker products of the per-dimension RBF factors (docs/model.md §5.9):
//! `S = f_1 ⊗ … ⊗ f_D`, first factor most significant in the node index.

use super::MAX_CENTRES;
use std::mem::MaybeUninit;

/// Kronecker product of `factors[..]` (each of length `n`), first factor
/// most significant, into the start of `out`, which need not be
/// initialised. Returns the initialised part (the same values as
/// [`kron_into`]).
#[inline(always)]
pub(super) fn kron_uninit<'a>(factors: &[[f64; MAX_CENTRES]], n: usize, out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
    #[inline(always)]
    fn go<const N: usize>(factors: &[[f64; MAX_CENTRES]], out: &mut [MaybeUninit<f64>]) -> usize {
        out[0].write(1.0);
        let mut len = 1;
        for f in factors {
            for idx in (0..len).rev() {
                // SAFETY: `out[..len]` is initialised (and `idx·N + c ≥ idx` is
                // written only after `out[idx]` was read).
                let v = unsafe { out[idx].assume_init() };
                for (o, fc) in out[idx * N..idx * N + N].iter_mut().zip(&f[..N]) {
                    o.write(v * fc);
                }
            }
            len *= N;
        }
        len
    }
    let len = match n {
        2 => go::<2>(factors, out),
        3 => go::<3>(factors, out),
        _ => go::<4>(factors, out),
    };
    // SAFETY: `go` initialised `out[..len]`.
    unsafe { out[..len].assume_init_ref() }
}

/// `(prefix ⊗ last) ⊗ [1, 1, 1]` into the start of `out` (uninitialised):
/// `out[3(n·i + c) + j] = prefix[i]·last[c]`, the expanded inner vector in
/// the node-major weight layout (the same products as [`kron_into`]). One
/// pass of `N = 3n`-wide pattern multiplies (vectorised), instead of the
/// in-place recursion, which costs ≈ 1000 cycles per group for `3·3⁵`.
#[inline(always)]
pub(super) fn expand3_uninit<'a>(prefix: &[f64], last: &[f64], out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
    #[inline(always)]
    fn go<const N: usize>(prefix: &[f64], last: &[f64], out: &mut [MaybeUninit<f64>]) {
        let pattern: [f64; N] = std::array::from_fn(|k| last[k / 3]);
        for (chunk, &v) in out.chunks_exact_mut(N).zip(prefix) {
            for (o, p) in chunk.iter_mut().zip(&pattern) {
                o.write(v * p);
            }
        }
    }
    let len = 3 * last.len() * prefix.len();
    match last.len() {
        2 => go::<6>(prefix, last, &mut out[..len]),
        3 => go::<9>(prefix, last, &mut out[..len]),
        4 => go::<12>(prefix, last, &mut out[..len]),
        n => {
            for (i, &v) in prefix.iter().enumerate() {
                for k in 0..3 * n {
                    out[3 * n * i + k].write(v * last[k / 3]);
                }
            }
        }
    }
    // SAFETY: every branch initialised `out[..len]`.
    unsafe { out[..len].assume_init_ref() }
}

/// Kronecker product of `factors[..]` (each of length `n`) into `out`,
/// first factor most significant. Returns its length `n^len`.
#[cfg(feature = "testing")]
pub(super) fn kron_into(factors: &[[f64; MAX_CENTRES]], n: usize, out: &mut [f64]) -> usize {
    out[0] = 1.0;
    let mut len = 1;
    for f in factors {
        for idx in (0..len).rev() {
            let v = out[idx];
            for c in 0..n {
                out[idx * n + c] = v * f[c];
            }
        }
        len *= n;
    }
    len
}
