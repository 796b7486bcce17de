//! The guarded call of an FMI function on an instance: the pointer and the
//! state checked, the call logged, the body run with its errors logged and
//! its panics caught (a panic never crosses the C boundary).

use super::instance::Instance;
use super::machine::{Api, State};
use crate::ffi::fmi2Status;
use crate::model::Model;
use libc::c_void;
use std::any::Any;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

fn panic_message(payload: &(dyn Any + Send)) -> &str {
    match (payload.downcast_ref::<&str>(), payload.downcast_ref::<String>()) {
        (Some(s), _) => s,
        (_, Some(s)) => s,
        _ => "(no message)",
    }
}

/// The outcome of `catch_unwind(f)` in FMI function `name`, where `f` returns
/// `Err(message)` on failure: the value, or the status to return with the
/// message to log (`fmi2Error`, or `fmi2Fatal` after a panic).
pub(crate) fn outcome<T>(name: &str, r: std::thread::Result<Result<T, String>>) -> Result<T, (fmi2Status, String)> {
    match r {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(message)) => Err((fmi2Status::fmi2Error, format!("{name}: {message}"))),
        Err(payload) => Err((fmi2Status::fmi2Fatal, format!("{name}: panic: {}", panic_message(&*payload)))),
    }
}

/// Runs FMI function `name` of `api` on the instance behind `c`: null or
/// foreign `c` → `fmi2Error` (nothing to log to); logs the call
/// (`logCalls`); a state outside the bit set `allowed` → `fmi2Error`; then
/// `body`, whose `Err(message)` is logged and returned as `fmi2Error`, and
/// whose panic (the model's or the layer's) is logged, puts the instance in
/// state fatal and returns `fmi2Fatal`. `body` must change nothing when it
/// returns `Err`.
///
/// # Safety
/// As [`Instance::from_ptr`], plus what `body` needs.
pub(crate) unsafe fn call<M: Model>(
    api: Api,
    c: *mut c_void,
    name: &str,
    allowed: u8,
    args: fmt::Arguments,
    body: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, String>,
) -> fmi2Status {
    // SAFETY: `c` is null or an instance pointer, per this function's contract.
    let Some(inst) = (unsafe { Instance::<M>::from_ptr(c, api) }) else {
        return fmi2Status::fmi2Error;
    };
    inst.log.call(name, args);
    let state = inst.run.state;
    if state as u8 & allowed == 0 {
        inst.log.error(fmi2Status::fmi2Error, format!("{name} is not allowed in state {state}"));
        return fmi2Status::fmi2Error;
    }
    match outcome(name, catch_unwind(AssertUnwindSafe(|| body(&mut *inst)))) {
        Ok(status) => status,
        Err((status, message)) => {
            if status == fmi2Status::fmi2Fatal {
                inst.run.state = State::Fatal;
            }
            inst.log.error(status, message);
            status
        }
    }
}
