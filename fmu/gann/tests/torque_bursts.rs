//! The torque bursts of the circle task (docs/robustness.md §7): with the default
//! velocity grid of the network (`nn.v_max` = 1.5 rad/s, docs/model.md §5.9) the
//! torques oscillate at about 25 Hz in bursts before joint-velocity reversals; a
//! grid three times as wide removes them. "Burst-free" is measured against u1, the
//! same loop without the network, whose torques have no bursts.

use gann::{Controller, Mode, NnParams, Params};
use testkit::ClosedLoop;

/// 50 ms windows of the 1 ms loop.
const WINDOW: usize = 50;

/// The 20 s circle at 1 ms Gauss–Seidel with `params`: over the six joint
/// torques, the largest ratio of a window's RMS second difference to the median
/// window's (windows after the first 2 s).
fn burst_ratio(params: Params) -> f64 {
    let mut circle = ClosedLoop::circle_task(Controller::new(params).expect("valid parameters"));
    let mut tau: Vec<[f64; 6]> = Vec::with_capacity(20_000);
    for _ in 0..20_000 {
        let out = circle.step().expect("the circle runs").outputs;
        tau.push(std::array::from_fn(|m| out.arms[m / 3].tau[m % 3]));
    }
    let late = &tau[2_000..];
    (0..6)
        .map(|m| {
            let d2: Vec<f64> = late.windows(3).map(|w| w[2][m] - 2.0 * w[1][m] + w[0][m]).collect();
            let mut rms: Vec<f64> = d2
                .chunks_exact(WINDOW)
                .map(|c| (c.iter().map(|x| x * x).sum::<f64>() / WINDOW as f64).sqrt())
                .collect();
            rms.sort_by(f64::total_cmp);
            rms[rms.len() - 1] / rms[rms.len() / 2]
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_three_times_wider_velocity_grid_removes_the_torque_bursts() {
    let smooth = burst_ratio(Params { mode: Mode::U1, ..Params::default() });
    let default = burst_ratio(Params::default());
    let defaults = Params::default();
    let wide = burst_ratio(Params { nn: NnParams { v_max: 3.0 * defaults.nn.v_max, ..defaults.nn }, ..defaults });
    assert!(default > 5.0 * smooth, "default grid: burst ratio {default:.1} should show the bursts (u1: {smooth:.1})");
    assert!(wide < 2.0 * smooth, "nn.v_max x3: burst ratio {wide:.1} should be burst-free like u1 ({smooth:.1})");
}
