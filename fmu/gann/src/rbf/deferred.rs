//! The adaptation (34) with its rank-one updates deferred (docs/performance.md
//! "Deferred weight updates").
//!
//! One explicit-Euler step of (34) is `Ŵ ← d Ŵ + S gᵀ` (`d = 1 − hΘγ`,
//! `g = hΘ M z`): a uniform decay plus a rank-one update. [`Weights`] keeps
//! `Ŵ = D·W₀ + Σ_k S_k c_kᵀ`: stored weights `W₀`, a scalar `D` and up to
//! `capacity` pending updates, each the per-dimension RBF factors of its `S_k`
//! and a coefficient `c_k ∈ R³`. A step
//! * reads `W₀` once: `F̂ = ŴᵀS = D (W₀ᵀS) + Σ_k c_k (S_kᵀS)`, where
//!   `S_kᵀS = Π_{d∈A} f_{k,d}·f_d + Π_{d∈B} f_{k,d}·f_d` (a Kronecker
//!   product's inner product is the product of the per-dimension ones);
//! * then `D ← dD`, `c_k ← d c_k`, and appends `(S, g)` unless `g = 0`
//!   (`M = 0`);
//! * when `capacity` updates are pending, folds them into `W₀` in one
//!   read-modify-write pass: per group `S_k = O_k ⊗ I_k`, so the block of
//!   outer entry `o` gains `Σ_k O_k[o] (I_k ⊗ c_k)`, a matrix product
//!   `(|O| × K)·(K × 3|I|)` ([`fold_group`]).
//!
//! The result equals the direct update up to rounding. Capacity 0 runs the
//! direct kernel (one read-modify-write pass per step).

use super::kernel::{fold_stride, History, Kernel};
use super::kron::kron_into;
use super::{pow, Adaptive, Factors, Rbf, WeightBuf, DIMS_A, DIMS_B, INNER_DIMS, MAX_CENTRES};
use nalgebra::Vector3;

/// Most pending updates a [`Weights`] can hold.
pub const MAX_HISTORY: usize = 32;
/// Pending updates folded together by default (chosen by measurement:
/// docs/performance.md).
pub const HISTORY: usize = 16;
/// Fold also when the scalar decay `D` falls below this (long spells with
/// `M = 0` append nothing), so that `D` never underflows.
const MIN_SCALE: f64 = 1e-100;
const DIMS: usize = DIMS_A + DIMS_B;

/// One pending rank-one update `S cᵀ`: the factors of `S` (24) and `c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Update {
    pub factors: Factors,
    pub coef: Vector3<f64>,
}

/// One arm's weights `Ŵ = D·W₀ + Σ_k S_k c_kᵀ` (see the module
/// documentation). Allocated once; a step does not allocate.
#[derive(Clone)]
pub struct Weights {
    stored: WeightBuf,
    scale: f64,
    len: usize,
    capacity: usize,
    /// Factors of the pending `S_k`, `[dimension (A then B)][centre][k]`
    /// (the inner products run over `k` in vector lanes).
    factors: Box<History>,
    /// `[j][k]`: `c_kj`.
    coef: [[f64; MAX_HISTORY]; 3],
    /// The fold's operands: the right-hand matrix (cache-line aligned, at
    /// the start), the left-hand matrix.
    scratch: WeightBuf,
}

impl std::fmt::Debug for Weights {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Weights")
            .field("len", &self.stored.len())
            .field("scale", &self.scale)
            .field("pending", &self.len)
            .field("capacity", &self.capacity)
            .finish()
    }
}

impl Weights {
    /// `Ŵ = 0` on `rbf`'s grid, [`HISTORY`] pending updates at most.
    pub fn zeros(rbf: &Rbf) -> Weights {
        let n = rbf.centres();
        let l = 3 * pow(n, INNER_DIMS);
        let scratch = fold_stride(l) * MAX_HISTORY + pow(n, DIMS_B - INNER_DIMS) * MAX_HISTORY;
        Weights {
            stored: WeightBuf::zeros(rbf.weight_len()),
            scale: 1.0,
            len: 0,
            capacity: HISTORY,
            factors: Box::new([[[0.0; MAX_HISTORY]; MAX_CENTRES]; DIMS]),
            coef: [[0.0; MAX_HISTORY]; 3],
            scratch: WeightBuf::zeros(scratch),
        }
    }

