//! The internal-force loop and per-arm tracking (docs/internal_force.md).

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use gann::{internal_force, Controller, Inputs, Mode, Params, Tracking};
use nalgebra::Vector3;

/// Both arms at the inverse kinematics of `x[i]`, at rest, reference at `xd`.
fn inputs(params: &Params, x: [Vector3<f64>; 2], xd: Vector3<f64>) -> Inputs {
    let mut inp = Inputs { xd, ..Inputs::default() };
    for i in 0..2 {
        inp.q[i] = params.arms[i].kinematics.inverse_kinematics(&x[i]).expect("reachable");
    }
    inp
}

/// Near the circle's start, the two arms' poses 1 mm apart in y (a squeezed grasp).
fn squeezed(params: &Params) -> Inputs {
    let x = Vector3::new(0.65, 0.12, 0.0);
    inputs(
        params,
        [x + Vector3::new(0.0, 0.0005, 0.0), x - Vector3::new(0.0, 0.0005, 0.0)],
        x + Vector3::new(0.002, -0.001, 0.01),
    )
}

/// The loop with its gains unscaled at the steps of these tests (`h_FP = h_FI = 1 s`),
/// its gate not rate-limited (`T_g = 0`) and its reference `f_d` (`R_f = 0`).
fn loop_on(mode: Mode) -> Params {
    let mut p = Params { mode, ..Params::default() };
    p.force.feedback = true;
    p.force.kp_step = 1.0;
    p.force.ki_step = 1.0;
    p.force.gate_time = 0.0;
    p.force.reference_rate = Vector3::zeros();
    p
}

fn loop_off(mode: Mode) -> Params {
    let mut p = Params { mode, ..Params::default() };
    p.force.feedback = false;
    p
}

/// A measured internal force `f_d + error` as the two wrench inputs `(f_1, −f_1)`.
fn with_wrench(mut inp: Inputs, params: &Params, error: Vector3<f64>) -> Inputs {
    let f1 = params.arms[0].fd + error;
    inp.wrench = [f1, -f1];
    inp
}

#[test]
fn off_the_wrench_inputs_change_nothing() {
    let p = loop_off(Mode::Gann);
    let c = Controller::new(p).unwrap();
    let inp = squeezed(&p);
    let quiet = c.evaluate(&inp, 1.0).unwrap();
    let loud = c.evaluate(&with_wrench(inp, &p, Vector3::new(4.0, -7.0, 0.5)), 1.0).unwrap();
    assert_eq!(quiet, loud);
    assert_eq!(quiet.force_correction, Vector3::zeros());
}

#[test]
fn correction_is_a_null_space_pair_of_the_grasp_map() {
    // u1: no switching in the law, so the gate is 1.
    let on = loop_on(Mode::U1);
    let off = loop_off(Mode::U1);
    let inp = with_wrench(squeezed(&on), &on, Vector3::new(0.3, -0.8, 0.05));
    let a = Controller::new(on).unwrap().evaluate(&inp, 1.0).unwrap();
    let b = Controller::new(off).unwrap().evaluate(&inp, 1.0).unwrap();
    let u = a.force_correction;
    assert!(u.norm() > 1.0, "u = {u}");
    let mut net = Vector3::zeros();
    for i in 0..2 {
        let j = on.arms[i].kinematics.object_jacobian(&inp.q[i]);
        let dtau = a.arms[i].tau_unsaturated - b.arms[i].tau_unsaturated;
        let sign = if i == 0 { -1.0 } else { 1.0 };
        assert!((dtau - sign * j.transpose() * u).norm() < 1e-12, "arm {i}: {dtau} vs {}", sign * j.transpose() * u);
        // The pose-conjugate wrench this arm adds.
        net += j.transpose().try_inverse().unwrap() * dtau;
    }
    assert!(net.norm() < 1e-10 * u.norm(), "net wrench on the object {net}");
}

