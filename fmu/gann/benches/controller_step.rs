//! Cost of one GANN controller step (both arms, 2 × 20412 nodes, weight update
//! included), measured along the real circle-task trajectory of the plant.
//! `cargo bench -p gann` prints medians, quartiles and the ratios; the target
//! is the table at the end: per kernel this CPU runs, the step against the
//! raw read of both arms' weights, against the read + fold floor (the read
//! with one line in 9 given 9 multiply-adds and written back: the least any
//! deferred step must move) and against the larger of the raw read and the
//! arithmetic floor (the step's multiply-adds, two per weight: one in the
//! product `F̂ = ŴᵀS`, one in the fold, at the core's peak rate on
//! registers), measured in the same rounds.
//! The other memory floors of the same weights are `--bench memory_floor`.
//!
//! All measurements run round-robin (one batch of each per round), so that
//! the noise of a shared machine hits all of them alike; medians over rounds.
//!
//! The step runs with the weight updates deferred over N slices, one folded
//! per step (`rbf::deferred::default_slices`, 9, the default), with N = 1, 3,
//! 27, and with the direct kernel (`UpdateScheme::Direct`, one
//! read-modify-write pass per step), on every other kernel the CPU runs (N = 9), and with `threads` = 2,
//! each on its own copy of the controller and the same recorded
//! inputs; the ratios printed at the end compare the step with the direct
//! kernel and with the network's read-only pass over the same weights (`F̂`
//! alone, both arms: flat weights, and the deferred scheme's layout with
//! nothing pending). Last, every call of the default step and
//! of the direct kernel is timed (20 × 1000 consecutive calls each): median,
//! 99th and 99.9th percentiles, slowest.
//!
//! Also measured, for information: the NN pass alone, the step without the
//! network (mode `u1`), the 90 exps of the RBF factors, and the step with
//! 512 KiB of other memory traffic between steps (as a co-simulation host
//! causes).
//!
//! `cargo bench -p gann -- WORD` runs only the cases whose name contains WORD
//! (and the controller step).

#![allow(clippy::field_reassign_with_default)]

mod common;
mod floor;

use floor::{Buf, FOLD_LHS};
use gann::rbf::deferred::{default_slices, Weights};
use gann::rbf::{Kernel, UpdateScheme};
use gann::{Arm, Controller, Mode, Params};
use nalgebra::Vector3;
use std::hint::black_box;
use testkit::ClosedLoop;

