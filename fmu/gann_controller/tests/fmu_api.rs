//! The exported FMI 2.0 C API of GannController, driven as an importer would.

use fmi_layer::ffi::*;
use fmi_layer::vr;
use fmu::{
    arms, fmi2DeSerializeFMUstate, fmi2DoStep, fmi2EnterInitializationMode, fmi2ExitInitializationMode,
    fmi2FreeFMUstate, fmi2FreeInstance, fmi2GetBoolean, fmi2GetFMUstate, fmi2GetReal, fmi2Instantiate,
    fmi2SerializeFMUstate, fmi2SerializedFMUstateSize, fmi2SetFMUstate, fmi2SetInteger, fmi2SetReal,
    fmi2SetupExperiment, fmi2Terminate, VARIABLES,
};
use nalgebra::Vector3;
use std::ptr::{null, null_mut};
use GannController as fmu;
type Gc = fmu::GannController;

fn refs(first: usize, n: usize) -> Vec<fmi2ValueReference> {
    (first..first + n).map(|v| v as fmi2ValueReference).collect()
}

/// An instance without logger, through the C API.
fn instantiate() -> fmi2Component {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let guid = std::ffi::CString::new(fmi_layer::guid::<Gc>()).unwrap();
    // The layer copies what it needs from the callbacks; they may go out of scope.
    unsafe { fmi2Instantiate(c"ctrl".as_ptr(), fmi2CoSimulation, guid.as_ptr(), null(), &callbacks, 0, 0) }
}

#[test]
fn c_api_round_trip() {
    unsafe {
        let c = instantiate();
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        // Inputs: both arms at the paper's initial object pose, reference (45) at t = 0.
        let p = gann::Params::default();
        for i in 0..2 {
            let q = p.arms[i].kinematics.inverse_kinematics(&Vector3::new(0.55, 0.2, 0.2)).unwrap();
            assert_eq!(fmi2SetReal(c, refs(arms!("q")[i], 3).as_ptr(), 3, q.as_ptr()), fmi2OK);
        }
        let [xd, xd_dot, xd_ddot] = testkit::circle(0.0);
        fmi2SetReal(c, refs(vr!("xd"), 3).as_ptr(), 3, xd.as_ptr());
        fmi2SetReal(c, refs(vr!("xd_dot"), 3).as_ptr(), 3, xd_dot.as_ptr());
        fmi2SetReal(c, refs(vr!("xd_ddot"), 3).as_ptr(), 3, xd_ddot.as_ptr());
        // Integer parameter through fmi2SetInteger.
        let mode = [0 as fmi2Integer];
        assert_eq!(fmi2SetInteger(c, refs(vr!("mode"), 1).as_ptr(), 1, mode.as_ptr()), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        let mut e = [0.0; 3];
        fmi2GetReal(c, refs(vr!("e"), 3).as_ptr(), 3, e.as_mut_ptr());
        assert!((e[0] + 0.1).abs() < 1e-9 && (e[1] - 0.08).abs() < 1e-9 && (e[2] - 0.2).abs() < 1e-9, "{e:?}");
        let mut tau0 = [0.0; 3];
        fmi2GetReal(c, refs(arms!("tau")[0], 3).as_ptr(), 3, tau0.as_mut_ptr());
        assert!(tau0.iter().any(|&t| t != 0.0));

        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2OK);
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size), fmi2OK);
        assert!(size > 2 * 3 * 20412 * 8, "weights are in the state ({size} bytes)");

        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), fmi2OK);
        let mut tau_a = [0.0; 6];
        let both: Vec<_> = refs(arms!("tau")[0], 6);
        fmi2GetReal(c, both.as_ptr(), 6, tau_a.as_mut_ptr());
        let mut norm_a = [0.0; 3];
        fmi2GetReal(c, refs(arms!("weight_norm")[0], 3).as_ptr(), 3, norm_a.as_mut_ptr());
        assert!(norm_a.iter().all(|&n| n >= 0.0));
        let mut b = [0 as fmi2Boolean; 1];
        fmi2GetBoolean(c, refs(vr!("outside_funnel"), 1).as_ptr(), 1, b.as_mut_ptr());
        assert_eq!(b[0], fmi2False);

        // Back to the saved state (via the deserialized copy): the same step again.
        let mut restored: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut restored), fmi2OK);
        assert_eq!(fmi2SetFMUstate(c, restored), fmi2OK);
        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), fmi2OK);
        let mut tau_b = [0.0; 6];
        fmi2GetReal(c, both.as_ptr(), 6, tau_b.as_mut_ptr());
        assert_eq!(tau_a, tau_b);

        // A corrupt state is refused.
        bytes[size / 2] ^= 1;
        let mut bad: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut bad), fmi2Error);

        fmi2FreeFMUstate(c, &mut state);
        fmi2FreeFMUstate(c, &mut restored);
        assert_eq!(fmi2Terminate(c), fmi2OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn bad_parameter_fails_exit_initialization_with_its_name() {
    unsafe {
        let c = instantiate();
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        let bad = [0.5];
        fmi2SetReal(c, refs(vr!("rho_inf"), 1).as_ptr(), 1, bad.as_ptr());
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
        let msg = fmi_layer::last_error::<Gc>(c).unwrap();
        assert!(msg.contains("rho_inf[1] = 0.5"), "{msg}");
        fmi2FreeInstance(c);
    }
}