#[test]
fn pi_law_with_clamped_integrator() {
    let p = loop_on(Mode::U1);
    let f = &p.force;
    let error = Vector3::new(0.2, -0.5, 0.01);
    let inp = with_wrench(squeezed(&p), &p, error);
    let mut c = Controller::new(p).unwrap();
    let h = 1e-3;
    let first = c.step(&inp, 0.0, h).unwrap();
    assert!((first.force_error - error).norm() < 1e-12);
    assert!((first.force_correction + f.kp.component_mul(&error)).norm() < 1e-12);
    let v = -h * f.ki.component_mul(&error);
    assert!((c.dynamic_state().force_integral - v).norm() < 1e-15);
    let second = c.evaluate(&inp, h).unwrap();
    assert!((second.force_correction - (v - f.kp.component_mul(&error))).norm() < 1e-12);

    // A huge error: u and the integrator stop at the bound L.
    let huge = with_wrench(squeezed(&p), &p, Vector3::new(-1e3, 1e3, -1e3));
    for k in 0..50 {
        let out = c.step(&huge, (k + 1) as f64 * h, h).unwrap();
        assert!((0..3).all(|j| out.force_correction[j].abs() <= f.limit[j]));
    }
    let out = c.evaluate(&huge, 1.0).unwrap();
    assert_eq!(out.force_correction, Vector3::new(f.limit.x, -f.limit.y, f.limit.z));
    assert_eq!(c.dynamic_state().force_integral, Vector3::new(f.limit.x, -f.limit.y, f.limit.z));
}

#[test]
fn gains_scale_with_the_step_beyond_h_fp_and_h_fi() {
    let mut p = loop_on(Mode::U1);
    p.force.kp_step = 0.5e-3;
    p.force.ki_step = 1e-3;
    let f = p.force;
    let error = Vector3::new(0.2, -0.5, 0.01);
    let inp = with_wrench(squeezed(&p), &p, error);
    for h in [0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3] {
        let (c_p, c_i) = ((f.kp_step / h).sqrt().min(1.0), (f.ki_step / h).min(1.0));
        let mut c = Controller::new(p).unwrap();
        let out = c.step(&inp, 0.0, h).unwrap();
        assert!((out.force_correction + c_p * f.kp.component_mul(&error)).norm() < 1e-12, "h = {h}");
        let v = -(h * c_i) * f.ki.component_mul(&error);
        assert!((c.dynamic_state().force_integral - v).norm() < 1e-15, "h = {h}");
    }
}

#[test]
fn gann_gates_the_loop_outside_the_nn_region() {
    // The paper's start at rest: alpha far outside the NN range, M_1 = M_2 = 0.
    let p = loop_on(Mode::Gann);
    let x0 = Vector3::new(0.55, 0.2, 0.2);
    let inp = with_wrench(inputs(&p, [x0, x0], Vector3::new(0.65, 0.12, 0.0)), &p, Vector3::new(1.0, 2.0, 0.1));
    let mut c = Controller::new(p).unwrap();
    let out = c.step(&inp, 0.0, 1e-3).unwrap();
    assert_eq!(out.arms[0].switch_weight.min(out.arms[1].switch_weight), 0.0);
    assert_eq!(out.force_gate, 0.0);
    assert_eq!(out.force_correction, Vector3::zeros());
    assert_eq!(c.dynamic_state().force_integral, Vector3::zeros());
}

#[test]
fn per_arm_tracking_uses_each_arms_own_pose() {
    let mut p = Params { mode: Mode::U1, tracking: Tracking::PerArm, offset_time: 0.0, ..Params::default() };
    let inp = squeezed(&p);
    let per_arm = Controller::new(p).unwrap().evaluate(&inp, 1.0).unwrap();
    // Arm i's virtual control equals the shared law's when both arms sit at p_i.
    p.tracking = Tracking::Shared;
    let shared = Controller::new(p).unwrap();
    for i in 0..2 {
        let pose = p.arms[i].kinematics.object_pose(&inp.q[i]);
        let both = inputs(&p, [pose, pose], inp.xd);
        let o = shared.evaluate(&both, 1.0).unwrap();
        assert!((o.arms[i].alpha - per_arm.arms[i].alpha).norm() < 1e-9, "arm {i}");
        assert!((o.arms[i].tau_unsaturated - per_arm.arms[i].tau_unsaturated).norm() < 1e-7, "arm {i}");
    }
    let own = Controller::new(p).unwrap().evaluate(&inp, 1.0).unwrap();
    assert!((own.arms[0].alpha - per_arm.arms[0].alpha).norm() > 1e-4, "the shared law must differ");
}

