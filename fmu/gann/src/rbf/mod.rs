//! Gaussian RBF network (23)-(24) with the two input groups of the paper's
//! experiment (docs/model.md §5.9): group A = `(q, α̇)` ∈ R⁶ and group B = `(q, q̇, α)` ∈ R⁹,
//! `n` centres per dimension on a tensor grid (`n⁶ + n⁹` nodes; 20412 for n = 3).
//!
//! # Regressor as a Kronecker product
//! With per-dimension widths, `s(Z) = exp(−Σ_d (Z_d − μ_d)²/ϑ_d²) = Π_d f_d[c_d]`,
//! `f_d[c] = exp(−(Z_d − μ_{d,c})²/ϑ_d²)`, so a group's regressor is
//! `S = f_1 ⊗ f_2 ⊗ … ⊗ f_D` (dimension 1 most significant in the node index:
//! `node = Σ_d c_d n^{D−d}`). `S = [S_A; S_B]` (group A first). Only `n` exps
//! per dimension are needed (45 per arm for n = 3).
//!
//! # Weights and the fused pass
//! `Ŵ` is stored node-major, flat: `w[3·node + j]` is output `j` of `node`.
//! The network output `F̂ = ŴᵀS` (23) and the explicit-Euler step of (34),
//! `w ← (1 − hΘγ) w + hΘ M z_j s`, run in ONE pass over memory: read `w`,
//! accumulate `F̂` with the old `w`, write the new `w`. `S` is never stored: a
//! group's `S = O ⊗ I` (outer = first `D − 5` dimensions, inner = last 5), and
//! for each outer entry `o` the block of `|I|` nodes is processed against the
//! inner vector (in L1). `S` (outer and inner vectors) is built in stack
//! buffers that are never zero-filled (a 24 KiB memset per group and arm
//! would cost ≈ 1 µs a step and evict weights from L1).
//!
//! That fused pass is the direct kernel, run on flat weights (`[f64]`). The
//! controller's weights are [`Weights`], which defer the rank-one updates
//! and fold one slice of the weights per step, in a position-major layout
//! ([`deferred`]), or run the direct kernel on flat weights as the tests'
//! reference ([`UpdateScheme`]); both implement [`Adaptive`].
//!
//! # Layout of this module
//! * here: the grid ([`Axis`], [`Rbf`]), the per-dimension factors
//!   ([`Factors`]), the inputs of both groups, and the network pass over flat
//!   weights;
//! * `buffer`: the cache-line-aligned weight buffer ([`WeightBuf`]; the
//!   AVX-512 kernel's blocking, hence the rounding of `F̂`, follows the cache
//!   lines, so a run does not depend on the allocator);
//! * `kron`: Kronecker products of the factors;
//! * `kernel`: the inner loops (portable, AVX2+FMA, AVX-512F) and the one
//!   place where the loop for this CPU is chosen ([`Kernel`]);
//! * [`deferred`]: the adaptation's rank-one updates deferred ([`Weights`]).
//!
//! The updated weights are bit-identical between AVX2 and AVX-512 (both
//! `fma(g_j s_o, I_i, decay · w)`); `F̂` differs by summation order only.
//! The portable kernel runs the AVX2 kernel's loops in the same order; on
//! x86-64 it multiplies, then adds, so its results differ from AVX2's by
//! rounding; on aarch64 it fuses its multiply-adds like AVX2 does.

use crate::params::NnParams;
use nalgebra::Vector3;
use std::mem::MaybeUninit;

mod buffer;
pub mod deferred;
mod kernel;
mod kron;

pub use buffer::WeightBuf;
pub use deferred::{Update, UpdateScheme, Weights};
pub use kernel::Kernel;
#[cfg(feature = "testing")]
use kron::kron_into;
use kron::kron_uninit;

/// Most centres per dimension (`nn.centres` ≤ 4).
pub const MAX_CENTRES: usize = 4;
/// Most pending updates a [`Weights`] can hold (and most slices).
pub const MAX_HISTORY: usize = 32;
/// Input dimensions of group A = `(q, α̇)` and group B = `(q, q̇, α)`.
pub const DIMS_A: usize = 6;
pub const DIMS_B: usize = 9;
/// Dimensions in the inner Kronecker factor of each group.
const INNER_DIMS: usize = 5;
const MAX_INNER: usize = 1024; // 4^5
const MAX_OUTER: usize = 256; // 4^4

