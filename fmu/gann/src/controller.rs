//! The bimanual GANN controller: one step of docs/model.md §5 for both arms.

use crate::encoder;
use crate::funnel::{self, FunnelBounds};
use crate::internal_force::{self, Tracking};
use crate::parallel::ArmWorker;
use crate::params::{Mode, ParamError, Params, PoseSource, Profile, ARM_NAMES};
use crate::rbf::{self, Factors, Rbf};
use crate::robust;
use crate::switching::Switching;
use crate::virtual_control::{self, PseudoInverse};
use nalgebra::Vector3;
use std::fmt;

/// The step the sampled-data law assumes in [`Controller::evaluate`] (no step
/// is known there): the default communication step, s.
pub const NOMINAL_STEP: f64 = 1e-3;

/// Left (`0`) or right (`1`) arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arm {
    Left = 0,
    Right = 1,
}

impl Arm {
    pub const BOTH: [Arm; 2] = [Arm::Left, Arm::Right];

    pub fn index(self) -> usize {
        self as usize
    }

    /// FMI prefix: `left` / `right`.
    pub fn name(self) -> &'static str {
        ARM_NAMES[self as usize]
    }
}

/// The signals the controller samples at a communication point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Joint angles `q_i` (s0, e1, w1), rad, `[left, right]`.
    pub q: [Vector3<f64>; 2],
    /// Joint velocities `q̇_i`, rad/s.
    pub qd: [Vector3<f64>; 2],
    /// Desired object pose `x_d` and its first two derivatives (analytic).
    pub xd: Vector3<f64>,
    pub xd_dot: Vector3<f64>,
    pub xd_ddot: Vector3<f64>,
    /// Measured object pose `x_m` (x, y, θ), used when `pose.source` is 1
    /// (docs/robustness.md §4).
    pub object_pose: Vector3<f64>,
    /// Measured grasp wrenches `(F_x, F_y, M_z)` of `[left, right]` (FMI
    /// `left.f`, `right.f`); used only by the internal-force loop (docs/internal_force.md).
    pub wrench: [Vector3<f64>; 2],
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            q: [Vector3::zeros(); 2],
            qd: [Vector3::zeros(); 2],
            xd: Vector3::zeros(),
            xd_dot: Vector3::zeros(),
            xd_ddot: Vector3::zeros(),
            object_pose: Vector3::zeros(),
            wrench: [Vector3::zeros(); 2],
        }
    }
}

/// Per-arm results of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmOutputs {
    /// Torque (32) after saturation to `±tau_max`, N·m.
    pub tau: Vector3<f64>,
    /// Torque (32) before saturation.
    pub tau_unsaturated: Vector3<f64>,
    /// Some `|τ_j|` exceeded `tau_max_j` and was clipped.
    pub saturated: bool,
    /// `p_i(q_i)`, the object pose through this arm's grasp (1).
    pub pose: Vector3<f64>,
    /// Virtual control `α_i` (19), its analytic derivative, and `z_i = q̇_i − α_i` (8).
    pub alpha: Vector3<f64>,
    pub alpha_dot: Vector3<f64>,
    pub z: Vector3<f64>,
    /// `M_i` of (30) (`Q_i = M_i I`); evaluated in every mode (in u1/u2 only
    /// as a diagnostic).
    pub switch_weight: f64,
    /// `M_i < 1`: `Z_i` has left the NN active region Ω_1 (the robust term takes part).
    pub outside_nn_domain: bool,
    /// NN output `F̂_i = Ŵ_iᵀ S_i` (23) with the weights the torque used (0 in u1/u2).
    pub f_hat: Vector3<f64>,
    /// Known bound `f^U` and robust term `Φ^b` of (33) (0 in u1/u2).
    pub f_upper: Vector3<f64>,
    pub phi_b: Vector3<f64>,
    /// Column norms `‖Ŵ_ij‖` after this call (after the update in `step`).
    pub weight_norm: Vector3<f64>,
    /// `J_i` was ill conditioned and `J_i⁺` came from the SVD branch.
    pub pseudo_inverse_svd: bool,
}

