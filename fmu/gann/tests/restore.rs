//! A restored `DynamicState` is one a run can reach from its start
//! time to the communication point it was saved at, or it is refused naming
//! the quantity.

use gann::{Controller, DynamicState, EncoderParams, ForceLoopParams, Params, PoseSource, Profile};
use nalgebra::Vector3;

/// The state of a controller that has taken `steps` steps since t0 = 0.
fn after(steps: u64) -> DynamicState {
    DynamicState { steps, ..Controller::new(Params::default()).unwrap().dynamic_state() }
}

#[test]
fn a_state_a_run_reaches_is_accepted() {
    let p = Params::default();
    after(0).validate(&p, 0.0, 0.0).unwrap();
    after(20).validate(&p, 0.0, 0.02).unwrap();
    DynamicState { funnel_lag: 0.02, ..after(20) }.validate(&p, 0.0, 0.02).unwrap();
    DynamicState { force_integral: Vector3::new(1.0, -2.0, 0.5), force_engaged: true, ..after(20) }
        .validate(&p, 0.0, 0.02)
        .unwrap();
    let filtered = Params { force: ForceLoopParams { kp_filter: 1.0, ..ForceLoopParams::default() }, ..p };
    DynamicState { force_filtered: Vector3::new(0.3, -40.0, 0.01), ..after(20) }
        .validate(&filtered, 0.0, 0.02)
        .unwrap();
    let measured = Params { pose_source: PoseSource::Measured, ..Params::default() };
    DynamicState { pose_offset: [Vector3::new(0.01, -0.02, 999.0); 2], ..after(20) }
        .validate(&measured, 0.0, 0.02)
        .unwrap();
    let encoder = Params { encoder: EncoderParams { quantize: true, bits: 14 }, ..Params::default() };
    DynamicState {
        angles: [Vector3::new(0.1, -0.5, 1.0); 2],
        angle_rates: [Vector3::new(0.2, 0.0, -0.1); 2],
        angle_time: 0.019,
        ..after(20)
    }
    .validate(&encoder, 0.0, 0.02)
    .unwrap();
}

#[test]
fn a_state_no_run_reaches_is_refused_naming_it() {
    let p = Params::default();
    let no_loop =
        Params { force: ForceLoopParams { feedback: false, ..ForceLoopParams::default() }, ..Params::default() };
    let paper = Params { profile: Profile::Paper, ..Params::default() };
    let measured = Params { pose_source: PoseSource::Measured, ..Params::default() };
    let encoder = Params { encoder: EncoderParams { quantize: true, bits: 14 }, ..Params::default() };
    let encoder_paper =
        Params { encoder: EncoderParams { quantize: true, bits: 14 }, profile: Profile::Paper, ..Params::default() };
    let s = after(20);
    for (state, params, start, time, what) in [
        (DynamicState { funnel_lag: 1e308, ..s }, &p, 0.0, 0.02, "funnel lag"),
        (DynamicState { funnel_lag: 0.03, ..s }, &p, 0.0, 0.02, "funnel lag"),
        (DynamicState { funnel_lag: -1e-3, ..s }, &p, 0.0, 0.02, "funnel lag"),
        (DynamicState { start_time: 1e308, ..s }, &p, 0.0, 0.02, "controller start time"),
        (s, &p, 0.0, 0.0, "a step count is 0 exactly at the start time"),
        (after(0), &p, 0.0, 0.02, "a step count is 0 exactly at the start time"),
        (DynamicState { outside_funnel: true, ..after(0) }, &p, 0.0, 0.0, "funnel flag"),
        (
            DynamicState { pose_offset: [Vector3::zeros(), Vector3::new(1e308, 0.0, 0.0)], ..s },
            &measured,
            0.0,
            0.02,
            "measured-pose offset",
        ),
        (
            DynamicState { pose_offset: [Vector3::new(0.01, 0.0, 0.0), Vector3::zeros()], ..s },
            &p,
            0.0,
            0.02,
            "measured-pose offset",
        ),
        (DynamicState { squeeze_offset: Vector3::new(0.0, 0.01, 0.0), ..s }, &p, 0.0, 0.02, "per-arm offset"),
        (
            DynamicState { force_integral: Vector3::new(0.0, 0.0, 1.0), ..s },
            &no_loop,
            0.0,
            0.02,
            "internal-force integrator",
        ),
        (
            DynamicState { force_integral: Vector3::new(0.0, 0.0, 1.0), ..s },
            &paper,
            0.0,
            0.02,
            "internal-force integrator",
        ),
        (DynamicState { force_integral: Vector3::new(0.0, 0.0, 5.5), ..s }, &p, 0.0, 0.02, "beyond force.limit"),
        (
            DynamicState { force_integral: Vector3::new(0.0, 0.0, 1.0), ..s },
            &p,
            0.0,
            0.02,
            "integrator [0.0, 0.0, 1.0] before the loop has engaged",
        ),
        (DynamicState { force_engaged: true, ..s }, &no_loop, 0.0, 0.02, "engaged with the loop off"),
        (DynamicState { force_engaged: true, ..after(0) }, &p, 0.0, 0.0, "engaged with the loop off or before"),
        (DynamicState { force_filtered: Vector3::new(0.0, 0.1, 0.0), ..s }, &p, 0.0, 0.02, "internal-force filter"),
        (DynamicState { angles: [Vector3::new(0.0, 0.1, 0.0); 2], ..s }, &p, 0.0, 0.02, "joint-angle estimate"),
        (DynamicState { angle_time: 0.02, ..s }, &encoder, 0.0, 0.02, "joint-angle estimate taken at t = 2e-2 s"),
        (
            DynamicState { angle_rates: [Vector3::new(0.0, 0.1, 0.0); 2], ..s },
            &encoder_paper,
            0.0,
            0.02,
            "joint-angle estimate",
        ),
    ] {
        let e = state.validate(params, start, time).unwrap_err();
        assert!(e.contains(what), "{what}: {e}");
    }
}
