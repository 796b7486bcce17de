//! The recommended configuration, the defaults of profile 0 (docs/robustness.md
//! §1), on the nominal plant of the circle task: the true-pose funnel, the
//! internal force and smooth torques at every validated step and coupling; and
//! each of its step-aware parts is needed for that (the same run without it
//! misses a target).

use gann::{Controller, EncoderParams, Mode, Params};
use nalgebra::Vector3;
use plant::{Plant, PlantParams};
use testkit::metrics::{self, RunMetrics};
use testkit::{ClosedLoop, Coupling};

/// Torque roughness target on the nominal plant, N·m/s² (docs/robustness.md §1).
const ROUGHNESS: f64 = 2_000.0;
/// Internal-force target: RMS of `f_1 − f_d1` on y over the last 5 s, N.
const FORCE_RMS: f64 = 0.1;

/// The 20 s circle with `params` at step `h` and `coupling`.
fn circle(params: Params, h: f64, coupling: Coupling) -> RunMetrics {
    circle_with_encoder(params, h, coupling, None)
}

/// [`circle`] with the plant's joint angles read by an encoder of `bits` per turn.
fn circle_with_encoder(params: Params, h: f64, coupling: Coupling, bits: Option<u32>) -> RunMetrics {
    let plant = Plant::new(PlantParams::default()).expect("valid plant");
    let controller = Controller::new(params).expect("valid parameters");
    let mut lp =
        ClosedLoop::new(plant, controller, &testkit::start_pose(), &Vector3::zeros(), h).expect("reachable start");
    lp.coupling = coupling;
    lp.encoder_bits = bits;
    metrics::run(&mut lp, 20.0)
}

fn meets_targets(m: &RunMetrics) -> bool {
    m.held() && m.roughness.max <= ROUGHNESS && m.force_rms_y <= FORCE_RMS
}

fn describe(m: &RunMetrics) -> String {
    format!(
        "funnel {:.3}/{:.3}/{:.3}, roughness {:.0} N.m/s^2 (t = {:.2} s, joint {}), f RMS on y {:.4} N{}",
        m.worst_true.x,
        m.worst_true.y,
        m.worst_true.z,
        m.roughness.max,
        m.roughness.at.0,
        m.roughness.at.1,
        m.force_rms_y,
        m.stopped.as_deref().map(|s| format!(", stopped: {s}")).unwrap_or_default()
    )
}

#[test]
fn defaults_meet_the_targets_at_every_validated_setting() {
    use Coupling::{GaussSeidel as GS, Jacobi as J};
    for (h, coupling) in [(0.5e-3, GS), (1e-3, GS), (2e-3, GS), (5e-3, GS), (0.5e-3, J), (1e-3, J), (2e-3, J)] {
        let m = circle(Params::default(), h, coupling);
        assert!(meets_targets(&m), "{coupling:?} {h} s: {}", describe(&m));
    }
}

#[test]
fn the_weighted_barrier_keeps_the_jacobi_2ms_loop_in_the_funnel() {
    let full =
        Params { sampled: gann::SampledParams { barrier_step: 1.0, ..Params::default().sampled }, ..Params::default() };
    let m = circle(full, 2e-3, Coupling::Jacobi);
    assert!(!meets_targets(&m), "barrier (15) at full weight: {}", describe(&m));
    assert!(meets_targets(&circle(Params::default(), 2e-3, Coupling::Jacobi)));
}

#[test]
fn step_scaled_force_gains_keep_the_torques_smooth_at_5ms() {
    let mut unscaled = Params::default();
    unscaled.force.kp_step = 1.0;
    unscaled.force.ki_step = 1.0;
    let m = circle(unscaled, 5e-3, Coupling::GaussSeidel);
    assert!(m.roughness.max > ROUGHNESS, "force loop at full gain: {}", describe(&m));
}

#[test]
fn wider_alpha_dot_axes_remove_the_torque_bursts() {
    let narrow =
        Params { sampled: gann::SampledParams { adot_scale: 1.0, ..Params::default().sampled }, ..Params::default() };
    for (h, coupling) in [(2e-3, Coupling::GaussSeidel), (2e-3, Coupling::Jacobi)] {
        let m = circle(narrow, h, coupling);
        assert!(m.roughness.max > ROUGHNESS, "{coupling:?} {h} s, alpha-dot axes of nn.v_max: {}", describe(&m));
    }
}

#[test]
fn the_force_loop_holds_the_internal_force_the_feed_forward_does_not() {
    let mut feed_forward = Params::default();
    feed_forward.force.feedback = false;
    let m = circle(feed_forward, 5e-3, Coupling::GaussSeidel);
    assert!(m.force_rms_y > FORCE_RMS, "feed-forward squeeze only: {}", describe(&m));
}

#[test]
fn profile_1_is_the_paper_law_whatever_the_profile_0_options() {
    let paper = Params { profile: gann::Profile::Paper, ..Params::default() };
    let mut bare = paper;
    bare.force.feedback = false;
    bare.sampled = gann::SampledParams { slope_margin: 1.0, barrier_step: 1.0, adot_scale: 1.0 };
    for mode in [Mode::Gann, Mode::U1] {
        let mut a = ClosedLoop::circle_task(Controller::new(Params { mode, ..paper }).unwrap());
        let mut b = ClosedLoop::circle_task(Controller::new(Params { mode, ..bare }).unwrap());
        for _ in 0..3_000 {
            let (sa, sb) = (a.step().unwrap(), b.step().unwrap());
            assert_eq!(sa.outputs.arms[0].tau, sb.outputs.arms[0].tau);
            assert_eq!(sa.outputs.arms[1].tau, sb.outputs.arms[1].tau);
        }
    }
}

/// With Baxter's 14-bit encoders (and 16 bits) the joint-angle estimate
/// (`encoder.quantize`, gann::encoder) keeps the torques as smooth as with exact
/// angles at every validated setting; the quantised angles used as they are
/// miss the roughness target by orders of magnitude.
#[test]
fn the_angle_estimate_keeps_the_torques_smooth_with_quantising_encoders() {
    use Coupling::{GaussSeidel as GS, Jacobi as J};
    for bits in [14, 16] {
        let estimating = Params { encoder: EncoderParams { quantize: true, bits }, ..Params::default() };
        for (h, coupling) in [(0.5e-3, GS), (1e-3, GS), (2e-3, GS), (5e-3, GS), (0.5e-3, J), (1e-3, J), (2e-3, J)] {
            let m = circle_with_encoder(estimating, h, coupling, Some(bits));
            assert!(meets_targets(&m), "{bits} bits, {coupling:?} {h} s: {}", describe(&m));
        }
        let raw = circle_with_encoder(Params::default(), 1e-3, GS, Some(bits));
        assert!(raw.held() && raw.roughness.max > 100.0 * ROUGHNESS, "{bits} bits, angles as read: {}", describe(&raw));
    }
}
