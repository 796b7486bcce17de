//! Messages to the importer's logger callback.
//!
//! Error messages (category `logStatusError`) are always reported: the
//! standard's `loggingOn` / `fmi2SetDebugLogging` control *debug* logging,
//! and an error is the reason a call failed. Every other category is reported
//! only while enabled: all of them after `fmi2Instantiate(..., loggingOn =
//! fmi2True)`, none after `loggingOn = fmi2False`, then as
//! `fmi2SetDebugLogging` sets them. With a null logger nothing is reported.

use crate::ffi::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi3LogMessageCallback,
};
use crate::model::{Log, LogLevel};
use std::ffi::CString;
use std::fmt;

/// `(name, description)` of the log categories, as listed in the model
/// description's `<LogCategories>`.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusError", "Why a call returned fmi2Error or fmi2Fatal (always reported)"),
    ("logStatusDiscard", "Why a status request returned fmi2Discard"),
    ("logWarning", "Warnings of the model"),
    ("logInfo", "Information from the model"),
    ("logCalls", "Every FMI function call with its scalar arguments"),
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy)]
pub(crate) enum Category {
    StatusError,
    StatusDiscard,
    Warning,
    Info,
    Calls,
}

const ALL_CATEGORIES: u32 = (1 << LOG_CATEGORIES.len()) - 1;

/// The importer's logger plus the instance's logging settings and last error.
pub(crate) struct Logger {
    name: CString,
    callback: Callback,
    env: fmi2ComponentEnvironment,
    /// Bit `i` enables `LOG_CATEGORIES[i]`.
    enabled: u32,
    pub(crate) last_error: Option<String>,
}

// SAFETY: `env` is never dereferenced here, only handed back to the importer's
// logger, and only from inside an FMI call, on the thread the importer made
// that call from.
unsafe impl Send for Logger {}

/// The importer's logger: FMI 2.0 (variadic, with instance name) or FMI 3.0.
#[derive(Clone, Copy)]
enum Callback {
    None,
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

/// A C string of `s`, with any NUL replaced so that nothing is cut off.
fn c_string(s: &str) -> CString {
    CString::new(s).unwrap_or_else(|_| CString::new(s.replace('\0', "\\0")).expect("no NUL left"))
}

impl Logger {
    pub(crate) fn new(name: CString, functions: &fmi2CallbackFunctions, logging_on: bool) -> Self {
        Logger {
            name,
            callback: functions.logger.map_or(Callback::None, Callback::Fmi2),
            env: functions.componentEnvironment,
            enabled: if logging_on { ALL_CATEGORIES } else { 0 },
            last_error: None,
        }
    }

    /// The logger of an FMI 3.0 instance.
    pub(crate) fn new3(
        name: CString,
        env: fmi2ComponentEnvironment,
        callback: Option<fmi3LogMessageCallback>,
        logging_on: bool,
    ) -> Self {
        Logger {
            name,
            callback: callback.map_or(Callback::None, Callback::Fmi3),
            env,
            enabled: if logging_on { ALL_CATEGORIES } else { 0 },
            last_error: None,
        }
    }

    fn is_enabled(&self, cat: Category) -> bool {
        self.enabled & (1 << cat as u32) != 0
    }

    /// Passes `message` to the importer's logger as the argument of `"%s"`.
    fn emit(&self, status: fmi2Status, cat: Category, message: &str) {
        let (cat, msg) = (c_string(LOG_CATEGORIES[cat as usize].0), c_string(message));
        match self.callback {
            Callback::None => {}
            // SAFETY: all strings are NUL-terminated and outlive the call;
            // the format "%s" consumes exactly the one pointer argument.
            Callback::Fmi2(logger) => unsafe {
                logger(self.env, self.name.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr())
            },
            // SAFETY: as above; FMI 3.0 statuses have the values of FMI 2.0's.
            Callback::Fmi3(logger) => unsafe { logger(self.env, status, cat.as_ptr(), msg.as_ptr()) },
        }
    }

    /// Reports `message` if `cat` is enabled.
    pub(crate) fn debug(&self, status: fmi2Status, cat: Category, message: &str) {
        if self.is_enabled(cat) {
            self.emit(status, cat, message);
        }
    }

    /// Records `message` as the last error and always reports it.
    pub(crate) fn error(&mut self, status: fmi2Status, message: String) {
        self.emit(status, Category::StatusError, &message);
        self.last_error = Some(message);
    }

    /// `logCalls`: `name(args)`, formatted only when enabled.
    pub(crate) fn call(&self, name: &str, args: fmt::Arguments) {
        if self.is_enabled(Category::Calls) {
            self.emit(fmi2Status::fmi2OK, Category::Calls, &format!("{name}({args})"));
        }
    }

    /// `fmi2SetDebugLogging`: `on` enables exactly `names` (all categories if
    /// empty); `!on` disables `names` (all if empty). An unknown name changes
    /// nothing.
    pub(crate) fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        let mut mask = if names.is_empty() { ALL_CATEGORIES } else { 0 };
        for name in names {
            let i = LOG_CATEGORIES.iter().position(|(n, _)| n == name).ok_or_else(|| {
                let known: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                format!("unknown log category \"{name}\" (known: {})", known.join(", "))
            })?;
            mask |= 1 << i;
        }
        self.enabled = if on { mask } else { self.enabled & !mask };
        Ok(())
    }
}

impl Log for Logger {
    fn log(&mut self, level: LogLevel, message: &str) {
        match level {
            LogLevel::Info => self.debug(fmi2Status::fmi2OK, Category::Info, message),
            LogLevel::Warning => self.debug(fmi2Status::fmi2Warning, Category::Warning, message),
        }
    }
}
