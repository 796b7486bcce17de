//! `threads` = 2: the right arm's network pass on a second core.
//!
//! One [`ArmWorker`] per controller: a thread started when the controller is
//! built and joined when it is dropped (no thread is created per step, and a
//! step allocates nothing). [`ArmWorker::run`] posts one arm's
//! `output_and_update` to the worker, runs the other arm's on the calling
//! thread and then takes the posted job back and runs it itself if the
//! worker has not started it (a worker that is not on a core, on a loaded
//! machine, costs the step nothing beyond one thread's time), or waits for
//! it. After [`MISSES`] jobs in a row taken back, the next [`BACKOFF`] steps
//! run both arms on the calling thread without posting: on a machine whose
//! cores are busy the worker then parks instead of competing for a core. After each job, and after being woken, the worker spins on its job
//! word for [`SPIN`] (a co-simulation's next step comes within that time),
//! then parks; a parked worker is woken by the next post. On Linux the
//! worker keeps off the core the caller last posted from (the scheduler
//! tends to put a woken thread beside its waker, where the two would take
//! turns on one core). Both arms run the code they run with one thread, on
//! their own weights, on whichever thread: the results are bit-identical.

use crate::rbf::{Factors, Rbf, Weights};
use nalgebra::Vector3;
use std::cell::{Cell, UnsafeCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicI32, AtomicU8, Ordering};
use std::sync::Arc;
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// How long the worker polls for the next job before it parks.
pub const SPIN: Duration = Duration::from_micros(250);
/// Jobs taken back in a row after which the caller stops posting for [`BACKOFF`] steps.
pub const MISSES: u32 = 4;
/// Steps run on the calling thread alone after [`MISSES`] jobs taken back in a row.
pub const BACKOFF: u32 = 1000;

const IDLE: u8 = 0;
const POSTED: u8 = 1;
const RUNNING: u8 = 2;
const DONE: u8 = 3;
const FAILED: u8 = 4;
const EXIT: u8 = 5;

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
    /// The CPU the caller last posted from (−1: unknown).
    caller_cpu: AtomicI32,
    job: UnsafeCell<Job>,
}

// SAFETY: `job` has one user at a time, handed over by `state`: the caller
// writes it before storing POSTED (Release); the worker uses it only after
// it turned POSTED into RUNNING (Acquire) and until it stores DONE or FAILED
// (Release), and the caller reads it after loading that (Acquire); a job the
// caller took back (POSTED into IDLE) the worker never touches. Its pointers
// are valid for as long as the worker may use them: `run` returns only after
// taking the job back or loading DONE or FAILED.
unsafe impl Sync for Shared {}
// SAFETY: as for `Sync`: one user of `job` at a time, handed over by `state`.
unsafe impl Send for Shared {}

/// The persistent worker thread of a controller with `threads` = 2.
pub struct ArmWorker {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
    /// Jobs taken back in a row; steps left without posting.
    missed: Cell<u32>,
    backoff: Cell<u32>,
}

impl ArmWorker {
    /// Start the worker thread.
    pub fn start() -> std::io::Result<ArmWorker> {
        let shared = Arc::new(Shared {
            state: AtomicU8::new(IDLE),
            caller_cpu: AtomicI32::new(-1),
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
        Ok(ArmWorker { shared, thread: Some(thread), missed: Cell::new(0), backoff: Cell::new(0) })
    }

    /// `rbf.output_and_update(factors, weights, decay, gain)` on the worker
    /// (or here, if the worker has not started it when `here` is done) while
    /// `here` runs on this thread; both results. Panics (after the worker
    /// has finished) if the worker's pass panicked.
    pub fn run<R>(
        &self,
        rbf: &Rbf,
        factors: &Factors,
        weights: &mut Weights,
        decay: f64,
        gain: &Vector3<f64>,
        here: impl FnOnce() -> R,
    ) -> (R, Vector3<f64>) {
        if self.backoff.get() > 0 {
            self.backoff.set(self.backoff.get() - 1);
            return (here(), rbf.output_and_update(factors, weights, decay, gain));
        }
        let s = &*self.shared;
        // SAFETY: the worker is idle (every `run` ends the job it posts), so nobody else uses `job`.
        unsafe {
            *s.job.get() = Job { rbf, factors, weights: &mut *weights, decay, gain: *gain, f_hat: Vector3::zeros() };
        }
        s.caller_cpu.store(placement::current_cpu(), Ordering::Relaxed);
        s.state.store(POSTED, Ordering::Release);
        if let Some(t) = &self.thread {
            t.thread().unpark();
        }
        // Ends the job even if `here` panics: its pointers are ours.
        let end = End(s);
        let mine = here();
        let theirs = match end.finish() {
            // Not started: the worker will not touch it, so `weights` is ours again.
            IDLE => {
                self.missed.set(self.missed.get() + 1);
                if self.missed.get() >= MISSES {
                    self.missed.set(0);
                    self.backoff.set(BACKOFF);
                }
                rbf.output_and_update(factors, weights, decay, gain)
            }
            DONE => {
                self.missed.set(0);
                // SAFETY: the worker stored DONE (loaded with Acquire) and no longer uses `job`.
                unsafe { (*s.job.get()).f_hat }
            }
            _ => panic!("the worker thread's network pass panicked"),
        };
        (mine, theirs)
    }
}

/// Ends the posted job (also when dropped by a panic): takes it back if the
/// worker has not started it, else waits for the worker.
struct End<'a>(&'a Shared);

impl End<'_> {
    /// IDLE: taken back; DONE or FAILED: the worker's outcome.
    fn finish(self) -> u8 {
        let state = self.end();
        std::mem::forget(self);
        state
    }