/// One input dimension of the grid: `n` centres evenly spaced over `[lo, hi]`
/// (both ends included), Gaussian width `ϑ` = spacing × `width_scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub centres: [f64; MAX_CENTRES],
    pub width: f64,
    inv_width: f64,
}

impl Axis {
    pub fn new(lo: f64, hi: f64, n: usize, width_scale: f64) -> Axis {
        let spacing = (hi - lo) / (n - 1) as f64;
        let mut centres = [0.0; MAX_CENTRES];
        for (c, m) in centres.iter_mut().enumerate().take(n) {
            *m = lo + c as f64 * spacing;
        }
        let width = spacing * width_scale;
        Axis { lo, hi, centres, width, inv_width: 1.0 / width }
    }

    /// Middle of the range (centre of the switching function (31)).
    pub fn middle(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    pub fn half_width(&self) -> f64 {
        0.5 * (self.hi - self.lo)
    }

    /// Per-dimension factor `f[c] = exp(−((z − μ_c)/ϑ)²)`, `c < n`.
    #[inline]
    fn factor(&self, z: f64, n: usize) -> [f64; MAX_CENTRES] {
        let mut f = [0.0; MAX_CENTRES];
        for c in 0..n {
            let u = (z - self.centres[c]) * self.inv_width;
            f[c] = (-u * u).exp();
        }
        f
    }
}

/// Per-dimension factor vectors of both groups at one `Z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factors {
    pub a: [[f64; MAX_CENTRES]; DIMS_A],
    pub b: [[f64; MAX_CENTRES]; DIMS_B],
}

/// A weight matrix `Ŵ ∈ R^{l×3}` the network pass can read and adapt: flat
/// node-major weights (`[f64]`, the direct kernel, one read-modify-write
/// pass per step) or [`Weights`] (the adaptation's rank-one updates
/// deferred, see [`deferred`]).
pub trait Adaptive {
    /// `F̂ = ŴᵀS` (23).
    fn output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64>;
    /// `F̂` with the weights before the step, then `Ŵ ← decay·Ŵ + S gainᵀ` (34).
    fn output_and_update(&mut self, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64>;
}

impl Adaptive for [f64] {
    fn output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64> {
        rbf.output_direct(f, self)
    }

    fn output_and_update(&mut self, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
        rbf.output_and_update_direct(f, self, decay, gain)
    }
}

/// A cache-line-aligned buffer for an inner vector padded to whole vectors
/// ([`Rbf::split_padded`]).
#[repr(C, align(64))]
pub(crate) struct InnerBuf([MaybeUninit<f64>; 3 * MAX_INNER + 8]);

impl InnerBuf {
    pub(crate) fn uninit() -> InnerBuf {
        InnerBuf([MaybeUninit::uninit(); 3 * MAX_INNER + 8])
    }
}

/// The grid of one arm's network (both arms use the same grid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rbf {
    n: usize,
    /// Group A axes: `q_1..3`, `α̇_1..3`.
    pub axes_a: [Axis; DIMS_A],
    /// Group B axes: `q_1..3`, `q̇_1..3`, `α_1..3`.
    pub axes_b: [Axis; DIMS_B],
    kernel: Kernel,
}

/// Group A input `(q, α̇)`.
pub fn input_a(q: &Vector3<f64>, alpha_dot: &Vector3<f64>) -> [f64; DIMS_A] {
    [q[0], q[1], q[2], alpha_dot[0], alpha_dot[1], alpha_dot[2]]
}

/// Group B input `(q, q̇, α)`.
pub fn input_b(q: &Vector3<f64>, qd: &Vector3<f64>, alpha: &Vector3<f64>) -> [f64; DIMS_B] {
    [q[0], q[1], q[2], qd[0], qd[1], qd[2], alpha[0], alpha[1], alpha[2]]
}

/// `n^d`.
fn pow(n: usize, d: usize) -> usize {
    n.pow(d as u32)
}

