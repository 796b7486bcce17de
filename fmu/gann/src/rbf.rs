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
//! used to cost ≈ 1 µs a step and evicted weights from L1).
//!
//! That fused pass is the direct kernel, run on flat weights (`[f64]`). The
//! controller's weights are [`Weights`], which defer the rank-one updates
//! and fold them in every N steps ([`deferred`]); both implement [`Adaptive`].
//!
//! # Kernels ([`Kernel`], chosen at run time)
//! * portable (any CPU, `a·b + c`);
//! * AVX2+FMA: the portable loop compiled for those features (fused
//!   multiply-add), 24 doubles (6 ymm) per iteration;
//! * AVX-512F: explicit intrinsics, 8 doubles per vector, 48 doubles per
//!   iteration (6 accumulators), and every block's head peeled with a masked
//!   vector so that the loads and stores of `w` are 64-byte aligned (one
//!   cache line each; split lines cost ≈ 10 % of the L2 bandwidth). A
//!   vector starting at weight `e` holds outputs `(e + m) mod 3` in lane `m`,
//!   so the gain vectors and the folding of the accumulators follow `e mod 3`.
//!   Software prefetch 2 KiB ahead; one call per group. The weights are kept
//!   cache-line aligned ([`WeightBuf`]) so that this blocking, and with it the
//!   rounding of `F̂`, does not depend on the allocator.
//!
//! The updated weights are bit-identical between AVX2 and AVX-512 (both
//! `fma(g_j s_o, I_i, decay · w)`); `F̂` differs by summation order only.
//! Fused and portable results differ only by rounding (fused multiply-add).

use crate::params::NnParams;
use nalgebra::Vector3;
use std::mem::MaybeUninit;

pub mod deferred;
pub use deferred::{Update, Weights};

/// Most centres per dimension (`nn.centres` ≤ 4).
pub const MAX_CENTRES: usize = 4;
/// Input dimensions of group A = `(q, α̇)` and group B = `(q, q̇, α)`.
pub const DIMS_A: usize = 6;
pub const DIMS_B: usize = 9;
/// Dimensions in the inner Kronecker factor of each group.
const INNER_DIMS: usize = 5;
const MAX_INNER: usize = 1024; // 4^5
const MAX_OUTER: usize = 256; // 4^4

/// A weight vector whose first value starts a 64-byte cache line. The AVX-512
/// kernel splits each block at cache-line boundaries, so its summation order
/// (hence the last bits of `F̂`) would otherwise depend on where the
/// allocator happened to put the weights: with this buffer a run is
/// reproducible bit for bit in any instance. Derefs to `[f64]`.
#[derive(Clone)]
pub struct WeightBuf {
    lines: Vec<Line>,
    len: usize,
}

#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line([f64; 8]);

impl WeightBuf {
    /// `len` zeros.
    pub fn zeros(len: usize) -> WeightBuf {
        WeightBuf { lines: vec![Line([0.0; 8]); len.div_ceil(8)], len }
    }
}

impl std::ops::Deref for WeightBuf {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        // SAFETY: `lines` holds ≥ `len` initialised f64s, contiguous (repr(C) arrays of f64).
        unsafe { std::slice::from_raw_parts(self.lines.as_ptr() as *const f64, self.len) }
    }
}

impl std::ops::DerefMut for WeightBuf {
    fn deref_mut(&mut self) -> &mut [f64] {
        // SAFETY: as above, borrowed mutably through `self`.
        unsafe { std::slice::from_raw_parts_mut(self.lines.as_mut_ptr() as *mut f64, self.len) }
    }
}

impl std::fmt::Debug for WeightBuf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(&**self, f)
    }
}

/// The inner loop of the NN pass (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Portable Rust, no fused multiply-add.
    Portable,
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
    /// x86-64 with AVX-512F.
    Avx512,
}

impl Kernel {
    /// Whether this CPU can run the kernel.
    pub fn available(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            match self {
                Kernel::Portable => true,
                Kernel::Avx2Fma => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
                Kernel::Avx512 => std::is_x86_feature_detected!("avx512f"),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == Kernel::Portable
        }
    }

    /// The fastest kernel this CPU runs.
    pub fn best() -> Kernel {
        [Kernel::Avx512, Kernel::Avx2Fma].into_iter().find(|k| k.available()).unwrap_or(Kernel::Portable)
    }
}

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
/// node-major weights (`[f64]`, today's direct kernel, one read-modify-write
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

