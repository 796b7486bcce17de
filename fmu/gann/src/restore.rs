//! Validation of a restored [`DynamicState`] (docs/reliability.md, "State
//! format rules"): every number a run can reach, consistent with the
//! parameters and with the communication point it was saved at.

use crate::controller::DynamicState;
use crate::params::{Params, Profile};
use nalgebra::Vector3;

/// Largest restored pose offset, m or rad: a hundred times the reach of
/// arms of the declared link lengths (`kin.*`, docs/model.md §5.1), so no
/// offset a run reaches is refused, and far below where the error `e` of the
/// next step would overflow.
pub const OFFSET_BOUND: f64 = 1e3;

/// `|x| ≤ bound`, false for NaN.
fn within(x: f64, bound: f64) -> bool {
    x.abs() <= bound
}

impl DynamicState {
    /// `Err` naming what is wrong unless this state can have been reached by
    /// a run with `params` that started at `start_time` and stands at the
    /// communication point `time` (both as the FMU's run records them):
    ///
    /// * the start time is the run's, the step count is 0 exactly at the start
    ///   time, and the funnel flag is down before the first step;
    /// * the funnel lag `λ` lies in `[0, time − start_time]` (it grows by the
    ///   steps during which a torque saturated, docs/robustness.md §2.2) and is
    ///   0 in profile 1;
    /// * the measured-pose offset `d` is 0 unless `pose.source` = 1 in profile 0
    ///   (docs/model.md §8), the per-arm offset `δ_0` is 0 unless per-arm tracking
    ///   or that measured-pose law, with `T_δ > 0`, and the
    ///   internal-force integrator is 0 with the loop off (`force.feedback` off or
    ///   profile 1) and within
    ///   `±force.limit` (its clamp, docs/internal_force.md) with it on;
    /// * the joint-angle estimates, velocities and their time are 0 before the
    ///   first step and without an encoder tick ([`Params::encoder_tick`]); with
    ///   one the time lies in `[start_time, time)`;
    /// * both offsets, differences of object poses, within ±[`OFFSET_BOUND`].
    pub fn validate(&self, params: &Params, start_time: f64, time: f64) -> Result<(), String> {
        if self.start_time.to_bits() != start_time.to_bits() {
            return Err(format!(
                "controller start time {:e} s differs from the experiment's start time {start_time:e} s",
                self.start_time
            ));
        }
        if (self.steps == 0) != (time == start_time) {
            return Err(format!(
                "{} steps taken at t = {time:e} s, start time {start_time:e} s: a step count is 0 exactly at the start time",
                self.steps
            ));
        }
        if self.outside_funnel && self.steps == 0 {
            return Err("the funnel flag is raised before the first step".into());
        }
        let elapsed = time - start_time;
        let slack = 1e-9 * elapsed.max(1.0);
        if !(self.funnel_lag >= 0.0 && self.funnel_lag <= elapsed + slack) {
            return Err(format!(
                "funnel lag {:e} s outside [0, t - t0] = [0, {elapsed:e}] s: the funnel clock cannot stand still longer than the run",
                self.funnel_lag
            ));
        }
        if params.profile == Profile::Paper && self.funnel_lag != 0.0 {
            return Err(format!("funnel lag {:e} s in profile 1, which never stops the funnel clock", self.funnel_lag));
        }
        let offsets = [
            ("measured-pose offset", &self.pose_offset[0]),
            ("measured-pose offset", &self.pose_offset[1]),
            ("per-arm offset", &self.squeeze_offset),
        ];
        for (what, v) in offsets {
            if let Some(k) = (0..3).find(|&k| !within(v[k], OFFSET_BOUND)) {
                return Err(format!("{what} component {} = {:e} beyond +-{OFFSET_BOUND:e}", k + 1, v[k]));
            }
        }
        let zero = |v: &Vector3<f64>| v.iter().all(|&x| x == 0.0);
        if !params.measured_pose_law() && !self.pose_offset.iter().all(zero) {
            return Err(format!(
                "measured-pose offset {:?} {:?} with pose.source {} in profile {}",
                self.pose_offset[0].as_slice(),
                self.pose_offset[1].as_slice(),
                params.pose_source.index(),
                params.profile.index()
            ));
        }
        let offset_used = params.relative_motion() && params.offset_time > 0.0;
        if !offset_used && !zero(&self.squeeze_offset) {
            return Err(format!(
                "per-arm offset {:?} without per-arm tracking (or pose.source 1 in profile 0) and tracking.offset_time > 0",
                self.squeeze_offset.as_slice()
            ));
        }
        if !params.force_loop_runs() && !zero(&self.force_integral) {
            return Err(format!(
                "internal-force integrator {:?} with the loop off (force.feedback off or profile 1)",
                self.force_integral.as_slice()
            ));
        }
        let filter_used = params.force_loop_runs() && params.force.kp_filter > 0.0;
        if !filter_used && !zero(&self.force_filtered) {
            return Err(format!(
                "internal-force filter state {:?} without the filter (force.kp_filter = 0, force.feedback off or profile 1)",
                self.force_filtered.as_slice()
            ));
        }
        let estimating = params.encoder_tick() > 0.0 && self.steps > 0;
        if estimating && !(self.angle_time >= start_time && self.angle_time < time) {
            return Err(format!(
                "joint-angle estimate taken at t = {:e} s, expected in [{start_time:e}, {time:e}) s",
                self.angle_time
            ));
        }
        let unused = self.angles.iter().chain(&self.angle_rates).all(zero) && self.angle_time == 0.0;
        if !estimating && !unused {
            return Err(format!(
                "joint-angle estimate {:?} {:?} without quantised angles (encoder.quantize off or profile 1) or before the first step",
                self.angles[0].as_slice(),
                self.angles[1].as_slice()
            ));
        }
        let walks = |k: usize| params.force_loop_runs() && params.force.reference_rate[k] > 0.0;
        if let Some(k) = (0..3).find(|&k| !walks(k) && self.force_reference_offset[k] != 0.0) {
            return Err(format!(
                "internal-force reference offset component {} = {:e} without a walking reference (force.reference_rate[{}] = 0, force.feedback off or profile 1)",
                k + 1,
                self.force_reference_offset[k],
                k + 1
            ));
        }
        let loop_ran = params.force_loop_runs() && self.steps > 0;
        let gate_allowed = if loop_ran { 1.0 } else { 0.0 };
        if !(0.0..=gate_allowed).contains(&self.force_gate) {
            return Err(format!(
                "internal-force gate {:e} outside [0, {gate_allowed}] (0 with the loop off or before the first step)",
                self.force_gate
            ));
        }
        if let Some(k) = (0..3).find(|&k| !within(self.force_integral[k], params.force.limit[k])) {
            return Err(format!(
                "internal-force integrator component {} = {:e} beyond force.limit = {:e}",
                k + 1,
                self.force_integral[k],
                params.force.limit[k]
            ));
        }
        if self.force_engaged && !loop_ran {
            return Err("internal-force loop engaged with the loop off or before the first step".into());
        }
        if !self.force_engaged && !zero(&self.force_integral) {
            return Err(format!(
                "internal-force integrator {:?} before the loop has engaged (it integrates only once engaged)",
                self.force_integral.as_slice()
            ));
        }
        Ok(())
    }
}
