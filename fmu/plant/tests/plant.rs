//! Plant physics: equilibrium, energy, potential gradients, torque mapping, squeeze.

use nalgebra::{Matrix3, Vector3};
use plant::{pose, q, qd, velocity, Plant, PlantParams, State, ARMS};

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
            assert!((g[i].joint_torque[k] - want).abs() < 1e-5, "arm {i} joint {k}: {} vs {want}", g[i].joint_torque[k]);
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
