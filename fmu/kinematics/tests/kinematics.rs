//! Kinematics and dynamics against the Baxter data of docs/model.md §2, finite differences and the
//! Lagrangian.

use kinematics::{baxter_left, baxter_right, encoder_tick, PlanarArm, BAXTER_ENCODER_BITS};
use nalgebra::{Matrix3, Vector3};

const H: f64 = 1e-6;

fn arms() -> [PlanarArm; 2] {
    [baxter_left(), baxter_right()]
}

/// `n` points of one lap of the circle task (45) of docs/model.md §6.
fn circle(n: usize) -> impl Iterator<Item = Vector3<f64>> {
    let period = testkit::Path::CIRCLE.period;
    (0..n).map(move |i| testkit::circle(period * i as f64 / n as f64)[0])
}

/// Joint configurations around the workspace, on the IK branch.
fn configurations(arm: &PlanarArm) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    for x in [0.5, 0.6, 0.7, 0.8] {
        for y in [-0.15, 0.0, 0.15, 0.2] {
            for th in [-0.3, 0.0, 0.3] {
                if let Ok(q) = arm.inverse_kinematics(&Vector3::new(x, y, th)) {
                    out.push(q);
                }
            }
        }
    }
    assert!(out.len() > 30, "only {} reachable configurations", out.len());
    out
}

#[test]
fn spec_pose_at_circle_centre() {
    let centre = Vector3::new(0.65, 0.0, 0.0);
    let ql = baxter_left().inverse_kinematics(&centre).unwrap();
    let qr = baxter_right().inverse_kinematics(&centre).unwrap();
    // docs/model.md §2 gives these to three decimals.
    for (q, want) in [(ql, [0.140, 1.664, 0.833]), (qr, [-0.140, 1.664, 0.833])] {
        for k in 0..3 {
            assert!((q[k] - want[k]).abs() < 1.5e-3, "q = {q:?}, docs/model.md §2: {want:?}");
        }
    }
}

#[test]
fn ik_round_trip_on_circle() {
    for arm in arms() {
        for x in circle(200) {
            let q = arm.inverse_kinematics(&x).unwrap();
            let back = arm.object_pose(&q);
            assert!((back - x).norm() < 1e-12, "x = {x:?} -> {back:?}");
            assert!(q[1] > 0.0, "elbow branch");
        }
    }
}

