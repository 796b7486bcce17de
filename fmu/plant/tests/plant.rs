//! Plant physics: equilibrium, energy, potential gradients, torque mapping, squeeze.

use kinematics::{baxter_left, baxter_right, BAXTER_LINKS};
use nalgebra::{Matrix3, Vector3};
use plant::{pose, q, qd, velocity, JointLimits, Plant, PlantParams, State, ARMS};

fn initial_pose() -> Vector3<f64> {
    Vector3::new(0.55, 0.2, 0.2)
}

fn rest(plant: &Plant) -> State {
    plant.initial_state(&initial_pose(), &Vector3::zeros()).unwrap()
}

/// A conservative plant: no friction, no grasp damping.
fn frictionless() -> Plant {
    Plant::new(PlantParams {
        d_lin: 0.0,
        d_rot: 0.0,
        viscous: Vector3::zeros(),
        coulomb: Vector3::zeros(),
        ..PlantParams::default()
    })
    .unwrap()
}

#[test]
fn starts_undeflected_and_stays_at_rest() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let s0 = rest(&plant);
    assert!(plant.internal_force(&s0).norm() < 1e-9);
    assert!(plant.energy(&s0) < 1e-12);
    let mut s = s0;
    for _ in 0..5000 {
        s = plant.advance(&s, &[Vector3::zeros(); 2], 1e-3);
    }
    // Exact equilibrium: nothing but round-off can move it in 5 s.
    assert!((s - s0).amax() < 1e-12, "drift {}", (s - s0).amax());
}

/// Energy of the free, frictionless, unforced system over 10 s (RK4, 0.25 ms).
#[test]
fn energy_is_conserved_without_friction() {
    let plant = frictionless();
    let mut s = rest(&plant);
    s.fixed_rows_mut::<3>(3).copy_from(&Vector3::new(0.3, -0.4, 0.5));
    s.fixed_rows_mut::<3>(9).copy_from(&Vector3::new(-0.2, 0.3, 0.6));
    let e0 = plant.energy(&s);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        s = plant.advance(&s, &[Vector3::zeros(); 2], 1e-3);
        worst = worst.max((plant.energy(&s) - e0).abs() / e0);
    }
    println!("energy E0 = {e0:.6} J, worst relative drift over 10 s = {worst:.3e}");
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
    assert!(plant.internal_force(&s).norm() > 1e-3, "the grasp must have been exercised");
}

/// Grasp torques and object forces are minus the gradient of the spring energy.
#[test]
fn grasp_wrenches_are_potential_gradients() {
    let plant = frictionless();
    let mut s = rest(&plant);
    s[0] += 0.002;
    s[7] -= 0.003;
    s[14] += 0.004;
    s[12] -= 0.001;
    let h = 1e-7;
    let grad = |k: usize| {
        let (mut a, mut b) = (s, s);
        a[k] += h;
        b[k] -= h;
        (plant.energy(&a) - plant.energy(&b)) / (2.0 * h)
    };
    let g = plant.grasps(&s);
    for i in ARMS {
        for k in 0..3 {
            let want = -grad(6 * i + k);
            assert!(
                (g[i].joint_torque[k] - want).abs() < 1e-5,
                "arm {i} joint {k}: {} vs {want}",
                g[i].joint_torque[k]
            );
        }
    }
    let on_object = g[0].on_object + g[1].on_object;
    for k in 0..3 {
        assert!((on_object[k] + grad(12 + k)).abs() < 1e-5);
    }
}

/// `J_iᵀ F_oe,i` equals the grasp torque: the internal-force output uses the
/// same wrench convention as the controller's `−J_iᵀ f_di`.
#[test]
fn object_wrench_maps_to_joint_torque() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut s = rest(&plant);
    s[1] += 0.003;
    s[8] -= 0.002;
    s[15] = 0.2;
    for (i, g) in plant.grasps(&s).iter().enumerate() {
        let j = plant.arms[i].object_jacobian(&q(&s, i));
        assert!((j.transpose() * g.on_gripper_at_object - g.joint_torque).norm() < 1e-10);
    }
}

