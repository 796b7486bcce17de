//! `threads` = 2 (the right arm's network pass on a worker thread) against
//! `threads` = 1: bit-identical outputs and weights along the closed-loop
//! circle, on every kernel this CPU runs and with the direct kernel; copies
//! and many controllers at once start and join their own workers.

mod common;

use gann::rbf::{deferred::default_slices, UpdateScheme};
use gann::{Arm, Controller, Params};
use testkit::ClosedLoop;

fn with_threads(threads: usize) -> Controller {
    Controller::new(Params { threads, ..Params::default() }).unwrap()
}

#[test]
fn two_threads_give_the_results_of_one_bit_for_bit() {
    for kernel in common::kernels() {
        for scheme in [UpdateScheme::Deferred { slices: default_slices(3) }, UpdateScheme::Direct] {
            let mut loops = [1, 2].map(|threads| {
                let mut c = with_threads(threads);
                assert!(c.rbf_mut().set_kernel(kernel));
                c.set_update_scheme(scheme).unwrap();
                ClosedLoop::circle_task(c)
            });
            for k in 0..1500 {
                let [one, two] = &mut loops;
                let (a, b) = (one.step().unwrap(), two.step().unwrap());
                assert_eq!(a.outputs, b.outputs, "{kernel:?}, {scheme:?}, step {k}");
            }
            for arm in Arm::BOTH {
                let w = loops.each_ref().map(|l| l.controller.weights(arm));
                assert!(
                    w[0].iter().zip(&w[1]).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{kernel:?} {scheme:?} {arm:?}"
                );
            }
        }
    }
}

#[test]
fn copies_and_many_controllers_have_their_own_workers() {
    let mut base = ClosedLoop::circle_task(with_threads(2));
    for _ in 0..200 {
        base.step().unwrap();
    }
    // A copy continues exactly as the original, each on its own worker.
    let mut copy = base.controller.clone();
    let mut many: Vec<Controller> = (0..32).map(|_| with_threads(2)).collect();
    let inputs = base.inputs();
    for c in &mut many {
        c.step(&inputs, base.time(), base.h()).unwrap();
    }
    drop(many);
    for _ in 0..200 {
        let step = base.step().unwrap();
        assert_eq!(copy.step(&step.inputs, step.t, base.h()).unwrap(), step.outputs);
    }
}

#[test]
fn threads_other_than_1_or_2_are_refused() {
    for threads in [0, 3] {
        let err = Controller::new(Params { threads, ..Params::default() }).unwrap_err().to_string();
        assert!(err.contains("threads"), "{err}");
    }
}
