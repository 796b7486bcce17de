//! Argument checks, failures of the model, and logging.

use crate::harness::{callbacks, instantiate, Fmu, Log, ERROR, OK};
use crate::lag::*;
use crate::*;
use fmi_layer::ffi::*;
use std::ffi::CString;
use std::ptr::{null, null_mut};

#[test]
fn instantiate_checks_its_arguments() {
    let log = Log::default();
    let refused = |name: Option<&str>, ty: fmi2Type, guid: Option<&str>, part: &str| {
        log.lock().unwrap().clear();
        assert!(instantiate(name, ty, guid, &log, false).is_null(), "{part}");
        let messages = log.lock().unwrap().clone();
        assert!(
            messages.iter().any(|m| m.status == fmi2Error && m.category == "logStatusError" && m.text.contains(part)),
            "{part}: {messages:?}"
        );
    };
    let wrong = "{00000000-%s%n-0000}";
    refused(
        Some("x"),
        fmi2CoSimulation,
        Some(wrong),
        &format!("fmuGUID \"{wrong}\" does not match the GUID of this FMU \"{}\"", fmi_layer::guid::<Lag>()),
    );
    refused(Some("x"), fmi2ModelExchange, Some(fmi_layer::guid::<Lag>().as_str()), "supports only fmi2CoSimulation");
    refused(Some("x"), fmi2CoSimulation, None, "fmuGUID is a null pointer");
    refused(None, fmi2CoSimulation, Some(fmi_layer::guid::<Lag>().as_str()), "instanceName is a null pointer");
    assert!(log.lock().unwrap().iter().all(|m| m.format == "%s"));

    let guid = CString::new(fmi_layer::guid::<Lag>()).unwrap();
    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0) };
    assert!(c.is_null(), "null callbacks");
    let silent = callbacks(&log, false);
    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2CoSimulation, guid.as_ptr(), null(), &silent, 0, 1) };
    assert!(!c.is_null(), "a null logger is allowed");
    let x = f64::NAN;
    assert_eq!(unsafe { fmi2SetReal(c, &T, 1, &x) }, ERROR, "errors without a logger");
    assert!(unsafe { fmi_layer::last_error::<Lag>(c) }.unwrap().contains("not a finite number"));
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn non_finite_and_out_of_range_values_are_refused() {
    let fmu = Fmu::new(false);
    for (vr, x, part) in [
        (T, f64::NAN, "`T` = NaN is not a finite number"),
        (T, f64::INFINITY, "`T` = inf is not a finite number"),
        (U, f64::NEG_INFINITY, "`u` = -inf is not a finite number"),
        (T, 0.0, "`T` = 0 is below its minimum 0.001"),
        (T, 1e4, "`T` = 10000 is above its maximum 1000"),
    ] {
        fmu.assert_error(fmu.set_real(vr, x), part);
        assert!(fmu.last_error().starts_with("fmi2SetReal: "));
    }
    fmu.assert_error(fmu.set_integer(N, 0), "`n` = 0 is below its minimum 1");
    fmu.assert_error(fmu.set_integer(N, 101), "`n` = 101 is above its maximum 100");
    assert_eq!(fmu.set_real(U, 1e6), OK, "Real inputs may leave their nominal range");
    fmu.initialize();
    assert_eq!((fmu.get_real(T), fmu.get_integer(N)), (1.0, 1), "refused values were not stored");
    assert_eq!(fmu.get_real(U), 1e6);
}

#[test]
fn a_failing_multi_value_set_changes_nothing() {
    let fmu = Fmu::new(false);
    fmu.assert_error(fmu.set_reals(&[T, U, Y0], &[0.7, 0.5, f64::NAN]), "`y0` = NaN");
    fmu.assert_error(fmu.set_reals(&[T, Y], &[0.7, 1.0]), "`y` (vr 2) is an output and cannot be set");
    fmu.assert_error(fmu.set_reals(&[T, N], &[0.7, 1.0]), "`n` (vr 3) is of type Integer, not Real");
    fmu.assert_error(fmu.set_reals(&[U, 99], &[0.5, 1.0]), "unknown value reference 99 (the model has 8 variables)");
    fmu.initialize();
    assert_eq!((fmu.get_real(T), fmu.get_real(U), fmu.get_real(Y0)), (1.0, 0.0, 0.0));
    assert_eq!(fmu.set_reals(&[U, U], &[0.5, 0.25]), OK);
    assert_eq!(fmu.get_real(U), 0.25, "the last of repeated value references wins");
}

