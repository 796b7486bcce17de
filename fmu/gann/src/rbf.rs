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
//! inner vector (in L1). On x86-64 with AVX2+FMA the kernel is compiled for
//! those features (detected at run time); results then differ from the
//! portable kernel only by rounding (fused multiply-add).

use crate::params::NnParams;
use nalgebra::Vector3;

/// Most centres per dimension (`nn.centres` ≤ 4).
pub const MAX_CENTRES: usize = 4;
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

/// The grid of one arm's network (both arms use the same grid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rbf {
    n: usize,
    /// Group A axes: `q_1..3`, `α̇_1..3`.
    pub axes_a: [Axis; DIMS_A],
    /// Group B axes: `q_1..3`, `q̇_1..3`, `α_1..3`.
    pub axes_b: [Axis; DIMS_B],
    fused: bool,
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
            fused: fma_available(),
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
        self.fused = !portable && fma_available();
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
    fn split(&self, fs: &[[f64; MAX_CENTRES]], outer: &mut [f64; MAX_OUTER], inner3: &mut [f64; 3 * MAX_INNER]) -> (usize, usize) {
        let k = INNER_DIMS.min(fs.len());
        let no = kron_into(&fs[..fs.len() - k], self.n, outer);
        let mut inner = [0.0; MAX_INNER];
        let ni = kron_into(&fs[fs.len() - k..], self.n, &mut inner);
        for i in 0..ni {
            inner3[3 * i] = inner[i];
            inner3[3 * i + 1] = inner[i];
            inner3[3 * i + 2] = inner[i];
        }
        (no, ni)
    }

    fn group_read(&self, fs: &[[f64; MAX_CENTRES]], w: &[f64], acc: &mut [f64; 12]) {
        let mut outer = [0.0; MAX_OUTER];
        let mut inner3 = [0.0; 3 * MAX_INNER];
        let (no, ni) = self.split(fs, &mut outer, &mut inner3);
        let inner3 = &inner3[..3 * ni];
        for (o, block) in w.chunks_exact(3 * ni).enumerate().take(no) {
            let b = if self.fused { kernel::read_fused(block, inner3) } else { kernel::read_portable(block, inner3) };
            for l in 0..12 {
                acc[l] += outer[o] * b[l];
            }
        }
    }

    fn group_update(&self, fs: &[[f64; MAX_CENTRES]], w: &mut [f64], acc: &mut [f64; 12], decay: f64, g: [f64; 3]) {
        let mut outer = [0.0; MAX_OUTER];
        let mut inner3 = [0.0; 3 * MAX_INNER];
        let (no, ni) = self.split(fs, &mut outer, &mut inner3);
        let inner3 = &inner3[..3 * ni];
        for (o, block) in w.chunks_exact_mut(3 * ni).enumerate().take(no) {
            let so = outer[o];
            let gs: [f64; 12] = std::array::from_fn(|l| g[l % 3] * so);
            let b = if self.fused {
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

fn fma_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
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

    /// Only called when `fma_available()` (checked when the `Rbf` was built).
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
}
