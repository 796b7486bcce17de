//! The adaptation (34) with its rank-one updates deferred and folded one
//! slice per step (docs/model.md §11; docs/performance.md "Deferred weight
//! updates, one slice folded per step").
//!
//! One explicit-Euler step of (34) is `Ŵ ← d Ŵ + S gᵀ` (`d = 1 − hΘγ`,
//! `g = hΘ M z`): a uniform decay plus a rank-one update. [`Weights`] keeps
//!
//! `Ŵ = D·(W₀ + Σ_k Σ_{s ∈ U_k} S_k|_s ĉ_kᵀ)`
//!
//! with stored weights `W₀`, one scalar `D` (the decay), and pending updates
//! `k`, each the per-dimension RBF factors of its `S_k`, a coefficient
//! `ĉ_k = g_k / D` (fixed once appended) and the set `U_k` of slices it is
//! not yet folded into. A slice is a set of columns of every block: the
//! inner nodes whose first [`SLICE_DIMS`] inner dimensions take one value,
//! `P = n^SLICE_DIMS` slices. A step
//! * reads `W₀` once: `F̂ = ŴᵀS = D·(W₀ᵀS + Σ_k ĉ_k Σ_{s∈U_k} S_k|_sᵀS|_s)`,
//!   where a Kronecker product's restricted inner product is a product of
//!   per-dimension ones (the slice's own dimensions contribute one term each);
//! * in the same pass folds the pending updates of ONE slice (the next in
//!   turn) into `W₀`: in block `o` of a group the slice's columns gain
//!   `Σ_k O_k[o] σ_{k,s} (tail_k ⊗ ĉ_k)`, with `σ_{k,s}` the slice's factor
//!   values and `tail_k` the Kronecker product of the remaining inner
//!   factors: `1/P` of the weights, `≤ P` multiply-adds each (one
//!   multiply-add per weight and step, as for any period), spread over the
//!   read (AVX-512) or right after the positions it touches are read, while
//!   their lines are in L1, with no separate pass over the weights and no
//!   step that folds them all (docs/performance.md);
//! * then `D ← dD` and appends `(S, g/D)` unless `g = 0` (`M = 0`).
//!
//! Every slice is folded once in `P` steps, so at most `P` updates are
//! pending. The weights live in a **position-major** layout: a block of
//! `3n⁵` weights is cut into vectors of 8 columns (zeros past its end), and
//! the vectors of one position (columns `8v..8v + 8`) of all the blocks of
//! a group lie side by side, so that the read streams each position's
//! blocks in one run of aligned loads and a slice (whole positions) is one
//! contiguous range. The result
//! equals the direct update up to rounding; [`UpdateScheme::Direct`] keeps flat
//! weights and runs the direct kernel instead (one read-modify-write pass
//! per step), the reference of the tests and benchmarks.

use super::kernel::{FoldSlice, History, Kernel, Slicing};
use super::kron::kron_uninit;
use super::{
    pow, Adaptive, Factors, InnerBuf, Rbf, WeightBuf, DIMS_A, DIMS_B, INNER_DIMS, MAX_CENTRES, MAX_HISTORY, MAX_INNER,
    MAX_OUTER,
};
use nalgebra::Vector3;
use std::mem::MaybeUninit;

/// Inner dimensions that select a slice by default: `n²` slices, 9 for
/// `n = 3` (chosen by measurement: docs/performance.md).
pub const SLICE_DIMS: usize = 2;
/// Fold everything and rescale when the scalar decay `D` falls below this,
/// so that `D` never underflows (and `ĉ = g/D` never overflows).
const MIN_SCALE: f64 = 1e-100;
const DIMS: usize = DIMS_A + DIMS_B;
/// First dimension and number of dimensions of groups A and B.
const GROUPS: [(usize, usize); 2] = [(0, DIMS_A), (DIMS_A, DIMS_B)];

/// The default number of slices for `n` centres per dimension.
pub fn default_slices(n: usize) -> usize {
    pow(n, SLICE_DIMS)
}

/// How [`Weights`] apply the adaptation's rank-one updates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpdateScheme {
    /// Every weight rewritten every step, in one read-modify-write pass over
    /// flat node-major weights (the direct kernel): the reference the
    /// deferred updates are tested and measured against.
    Direct,
    /// Deferred and folded one of `slices` slices per step in the
    /// position-major layout (`slices` a power of `n` up to
    /// [`MAX_HISTORY`]; [`default_slices`] in the controller).
    Deferred { slices: usize },
}