/// Results of one evaluation for both arms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    pub arms: [ArmOutputs; 2],
    /// Shared object pose estimate `x̂ = ½ (p_1(q_1) + p_2(q_2))` (docs/model.md §5.1).
    pub xhat: Vector3<f64>,
    /// `e = x̂ − x_d` (8) and `ė = ½ Σ J_i q̇_i − ẋ_d`.
    pub e: Vector3<f64>,
    pub e_dot: Vector3<f64>,
    /// Funnel bounds `φ_a` (lower) and `φ_b` (upper) of (9).
    pub bound_lower: Vector3<f64>,
    pub bound_upper: Vector3<f64>,
    /// `ξ` of (10), NOT clamped (`ξ_k ≥ 1` ⇔ axis k outside the funnel).
    pub xi: Vector3<f64>,
    /// Transient control `P` (15) (with `ξ` clamped to `xi_max`; 0 in u2).
    pub p: Vector3<f64>,
    /// `σ` of (19) (0 in u2).
    pub sigma: Vector3<f64>,
    /// Per axis and overall: `ξ_k ≥ 1`.
    pub outside_axes: [bool; 3],
    pub outside_funnel: bool,
    /// Saturation-aware funnel (docs/robustness.md §2.2): the bounds above are
    /// those of (9) at the funnel clock `t − t0 − λ`, wider than at `t − t0` by
    /// `r_k = φ_k(t − t0 − λ) − φ_k(t − t0)` (0 in profile 1).
    pub funnel_relaxation: Vector3<f64>,
    /// `step` only: a torque saturated at this step, so the funnel clock does
    /// not advance over this step (never in profile 1).
    pub funnel_relaxing: bool,
    /// `step` only: the error has just left the funnel (it was inside at the
    /// previous step). The FMU logs one warning per such entry.
    pub left_funnel_now: bool,
    /// Internal-force loop (docs/internal_force.md): error `f̃ = ½ (F_1 − F_2) − f_d`
    /// of the measured wrenches and the null-space correction `u` (both 0 when the loop is off).
    pub force_error: Vector3<f64>,
    pub force_correction: Vector3<f64>,
    /// Offset `f_r − f_d` of the loop's reference (docs/internal_force.md (F0R)): the loop
    /// acts on `f̃ − (f_r − f_d)`; 0 with `force.reference_rate` = 0 or the loop off.
    pub force_reference_offset: Vector3<f64>,
    /// Gate `M̲` of the loop: `min(M_1, M_2)` of (30) in mode gann, 1 in u1/u2 (0 when the loop is off).
    pub force_gate: f64,
    /// The loop is on and the wrench inputs carry a measurement (not all six
    /// at their start value 0).
    pub force_active: bool,
}

/// The internal-force loop's error `f̃`, correction `u`, reference offset,
/// gate and whether it runs on a measurement: the fields of [`Outputs`] of
/// the same names (all 0 and false with the loop off).
#[derive(Default)]
struct ForceLoopStep {
    error: Vector3<f64>,
    correction: Vector3<f64>,
    reference_offset: Vector3<f64>,
    gate: f64,
    active: bool,
}

/// Why a step was refused. Nothing changed.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// An input (FMI name) is NaN or infinite.
    NotFinite { input: String, value: f64 },
    /// `h` is not a positive finite number.
    BadStepSize { h: f64 },
    /// `h Θ_i γ_i ≥ 1`: the explicit Euler step of the leakage in (34) would
    /// flip the weights' sign (and overflow for huge `h`).
    StepTooLongForAdaptation { h: f64, limit: f64 },
    /// Theorem 1 needs `φ_a,k(0) < e_k(0) < φ_b,k(0)` at the first step.
    InitialErrorOutsideFunnel { e: Vector3<f64>, lower: Vector3<f64>, upper: Vector3<f64> },
    /// An intermediate result was not finite (e.g. inputs so large that it overflows).
    Numerical { what: &'static str },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::NotFinite { input, value } => write!(f, "input {input} = {value} is not finite"),
            StepError::BadStepSize { h } => write!(f, "communication step size {h} must be finite and > 0"),
            StepError::StepTooLongForAdaptation { h, limit } => write!(
                f,
                "communication step size {h} s is too long for the explicit Euler step of the adaptation law (34): \
                 h Theta gamma must stay below 1, i.e. h < {limit} s"
            ),
            StepError::InitialErrorOutsideFunnel { e, lower, upper } => write!(
                f,
                "initial tracking error e(0) = ({:.6}, {:.6}, {:.6}) is not strictly inside the funnel \
                 (phi_a(0), phi_b(0)) = (({:.6}, {:.6}, {:.6}), ({:.6}, {:.6}, {:.6})) on every axis, \
                 as Theorem 1 requires",
                e[0], e[1], e[2], lower[0], lower[1], lower[2], upper[0], upper[1], upper[2]
            ),
            StepError::Numerical { what } => write!(f, "{what} is not finite"),
        }
    }
}

impl std::error::Error for StepError {}

/// The controller's evolving state apart from the weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicState {
    /// Experiment start time (funnel time is `t − start_time`).
    pub start_time: f64,
    /// Completed steps (0 before the first step: the Theorem-1 check is pending).
    pub steps: u64,
    /// The error was outside the funnel at the last step.
    pub outside_funnel: bool,
    /// Squared column norms `‖Ŵ_ij‖²` (kept up to date without a pass over `Ŵ`).
    pub weight_norm_sq: [Vector3<f64>; 2],
    /// Funnel lag `λ`, s: the time the funnel clock stood still because a
    /// torque saturated (docs/robustness.md §2.2; 0 in profile 1).
    pub funnel_lag: f64,
    /// Measured pose in profile 0 only: the two stages `[d', d]` of the
    /// low-pass of the gap `x_m − x̂_kin`; `d` corrects the pose (docs/model.md §8).
    pub pose_offset: [Vector3<f64>; 2],
    /// Integrator `v` of the internal-force loop (docs/internal_force.md), N, N, N·m.
    pub force_integral: Vector3<f64>,
    /// The internal-force loop's low-passed error `f̃_F` of its proportional
    /// path (docs/internal_force.md §2), N, N, N·m; 0 while `force.kp_filter` = 0.
    pub force_filtered: Vector3<f64>,
    /// The internal-force loop's gate `M̲` at the last step, rate-limited
    /// ([`internal_force::gate`]); 0 before the first step and while the loop is off.
    pub force_gate: f64,
    /// The offset `f_r − f_d` of the loop's reference at the last step
    /// ([`internal_force::reference_offset`]), N, N, N·m; 0 with `force.reference_rate` = 0.
    pub force_reference_offset: Vector3<f64>,
    /// The loop has acted on a measurement (gate > 0 with the wrench inputs
    /// connected) at an earlier step: its reference no longer follows the
    /// measurement (docs/internal_force.md (F0R)).
    pub force_engaged: bool,
    /// Internal offset `δ_0` removed from the per-arm errors (docs/internal_force.md), m, m, rad.
    pub squeeze_offset: Vector3<f64>,
    /// The joint-angle estimate `q̂`, the measured velocity `[left, right]`
    /// and the communication point of the last step ([`crate::encoder`]; 0
    /// unless `encoder.quantize` in profile 0).
    pub angles: [Vector3<f64>; 2],
    pub angle_rates: [Vector3<f64>; 2],
    pub angle_time: f64,
}

