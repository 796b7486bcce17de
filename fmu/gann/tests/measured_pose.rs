//! The measured-pose law of profile 0 (docs/model.md §8): the gap `x_m − x̂_kin`
//! through two first-order stages of time constant `T_f / 2`.

use gann::{Controller, Inputs, Params, PoseSource};
use nalgebra::Vector3;

/// Both arms at the inverse kinematics of `x`, at rest, the reference at `x`,
/// the measured pose `x + gap`.
fn inputs(params: &Params, x: Vector3<f64>, gap: Vector3<f64>) -> Inputs {
    let mut inp = Inputs { xd: x, object_pose: x + gap, ..Inputs::default() };
    for i in 0..2 {
        inp.q[i] = params.arms[i].kinematics.inverse_kinematics(&x).expect("reachable");
    }
    inp
}

#[test]
fn the_gap_passes_two_stages_and_the_outputs_report_the_measured_error() {
    let p = Params { pose_source: PoseSource::Measured, ..Params::default() };
    let x = Vector3::new(0.65, 0.12, 0.0);
    let h = 1e-3;
    let c = h / (0.5 * p.fusion_time + h);
    let (g0, g1) = (Vector3::new(1e-3, -2e-3, 4e-3), Vector3::new(3e-3, 1e-3, -2e-3));
    let mut ctl = Controller::new(p).unwrap();
    let (mut first, mut d) = (g0, g0);
    let mut increments = Vec::new();
    for k in 0..200 {
        let gap = if k < 100 { g0 } else { g1 };
        let inp = inputs(&p, x, gap);
        let out = ctl.step(&inp, k as f64 * h, h).unwrap();
        if k > 0 {
            let previous = d;
            first += c * (gap - first);
            d += c * (first - d);
            increments.push(d - previous);
        }
        let filter = ctl.dynamic_state().pose_offset;
        assert!((filter[0] - first).norm() < 1e-15 && (filter[1] - d).norm() < 1e-15, "step {k}");
        // The outputs report the measured error; the law runs on x̂_kin + d.
        assert!((out.e - (inp.object_pose - inp.xd)).norm() < 1e-12, "step {k}");
    }
    // The step of the gap at k = 100 changes d's increment by at most c² |Δgap|
    // (a first-order stage would change it by c |Δgap|): d stays C¹.
    let jump = (g1 - g0).abs();
    for w in increments.windows(2) {
        let change = (w[1] - w[0]).abs();
        assert!((0..3).all(|j| change[j] <= c * c * jump[j] * (1.0 + 1e-9)), "{change}");
    }
}
