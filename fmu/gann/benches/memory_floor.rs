//! Memory floors of the controller step (`cargo bench -p gann --bench
//! memory_floor`): passes over 2 × 20412 × 3 values (both arms' weights,
//! 957 KiB in f64; L2-resident where a core's L2 holds them) that do nothing
//! but move them: read-modify-write with SSE2, AVX2 and AVX-512 loops (the
//! wider ones only where the CPU has them), with software prefetch,
//! misaligned by 16 B, read only and write only (the write-back to L2 is what
//! bounds the floor of any step that rewrites every weight), the read of one
//! arm's 478 KiB (its bandwidth against the whole read's says whether the
//! streamed 957 KiB stay in this core's L2); the deferred
//! step's floors on AVX2 (every value read, one ninth of the lines also given
//! 9 multiply-adds per value, in runs of 1, 9 or 81 lines); and the RMW floor
//! and the NN pass with `f32` weights (half the bytes; benchmark only — the
//! controller keeps `f64`).
//! Medians, quartiles and bandwidths are printed; compare them with the step
//! (`--bench controller_step`) measured in the same session.
//!
//! `cargo bench -p gann -- WORD` runs only the cases whose name contains WORD.

#![allow(clippy::needless_range_loop)]
// Off x86-64 only the baseline loop runs; the SIMD floors' buffers go unused.
#![cfg_attr(not(target_arch = "x86_64"), allow(unused))]

mod common;
mod floor;

use floor::{Buf, FOLD_LHS};
use gann::rbf::Kernel;
use gann::{Controller, Params};
use std::hint::black_box;

fn main() {
    let rbf = *Controller::new(Params::default()).unwrap().rbf();
    let n = 2 * rbf.weight_len();
    let bytes = n * 8;
    let mut floor_sse2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx2 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512 = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_pf = Buf::new(n, 0, 0.001f64);
    let mut floor_avx512_mis = Buf::new(n, 2, 0.001f64);
    let mut read256 = Buf::new(n, 0, 0.001f64);
    let mut read256_arm = Buf::new(n / 2, 0, 0.001f64);
    let mut fold_1 = Buf::new(n, 0, 0.001f64);
    let mut fold_9 = Buf::new(n, 0, 0.001f64);
    let mut fold_81 = Buf::new(n, 0, 0.001f64);
    let mut fold_1_loaded = Buf::new(n, 0, 0.001f64);
    let mut write256 = Buf::new(n, 0, 0.001f64);
    let mut read512 = Buf::new(n, 0, 0.001f64);
    let mut read512_arm = Buf::new(n / 2, 0, 0.001f64);
    let mut write512 = Buf::new(n, 0, 0.001f64);
    let mut floor_f32 = Buf::new(n, 0, 0.001f32);
    let mut pass32 = Buf::new(n, 0, 0.001f32);
    let ni = rbf.centres().pow(5);
    let inner3_32: Vec<f32> = (0..3 * ni).map(|k| 0.5 + 0.4 * ((k / 3) as f32 / ni as f32)).collect();
    let outer32: Vec<f32> = (0..81).map(|o| 0.3 + 0.01 * o as f32).collect();
    let mut cases = common::Cases::default();
    cases.add("RMW floor, SSE2 (baseline x86-64)", |k| {
        black_box(floor::rmw_sse2(floor_sse2.slice(), 0.999_98, black_box(1e-9 * k as f64)));
    });
    #[cfg(target_arch = "x86_64")]
    {
        if Kernel::Avx2Fma.available() {
            // SAFETY: AVX2 and FMA detected.
            cases.add("RMW floor, AVX2+FMA", |k| {
                unsafe { black_box(floor::rmw_avx2(floor_avx2.slice(), 0.999_98, black_box(1e-9 * k as f64))) };
            });
            cases.add("read-only pass, AVX2", |_k| {
                unsafe { black_box(floor::read_avx2(black_box(read256.slice()))) };
            });
            cases.add("read-only pass, AVX2, one arm (half the bytes)", |_k| {
                unsafe { black_box(floor::read_avx2(black_box(read256_arm.slice()))) };
            });
            cases.add("read + fold floor, AVX2, 1 line in 9 folded", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<1, false>(fold_1.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 1 line in 9, slice row loaded", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<1, true>(fold_1_loaded.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 9 lines in 81", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<9, false>(fold_9.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("read + fold floor, AVX2, 81 lines in 729", |_k| {
                unsafe { black_box(floor::read_fold_avx2::<81, false>(fold_81.slice(), black_box(&FOLD_LHS))) };
            });
            cases.add("write-only pass, AVX2", |k| {
                unsafe { floor::write_avx2(write256.slice(), black_box(1e-9 * k as f64)) };
                black_box(write256.slice()[0]);
            });
        }
        if Kernel::Avx512.available() {
            // SAFETY (all of them): AVX-512F detected.
            cases.add("RMW floor, AVX-512 (64-byte aligned)", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<0>(floor_avx512.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("RMW floor, AVX-512 + prefetch 2 KiB ahead", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<2048>(floor_avx512_pf.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("RMW floor, AVX-512 (misaligned by 16 B)", |k| {
                unsafe {
                    black_box(floor::rmw_avx512::<0>(floor_avx512_mis.slice(), 0.999_98, black_box(1e-9 * k as f64)))
                };
            });
            cases.add("read-only pass, AVX-512", |_k| {
                unsafe { black_box(floor::read_avx512(black_box(read512.slice()))) };
            });
            cases.add("read-only pass, AVX-512, one arm (half the bytes)", |_k| {
                unsafe { black_box(floor::read_avx512(black_box(read512_arm.slice()))) };
            });
            cases.add("write-only pass, AVX-512", |k| {
                unsafe { floor::write_avx512(write512.slice(), black_box(1e-9 * k as f64)) };
                black_box(write512.slice()[0]);
            });
            cases.add("f32 (info): RMW floor, AVX-512, 479 KiB", |k| {
                unsafe { black_box(floor::rmw_avx512_f32(floor_f32.slice(), 0.999_98, black_box(1e-9 * k as f32))) };
            });
            cases.add("f32 (info): NN pass, AVX-512, both arms", |k| {
                let g = [1e-9, -2e-9, (k % 7) as f32 * 1e-9];
                let (wa, wb) = pass32.slice().split_at_mut(n / 2);
                for w in [wa, wb] {
                    black_box(unsafe { floor::pass_f32(w, &inner3_32, &outer32, 0.999_98, g) });
                }
            });
        }
    }
    cases.filter_by_argument(0);
    println!("both weight matrices: {n} values = {:.0} KiB in f64", bytes as f64 / 1024.0);
    for (name, m) in cases.run(31, 1000) {
        if name.starts_with("RMW floor") {
            let gbs = 2.0 * bytes as f64 / (m * 1e-6) / 1e9;
            println!("{:<44} moves {gbs:.0} GB/s read + write", name);
        } else if name.starts_with("read-only") || name.starts_with("write-only") {
            let moved = if name.contains("one arm") { bytes / 2 } else { bytes };
            println!("{:<44} moves {:.0} GB/s", name, moved as f64 / (m * 1e-6) / 1e9);
        }
    }
}