#[test]
fn ik_rejects_out_of_reach() {
    let err = baxter_left().inverse_kinematics(&Vector3::new(2.0, 0.0, 0.0)).unwrap_err();
    assert!(matches!(err, kinematics::IkError::Unreachable { .. }), "{err}");
    assert!(baxter_left().inverse_kinematics(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
}

#[test]
fn jacobian_matches_finite_differences() {
    for arm in arms() {
        for q in configurations(&arm) {
            let j = arm.object_jacobian(&q);
            let fd = Matrix3::from_fn(|r, c| {
                let mut dq = Vector3::zeros();
                dq[c] = H;
                (arm.object_pose(&(q + dq))[r] - arm.object_pose(&(q - dq))[r]) / (2.0 * H)
            });
            assert!((j - fd).abs().max() < 1e-8, "J {j} fd {fd}");
        }
    }
}

#[test]
fn object_motion_pose_and_jacobian_equal_the_separate_evaluations() {
    for arm in arms() {
        for q in configurations(&arm) {
            for qd in [Vector3::zeros(), Vector3::new(0.4, -0.7, 1.1), Vector3::new(-3.0, 2.5, -9.0)] {
                let m = arm.object_motion(&q, &qd);
                // The pose from a chain state with heading rates is the pose without them.
                assert_eq!((m.pose, m.jacobian), (arm.object_pose(&q), arm.object_jacobian(&q)));
            }
        }
    }
}

#[test]
fn jacobian_rate_matches_finite_differences() {
    let qd = Vector3::new(0.4, -0.7, 1.1);
    for arm in arms() {
        for q in configurations(&arm) {
            let kinematics::ObjectMotion { jacobian: j, jacobian_rate: jdot, bias, .. } = arm.object_motion(&q, &qd);
            let fd = (arm.object_jacobian(&(q + H * qd)) - arm.object_jacobian(&(q - H * qd))) / (2.0 * H);
            assert!((jdot - fd).abs().max() < 1e-7, "Jdot {jdot} fd {fd}");
            assert!((bias - jdot * qd).norm() < 1e-12);
            // Second derivative of p along q(t) = q + t qd is J̇ q̇ (q̈ = 0).
            let p = |t: f64| arm.object_pose(&(q + t * qd));
            let acc = (p(1e-4) - 2.0 * p(0.0) + p(-1e-4)) / 1e-8;
            assert!((acc - bias).norm() < 1e-5, "{acc} vs {bias}");
            assert!((j - arm.object_jacobian(&q)).norm() == 0.0);
        }
    }
}

#[test]
fn mass_matrix_symmetric_positive_definite() {
    for arm in arms() {
        for q in configurations(&arm) {
            let m = arm.mass_matrix(&q);
            assert!((m - m.transpose()).abs().max() < 1e-14);
            let eig = m.symmetric_eigenvalues();
            assert!(eig.min() > 1e-3, "eigenvalues {eig}");
        }
    }
}

/// Lagrangian check: `C q̇ = Ṁ q̇ − ∂T/∂q`, and `Ṁ − 2C` is skew-symmetric
/// (Property 1), with Ṁ and ∂T/∂q from finite differences.
#[test]
fn coriolis_matches_lagrangian() {
    let qd = Vector3::new(-0.9, 0.5, 1.3);
    for arm in arms() {
        for q in configurations(&arm) {
            let c = arm.coriolis_matrix(&q, &qd);
            let mdot = (arm.mass_matrix(&(q + H * qd)) - arm.mass_matrix(&(q - H * qd))) / (2.0 * H);
            let dtdq = Vector3::from_fn(|k, _| {
                let mut dq = Vector3::zeros();
                dq[k] = H;
                (arm.kinetic_energy(&(q + dq), &qd) - arm.kinetic_energy(&(q - dq), &qd)) / (2.0 * H)
            });
            let lhs = c * qd;
            let rhs = mdot * qd - dtdq;
            assert!((lhs - rhs).norm() < 1e-6 * (1.0 + rhs.norm()), "{lhs} vs {rhs}");
            let n = mdot - 2.0 * c;
            assert!((n + n.transpose()).abs().max() < 1e-6, "Ṁ − 2C not skew: {n}");
        }
    }
}

#[test]
fn arms_mirror_each_other() {
    let (l, r) = (baxter_left(), baxter_right());
    for x in circle(20) {
        let ql = l.inverse_kinematics(&x).unwrap();
        let mirrored = Vector3::new(x.x, -x.y, -x.z);
        let qr = r.inverse_kinematics(&mirrored).unwrap();
        assert!((qr - Vector3::new(-ql.x, ql.y, ql.z)).norm() < 1e-10);
        let ml = l.mass_matrix(&ql);
        let mr = r.mass_matrix(&qr);
        // Mirroring flips the sign of joint 1 relative to joints 2-3.
        let flip = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0));
        assert!((flip * ml * flip - mr).abs().max() < 1e-12, "{ml} {mr}");
    }
}

#[test]
fn velocity_product_term_is_coriolis_times_qdot() {
    let qd = Vector3::new(0.3, 1.2, -0.8);
    for arm in arms() {
        for q in configurations(&arm) {
            let (m, bias) = arm.mass_and_bias(&arm.state(&q, &qd));
            assert!((m - arm.mass_matrix(&q)).abs().max() < 1e-14);
            assert!((bias - arm.coriolis_matrix(&q, &qd) * qd).norm() < 1e-12);
        }
    }
}

#[test]
fn a_baxter_encoder_tick_is_a_turn_in_16384() {
    assert_eq!(BAXTER_ENCODER_BITS, 14);
    assert!((encoder_tick(BAXTER_ENCODER_BITS) - 2.0 * std::f64::consts::PI / 16384.0).abs() < 1e-18);
    assert_eq!(encoder_tick(1), std::f64::consts::PI);
    assert_eq!(encoder_tick(40), encoder_tick(31), "clamped to 31 bits");
}