/// One pending rank-one update: the factors of `S`, `ĉ = g/D` and the
/// slices it is not yet folded into (bit `s`: slice `s`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Update {
    pub factors: Factors,
    pub coef: Vector3<f64>,
    pub unfolded: u32,
}

/// The position-major layout and the slices of one grid.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    /// Flat weights (direct) or position-major, in slices (deferred).
    scheme: UpdateScheme,
    /// Centres per dimension, slices, the inner dimensions that select one
    /// and each slice's centres (direct: one slice of depth 0, not used).
    sl: Slicing,
    /// Weights per block (`3n⁵`) and the values kept per block (direct:
    /// the same, flat; deferred: rounded up to whole vectors of 8,
    /// `stride / 8` positions).
    len: usize,
    stride: usize,
    /// Blocks of groups A and B (`n`, `n⁴`).
    blocks: [usize; 2],
    /// Columns of a block in one slice.
    width: usize,
    /// Values of one stored slice row (8 zeros, `width` values, zeros).
    row: usize,
}

impl Layout {
    fn new(n: usize, scheme: UpdateScheme) -> Result<Layout, String> {
        let len = 3 * pow(n, INNER_DIMS);
        let blocks = [pow(n, DIMS_A - INNER_DIMS), pow(n, DIMS_B - INNER_DIMS)];
        let slices = match scheme {
            UpdateScheme::Direct => {
                let sl = Slicing { n, depth: 0, slices: 1, digits: [[0; INNER_DIMS]; MAX_HISTORY] };
                return Ok(Layout { scheme, sl, len, stride: len, blocks, width: len, row: 0 });
            }
            UpdateScheme::Deferred { slices } => slices,
        };
        let depth = (0..=INNER_DIMS)
            .find(|&d| pow(n, d) == slices && slices <= MAX_HISTORY)
            .ok_or_else(|| format!("{slices} slices: expected a power of {n} up to {MAX_HISTORY}"))?;
        let width = 3 * pow(n, INNER_DIMS - depth);
        let digits = std::array::from_fn(|s| {
            std::array::from_fn(|d| if d < depth { (s / pow(n, depth - 1 - d) % n) as u8 } else { 0 })
        });
        let row = (width + 16).div_ceil(8) * 8;
        let sl = Slicing { n, depth, slices, digits };
        Ok(Layout { scheme, sl, len, stride: len.div_ceil(8) * 8, blocks, width, row })
    }

    #[inline(always)]
    fn total_blocks(&self) -> usize {
        self.blocks[0] + self.blocks[1]
    }

    /// Where group `g`'s weights are stored.
    #[inline(always)]
    fn group(&self, g: usize) -> std::ops::Range<usize> {
        let start = if g == 0 { 0 } else { self.blocks[0] * self.stride };
        start..start + self.blocks[g] * self.stride
    }

    /// Where column `c` of block `o` of group `g` is stored within the
    /// group: position-major, the vector of columns `8v..8v + 8` of every
    /// block side by side (direct: flat, block after block).
    #[inline(always)]
    fn at(&self, g: usize, o: usize, c: usize) -> usize {
        match self.scheme {
            UpdateScheme::Direct => o * self.stride + c,
            UpdateScheme::Deferred { .. } => 8 * ((c / 8) * self.blocks[g] + o) + c % 8,
        }
    }

    /// The mask of every slice.
    #[inline(always)]
    fn all(&self) -> u32 {
        if self.sl.slices == 32 {
            u32::MAX
        } else {
            (1u32 << self.sl.slices) - 1
        }
    }

    /// Digit `d` (most significant first) of slice `s`: the centre of
    /// inner dimension `d` in the slice.
    #[inline(always)]
    fn digit(&self, s: usize, d: usize) -> usize {
        usize::from(self.sl.digits[s][d])
    }
}

