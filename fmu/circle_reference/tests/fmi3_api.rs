//! The FMI 3.0 C API of the layer, driven through CircleReference's exported
//! `fmi3...` functions as an importer would: token check, array access
//! (one value reference per array, `nValues` = total elements), the state
//! machine, FMU state round trip, and the separation of FMI 2.0 and 3.0
//! instances.

use fmi_layer::ffi::*;
use fmu::{
    fmi2Terminate, fmi3DeserializeFMUState, fmi3DoStep, fmi3EnterEventMode, fmi3EnterInitializationMode,
    fmi3ExitInitializationMode, fmi3FreeFMUState, fmi3FreeInstance, fmi3GetFMUState, fmi3GetFloat32, fmi3GetFloat64,
    fmi3InstantiateCoSimulation, fmi3InstantiateModelExchange, fmi3Reset, fmi3SerializeFMUState,
    fmi3SerializedFMUStateSize, fmi3SetFMUState, fmi3SetFloat64, fmi3SetInt32, fmi3SetInt64, fmi3Terminate, VARIABLES,
};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use CircleReference as fmu;
type Cr = fmu::CircleReference;

fn vr(name: &str) -> u32 {
    fmi_layer::value_reference(VARIABLES, name) as u32
}

fn instantiate(token: &str) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    unsafe {
        fmi3InstantiateCoSimulation(
            c"r".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    }
}

fn last_error(c: fmi3Instance) -> String {
    unsafe { fmi_layer::last_error::<Cr>(c) }.unwrap_or_default()
}

fn get(c: fmi3Instance, vrs: &[u32], n: usize) -> (fmi3Status, Vec<f64>) {
    let mut v = vec![f64::NAN; n];
    let s = unsafe { fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n) };
    (s, v)
}

fn step(c: fmi3Instance, t: f64, h: f64) -> (fmi3Status, f64) {
    let (mut a, mut b, mut e, mut last) = (9u8, 9u8, 9u8, f64::NAN);
    let s = unsafe { fmi3DoStep(c, t, h, 1, &mut a, &mut b, &mut e, &mut last) };
    if s == fmi2OK {
        assert_eq!((a, b, e), (0, 0, 0));
    }
    (s, last)
}

#[test]
fn arrays_state_machine_and_fmu_state() {
    assert!(instantiate("{00000000-0000-0000-0000-000000000000}").is_null());
    let c = instantiate(&fmi_layer::guid::<Cr>());
    assert!(!c.is_null());
    unsafe {
        // Outputs cannot be read before initialization; parameters are arrays of 1.
        assert_eq!(get(c, &[vr("xd")], 3).0, fmi2Error);
        // `shape` is an Enumeration: Int64, not Int32.
        assert_eq!(fmi3SetInt32(c, &vr("shape"), 1, [2].as_ptr(), 1), fmi2Error);
        assert!(last_error(c).contains("is of type Enumeration, not Integer"), "{}", last_error(c));
        let shape = [2i64];
        assert_eq!(fmi3SetInt64(c, &vr("shape"), 1, shape.as_ptr(), 1), fmi2OK);
        assert_eq!(fmi3SetInt64(c, &vr("shape"), 1, [3i64].as_ptr(), 1), fmi2Error);
        assert!(last_error(c).contains("`shape` = 3 is above its maximum 2"), "{}", last_error(c));
        assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 1, 10.0), fmi2OK);
        assert_eq!(fmi3ExitInitializationMode(c), fmi2OK);
        // One value reference moves the whole array; nValues must be the total.
        let (s, x) = get(c, &[vr("xd"), vr("xd_dot")], 6);
        assert_eq!(s, fmi2OK);
        assert_eq!(&x[..3], &[0.65, 0.0, 0.0]);
        assert_eq!(x[3..], get(c, &[vr("xd_dot")], 3).1, "the second array follows the first");
        assert_eq!(get(c, &[vr("xd")], 2).0, fmi2Error);
        assert!(last_error(c).contains("nValues = 2, but the 1 variables have 3 elements"), "{}", last_error(c));
        assert_eq!(get(c, &[vr("xd") + 1], 1).0, fmi2Error);
        assert!(last_error(c).contains("element 2 of the array `xd`"), "{}", last_error(c));
        // Parameters are fixed in step mode; outputs are never set.
        assert_eq!(fmi3SetFloat64(c, &vr("period"), 1, [2.0].as_ptr(), 1), fmi2Error);
        assert_eq!(fmi3SetFloat64(c, &vr("xd"), 1, [0.0; 3].as_ptr(), 3), fmi2Error);
        // Steps; the outputs are the reference at the end of the step.
        assert_eq!(step(c, 0.0, 0.625), (fmi2OK, 0.625));
        let mut s = null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut s), fmi2OK);
        assert_eq!(step(c, 0.625, 0.625), (fmi2OK, 1.25));
        let at_125 = get(c, &[vr("xd")], 3).1;
        let w = 2.0 * std::f64::consts::PI / 5.0;
        assert!((at_125[1] - 0.12 * (2.0 * w * 1.25).sin()).abs() < 1e-15, "figure-eight y");
        assert_eq!(step(c, 0.0, 0.1).0, fmi2Error, "wrong current time");
        // Back to 0.625 s through a serialized copy: the same step again.
        let mut size = 0;
        assert_eq!(fmi3SerializedFMUStateSize(c, s, &mut size), fmi2OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size), fmi2OK);
        let mut copy = null_mut();
        assert_eq!(fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut copy), fmi2OK);
        assert_eq!(fmi3SetFMUState(c, copy), fmi2OK);
        assert_eq!(step(c, 0.625, 0.625), (fmi2OK, 1.25));
        assert_eq!(get(c, &[vr("xd")], 3).1, at_125);
        for mut p in [s, copy] {
            assert_eq!(fmi3FreeFMUState(c, &mut p), fmi2OK);
        }
        // Capabilities this FMU lacks say so; types without variables accept only nothing.
        assert_eq!(fmi3EnterEventMode(c), fmi2Error);
        assert!(last_error(c).contains("hasEventMode"));
        assert_eq!(fmi3GetFloat32(c, null(), 0, null_mut(), 0), fmi2OK);
        assert_eq!(fmi3GetFloat32(c, &vr("xd"), 1, [0f32; 3].as_mut_ptr(), 3), fmi2Error);
        // An FMI 3.0 instance is not an FMI 2.0 component, nor the reverse.
        assert_eq!(fmi2Terminate(c), fmi2Error);
        assert_eq!(fmi3Terminate(c), fmi2OK);
        assert_eq!(fmi3Reset(c), fmi2OK);
        assert_eq!(get(c, &[vr("xd")], 3).0, fmi2Error, "instantiated again after reset");
        fmi3FreeInstance(c);
    }
    assert!(instantiate_me().is_null());
}