impl Rbf {
    /// The grid of docs/model.md §5.9 from the `nn.*` parameters (validated),
    /// with the `α̇` inputs of group A spanning `[−alpha_dot_max, alpha_dot_max]`
    /// ([`Params::alpha_dot_max`](crate::Params::alpha_dot_max)).
    pub fn new(nn: &NnParams, alpha_dot_max: f64) -> Rbf {
        let n = nn.centres;
        let q = |k: usize| Axis::new(nn.q_min[k], nn.q_max[k], n, nn.width_scale);
        let v = Axis::new(-nn.v_max, nn.v_max, n, nn.width_scale);
        let a = Axis::new(-alpha_dot_max, alpha_dot_max, n, nn.width_scale);
        Rbf {
            n,
            axes_a: [q(0), q(1), q(2), a, a, a],
            axes_b: [q(0), q(1), q(2), v, v, v, v, v, v],
            kernel: Kernel::best(),
        }
    }

    /// Centres per dimension.
    pub fn centres(&self) -> usize {
        self.n
    }

    pub fn nodes_a(&self) -> usize {
        pow(self.n, DIMS_A)
    }

    pub fn nodes_b(&self) -> usize {
        pow(self.n, DIMS_B)
    }

    /// `l = n⁶ + n⁹` nodes.
    pub fn nodes(&self) -> usize {
        self.nodes_a() + self.nodes_b()
    }

    /// Length of a flat weight matrix `Ŵ ∈ R^{l×3}`.
    pub fn weight_len(&self) -> usize {
        3 * self.nodes()
    }

    /// Choose the kernel (tests, benchmarks; the only override of
    /// [`Kernel::best`]); `false` (and no change) if this CPU cannot run it.
    #[cfg(feature = "testing")]
    pub fn set_kernel(&mut self, kernel: Kernel) -> bool {
        let ok = kernel.available();
        if ok {
            self.kernel = kernel;
        }
        ok
    }

    /// The kernel in use (by default [`Kernel::best`]).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// The per-dimension factors of (24) (`6n + 9n` exps).
    pub fn factors(&self, za: &[f64; DIMS_A], zb: &[f64; DIMS_B]) -> Factors {
        Factors {
            a: std::array::from_fn(|d| self.axes_a[d].factor(za[d], self.n)),
            b: std::array::from_fn(|d| self.axes_b[d].factor(zb[d], self.n)),
        }
    }

    /// The full regressor `S ∈ R^l` by Kronecker products, into `out[..l]`
    /// (not used by the controller's step, which never stores `S`).
    #[cfg(feature = "testing")]
    pub fn regressor(&self, f: &Factors, out: &mut [f64]) {
        let na = self.nodes_a();
        kron_into(&f.a, self.n, &mut out[..na]);
        kron_into(&f.b, self.n, &mut out[na..self.nodes()]);
    }

    /// Node `node` of `S` by the direct formula (24) with per-dimension widths,
    /// `exp(−Σ_d (Z_d − μ_d)²/ϑ_d²)` (reference for tests).
    #[cfg(feature = "testing")]
    pub fn regressor_direct(&self, za: &[f64; DIMS_A], zb: &[f64; DIMS_B], node: usize) -> f64 {
        let (axes, z, mut idx): (&[Axis], &[f64], usize) =
            if node < self.nodes_a() { (&self.axes_a, za, node) } else { (&self.axes_b, zb, node - self.nodes_a()) };
        let mut sum = 0.0;
        for d in (0..axes.len()).rev() {
            let c = idx % self.n;
            idx /= self.n;
            let u = (z[d] - axes[d].centres[c]) / axes[d].width;
            sum += u * u;
        }
        (-sum).exp()
    }

    /// `F̂ = ŴᵀS` (23) without changing `Ŵ` (flat weights: the direct kernel;
    /// [`Weights`]: the stored part plus the pending updates).
    pub fn output<W: Adaptive + ?Sized>(&self, f: &Factors, w: &W) -> Vector3<f64> {
        w.output(self, f)
    }

    /// Fused (23)+(34): returns `F̂ = ŴᵀS` with the weights before the update,
    /// and replaces every `w[3·node + j]` by `decay · w + gain_j · s_node`
    /// (explicit Euler of (34): `decay = 1 − hΘγ`, `gain_j = hΘ M z_j`).
    pub fn output_and_update<W: Adaptive + ?Sized>(
        &self,
        f: &Factors,
        w: &mut W,
        decay: f64,
        gain: &Vector3<f64>,
    ) -> Vector3<f64> {
        w.output_and_update(self, f, decay, gain)
    }

