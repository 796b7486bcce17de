//! The co-simulation state machine as data: the states, the calls each
//! allows (run by [`super::call::call`]) and which API made an instance.
//!
//! | state | allowed calls (besides `GetTypesPlatform`, `GetVersion`, `FreeInstance`) |
//! |---|---|
//! | instantiated | SetDebugLogging, SetupExperiment / EnterInitializationMode, Set*, Reset, FMU state functions |
//! | initializationMode | SetDebugLogging, ExitInitializationMode, Get*, Set*, Reset, FMU state functions |
//! | stepComplete | SetDebugLogging, DoStep, Terminate, Get*, Set* (inputs only), Get*Status, Reset, FMU state functions |
//! | terminated | SetDebugLogging, Get*, Get*Status, Reset, FMU state functions |
//! | error (a step left an output non-finite) | SetDebugLogging, Get*, Get*Status, Reset, FMU state functions but GetFMUstate |
//! | fatal (after a panic) | only `FreeInstance` |
//!
//! The same table as data: `fmi2_state_machine.txt` (read by the fuzz
//! tests). A call that returns an error changes nothing, so the instance
//! stays usable: the standard's `error` state is entered only when a
//! model's `do_step` succeeds but leaves an output non-finite (the output
//! guard, `guards.rs`). `stepFailed`, `stepInProgress` and `stepCanceled`
//! need `fmi2Discard` / `fmi2Pending` from a step, which never happen.

use std::fmt;

/// The co-simulation states that can occur, as bits of a mask of allowed
/// states. FMI 3.0's step mode is `StepComplete`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    Terminated = 8,
    /// After a panic: only `FreeInstance` is allowed.
    Fatal = 16,
    /// After a step left an output non-finite: reset, restore, get, free.
    Error = 32,
}

impl State {
    /// Decodes `state as u32` of a saved state (never `Fatal` or `Error`).
    pub(crate) fn from_code(code: u32) -> Result<State, String> {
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

pub(crate) const INST: u8 = State::Instantiated as u8;
pub(crate) const INIT: u8 = State::InitializationMode as u8;
pub(crate) const STEP: u8 = State::StepComplete as u8;
pub(crate) const TERM: u8 = State::Terminated as u8;
pub(crate) const ERR: u8 = State::Error as u8;
/// Every state but error and fatal.
pub(crate) const LIVE: u8 = INST | INIT | STEP | TERM;
/// States that allow the getters of variables.
pub(crate) const GET: u8 = INIT | STEP | TERM | ERR;
/// States that allow the setters of variables.
pub(crate) const SET: u8 = INST | INIT | STEP;
/// States that allow the status getters.
pub(crate) const STATUS: u8 = STEP | TERM | ERR;

/// Which C API made an instance: its functions accept only their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Api {
    Fmi2,
    Fmi3,
}
