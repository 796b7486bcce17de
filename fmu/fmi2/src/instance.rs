//! The instance behind an `fmi2Component`, the guarded call of an FMI
//! function on it, and the serialized FMU state.

use crate::bytes::{fnv1a64, Reader, Writer};
use crate::description::guid;
use crate::ffi::{fmi2Component, fmi2FMUstate, fmi2Status};
use crate::guards;
use crate::log::Logger;
use crate::model::{Model, Restoring};
use std::any::Any;
use std::ffi::c_void;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The FMI 2.0 co-simulation states that can occur. `stepInProgress` and
/// `stepCanceled` need an asynchronous `fmi2DoStep`; `stepFailed` follows an
/// `fmi2Discard` from `fmi2DoStep`, which this layer never returns. A call
/// that returns `fmi2Error` changes nothing (so the instance stays usable
/// where the standard would only allow reset, restore, get or free), with
/// one exception: `error` is entered when a model's `do_step` succeeded but
/// left an output non-finite (a breach of the [`Model`] contract that the
/// layer cannot undo, see [`Instance::guarded_step`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    Terminated = 8,
    /// After a panic: only `fmi2FreeInstance` is allowed.
    Fatal = 16,
    /// After a step left an output non-finite: reset, restore, get, free.
    Error = 32,
}

impl State {
    /// Decodes `state as u32` of a saved state (never `Fatal`).
    fn from_code(code: u32) -> Result<State, String> {
        [State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated]
            .into_iter()
            .find(|&s| s as u32 == code)
            .ok_or_else(|| format!("serialized FMU state corrupt: machine state code {code}"))
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::Terminated => "terminated",
            State::Fatal => "fatal",
            State::Error => "error",
        })
    }
}

/// Everything but the model that `fmi2Reset` restarts and an FMU state saves.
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
    fn restoring(&self) -> Restoring {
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
fn magic<M: Model>(salt: &[u8; 8]) -> u64 {
    u64::from_le_bytes(*salt) ^ fnv1a64(M::MODEL_IDENTIFIER.as_bytes())
}
/// Which C API made an instance: its functions accept only their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Api {
    Fmi2,
    Fmi3,
}

impl Api {
    fn salt(self) -> &'static [u8; 8] {
        match self {
            Api::Fmi2 => b"fmi2inst",
            Api::Fmi3 => b"fmi3inst",
        }
    }
}
const SNAPSHOT: &[u8; 8] = b"fmi2snap";

/// The `#[repr(C)]` `T` behind `p` if its first field (a `u64`) is `magic`.
///
/// # Safety
/// A non-null, aligned `p` must point to at least 8 readable bytes, and to a
/// live `T` if they hold `magic`.
unsafe fn tagged<'a, T>(p: *mut c_void, magic: u64) -> Option<&'a mut T> {
    let p = p.cast::<T>();
    // SAFETY: per the contract above.
    (!p.is_null() && p.is_aligned() && unsafe { p.cast::<u64>().read() } == magic).then(|| unsafe { &mut *p })
}

/// An FMU instance; `Box::into_raw` of it is the `fmi2Component`.
#[repr(C)]
pub(crate) struct Instance<M: Model> {
    /// `magic::<M>(INSTANCE)` while alive (first field: read by [`tagged`]).
    magic: u64,
    pub(crate) run: Run,
    pub(crate) model: M,
    pub(crate) log: Logger,
    /// [`guid`] of `M`, computed once at instantiation.
    pub(crate) guid: String,
    /// The values before the current `fmi2DoStep` (allocated once).
    prior: Vec<f64>,
}

/// Compiles only if instances may move between threads.
fn _instance_is_send<M: Model>(inst: Instance<M>) -> impl Send {
    inst
}