fn instantiate_me() -> fmi3Instance {
    let token = CString::new(fmi_layer::guid::<Cr>()).unwrap();
    unsafe { fmi3InstantiateModelExchange(c"m".as_ptr(), token.as_ptr(), null(), 0, 0, null_mut(), None) }
}

/// Co-simulation instance with this FMU's token and the flags `visible`, `eventModeUsed`.
fn instantiate_flags(visible: u8, event_mode_used: u8) -> fmi3Instance {
    let token = CString::new(fmi_layer::guid::<Cr>()).unwrap();
    unsafe {
        fmi3InstantiateCoSimulation(
            c"r".as_ptr(),
            token.as_ptr(),
            null(),
            visible,
            0,
            event_mode_used,
            0,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    }
}

#[test]
fn event_mode_and_intermediate_variables_are_refused() {
    assert!(instantiate_flags(0, 1).is_null());
    let token = CString::new(fmi_layer::guid::<Cr>()).unwrap();
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"r".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            [0u32].as_ptr(),
            1,
            null_mut(),
            None,
            None,
        )
    };
    assert!(c.is_null());
}

/// The layer's argument guards hold for FMI 3.0 too: a C `bool` argument
/// other than 0 or 1, a defined tolerance that is not finite and > 0; each
/// refused with the argument named, the instance unchanged.
#[test]
fn boolean_and_tolerance_arguments_are_guarded() {
    assert!(instantiate_flags(2, 0).is_null());
    let c = instantiate(&fmi_layer::guid::<Cr>());
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(c, 2, 1e-6, 0.0, 0, 0.0), fmi2Error);
        assert!(last_error(c).contains("toleranceDefined = 2 is neither true (1) nor false (0)"), "{}", last_error(c));
        assert_eq!(fmi3EnterInitializationMode(c, 1, f64::NAN, 0.0, 0, 0.0), fmi2Error);
        assert!(last_error(c).contains("tolerance = NaN is defined but not a finite number > 0"), "{}", last_error(c));
        assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 7, 1.0), fmi2Error);
        assert!(last_error(c).contains("stopTimeDefined = 7 is neither"), "{}", last_error(c));
        // Unchanged: still instantiated, so initialization can start.
        assert_eq!(fmi3EnterInitializationMode(c, 1, 1e-6, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi3ExitInitializationMode(c), fmi2OK);
        let (mut a, mut b, mut e, mut last) = (9u8, 9u8, 9u8, f64::NAN);
        assert_eq!(fmi3DoStep(c, 0.0, 1e-3, 3, &mut a, &mut b, &mut e, &mut last), fmi2Error);
        assert!(last_error(c).contains("noSetFMUStatePriorToCurrentPoint = 3 is neither"), "{}", last_error(c));
        assert_eq!(step(c, 0.0, 1e-3), (fmi2OK, 1e-3));
        fmi3FreeInstance(c);
    }
}