#[test]
fn per_arm_offset_starts_at_the_initial_internal_offset_and_filters() {
    let p = Params { mode: Mode::U1, tracking: Tracking::PerArm, offset_time: 0.5, ..Params::default() };
    let shared = Params { tracking: Tracking::Shared, ..p };
    let inp = squeezed(&p);
    let delta = p.arms[0].kinematics.object_pose(&inp.q[0]) - p.arms[1].kinematics.object_pose(&inp.q[1]);
    let mut c = Controller::new(p).unwrap();
    let h = 1e-3;
    // δ_0(0) = δ(0): at the first step the per-arm errors equal the shared one.
    let first = c.step(&inp, 0.0, h).unwrap();
    let reference = Controller::new(shared).unwrap().step(&inp, 0.0, h).unwrap();
    for i in 0..2 {
        assert!((first.arms[i].tau_unsaturated - reference.arms[i].tau_unsaturated).norm() < 1e-9, "arm {i}");
    }
    assert!((c.dynamic_state().squeeze_offset - delta).norm() < 1e-15);
    // Then dδ_0/dt = (δ − δ_0)/T_δ: one step towards a new δ.
    let x = Vector3::new(0.65, 0.12, 0.0);
    let moved = inputs(&p, [x, x], inp.xd);
    c.step(&moved, h, h).unwrap();
    let expected = delta + h * (Vector3::zeros() - delta) / 0.5;
    assert!(
        (c.dynamic_state().squeeze_offset - expected).norm() < 1e-9,
        "{} vs {expected}",
        c.dynamic_state().squeeze_offset
    );
}

#[test]
fn force_parameters_are_validated_by_name() {
    type Breaker = fn(&mut Params);
    let cases: [(Breaker, &str); 5] = [
        (|p| p.force.kp.y = -1.0, "force.kp[2]"),
        (|p| p.force.ki.x = f64::NAN, "force.ki[1]"),
        (|p| p.force.limit.z = 0.0, "force.limit[3]"),
        (|p| p.offset_time = -0.1, "tracking.offset_time"),
        (|p| p.force.kp.z = f64::INFINITY, "force.kp[3]"),
    ];
    for (break_it, name) in cases {
        let mut p = Params::default();
        break_it(&mut p);
        assert_eq!(p.validate().unwrap_err().name, name);
    }
    assert_eq!(Tracking::from_index(2).unwrap_err().name, "tracking");
    assert_eq!(Tracking::from_index(1).unwrap(), Tracking::PerArm);
}

#[test]
fn non_finite_wrench_inputs_are_refused() {
    let p = loop_on(Mode::U1);
    let mut inp = squeezed(&p);
    inp.wrench[1].y = f64::NAN;
    let err = Controller::new(p).unwrap().evaluate(&inp, 0.0).unwrap_err();
    assert!(err.to_string().contains("right.f[2]"), "{err}");
}

/// The largest step-to-step change of the correction `u` over `t ∈ [1, 3]` s
/// of the circle task (GS 1 ms) on a rigid contact: the measured internal
/// force is the plant's plus the previous step's correction, `f̄_k = f_1,k +
/// u_{k−1}` (the commanded squeeze passes through within one step, as on
/// MuJoCo's welds; docs/engines.md §4), and the largest `|f̃_y|` over that time.
fn on_a_rigid_contact(kp_filter: f64) -> (f64, f64) {
    let mut p = Params::default();
    p.force.kp_filter = kp_filter;
    let mut circle = testkit::ClosedLoop::circle_task(Controller::new(p).unwrap());
    let (mut u, mut jump, mut error) = (Vector3::zeros(), 0.0_f64, 0.0_f64);
    while circle.time() < 3.0 {
        let mut inp = circle.inputs();
        let f1 = inp.wrench[0] + u;
        inp.wrench = [f1, -f1];
        let step = circle.step_with(inp).unwrap();
        let next = step.outputs.force_correction;
        if step.t >= 1.0 {
            jump = jump.max((next - u).amax());
            error = error.max(step.outputs.force_error.y.abs());
        }
        u = next;
    }
    (jump, error)
}