/// A constant squeeze `τ_i = −J_iᵀ f_di` settles to the internal force f_d1.
#[test]
fn squeeze_settles_to_desired_internal_force() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut s = rest(&plant);
    let fd = [Vector3::new(0.0, 3.0, 0.0), Vector3::new(0.0, -3.0, 0.0)];
    let tau: [Vector3<f64>; 2] = ARMS.map(|i| -plant.arms[i].object_jacobian(&q(&s, i)).transpose() * fd[i]);
    for _ in 0..3000 {
        s = plant.advance(&s, &tau, 1e-3);
    }
    let f = plant.internal_force(&s);
    println!("internal force after 3 s: {f}");
    // Coulomb friction holds up to 1 N·m per joint, so the squeeze is reached
    // only to within what friction can absorb; motion stops.
    assert!((f - fd[0]).norm() < 0.5, "f = {f}");
    assert!(velocity(&s).norm() < 1e-3 && qd(&s, 0).norm() < 1e-2);
    let _ = pose(&s);
}

/// The initial acceleration under a constant torque solves M q̈ = τ − b·0 (at rest,
/// undeflected: no Coriolis, friction or grasp terms).
#[test]
fn initial_acceleration_from_torque() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let s = rest(&plant);
    let tau = [Vector3::new(2.0, -1.0, 0.5), Vector3::new(-1.5, 1.0, 0.2)];
    let ds = plant.derivative(&s, &tau);
    for i in ARMS {
        let m: Matrix3<f64> = plant.arms[i].mass_matrix(&q(&s, i));
        let qdd = ds.fixed_rows::<3>(6 * i + 3).into_owned();
        assert!((m * qdd - tau[i]).norm() < 1e-12);
    }
}

#[test]
fn saturation_clamps_to_limits() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let t = plant.saturate(&Vector3::new(80.0, -60.0, 10.0));
    assert_eq!(t, Vector3::new(50.0, -50.0, 10.0));
}

#[test]
fn invalid_parameters_are_named() {
    let e = Plant::new(PlantParams { k_lin: -1.0, ..PlantParams::default() }).unwrap_err();
    assert_eq!(e.name, "grasp.k_lin");
    let e = Plant::new(PlantParams { object_mass: f64::NAN, ..PlantParams::default() }).unwrap_err();
    assert!(e.to_string().contains("object.mass"));
}

#[test]
fn unreachable_pose_is_reported() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let (arm, err) = plant.initial_state(&Vector3::new(1.5, 0.0, 0.0), &Vector3::zeros()).unwrap_err();
    assert_eq!(arm, 0);
    assert!(err.to_string().contains("reach"));
}

#[test]
fn quantization_rounds_to_encoder_ticks() {
    let tick = 2.0 * std::f64::consts::PI / 16384.0;
    let q = Plant::quantize(&Vector3::new(0.1, 1.0, -0.5), 14);
    for k in 0..3 {
        assert!(((q[k] / tick) - (q[k] / tick).round()).abs() < 1e-9);
    }
    assert!((q - Vector3::new(0.1, 1.0, -0.5)).amax() <= tick / 2.0);
}

/// A moving start: both grippers move with the object, nothing deflects.
#[test]
fn initial_velocity_moves_arms_with_the_object() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let v0 = Vector3::new(0.3, -0.2, 0.5);
    let s = plant.initial_state(&initial_pose(), &v0).unwrap();
    assert_eq!(velocity(&s), v0);
    for i in ARMS {
        let j = plant.arms[i].object_jacobian(&q(&s, i));
        assert!((j * qd(&s, i) - v0).norm() < 1e-12);
    }
    // No slip: the grasp dampers carry no force at the start.
    assert!(plant.internal_force(&s).norm() < 1e-9);
}

#[test]
fn substeps_are_bounded() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    assert_eq!(plant.substeps(1e-3), Some(4));
    assert_eq!(plant.substeps(0.1e-3), Some(1));
    assert_eq!(plant.substeps(250.0), Some(plant::MAX_SUBSTEPS));
    assert_eq!(plant.substeps(251.0), None);
    assert_eq!(plant.substeps(1e300), None);
}

/// With default parameters the plant's arms are Baxter's, bit for bit (signed zeros included),
/// so the default link parameters are exactly the arms' fixed dynamics.
#[test]
fn default_links_are_baxter_bit_for_bit() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    assert_eq!(format!("{:?}", plant.arms), format!("{:?}", [baxter_left(), baxter_right()]));
    assert!(!plant.params.limits.position && !plant.params.limits.velocity);
}

