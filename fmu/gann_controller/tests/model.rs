//! The `fmi_layer::Model` implementation: variable table, initialization,
//! stepping, logging and the serialized state.

use fmi_layer::vr;
use fmi_layer::{Causality, Log, LogLevel, Model, Restoring, VarType};
use gann::{Arm, DynamicState, Params};
use nalgebra::Vector3;
use std::collections::HashSet;
use GannController::{arms, params_into, GannController as Gc, VARIABLES};

#[derive(Default)]
struct Logs(Vec<(LogLevel, String)>);

impl Log for Logs {
    fn log(&mut self, level: LogLevel, message: &str) {
        self.0.push((level, message.to_string()));
    }
}

impl Logs {
    fn warnings(&self) -> usize {
        self.0.iter().filter(|(l, _)| *l == LogLevel::Warning).count()
    }
}

fn start_values() -> Vec<f64> {
    fmi_layer::start_values::<Gc>()
}

fn put3(values: &mut [f64], first: usize, v: &Vector3<f64>) {
    values[first..first + 3].copy_from_slice(v.as_slice());
}

fn get3(values: &[f64], first: usize) -> Vector3<f64> {
    Vector3::new(values[first], values[first + 1], values[first + 2])
}

/// The reference (45) at `t` and both arms at object pose `x`, at rest.
/// Both arms at the object pose `x` at rest, the circle's reference at `t`, and
/// the grasp wrenches at the desired squeeze (as the plant's `left.f`, `right.f`).
fn set_inputs(values: &mut [f64], x: Vector3<f64>, t: f64) {
    let fd = Params::default().arms[0].fd;
    put3(values, vr!("left.f"), &fd);
    put3(values, vr!("right.f"), &-fd);
    set_motion(values, x, t);
}

/// [`set_inputs`] without the wrenches.
fn set_motion(values: &mut [f64], x: Vector3<f64>, t: f64) {
    let [xd, xd_dot, xd_ddot] = testkit::circle(t);
    put3(values, vr!("xd"), &xd);
    put3(values, vr!("xd_dot"), &xd_dot);
    put3(values, vr!("xd_ddot"), &xd_ddot);
    let p = Params::default();
    for i in 0..2 {
        put3(values, arms!("q")[i], &p.arms[i].kinematics.inverse_kinematics(&x).unwrap());
        put3(values, arms!("qd")[i], &Vector3::zeros());
    }
}

fn initialized(values: &mut [f64]) -> Gc {
    let mut m = Gc::new();
    set_inputs(values, Vector3::new(0.55, 0.2, 0.2), 0.0);
    m.initialize(values, 0.0, &mut Logs::default()).unwrap();
    m
}