/// GANN controller of both arms (docs/model.md §5). The weights (2 × l × 3
/// doubles, cache-line aligned, with their deferred updates: [`rbf::Weights`])
/// are allocated once in [`Controller::new`]; `step` and `evaluate`
/// do not allocate (except for an error message). With `threads` = 2 the
/// controller owns a worker thread ([`crate::parallel`]; a clone starts its
/// own, dropping the controller joins it).
#[derive(Clone, Debug)]
pub struct Controller {
    params: Params,
    rbf: Rbf,
    switching: Switching,
    weights: [rbf::Weights; 2],
    state: DynamicState,
    worker: Option<ArmWorker>,
}

/// What one arm needs for the NN pass and for the torque.
#[derive(Clone, Copy)]
struct ArmPre {
    j: nalgebra::Matrix3<f64>,
    /// Transient control (15) this arm applies: `P` of the shared error, or of
    /// its own error with per-arm tracking.
    p: Vector3<f64>,
    factors: Factors,
    norm_s_sq: f64,
    /// The measured-pose filter `[d', d]` after this step (the same in both arms' entries).
    pose_offset: [Vector3<f64>; 2],
    /// The joint angles the law used ([`Controller::joint_angles`]).
    angles: Vector3<f64>,
}

/// What [`Controller::prepare`] computes once for both arms.
#[derive(Clone, Copy)]
struct Shared {
    /// `p_i(q_i)` (1).
    pose: [Vector3<f64>; 2],
    /// `(J_i, J̇_i)`.
    jac: [(nalgebra::Matrix3<f64>, nalgebra::Matrix3<f64>); 2],
    /// `e` of (8) the law uses and its derivative.
    e: Vector3<f64>,
    e_dot: Vector3<f64>,
    b: FunnelBounds,
    /// `σ` of (19) and its derivative.
    sigma: Vector3<f64>,
    sigma_dot: Vector3<f64>,
    /// `P` of (15) of the shared error, weighted.
    pv: Vector3<f64>,
    barrier_weight: f64,
    pose_offset: [Vector3<f64>; 2],
}

