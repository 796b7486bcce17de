//! An importer's side: a recording logger and an [`Fmu`] handle over the
//! exported functions.
//!
//! The FMI logger is variadic, and stable Rust cannot define a variadic
//! function. The layer always calls it as `logger(env, name, status,
//! category, "%s", text)`, so [`logger`] defines those six arguments and is
//! transmuted into the variadic type. That is ABI-compatible where variadic
//! arguments are passed like fixed ones: x86_64 System V (pointers in
//! registers, `%al` ignored by a non-variadic callee) and aarch64 Linux, not
//! Apple's aarch64 (variadic arguments on the stack).

use crate::lag::{Lag, Y};
use crate::*;
use fmi_layer::ffi::*;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// One call of the logger.
#[derive(Clone, Debug)]
pub struct Message {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub format: String,
    pub text: String,
}

pub type Log = Mutex<Vec<Message>>;

fn string(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The six-argument logger (see the module doc); `env` is a `&Log`.
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let message = Message {
        instance: string(instance),
        status,
        category: string(category),
        format: string(format),
        text: string(text),
    };
    log.lock().unwrap().push(message);
}

/// Callbacks that record into `log` (no logger if `!with_logger`).
pub fn callbacks(log: &Log, with_logger: bool) -> fmi2CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, *const c_char);
    // SAFETY: ABI-compatible for the calls the layer makes, see the module doc.
    let variadic = unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(logger) };
    fmi2CallbackFunctions {
        logger: with_logger.then_some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// `fmi2Instantiate` with the given arguments; the callbacks struct lives
/// only during the call (the layer must copy what it keeps).
pub fn instantiate(
    name: Option<&str>,
    fmu_type: fmi2Type,
    guid: Option<&str>,
    log: &Log,
    logging_on: bool,
) -> fmi2Component {
    let name = name.map(|s| CString::new(s).unwrap());
    let guid = guid.map(|s| CString::new(s).unwrap());
    let ptr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
    let functions = callbacks(log, true);
    unsafe { fmi2Instantiate(ptr(&name), fmu_type, ptr(&guid), null(), &functions, fmi2False, logging_on.into()) }
}

/// An instance of [`Lag`] with its own log, freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

// SAFETY: the instance is Send (see the crate doc) and `log` is a Mutex.
unsafe impl Send for Fmu {}

pub const OK: fmi2Status = fmi2OK;
pub const ERROR: fmi2Status = fmi2Error;

impl Fmu {
    pub fn new(logging_on: bool) -> Fmu {
        let log = Box::new(Log::default());
        let c = instantiate(Some("lag1"), fmi2CoSimulation, Some(fmi_layer::guid::<Lag>().as_str()), &log, logging_on);
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        Fmu { c, log }
    }

    /// Instantiated, set up on [0, stop], initialized (in stepComplete).
    pub fn started(stop: Option<f64>) -> Fmu {
        let fmu = Fmu::new(false);
        assert_eq!(fmu.setup(0.0, stop), OK);
        fmu.initialize();
        fmu
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    pub fn clear_log(&self) {
        self.log.lock().unwrap().clear();
    }

    pub fn last_error(&self) -> String {
        unsafe { fmi_layer::last_error::<Lag>(self.c) }.unwrap_or_default()
    }

    /// Asserts `status == fmi2Error` and that the last error contains `part`.
    #[track_caller]
    pub fn assert_error(&self, status: fmi2Status, part: &str) {
        assert_eq!(status, ERROR, "expected an error containing {part:?}");
        let e = self.last_error();
        assert!(e.contains(part), "error {e:?} does not contain {part:?}");
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, start, stop.is_some().into(), stop.unwrap_or(0.0)) }
    }

    pub fn initialize(&self) {
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.c) }, OK);
        assert_eq!(unsafe { fmi2ExitInitializationMode(self.c) }, OK, "{}", self.last_error());
    }

    pub fn set_reals(&self, vr: &[u32], x: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), x.len());
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }
    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        self.set_reals(&[vr], &[x])
    }
    pub fn set_integer(&self, vr: u32, x: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }
    pub fn set_boolean(&self, vr: u32, x: fmi2Boolean) -> fmi2Status {
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &x) }
    }

    pub fn try_get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        (unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) }, x)
    }
    #[track_caller]
    pub fn get_real(&self, vr: u32) -> f64 {
        let (status, x) = self.try_get_real(vr);
        assert_eq!(status, OK, "{}", self.last_error());
        x
    }
    #[track_caller]
    pub fn get_integer(&self, vr: u32) -> i32 {
        let mut x = -1;
        assert_eq!(unsafe { fmi2GetInteger(self.c, &vr, 1, &mut x) }, OK, "{}", self.last_error());
        x
    }
    #[track_caller]
    pub fn get_boolean(&self, vr: u32) -> fmi2Boolean {
        let mut x = -1;
        assert_eq!(unsafe { fmi2GetBoolean(self.c, &vr, 1, &mut x) }, OK, "{}", self.last_error());
        x
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        assert_eq!(unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) }, OK);
        t
    }

    /// `n` steps of `h` from the current time; `y` after each.
    #[track_caller]
    pub fn run(&self, h: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| {
                assert_eq!(self.step(self.time(), h), OK, "{}", self.last_error());
                self.get_real(Y)
            })
            .collect()
    }

    /// The state, told apart by which harmless calls it allows (a rejected
    /// call changes nothing).
    pub fn state(&self) -> &'static str {
        let get = unsafe { fmi2GetReal(self.c, null(), 0, null_mut()) } == OK;
        let set = unsafe { fmi2SetReal(self.c, null(), 0, null()) } == OK;
        let mut t = 0.0;
        let status = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) } == OK;
        match (get, set, status) {
            (false, true, false) => "instantiated",
            (true, true, false) => "initializationMode",
            (true, true, true) => "stepComplete",
            (true, false, true) => {
                // terminated and error differ in fmi2GetFMUstate only
                let mut s = null_mut();
                match unsafe { fmi2GetFMUstate(self.c, &mut s) } {
                    OK => {
                        self.free_state(s);
                        "terminated"
                    }
                    _ => "error",
                }
            }
            (false, false, false) => "fatal",
            other => panic!("no state allows {other:?}"),
        }
    }

    /// `fmi2GetFMUstate` into a new state.
    #[track_caller]
    pub fn save(&self) -> fmi2FMUstate {
        let mut s = null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, OK, "{}", self.last_error());
        s
    }

    #[track_caller]
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut size) }, OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(unsafe { fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr().cast(), size) }, OK);
        bytes
    }

    /// `fmi2DeSerializeFMUstate` into `*slot`.
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), slot) }
    }

    #[track_caller]
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}
