//! The closed loop couples as it says: what the controller samples, which
//! torques the plant integrates under Gauss–Seidel and Jacobi, and that a
//! refused step changes nothing.

use gann::{Controller, Params, StepError};
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams};
use testkit::{circle, start_pose, ClosedLoop, Coupling, Path};

fn torques(step: &testkit::Step) -> [Vector3<f64>; 2] {
    [step.outputs.arms[0].tau, step.outputs.arms[1].tau]
}

#[test]
fn inputs_are_the_plant_outputs_and_the_circle_at_the_current_time() {
    let mut lp = ClosedLoop::circle_task(Controller::new(Params::default()).unwrap());
    for _ in 0..3 {
        lp.step().unwrap();
    }
    let (s, t) = (*lp.state(), lp.time());
    assert_eq!(t, 3.0 * 1e-3);
    let inputs = lp.inputs();
    assert_eq!((inputs.q, inputs.qd), ([q(&s, 0), q(&s, 1)], [qd(&s, 0), qd(&s, 1)]));
    assert_eq!(inputs.object_pose, pose(&s));
    let f1 = lp.plant.internal_force(&s);
    assert_eq!(inputs.wrench, [f1, -f1]);
    assert_eq!([inputs.xd, inputs.xd_dot, inputs.xd_ddot], circle(t));
    assert_eq!(circle(t), Path::CIRCLE.at(t).map(Vector3::from));
}

#[test]
fn gauss_seidel_applies_the_torques_just_computed_and_jacobi_the_previous_ones() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let s0 = plant.initial_state(&start_pose(), &Vector3::zeros()).unwrap();
    let h = 1e-3;
    let new = || {
        ClosedLoop::new(plant.clone(), Controller::new(Params::default()).unwrap(), &start_pose(), &Vector3::zeros(), h)
            .unwrap()
    };

    let mut gs = new();
    assert_eq!(*gs.state(), s0);
    let first = gs.step().unwrap();
    assert_eq!((first.t, first.state), (0.0, s0));
    assert!(torques(&first)[0].norm() > 0.0);
    assert_eq!(*gs.state(), plant.advance(&s0, &torques(&first), h));

    let mut jacobi = new();
    jacobi.coupling = Coupling::Jacobi;
    let first_j = jacobi.step().unwrap();
    assert_eq!(torques(&first_j), torques(&first), "the controller sampled the same state");
    let s1 = plant.advance(&s0, &[Vector3::zeros(); 2], h);
    assert_eq!(*jacobi.state(), s1, "no torque over the first step");
    let second_j = jacobi.step().unwrap();
    assert_eq!((second_j.t, second_j.state), (h, s1));
    assert_eq!(*jacobi.state(), plant.advance(&s1, &torques(&first_j), h), "one step of delay");
}

#[test]
fn a_refused_step_changes_nothing() {
    // e_y(0) = 0.28 > ρ0 = 0.2: the controller refuses the first step (Theorem 1).
    let plant = Plant::new(PlantParams::default()).unwrap();
    let x0 = Vector3::new(0.55, 0.4, 0.2);
    let mut lp =
        ClosedLoop::new(plant, Controller::new(Params::default()).unwrap(), &x0, &Vector3::zeros(), 1e-3).unwrap();
    let before = *lp.state();
    let err = lp.step().unwrap_err();
    assert!(matches!(err, StepError::InitialErrorOutsideFunnel { .. }), "{err}");
    assert_eq!((lp.time(), *lp.state()), (0.0, before));
    assert_eq!(lp.controller.step_count(), 0);
}

#[test]
fn an_unreachable_start_pose_is_refused() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let far = Vector3::new(1.5, 0.0, 0.0);
    assert!(ClosedLoop::new(plant, Controller::new(Params::default()).unwrap(), &far, &Vector3::zeros(), 1e-3).is_err());
}
