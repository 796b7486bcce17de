//! The inner loops of the network pass and of the deferred updates' fold, and
//! the ONE place where the loop for this CPU is chosen.
//!
//! [`Kernel`] names the three implementations; [`Kernel::available`] is the
//! only feature detection, [`Kernel::best`] the default choice, and
//! [`super::Rbf::set_kernel`] the only override (tests, benchmarks). Every
//! operation that differs between kernels is a method of [`Kernel`] below,
//! which dispatches to
//! * [`portable`]: plain Rust (any CPU), with fused multiply-adds on aarch64
//!   (every aarch64 CPU has them) and without elsewhere (x86-64's SSE2 has none);
//! * [`avx2`]: the portable loops compiled for AVX2 + FMA, with fused
//!   multiply-adds (24 doubles = 6 ymm per iteration), and the fold in
//!   register tiles of intrinsics;
//! * [`avx512`]: explicit AVX-512F intrinsics (see that module).
//!
//! A [`super::Rbf`] only ever holds a kernel that [`Kernel::available`]
//! accepted; the dispatch below relies on that for its `unsafe` calls.

use super::{Factors, DIMS_A, DIMS_B, INNER_DIMS, MAX_CENTRES, MAX_HISTORY};
use std::mem::MaybeUninit;

/// The pending updates' factors, `[dimension (A then B)][centre][slot]`.
pub(super) type History = [[[f64; MAX_HISTORY]; MAX_CENTRES]; DIMS_A + DIMS_B];

/// How the weights are sliced (see [`super::deferred`]): `n` centres per
/// dimension, `slices = n^depth`, and `digits[s][d]` the centre of inner
/// dimension `d < depth` in slice `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Slicing {
    pub n: usize,
    pub depth: usize,
    pub slices: usize,
    pub digits: [[u8; INNER_DIMS]; MAX_HISTORY],
}

/// The portable kernel's multiply-add: fused where the architecture
/// guarantees it (aarch64), else a multiply and an add.
#[cfg(target_arch = "aarch64")]
type PortableArith = portable::Fused;
#[cfg(not(target_arch = "aarch64"))]
type PortableArith = portable::Plain;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod portable;

/// One slice's fold over the blocks of a group (see [`super::deferred`]) in
/// the position-major layout (the vector of columns `8v..8v + 8` of block
/// `o` at `w[8(v·blocks + o)..]`, 64-byte aligned): in every block `o`, the
/// `vecs` positions from `v0` gain `Σ_e a[o·k + e] t_e`, where lane `m`
/// of position `v0 + j` of `t_e` is `t[rows[e] + 8 + 8j + m − shift]` (a row
/// holds the slice's columns from its value 8, zeros on both sides).
pub(super) struct FoldSlice<'a> {
    pub v0: usize,
    pub vecs: usize,
    /// Pending updates folded (`e < k`).
    pub k: usize,
    /// `a[o·k + e] = O_e[o]·σ_e` (`blocks` = blocks of the group).
    pub a: &'a [f64],
    pub blocks: usize,
    /// The updates' slice rows `T_e = tail_e ⊗ ĉ_e`: row `e` starts at
    /// `t[rows[e]]`, 8 zeros, its values, at least 8 zeros.
    pub t: &'a [f64],
    pub rows: &'a [usize],
    /// Offset of the slice's first column in its cache line (`< 8`).
    pub shift: usize,
}

impl FoldSlice<'_> {
    /// The first `len` values of `t_e` (lane `m` of vector `v` at `8v + m`;
    /// see the type's documentation).
    #[inline(always)]
    pub(super) fn row(&self, e: usize, len: usize) -> &[f64] {
        &self.t[self.rows[e] + 8 - self.shift..][..len]
    }

    fn check(&self, w_len: usize, positions: usize) {
        assert!(w_len == 8 * self.blocks * positions && self.v0 + self.vecs <= positions);
        assert!(self.a.len() >= self.k * self.blocks && self.shift < 8);
        assert!(self.rows.len() >= self.k && self.rows[..self.k].iter().all(|r| r + 8 * self.vecs + 8 <= self.t.len()));
    }
}

/// The inner loops of the NN pass (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Portable Rust; fused multiply-adds on aarch64 only.
    Portable,
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
    /// x86-64 with AVX-512F.
    Avx512,
}

impl Kernel {
    /// Every kernel, slowest first.
    pub const ALL: [Kernel; 3] = [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512];

    /// Whether this CPU can run the kernel (the only feature detection).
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
        Kernel::ALL.into_iter().rev().find(|k| k.available()).unwrap_or(Kernel::Portable)
    }

    /// Short name: `portable`, `avx2`, `avx512` (parsed back by `str::parse`).
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Portable => "portable",
            Kernel::Avx2Fma => "avx2",
            Kernel::Avx512 => "avx512",
        }
    }
}