#[test]
fn the_filtered_proportional_path_is_stable_on_a_rigid_contact() {
    // Today's default: the P path is an algebraic loop of gain −c_P K_P ≈ −5.7
    // and u swings between its bounds ±L every step.
    let (jump, error) = on_a_rigid_contact(0.0);
    assert!(jump > 10.0 && error > 5.0, "unfiltered: |Δu| {jump:.3} N, |f̃_y| {error:.3} N");
    // r_F = 1: the pole of that loop at 0 (docs/internal_force.md (F1F)).
    let (jump, error) = on_a_rigid_contact(1.0);
    assert!(jump < 0.05 && error < 0.1, "r_F = 1: |Δu| {jump:.4} N, |f̃_y| {error:.4} N");
}

/// Over the first second of the circle task (GS 1 ms, the defaults with
/// `change` applied): the largest step-to-step rise of the loop's gate, its
/// largest excess over `min(M_1, M_2)`, and the torque roughness
/// (`testkit::metrics::Roughness`) over `testkit::metrics::START_TRANSIENT`,
/// where the arms re-enter the NN domain and the switching weights flicker
/// between 0 and 1.
fn start(change: impl Fn(&mut Params)) -> (f64, f64, f64) {
    let mut p = Params::default();
    change(&mut p);
    let mut circle = testkit::ClosedLoop::circle_task(Controller::new(p).unwrap());
    let (from, to) = testkit::metrics::START_TRANSIENT;
    let mut roughness = testkit::metrics::Roughness::after(1e-3, from);
    let (mut gate, mut rise, mut above) = (0.0, 0.0_f64, f64::NEG_INFINITY);
    while circle.time() < to {
        let step = circle.step().unwrap();
        let out = &step.outputs;
        rise = rise.max(out.force_gate - gate);
        above = above.max(out.force_gate - out.arms[0].switch_weight.min(out.arms[1].switch_weight));
        gate = out.force_gate;
        roughness.push(step.t, std::array::from_fn(|j| out.arms[j / 3].tau[j % 3]));
    }
    (rise, above, roughness.max)
}

#[test]
fn the_gate_engages_the_loop_smoothly_at_the_nn_boundary() {
    // The plain gate min(M_1, M_2) (the default, T_g = 0) jumps with the
    // flickering switching weights (more than ten times faster than T_g = 50 ms
    // lets it rise); with the reference f_d at once (R_f = 0) the correction
    // (up to L = 20 N) jumps with it.
    assert_eq!(Params::default().force.gate_time, 0.0);
    let t_g = 0.05;
    let (rise, _, rough_plain) = start(at_once);
    assert!(rise > 10.0 * 1e-3 / t_g, "T_g = 0: gate rise {rise:.3}");
    // T_g = 50 ms: the gate rises by at most h / T_g per step and is never
    // above min(M_1, M_2) (F3G); the torques' start transient is smoother.
    let (rise, above, rough) = start(|p| {
        at_once(p);
        p.force.gate_time = t_g;
    });
    println!("start roughness: {rough_plain:.3e} with the plain gate, {rough:.3e} with T_g = {t_g} s");
    assert!(rise <= 1e-3 / t_g + 1e-12, "T_g = {t_g}: gate rise {rise:.4}");
    assert!(above <= 0.0, "gate above min(M_1, M_2) by {above:e}");
    assert!(rough < rough_plain, "roughness {rough:.3e} with T_g = {t_g}, {rough_plain:.3e} without");
}

/// The walking reference's default rates of docs/internal_force.md (F0R), N/s, N/s, N·m/s.
const WALK: Vector3<f64> = Vector3::new(30.0, 30.0, 7.5);

/// The loop's reference `f_d` at every step (`R_f` = 0).
fn at_once(p: &mut Params) {
    p.force.reference_rate = Vector3::zeros();
}

/// [`loop_on`] with the walking reference at its default rates.
fn walking(mode: Mode) -> Params {
    let mut p = loop_on(mode);
    p.force.reference_rate = WALK;
    p
}

#[test]
fn the_reference_follows_the_measurement_until_the_loop_engages_and_then_walks_to_f_d() {
    let mut p = loop_on(Mode::U1).force;
    p.reference_rate = Vector3::new(30.0, 30.0, 0.0);
    let h = 1e-3;
    let error = Vector3::new(8.0, -0.02, 1.0);
    // Not yet engaged: the reference is the measurement.
    let closed = internal_force::reference_offset(&p, &Vector3::new(3.0, 3.0, 3.0), false, &error, h);
    assert_eq!(closed, Vector3::new(8.0, -0.02, 0.0));
    // Engaged: the offset walks to 0 by R_f h per step and stays there, whatever f̃ does.
    let mut offset = closed;
    for k in 1..=300 {
        offset = internal_force::reference_offset(&p, &offset, true, &(error * k as f64), h);
        let expected = (8.0 - 0.03 * k as f64).max(0.0);
        assert!((offset.x - expected).abs() < 1e-12, "step {k}: {}", offset.x);
        assert_eq!((offset.y, offset.z), (0.0, 0.0), "step {k}");
    }
}