    /// `F̂ = ŴᵀS` over flat weights, one read pass.
    fn output_direct(&self, f: &Factors, w: &[f64]) -> Vector3<f64> {
        assert_eq!(w.len(), self.weight_len());
        let (wa, wb) = w.split_at(3 * self.nodes_a());
        let mut acc = [0.0; 12];
        self.group_read(&f.a, wa, &mut acc);
        self.group_read(&f.b, wb, &mut acc);
        fold(&acc)
    }

    /// [`Rbf::output_and_update`] over flat weights: one read-modify-write pass.
    fn output_and_update_direct(&self, f: &Factors, w: &mut [f64], decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
        assert_eq!(w.len(), self.weight_len());
        let (wa, wb) = w.split_at_mut(3 * self.nodes_a());
        let mut acc = [0.0; 12];
        let g = [gain[0], gain[1], gain[2]];
        self.group_update(&f.a, wa, &mut acc, decay, g);
        self.group_update(&f.b, wb, &mut acc, decay, g);
        fold(&acc)
    }

    /// `‖S‖² = Π_d ‖f_d‖²` of each group (a Kronecker product's norm), summed.
    pub fn regressor_norm_sq(&self, f: &Factors) -> f64 {
        let norm = |fs: &[[f64; MAX_CENTRES]]| -> f64 {
            fs.iter().map(|fd| fd[..self.n].iter().map(|x| x * x).sum::<f64>()).product()
        };
        norm(&f.a) + norm(&f.b)
    }

    /// Outer and expanded inner vectors of one group: `S = O ⊗ I`, and
    /// `inner3[3i + j] = I[i]` matches the node-major weight layout.
    #[inline(always)]
    fn split<'o, 'i>(
        &self,
        fs: &[[f64; MAX_CENTRES]],
        outer: &'o mut [MaybeUninit<f64>; MAX_OUTER],
        inner3: &'i mut [MaybeUninit<f64>],
    ) -> (&'o [f64], &'i [f64]) {
        let (fo, fi) = fs.split_at(fs.len() - INNER_DIMS.min(fs.len()));
        let (fi, last) = fi.split_at(fi.len() - 1);
        let mut prefix = [MaybeUninit::uninit(); MAX_OUTER];
        let prefix = kron_uninit(fi, self.n, &mut prefix);
        let last = &last[0][..self.n];
        let inner3 = self.kernel.expand3(prefix, last, inner3);
        (kron_uninit(fo, self.n, outer), inner3)
    }

    /// [`Rbf::split`] with the inner vector zero-padded to `stride` values
    /// and starting a cache line (the layout of [`Weights`]).
    #[inline(always)]
    pub(crate) fn split_padded<'o, 'i>(
        &self,
        fs: &[[f64; MAX_CENTRES]],
        outer: &'o mut [MaybeUninit<f64>; MAX_OUTER],
        inner: &'i mut InnerBuf,
        stride: usize,
    ) -> (&'o [f64], &'i [f64]) {
        let (outer, len) = {
            let (outer, inner3) = self.split(fs, outer, &mut inner.0);
            (outer, inner3.len())
        };
        assert!(len <= stride && stride <= inner.0.len());
        for x in &mut inner.0[len..stride] {
            x.write(0.0);
        }
        // SAFETY: `split` initialised `[..len]`, the loop `[len..stride]`.
        let inner3 = unsafe { inner.0[..stride].assume_init_ref() };
        (outer, inner3)
    }

    fn group_read(&self, fs: &[[f64; MAX_CENTRES]], w: &[f64], acc: &mut [f64; 12]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        self.kernel.read_group(w, outer, inner3, acc);
    }

    fn group_update(&self, fs: &[[f64; MAX_CENTRES]], w: &mut [f64], acc: &mut [f64; 12], decay: f64, g: [f64; 3]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        self.kernel.update_group(w, outer, inner3, decay, g, acc);
    }
}

/// Sum the 12 interleaved accumulator lanes into the 3 outputs (lane `l`
/// holds output `l mod 3`).
fn fold(acc: &[f64; 12]) -> Vector3<f64> {
    let mut f = Vector3::zeros();
    for (l, a) in acc.iter().enumerate() {
        f[l % 3] += a;
    }
    f
}
