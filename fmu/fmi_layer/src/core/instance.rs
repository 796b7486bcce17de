//! The instance behind an `fmi2Component` / `fmi3Instance`, and the tagged
//! pointers the importer holds (instances and saved FMU states).

use super::machine::{Api, State};
use crate::bytes::fnv1a64;
use crate::declaration::guid;
use crate::guards;
use crate::log::Logger;
use crate::model::{Model, Restoring};
use libc::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Everything but the model that a reset restarts and an FMU state saves.
pub(crate) struct Run {
    pub(crate) state: State,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// The current communication point.
    pub(crate) time: f64,
    /// `values[vr]`: every variable, Integer as a whole number, Boolean 0/1.
    pub(crate) values: Vec<f64>,
}

impl Run {
    /// What a model's `deserialize` checks its state against.
    pub(crate) fn restoring(&self) -> Restoring {
        let initialized = matches!(self.state, State::StepComplete | State::Terminated);
        Restoring { start_time: self.start_time, time: self.time, initialized }
    }

    /// After instantiation: start values, start time 0, no stop time.
    fn new<M: Model>() -> Run {
        Run { state: State::Instantiated, start_time: 0.0, stop_time: None, time: 0.0, values: start_values::<M>() }
    }
}

/// The start values of every scalar, value reference = index.
pub fn start_values<M: Model>() -> Vec<f64> {
    M::VARIABLES.iter().flat_map(|v| (0..v.size).map(v.start)).collect()
}

/// `salt` mixed with the model identifier: tags the memory of one kind of object
/// of one model, so that a pointer of another kind or model is rejected.
pub(crate) fn magic<M: Model>(salt: &[u8; 8]) -> u64 {
    u64::from_le_bytes(*salt) ^ fnv1a64(M::MODEL_IDENTIFIER.as_bytes())
}

fn salt(api: Api) -> &'static [u8; 8] {
    match api {
        Api::Fmi2 => b"fmi2inst",
        Api::Fmi3 => b"fmi3inst",
    }
}

/// The `#[repr(C)]` `T` behind `p` if its first field (a `u64`) is `magic`.
///
/// # Safety
/// A non-null, aligned `p` must point to at least 8 readable bytes, and to a
/// live `T` if they hold `magic`.
pub(crate) unsafe fn tagged<'a, T>(p: *mut c_void, magic: u64) -> Option<&'a mut T> {
    let p = p.cast::<T>();
    // SAFETY: per the contract above: 8 readable bytes behind a non-null,
    // aligned `p`, and a live `T` when they hold `magic`.
    (!p.is_null() && p.is_aligned() && unsafe { p.cast::<u64>().read() } == magic).then(|| unsafe { &mut *p })
}

/// An FMU instance; `Box::into_raw` of it is the `fmi2Component`.
#[repr(C)]
pub(crate) struct Instance<M: Model> {
    /// `magic::<M>(salt(api))` while alive (first field: read by [`tagged`]).
    magic: u64,
    pub(crate) run: Run,
    pub(crate) model: M,
    pub(crate) log: Logger,
    /// [`guid`] of `M`, computed once at instantiation.
    pub(crate) guid: String,
    /// The values before the current step (allocated once).
    prior: Vec<f64>,
}

/// Compiles only if instances may move between threads.
fn _instance_is_send<M: Model>(inst: Instance<M>) -> impl Send {
    inst
}

impl<M: Model> Instance<M> {
    pub(crate) fn into_raw(model: M, log: Logger, api: Api) -> *mut c_void {
        let inst = Instance {
            magic: magic::<M>(salt(api)),
            run: Run::new::<M>(),
            model,
            log,
            guid: guid::<M>(),
            prior: vec![0.0; M::scalars().len()],
        };
        Box::into_raw(Box::new(inst)).cast()
    }

    /// The live instance behind `c`, or `None` (null or foreign pointer).
    ///
    /// # Safety
    /// `c` is null or a pointer the importer got from an instantiate
    /// function (of any FMU), not used concurrently.
    pub(crate) unsafe fn from_ptr<'a>(c: *mut c_void, api: Api) -> Option<&'a mut Self> {
        // SAFETY: an instance pointer starts with its `u64` magic (`repr(C)`).
        unsafe { tagged(c, magic::<M>(salt(api))) }
    }

    /// Drops the instance behind `c`, logging `name` (a panic in the
    /// model's `Drop` is swallowed: there is nobody left to report it to).
    ///
    /// # Safety
    /// As [`Self::from_ptr`]; `c` is not used afterwards.
    pub(crate) unsafe fn free(c: *mut c_void, api: Api, name: &str) {
        // SAFETY: per this function's contract.
        if let Some(inst) = unsafe { Self::from_ptr(c, api) } {
            inst.log.call(name, format_args!(""));
            inst.magic = 0;
            // SAFETY: `inst` came from `Box::into_raw` in `into_raw`.
            let inst = unsafe { Box::from_raw(inst) };
            let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
        }
    }

    /// A fresh model and run; logging settings are kept.
    pub(crate) fn reset(&mut self) {
        self.model = M::new();
        self.run = Run::new::<M>();
    }

    /// [`Model::initialize`] under the output guard: if it succeeds but
    /// leaves an output non-finite, the whole instance is put back as it was
    /// (a save and restore: initialization happens once) and the guard's
    /// message is the error.
    pub(crate) fn guarded_initialize(&mut self) -> Result<(), String> {
        let before = self.save();
        let run = &mut self.run;
        self.model.initialize(&mut run.values, run.start_time, &mut self.log)?;
        if let Err(message) = guards::non_finite_output::<M>(&self.run.values, false) {
            self.restore(&before).map_err(|e| format!("{message}; restoring the instance failed: {e}"))?;
            return Err(message);
        }
        Ok(())
    }

    /// [`Model::do_step`] under the output guard. The model must return
    /// `Err` rather than write a non-finite output; if it does not, the
    /// outputs are put back, but its internal state has advanced and a
    /// per-step snapshot of it would cost as much as the step, so the
    /// instance enters state error (reset, restore, get, free).
    pub(crate) fn guarded_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.prior.copy_from_slice(&self.run.values);
        self.model.do_step(&mut self.run.values, t, h, &mut self.log)?;
        if let Err(message) = guards::non_finite_output::<M>(&self.run.values, true) {
            self.run.values.copy_from_slice(&self.prior);
            self.run.state = State::Error;
            return Err(format!(
                "{message}; the model cannot undo the step: the instance is in state error \
                 (reset, set FMU state, get and free instance are allowed)"
            ));
        }
        Ok(())
    }
}

/// For Rust tests: the message of the last error or fatal status of the
/// instance behind `c` (`None` if there was none or `c` is not an instance).
///
/// # Safety
/// `c` is null or an instance pointer of any FMU, not used by another
/// thread meanwhile.
pub unsafe fn last_error<M: Model>(c: *mut c_void) -> Option<String> {
    // SAFETY: per this function's contract.
    unsafe { Instance::<M>::from_ptr(c, Api::Fmi2).or_else(|| Instance::<M>::from_ptr(c, Api::Fmi3)) }?
        .log
        .last_error
        .clone()
}