#[test]
fn causality_rules() {
    let fmu = Fmu::new(false);
    fmu.assert_error(fmu.set_integer(STEPS, 3), "`steps` (vr 6) is an output and cannot be set");
    fmu.initialize();
    fmu.assert_error(fmu.set_real(T, 2.0), "`T` (vr 0) is a parameter and cannot be set after initialization");
    fmu.assert_error(fmu.set_boolean(EXACT, 1), "`exact` (vr 4) is a parameter");
    fmu.assert_error(fmu.set_real(Y, 1.0), "is an output");
    assert_eq!(fmu.set_real(U, 1.0), OK);
    assert_eq!(fmu.set_boolean(HOLD, 1), OK);
    assert_eq!(fmu.get_real(T), 1.0);
}

#[test]
fn value_references_are_checked() {
    let fmu = Fmu::started(None);
    let mut x = 0.0;
    let (mut i, mut b) = (0, 0);
    fmu.assert_error(
        unsafe { fmi2GetInteger(fmu.c, &T, 1, &mut i) },
        "fmi2GetInteger: `T` (vr 0) is of type Real, not Integer",
    );
    fmu.assert_error(unsafe { fmi2GetBoolean(fmu.c, &Y, 1, &mut b) }, "`y` (vr 2) is of type Real, not Boolean");
    fmu.assert_error(unsafe { fmi2GetReal(fmu.c, &EXACT, 1, &mut x) }, "`exact` (vr 4) is of type Boolean, not Real");
    fmu.assert_error(unsafe { fmi2SetBoolean(fmu.c, &U, 1, &b) }, "`u` (vr 1) is of type Real, not Boolean");
    fmu.assert_error(fmu.try_get_real(8).0, "unknown value reference 8");
    fmu.assert_error(fmu.try_get_real(u32::MAX).0, "unknown value reference 4294967295");
    let vr = [0u32; 9];
    let mut out = [0.0; 9];
    fmu.assert_error(
        unsafe { fmi2GetReal(fmu.c, vr.as_ptr(), 9, out.as_mut_ptr()) },
        "nvr = 9 exceeds the number of variables (8)",
    );
    fmu.assert_error(unsafe { fmi2GetReal(fmu.c, null(), 1, &mut x) }, "vr is a null pointer");
    fmu.assert_error(unsafe { fmi2GetReal(fmu.c, &T, 1, null_mut()) }, "value is a null pointer");
    fmu.assert_error(unsafe { fmi2SetReal(fmu.c, &U, 1, null()) }, "value is a null pointer");
    let all: Vec<u32> = (0..8).collect();
    let mut values = [0.0; 8];
    assert_eq!(unsafe { fmi2GetReal(fmu.c, [T, U, Y, Y0].as_ptr(), 4, values.as_mut_ptr()) }, OK);
    assert_eq!(values[..4], [1.0, 0.0, 0.0, 0.0]);
    fmu.assert_error(unsafe { fmi2GetReal(fmu.c, all.as_ptr(), 8, values.as_mut_ptr()) }, "`n` (vr 3)");
}

#[test]
fn there_are_no_string_variables() {
    let fmu = Fmu::started(None);
    let mut s = null();
    assert_eq!(unsafe { fmi2GetString(fmu.c, null(), 0, null_mut()) }, OK);
    assert_eq!(unsafe { fmi2SetString(fmu.c, null(), 0, null()) }, OK);
    let part = "fmi2GetString: `T` (vr 0) is of type Real, not String (this FMU has no String variables)";
    fmu.assert_error(unsafe { fmi2GetString(fmu.c, &T, 1, &mut s) }, part);
    fmu.assert_error(
        unsafe { fmi2SetString(fmu.c, &HOLD, 1, &c"x".as_ptr()) },
        "`hold` (vr 7) is of type Boolean, not String",
    );
    fmu.assert_error(unsafe { fmi2SetString(fmu.c, &42, 1, &c"x".as_ptr()) }, "unknown value reference 42");
    fmu.assert_error(unsafe { fmi2SetString(fmu.c, &T, 1, null()) }, "value is a null pointer");
}

#[test]
fn setup_experiment_checks_times() {
    let fmu = Fmu::new(false);
    fmu.assert_error(fmu.setup(f64::NAN, None), "startTime = NaN is not finite");
    fmu.assert_error(fmu.setup(1.0, Some(1.0)), "stopTime = 1.0 must be finite and greater than startTime = 1.0");
    fmu.assert_error(fmu.setup(0.0, Some(f64::INFINITY)), "stopTime = inf");
    assert_eq!(fmu.state(), "instantiated");
    assert_eq!(fmu.setup(2.0, Some(3.0)), OK);
    fmu.initialize();
    assert_eq!(fmu.time(), 2.0);
}

