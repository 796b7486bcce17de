//! Normal runs and the state machine.

use crate::harness::{Fmu, ERROR, OK};
use crate::lag::*;
use crate::*;
use fmi_layer::ffi::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

#[test]
fn platform_and_version() {
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }, c"default");
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetVersion()) }, c"2.0");
}

#[test]
fn normal_run_matches_the_exact_solution() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.state(), "instantiated");
    assert_eq!(fmu.set_real(T, 0.25), OK);
    assert_eq!(fmu.set_boolean(EXACT, 7), ERROR, "only fmi2True and fmi2False");
    assert!(fmu.last_error().contains("`exact` (vr 4) = 7 is neither true (1) nor false (0)"));
    assert_eq!(fmu.set_boolean(EXACT, fmi2True), OK);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    assert_eq!(fmu.setup(0.0, Some(1.0)), OK);
    assert_eq!(unsafe { fmi2EnterInitializationMode(fmu.c) }, OK);
    assert_eq!(fmu.state(), "initializationMode");
    assert_eq!(fmu.set_real(T, 0.5), OK, "parameters can change until initialized");
    assert_eq!(fmu.get_real(T), 0.5);
    assert_eq!(unsafe { fmi2ExitInitializationMode(fmu.c) }, OK);
    assert_eq!(fmu.state(), "stepComplete");
    assert_eq!(fmu.get_real(Y), 0.0);
    for k in 1..=100 {
        let t = (k - 1) as f64 * 0.01;
        assert_eq!(fmu.step(t, 0.01), OK, "{}", fmu.last_error());
        let exact = 1.0 - (-(k as f64) * 0.01 / 0.5).exp();
        assert!((fmu.get_real(Y) - exact).abs() < 1e-12);
        assert_eq!(fmu.get_integer(STEPS), k);
    }
    assert!((fmu.time() - 1.0).abs() < 1e-12);
    assert_eq!(fmu.get_boolean(EXACT), fmi2True);
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK);
    assert_eq!(fmu.state(), "terminated");
    assert!((fmu.get_real(Y) - (1.0 - (-2.0f64).exp())).abs() < 1e-12);
}

#[test]
fn variable_step_sizes_and_euler_substeps() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_integer(N, 4), OK);
    assert_eq!(fmu.set_real(U, 2.0), OK);
    assert_eq!(fmu.set_real(Y0, 1.0), OK);
    assert_eq!(fmu.setup(0.5, None), OK);
    fmu.initialize();
    assert_eq!(fmu.get_real(Y), 1.0);
    assert_eq!(fmu.time(), 0.5, "time starts at startTime");
    let (mut t, mut y) = (0.5, 1.0);
    for h in [0.1, 0.05, 0.4, 0.001, 0.3] {
        assert_eq!(fmu.step(t, h), OK, "{}", fmu.last_error());
        y = (0..4).fold(y, |y, _| y + h / 4.0 * (2.0 - y));
        t += h;
        assert_eq!(fmu.get_real(Y), y);
    }
}

#[test]
fn inputs_change_between_steps() {
    let fmu = Fmu::started(None);
    fmu.run(0.1, 3);
    assert_eq!(fmu.set_boolean(HOLD, fmi2True), OK);
    let y = fmu.get_real(Y);
    assert_eq!(fmu.set_real(U, 5.0), OK);
    assert_eq!(fmu.run(0.1, 2), vec![y, y]);
    assert_eq!(fmu.set_boolean(HOLD, fmi2False), OK);
    assert!(fmu.run(0.1, 1)[0] > y);
}