#[test]
fn a_loop_engaging_on_a_measured_error_starts_from_it_without_a_jump() {
    // The default R_f > 0: at the first step (the loop not yet engaged) its
    // reference is the measurement, so u = 0 however large f̃ is; after it the
    // reference walks at R_f and u grows with it.
    assert_eq!(Params::default().force.reference_rate, WALK);
    let p = walking(Mode::U1);
    let error = Vector3::new(6.0, -9.0, 0.5);
    let inp = with_wrench(squeezed(&p), &p, error);
    let mut c = Controller::new(p).unwrap();
    let h = 1e-3;
    assert!(!c.dynamic_state().force_engaged);
    let first = c.step(&inp, 0.0, h).unwrap();
    assert_eq!(first.force_error, error);
    assert_eq!(first.force_reference_offset, error);
    assert_eq!(first.force_correction, Vector3::zeros());
    assert_eq!(c.dynamic_state().force_integral, Vector3::zeros());
    assert!(c.dynamic_state().force_engaged);
    let second = c.step(&inp, h, h).unwrap();
    let walked = p.force.reference_rate * h;
    assert!((second.force_reference_offset - (error - error.map(f64::signum).component_mul(&walked))).norm() < 1e-12);
    let seen = error - second.force_reference_offset;
    assert!((second.force_correction + p.force.kp.component_mul(&seen)).norm() < 1e-12);
}

#[test]
fn the_reference_does_not_restart_when_the_gate_closes_after_the_loop_engaged() {
    // Mode gann: the gate is min(M_1, M_2). Inside both NN domains the loop
    // engages; far outside them (M = 0) the gate closes, and the reference
    // keeps walking from where it was instead of jumping to the measurement.
    let p = walking(Mode::Gann);
    let error = Vector3::new(6.0, -9.0, 0.5);
    let inside = with_wrench(squeezed(&p), &p, error);
    let mut c = Controller::new(p).unwrap();
    let h = 1e-3;
    let first = c.step(&inside, 0.0, h).unwrap();
    assert_eq!(first.force_gate, 1.0);
    assert_eq!(first.force_reference_offset, error);
    let mut outside = inside;
    outside.qd = [Vector3::repeat(50.0); 2];
    let closed = c.step(&outside, h, h).unwrap();
    assert_eq!(closed.force_gate, 0.0, "the gate with both arms outside the NN domain");
    let again = c.step(&inside, 2.0 * h, h).unwrap();
    let walked = 2.0 * WALK * h;
    let expected = error - error.map(f64::signum).component_mul(&walked);
    assert!((again.force_reference_offset - expected).norm() < 1e-12, "{:?}", again.force_reference_offset);
    // Before the loop has engaged, a closed gate keeps the reference on the measurement.
    let mut fresh = Controller::new(p).unwrap();
    let shut = fresh.step(&outside, 0.0, h).unwrap();
    assert_eq!((shut.force_gate, shut.force_reference_offset), (0.0, error));
    assert!(!fresh.dynamic_state().force_engaged);
}

#[test]
fn the_walking_reference_removes_the_start_burst_of_the_gate() {
    // The default R_f = (30, 30, 7.5) against the reference f_d at once
    // (R_f = 0) and against the loop off: over the start transient, where the arms re-enter
    // the NN domain, the loop adds no more than the law's own start transient
    // to the torque roughness.
    let (_, _, walking) = start(|_| {});
    let (_, _, at_once) = start(at_once);
    let (_, _, off) = start(|p| p.force.feedback = false);
    println!("start roughness: {walking:.3e} walking, {at_once:.3e} f_d at once, {off:.3e} loop off");
    assert!(at_once > 10.0 * off, "f_d at once {at_once:.3e}, loop off {off:.3e}");
    assert!(walking < 1.5 * off, "walking {walking:.3e}, loop off {off:.3e}");
}