#[test]
fn do_step_checks_its_arguments() {
    let fmu = Fmu::started(Some(1.0));
    for (t, h, part) in [
        (0.0, 0.0, "communicationStepSize = 0.0 must be finite and > 0"),
        (0.0, -0.1, "communicationStepSize = -0.1"),
        (0.0, f64::NAN, "communicationStepSize = NaN"),
        (0.0, f64::INFINITY, "communicationStepSize = inf"),
        (0.1, 0.1, "currentCommunicationPoint = 0.1 differs from the FMU's time 0.0"),
        (f64::NAN, 0.1, "currentCommunicationPoint = NaN"),
        (0.0, 1.001, "the step ends at t + h = 1.001, after stopTime = 1.0"),
    ] {
        fmu.assert_error(fmu.step(t, h), part);
        assert_eq!(fmu.time(), 0.0);
    }
    assert_eq!(fmu.step(1e-13, 0.5), OK, "t within the tolerance");
    assert_eq!(fmu.step(0.5 - 1e-12, 0.5 + 1e-10), OK, "the stop time within the tolerance");
    fmu.assert_error(fmu.step(fmu.time(), 1e-3), "after stopTime");
}

#[test]
fn a_failing_model_step_changes_nothing() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_real(T, 0.01), OK);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    fmu.initialize();
    let before = fmu.run(0.01, 2);
    fmu.assert_error(fmu.step(0.02, 0.05), "fmi2DoStep: explicit Euler is unstable: h/n = 0.05 > 2T = 0.02");
    assert_eq!(fmu.state(), "stepComplete");
    assert_eq!((fmu.time(), fmu.get_real(Y), fmu.get_integer(STEPS)), (0.02, before[1], 2));
    assert_eq!(fmu.step(0.02, 0.01), OK);
}

#[test]
fn a_failing_initialization_can_be_repeated() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_integer(N, 3), OK);
    assert_eq!(fmu.set_boolean(EXACT, 1), OK);
    assert_eq!(unsafe { fmi2EnterInitializationMode(fmu.c) }, OK);
    fmu.assert_error(unsafe { fmi2ExitInitializationMode(fmu.c) }, "fmi2ExitInitializationMode: n = 3 substeps");
    assert_eq!(fmu.state(), "initializationMode");
    assert_eq!(fmu.set_integer(N, 1), OK);
    assert_eq!(unsafe { fmi2ExitInitializationMode(fmu.c) }, OK);
}

#[test]
fn logging_categories() {
    let fmu = Fmu::new(false);
    let cats = [c"logCalls".as_ptr(), c"logWarning".as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 2, cats.as_ptr()) }, OK);
    assert_eq!(fmu.set_real(T, 0.1), OK);
    fmu.initialize();
    assert_eq!(fmu.step(0.0, 0.15), OK);
    let log = fmu.messages();
    let categories: Vec<&str> = log.iter().map(|m| m.category.as_str()).collect();
    assert!(!categories.contains(&"logInfo"), "logInfo is off: {categories:?}");
    let warning = log.iter().find(|m| m.category == "logWarning").expect("the model's warning");
    assert_eq!((warning.status, warning.instance.as_str()), (fmi2Warning, "lag1"));
    assert!(warning.text.contains("inaccurate"));
    let call = log.iter().find(|m| m.text.starts_with("fmi2DoStep(")).expect("logCalls");
    assert_eq!((call.category.as_str(), call.status), ("logCalls", fmi2OK));
    assert!(call.text.contains("communicationStepSize = 0.15"), "{}", call.text);
    assert!(log.iter().all(|m| m.format == "%s"));

    let bad = [c"logCalls".as_ptr(), c"logEverything".as_ptr()];
    fmu.assert_error(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 2, bad.as_ptr()) },
        "unknown log category \"logEverything\"",
    );
    fmu.assert_error(unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 1, null()) }, "categories is a null pointer");
    fmu.assert_error(unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 1, &null()) }, "categories[0] is a null pointer");
    fmu.clear_log();
    assert_eq!(fmu.step(0.15, 0.15), OK);
    assert!(fmu.messages().iter().any(|m| m.category == "logCalls"), "the failed calls changed nothing");

    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 1, [c"logCalls".as_ptr()].as_ptr()) }, OK);
    fmu.clear_log();
    assert_eq!(fmu.step(0.3, 0.15), OK);
    assert_eq!(fmu.messages().iter().map(|m| m.category.as_str()).collect::<Vec<_>>(), ["logWarning"]);

    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 0, null()) }, OK);
    fmu.clear_log();
    assert_eq!(fmu.step(0.45, 0.15), OK);
    fmu.assert_error(fmu.set_real(U, f64::NAN), "NaN");
    let log = fmu.messages();
    assert_eq!(log.len(), 1, "only the error: {log:?}");
    assert_eq!((log[0].status, log[0].category.as_str()), (fmi2Error, "logStatusError"));
    assert_eq!(log[0].text, fmu.last_error());
}