/// Link parameters reach the dynamics: scaling the masses and inertias of the left links
/// scales the left mass matrix and leaves the right one alone; a longer link moves the joints
/// of the initial inverse kinematics.
#[test]
fn link_parameters_change_the_arm() {
    let nominal = Plant::new(PlantParams::default()).unwrap();
    let mut links = BAXTER_LINKS;
    for l in links[0].iter_mut() {
        l.mass *= 1.3;
        l.izz *= 1.3;
    }
    let heavy = Plant::new(PlantParams { links, ..PlantParams::default() }).unwrap();
    let qs = Vector3::new(0.2, 1.1, -0.4);
    let (m0, m1) = (nominal.arms[0].mass_matrix(&qs), heavy.arms[0].mass_matrix(&qs));
    assert!((m1 - 1.3 * m0).norm() < 1e-12 * m0.norm());
    assert_eq!(heavy.arms[1], nominal.arms[1]);

    let mut links = BAXTER_LINKS;
    links[1][0].length *= 1.1;
    let long = Plant::new(PlantParams { links, ..PlantParams::default() }).unwrap();
    let (s0, s1) = (rest(&nominal), rest(&long));
    assert_eq!(q(&s0, 0), q(&s1, 0));
    assert!((q(&s0, 1) - q(&s1, 1)).amax() > 0.01);
    assert!((long.arms[1].object_pose(&q(&s1, 1)) - initial_pose()).norm() < 1e-9);
}

fn limited(position: bool, velocity: bool) -> Plant {
    Plant::new(PlantParams {
        limits: JointLimits { position, velocity, ..JointLimits::DEFAULT },
        ..PlantParams::default()
    })
    .unwrap()
}

/// Inside the position limits and below the speed limits the limits do nothing.
#[test]
fn limits_are_inert_inside() {
    let (free, both) = (limited(false, false), limited(true, true));
    let mut s = rest(&free);
    s.fixed_rows_mut::<3>(3).copy_from(&Vector3::new(0.3, -0.4, 0.5));
    let tau = [Vector3::new(2.0, -1.0, 0.5), Vector3::new(-1.5, 1.0, 0.2)];
    assert_eq!(both.limit_torque(&q(&s, 0), &qd(&s, 0)), Vector3::zeros());
    assert_eq!(both.derivative(&s, &tau), free.derivative(&s, &tau));
    assert_eq!(both.energy(&s), free.energy(&s));
}

/// Maximum over 2 s under an elbow torque `tau_e1` on both arms: (lowest q, highest q, fastest |q̇|)
/// over both arms, per joint.
fn excursion(plant: &Plant, tau_e1: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let tau = Vector3::new(0.0, tau_e1, 0.0);
    let mut s = rest(plant);
    let (mut lo, mut hi, mut fast) =
        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY), Vector3::zeros());
    for _ in 0..2000 {
        s = plant.advance(&s, &[tau, tau], 1e-3);
        for i in ARMS {
            lo = lo.inf(&q(&s, i));
            hi = hi.sup(&q(&s, i));
            fast = fast.sup(&qd(&s, i).abs());
        }
    }
    assert!(s.iter().all(|x| x.is_finite()));
    (lo, hi, fast)
}

/// 20 N·m on the elbows in either direction: without stops the joints leave their ranges by
/// radians; with them no joint passes a limit by more than 0.1 rad (the static penetration is
/// 20 N·m / 10⁴ N·m/rad = 2 mrad; the rest is the impact at up to 14 rad/s).
#[test]
fn position_stops_hold_the_joints() {
    let l = JointLimits::DEFAULT;
    for tau in [-20.0, 20.0] {
        let (lo, hi, _) = excursion(&limited(false, false), tau);
        let free_overshoot = (l.q_min - lo).sup(&(hi - l.q_max)).max();
        assert!(free_overshoot > 1.0, "free overshoot {free_overshoot}");
        let (lo, hi, _) = excursion(&limited(true, false), tau);
        let overshoot = (l.q_min - lo).sup(&(hi - l.q_max)).max();
        println!("tau_e1 = {tau}: overshoot without stops {free_overshoot:.2} rad, with {overshoot:.4} rad");
        assert!(overshoot < 0.1, "overshoot {overshoot}");
    }
}