/// One arm's weights `Ŵ = D·(W₀ + Σ pending)` (see the module
/// documentation). Allocated once; a step does not allocate.
#[derive(Clone)]
pub struct Weights {
    stored: WeightBuf,
    layout: Layout,
    scale: f64,
    /// The slice folded next.
    cursor: usize,
    /// Ring of `MAX_HISTORY` slots: the next free one, and the slots since
    /// the oldest pending update (`window` of them, oldest first).
    next: usize,
    window: usize,
    factors: Box<History>,
    /// `[j][slot]`: `ĉ_j`.
    coef: [[f64; MAX_HISTORY]; 3],
    unfolded: [u32; MAX_HISTORY],
    /// Per slot: the outer vectors `O_k` of groups A and B
    /// (`total_blocks` values).
    outer: Vec<f64>,
    /// Per slot and group: the slice row `tail_k ⊗ ĉ_k` (`layout.row`
    /// values; 64-byte aligned).
    rows: WeightBuf,
    /// The fold's left-hand values `O_k[o]·σ_{k,s}`, per group.
    lhs: Vec<f64>,
}

impl std::fmt::Debug for Weights {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Weights")
            .field("layout", &self.layout)
            .field("scale", &self.scale)
            .field("cursor", &self.cursor)
            .field("pending", &self.pending().count())
            .finish()
    }
}

impl Weights {
    /// `Ŵ = 0` on `rbf`'s grid, deferred over [`default_slices`] slices.
    pub fn zeros(rbf: &Rbf) -> Weights {
        let n = rbf.centres();
        Weights::with_layout(
            Layout::new(n, UpdateScheme::Deferred { slices: default_slices(n) }).expect("n² ≤ 16 slices"),
        )
    }

    fn with_layout(layout: Layout) -> Weights {
        let blocks = layout.total_blocks();
        Weights {
            stored: WeightBuf::zeros(blocks * layout.stride),
            layout,
            scale: 1.0,
            cursor: 0,
            next: 0,
            window: 0,
            factors: Box::new([[[0.0; MAX_HISTORY]; MAX_CENTRES]; DIMS]),
            coef: [[0.0; MAX_HISTORY]; 3],
            unfolded: [0; MAX_HISTORY],
            outer: vec![0.0; MAX_HISTORY * blocks],
            rows: WeightBuf::zeros(MAX_HISTORY * 2 * layout.row),
            lhs: vec![0.0; MAX_HISTORY * blocks],
        }
    }

    /// Fold what is pending, then apply the updates by `scheme`; the
    /// exact weights are kept. An unsupported slice count changes nothing.
    pub fn set_scheme(&mut self, rbf: &Rbf, scheme: UpdateScheme) -> Result<(), String> {
        let layout = Layout::new(rbf.centres(), scheme)?;
        let w = self.folded(rbf);
        *self = Weights::with_layout(layout);
        self.set(&w);
        Ok(())
    }

    /// The stored part `W₀`, flat node-major (`w[3·node + j]`; allocates).
    pub fn stored(&self) -> Vec<f64> {
        let l = self.layout;
        let mut out = Vec::with_capacity(l.total_blocks() * l.len);
        for g in 0..2 {
            let w = &self.stored[l.group(g)];
            for o in 0..l.blocks[g] {
                out.extend((0..l.len).map(|c| w[l.at(g, o, c)]));
            }
        }
        out
    }

    /// Whether the stored weights start a cache line (the AVX-512 kernel's
    /// summation order, hence the rounding of `F̂`, follows the cache lines).
    pub fn starts_a_cache_line(&self) -> bool {
        (self.stored.as_ptr() as usize).is_multiple_of(64)
    }

    /// The scalar decay `D`.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The slice folded next.
    pub fn cursor(&self) -> usize {
        self.cursor
    }

    /// Window slot `i` (0: the oldest).
    #[inline(always)]
    fn slot(&self, i: usize) -> usize {
        (self.next + MAX_HISTORY - self.window + i) % MAX_HISTORY
    }