/// Kronecker product of `factors[..]` (each of length `n`), first factor
/// most significant, into the start of `out`, which need not be
/// initialised. Returns the initialised part (the same values as
/// [`kron_into`]).
#[inline(always)]
fn kron_uninit<'a>(factors: &[[f64; MAX_CENTRES]], n: usize, out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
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
fn expand3_uninit<'a>(prefix: &[f64], last: &[f64], out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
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
fn kron_into(factors: &[[f64; MAX_CENTRES]], n: usize, out: &mut [f64]) -> usize {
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

impl Rbf {
    /// The grid of docs/model.md §5.9 from the `nn.*` parameters (validated).
    pub fn new(nn: &NnParams) -> Rbf {
        let n = nn.centres;
        let q = |k: usize| Axis::new(nn.q_min[k], nn.q_max[k], n, nn.width_scale);
        let v = Axis::new(-nn.v_max, nn.v_max, n, nn.width_scale);
        Rbf {
            n,
            axes_a: [q(0), q(1), q(2), v, v, v],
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

    /// Use the portable kernel even where AVX2+FMA is available (for tests).
    pub fn set_portable_kernel(&mut self, portable: bool) {
        self.kernel = if portable { Kernel::Portable } else { Kernel::best() };
    }

    /// Choose the kernel (tests, benchmarks); `false` (and no change) if this
    /// CPU cannot run it.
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
    pub fn regressor(&self, f: &Factors, out: &mut [f64]) {
        let na = self.nodes_a();
        kron_into(&f.a, self.n, &mut out[..na]);
        kron_into(&f.b, self.n, &mut out[na..self.nodes()]);
    }

    /// Node `node` of `S` by the direct formula (24) with per-dimension widths,
    /// `exp(−Σ_d (Z_d − μ_d)²/ϑ_d²)` (reference for tests).
    pub fn regressor_direct(&self, za: &[f64; DIMS_A], zb: &[f64; DIMS_B], node: usize) -> f64 {
        let (axes, z, mut idx): (&[Axis], &[f64], usize) = if node < self.nodes_a() {
            (&self.axes_a, za, node)
        } else {
            (&self.axes_b, zb, node - self.nodes_a())
        };
        let mut sum = 0.0;
        for d in (0..axes.len()).rev() {
            let c = idx % self.n;
            idx /= self.n;
            let u = (z[d] - axes[d].centres[c]) / axes[d].width;
            sum += u * u;
        }
        (-sum).exp()
    }

    /// `F̂ = ŴᵀS` (23) without changing `Ŵ` (flat weights: today's kernel;
    /// [`Weights`]: the stored part plus the pending updates).
    pub fn output<W: Adaptive + ?Sized>(&self, f: &Factors, w: &W) -> Vector3<f64> {
        w.output(self, f)
    }

    /// Fused (23)+(34): returns `F̂ = ŴᵀS` with the weights before the update,
    /// and replaces every `w[3·node + j]` by `decay · w + gain_j · s_node`
    /// (explicit Euler of (34): `decay = 1 − hΘγ`, `gain_j = hΘ M z_j`).
    pub fn output_and_update<W: Adaptive + ?Sized>(&self, f: &Factors, w: &mut W, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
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
    fn split<'a>(
        &self,
        fs: &[[f64; MAX_CENTRES]],
        outer: &'a mut [MaybeUninit<f64>; MAX_OUTER],
        inner3: &'a mut [MaybeUninit<f64>; 3 * MAX_INNER],
    ) -> (&'a [f64], &'a [f64]) {
        let (fo, fi) = fs.split_at(fs.len() - INNER_DIMS.min(fs.len()));
        let (fi, last) = fi.split_at(fi.len() - 1);
        let mut prefix = [MaybeUninit::uninit(); MAX_OUTER];
        let prefix = kron_uninit(fi, self.n, &mut prefix);
        let last = &last[0][..self.n];
        let inner3 = if self.kernel == Kernel::Avx512 { kernel::expand3_avx512(prefix, last, inner3) } else { expand3_uninit(prefix, last, inner3) };
        (kron_uninit(fo, self.n, outer), inner3)
    }

    fn group_read(&self, fs: &[[f64; MAX_CENTRES]], w: &[f64], acc: &mut [f64; 12]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        if self.kernel == Kernel::Avx512 {
            let b = kernel::read_avx512(w, outer, inner3);
            for j in 0..3 {
                acc[j] += b[j];
            }
            return;
        }
        for (block, &so) in w.chunks_exact(inner3.len()).zip(outer) {
            let b = if self.kernel == Kernel::Avx2Fma { kernel::read_fused(block, inner3) } else { kernel::read_portable(block, inner3) };
            for l in 0..12 {
                acc[l] += so * b[l];
            }
        }
    }

    fn group_update(&self, fs: &[[f64; MAX_CENTRES]], w: &mut [f64], acc: &mut [f64; 12], decay: f64, g: [f64; 3]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        if self.kernel == Kernel::Avx512 {
            let b = kernel::update_avx512(w, outer, inner3, decay, g);
            for j in 0..3 {
                acc[j] += b[j];
            }
            return;
        }
        for (block, &so) in w.chunks_exact_mut(inner3.len()).zip(outer) {
            let gs: [f64; 12] = std::array::from_fn(|l| g[l % 3] * so);
            let b = if self.kernel == Kernel::Avx2Fma {
                kernel::update_fused(block, inner3, decay, &gs)
            } else {
                kernel::update_portable(block, inner3, decay, &gs)
            };
            for l in 0..12 {
                acc[l] += so * b[l];
            }
        }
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

/// The inner loops over one block of nodes (`3·|I|` weights against the
/// expanded inner vector), in chunks of 24 doubles (a multiple of
/// lcm(3, 4) = 12) so that lane `l` always holds output `l mod 3`.
mod kernel {
    use std::mem::MaybeUninit;

    trait Arith {
        fn mul_add(a: f64, b: f64, c: f64) -> f64;
    }
    struct Fused;
    struct Plain;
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

    pub fn read_portable(w: &[f64], inner3: &[f64]) -> [f64; 12] {
        read::<Plain>(w, inner3)
    }

    pub fn update_portable(w: &mut [f64], inner3: &[f64], decay: f64, gs: &[f64; 12]) -> [f64; 12] {
        update::<Plain>(w, inner3, decay, gs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn read_avx2(w: &[f64], inner3: &[f64]) -> [f64; 12] {
        read::<Fused>(w, inner3)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn update_avx2(w: &mut [f64], inner3: &[f64], decay: f64, gs: &[f64; 12]) -> [f64; 12] {
        update::<Fused>(w, inner3, decay, gs)
    }

    /// Only called when AVX2 and FMA were detected (`Kernel::available`).
    pub fn read_fused(w: &[f64], inner3: &[f64]) -> [f64; 12] {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: the caller selected this kernel after detecting AVX2 and FMA.
            unsafe { read_avx2(w, inner3) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            read::<Plain>(w, inner3)
        }
    }

    pub fn update_fused(w: &mut [f64], inner3: &[f64], decay: f64, gs: &[f64; 12]) -> [f64; 12] {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as above.
            unsafe { update_avx2(w, inner3, decay, gs) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            update::<Plain>(w, inner3, decay, gs)
        }
    }

    /// One whole group with AVX-512F: returns `Σ_o s_o Σ_i w[o][3i + j] I[i]`
    /// (3 outputs) and sets `w[o][3i + j] ← decay·w + (g_j s_o) I[i]`. Only
    /// called when AVX-512F was detected (`Kernel::available`).
    pub fn update_avx512(w: &mut [f64], outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3]) -> [f64; 3] {
        assert_eq!(w.len(), outer.len() * inner3.len());
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: AVX-512F detected by the caller; `w` holds `|outer|·|inner3|` values.
            unsafe { avx512::group::<true>(w.as_mut_ptr(), outer, inner3, decay, g) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            portable_group(w, outer, inner3, decay, g)
        }
    }

    /// [`super::expand3_uninit`] with AVX-512F (two masked stores per prefix
    /// value instead of 9 scalar ones). Only called when AVX-512F was detected.
    pub fn expand3_avx512<'a>(prefix: &[f64], last: &[f64], out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
        let len = 3 * last.len() * prefix.len();
        assert!(last.len() <= 5 && len <= out.len());
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: AVX-512F detected by the caller; `out` holds `len` values; they are initialised then.
            unsafe {
                avx512::expand3(prefix, last, out.as_mut_ptr() as *mut f64);
                out[..len].assume_init_ref()
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            super::expand3_uninit(prefix, last, out)
        }
    }

    /// `update_avx512` without the update.
    pub fn read_avx512(w: &[f64], outer: &[f64], inner3: &[f64]) -> [f64; 3] {
        assert_eq!(w.len(), outer.len() * inner3.len());
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as above; without UPDATE nothing is written through the pointer.
            unsafe { avx512::group::<false>(w.as_ptr() as *mut f64, outer, inner3, 1.0, [0.0; 3]) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            portable_group(&mut w.to_vec(), outer, inner3, 1.0, [0.0; 3])
        }
    }

    #[cfg(not(target_arch = "x86_64"))]
    fn portable_group(w: &mut [f64], outer: &[f64], inner3: &[f64], decay: f64, g: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (block, &so) in w.chunks_exact_mut(inner3.len()).zip(outer) {
            let b = update::<Plain>(block, inner3, decay, &std::array::from_fn(|l| g[l % 3] * so));
            for l in 0..12 {
                out[l % 3] += so * b[l];
            }
        }
        out
    }

    #[cfg(target_arch = "x86_64")]
    mod avx512 {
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
    }
}