/// A call with valid arguments, for the state table.
type Op = (&'static str, fn(&Fmu) -> fmi2Status);

fn ops() -> Vec<Op> {
    vec![
        ("fmi2SetDebugLogging", |f| unsafe { fmi2SetDebugLogging(f.c, fmi2False, 0, null()) }),
        ("fmi2SetupExperiment", |f| f.setup(0.0, None)),
        ("fmi2EnterInitializationMode", |f| unsafe { fmi2EnterInitializationMode(f.c) }),
        ("fmi2ExitInitializationMode", |f| unsafe { fmi2ExitInitializationMode(f.c) }),
        ("fmi2Terminate", |f| unsafe { fmi2Terminate(f.c) }),
        ("fmi2Reset", |f| unsafe { fmi2Reset(f.c) }),
        ("fmi2GetReal", |f| unsafe { fmi2GetReal(f.c, null(), 0, null_mut()) }),
        ("fmi2GetInteger", |f| unsafe { fmi2GetInteger(f.c, null(), 0, null_mut()) }),
        ("fmi2GetBoolean", |f| unsafe { fmi2GetBoolean(f.c, null(), 0, null_mut()) }),
        ("fmi2GetString", |f| unsafe { fmi2GetString(f.c, null(), 0, null_mut()) }),
        ("fmi2SetReal", |f| unsafe { fmi2SetReal(f.c, null(), 0, null()) }),
        ("fmi2SetInteger", |f| unsafe { fmi2SetInteger(f.c, null(), 0, null()) }),
        ("fmi2SetBoolean", |f| unsafe { fmi2SetBoolean(f.c, null(), 0, null()) }),
        ("fmi2SetString", |f| unsafe { fmi2SetString(f.c, null(), 0, null()) }),
        ("fmi2GetFMUstate", |f| {
            let mut s = null_mut();
            let status = unsafe { fmi2GetFMUstate(f.c, &mut s) };
            unsafe { fmi2FreeFMUstate(f.c, &mut s) };
            status
        }),
        ("fmi2SetFMUstate", |f| unsafe { fmi2SetFMUstate(f.c, null_mut()) }),
        ("fmi2FreeFMUstate", |f| unsafe { fmi2FreeFMUstate(f.c, &mut null_mut()) }),
        ("fmi2SerializedFMUstateSize", |f| unsafe { fmi2SerializedFMUstateSize(f.c, null_mut(), &mut 0) }),
        ("fmi2SerializeFMUstate", |f| unsafe { fmi2SerializeFMUstate(f.c, null_mut(), null_mut(), 0) }),
        ("fmi2DeSerializeFMUstate", |f| unsafe { fmi2DeSerializeFMUstate(f.c, null(), 0, &mut null_mut()) }),
        ("fmi2GetDirectionalDerivative", |f| unsafe {
            fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut())
        }),
        ("fmi2SetRealInputDerivatives", |f| unsafe { fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()) }),
        ("fmi2GetRealOutputDerivatives", |f| unsafe {
            fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut())
        }),
        ("fmi2DoStep", |f| f.step(0.0, 0.1)),
        ("fmi2CancelStep", |f| unsafe { fmi2CancelStep(f.c) }),
        ("fmi2GetStatus", |f| unsafe { fmi2GetStatus(f.c, fmi2DoStepStatus, &mut fmi2OK) }),
        ("fmi2GetRealStatus", |f| unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut 0.0) }),
        ("fmi2GetIntegerStatus", |f| unsafe { fmi2GetIntegerStatus(f.c, fmi2DoStepStatus, &mut 0) }),
        ("fmi2GetBooleanStatus", |f| unsafe { fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut 0) }),
        ("fmi2GetStringStatus", |f| unsafe { fmi2GetStringStatus(f.c, fmi2PendingStatus, &mut null()) }),
    ]
}

/// The states (of instantiated, initializationMode, stepComplete,
/// terminated) that allow `name`, from the FMI 2.0 co-simulation table.
fn allowed(name: &str) -> &'static [&'static str] {
    const ALL: &[&str] = &["instantiated", "initializationMode", "stepComplete", "terminated"];
    match name {
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &["instantiated"],
        "fmi2ExitInitializationMode" => &["initializationMode"],
        "fmi2Terminate" | "fmi2DoStep" => &["stepComplete"],
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => &["stepComplete", "terminated"],
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
            &["initializationMode", "stepComplete", "terminated"]
        }
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
            &["instantiated", "initializationMode", "stepComplete"]
        }
        // SetDebugLogging, Reset, the FMU state functions, and the unsupported
        // ones (which say so in every state).
        _ => ALL,
    }
}

fn fmu_in(state: &str) -> Fmu {
    let fmu = Fmu::new(false);
    let steps: &[unsafe extern "C" fn(fmi2Component) -> fmi2Status] = match state {
        "instantiated" => &[],
        "initializationMode" => &[fmi2EnterInitializationMode],
        "stepComplete" => &[fmi2EnterInitializationMode, fmi2ExitInitializationMode],
        _ => &[fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate],
    };
    for f in steps {
        assert_eq!(unsafe { f(fmu.c) }, OK);
    }
    assert_eq!(fmu.state(), state);
    fmu
}