    /// The pending updates, oldest first.
    pub fn pending(&self) -> impl Iterator<Item = Update> + '_ {
        (0..self.window).map(|i| self.slot(i)).filter(|&k| self.unfolded[k] != 0).map(|k| {
            let f = |d: usize| std::array::from_fn(|c| self.factors[d][c][k]);
            Update {
                factors: Factors { a: std::array::from_fn(f), b: std::array::from_fn(|d| f(DIMS_A + d)) },
                coef: Vector3::new(self.coef[0][k], self.coef[1][k], self.coef[2][k]),
                unfolded: self.unfolded[k],
            }
        })
    }

    /// `Ŵ = w` exactly (flat node-major; nothing pending, `D = 1`).
    pub fn set(&mut self, w: &[f64]) {
        let l = self.layout;
        assert_eq!(w.len(), l.total_blocks() * l.len);
        self.stored.fill(0.0);
        let mut src = w.chunks_exact(l.len);
        for g in 0..2 {
            let dst = &mut self.stored[l.group(g)];
            for (o, block) in (&mut src).take(l.blocks[g]).enumerate() {
                for (c, &x) in block.iter().enumerate() {
                    dst[l.at(g, o, c)] = x;
                }
            }
        }
        self.scale = 1.0;
        self.cursor = 0;
        self.window = 0;
        self.unfolded = [0; MAX_HISTORY];
    }

    /// `Ŵ = scale·(stored + Σ pending)`, the next fold at slice `cursor` (a
    /// state saved from [`Weights::stored`], [`Weights::scale`],
    /// [`Weights::cursor`] and [`Weights::pending`]; validated by
    /// [`Weights::check_load`]).
    pub fn load(&mut self, stored: &[f64], scale: f64, cursor: usize, pending: &[Update]) {
        self.check_load(stored.len(), cursor, pending).expect("a validated state");
        self.set(stored);
        self.scale = scale;
        self.cursor = cursor;
        for u in pending {
            self.push(&u.factors, &u.coef, u.unfolded);
        }
    }

    /// Why [`Weights::load`] would refuse these lengths, cursor and masks.
    pub fn check_load(&self, stored: usize, cursor: usize, pending: &[Update]) -> Result<(), String> {
        let l = self.layout;
        let expected = l.total_blocks() * l.len;
        if stored != expected {
            return Err(format!("{stored} stored weights, expected {expected}"));
        }
        if l.scheme == UpdateScheme::Direct {
            return if pending.is_empty() && cursor == 0 {
                Ok(())
            } else {
                Err("pending updates for directly updated weights".into())
            };
        }
        if cursor >= l.sl.slices {
            return Err(format!("next slice {cursor}, expected < {}", l.sl.slices));
        }
        if pending.len() > l.sl.slices {
            return Err(format!("{} pending updates, expected at most {}", pending.len(), l.sl.slices));
        }
        if let Some(u) = pending.iter().find(|u| u.unfolded == 0 || u.unfolded & !l.all() != 0) {
            return Err(format!("pending update with slice mask {:#x}, expected 1 to {:#x}", u.unfolded, l.all()));
        }
        Ok(())
    }

    /// The exact weights `Ŵ` (flat node-major; allocates).
    pub fn folded(&self, rbf: &Rbf) -> Vec<f64> {
        let mut w = self.clone();
        w.fold_all(rbf);
        let mut out = w.stored();
        for x in &mut out {
            *x *= w.scale;
        }
        out
    }

    /// Append an update (`coef` = `ĉ`) pending for the slices of `unfolded`.
    #[inline(always)]
    fn push(&mut self, f: &Factors, coef: &Vector3<f64>, unfolded: u32) {
        let l = self.layout;
        let k = self.next;
        for d in 0..DIMS {
            let fd = if d < DIMS_A { &f.a[d] } else { &f.b[d - DIMS_A] };
            for c in 0..MAX_CENTRES {
                self.factors[d][c][k] = fd[c];
            }
        }
        for j in 0..3 {
            self.coef[j][k] = coef[j];
        }
        self.unfolded[k] = unfolded;
        let blocks = l.total_blocks();
        let outer = &mut self.outer[k * blocks..(k + 1) * blocks];
        let mut tail_buf = [MaybeUninit::uninit(); MAX_INNER];
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let (oa, ob) = outer.split_at_mut(l.blocks[0]);
        for (g, (fs, o)) in [(&f.a[..], oa), (&f.b[..], ob)].into_iter().enumerate() {
            let od = fs.len() - INNER_DIMS;
            o.copy_from_slice(kron_uninit(&fs[..od], l.sl.n, &mut outer_buf));
            let tail = kron_uninit(&fs[od + l.sl.depth..], l.sl.n, &mut tail_buf);
            let t = tail.len();
            // Values 8 to 8 + width; the zeros around them are never written.
            let row = &mut self.rows[(2 * k + g) * l.row + 8..][..3 * t];
            for (r, &x) in row.chunks_exact_mut(3).zip(&tail[..t]) {
                for j in 0..3 {
                    r[j] = x * coef[j];
                }
            }
        }
        self.next = (k + 1) % MAX_HISTORY;
        self.window += 1;
    }

    /// `Σ_k ĉ_k Σ_{s∈U_k} S_k|_sᵀS|_s` over the pending updates: the
    /// products per slot, then summed oldest first (so that the sum does not
    /// depend on where the ring holds them: a restored state replays bit for
    /// bit).
    #[inline(always)]
    fn pending_output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        if self.window == 0 {
            return out;
        }
        let p = rbf.kernel().pending_products(&self.factors, &self.unfolded, f, &self.layout.sl);
        for i in 0..self.window {
            let k = self.slot(i);
            for j in 0..3 {
                out[j] += self.coef[j][k] * p[k];
            }
        }
        out
    }

    /// The fold of slice `s` in group `g`: its left-hand values into
    /// `self.lhs` (block by block, `a[o·k + e]`) and the operands (no
    /// pending update: `k = 0`).
    #[inline(always)]
    fn fold_operands(&mut self, kernel: Kernel, g: usize, s: usize, rows: &mut [usize; MAX_HISTORY]) -> (usize, usize) {
        let l = self.layout;
        let (g0, gd) = GROUPS[g];
        let first_slice_dim = g0 + gd - INNER_DIMS;
        let blocks = l.blocks[g];
        let outer_start = if g == 0 { 0 } else { l.blocks[0] };
        let lhs_start = if g == 0 { 0 } else { MAX_HISTORY * l.blocks[0] };
        let mut sigma = [0.0; MAX_HISTORY];
        let mut slots = [0; MAX_HISTORY];
        let mut k = 0;
        for i in 0..self.window {
            let slot = self.slot(i);
            if self.unfolded[slot] >> s & 1 == 0 {
                continue;
            }
            sigma[k] = 1.0;
            for d in 0..l.sl.depth {
                sigma[k] *= self.factors[first_slice_dim + d][l.digit(s, d)][slot];
            }
            slots[k] = slot;
            rows[k] = (2 * slot + g) * l.row;
            k += 1;
        }
        let tb = l.total_blocks();
        let outer: [&[f64]; MAX_HISTORY] =
            std::array::from_fn(|e| if e < k { &self.outer[slots[e] * tb + outer_start..][..blocks] } else { &[] });
        kernel.left_hand_values(&outer, &sigma, k, &mut self.lhs[lhs_start..][..blocks * k]);
        (k, lhs_start)
    }

    /// Column geometry of slice `s`: first vector, vectors, shift.
    #[inline(always)]
    fn slice_vectors(&self, s: usize) -> (usize, usize, usize) {
        let c0 = s * self.layout.width;
        (c0 / 8, (c0 % 8 + self.layout.width).div_ceil(8), c0 % 8)
    }

    /// Mark slice `s` folded; drop the updates folded everywhere.
    #[inline(always)]
    fn folded_slice(&mut self, s: usize) {
        for i in 0..self.window {
            let slot = self.slot(i);
            self.unfolded[slot] &= !(1u32 << s);
        }
        while self.window > 0 && self.unfolded[self.slot(0)] == 0 {
            self.window -= 1;
        }
    }

    /// Fold every pending update (`Ŵ = D·W₀` after it; direct: none).
    fn fold_all(&mut self, rbf: &Rbf) {
        if self.layout.scheme == UpdateScheme::Direct {
            return;
        }
        let (positions, kernel) = (self.layout.stride / 8, rbf.kernel());
        for s in 0..self.layout.sl.slices {
            let (v0, vecs, shift) = self.slice_vectors(s);
            for g in 0..2 {
                let mut rows = [0; MAX_HISTORY];
                let (k, lhs) = self.fold_operands(kernel, g, s, &mut rows);
                if k == 0 {
                    continue;
                }
                let blocks = self.layout.blocks[g];
                let fold = FoldSlice { v0, vecs, k, a: &self.lhs[lhs..], blocks, t: &self.rows, rows: &rows, shift };
                kernel.fold_slice(&mut self.stored[self.layout.group(g)], positions, &fold);
            }
            self.folded_slice(s);
        }
    }

    /// `D ← 1` (after [`Weights::fold_all`]: `W₀ ← D·W₀`).
    fn rescale(&mut self) {
        for x in self.stored.iter_mut() {
            *x *= self.scale;
        }
        self.scale = 1.0;
    }

    /// `W₀ᵀS` of group `g` (read pass), folding slice `s` on the way.
    #[inline(always)]
    fn group_pass(&mut self, rbf: &Rbf, g: usize, fs: &[[f64; MAX_CENTRES]], s: usize) -> [f64; 3] {
        let stride = self.layout.stride;
        let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
        let mut inner_buf = InnerBuf::uninit();
        let (outer, inner3) = rbf.split_padded(fs, &mut outer_buf, &mut inner_buf, stride);
        let mut rows = [0; MAX_HISTORY];
        let (k, lhs) = self.fold_operands(rbf.kernel(), g, s, &mut rows);
        let (v0, vecs, shift) = self.slice_vectors(s);
        let blocks = self.layout.blocks[g];
        let w = &mut self.stored[self.layout.group(g)];
        if k == 0 {
            return rbf.kernel().read_positions(w, outer, inner3);
        }
        let fold = FoldSlice { v0, vecs, k, a: &self.lhs[lhs..], blocks, t: &self.rows, rows: &rows, shift };
        rbf.kernel().read_fold(w, outer, inner3, &fold)
    }
}