impl Controller {
    /// Validate `params` and allocate `Ŵ_i(0) = 0`. Start time 0.
    pub fn new(params: Params) -> Result<Controller, ParamError> {
        params.validate()?;
        let rbf = Rbf::new(&params.nn, params.alpha_dot_max());
        let switching = Switching::new(&params.switch, &rbf);
        let worker = if params.threads == 2 && params.mode.uses_network() {
            let started = ArmWorker::start();
            Some(started.map_err(|e| ParamError::new("threads", 2.0, format!("1: no worker thread ({e})")))?)
        } else {
            None
        };
        Ok(Controller {
            worker,
            params,
            rbf,
            switching,
            weights: [rbf::Weights::zeros(&rbf), rbf::Weights::zeros(&rbf)],
            state: DynamicState {
                start_time: 0.0,
                steps: 0,
                outside_funnel: false,
                weight_norm_sq: [Vector3::zeros(); 2],
                funnel_lag: 0.0,
                pose_offset: [Vector3::zeros(); 2],
                force_integral: Vector3::zeros(),
                force_filtered: Vector3::zeros(),
                force_gate: 0.0,
                force_reference_offset: Vector3::zeros(),
                force_engaged: false,
                squeeze_offset: Vector3::zeros(),
                angles: [Vector3::zeros(); 2],
                angle_rates: [Vector3::zeros(); 2],
                angle_time: 0.0,
            },
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn rbf(&self) -> &Rbf {
        &self.rbf
    }

    /// Mutable access to the network grid (only to choose the kernel).
    #[cfg(feature = "testing")]
    pub fn rbf_mut(&mut self) -> &mut Rbf {
        &mut self.rbf
    }

    pub fn switching(&self) -> &Switching {
        &self.switching
    }

    /// The experiment start time (`fmi2SetupExperiment`'s `startTime`).
    pub fn set_start_time(&mut self, t0: f64) {
        self.state.start_time = t0;
    }

    pub fn start_time(&self) -> f64 {
        self.state.start_time
    }

    pub fn step_count(&self) -> u64 {
        self.state.steps
    }

    /// `Ŵ_i` exactly (its pending updates folded in; allocates), flat
    /// node-major: `w[3·node + j]` (group A nodes, then group B).
    pub fn weights(&self, arm: Arm) -> Vec<f64> {
        self.weights[arm.index()].folded(&self.rbf)
    }

    /// `Ŵ_i` as the controller holds it: stored part, scalar decay and
    /// pending updates (what the FMU state saves).
    pub fn adaptive_weights(&self, arm: Arm) -> &rbf::Weights {
        &self.weights[arm.index()]
    }

    /// Apply the weight updates of (34) by `scheme` (by default deferred
    /// over [`rbf::deferred::default_slices`] slices; the direct kernel is
    /// the reference of the tests). Folds what is pending first; an
    /// unsupported slice count changes nothing.
    #[cfg(feature = "testing")]
    pub fn set_update_scheme(&mut self, scheme: rbf::UpdateScheme) -> Result<(), String> {
        for w in &mut self.weights {
            w.set_scheme(&self.rbf, scheme)?;
        }
        Ok(())
    }

    /// Replace `Ŵ_i` (length [`Rbf::weight_len`], all finite).
    #[cfg(feature = "testing")]
    pub fn set_weights(&mut self, arm: Arm, w: &[f64]) -> Result<(), String> {
        if w.len() != self.rbf.weight_len() {
            return Err(format!("weight vector has {} entries, expected {}", w.len(), self.rbf.weight_len()));
        }
        if let Some(x) = w.iter().find(|x| !x.is_finite()) {
            return Err(format!("weight {x} is not finite"));
        }
        self.weights[arm.index()].set(w);
        self.state.weight_norm_sq[arm.index()] = column_norm_sq(w);
        Ok(())
    }

    pub fn dynamic_state(&self) -> DynamicState {
        self.state
    }

    /// Restore a saved state: `fill` receives the left and right weights to
    /// overwrite ([`rbf::Weights::load`]). The caller must have validated its
    /// data first (this cannot fail), including that `state.weight_norm_sq`
    /// agrees with the weights.
    pub fn restore(&mut self, state: DynamicState, fill: impl FnOnce(&mut rbf::Weights, &mut rbf::Weights)) {
        let [l, r] = &mut self.weights;
        fill(l, r);
        self.state = state;
    }

    /// Column norms `‖Ŵ_ij‖` of arm `i`.
    pub fn weight_norm(&self, arm: Arm) -> Vector3<f64> {
        self.state.weight_norm_sq[arm.index()].map(|x| x.max(0.0).sqrt())
    }

    /// Evaluate the control law at `(inputs, t)` with the current weights,
    /// WITHOUT adaptation and WITHOUT the Theorem-1 funnel check (used at
    /// `fmi2ExitInitializationMode`). `&self`: nothing changes.
    pub fn evaluate(&self, inputs: &Inputs, t: f64) -> Result<Outputs, StepError> {
        let (mut out, pre) = self.prepare(inputs, t, NOMINAL_STEP)?;
        for arm in Arm::BOTH {
            let i = arm.index();
            if self.params.mode.uses_network() {
                out.arms[i].f_hat = self.rbf.output(&pre[i].factors, &self.weights[i]);
            }
            self.finish_arm(&mut out, &pre[i], i);
        }
        Ok(out)
    }

    /// One communication step: sample `inputs` at `t`, compute the torques
    /// for `[t, t+h)` with the weights `Ŵ(t)`, and advance the weights to
    /// `t + h` by one explicit-Euler step of (34):
    /// `Ŵ_ij ← Ŵ_ij + h Θ (M_i S z_ij − γ Ŵ_ij)`.
    /// At the first step, `e(t)` must be strictly inside the funnel (Theorem 1).
    /// On `Err` nothing has changed.
    pub fn step(&mut self, inputs: &Inputs, t: f64, h: f64) -> Result<Outputs, StepError> {
        self.check_step(h)?;
        let (mut out, pre) = self.prepare(inputs, t, h)?;
        if self.state.steps == 0 {
            let inside = (0..3).all(|k| out.bound_lower[k] < out.e[k] && out.e[k] < out.bound_upper[k]);
            if !inside {
                return Err(StepError::InitialErrorOutsideFunnel {
                    e: out.e,
                    lower: out.bound_lower,
                    upper: out.bound_upper,
                });
            }
        }
        if self.params.mode.uses_network() {
            self.check_nn_bound(&out, &pre, h)?;
        }
        // From here on the step cannot fail.
        if self.params.mode.uses_network() {
            let arms = &self.params.arms;
            let decay = [0, 1].map(|i| 1.0 - h * arms[i].theta * arms[i].gamma);
            let gain = [0, 1].map(|i| (h * arms[i].theta * out.arms[i].switch_weight) * out.arms[i].z);
            // Both arms' network passes: one after the other, or the right arm's on the worker.
            let (rbf, [left, right]) = (&self.rbf, &mut self.weights);
            let f_hat = match &self.worker {
                Some(worker) => {
                    let (l, r) = worker.run(rbf, &pre[1].factors, right, decay[1], &gain[1], || {
                        rbf.output_and_update(&pre[0].factors, left, decay[0], &gain[0])
                    });
                    [l, r]
                }
                None => [
                    rbf.output_and_update(&pre[0].factors, left, decay[0], &gain[0]),
                    rbf.output_and_update(&pre[1].factors, right, decay[1], &gain[1]),
                ],
            };
            for i in 0..2 {
                let (decay, gain, f_hat) = (decay[i], gain[i], f_hat[i]);
                out.arms[i].f_hat = f_hat;
                // ‖d w + g s‖² = d² ‖w‖² + 2 d g (wᵀs) + g² ‖s‖², with wᵀs = F̂
                // (the exact weights' output: the pending updates included).
                let n2 = &mut self.state.weight_norm_sq[i];
                for j in 0..3 {
                    n2[j] = (decay * decay * n2[j]
                        + 2.0 * decay * gain[j] * f_hat[j]
                        + gain[j] * gain[j] * pre[i].norm_s_sq)
                        .max(0.0);
                }
            }
        }
        for i in 0..2 {
            self.finish_arm(&mut out, &pre[i], i);
        }
        if self.params.profile == Profile::Sampled {
            out.funnel_relaxing = out.arms.iter().any(|a| a.saturated);
            if out.funnel_relaxing {
                self.state.funnel_lag += h;
            }
        }
        self.state.pose_offset = pre[0].pose_offset;
        if self.params.encoder_tick() > 0.0 {
            self.state.angles = [pre[0].angles, pre[1].angles];
            self.state.angle_rates = inputs.qd;
            self.state.angle_time = t;
        }
        if self.params.relative_motion() {
            let (d0, d0_dot) = self.squeeze_offset(&(out.arms[0].pose - out.arms[1].pose));
            self.state.squeeze_offset = d0 + h * d0_dot;
        }
        if self.params.force_loop_runs() {
            let (scale_p, scale_i) = self.force_scale(h);
            self.state.force_gate = out.force_gate;
            self.state.force_reference_offset = out.force_reference_offset;
            self.state.force_engaged |= out.force_gate > 0.0 && out.force_active;
            let error = out.force_error - out.force_reference_offset;
            let rate_step = out.force_gate * h * scale_i;
            self.state.force_integral =
                internal_force::integrate(&self.params.force, &self.state.force_integral, &error, rate_step);
            if self.params.force.kp_filter > 0.0 {
                self.state.force_filtered =
                    internal_force::filtered(&self.params.force, &self.state.force_filtered, &error, scale_p);
            }
        }
        out.left_funnel_now = out.outside_funnel && !self.state.outside_funnel;
        self.state.outside_funnel = out.outside_funnel;
        self.state.steps += 1;
        Ok(out)
    }

    /// The joint angles the law uses at `t`: the measured ones, or with an
    /// encoder tick ([`Params::encoder_tick`]) after the first step their
    /// estimate between ticks over the time since the last step
    /// ([`encoder::estimate`]).
    fn joint_angles(&self, inp: &Inputs, t: f64) -> [Vector3<f64>; 2] {
        let tick = self.params.encoder_tick();
        if tick == 0.0 || self.state.steps == 0 {
            return inp.q;
        }
        let (s, dt) = (&self.state, t - self.state.angle_time);
        [0, 1].map(|i| encoder::estimate(&s.angles[i], &s.angle_rates[i], &inp.qd[i], &inp.q[i], dt, tick))
    }

    /// Factors `(c_P, c_I)` on the force loop's gains at step `h`
    /// (docs/robustness.md §2): `c_P = min(1, √(h_FP / h))`, `c_I = min(1, h_FI / h)`.
    fn force_scale(&self, h: f64) -> (f64, f64) {
        let f = &self.params.force;
        match self.params.profile {
            Profile::Paper => (1.0, 1.0),
            Profile::Sampled => ((f.kp_step / h).sqrt().min(1.0), (f.ki_step / h).min(1.0)),
        }
    }

    /// `δ_0` and `δ̇_0` of per-arm tracking: `δ̇_0 = (δ − δ_0)/T_δ` with
    /// `δ = p_1 − p_2`; `δ_0(0) = δ(0)`; `T_δ = 0` means `δ_0 ≡ 0`.
    fn squeeze_offset(&self, delta: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let t = self.params.offset_time;
        if t <= 0.0 {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let d0 = if self.state.steps == 0 { *delta } else { self.state.squeeze_offset };
        (d0, (delta - d0) / t)
    }

    /// The NN pass of `step` stays finite: by Cauchy–Schwarz `|F̂_ij| ≤
    /// ‖Ŵ_ij‖ ‖S_i‖` and every updated weight is at most `‖Ŵ_ij‖ + |g_ij|
    /// ‖S_i‖` (gain `g = h Θ M z`, decay ≤ 1), so both bounds below
    /// [`NN_BOUND`] guarantee it before any weight changes.
    fn check_nn_bound(&self, out: &Outputs, pre: &[ArmPre; 2], h: f64) -> Result<(), StepError> {
        for i in 0..2 {
            let s = pre[i].norm_s_sq.sqrt();
            let gain = (h * self.params.arms[i].theta * out.arms[i].switch_weight) * out.arms[i].z;
            let w = self.weight_norm(Arm::BOTH[i]);
            let fits = (0..3).all(|j| w[j] * s < NN_BOUND && w[j] + gain[j].abs() * s < NN_BOUND);
            if !fits {
                return Err(StepError::Numerical {
                    what: "the NN output or the weight update (34) (weights or z too large)",
                });
            }
        }
        Ok(())
    }

    /// Everything up to the NN pass: kinematics, funnel, `P`, `σ`, `α`, `α̇`,
    /// `z`, `M`, the robust term and the RBF factors.
    fn prepare(&self, inp: &Inputs, t: f64, h: f64) -> Result<(Outputs, [ArmPre; 2]), StepError> {
        check_inputs(inp, t)?;
        let inp = &Inputs { q: self.joint_angles(inp, t), ..*inp };
        let p = &self.params;
        let transient = p.mode.uses_transient_control();

        // docs/model.md §5.1: shared pose estimate and error.
        let (pose, jac) = self.arm_kinematics(inp);
        let kinematic = 0.5 * (pose[0] + pose[1]);
        let (xhat, pose_offset) = self.pose_estimate(&kinematic, &inp.object_pose, h);
        // e of (8) in the law; the reported error is the measured one where the
        // law runs on the complementary estimate (docs/model.md §8).
        let e = xhat - inp.xd;
        let e_reported = if self.params.measured_pose_law() { inp.object_pose - inp.xd } else { e };
        let e_dot = 0.5 * (jac[0].0 * inp.qd[0] + jac[1].0 * inp.qd[1]) - inp.xd_dot;

        // (9)-(11), (15), σ of (19).
        let elapsed = t - self.state.start_time;
        let b: FunnelBounds = funnel::bounds(&p.funnel, elapsed - self.state.funnel_lag);
        let funnel_relaxation = if self.state.funnel_lag > 0.0 {
            funnel::phi(&p.funnel, elapsed - self.state.funnel_lag) - funnel::phi(&p.funnel, elapsed)
        } else {
            Vector3::zeros()
        };
        let xi_law = funnel::xi(&e, &b);
        let xi = funnel::xi(&e_reported, &b);
        let outside_axes = [xi[0] >= 1.0, xi[1] >= 1.0, xi[2] >= 1.0];
        let barrier_weight = match p.profile {
            Profile::Paper => 1.0,
            Profile::Sampled => (p.sampled.barrier_step / h).powi(2).min(1.0),
        };
        let (pv, sigma, sigma_dot) = if transient {
            let (s, sd) = funnel::sigma(&b, p.k_a);
            (barrier_weight * funnel::transient_control(&e, &xi_law, &b, p.xi_max), s, sd)
        } else {
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros())
        };

        let shared = Shared { pose, jac, e, e_dot, b, sigma, sigma_dot, pv, barrier_weight, pose_offset };
        let mut arms = [empty_arm(); 2];
        let mut pre = [ArmPre {
            j: nalgebra::Matrix3::zeros(),
            p: Vector3::zeros(),
            factors: self.rbf.factors(&[0.0; 6], &[0.0; 9]),
            norm_s_sq: 0.0,
            pose_offset,
            angles: Vector3::zeros(),
        }; 2];
        for i in 0..2 {
            pre[i].angles = inp.q[i];
            self.prepare_arm(i, inp, h, &shared, &mut arms[i], &mut pre[i])?;
        }
        if !pv.iter().chain(e.iter()).chain(e_dot.iter()).chain(xi.iter()).chain(xi_law.iter()).all(|x| x.is_finite()) {
            return Err(StepError::Numerical {
                what: "the tracking error, its transform xi or the transient control P",
            });
        }
        let outside_funnel = outside_axes.iter().any(|&o| o);
        let force = self.force_loop(inp, &arms, h);
        Ok((
            Outputs {
                arms,
                xhat,
                e: e_reported,
                e_dot,
                bound_lower: b.phi_a,
                bound_upper: b.phi_b,
                xi,
                p: pv,
                sigma,
                outside_axes,
                outside_funnel,
                funnel_relaxation,
                funnel_relaxing: false,
                left_funnel_now: false,
                force_error: force.error,
                force_correction: force.correction,
                force_reference_offset: force.reference_offset,
                force_gate: force.gate,
                force_active: force.active,
            },
            pre,
        ))
    }

    /// `h` is a step the explicit Euler step of (34) can take: finite, > 0 and
    /// below `1 / (Θ_i γ_i)` (where the leakage would flip the weights' sign).
    fn check_step(&self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::BadStepSize { h });
        }
        if self.params.mode.uses_network() {
            let limit = self.params.arms.iter().map(|a| 1.0 / (a.theta * a.gamma)).fold(f64::INFINITY, f64::min);
            if h >= limit {
                return Err(StepError::StepTooLongForAdaptation { h, limit });
            }
        }
        Ok(())
    }

    /// `p_i(q_i)` (1) and `(J_i, J̇_i)` of both arms.
    #[allow(clippy::type_complexity)]
    fn arm_kinematics(
        &self,
        inp: &Inputs,
    ) -> ([Vector3<f64>; 2], [(nalgebra::Matrix3<f64>, nalgebra::Matrix3<f64>); 2]) {
        let mut pose = [Vector3::zeros(); 2];
        let mut jac = [(nalgebra::Matrix3::zeros(), nalgebra::Matrix3::zeros()); 2];
        for i in 0..2 {
            let kin = &self.params.arms[i].kinematics;
            let m = kin.object_motion(&inp.q[i], &inp.qd[i]);
            (pose[i], jac[i]) = (m.pose, (m.jacobian, m.jacobian_rate));
        }
        (pose, jac)
    }

    /// Arm `i`'s part of [`Self::prepare`]: its error (per-arm tracking),
    /// `α`, `α̇` (19), `z` (8), the switching weight (30)-(31), the robust
    /// term (33) and the RBF factors (24).
    fn prepare_arm(
        &self,
        i: usize,
        inp: &Inputs,
        h: f64,
        shared: &Shared,
        a: &mut ArmOutputs,
        pre: &mut ArmPre,
    ) -> Result<(), StepError> {
        let p = &self.params;
        let transient = p.mode.uses_transient_control();
        let Shared { pose, jac, e, e_dot, b, sigma, sigma_dot, pv, barrier_weight, pose_offset } = *shared;
        let (q, qd) = (&inp.q[i], &inp.qd[i]);
        let (j, jd) = jac[i];
        // (19) and its analytic derivative.
        let pi: PseudoInverse = virtual_control::pseudo_inverse(&j, &jd);
        // Per-arm tracking (docs/internal_force.md): arm i's own error in (15) and (19).
        let (e, e_dot, p_arm) = if self.params.relative_motion() {
            let (d0, d0_dot) = self.squeeze_offset(&(pose[0] - pose[1]));
            let s = internal_force::arm_sign(i) * 0.5;
            let (e_i, e_dot_i) = if p.pose_source == PoseSource::Kinematics {
                (pose[i] - inp.xd - s * d0, j * qd - inp.xd_dot - s * d0_dot)
            } else {
                let delta_dot = jac[0].0 * inp.qd[0] - jac[1].0 * inp.qd[1];
                (e + s * (pose[0] - pose[1] - d0), e_dot + s * (delta_dot - d0_dot))
            };
            let p_i = if p.tracking == Tracking::PerArm && transient {
                barrier_weight * funnel::transient_control(&e_i, &funnel::xi(&e_i, &b), &b, p.xi_max)
            } else {
                pv
            };
            (e_i, e_dot_i, p_i)
        } else {
            (e, e_dot, pv)
        };
        let (alpha, v) = virtual_control::alpha(&pi.pinv, &inp.xd_dot, &p.k1, &sigma, &e);
        let alpha_dot = virtual_control::alpha_dot(&pi, &v, &inp.xd_ddot, &p.k1, &sigma, &sigma_dot, &e, &e_dot);
        // (8)
        let z = qd - alpha;
        // (30)-(31)
        let m = self.switching.weight(q, qd, &alpha, &alpha_dot);
        a.pose = pose[i];
        a.alpha = alpha;
        a.alpha_dot = alpha_dot;
        a.z = z;
        a.switch_weight = m;
        a.outside_nn_domain = m < 1.0;
        a.pseudo_inverse_svd = pi.used_svd;
        a.weight_norm = self.weight_norm(Arm::BOTH[i]);
        if p.mode.uses_network() {
            // (33)
            a.f_upper = robust::upper_bound(&p.robust, qd, &alpha, &alpha_dot);
            a.phi_b = match p.profile {
                Profile::Paper => robust::phi_b(&a.f_upper, &z, p.varpi),
                Profile::Sampled => {
                    let m_diag = p.arms[i].kinematics.mass_matrix(q).diagonal();
                    robust::phi_b_slope_limited(&a.f_upper, &z, p.varpi, &(p.sampled.slope_margin / h * m_diag))
                }
            };
            // (24) factors of the two groups.
            let factors = self.rbf.factors(&rbf::input_a(q, &alpha_dot), &rbf::input_b(q, qd, &alpha));
            *pre =
                ArmPre { j, p: p_arm, factors, norm_s_sq: self.rbf.regressor_norm_sq(&factors), pose_offset, ..*pre };
        } else {
            pre.j = j;
            pre.p = p_arm;
        }
        let finite =
            alpha.iter().chain(alpha_dot.iter()).chain(a.phi_b.iter()).chain(p_arm.iter()).all(|x| x.is_finite())
                && m.is_finite();
        if !finite {
            return Err(StepError::Numerical { what: "the virtual control alpha or its derivative" });
        }
        Ok(())
    }

    /// The internal-force loop at this step (docs/internal_force.md).
    fn force_loop(&self, inp: &Inputs, arms: &[ArmOutputs; 2], h: f64) -> ForceLoopStep {
        let p = &self.params;
        if self.params.force_loop_runs() {
            // Wrenches still at their start value 0 are no measurement
            // (docs/internal_force.md): f̃ = 0, so the integrator holds.
            let active = internal_force::is_measured(&inp.wrench);
            let error = if active {
                internal_force::measured(&inp.wrench) - internal_force::desired([&p.arms[0].fd, &p.arms[1].fd])
            } else {
                Vector3::zeros()
            };
            let weights = if p.mode.uses_network() { arms[0].switch_weight.min(arms[1].switch_weight) } else { 1.0 };
            let gate = internal_force::gate(&p.force, self.state.force_gate, weights, h);
            let scale = self.force_scale(h).0;
            let offset = internal_force::reference_offset(
                &p.force,
                &self.state.force_reference_offset,
                self.state.force_engaged,
                &error,
                h,
            );
            let filtered = internal_force::filtered(&p.force, &self.state.force_filtered, &(error - offset), scale);
            let u = internal_force::correction(&p.force, &self.state.force_integral, &filtered, scale);
            ForceLoopStep { error, correction: gate * u, reference_offset: offset, gate, active }
        } else {
            ForceLoopStep::default()
        }
    }

    /// The pose in `e` of (8) the law uses (docs/model.md §8) and the
    /// complementary estimate's filter after this step: kinematics `x̂_kin`;
    /// the measurement `x_m` (profile 1); or, `pose.source` = 1 in profile 0,
    /// `x̂_kin + d⁺` from two first-order stages of time constant `T_f / 2`,
    /// `d'⁺ = d' + c (x_m − x̂_kin − d')`, `d⁺ = d + c (d'⁺ − d)`,
    /// `c = h/(T_f/2 + h)` (both `x_m − x̂_kin` at the first step).
    fn pose_estimate(
        &self,
        kinematic: &Vector3<f64>,
        measured: &Vector3<f64>,
        h: f64,
    ) -> (Vector3<f64>, [Vector3<f64>; 2]) {
        match self.params.pose_source {
            PoseSource::Kinematics => (*kinematic, [Vector3::zeros(); 2]),
            PoseSource::Measured if !self.params.measured_pose_law() => (*measured, [Vector3::zeros(); 2]),
            PoseSource::Measured => {
                let gap = measured - kinematic;
                let filter = if self.state.steps == 0 {
                    [gap, gap]
                } else {
                    let c = h / (0.5 * self.params.fusion_time + h);
                    let [first, d] = self.state.pose_offset;
                    let first = first + c * (gap - first);
                    [first, d + c * (first - d)]
                };
                (kinematic + filter[1], filter)
            }
        }
    }

    /// Control law (32) with saturation, once `F̂_i` is known:
    /// `τ_i = −K_2i z_i − J_iᵀ P − J_iᵀ f_di − M_i F̂_i − (1 − M_i) Φ^b_i`
    /// (the last two terms only in mode gann), and with the internal-force loop
    /// `∓ J_iᵀ u` (docs/internal_force.md).
    fn finish_arm(&self, out: &mut Outputs, pre: &ArmPre, i: usize) {
        let p = &self.params;
        let ap = &p.arms[i];
        let jt = pre.j.transpose();
        let a = &mut out.arms[i];
        let mut tau = -ap.k2.component_mul(&a.z) - jt * pre.p - jt * ap.fd;
        if self.params.force_loop_runs() {
            tau -= internal_force::arm_sign(i) * (jt * out.force_correction);
        }
        if p.mode == Mode::Gann {
            let m = a.switch_weight;
            tau -= m * a.f_hat + (1.0 - m) * a.phi_b;
        }
        a.tau_unsaturated = tau;
        a.tau = Vector3::from_fn(|j, _| tau[j].clamp(-p.tau_max[j], p.tau_max[j]));
        a.saturated = (0..3).any(|j| tau[j].abs() > p.tau_max[j]);
        a.weight_norm = self.weight_norm(Arm::BOTH[i]);
    }
}

fn empty_arm() -> ArmOutputs {
    let z = Vector3::zeros();
    ArmOutputs {
        tau: z,
        tau_unsaturated: z,
        saturated: false,
        pose: z,
        alpha: z,
        alpha_dot: z,
        z,
        switch_weight: 0.0,
        outside_nn_domain: false,
        f_hat: z,
        f_upper: z,
        phi_b: z,
        weight_norm: z,
        pseudo_inverse_svd: false,
    }
}

/// Bound on `‖Ŵ_ij‖` and `‖Ŵ_ij‖ ‖S_i‖` below which the NN pass and the
/// squared norms `‖Ŵ_ij‖²` (outputs `*.weight_norm`) cannot overflow (f64
/// reaches 1.8e308).
pub const NN_BOUND: f64 = 1e150;

/// Squared column norms of a flat node-major weight matrix.
pub fn column_norm_sq(w: &[f64]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    for row in w.chunks_exact(3) {
        for j in 0..3 {
            n[j] += row[j] * row[j];
        }
    }
    n
}

fn check_inputs(inp: &Inputs, t: f64) -> Result<(), StepError> {
    let bad = |input: String, value: f64| Err(StepError::NotFinite { input, value });
    if !t.is_finite() {
        return bad("time".into(), t);
    }
    for i in 0..2 {
        for k in 0..3 {
            if !inp.q[i][k].is_finite() {
                return bad(format!("{}.q[{}]", ARM_NAMES[i], k + 1), inp.q[i][k]);
            }
            if !inp.qd[i][k].is_finite() {
                return bad(format!("{}.qd[{}]", ARM_NAMES[i], k + 1), inp.qd[i][k]);
            }
        }
    }
    let wrenches = [("left.f", &inp.wrench[0]), ("right.f", &inp.wrench[1])];
    for (name, v) in [("xd", &inp.xd), ("xd_dot", &inp.xd_dot), ("xd_ddot", &inp.xd_ddot)].into_iter().chain(wrenches) {
        for k in 0..3 {
            if !v[k].is_finite() {
                return bad(format!("{name}[{}]", k + 1), v[k]);
            }
        }
    }
    for (k, name) in ["object.x", "object.y", "object.theta"].into_iter().enumerate() {
        if !inp.object_pose[k].is_finite() {
            return bad(name.into(), inp.object_pose[k]);
        }
    }
    Ok(())
}