#[test]
fn variable_names_follow_the_contract() {
    let all: Vec<String> = VARIABLES.iter().flat_map(|v| (0..v.size).map(|k| v.scalar_name(k))).collect();
    let names: HashSet<&str> = all.iter().map(String::as_str).collect();
    assert_eq!(names.len(), all.len(), "unique names");
    let mut expected: Vec<String> = Vec::new();
    let idx = |base: &str, n: usize| -> Vec<String> { (1..=n).map(|k| format!("{base}[{k}]")).collect() };
    for arm in ["left", "right"] {
        for b in ["q", "qd", "tau", "weight_norm", "K2", "fd"] {
            expected.extend(idx(&format!("{arm}.{b}"), 3));
        }
        for b in ["switch_weight", "saturated", "outside_nn_domain", "Theta", "gamma"] {
            expected.push(format!("{arm}.{b}"));
        }
        // Internal-force loop (docs/internal_force.md).
        expected.extend(idx(&format!("{arm}.f"), 3));
        for b in ["base", "link1", "link2", "link3", "grasp"] {
            expected.extend(idx(&format!("kin.{arm}.{b}"), 2));
        }
        expected.push(format!("kin.{arm}.heading_offset"));
        expected.push(format!("kin.{arm}.grip_heading"));
    }
    for b in [
        "xd",
        "xd_dot",
        "xd_ddot",
        "e",
        "bound_lower",
        "bound_upper",
        "xi",
        "xhat",
        "K1",
        "rho0",
        "rho_inf",
        "a",
        "beta1",
        "beta2",
        "nn.q_min",
        "nn.q_max",
        "fU.c0",
        "fU.c1",
        "fU.c2",
        "tau_max",
        "force.kp",
        "force.ki",
        "force.limit",
        "force.correction",
    ] {
        expected.extend(idx(b, 3));
    }
    for b in [
        "outside_funnel",
        "mode",
        "k_a",
        "varpi",
        "nn.centres",
        "nn.v_max",
        "nn.width_scale",
        "switch.d1_scale",
        "switch.d2_scale",
        "switch.omega",
        "xi_max",
        "force.feedback",
        "tracking",
        "tracking.offset_time",
    ] {
        expected.push(b.to_string());
    }
    for name in &expected {
        assert!(names.contains(name.as_str()), "missing {name}");
    }
    // Additions beyond the draft: near_singular, and docs/robustness.md's variables.
    expected.extend(idx("funnel.relaxation", 3));
    expected.extend(idx("force.reference_rate", 3));
    for b in [
        "object.x",
        "object.y",
        "object.theta",
        "funnel.relaxing",
        "profile",
        "pose.source",
        "pose.fusion_time",
        "sampled.slope_margin",
        "sampled.barrier_step",
        "sampled.adot_scale",
        "force.kp_step",
        "force.ki_step",
        "force.kp_filter",
        "force.gate_time",
        "force.active",
        "encoder.quantize",
        "encoder.bits",
        "threads",
    ] {
        expected.push(b.to_string());
    }
    let extra: Vec<&&str> = names.iter().filter(|n| !expected.iter().any(|e| e == **n)).collect();
    assert_eq!(extra.len(), 2, "{extra:?}");
    assert!(names.contains("left.near_singular") && names.contains("right.near_singular"));
    for v in VARIABLES {
        assert!(!v.description.is_empty(), "{} has no description", v.name);
    }
    let ty = |n: &str| VARIABLES.iter().find(|v| v.name == n).unwrap().ty;
    assert_eq!(ty("mode"), VarType::Enumeration);
    assert_eq!(ty("nn.centres"), VarType::Integer);
    assert_eq!(ty("left.saturated"), VarType::Boolean);
    assert_eq!(ty("profile"), VarType::Enumeration);
    assert_eq!(ty("pose.source"), VarType::Enumeration);
    assert_eq!(ty("force.feedback"), VarType::Boolean);
    assert_eq!(ty("tracking"), VarType::Enumeration);
    assert_eq!(ty("threads"), VarType::Integer);
    let input_count: usize = VARIABLES.iter().filter(|v| v.causality == Causality::Input).map(|v| v.size).sum();
    assert_eq!(
        input_count,
        21 + 3 + 6,
        "q, qd, x_d and derivatives; object.x, object.y, object.theta; left.f, right.f"
    );
}

#[test]
fn kinematic_defaults_come_from_the_kinematics_crate_and_round_trip() {
    let values = start_values();
    let p = Gc::params_from(&values).unwrap();
    assert_eq!(p, Params::default());
    assert_eq!(p.arms[0].kinematics, kinematics::baxter_left());
    assert_eq!(p.arms[1].kinematics, kinematics::baxter_right());
    let mut p2 = p;
    p2.mode = gann::Mode::U2;
    p2.arms[1].kinematics.links[2].vector.x = 0.3;
    p2.nn.centres = 2;
    let mut v2 = start_values();
    params_into(&p2, &mut v2);
    assert_eq!(Gc::params_from(&v2).unwrap(), p2);
}