    /// Pending updates folded together (0: the direct kernel, every step).
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Fold what is pending, then fold every `capacity` updates (≤ [`MAX_HISTORY`]).
    pub fn set_capacity(&mut self, rbf: &Rbf, capacity: usize) {
        assert!(capacity <= MAX_HISTORY, "at most {MAX_HISTORY} pending updates");
        self.fold(rbf);
        self.capacity = capacity;
    }

    /// The stored part `W₀` (flat node-major, cache-line aligned).
    pub fn stored(&self) -> &[f64] {
        &self.stored
    }

    /// The scalar decay `D`.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The pending updates, oldest first.
    pub fn pending(&self) -> impl Iterator<Item = Update> + '_ {
        (0..self.len).map(|k| {
            let f = |d: usize| std::array::from_fn(|c| self.factors[d][c][k]);
            Update {
                factors: Factors { a: std::array::from_fn(f), b: std::array::from_fn(|d| f(DIMS_A + d)) },
                coef: Vector3::new(self.coef[0][k], self.coef[1][k], self.coef[2][k]),
            }
        })
    }

    /// `Ŵ = w` exactly (nothing pending).
    pub fn set(&mut self, w: &[f64]) {
        self.stored.copy_from_slice(w);
        self.scale = 1.0;
        self.len = 0;
    }

    /// `Ŵ = scale·stored + Σ pending` (a state saved from [`Weights::stored`],
    /// [`Weights::scale`] and [`Weights::pending`]; at most [`MAX_HISTORY`]
    /// updates, lengths validated by the caller).
    pub fn load(&mut self, stored: &[f64], scale: f64, pending: &[Update]) {
        assert!(pending.len() <= MAX_HISTORY);
        self.set(stored);
        self.scale = scale;
        for u in pending {
            self.push(&u.factors, &u.coef);
        }
    }

    /// The exact weights `Ŵ` (flat node-major; allocates).
    pub fn folded(&self, rbf: &Rbf) -> Vec<f64> {
        let mut w = self.clone();
        w.fold(rbf);
        w.stored.to_vec()
    }

    fn push(&mut self, f: &Factors, coef: &Vector3<f64>) {
        let k = self.len;
        for d in 0..DIMS {
            let fd = if d < DIMS_A { &f.a[d] } else { &f.b[d - DIMS_A] };
            for c in 0..MAX_CENTRES {
                self.factors[d][c][k] = fd[c];
            }
        }
        for j in 0..3 {
            self.coef[j][k] = coef[j];
        }
        self.len += 1;
    }

    /// `Σ_k c_k (S_kᵀS)` over the pending updates.
    fn pending_output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64> {
        if self.len == 0 {
            return Vector3::zeros();
        }
        let (hist, n, len) = (&*self.factors, rbf.centres(), self.len);
        let k = rbf.kernel().pending_products(hist, f, n, len);
        let mut out = Vector3::zeros();
        for (e, ke) in k[..self.len].iter().enumerate() {
            for j in 0..3 {
                out[j] += self.coef[j][e] * ke;
            }
        }
        out
    }

    /// `Ŵ ← D·W₀ + Σ_k S_k c_kᵀ` into `W₀`; then `D = 1`, nothing pending.
    pub fn fold(&mut self, rbf: &Rbf) {
        if self.len == 0 && self.scale == 1.0 {
            return;
        }
        let n = rbf.centres();
        let split = 3 * rbf.nodes_a();
        let (wa, wb) = self.stored.split_at_mut(split);
        for (w, dims) in [(wa, 0..DIMS_A), (wb, DIMS_A..DIMS)] {
            fold_group(rbf.kernel(), w, n, &self.factors[dims], &self.coef, self.len, self.scale, &mut self.scratch);
        }
        self.scale = 1.0;
        self.len = 0;
    }
}