#[test]
fn logging_on_at_instantiation_enables_everything() {
    let fmu = Fmu::new(true);
    fmu.initialize();
    let log = fmu.messages();
    assert!(log.iter().any(|m| m.text.starts_with("fmi2Instantiate(") && m.category == "logCalls"));
    let info = log.iter().find(|m| m.category == "logInfo").expect("the model's info");
    assert_eq!((info.status, info.text.as_str()), (fmi2OK, "initialized with T = 1, y = 0"));
}

// ---------------------------------------------------------------- the smaller gaps

#[test]
fn a_defined_tolerance_must_be_finite_and_positive() {
    let fmu = Fmu::new(false);
    for tol in [f64::NAN, -1.0, 0.0, f64::INFINITY] {
        let status = unsafe { fmi2SetupExperiment(fmu.c, fmi2True, tol, 0.0, fmi2False, 0.0) };
        fmu.assert_error(status, &format!("tolerance = {tol:?} is defined but not a finite number > 0"));
    }
    let ignored = unsafe { fmi2SetupExperiment(fmu.c, fmi2False, f64::NAN, 0.0, fmi2False, 0.0) };
    assert_eq!(ignored, OK, "an undefined tolerance is not looked at");
    assert_eq!(unsafe { fmi2SetupExperiment(fmu.c, fmi2True, 1e-6, 0.0, fmi2False, 0.0) }, OK);
}

#[test]
fn booleans_other_than_true_and_false_are_refused() {
    let fmu = Fmu::new(false);
    for b in [2, -1, i32::MAX] {
        fmu.assert_error(fmu.set_boolean(EXACT, b), &format!("`exact` (vr 4) = {b} is neither true (1) nor false (0)"));
        let status = unsafe { fmi2SetupExperiment(fmu.c, b, 1e-6, 0.0, fmi2False, 0.0) };
        fmu.assert_error(status, &format!("toleranceDefined = {b} is neither"));
    }
    let fmu = Fmu::started(None);
    let status = unsafe { fmi2DoStep(fmu.c, 0.0, 0.1, 2) };
    fmu.assert_error(status, "noSetFMUStatePriorToCurrentPoint = 2 is neither");
    assert_eq!(fmu.time(), 0.0);
}

#[test]
fn a_step_that_does_not_advance_time_is_refused() {
    let fmu = Fmu::started(None);
    assert_eq!(fmu.step(0.0, 0.005), OK);
    let before = fmu.serialize(fmu.save());
    for h in [5e-324, 1e-15, 1e-12, 1.001e-9] {
        fmu.assert_error(fmu.step(0.005, h), "is not longer than the time resolution");
    }
    assert_eq!(fmu.serialize(fmu.save()), before, "refused steps changed nothing");
    assert_eq!(fmu.step(0.005, 1.1e-9), OK, "just above the resolution");
}

#[test]
fn an_unused_stop_time_must_be_zero() {
    let fmu = Fmu::new(false);
    let bytes = fmu.serialize(fmu.save());
    // magic 6, version 4, length 8, GUID (8 + n), machine state 4, start time 8, stop flag 4
    let at = 18 + 8 + fmi_layer::guid::<Lag>().len() + 4 + 8 + 4;
    for bad in [f64::NAN, f64::INFINITY, 1.0] {
        let mut b = bytes.clone();
        b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
        let n = b.len() - 8;
        let sum = fmi_layer::bytes::fnv1a64(&b[..n]);
        b[n..].copy_from_slice(&sum.to_le_bytes());
        let mut slot = null_mut();
        fmu.assert_error(fmu.deserialize(&b, &mut slot), &format!("unused stop time holds {bad:?} instead of 0"));
    }
}

#[test]
fn a_step_with_a_non_finite_output_enters_state_error() {
    // y0 and u so large that u - y overflows: the lag's Euler step writes y = inf
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_real(Y0, -f64::MAX), OK);
    assert_eq!(fmu.set_real(U, f64::MAX), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    fmu.initialize();
    fmu.assert_error(fmu.step(0.0, 0.1), "output `y` (vr 2) = inf is not finite");
    assert!(
        fmu.last_error().contains("inputs of largest magnitude: `u` = 1.7976931348623157e308"),
        "{}",
        fmu.last_error()
    );
    assert_eq!(fmu.state(), "error");
    assert_eq!(fmu.get_real(Y), -f64::MAX, "the outputs are those before the step");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), "instantiated");
}
