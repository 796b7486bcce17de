//! Gaussian RBF network (23)-(24) with the two input groups of the paper's
//! experiment (SPEC 5.9): group A = `(q, α̇)` ∈ R⁶ and group B = `(q, q̇, α)` ∈ R⁹,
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
//!
//! The updated weights are bit-identical between AVX2 and AVX-512 (both
//! `fma(g_j s_o, I_i, decay · w)`); `F̂` differs by summation order only.
//! Fused and portable results differ only by rounding (fused multiply-add).

use crate::params::NnParams;
use nalgebra::Vector3;
use std::mem::MaybeUninit;

/// Most centres per dimension (`nn.centres` ≤ 4).
pub const MAX_CENTRES: usize = 4;
/// Input dimensions of group A = `(q, α̇)` and group B = `(q, q̇, α)`.
pub const DIMS_A: usize = 6;
pub const DIMS_B: usize = 9;
/// Dimensions in the inner Kronecker factor of each group.
const INNER_DIMS: usize = 5;
const MAX_INNER: usize = 1024; // 4^5
const MAX_OUTER: usize = 256; // 4^4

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
/// most significant, then (if `times3`) of `[1, 1, 1]` (which repeats every
/// entry 3 times: the node-major weight layout), into the start of `out`,
/// which need not be initialised. Returns the initialised part.
fn kron_uninit<'a>(factors: &[[f64; MAX_CENTRES]], n: usize, times3: bool, out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
    fn times(out: &mut [MaybeUninit<f64>], len: usize, f: &[f64]) -> usize {
        for idx in (0..len).rev() {
            // SAFETY: `out[..len]` is initialised (and `idx·|f| + c ≥ idx` is
            // written only after `out[idx]` was read).
            let v = unsafe { out[idx].assume_init() };
            for (c, fc) in f.iter().enumerate() {
                out[idx * f.len() + c].write(v * fc);
            }
        }
        len * f.len()
    }
    out[0].write(1.0);
    let mut len = 1;
    for f in factors {
        len = times(out, len, &f[..n]);
    }
    if times3 {
        len = times(out, len, &[1.0; 3]);
    }
    // SAFETY: `times` initialised `out[..len]`.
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
    /// The grid of SPEC 5.9 from the `nn.*` parameters (validated).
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

    /// `F̂ = ŴᵀS` (23) without changing `Ŵ`.
    pub fn output(&self, f: &Factors, w: &[f64]) -> Vector3<f64> {
        assert_eq!(w.len(), self.weight_len());
        let (wa, wb) = w.split_at(3 * self.nodes_a());
        let mut acc = [0.0; 12];
        self.group_read(&f.a, wa, &mut acc);
        self.group_read(&f.b, wb, &mut acc);
        fold(&acc)
    }

    /// Fused (23)+(34): returns `F̂ = ŴᵀS` with the weights before the update,
    /// and replaces every `w[3·node + j]` by `decay · w + gain_j · s_node`
    /// (explicit Euler of (34): `decay = 1 − hΘγ`, `gain_j = hΘ M z_j`).
    pub fn output_and_update(&self, f: &Factors, w: &mut [f64], decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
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
    fn split<'a>(
        &self,
        fs: &[[f64; MAX_CENTRES]],
        outer: &'a mut [MaybeUninit<f64>; MAX_OUTER],
        inner3: &'a mut [MaybeUninit<f64>; 3 * MAX_INNER],
    ) -> (&'a [f64], &'a [f64]) {
        let k = INNER_DIMS.min(fs.len());
        (kron_uninit(&fs[..fs.len() - k], self.n, false, outer), kron_uninit(&fs[fs.len() - k..], self.n, true, inner3))
    }

    fn group_read(&self, fs: &[[f64; MAX_CENTRES]], w: &[f64], acc: &mut [f64; 12]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        for (block, &so) in w.chunks_exact(inner3.len()).zip(outer) {
            match self.kernel {
                Kernel::Avx512 => {
                    let b = kernel::read_avx512(block, inner3);
                    for j in 0..3 {
                        acc[j] += so * b[j];
                    }
                }
                k => {
                    let b = if k == Kernel::Avx2Fma { kernel::read_fused(block, inner3) } else { kernel::read_portable(block, inner3) };
                    for l in 0..12 {
                        acc[l] += so * b[l];
                    }
                }
            }
        }
    }

    fn group_update(&self, fs: &[[f64; MAX_CENTRES]], w: &mut [f64], acc: &mut [f64; 12], decay: f64, g: [f64; 3]) {
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner3_buf = [MaybeUninit::uninit(); 3 * MAX_INNER];
        let (outer, inner3) = self.split(fs, &mut outer_buf, &mut inner3_buf);
        for (block, &so) in w.chunks_exact_mut(inner3.len()).zip(outer) {
            let gs: [f64; 12] = std::array::from_fn(|l| g[l % 3] * so);
            match self.kernel {
                Kernel::Avx512 => {
                    let b = kernel::update_avx512(block, inner3, decay, [gs[0], gs[1], gs[2]]);
                    for j in 0..3 {
                        acc[j] += so * b[j];
                    }
                }
                k => {
                    let b = if k == Kernel::Avx2Fma {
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

    /// `Σ_i w[3i + j] I[i]` (3 outputs) and, with `UPDATE`,
    /// `w ← decay·w + gs_j I[i]`, with AVX-512F. Only called when AVX-512F
    /// was detected (`Kernel::available`).
    pub fn update_avx512(w: &mut [f64], inner3: &[f64], decay: f64, gs: [f64; 3]) -> [f64; 3] {
        assert_eq!(w.len(), inner3.len());
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: AVX-512F detected by the caller; `w` and `inner3` hold `w.len()` values.
            unsafe { avx512::pass::<true>(w.as_mut_ptr(), inner3.as_ptr(), w.len(), decay, gs) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let b = update::<Plain>(w, inner3, decay, &std::array::from_fn(|l| gs[l % 3]));
            std::array::from_fn(|j| (0..4).map(|k| b[3 * k + j]).sum())
        }
    }

    pub fn read_avx512(w: &[f64], inner3: &[f64]) -> [f64; 3] {
        assert_eq!(w.len(), inner3.len());
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as above; without UPDATE nothing is written through the pointer.
            unsafe { avx512::pass::<false>(w.as_ptr() as *mut f64, inner3.as_ptr(), w.len(), 1.0, [0.0; 3]) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let b = read::<Plain>(w, inner3);
            std::array::from_fn(|j| (0..4).map(|k| b[3 * k + j]).sum())
        }
    }

    #[cfg(target_arch = "x86_64")]
    mod avx512 {
        use std::arch::x86_64::*;

        /// Gains of a vector whose first weight `e` has `e mod 3 = r`: lane
        /// `m` holds output `(r + m) mod 3`.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn gains(gs: [f64; 3], r: usize) -> __m512d {
            let a: [f64; 8] = std::array::from_fn(|m| gs[(r + m) % 3]);
            _mm512_loadu_pd(a.as_ptr())
        }

        /// Add the lanes of an accumulator of pattern `r` to the outputs.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn fold(acc: __m512d, r: usize, out: &mut [f64; 3]) {
            let mut a = [0.0; 8];
            _mm512_storeu_pd(a.as_mut_ptr(), acc);
            for (m, x) in a.iter().enumerate() {
                out[(r + m) % 3] += x;
            }
        }

        /// One block of `len` weights at `w` (inner vector at `inner3`).
        /// Head: masked, up to the next 64-byte boundary of `w`; body: 6
        /// aligned vectors (48 weights) per iteration; tail: masked vectors.
        ///
        /// # Safety
        /// AVX-512F available; `w` and `inner3` valid for `len` values
        /// (`w` writable if `UPDATE`), `w` 8-byte aligned.
        #[target_feature(enable = "avx512f")]
        pub unsafe fn pass<const UPDATE: bool>(w: *mut f64, inner3: *const f64, len: usize, decay: f64, gs: [f64; 3]) -> [f64; 3] {
            let dv = _mm512_set1_pd(decay);
            let mut out = [0.0; 3];
            let head = (((w as usize).wrapping_neg() % 64) / 8).min(len);
            if head > 0 {
                let m = ((1u32 << head) - 1) as __mmask8;
                let x = _mm512_maskz_loadu_pd(m, w);
                let s = _mm512_maskz_loadu_pd(m, inner3);
                fold(_mm512_mul_pd(x, s), 0, &mut out);
                if UPDATE {
                    _mm512_mask_storeu_pd(w, m, _mm512_fmadd_pd(gains(gs, 0), s, _mm512_mul_pd(dv, x)));
                }
            }
            // Vector k after the head starts at weight head + 8k: pattern
            // (head + 2k) mod 3, which repeats every 3 vectors.
            let r = [head % 3, (head + 2) % 3, (head + 1) % 3];
            let g = [gains(gs, r[0]), gains(gs, r[1]), gains(gs, r[2])];
            let mut acc = [_mm512_setzero_pd(); 6];
            let mut e = head;
            while e + 48 <= len {
                for k in 0..6 {
                    let p = w.add(e + 8 * k);
                    let x = _mm512_load_pd(p);
                    let s = _mm512_loadu_pd(inner3.add(e + 8 * k));
                    acc[k] = _mm512_fmadd_pd(x, s, acc[k]);
                    if UPDATE {
                        _mm512_store_pd(p, _mm512_fmadd_pd(g[k % 3], s, _mm512_mul_pd(dv, x)));
                    }
                }
                e += 48;
            }
            let mut k = 0;
            while e < len {
                let m = ((1u32 << (len - e).min(8)) - 1) as __mmask8;
                let p = w.add(e);
                let x = _mm512_maskz_loadu_pd(m, p);
                let s = _mm512_maskz_loadu_pd(m, inner3.add(e));
                acc[k] = _mm512_fmadd_pd(x, s, acc[k]);
                if UPDATE {
                    _mm512_mask_storeu_pd(p, m, _mm512_fmadd_pd(g[k % 3], s, _mm512_mul_pd(dv, x)));
                }
                e += 8;
                k += 1;
            }
            for k in 0..3 {
                fold(_mm512_add_pd(acc[k], acc[k + 3]), r[k], &mut out);
            }
            out
        }
    }
}