impl Adaptive for Weights {
    fn output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64> {
        self.scale * rbf.output_direct(f, &self.stored) + self.pending_output(rbf, f)
    }

    /// Reads `W₀` once; every `capacity`-th update (or when `D` gets tiny)
    /// also rewrites it. Capacity 0: the direct kernel.
    fn output_and_update(&mut self, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
        if self.capacity == 0 && self.len == 0 && self.scale == 1.0 {
            return rbf.output_and_update_direct(f, &mut self.stored, decay, gain);
        }
        let f_hat = self.output(rbf, f);
        self.scale *= decay;
        for c in &mut self.coef {
            for x in &mut c[..self.len] {
                *x *= decay;
            }
        }
        if *gain != Vector3::zeros() {
            if self.len == MAX_HISTORY {
                self.fold(rbf);
            }
            self.push(f, gain);
        }
        if self.len >= self.capacity || self.scale < MIN_SCALE {
            self.fold(rbf);
        }
        f_hat
    }
}

/// Fold `k` pending updates into one group's weights `w` (`|O|` blocks of
/// `l = 3|I|` weights, group dimensions `dims`): `w ← scale·w + A·B` with
/// `A[o][e] = O_e[o]` (`|O| × k`, row-major) and `B[e][3i + j] = I_e[i] c_ej`
/// (`k` rows of stride [`fold_stride`]`(l)`), by [`Kernel::fold_rows`].
#[allow(clippy::too_many_arguments)]
fn fold_group(
    kernel: Kernel,
    w: &mut [f64],
    n: usize,
    dims: &[[[f64; MAX_HISTORY]; MAX_CENTRES]],
    coef: &[[f64; MAX_HISTORY]; 3],
    k: usize,
    scale: f64,
    scratch: &mut [f64],
) {
    let outer_dims = dims.len() - INNER_DIMS;
    let rows = pow(n, outer_dims);
    let l = 3 * pow(n, INNER_DIMS);
    let lb = fold_stride(l);
    let (b, a) = scratch.split_at_mut(lb * MAX_HISTORY);
    let mut fs = [[0.0; MAX_CENTRES]; DIMS_B];
    let mut outer = [0.0; 256];
    let mut prefix = [0.0; 256];
    for e in 0..k {
        for (d, f) in dims.iter().enumerate() {
            fs[d] = std::array::from_fn(|c| f[c][e]);
        }
        kron_into(&fs[..outer_dims], n, &mut outer);
        for o in 0..rows {
            a[o * k + e] = outer[o];
        }
        // I_e ⊗ c_e = prefix ⊗ (last ⊗ c_e): the inner Kronecker factor
        // without its last dimension, times a pattern of 3n values.
        let last = dims.len() - 1;
        kron_into(&fs[outer_dims..last], n, &mut prefix);
        let c = [coef[0][e], coef[1][e], coef[2][e]];
        let row = &mut b[e * lb..e * lb + l];
        match n {
            2 => expand::<6>(&prefix[..pow(n, INNER_DIMS - 1)], &fs[last], c, row),
            3 => expand::<9>(&prefix[..pow(n, INNER_DIMS - 1)], &fs[last], c, row),
            _ => expand::<12>(&prefix[..pow(n, INNER_DIMS - 1)], &fs[last], c, row),
        }
    }
    kernel.fold_rows(w, l, scale, &a[..rows * k], k, &b[..k * lb]);
}

/// `row[N·i + 3c + j] = prefix[i]·last[c]·coef[j]` (`N = 3n`).
#[inline(always)]
fn expand<const N: usize>(prefix: &[f64], last: &[f64; MAX_CENTRES], coef: [f64; 3], row: &mut [f64]) {
    let pattern: [f64; N] = std::array::from_fn(|m| last[m / 3] * coef[m % 3]);
    for (chunk, &v) in row.chunks_exact_mut(N).zip(prefix) {
        for (o, p) in chunk.iter_mut().zip(&pattern) {
            *o = v * p;
        }
    }
}