#[test]
fn every_call_in_every_state() {
    for state in ["instantiated", "initializationMode", "stepComplete", "terminated"] {
        for (name, op) in ops() {
            let fmu = fmu_in(state);
            fmu.clear_log();
            let status = op(&fmu);
            let log = fmu.messages();
            let refused = format!("{name} is not allowed in state {state}");
            if allowed(name).contains(&state) {
                assert!(log.iter().all(|m| !m.text.contains("not allowed")), "{name} in {state}: {log:?}");
            } else {
                fmu.assert_error(status, &refused);
                let logged = log.iter().any(|m| m.text == refused && m.category == "logStatusError");
                assert!(logged, "{refused} was not logged although logging is off");
                assert_eq!(fmu.state(), state, "{name} refused in {state} changed the state");
            }
        }
    }
}

#[test]
fn transitions() {
    let fmu = fmu_in("terminated");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), "instantiated");
    let fmu = fmu_in("initializationMode");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), "instantiated");
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.setup(1.0, None), OK, "setup may be repeated before initialization");
    fmu.initialize();
    assert_eq!(fmu.time(), 1.0);
}

#[test]
fn null_and_foreign_components_are_errors() {
    let garbage = [0x5555_5555_5555_5555u64; 8];
    let foreign = garbage.as_ptr() as fmi2Component;
    let owner = Fmu::started(None);
    let snapshot = owner.save();
    for c in [null_mut(), foreign, snapshot] {
        let fake = Fmu { c, log: Default::default() };
        for (name, op) in ops() {
            assert_eq!(op(&fake), ERROR, "{name}");
        }
        assert_eq!(fake.last_error(), "");
        std::mem::forget(fake); // not an instance: must not be freed
        unsafe { fmi2FreeInstance(c) }; // ignored
    }
    assert_eq!(garbage, [0x5555_5555_5555_5555u64; 8], "nothing written");
    owner.free_state(snapshot);
}

#[test]
fn unsupported_functions() {
    let fmu = Fmu::started(None);
    for name in [
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2CancelStep",
    ] {
        let op = ops().into_iter().find(|(n, _)| *n == name).unwrap().1;
        fmu.assert_error(op(&fmu), &format!("{name}: not supported"));
    }
}

#[test]
fn status_queries() {
    let fmu = Fmu::started(None);
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 0, null()) }, OK);
    fmu.run(0.25, 2);
    let mut time = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, &mut time) }, OK);
    assert_eq!(time, 0.5);
    let mut terminated = fmi2True;
    assert_eq!(unsafe { fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut terminated) }, OK);
    assert_eq!(terminated, fmi2False);
    let discarded = [
        unsafe { fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut fmi2OK) },
        unsafe { fmi2GetStringStatus(fmu.c, fmi2PendingStatus, &mut null()) },
        unsafe { fmi2GetIntegerStatus(fmu.c, fmi2LastSuccessfulTime, &mut 0) },
        unsafe { fmi2GetRealStatus(fmu.c, fmi2Terminated, &mut 0.0) },
        unsafe { fmi2GetBooleanStatus(fmu.c, fmi2DoStepStatus, &mut 0) },
    ];
    assert_eq!(discarded, [fmi2Discard; 5]);
    let log = fmu.messages();
    let discard = |part: &str| {
        log.iter().any(|m| m.category == "logStatusDiscard" && m.status == fmi2Discard && m.text.contains(part))
    };
    assert!(discard("fmi2GetStatus: fmi2DoStepStatus is not available"));
    assert!(discard("fmi2GetIntegerStatus: fmi2LastSuccessfulTime is not available: it is a Real status"));
    assert!(discard("fmi2GetRealStatus: fmi2Terminated is not available: it is a Boolean status"));
    fmu.assert_error(unsafe { fmi2GetRealStatus(fmu.c, 7, &mut 0.0) }, "unknown status kind 7");
    fmu.assert_error(
        unsafe { fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, null_mut()) },
        "value is a null pointer",
    );
}