impl Adaptive for Weights {
    fn output(&self, rbf: &Rbf, f: &Factors) -> Vector3<f64> {
        let l = self.layout;
        if l.scheme == UpdateScheme::Direct {
            return rbf.output_direct(f, &self.stored);
        }
        let mut sum = self.pending_output(rbf, f);
        for (g, fs) in [&f.a[..], &f.b[..]].into_iter().enumerate() {
            let mut outer_buf = [MaybeUninit::uninit(); MAX_OUTER];
            let mut inner_buf = InnerBuf::uninit();
            let (outer, inner3) = rbf.split_padded(fs, &mut outer_buf, &mut inner_buf, l.stride);
            let w = &self.stored[l.group(g)];
            sum += Vector3::from(rbf.kernel().read_positions(w, outer, inner3));
        }
        self.scale * sum
    }

    /// Reads `W₀` once and folds one slice in the same pass (direct: the
    /// direct kernel).
    fn output_and_update(&mut self, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
        if self.layout.scheme == UpdateScheme::Direct {
            return rbf.output_and_update_direct(f, &mut self.stored, decay, gain);
        }
        // The bookkeeping around the kernels compiled for the kernel's
        // features too (SAFETY: `rbf` holds only kernels this CPU runs).
        match rbf.kernel() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `rbf` holds only kernels this CPU runs (above).
            Kernel::Avx512 => unsafe { step_avx512(self, rbf, f, decay, gain) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `rbf` holds only kernels this CPU runs (above).
            Kernel::Avx2Fma => unsafe { step_avx2(self, rbf, f, decay, gain) },
            _ => self.step(rbf, f, decay, gain),
        }
    }
}