/// Relative energy drift of a free, frictionless, undamped run with elastic stops over 5 s,
/// and the peak energy stored in the stops.
fn stop_energy_drift(h_internal: f64) -> (f64, f64) {
    let plant = Plant::new(PlantParams {
        d_lin: 0.0,
        d_rot: 0.0,
        viscous: Vector3::zeros(),
        coulomb: Vector3::zeros(),
        h_internal,
        limits: JointLimits { position: true, damping: 0.0, ..JointLimits::DEFAULT },
        ..PlantParams::default()
    })
    .unwrap();
    let mut s = rest(&plant);
    s.fixed_rows_mut::<3>(3).copy_from(&Vector3::new(1.5, -2.0, 2.5));
    s.fixed_rows_mut::<3>(9).copy_from(&Vector3::new(-1.0, 1.5, 3.0));
    let e0 = plant.energy(&s);
    let (mut worst, mut stop_peak): (f64, f64) = (0.0, 0.0);
    for _ in 0..5000 {
        s = plant.advance(&s, &[Vector3::zeros(); 2], 1e-3);
        worst = worst.max((plant.energy(&s) - e0).abs() / e0);
        stop_peak = stop_peak.max(ARMS.iter().map(|&i| plant.stop_energy(&q(&s, i))).sum::<f64>() / e0);
    }
    (worst, stop_peak)
}

/// The elastic part of the stops is conservative: while the joints bounce off their limits,
/// with the stop springs' energy counted, the energy drift is integration error only. RK4 loses
/// its order at the kink of the stop force, so the drift is larger than the 1e-6 of the smooth
/// case, but it shrinks faster than first order with the step (measured: about second order).
#[test]
fn elastic_stops_conserve_energy() {
    let (coarse, peak) = stop_energy_drift(0.25e-3);
    let (fine, _) = stop_energy_drift(0.0625e-3);
    println!("peak stop energy {peak:.3} E0; worst relative drift {coarse:.3e} at 0.25 ms, {fine:.3e} at 0.0625 ms");
    assert!(peak > 0.1, "the stops must have been hit");
    assert!(coarse < 1e-2 && fine < coarse / 4.0, "drift {coarse:e} -> {fine:e}");
}

/// The speed brake keeps every joint near its limit under 20 N·m on the elbows: the excess is
/// the torque the brake absorbs (the 20 N·m and the reactions of the grasp and the other
/// joints) over its coefficient 100 N·m·s/rad; bound 0.5 rad/s (measured: 0.23).
#[test]
fn speed_limits_brake_fast_joints() {
    let v = JointLimits::DEFAULT.qd_max;
    for tau in [-20.0, 20.0] {
        let (.., free) = excursion(&limited(false, false), tau);
        let (.., braked) = excursion(&limited(false, true), tau);
        println!("tau_e1 = {tau}: fastest joints without limit {free:.2?}, with {braked:.2?} rad/s");
        assert!((free - v).max() > 5.0);
        assert!((braked - v).max() < 0.5, "{braked:?}");
    }
}

#[test]
fn invalid_link_and_limit_parameters_are_named() {
    let mut links = BAXTER_LINKS;
    links[0][1].mass = 0.0;
    let e = Plant::new(PlantParams { links, ..PlantParams::default() }).unwrap_err();
    assert_eq!(e.name, "left.link2.mass");
    let mut links = BAXTER_LINKS;
    links[1][2].length = -0.1;
    assert_eq!(Plant::new(PlantParams { links, ..PlantParams::default() }).unwrap_err().name, "right.link3.length");
    let limits = JointLimits { q_min: Vector3::new(0.0, 3.0, 0.0), ..JointLimits::DEFAULT };
    let e = Plant::new(PlantParams { limits, ..PlantParams::default() }).unwrap_err();
    assert_eq!(e.to_string(), "parameter limits.q_min[2] = 3 is invalid: it must be below limits.q_max");
}

/// A restored state is refused unless the next step can start from it.
#[test]
fn restored_states_beyond_the_physical_bounds_are_refused() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let s = rest(&plant);
    let tau = [Vector3::zeros(); 2];
    plant.validate_state(&s, &tau).unwrap();
    for (at, x, what) in [
        (0, 1e308, "left joint 1 angle"),
        (0, 101.0, "left joint 1 angle"),
        (3, -1e4, "left joint 1 velocity"),
        (12, 1e3, "object pose x"),
        (17, 1e308, "object velocity theta"),
    ] {
        let mut bad = s;
        bad[at] = x;
        let e = plant.validate_state(&bad, &tau).unwrap_err();
        assert!(e.contains(what), "{e}");
    }
    let mut wound = s;
    wound[0] = 99.0; // within the bounds
    plant.validate_state(&wound, &tau).unwrap();
}