#[test]
fn initialize_validates_parameters_by_name() {
    for (vr, value, expect) in [
        (vr!("rho_inf") + 1, 0.5, "rho_inf[2] = 0.5"),
        (vr!("mode"), 3.0, "mode = 3"),
        (vr!("nn.centres"), 7.0, "nn.centres = 7"),
        (vr!("switch.d1_scale"), 1.5, "switch.d1_scale = 1.5"),
        (vr!("xi_max"), 1.0, "xi_max = 1"),
        (arms!("Theta")[1], 0.0, "right.Theta = 0"),
        (vr!("kin.left.grip_heading"), f64::NAN, "kin.left.grip_heading = NaN"),
    ] {
        let mut values = start_values();
        set_inputs(&mut values, Vector3::new(0.55, 0.2, 0.2), 0.0);
        values[vr] = value;
        let before = values.clone();
        let mut m = Gc::new();
        let e = m.initialize(&mut values, 0.0, &mut Logs::default()).unwrap_err();
        assert!(e.contains(expect), "{e:?} should name {expect:?}");
        assert!(m.controller().is_none());
        assert_eq!(
            values.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            before.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn initialize_computes_outputs_without_adaptation() {
    let mut values = start_values();
    let m = initialized(&mut values);
    let c = m.controller().unwrap();
    assert_eq!(c.step_count(), 0);
    assert!(c.weights(Arm::Left).iter().all(|&w| w == 0.0));
    // e(0) = (0.55, 0.2, 0.2) - (0.65, 0.12, 0).
    let e = get3(&values, vr!("e"));
    assert!((e - Vector3::new(-0.1, 0.08, 0.2)).norm() < 1e-9, "{e}");
    assert_eq!(get3(&values, vr!("bound_upper")), Vector3::new(0.2, 0.2, 0.4));
    assert_eq!(get3(&values, vr!("bound_lower")), -Vector3::new(0.2, 0.2, 0.4));
    assert!(get3(&values, arms!("tau")[0]).norm() > 0.0);
    assert!(values.iter().all(|x| x.is_finite()));
}

#[test]
fn do_step_advances_and_reports() {
    let mut values = start_values();
    let mut m = initialized(&mut values);
    let mut logs = Logs::default();
    for k in 0..5 {
        let t = k as f64 * 1e-3;
        set_inputs(&mut values, Vector3::new(0.55, 0.2, 0.2), t);
        m.do_step(&mut values, t, 1e-3, &mut logs).unwrap();
    }
    assert_eq!(m.controller().unwrap().step_count(), 5);
    assert!(values.iter().all(|x| x.is_finite()));
    assert_eq!(values[vr!("outside_funnel")], 0.0);
    assert_eq!(logs.warnings(), 0);
    // Saturation flag and torque limits.
    for i in 0..2 {
        let tau = get3(&values, arms!("tau")[i]);
        assert!(tau.iter().zip([50.0, 50.0, 15.0]).all(|(t, m)| t.abs() <= m));
    }
}

#[test]
fn unconnected_wrench_inputs_hold_the_force_loop_and_warn_once() {
    let mut values = start_values();
    values[vr!("mode")] = 1.0; // u1: the loop is not gated by the switching weights
    let mut m = initialized(&mut values);
    put3(&mut values, vr!("left.f"), &Vector3::zeros());
    put3(&mut values, vr!("right.f"), &Vector3::zeros());
    let mut logs = Logs::default();
    for k in 0..4 {
        let t = k as f64 * 1e-3;
        set_motion(&mut values, Vector3::new(0.55, 0.2, 0.2), t);
        m.do_step(&mut values, t, 1e-3, &mut logs).unwrap();
        assert_eq!(values[vr!("force.active")], 0.0);
        assert_eq!(get3(&values, vr!("force.correction")), Vector3::zeros());
    }
    assert_eq!(m.controller().unwrap().dynamic_state().force_integral, Vector3::zeros());
    assert_eq!(logs.warnings(), 1, "{:?}", logs.0);
    assert!(logs.0[0].1.contains("left.f and right.f are all 0"), "{}", logs.0[0].1);
    assert!(!m.controller().unwrap().dynamic_state().force_engaged);
    // Connected: the loop runs on the measurement. It engages from it (the
    // walking reference, docs/internal_force.md (F0R)), then corrects.
    let fd = Params::default().arms[0].fd;
    put3(&mut values, vr!("left.f"), &(fd + Vector3::new(0.0, 1.0, 0.0)));
    put3(&mut values, vr!("right.f"), &-(fd + Vector3::new(0.0, 1.0, 0.0)));
    m.do_step(&mut values, 4e-3, 1e-3, &mut logs).unwrap();
    assert_eq!(values[vr!("force.active")], 1.0);
    assert_eq!(get3(&values, vr!("force.correction")), Vector3::zeros());
    assert!(m.controller().unwrap().dynamic_state().force_engaged);
    m.do_step(&mut values, 5e-3, 1e-3, &mut logs).unwrap();
    assert!(get3(&values, vr!("force.correction")).y < 0.0);
    assert!(m.controller().unwrap().dynamic_state().force_integral.y < 0.0);
    assert_eq!(logs.warnings(), 1);
}

#[test]
fn leaving_the_funnel_warns_once_per_exit() {
    let mut values = start_values();
    let mut m = initialized(&mut values);
    let mut logs = Logs::default();
    m.do_step(&mut values, 0.0, 1e-3, &mut logs).unwrap();
    // At t = 2 s the funnel is about 0.013 wide; hold the object 0.15 m off in y.
    let t = 2.0;
    let [xd, _, _] = testkit::circle(t);
    for k in 0..3 {
        set_inputs(&mut values, xd + Vector3::new(0.0, 0.15, 0.0), t);
        m.do_step(&mut values, t + k as f64 * 1e-3, 1e-3, &mut logs).unwrap();
        assert_eq!(values[vr!("outside_funnel")], 1.0);
        assert!(values[vr!("xi") + 1] > 1.0);
        assert!(values.iter().all(|x| x.is_finite()));
    }
    assert_eq!(logs.warnings(), 1, "{:?}", logs.0);
    assert!(logs.0[0].1.contains("left the funnel on y"), "{}", logs.0[0].1);
    set_inputs(&mut values, xd, t);
    m.do_step(&mut values, t + 0.003, 1e-3, &mut logs).unwrap();
    assert_eq!(values[vr!("outside_funnel")], 0.0);
    assert!(logs.0.last().unwrap().1.contains("back inside"));
}

#[test]
fn first_step_outside_the_funnel_is_refused_and_changes_nothing() {
    let mut values = start_values();
    let mut m = Gc::new();
    // e_y(0) = 0.25 > rho0 = 0.2.
    set_inputs(&mut values, Vector3::new(0.65, 0.37, 0.0), 0.0);
    m.initialize(&mut values, 0.0, &mut Logs::default()).unwrap();
    let before = values.clone();
    let e = m.do_step(&mut values, 0.0, 1e-3, &mut Logs::default()).unwrap_err();
    assert!(e.contains("e(0)") && e.contains("Theorem 1"), "{e}");
    assert_eq!(values, before);
    assert_eq!(m.controller().unwrap().step_count(), 0);
}

#[test]
fn start_time_shifts_the_funnel_clock() {
    let mut values = start_values();
    let mut m = Gc::new();
    set_inputs(&mut values, Vector3::new(0.55, 0.2, 0.2), 0.0);
    m.initialize(&mut values, 100.0, &mut Logs::default()).unwrap();
    assert_eq!(get3(&values, vr!("bound_upper")), Vector3::new(0.2, 0.2, 0.4));
    m.do_step(&mut values, 100.0, 1e-3, &mut Logs::default()).unwrap();
}

/// The run of a state saved after `k` steps of 1 ms from t = 0 (as the tests here take them).
fn after_steps(k: usize) -> Restoring {
    let time = if k == 0 { 0.0 } else { (k - 1) as f64 * 1e-3 + 1e-3 };
    Restoring { start_time: 0.0, time, initialized: true }
}

#[test]
fn serialized_state_round_trips_and_continues_identically() {
    let mut values = start_values();
    let mut a = initialized(&mut values);
    let mut logs = Logs::default();
    let run = |m: &mut Gc, values: &mut Vec<f64>, from: usize, to: usize, logs: &mut Logs| {
        for k in from..to {
            let t = k as f64 * 1e-3;
            let x = Vector3::new(0.55 + 0.01 * t, 0.2 - 0.02 * t, 0.2);
            set_inputs(values, x, t);
            m.do_step(values, t, 1e-3, logs).unwrap();
        }
    };
    run(&mut a, &mut values, 0, 10, &mut logs);
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let saved_values = values.clone();
    run(&mut a, &mut values, 10, 20, &mut logs);
    let after_a = values.clone();

    // Into a fresh model (as fmi2DeSerializeFMUstate's check does), and into `a` itself.
    for target in 0..2 {
        let mut b = if target == 0 { Gc::new() } else { std::mem::replace(&mut a, Gc::new()) };
        b.deserialize(&saved_values, &bytes, &after_steps(10)).unwrap();
        let mut v = saved_values.clone();
        assert_eq!(b.controller().unwrap().step_count(), 10);
        run(&mut b, &mut v, 10, 20, &mut logs);
        assert_eq!(
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            after_a.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        if target == 1 {
            a = b;
        }
    }

    // A model without a controller round-trips too.
    let mut empty = Vec::new();
    Gc::new().serialize(&mut empty);
    let mut m = initialized(&mut start_values());
    m.deserialize(&start_values(), &empty, &Restoring { start_time: 0.0, time: 0.0, initialized: false }).unwrap();
    assert!(m.controller().is_none());
}

/// Runs a model initialized from `values` for 20 steps, `set(values, t)` giving each step's inputs, and
/// restores the state saved after step 10 into a fresh model: it holds the same dynamic state and
/// continues bit for bit. Returns the saved dynamic state and the values after step 20.
fn restored_run_continues_identically(mut values: Vec<f64>, set: impl Fn(&mut [f64], f64)) -> (DynamicState, Vec<f64>) {
    let mut a = initialized(&mut values);
    let mut logs = Logs::default();
    let mut run = |m: &mut Gc, values: &mut Vec<f64>, from: usize, to: usize| {
        for k in from..to {
            let t = k as f64 * 1e-3;
            set(values, t);
            m.do_step(values, t, 1e-3, &mut logs).unwrap();
        }
    };
    run(&mut a, &mut values, 0, 10);
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let saved = a.controller().unwrap().dynamic_state();
    let saved_values = values.clone();
    run(&mut a, &mut values, 10, 20);
    let mut b = Gc::new();
    b.deserialize(&saved_values, &bytes, &after_steps(10)).unwrap();
    assert_eq!(b.controller().unwrap().dynamic_state(), saved);
    let mut v = saved_values;
    run(&mut b, &mut v, 10, 20);
    assert_eq!(
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        values.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    (saved, values)
}

/// The internal-force integrator, the per-arm offset and the walking reference's offset
/// (docs/internal_force.md) are part of the state: a restored model continues bit for bit.
#[test]
fn force_loop_state_round_trips() {
    let mut values = start_values();
    values[vr!("mode")] = 1.0; // u1: the loop's gate is 1 from the first step
    values[vr!("force.feedback")] = 1.0;
    values[vr!("tracking")] = 1.0;
    // 1 N/s: the offset taken at the first step is still walking at the save after step 10.
    put3(&mut values, vr!("force.reference_rate"), &Vector3::repeat(1.0));
    let (saved, after) = restored_run_continues_identically(values, |values, t| {
        set_inputs(values, Vector3::new(0.55 + 0.01 * t, 0.2 - 0.02 * t, 0.2), t);
        let f1 = Vector3::new(0.1, 3.0 + 5.0 * t, -0.02);
        put3(values, vr!("left.f"), &f1);
        put3(values, vr!("right.f"), &-f1);
    });
    assert!(saved.force_integral.norm() > 0.0 && saved.squeeze_offset.norm() > 0.0);
    assert!(saved.force_reference_offset.norm() > 0.0 && saved.force_engaged);
    assert!(get3(&after, vr!("force.correction")).norm() > 0.0);
}

/// The joint-angle estimate (`encoder.quantize`) is part of the state: a restored model continues bit
/// for bit from quantised angles.
#[test]
fn angle_estimate_state_round_trips() {
    let mut values = start_values();
    values[vr!("encoder.quantize")] = 1.0;
    let tick = kinematics::encoder_tick(14);
    let (saved, _) = restored_run_continues_identically(values, |values, t| {
        set_inputs(values, Vector3::new(0.55 + 0.01 * t, 0.2 - 0.02 * t, 0.2), t);
        for i in 0..2 {
            let q = get3(values, arms!("q")[i]).map(|a| (a / tick).round() * tick);
            put3(values, arms!("q")[i], &q);
            put3(values, arms!("qd")[i], &Vector3::new(0.01, -0.02, 0.03));
        }
    });
    assert!(saved.angles[0].norm() > 0.0 && saved.angle_rates[1].norm() > 0.0);
}

#[test]
fn corrupt_states_are_rejected_without_change() {
    let mut values = start_values();
    let mut a = initialized(&mut values);
    a.do_step(&mut values, 0.0, 1e-3, &mut Logs::default()).unwrap();
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let weights = a.controller().unwrap().weights(Arm::Left).to_vec();
    let mut fresh_bytes = Vec::new();
    initialized(&mut start_values()).serialize(&mut fresh_bytes);
    let mut b = initialized(&mut start_values());
    for cut in [0, 4, 8, 100, bytes.len() / 2, bytes.len() - 1] {
        assert!(b.deserialize(&values, &bytes[..cut], &after_steps(1)).is_err(), "prefix {cut} accepted");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(b.deserialize(&values, &longer, &after_steps(1)).is_err());
    let mut wrong_version = bytes.clone();
    wrong_version[0] = 9;
    assert!(b.deserialize(&values, &wrong_version, &after_steps(1)).unwrap_err().contains("version"));
    // A NaN weight.
    let mut nan = bytes.clone();
    let n = nan.len();
    nan[n - 8..].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
    assert!(b.deserialize(&values, &nan, &after_steps(1)).is_err());
    // Nothing changed: b still is a fresh, initialized model.
    assert_eq!(b.controller().unwrap().step_count(), 0);
    let mut again = Vec::new();
    b.serialize(&mut again);
    assert_eq!(again, fresh_bytes);
    // The good state still loads.
    b.deserialize(&values, &bytes, &after_steps(1)).unwrap();
    assert_eq!(b.controller().unwrap().weights(Arm::Left), &weights[..]);
}