impl Weights {
    /// [`Adaptive::output_and_update`], deferred.
    #[inline(always)]
    fn step(&mut self, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
        let l = self.layout;
        let s = self.cursor;
        let mut sum = self.pending_output(rbf, f);
        sum += Vector3::from(self.group_pass(rbf, 0, &f.a, s));
        sum += Vector3::from(self.group_pass(rbf, 1, &f.b, s));
        let f_hat = self.scale * sum;
        self.folded_slice(s);
        self.cursor = (s + 1) % l.sl.slices;
        self.scale *= decay;
        if self.scale < MIN_SCALE {
            self.fold_all(rbf);
            self.rescale();
        }
        if *gain != Vector3::zeros() {
            if self.window == MAX_HISTORY {
                self.fold_all(rbf);
            }
            self.push(f, &(gain / self.scale), l.all());
        }
        f_hat
    }
}

/// [`Weights::step`] compiled for AVX-512F.
///
/// # Safety
/// The CPU has AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn step_avx512(w: &mut Weights, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
    w.step(rbf, f, decay, gain)
}

/// [`Weights::step`] compiled for AVX2 and FMA.
///
/// # Safety
/// The CPU has AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn step_avx2(w: &mut Weights, rbf: &Rbf, f: &Factors, decay: f64, gain: &Vector3<f64>) -> Vector3<f64> {
    w.step(rbf, f, decay, gain)
}