fn main() {
    // Record 4 s of the closed loop (inside the NN domain after ~0.5 s).
    let mut circle = ClosedLoop::circle_task(Controller::new(Params::default()).unwrap());
    let trajectory: Vec<_> = (0..4000).map(|_| circle.step().unwrap()).map(|step| (step.t, step.inputs)).collect();
    let (h, mut c) = (circle.h(), circle.controller);

    // Replay the inside-the-domain part (t ≥ 1 s) through the step.
    let replay = &trajectory[1000..];
    let batch = 1000;
    let rounds = 31;
    let mut cursor = 0usize;
    let mut next_inputs = move || {
        cursor = (cursor + 1) % replay.len();
        &replay[cursor]
    };

    let mut u1 = {
        let mut p = Params::default();
        p.mode = Mode::U1;
        Controller::new(p).unwrap()
    };
    let u1_inputs: Vec<_> = replay.iter().take(batch).cloned().collect();

    // The NN pass alone (both arms), at the factors of one real sample.
    let rbf = *c.rbf();
    let (_, inp) = &replay[0];
    let f = rbf.factors(
        &[inp.q[0][0], inp.q[0][1], inp.q[0][2], 0.1, -0.2, 0.05],
        &[inp.q[0][0], inp.q[0][1], inp.q[0][2], 0.1, 0.2, -0.1, 0.0, 0.1, 0.2],
    );
    let mut nn_w = [c.weights(Arm::Left), c.weights(Arm::Right)];
    let read_w = nn_w.clone();
    // The same weights in the deferred scheme's layout, nothing pending.
    let read_deferred = read_w.each_ref().map(|w| {
        let mut d = Weights::zeros(&rbf);
        d.set(w);
        d
    });

    // A co-simulation host runs other code between two controller steps (the
    // plant, the master): here 512 KiB of other memory traffic, which pushes
    // part of the weights out of L2. Step + traffic minus traffic alone.
    let mut polluted = c.clone();
    let mut polluted_cursor = 0usize;
    let mut other = vec![1.0f64; 1 << 16];
    let mut other_alone = vec![1.0f64; 1 << 16];
    // The same step with the direct kernel (one read-modify-write pass per
    // step) and with the updates deferred over N slices, same inputs.
    let scheme_cases: Vec<(UpdateScheme, Controller)> = std::iter::once(UpdateScheme::Direct)
        .chain([1, 3, 27].map(|slices| UpdateScheme::Deferred { slices }))
        .map(|scheme| {
            let mut ctl = c.clone();
            ctl.set_update_scheme(scheme).unwrap();
            (scheme, ctl)
        })
        .collect();
    // Per kernel: the step (N = 9) on its own copy, the raw read of both
    // arms' weights and the two floors, each on its own buffer.
    let n_weights = 2 * rbf.weight_len();
    let kernels: Vec<Kernel> = Kernel::ALL.into_iter().rev().filter(|k| k.available()).collect();
    let kernel_cases: Vec<_> = kernels
        .iter()
        .map(|&kernel| {
            let mut ctl = c.clone();
            assert!(ctl.rbf_mut().set_kernel(kernel));
            (kernel, ctl, Buf::new(n_weights, 0, 0.001f64), Buf::new(n_weights, 0, 0.001f64))
        })
        .collect();
    // Both arms' passes on two cores (`threads` = 2), recorded alike: the
    // same state bit for bit.
    let mut parallel = {
        let p = Params { threads: 2, ..Params::default() };
        let mut circle = ClosedLoop::circle_task(Controller::new(p).unwrap());
        for _ in 0..trajectory.len() {
            circle.step().unwrap();
        }
        circle.controller
    };
    // Every call timed (same inputs): the spread of the step.
    let mut spread = [c.clone(), c.clone()];
    spread[1].set_update_scheme(UpdateScheme::Direct).unwrap();
    let mut cases = common::Cases::default();
    cases.add(&format!("controller step, both arms (gann, N = {})", default_slices(3)), |_k| {
        let (t, inputs) = next_inputs();
        black_box(c.step(black_box(inputs), *t, h).unwrap());
    });
    for (scheme, mut ctl) in scheme_cases {
        let mut cur = 0usize;
        let name = match scheme {
            UpdateScheme::Direct => "  step, direct kernel".to_string(),
            UpdateScheme::Deferred { slices } => format!("  step, deferred, N = {slices}"),
        };
        cases.add(&name, move |_k| {
            cur = (cur + 1) % replay.len();
            let (t, inputs) = &replay[cur];
            black_box(ctl.step(black_box(inputs), *t, h).unwrap());
        });
    }
    for (kernel, mut ctl, mut read, mut fold) in kernel_cases {
        let name = kernel.name();
        let mut cur = 0usize;
        cases.add(&format!("  {name}: step, N = {}", default_slices(3)), move |_k| {
            cur = (cur + 1) % replay.len();
            let (t, inputs) = &replay[cur];
            black_box(ctl.step(black_box(inputs), *t, h).unwrap());
        });
        cases.add(&format!("  {name}: raw read of the weights"), move |_k| {
            black_box(raw_read(kernel, black_box(read.slice())));
        });
        cases.add(&format!("  {name}: read + fold floor"), move |_k| {
            black_box(read_fold(kernel, fold.slice()));
        });
        cases.add(&format!("  {name}: arithmetic floor (2 multiply-adds per weight)"), move |_k| {
            black_box(arithmetic(kernel, 2 * n_weights));
        });
    }
    let mut parallel_cursor = 0usize;
    cases.add("  step, threads = 2", move |_k| {
        parallel_cursor = (parallel_cursor + 1) % replay.len();
        let (t, inputs) = &replay[parallel_cursor];
        black_box(parallel.step(black_box(inputs), *t, h).unwrap());
    });
    cases.add("  step + 512 KiB of other traffic", move |_k| {
        polluted_cursor = (polluted_cursor + 1) % replay.len();
        let (t, inputs) = &replay[polluted_cursor];
        black_box(polluted.step(black_box(inputs), *t, h).unwrap());
        for x in other.iter_mut().step_by(8) {
            *x += 1.0;
        }
        black_box(&other);
    });
    cases.add("  512 KiB of other traffic alone", move |_k| {
        for x in other_alone.iter_mut().step_by(8) {
            *x += 1.0;
        }
        black_box(&other_alone);
    });
    cases.add("  of which the NN pass alone (both arms)", |k| {
        let g = Vector3::new(1e-9, -2e-9, 1e-9) * (k % 7) as f64;
        for w in &mut nn_w {
            black_box(rbf.output_and_update(black_box(&f), &mut w[..], 0.999_98, &g));
        }
    });
    cases.add("  step without the network (mode u1)", |k| {
        let (t, inputs) = &u1_inputs[k % u1_inputs.len()];
        black_box(u1.step(black_box(inputs), *t, h).unwrap());
    });
    cases.add("  the RBF factors (2 × 45 exps)", |k| {
        let (_, inp) = &u1_inputs[k % u1_inputs.len()];
        for i in 0..2 {
            let (q, qd) = (inp.q[i], inp.qd[i]);
            black_box(rbf.factors(
                black_box(&[q[0], q[1], q[2], qd[0], qd[1], qd[2]]),
                black_box(&[q[0], q[1], q[2], qd[0], qd[1], qd[2], 0.1, 0.2, 0.3]),
            ));
        }
    });
    cases.add("  the network's read-only pass (F̂, both arms)", |_k| {
        for w in &read_w {
            black_box(rbf.output(black_box(&f), &w[..]));
        }
    });
    cases.add("  the read-only pass, deferred weights (both arms)", |_k| {
        for w in &read_deferred {
            black_box(rbf.output(black_box(&f), w));
        }
    });

    cases.filter_by_argument(1);
    println!(
        "both weight matrices: {} f64 = {:.0} KiB",
        2 * rbf.weight_len(),
        2.0 * rbf.weight_len() as f64 * 8.0 / 1024.0
    );
    let medians = cases.run(rounds, batch);
    let step = medians[0].1;
    for (name, m) in &medians[1..] {
        if name.contains("direct kernel") || name.contains("read-only") {
            println!("step / {:<44} = {:.2}", name.trim(), step / m);
        }
    }
    let median = |name: &str| common::median(&medians, name);
    if let Some(parallel) = median("step, threads = 2") {
        println!("step, threads = 2 / threads = 1 = {:.2}", parallel / step);
    }
    println!("L2 per core: {}; both arms' weights: {:.0} KiB", l2_size(), n_weights as f64 * 8.0 / 1024.0);
    println!(
        "kernel    step (µs)  raw read  read + fold  arithmetic  step / raw read  step / (read + fold)  step / max(raw read, arithmetic)  target"
    );
    for kernel in kernels {
        let name = kernel.name();
        let parts = [
            median(&format!("{name}: step, N = {}", default_slices(3))),
            median(&format!("{name}: raw read of the weights")),
            median(&format!("{name}: read + fold floor")),
            median(&format!("{name}: arithmetic floor (2 multiply-adds per weight)")),
        ];
        if let [Some(step), Some(read), Some(fold), Some(arithmetic)] = parts {
            let target = if kernel == Kernel::Portable { "≤ 2.5× raw read" } else { "≤ 1.5× raw read" };
            println!(
                "{name:<9} {step:9.2} {read:9.2} {fold:12.2} {arithmetic:11.2} {:16.2} {:21.2} {:33.2}  {target}",
                step / read,
                step / fold,
                step / read.max(arithmetic)
            );
        }
    }
    // Rounds of 1000 consecutive calls of each (its weights stay in L2), alternating.
    let mut times = [Vec::new(), Vec::new()];
    for round in 0..20 {
        for (ctl, times) in spread.iter_mut().zip(&mut times) {
            for k in 0..1000 {
                let (t, inputs) = &replay[(1000 * round + k) % replay.len()];
                let start = std::time::Instant::now();
                black_box(ctl.step(black_box(inputs), *t, h).unwrap());
                times.push(start.elapsed().as_secs_f64() * 1e6);
            }
        }
    }
    let names = [format!("deferred, N = {}", default_slices(3)), "direct kernel".to_string()];
    for (name, times) in names.iter().zip(&mut times) {
        times.sort_by(f64::total_cmp);
        let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
        println!(
            "every call timed, {name:<18} median {:6.2} µs, 99th percentile {:6.2}, 99.9th {:6.2}, slowest {:6.2}",
            at(0.5),
            at(0.99),
            at(0.999),
            at(1.0)
        );
    }
}

