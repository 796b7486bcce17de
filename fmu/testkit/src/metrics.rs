//! The validation metrics of a closed-loop run (docs/robustness.md §1), the
//! same definitions as the bench's `bench.analysis`: the worst true-pose funnel
//! ratio, the internal-force error on y over the last 5 s and the torque
//! roughness.

use crate::{ClosedLoop, Step};
use nalgebra::Vector3;

/// Start of the roughness measurement, s (after the funnel's transient).
pub const ROUGHNESS_AFTER: f64 = 2.0;
/// Window of the roughness measurement, s.
pub const ROUGHNESS_WINDOW: f64 = 0.05;
/// Length of the steady-state window at the end of a run, s.
pub const LAST: f64 = 5.0;
/// The start transient over which [`RunMetrics::start_roughness`] is taken,
/// s: where the arms (re-)enter the NN domain (docs/internal_force.md §2;
/// `bench.analysis.START_TRANSIENT`).
pub const START_TRANSIENT: (f64, f64) = (0.2, 1.2);

/// Torque roughness, N·m/s²: the largest, over the six joints and over
/// windows of [`ROUGHNESS_WINDOW`] from [`ROUGHNESS_AFTER`] (or another start) on, of the RMS of
/// the commanded torque's second difference divided by `h²`.
#[derive(Clone, Debug)]
pub struct Roughness {
    h: f64,
    after: f64,
    window: usize,
    last: [[f64; 6]; 2],
    seen: usize,
    sum_sq: [f64; 6],
    in_window: usize,
    /// The largest window RMS so far, with its window's end time and joint (0–5: left s0, e1, w1, right).
    pub max: f64,
    pub at: (f64, usize),
}

impl Roughness {
    pub fn new(h: f64) -> Roughness {
        Self::after(h, ROUGHNESS_AFTER)
    }

    /// The same measure from `after` s on instead of [`ROUGHNESS_AFTER`]
    /// (e.g. over the start transient).
    pub fn after(h: f64, after: f64) -> Roughness {
        Roughness {
            h,
            after,
            window: ((ROUGHNESS_WINDOW / h).round() as usize).max(1),
            last: [[0.0; 6]; 2],
            seen: 0,
            sum_sq: [0.0; 6],
            in_window: 0,
            max: 0.0,
            at: (f64::NAN, 0),
        }
    }

    /// The commanded torques of both arms at `t`.
    pub fn push(&mut self, t: f64, tau: [f64; 6]) {
        if t < self.after - 1e-9 {
            return;
        }
        if self.seen >= 2 {
            for (m, sum) in self.sum_sq.iter_mut().enumerate() {
                let d2 = (tau[m] - 2.0 * self.last[1][m] + self.last[0][m]) / (self.h * self.h);
                *sum += d2 * d2;
            }
            self.in_window += 1;
            if self.in_window == self.window {
                for (m, sum) in self.sum_sq.iter().enumerate() {
                    let rms = (sum / self.window as f64).sqrt();
                    if rms > self.max {
                        self.max = rms;
                        self.at = (t, m);
                    }
                }
                self.sum_sq = [0.0; 6];
                self.in_window = 0;
            }
        }
        self.last = [self.last[1], tau];
        self.seen += 1;
    }
}

/// What [`run`] measured.
#[derive(Clone, Debug)]
pub struct RunMetrics {
    /// Max over the run of `|e|/bound` of the plant's true object pose, per axis.
    pub worst_true: Vector3<f64>,
    /// Max over the run of the controller's own `ξ`, per axis.
    pub worst_controller: Vector3<f64>,
    /// RMS of `f_1 − f_d1` on y over the last [`LAST`] s, N.
    pub force_rms_y: f64,
    pub roughness: Roughness,
    /// The same roughness over [`START_TRANSIENT`] (not part of the validation's metric).
    pub start_roughness: Roughness,
    /// Fractions of the steps after [`ROUGHNESS_AFTER`] with a saturated
    /// torque and with a switching weight below 1 (either arm).
    pub saturated: f64,
    pub switch_dips: f64,
    /// Why the run stopped early (a refused step or a non-finite plant state).
    pub stopped: Option<String>,
}

impl RunMetrics {
    /// The run completed and the true error stayed inside the funnel.
    pub fn held(&self) -> bool {
        self.stopped.is_none() && self.worst_true.max() < 1.0
    }
}

/// Run `circle` for `duration` s and measure it.
pub fn run(circle: &mut ClosedLoop, duration: f64) -> RunMetrics {
    let h = circle.h();
    let n = (duration / h).round() as usize;
    let fd = circle.controller.params().arms[0].fd;
    let mut m = RunMetrics {
        worst_true: Vector3::zeros(),
        worst_controller: Vector3::zeros(),
        force_rms_y: f64::NAN,
        roughness: Roughness::new(h),
        start_roughness: Roughness::after(h, START_TRANSIENT.0),
        saturated: 0.0,
        switch_dips: 0.0,
        stopped: None,
    };
    let (mut late, mut fy_sq, mut fy_n) = (0usize, 0.0, 0usize);
    for _ in 0..n {
        let step @ Step { t, state, outputs: out, .. } = match circle.step() {
            Ok(step) => step,
            Err(e) => {
                m.stopped = Some(format!("t = {}: {e}", circle.time()));
                return m;
            }
        };
        m.worst_true = m.worst_true.sup(&step.true_funnel_ratio());
        m.worst_controller = m.worst_controller.sup(&out.xi);
        let tau = std::array::from_fn(|j| out.arms[j / 3].tau[j % 3]);
        m.roughness.push(t, tau);
        if t < START_TRANSIENT.1 {
            m.start_roughness.push(t, tau);
        }
        if t >= ROUGHNESS_AFTER {
            late += 1;
            m.saturated += f64::from(u8::from(out.arms.iter().any(|a| a.saturated)));
            m.switch_dips += f64::from(u8::from(out.arms.iter().any(|a| a.outside_nn_domain)));
        }
        if t >= duration - LAST - 1e-9 {
            fy_sq += (circle.plant.internal_force(&state).y - fd.y).powi(2);
            fy_n += 1;
        }
        if !circle.state().iter().all(|x| x.is_finite()) {
            m.stopped = Some(format!("t = {t}: the plant state is not finite"));
            return m;
        }
    }
    m.saturated /= late.max(1) as f64;
    m.switch_dips /= late.max(1) as f64;
    m.force_rms_y = (fy_sq / fy_n.max(1) as f64).sqrt();
    m
}
