//! The inner loops of the network pass and of the deferred updates' fold, and
//! the ONE place where the loop for this CPU is chosen.
//!
//! [`Kernel`] names the three implementations; [`Kernel::available`] is the
//! only feature detection, [`Kernel::best`] the default choice, and
//! [`super::Rbf::set_kernel`] the only override (tests, benchmarks). Every
//! operation that differs between kernels is a method of [`Kernel`] below,
//! which dispatches to
//! * [`portable`]: plain Rust, no fused multiply-add (any CPU);
//! * [`avx2`]: the portable loops compiled for AVX2 + FMA, with fused
//!   multiply-adds (24 doubles = 6 ymm per iteration);
//! * [`avx512`]: explicit AVX-512F intrinsics (see that module).
//!
//! A [`super::Rbf`] only ever holds a kernel that [`Kernel::available`]
//! accepted; the dispatch below relies on that for its `unsafe` calls.

use super::MAX_CENTRES;
use std::mem::MaybeUninit;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod portable;

/// Row stride of the fold's right-hand matrix for blocks of `l` weights:
/// `l` rounded up to whole cache lines, plus room for the vectors the
/// AVX-512 tiles read past `l`.
pub(super) fn fold_stride(l: usize) -> usize {
    l.div_ceil(8) * 8 + 24
}

/// The pending updates' factors, `[dimension (A then B)][centre][update]`.
pub(super) type History = [[[f64; super::deferred::MAX_HISTORY]; MAX_CENTRES]; super::DIMS_A + super::DIMS_B];

/// The inner loops of the NN pass (see the module documentation).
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
            Kernel::Portable => portable::read_group::<portable::Plain>(w, outer, inner3, acc),
            #[cfg(target_arch = "x86_64")]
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
            Kernel::Portable => portable::update_group::<portable::Plain>(w, outer, inner3, decay, g, acc),
            #[cfg(target_arch = "x86_64")]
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

    /// `Π_{d∈A} f_{k,d}·f_d + Π_{d∈B} f_{k,d}·f_d` for the first `len`
    /// pending updates `k` of `hist`.
    #[inline]
    pub(super) fn pending_products(
        self,
        hist: &History,
        f: &super::Factors,
        n: usize,
        len: usize,
    ) -> [f64; super::deferred::MAX_HISTORY] {
        match self {
            Kernel::Portable => portable::pending_products(hist, f, n, len),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2Fma => unsafe { avx2::pending_products(hist, f, n, len) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { avx512::pending_products(hist, f, n, len) },
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the portable kernel runs off x86-64"),
        }
    }

    /// The fold's matrix product over blocks of `l` weights:
    /// `w[o][c] ← scale·w[o][c] + Σ_e a[o·k + e] b[e·lb + c]` (per weight:
    /// `scale·w` first, then one multiply-add per `e` in order), `lb =`
    /// [`fold_stride`]`(l)`; `b` cache-line aligned.
    pub(super) fn fold_rows(self, w: &mut [f64], l: usize, scale: f64, a: &[f64], k: usize, b: &[f64]) {
        let lb = fold_stride(l);
        assert!(a.len() >= w.len() / l * k && b.len() >= k * lb && (b.as_ptr() as usize).is_multiple_of(64));
        match self {
            Kernel::Portable => portable::fold_rows::<portable::Plain>(w, l, scale, a, k, b, lb),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2Fma => unsafe { avx2::fold_rows(w, l, scale, a, k, b, lb) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { avx512::fold_rows(w, l, scale, a, k, b, lb) },
            #[cfg(not(target_arch = "x86_64"))]
            _ => unreachable!("only the portable kernel runs off x86-64"),
        }
    }
}
