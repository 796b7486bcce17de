//! A model that panics, driven through the generic functions of `fmi_layer::fmi2`
//! (this binary's `fmi2...` symbols belong to the lag).

use crate::harness::{callbacks, Log};
use fmi_layer::ffi::*;
use fmi_layer::fmi2 as api;
use fmi_layer::{Log as ModelLog, Model, Variable};
use std::ffi::CString;
use std::ptr::{null, null_mut};

/// Panics in `do_step` when `u > 0` and in `serialize` when `u < 0`.
struct Panicky(f64);

const VARIABLES: &[Variable] = &[fmi_layer::input("u", 1, &[], "")];

impl Model for Panicky {
    const MODEL_IDENTIFIER: &'static str = "panicky";
    const DESCRIPTION: &'static str = "panics on demand";

    const VERSION: &'static str = "1";
    const ABOUT: fmi_layer::About = fmi_layer::About { author: "", copyright: "", license: "" };
    const UNITS: &'static [fmi_layer::Unit] = crate::lag::UNITS;
    const DEFAULT_STOP_TIME: f64 = 1.0;
    const DEFAULT_STEP: f64 = 1e-3;
    const VARIABLES: &'static [Variable] = VARIABLES;
    fn scalars() -> &'static [fmi_layer::Scalar] {
        fmi_layer::scalar_table!(VARIABLES)
    }
    fn new() -> Self {
        Panicky(0.0)
    }
    fn initialize(&mut self, _: &mut [f64], _: f64, _: &mut dyn ModelLog) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, values: &mut [f64], _: f64, _: f64, _: &mut dyn ModelLog) -> Result<(), String> {
        self.0 = values[0];
        assert!(self.0 <= 0.0, "boom in do_step");
        Ok(())
    }
    fn serialize(&self, _: &mut Vec<u8>) {
        assert!(self.0 >= 0.0, "boom in serialize");
    }
    fn deserialize(&mut self, _: &[f64], _: &[u8], _: &fmi_layer::Restoring) -> Result<(), String> {
        Ok(())
    }
}

/// A started instance of [`Panicky`] with input `u`.
fn started(log: &Log, u: f64) -> fmi2Component {
    let guid = CString::new(fmi_layer::guid::<Panicky>()).unwrap();
    let functions = callbacks(log, true);
    unsafe {
        let c = api::instantiate::<Panicky>(c"p".as_ptr(), fmi2CoSimulation, guid.as_ptr(), null(), &functions, 0, 0);
        assert_eq!(api::set_real::<Panicky>(c, &0, 1, &u), fmi2OK);
        assert_eq!(api::enter_initialization_mode::<Panicky>(c), fmi2OK);
        assert_eq!(api::exit_initialization_mode::<Panicky>(c), fmi2OK);
        c
    }
}

#[test]
fn a_panic_is_fatal() {
    let log = Log::default();
    let c = started(&log, 1.0);
    assert_eq!(unsafe { api::do_step::<Panicky>(c, 0.0, 0.1, 0) }, fmi2Fatal);
    let error = unsafe { fmi_layer::last_error::<Panicky>(c) }.unwrap();
    assert_eq!(error, "fmi2DoStep: panic: boom in do_step");
    let logged = log.lock().unwrap().iter().any(|m| m.status == fmi2Fatal && m.text == error);
    assert!(logged);
    let mut x = 0.0;
    let mut s = null_mut();
    let refused = unsafe {
        [
            api::do_step::<Panicky>(c, 0.0, 0.1, 0),
            api::get_real::<Panicky>(c, &0, 1, &mut x),
            api::set_real::<Panicky>(c, &0, 1, &x),
            api::reset::<Panicky>(c),
            api::terminate::<Panicky>(c),
            api::set_debug_logging::<Panicky>(c, 0, 0, null()),
            api::get_fmu_state::<Panicky>(c, &mut s),
            api::get_real_status::<Panicky>(c, fmi2LastSuccessfulTime, &mut x),
        ]
    };
    assert_eq!(refused, [fmi2Error; 8]);
    assert_eq!(
        unsafe { fmi_layer::last_error::<Panicky>(c) }.unwrap(),
        "fmi2GetRealStatus is not allowed in state fatal"
    );
    unsafe { api::free_instance::<Panicky>(c) };
}

#[test]
fn a_panic_while_saving_is_fatal() {
    let log = Log::default();
    let c = started(&log, -1.0);
    assert_eq!(unsafe { api::do_step::<Panicky>(c, 0.0, 0.1, 0) }, fmi2OK);
    let mut s = null_mut();
    assert_eq!(unsafe { api::get_fmu_state::<Panicky>(c, &mut s) }, fmi2Fatal);
    assert!(s.is_null());
    assert_eq!(unsafe { fmi_layer::last_error::<Panicky>(c) }.unwrap(), "fmi2GetFMUstate: panic: boom in serialize");
    unsafe { api::free_instance::<Panicky>(c) };
}

#[test]
fn instances_of_different_models_are_told_apart() {
    let log = Log::default();
    let c = started(&log, 0.0);
    assert_eq!(unsafe { crate::fmi2DoStep(c, 0.0, 0.1, 0) }, fmi2Error, "a Panicky instance given to the lag");
    assert_eq!(unsafe { api::do_step::<Panicky>(c, 0.0, 0.1, 0) }, fmi2OK);
    unsafe { crate::fmi2FreeInstance(c) };
    unsafe { api::free_instance::<Panicky>(c) };
}