impl<M: Model> Instance<M> {
    pub(crate) fn into_raw(model: M, log: Logger, api: Api) -> fmi2Component {
        let inst = Instance {
            magic: magic::<M>(api.salt()),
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
    /// `c` is null or a pointer the importer got from `fmi2Instantiate` (of
    /// any FMU), not used concurrently.
    pub(crate) unsafe fn from_ptr<'a>(c: fmi2Component, api: Api) -> Option<&'a mut Self> {
        unsafe { tagged(c, magic::<M>(api.salt())) }
    }

    /// `fmi2FreeInstance`: drops the instance (a panic in the model's `Drop`
    /// is swallowed: there is nobody left to report it to).
    ///
    /// # Safety
    /// As [`Self::from_ptr`]; `c` is not used afterwards.
    pub(crate) unsafe fn free(c: fmi2Component, api: Api) {
        if let Some(inst) = unsafe { Self::from_ptr(c, api) } {
            let name = ["fmi2FreeInstance", "fmi3FreeInstance"][api as usize];
            inst.log.call(name, format_args!(""));
            inst.magic = 0;
            // SAFETY: `inst` came from `Box::into_raw` in `into_raw`.
            let inst = unsafe { Box::from_raw(inst) };
            let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
        }
    }

    /// `fmi2Reset`: a fresh model and run; logging settings are kept.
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

    /// The serialized FMU state, laid out as the crate doc describes.
    pub(crate) fn save(&self) -> Vec<u8> {
        let mut model = Vec::new();
        self.model.serialize(&mut model);
        let run = &self.run;
        let mut out = FORMAT_MAGIC.to_vec();
        let mut w = Writer(&mut out);
        w.put_u32(FORMAT_VERSION);
        w.put_u64(0); // total length, patched below
        w.put_bytes(self.guid.as_bytes());
        w.put_u32(run.state as u32);
        w.put_f64(run.start_time);
        w.put_u32(run.stop_time.is_some().into());
        w.put_f64(run.stop_time.unwrap_or(0.0));
        w.put_f64(run.time);
        w.put_f64s(&run.values);
        w.put_bytes(&model);
        let len = (out.len() + 8) as u64;
        out[HEADER - 8..HEADER].copy_from_slice(&len.to_le_bytes());
        let sum = fnv1a64(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// Restores what [`Self::save`] wrote; on `Err` nothing has changed.
    pub(crate) fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        let (mut run, model) = decode::<M>(bytes, &self.guid)?;
        let restoring = run.restoring();
        self.model.deserialize(&run.values, model, &restoring)?;
        self.model.refresh_outputs(&mut run.values, &restoring);
        self.run = run;
        Ok(())
    }
}

const FORMAT_MAGIC: &[u8; 6] = b"FMI2RS";
/// Version of the serialized FMU state layout (see the crate doc).
pub const FORMAT_VERSION: u32 = 1;
/// Magic, version and length.
const HEADER: usize = 6 + 4 + 8;

/// Checks serialized bytes completely: the layer's part, then the model's
/// part by deserializing it into a fresh model.
pub(crate) fn check<M: Model>(bytes: &[u8], guid: &str) -> Result<(), String> {
    let (run, model) = decode::<M>(bytes, guid)?;
    M::new().deserialize(&run.values, model, &run.restoring())
}

/// The run and the model's bytes of a serialized state.
fn decode<'a, M: Model>(bytes: &'a [u8], this_guid: &str) -> Result<(Run, &'a [u8]), String> {
    let corrupt = |what: &str| Err(format!("serialized FMU state corrupt: {what}"));
    let Some(rest) = bytes.strip_prefix(FORMAT_MAGIC) else {
        return corrupt("it does not start with \"FMI2RS\"");
    };
    let mut r = Reader::new(rest);
    let version = r.get_u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let len = r.get_u64()?;
    if len != bytes.len() as u64 || bytes.len() < HEADER + 8 {
        return Err(format!(
            "serialized FMU state truncated or padded: its length field says {len} bytes, {} given",
            bytes.len()
        ));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a64(body).to_le_bytes() != sum {
        return corrupt("checksum mismatch");
    }
    let mut r = Reader::new(&body[HEADER..]);
    let guid = r.get_bytes()?;
    if guid != this_guid.as_bytes() {
        return Err(format!(
            "serialized FMU state is of GUID \"{}\", this FMU has GUID \"{this_guid}\"",
            String::from_utf8_lossy(guid),
        ));
    }
    let state = State::from_code(r.get_u32()?)?;
    let start_time = r.get_f64()?;
    let (stop_defined, stop) = (r.get_u32()?, r.get_f64()?);
    let time = r.get_f64()?;
    let values = r.get_f64s()?;
    let model = r.get_bytes()?;
    r.finish()?;
    let stop_time = match stop_defined {
        0 => {
            guards::unused_field("stop time", stop)?;
            None
        }
        1 => Some(stop),
        _ => return corrupt("stop time flag"),
    };
    if values.len() != M::scalars().len() {
        return corrupt(&format!("{} values for {} variables", values.len(), M::scalars().len()));
    }
    if !values.iter().chain([start_time, time].iter()).chain(stop_time.iter()).all(|x| x.is_finite()) {
        return corrupt("non-finite time or value");
    }
    guards::representable_time::<M>("serialized FMU state: start time", start_time)?;
    guards::representable_time::<M>("serialized FMU state: time", time)?;
    if time < start_time {
        return corrupt(&format!("time {time:?} before the start time {start_time:?}"));
    }
    if let Some(stop) = stop_time.filter(|&stop| !(stop > start_time && time <= stop + guards::time_tolerance(stop))) {
        return corrupt(&format!(
            "stop time {stop:?} not after the start time {start_time:?} or before the time {time:?}"
        ));
    }
    if matches!(state, State::Instantiated | State::InitializationMode) && time != start_time {
        return corrupt(&format!("time {time:?} differs from the start time {start_time:?} before initialization"));
    }
    guards::declared_values::<M>(&values)?;
    Ok((Run { state, start_time, stop_time, time, values }, model))
}

/// What an `fmi2FMUstate` points to: a state serialized by [`Instance::save`].
#[repr(C)]
pub(crate) struct Snapshot {
    /// `magic::<M>(SNAPSHOT)` while alive (first field: read by [`tagged`]).
    magic: u64,
    pub(crate) bytes: Vec<u8>,
}

impl Snapshot {
    pub(crate) fn into_raw<M: Model>(bytes: Vec<u8>) -> fmi2FMUstate {
        Box::into_raw(Box::new(Snapshot { magic: magic::<M>(SNAPSHOT), bytes })).cast()
    }

    /// The live snapshot behind `p`.
    ///
    /// # Safety
    /// `p` is null or a pointer the importer got from this FMU's
    /// `fmi2GetFMUstate` / `fmi2DeSerializeFMUstate`.
    pub(crate) unsafe fn from_ptr<'a, M: Model>(p: fmi2FMUstate) -> Result<&'a mut Snapshot, String> {
        if p.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        unsafe { tagged(p, magic::<M>(SNAPSHOT)) }
            .ok_or_else(|| "FMUstate was not made by this FMU or was freed".into())
    }

    /// Frees the snapshot behind `p`.
    ///
    /// # Safety
    /// As [`Self::from_ptr`]; `p` is not used afterwards.
    pub(crate) unsafe fn free<M: Model>(p: fmi2FMUstate) -> Result<(), String> {
        let snapshot = unsafe { Self::from_ptr::<M>(p)? };
        snapshot.magic = 0;
        // SAFETY: it came from `Box::into_raw` in `into_raw`.
        drop(unsafe { Box::from_raw(snapshot) });
        Ok(())
    }
}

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

/// Runs FMI function `name` on the instance behind `c`: null or foreign
/// `c` → `fmi2Error` (nothing to log to); logs the call (`logCalls`);
/// a state outside the bit set `allowed` → `fmi2Error`; then `body`, whose
/// `Err(message)` is logged and returned as `fmi2Error`, and whose panic
/// (the model's or the layer's) is logged, puts the instance in state fatal
/// and returns `fmi2Fatal`. `body` must change nothing when it returns `Err`.
///
/// # Safety
/// As [`Instance::from_ptr`], plus what `body` needs.
pub(crate) unsafe fn call<M: Model>(
    c: fmi2Component,
    name: &str,
    allowed: u8,
    args: fmt::Arguments,
    body: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, String>,
) -> fmi2Status {
    unsafe { call_api(Api::Fmi2, c, name, allowed, args, body) }
}

/// [`call`] for an instance of the C API `api`.
pub(crate) unsafe fn call_api<M: Model>(
    api: Api,
    c: fmi2Component,
    name: &str,
    allowed: u8,
    args: fmt::Arguments,
    body: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, String>,
) -> fmi2Status {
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

/// For Rust tests: the message of the last `fmi2Error` / `fmi2Fatal` of the
/// instance behind `c` (`None` if there was none or `c` is not an instance).
///
/// # Safety
/// `c` is null or a component from `fmi2Instantiate` (of any FMU), not used
/// by another thread meanwhile.
pub unsafe fn last_error<M: Model>(c: fmi2Component) -> Option<String> {
    unsafe { Instance::<M>::from_ptr(c, Api::Fmi2).or_else(|| Instance::<M>::from_ptr(c, Api::Fmi3)) }?
        .log
        .last_error
        .clone()
}