    fn end(&self) -> u8 {
        let state = &self.0.state;
        if state.compare_exchange(POSTED, IDLE, Ordering::Acquire, Ordering::Relaxed).is_ok() {
            return IDLE;
        }
        loop {
            let now = state.load(Ordering::Acquire);
            if now == DONE || now == FAILED {
                state.store(IDLE, Ordering::Relaxed);
                return now;
            }
            // The worker runs the job (a few µs): spin, keeping this core.
            std::hint::spin_loop();
        }
    }
}

impl Drop for End<'_> {
    fn drop(&mut self) {
        self.end();
    }
}

/// The worker's loop: run each posted job it gets to first; spin for [`SPIN`]
/// after the last one (or a wake-up), then park; stay off the caller's CPU.
fn serve(s: &Shared) {
    let mut place = placement::Placement::new();
    let mut last = Instant::now();
    let mut polls = 0u32;
    loop {
        match s.state.load(Ordering::Relaxed) {
            POSTED => {
                if s.state.compare_exchange(POSTED, RUNNING, Ordering::Acquire, Ordering::Relaxed).is_err() {
                    continue; // taken back
                }
                // SAFETY: RUNNING hands `job` and what its pointers name to this thread (see `Shared`).
                let job = unsafe { &mut *s.job.get() };
                // SAFETY: as above: the job's pointers are this thread's until it stores DONE or FAILED.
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
                place.avoid(s.caller_cpu.load(Ordering::Relaxed));
                last = Instant::now();
            }
            EXIT => return,
            _ if last.elapsed() < SPIN => {
                polls = polls.wrapping_add(1);
                if polls.is_multiple_of(64) {
                    place.avoid(s.caller_cpu.load(Ordering::Relaxed));
                }
                // Polls without holding the core against other runnable threads.
                thread::yield_now();
            }
            _ => {
                thread::park();
                last = Instant::now();
            }
        }
    }
}

/// Where the worker runs: off the caller's CPU (Linux; elsewhere the scheduler decides).
mod placement {
    /// The CPU this thread runs on (−1: unknown).
    #[cfg(target_os = "linux")]
    pub fn current_cpu() -> i32 {
        // SAFETY: no arguments, no memory.
        unsafe { libc::sched_getcpu() }
    }

    /// The CPUs the worker may use (its affinity when it started) and the one it avoids.
    #[cfg(target_os = "linux")]
    pub struct Placement {
        allowed: Option<libc::cpu_set_t>,
        avoided: i32,
    }

    #[cfg(target_os = "linux")]
    impl Placement {
        pub fn new() -> Placement {
            // SAFETY: a zeroed cpu_set_t is a valid empty set; the call writes at most its size.
            let mut set: libc::cpu_set_t = unsafe { std::mem::zeroed() };
            // SAFETY: `set` is a valid cpu_set_t of the size passed.
            let got = unsafe { libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) };
            Placement { allowed: (got == 0).then_some(set), avoided: -1 }
        }

        /// If this thread runs on `cpu` (the caller's), restrict it to its other allowed CPUs.
        pub fn avoid(&mut self, cpu: i32) {
            let Some(allowed) = self.allowed else { return };
            if cpu < 0 || cpu == self.avoided || current_cpu() != cpu {
                return;
            }
            let mut set = allowed;
            // SAFETY: `cpu` is a CPU number the kernel reported (< CPU_SETSIZE); the calls
            // read or write only `set`.
            unsafe {
                libc::CPU_CLR(cpu as usize, &mut set);
                if libc::CPU_COUNT(&set) > 0
                    && libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0
                {
                    self.avoided = cpu;
                }
            }
        }
    }

    #[cfg(not(target_os = "linux"))]
    pub fn current_cpu() -> i32 {
        -1
    }

    #[cfg(not(target_os = "linux"))]
    pub struct Placement;

    #[cfg(not(target_os = "linux"))]
    impl Placement {
        pub fn new() -> Placement {
            Placement
        }

        pub fn avoid(&mut self, _cpu: i32) {}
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