/// The raw read of `w` (`Σ w`) at `kernel`'s vector width.
fn raw_read(kernel: Kernel, w: &[f64]) -> f64 {
    match kernel {
        // SAFETY: the kernel is available, so is its instruction set.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512 => unsafe { floor::read_avx512(w) },
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2Fma => unsafe { floor::read_avx2(w) },
        _ => floor::read_portable(w),
    }
}

/// The read + fold floor over `w` at `kernel`'s vector width.
fn read_fold(kernel: Kernel, w: &mut [f64]) -> f64 {
    match kernel {
        // SAFETY: the kernel is available, so is its instruction set.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512 => unsafe { floor::read_fold_avx512(w, &FOLD_LHS) },
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2Fma => unsafe { floor::read_fold_avx2::<1, false>(w, &FOLD_LHS) },
        _ => floor::read_fold_portable(w, &FOLD_LHS),
    }
}

/// The arithmetic floor: `values` multiply-adds at `kernel`'s vector width
/// and peak rate (registers only).
fn arithmetic(kernel: Kernel, values: usize) -> f64 {
    let x = black_box(0.999_999);
    match kernel {
        // SAFETY: the kernel is available, so is its instruction set.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512 => unsafe { floor::fma_avx512(values / 8, x) },
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2Fma => unsafe { floor::fma_avx2(values / 4, x) },
        _ => floor::madd_portable(values, x),
    }
}

/// The size of core 0's L2 as the OS reports it (Linux), or "unknown".
fn l2_size() -> String {
    std::fs::read_to_string("/sys/devices/system/cpu/cpu0/cache/index2/size")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into())
}