impl std::str::FromStr for Kernel {
    type Err = String;
    fn from_str(s: &str) -> Result<Kernel, String> {
        Kernel::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown kernel {s:?} (portable, avx2, avx512)"))
    }
}

// The dispatch. SAFETY (every `unsafe` call below): the kernels' target
// features were detected, because a `Kernel` reaching these methods comes
// from an `Rbf`, which holds only kernels `Kernel::available` accepted.
impl Kernel {
    /// `(prefix ⊗ last) ⊗ [1, 1, 1]` into the start of `out` (see
    /// [`super::kron::expand3_uninit`], the same values).
    #[inline(always)]
    pub(super) fn expand3<'a>(self, prefix: &[f64], last: &[f64], out: &'a mut [MaybeUninit<f64>]) -> &'a [f64] {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                let len = 3 * last.len() * prefix.len();
                assert!(last.len() <= 5 && len <= out.len());
                // SAFETY: see above; `out` holds `len` values, initialised by `expand3`.
                unsafe {
                    avx512::expand3(prefix, last, out.as_mut_ptr() as *mut f64);
                    out[..len].assume_init_ref()
                }
            }
            _ => super::kron::expand3_uninit(prefix, last, out),
        }
    }

    /// One group's read pass: adds `Σ_o s_o Σ_i w[o][3i + j] I[i]` to
    /// `acc` (lane `l` holds output `l mod 3`). `w` holds `|outer|` blocks of
    /// `|inner3|` weights.
    pub(super) fn read_group(self, w: &[f64], outer: &[f64], inner3: &[f64], acc: &mut [f64; 12]) {
        assert_eq!(w.len(), outer.len() * inner3.len());
        match self {
            Kernel::Portable => portable::read_group::<PortableArith>(w, outer, inner3, acc),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above (the kernel runs on this CPU; the lengths were asserted).
            Kernel::Avx2Fma => unsafe { avx2::read_group(w, outer, inner3, acc) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                // SAFETY: see above; `w` holds `|outer|·|inner3|` values.
                let b = unsafe { avx512::read_group(w.as_ptr(), outer, inner3) };
                for j in 0..3 {
                    acc[j] += b[j];
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the portable kernel runs off x86-64"),
        }
    }

    /// [`Kernel::read_group`], and `w[o][3i + j] ← decay·w + (g_j s_o) I[i]`.
    pub(super) fn update_group(
        self,
        w: &mut [f64],
        outer: &[f64],
        inner3: &[f64],
        decay: f64,
        g: [f64; 3],
        acc: &mut [f64; 12],
    ) {
        assert_eq!(w.len(), outer.len() * inner3.len());
        match self {
            Kernel::Portable => portable::update_group::<PortableArith>(w, outer, inner3, decay, g, acc),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above (the kernel runs on this CPU; the lengths were asserted).
            Kernel::Avx2Fma => unsafe { avx2::update_group(w, outer, inner3, decay, g, acc) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                // SAFETY: see above; `w` holds `|outer|·|inner3|` values.
                let b = unsafe { avx512::group::<true>(w.as_mut_ptr(), outer, inner3, decay, g) };
                for j in 0..3 {
                    acc[j] += b[j];
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the portable kernel runs off x86-64"),
        }
    }

    /// Per ring slot `k` with pending slices `U_k = unfolded[k]`:
    /// `Σ_{s∈U_k} S_k|_sᵀS|_s` over both groups (0 for the slots of
    /// chunks of 8 without any pending update).
    #[inline(always)]
    pub(super) fn pending_products(
        self,
        hist: &History,
        unfolded: &[u32; MAX_HISTORY],
        f: &Factors,
        sl: &Slicing,
    ) -> [f64; MAX_HISTORY] {
        match self {
            Kernel::Portable => portable::pending_products(hist, unfolded, f, sl),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above (the kernel runs on this CPU).
            Kernel::Avx2Fma => unsafe { avx2::pending_products(hist, unfolded, f, sl) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above (the kernel runs on this CPU).
            Kernel::Avx512 => unsafe { avx512::pending_products(hist, unfolded, f, sl) },
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the portable kernel runs off x86-64"),
        }
    }

    /// The read pass over one group in the position-major layout (see
    /// [`FoldSlice`]): `Σ_o s_o Σ_c w[o][c] inner3[c]` per output (column
    /// `c` holds output `c mod 3`). `w` holds `|inner3| / 8` positions of
    /// `|outer|` vectors and starts a cache line; `inner3` (a multiple of 8
    /// values, zeros past the block's columns) starts a cache line.
    #[inline(always)]
    pub(super) fn read_positions(self, w: &[f64], outer: &[f64], inner3: &[f64]) -> [f64; 3] {
        check_positions(w.as_ptr(), w.len(), outer, inner3);
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the layout was checked; without a fold
            // nothing is written through the pointer.
            Kernel::Avx512 => unsafe { avx512::read_fold(w.as_ptr() as *mut f64, outer, inner3, None) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the layout was checked.
            Kernel::Avx2Fma => unsafe { avx2::read_all(w, outer, inner3) },
            _ => portable::read_all::<PortableArith, 3>(w, outer, inner3),
        }
    }

    /// [`Kernel::read_positions`] with the weights before `fold`, which is
    /// then applied in the same pass.
    #[inline(always)]
    pub(super) fn read_fold(self, w: &mut [f64], outer: &[f64], inner3: &[f64], fold: &FoldSlice) -> [f64; 3] {
        check_positions(w.as_ptr(), w.len(), outer, inner3);
        fold.check(w.len(), inner3.len() / 8);
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the layout and the fold's bounds were checked.
            Kernel::Avx512 => unsafe { avx512::read_fold(w.as_mut_ptr(), outer, inner3, Some(fold)) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the layout and the fold's bounds were checked.
            Kernel::Avx2Fma => unsafe { avx2::read_fold(w, outer, inner3, fold) },
            _ => portable::read_fold::<PortableArith, 3>(
                w,
                outer,
                inner3,
                fold,
                portable::fold_positions::<PortableArith>,
            ),
        }
    }

    /// The fold's left-hand values block by block: `out[b·k + e] =
    /// outer[e][b]·sigma[e]` for `e < k` (`out` holds `k` values per block).
    #[inline(always)]
    pub(super) fn left_hand_values(
        self,
        outer: &[&[f64]; MAX_HISTORY],
        sigma: &[f64; MAX_HISTORY],
        k: usize,
        out: &mut [f64],
    ) {
        let blocks = out.len().checked_div(k).unwrap_or(0);
        assert!(out.len() == blocks * k && outer[..k].iter().all(|o| o.len() >= blocks));
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the lengths were checked.
            Kernel::Avx2Fma if k == 9 => unsafe { avx2::left_hand_values_9(outer, sigma, out) },
            _ => portable::left_hand_values(outer, sigma, k, out),
        }
    }

    /// `fold` alone (the same arithmetic per weight as in [`Kernel::read_fold`]);
    /// `w` holds `positions` positions.
    pub(super) fn fold_slice(self, w: &mut [f64], positions: usize, fold: &FoldSlice) {
        fold.check(w.len(), positions);
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the bounds were checked.
            Kernel::Avx512 => unsafe { avx512::fold_only(w.as_mut_ptr(), fold) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: see above; the bounds were checked.
            Kernel::Avx2Fma => unsafe { avx2::fold_slice(w, fold) },
            _ => portable::fold_slice::<PortableArith>(w, fold),
        }
    }
}

fn check_positions(w_ptr: *const f64, w_len: usize, outer: &[f64], inner3: &[f64]) {
    assert!(inner3.len().is_multiple_of(8) && w_len == outer.len() * inner3.len());
    assert!((inner3.as_ptr() as usize).is_multiple_of(64) && (w_ptr as usize).is_multiple_of(64));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kernel forms the same left-hand values, bit for bit, for any
    /// count of blocks (the 4-block vector path and its remainder) and of
    /// pending updates.
    #[test]
    fn left_hand_values_are_the_same_products_on_every_kernel() {
        for blocks in [1, 3, 4, 7, 16, 81] {
            let rows: Vec<Vec<f64>> = (0..MAX_HISTORY)
                .map(|e| (0..blocks).map(|b| ((7 * e + 3 * b) % 11) as f64 * 0.37 + 0.01).collect())
                .collect();
            let outer: [&[f64]; MAX_HISTORY] = std::array::from_fn(|e| &rows[e][..]);
            let sigma: [f64; MAX_HISTORY] = std::array::from_fn(|e| 1.0 / (e as f64 + 3.0));
            for k in [0, 1, 5, 9, MAX_HISTORY] {
                let mut expect = vec![0.0; blocks * k];
                for (b, a) in expect.chunks_exact_mut(k.max(1)).enumerate().take(blocks) {
                    for (e, a) in a.iter_mut().enumerate().take(k) {
                        *a = outer[e][b] * sigma[e];
                    }
                }
                for kernel in Kernel::ALL.into_iter().filter(|k| k.available()) {
                    let mut out = vec![f64::NAN; blocks * k];
                    kernel.left_hand_values(&outer, &sigma, k, &mut out);
                    let same = out.iter().zip(&expect).all(|(x, y)| x.to_bits() == y.to_bits());
                    assert!(same, "{kernel:?}, {blocks} blocks, k = {k}: {out:?} vs {expect:?}");
                }
            }
        }
    }
}
