//! `threads` = 2: the right arm's network pass on a second core.
//!
//! One [`ArmWorker`] per controller: a thread started when the controller is
//! built and joined when it is dropped (no thread is created per step, and a
//! step allocates nothing). [`ArmWorker::run`] hands the worker one arm's
//! `output_and_update`, runs the other arm's on the calling thread and waits
//! for the worker: two atomic stores and a spin. After each job the worker
//! spins on its job word for [`SPIN`] (a co-simulation's next step comes
//! within that time), then parks; a parked worker costs one futex wake-up.
//! Both arms run the code they run with one thread, on their own weights,
//! so the results are bit-identical.

use crate::rbf::{Factors, Rbf, Weights};
use nalgebra::Vector3;
use std::cell::UnsafeCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// How long the worker spins for the next job before it parks.
pub const SPIN: Duration = Duration::from_micros(250);

const IDLE: u8 = 0;
const POSTED: u8 = 1;
const DONE: u8 = 2;
const FAILED: u8 = 3;
const EXIT: u8 = 4;

/// One arm's network pass: the arguments of [`Rbf::output_and_update`] and its result.
struct Job {
    rbf: *const Rbf,
    factors: *const Factors,
    weights: *mut Weights,
    decay: f64,
    gain: Vector3<f64>,
    f_hat: Vector3<f64>,
}

struct Shared {
    state: AtomicU8,
    job: UnsafeCell<Job>,
}

// SAFETY: `job` has one user at a time, handed over by `state`: the caller
// writes it before storing POSTED (Release), the worker uses it between
// loading POSTED (Acquire) and storing DONE or FAILED (Release), and the
// caller reads it after loading that (Acquire). Its pointers are valid for as
// long as the worker may use them: `run` returns only after DONE or FAILED.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

/// The persistent worker thread of a controller with `threads` = 2.
pub struct ArmWorker {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl ArmWorker {
    /// Start the worker thread.
    pub fn start() -> std::io::Result<ArmWorker> {
        let shared = Arc::new(Shared {
            state: AtomicU8::new(IDLE),
            job: UnsafeCell::new(Job {
                rbf: std::ptr::null(),
                factors: std::ptr::null(),
                weights: std::ptr::null_mut(),
                decay: 0.0,
                gain: Vector3::zeros(),
                f_hat: Vector3::zeros(),
            }),
        });
        let theirs = Arc::clone(&shared);
        let thread = thread::Builder::new().name("gann-arm".into()).spawn(move || serve(&theirs))?;
        Ok(ArmWorker { shared, thread: Some(thread) })
    }

    /// `rbf.output_and_update(factors, weights, decay, gain)` on the worker
    /// while `here` runs on this thread; both results. Panics (after the
    /// worker has finished) if the worker's pass panicked.
    pub fn run<R>(
        &self,
        rbf: &Rbf,
        factors: &Factors,
        weights: &mut Weights,
        decay: f64,
        gain: &Vector3<f64>,
        here: impl FnOnce() -> R,
    ) -> (R, Vector3<f64>) {
        let s = &*self.shared;
        // SAFETY: the worker is idle (every `run` waits for it), so nobody else uses `job`.
        unsafe {
            *s.job.get() = Job { rbf, factors, weights, decay, gain: *gain, f_hat: Vector3::zeros() };
        }
        s.state.store(POSTED, Ordering::Release);
        if let Some(t) = &self.thread {
            t.thread().unpark();
        }
        // Waits for the worker even if `here` panics: its pointers are ours.
        let wait = Wait(s);
        let mine = here();
        let failed = wait.finish();
        assert!(!failed, "the worker thread's network pass panicked");
        // SAFETY: the worker stored DONE (Acquire in `finish`) and no longer uses `job`.
        (mine, unsafe { (*s.job.get()).f_hat })
    }
}

/// Spins until the worker has finished the posted job (also when dropped by a panic).
struct Wait<'a>(&'a Shared);

impl Wait<'_> {
    /// The job failed.
    fn finish(self) -> bool {
        let (shared, state) = (self.0, self.wait());
        std::mem::forget(self);
        shared.state.store(IDLE, Ordering::Relaxed);
        state == FAILED
    }

    fn wait(&self) -> u8 {
        loop {
            let state = self.0.state.load(Ordering::Acquire);
            if state != POSTED {
                return state;
            }
            std::hint::spin_loop();
        }
    }
}

impl Drop for Wait<'_> {
    fn drop(&mut self) {
        self.wait();
        self.0.state.store(IDLE, Ordering::Relaxed);
    }
}

/// The worker's loop: run each posted job; spin for [`SPIN`] after it, then park.
fn serve(s: &Shared) {
    let mut last = Instant::now();
    loop {
        match s.state.load(Ordering::Acquire) {
            POSTED => {
                // SAFETY: POSTED hands `job` and what its pointers name to this thread (see `Shared`).
                let job = unsafe { &mut *s.job.get() };
                let pass = catch_unwind(AssertUnwindSafe(|| unsafe {
                    (*job.rbf).output_and_update(&*job.factors, &mut *job.weights, job.decay, &job.gain)
                }));
                let next = match pass {
                    Ok(f_hat) => {
                        job.f_hat = f_hat;
                        DONE
                    }
                    Err(_) => FAILED,
                };
                s.state.store(next, Ordering::Release);
                last = Instant::now();
            }
            EXIT => return,
            _ if last.elapsed() < SPIN => std::hint::spin_loop(),
            _ => thread::park(),
        }
    }
}

impl Drop for ArmWorker {
    fn drop(&mut self) {
        self.shared.state.store(EXIT, Ordering::Release);
        if let Some(t) = self.thread.take() {
            t.thread().unpark();
            // The worker catches its panics; a join error leaves nothing to clean up.
            let _ = t.join();
        }
    }
}

/// A copy has its own worker thread.
impl Clone for ArmWorker {
    fn clone(&self) -> ArmWorker {
        ArmWorker::start().expect("cannot start the worker thread of a copy of a controller with threads = 2")
    }
}

impl std::fmt::Debug for ArmWorker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ArmWorker")
    }
}
