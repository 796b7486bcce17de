//! The FMU `GannController`: wiring of the [`gann`] crate (the GANN
//! bimanual controller of paper section III / docs/model.md §5) to the FMI 2.0
//! co-simulation layer [`fmi2`].
//!
//! # Semantics: a sampled controller
//! * `fmi2DoStep(t, h)` samples the inputs set at `t` (joint angles and
//!   velocities of both arms, `x_d`, `ẋ_d`, `ẍ_d`), computes the torques (32)
//!   for `[t, t+h)` with the weights `Ŵ(t)`, exposes them (and the
//!   diagnostics) as outputs, and advances the weights to `t + h` by one
//!   explicit-Euler step of (34). The funnel clock is `t − startTime`.
//! * At the first `fmi2DoStep`, `e(t0)` must lie strictly inside the funnel
//!   (`φ_a,k(0) < e_k(0) < φ_b,k(0)`, Theorem 1): otherwise the step returns
//!   `fmi2Error` with `e(0)` and the bounds, and nothing changes.
//! * `fmi2ExitInitializationMode` validates the parameters (the message
//!   names the parameter and its value), then evaluates the outputs once at
//!   the current inputs, without adaptation and without the funnel check, so
//!   every output is `initial="calculated"`.
//! * No output depends directly on an input (`dependencies=""`): an input
//!   set after a step acts at the next step.
//! * Outside the funnel the outputs stay finite, `outside_funnel` is true,
//!   and one warning (`logWarning`) is logged per exit; returning inside is
//!   logged as `logInfo`.
//! * The FMU state holds the parameters the controller was built with, the
//!   step count, the funnel flag, the running weight norms and both weight
//!   matrices as the controller holds them (stored part, scalar decay and the
//!   pending rank-one updates, so that a restored state replays bit for bit;
//!   `fmi_layer::bytes`). The running norms are kept (a recomputed norm differs
//!   from the running one in the last bits) but must agree with the norms of
//!   the exact (folded) weights ([`NORM_AGREEMENT`]); the outputs
//!   `*.weight_norm` are rewritten from them. A state is validated completely
//!   before anything changes.

#![allow(non_snake_case)] // the library is named after the FMU's modelIdentifier

mod variables;

use fmi_layer::bytes::{Reader, Writer};
use fmi_layer::{vr, Log, LogLevel, Model, Scalar, Variable};
use gann::rbf::MAX_HISTORY;
use gann::rbf::{Factors, Update, MAX_CENTRES};
use gann::{Arm, Controller, DynamicState, Inputs, Outputs, ParamError, Params, Profile, StepError, PARAMS};
use nalgebra::Vector3;
pub use variables::VARIABLES;

/// The model behind the FMU: the controller exists after initialization.
pub struct GannController {
    controller: Option<Controller>,
    /// The warning about a step beyond [`Profile::validated_step`] was logged.
    warned_step: bool,
    /// The warning about the internal-force loop without a measurement was logged.
    warned_force: bool,
}

/// Version of the model part of the serialized FMU state.
const STATE_VERSION: u32 = 8;

/// Largest relative difference between a restored running weight norm and
/// the norm of the restored weights (the running update (34) accumulates
/// about 1e-16 per step; a soak hour stays below 1e-12).
pub const NORM_AGREEMENT: f64 = 1e-6;

fn vec3(values: &[f64], first: usize) -> Vector3<f64> {
    Vector3::new(values[first], values[first + 1], values[first + 2])
}

fn put3(values: &mut [f64], first: usize, v: &Vector3<f64>) {
    values[first..first + 3].copy_from_slice(v.as_slice());
}

fn flag(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

impl GannController {
    /// The controller parameters held in a value buffer, each checked
    /// against its declared values ([`gann::PARAMS`]); the relations between
    /// them are [`Params::validate`]'s.
    pub fn params_from(values: &[f64]) -> Result<Params, ParamError> {
        fmi_layer::params::params_from(VARIABLES, PARAMS, values)
    }

    fn inputs_from(values: &[f64]) -> Inputs {
        Inputs {
            q: [vec3(values, arms!("q")[0]), vec3(values, arms!("q")[1])],
            qd: [vec3(values, arms!("qd")[0]), vec3(values, arms!("qd")[1])],
            xd: vec3(values, vr!("xd")),
            xd_dot: vec3(values, vr!("xd_dot")),
            xd_ddot: vec3(values, vr!("xd_ddot")),
            object_pose: Vector3::new(values[vr!("object.x")], values[vr!("object.y")], values[vr!("object.theta")]),
            wrench: [vec3(values, arms!("f")[0]), vec3(values, arms!("f")[1])],
        }
    }

    fn write_outputs(values: &mut [f64], o: &Outputs) {
        for arm in Arm::BOTH {
            let (i, a) = (arm.index(), &o.arms[arm.index()]);
            put3(values, arms!("tau")[i], &a.tau);
            values[arms!("switch_weight")[i]] = a.switch_weight;
            put3(values, arms!("weight_norm")[i], &a.weight_norm);
            values[arms!("saturated")[i]] = flag(a.saturated);
            values[arms!("outside_nn_domain")[i]] = flag(a.outside_nn_domain);
            values[arms!("near_singular")[i]] = flag(a.pseudo_inverse_svd);
        }
        put3(values, vr!("e"), &o.e);
        put3(values, vr!("bound_lower"), &o.bound_lower);
        put3(values, vr!("bound_upper"), &o.bound_upper);
        put3(values, vr!("xi"), &o.xi);
        put3(values, vr!("xhat"), &o.xhat);
        values[vr!("outside_funnel")] = flag(o.outside_funnel);
        put3(values, vr!("funnel.relaxation"), &o.funnel_relaxation);
        values[vr!("funnel.relaxing")] = flag(o.funnel_relaxing);
        put3(values, vr!("force.correction"), &o.force_correction);
        values[vr!("force.active")] = flag(o.force_active);
    }

    /// The controller (after initialization).
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }
}

/// The message of a refused step; an overflow also names the inputs that
/// led there.
fn step_error(e: StepError, values: &[f64]) -> String {
    match e {
        StepError::Numerical { .. } => format!("{e} ({})", fmi_layer::suspects::<GannController>(values, true)),
        _ => e.to_string(),
    }
}

impl Model for GannController {
    const MODEL_IDENTIFIER: &'static str = "GannController";
    const DESCRIPTION: &'static str =
        "Global adaptive neural-network (GANN) controller of two planar Baxter arms holding one object, \
        with prescribed-performance funnel (Yang et al., IEEE TII 2017); a sampled controller";

    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const ABOUT: fmi_layer::About = project::ABOUT;
    const UNITS: &'static [fmi_layer::Unit] = project::UNITS;
    const DEFAULT_STOP_TIME: f64 = project::DEFAULT_STOP_TIME;
    const DEFAULT_STEP: f64 = project::DEFAULT_STEP;
    const INITIAL_OUTPUTS_FROM_INPUTS: bool = true;
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn scalars() -> &'static [Scalar] {
        fmi_layer::scalar_table!(VARIABLES)
    }

    fn new() -> Self {
        GannController { controller: None, warned_step: false, warned_force: false }
    }

    fn initialize(&mut self, values: &mut [f64], start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let params = Self::params_from(values).map_err(|e| e.to_string())?;
        let mut controller = Controller::new(params).map_err(|e| e.to_string())?;
        controller.set_start_time(start_time);
        let out = controller
            .evaluate(&Self::inputs_from(values), start_time)
            .map_err(|e| format!("initial outputs: {}", step_error(e, values)))?;
        Self::write_outputs(values, &out);
        self.controller = Some(controller);
        Ok(())
    }

    fn do_step(&mut self, values: &mut [f64], t: f64, h: f64, log: &mut dyn Log) -> Result<(), String> {
        let c = self.controller.as_mut().ok_or("the controller is not initialized")?;
        let validated = c.params().profile.validated_step();
        if h > validated && !self.warned_step {
            self.warned_step = true;
            log.log(
                LogLevel::Warning,
                &format!(
                    "communication step h = {h} s exceeds {validated} s, the largest step at which profile {} holds the funnel \
                     in the validation (docs/robustness.md); the funnel guarantee is not validated at this step",
                    c.params().profile.index()
                ),
            );
        }
        let was_outside = c.dynamic_state().outside_funnel;
        let out = c.step(&Self::inputs_from(values), t, h).map_err(|e| step_error(e, values))?;
        Self::write_outputs(values, &out);
        // The plant's wrench is 0 at the start; from the second step on, 0 means unconnected.
        let loop_on = c.params().force.feedback && c.params().profile == Profile::Sampled;
        if loop_on && !out.force_active && c.step_count() > 1 && !self.warned_force {
            self.warned_force = true;
            log.log(
                LogLevel::Warning,
                &format!(
                    "t = {t}: force.feedback is on but left.f and right.f are all 0 (not connected?): the internal-force \
                     loop holds its state and the squeeze is the feed-forward of eq. (32) alone; connect the plant's \
                     left.f and right.f (docs/internal_force.md)"
                ),
            );
        }
        if out.left_funnel_now {
            let axes: Vec<&str> = (0..3).filter(|&k| out.outside_axes[k]).map(|k| ["x", "y", "theta"][k]).collect();
            let xi_max = c.params().xi_max;
            log.log(
                LogLevel::Warning,
                &format!(
                    "t = {t}: the tracking error left the funnel on {} (e = ({:.6}, {:.6}, {:.6}), lower = ({:.6}, {:.6}, {:.6}), \
                     upper = ({:.6}, {:.6}, {:.6})); the transient control (15) uses xi clamped to xi_max = {xi_max} until it returns",
                    axes.join(", "),
                    out.e[0], out.e[1], out.e[2],
                    out.bound_lower[0], out.bound_lower[1], out.bound_lower[2],
                    out.bound_upper[0], out.bound_upper[1], out.bound_upper[2],
                ),
            );
        } else if was_outside && !out.outside_funnel {
            log.log(LogLevel::Info, &format!("t = {t}: the tracking error is back inside the funnel"));
        }
        Ok(())
    }

    /// Layout: version (u32), has-controller flag (u32); then, with a
    /// controller (whose parameters are the saved values'): start time,
    /// step count (u64), funnel flag (u32), squared running weight norms (f64s, 6),
    /// funnel lag (f64), fused-pose offset (f64s, 6), the internal-force
    /// integrator, the per-arm offset `δ_0`, the force loop's low-passed error `f̃_F`, its gate, its reference
    /// offset and whether it has engaged (0 or 1) (f64s, 14), the
    /// joint-angle estimates and velocities of the last step and its time (f64s, 13: left, right angles, left,
    /// right velocities, time), left and right stored weights `W₀` (f64s each,
    /// flat node-major); then per arm the scalar decay `D` (f64), the pending updates' coefficients
    /// `ĉ` (f64s, 3 each) and factors (f64s, 15 × 4 each, `gann::rbf::Factors` a then b), oldest
    /// first, the slice folded next (u32) and each pending update's slices still to fold (f64s,
    /// one bit mask each); docs/performance.md "Deferred weight updates".
    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.put_u32(STATE_VERSION);
        let Some(c) = &self.controller else {
            w.put_u32(0);
            return;
        };
        w.put_u32(1);
        let s = c.dynamic_state();
        w.put_f64(s.start_time);
        w.put_u64(s.steps);
        w.put_u32(s.outside_funnel.into());
        let n2 = [s.weight_norm_sq[0].as_slice(), s.weight_norm_sq[1].as_slice()].concat();
        w.put_f64s(&n2);
        w.put_f64(s.funnel_lag);
        w.put_f64s(&[s.pose_offset[0].as_slice(), s.pose_offset[1].as_slice()].concat());
        w.put_f64s(
            &[
                s.force_integral.as_slice(),
                s.squeeze_offset.as_slice(),
                s.force_filtered.as_slice(),
                &[s.force_gate],
                s.force_reference_offset.as_slice(),
                &[f64::from(u8::from(s.force_engaged))],
            ]
            .concat(),
        );
        let angles: Vec<f64> = [s.angles, s.angle_rates].concat().iter().flat_map(|v| v.iter().copied()).collect();
        w.put_f64s(&[&angles[..], &[s.angle_time]].concat());
        w.put_f64s(&c.adaptive_weights(Arm::Left).stored());
        w.put_f64s(&c.adaptive_weights(Arm::Right).stored());
        for arm in Arm::BOTH {
            let aw = c.adaptive_weights(arm);
            w.put_f64(aw.scale());
            let coef: Vec<f64> = aw.pending().flat_map(|u| <[f64; 3]>::from(u.coef)).collect();
            w.put_f64s(&coef);
            let factors: Vec<f64> = aw.pending().flat_map(|u| factor_values(&u.factors)).collect();
            w.put_f64s(&factors);
            w.put_u32(aw.cursor() as u32);
            let masks: Vec<f64> = aw.pending().map(|u| f64::from(u.unfolded)).collect();
            w.put_f64s(&masks);
        }
    }

    fn deserialize(&mut self, values: &[f64], bytes: &[u8], run: &fmi_layer::Restoring) -> Result<(), String> {
        let bad = |what: String| format!("GannController state: {what}");
        let mut r = Reader::new(bytes);
        let (version, has_controller) = (r.get_u32()?, r.get_u32()?);
        if !check_header(version, has_controller, run).map_err(bad)? {
            r.finish()?;
            self.controller = None;
            return Ok(());
        }
        let params = Self::params_from(values).map_err(|e| bad(e.to_string()))?;
        let start_time = r.get_f64()?;
        let steps = r.get_u64()?;
        let outside = match r.get_u32()? {
            0 => false,
            1 => true,
            x => return Err(bad(format!("funnel flag {x}"))),
        };
        let n2 = r.get_f64s()?;
        let funnel_lag = r.get_f64()?;
        let pose_offset = r.get_f64s()?;
        let force = r.get_f64s()?;
        let angles = r.get_f64s()?;
        let wl = r.get_f64s()?;
        let wr = r.get_f64s()?;
        let mut pending = Vec::with_capacity(2);
        for _ in Arm::BOTH {
            let scale = r.get_f64()?;
            let coef = r.get_f64s()?;
            let factors = r.get_f64s()?;
            let cursor = r.get_u32()? as usize;
            let masks = r.get_f64s()?;
            pending.push((scale, coef, factors, cursor, masks));
        }
        r.finish()?;
        check_sizes(&n2, &force, &pose_offset, &angles, funnel_lag).map_err(bad)?;
        params.validate().map_err(|e| bad(e.to_string()))?;
        let rbf = gann::Rbf::new(&params.nn, params.alpha_dot_max());
        let n = rbf.weight_len();
        if wl.len() != n || wr.len() != n {
            return Err(bad(format!("weight matrices of {} and {} entries, expected {n}", wl.len(), wr.len())));
        }
        let updates = pending_updates(&rbf, &pending).map_err(bad)?;
        if !(start_time.is_finite()
            && n2.iter().chain(&wl).chain(&wr).chain(&pose_offset).chain(&force).chain(&angles).all(|x| x.is_finite()))
        {
            return Err(bad("non-finite numbers".into()));
        }
        check_norms(&rbf, [&wl, &wr], &pending, &updates, &n2).map_err(bad)?;
        let state = DynamicState {
            start_time,
            steps,
            outside_funnel: outside,
            weight_norm_sq: [Vector3::new(n2[0], n2[1], n2[2]), Vector3::new(n2[3], n2[4], n2[5])],
            funnel_lag,
            pose_offset: [vec3(&pose_offset, 0), vec3(&pose_offset, 3)],
            force_integral: vec3(&force, 0),
            squeeze_offset: vec3(&force, 3),
            force_filtered: vec3(&force, 6),
            force_gate: force[9],
            force_reference_offset: vec3(&force, 10),
            force_engaged: engaged_flag(force[13]).map_err(bad)?,
            angles: [vec3(&angles, 0), vec3(&angles, 3)],
            angle_rates: [vec3(&angles, 6), vec3(&angles, 9)],
            angle_time: angles[12],
        };
        state.validate(&params, run.start_time, run.time).map_err(bad)?;
        check_restored_outputs(values, &params, &state).map_err(bad)?;
        // Everything is valid. Reuse the current controller when it was built
        // with the same parameters (no allocation).
        let reuse = self.controller.as_ref().is_some_and(|c| *c.params() == params);
        let mut c = match self.controller.take() {
            Some(c) if reuse => c,
            _ => Controller::new(params).map_err(|e| bad(e.to_string()))?,
        };
        c.restore(state, |l, r| {
            l.load(&wl, pending[0].0, pending[0].3, &updates[0]);
            r.load(&wr, pending[1].0, pending[1].3, &updates[1]);
        });
        self.controller = Some(c);
        Ok(())
    }

    /// The outputs `*.weight_norm` from the restored (checked) norms.
    fn refresh_outputs(&self, values: &mut [f64], _run: &fmi_layer::Restoring) {
        if let Some(c) = &self.controller {
            for arm in Arm::BOTH {
                put3(values, arms!("weight_norm")[arm.index()], &c.weight_norm(arm));
            }
        }
    }
}

/// The version and the controller flag of the model's state: whether a
/// controller follows (it does exactly when the state was saved after
/// initialization).
fn check_header(version: u32, has_controller: u32, run: &fmi_layer::Restoring) -> Result<bool, String> {
    if version != STATE_VERSION {
        return Err(format!("version {version}, this FMU reads version {STATE_VERSION}"));
    }
    if has_controller <= 1 && (has_controller == 1) != run.initialized {
        return Err(format!(
            "controller flag {has_controller} in a state saved {} initialization",
            if run.initialized { "after" } else { "before" }
        ));
    }
    match has_controller {
        0 => Ok(false),
        1 => Ok(true),
        x => Err(format!("controller flag {x}")),
    }
}

/// The restored running norms, force-loop states and pose offset have their
/// sizes, the funnel lag is finite and >= 0.
fn check_sizes(n2: &[f64], force: &[f64], pose_offset: &[f64], angles: &[f64], funnel_lag: f64) -> Result<(), String> {
    if n2.len() != 6 {
        return Err(format!("{} weight norms, expected 6", n2.len()));
    }
    if force.len() != 14 {
        return Err(format!("{} internal-force loop states, expected 14", force.len()));
    }
    if pose_offset.len() != 6 {
        return Err(format!("{} measured-pose filter states, expected 6", pose_offset.len()));
    }
    if angles.len() != 13 {
        return Err(format!("{} joint-angle estimate states, expected 13", angles.len()));
    }
    if !(funnel_lag.is_finite() && funnel_lag >= 0.0) {
        return Err(format!("funnel lag {funnel_lag}, expected finite and >= 0"));
    }
    Ok(())
}

/// The internal-force loop's engagement flag as the state saves it: 0 or 1.
fn engaged_flag(x: f64) -> Result<bool, String> {
    match x {
        0.0 => Ok(false),
        1.0 => Ok(true),
        _ => Err(format!("internal-force engagement flag {x}, expected 0 or 1")),
    }
}

/// One arm's deferred weights as the state saves them: scale, coefficients,
/// factors, cursor and slice masks of the pending rank-one updates.
type Pending = (f64, Vec<f64>, Vec<f64>, usize, Vec<f64>);

/// The pending rank-one updates of both arms' weights, each checked.
fn pending_updates(rbf: &gann::Rbf, pending: &[Pending]) -> Result<[Vec<Update>; 2], String> {
    let n = rbf.weight_len();
    let mut updates: [Vec<Update>; 2] = [Vec::new(), Vec::new()];
    let template = gann::rbf::Weights::zeros(rbf);
    for (i, (scale, coef, factors, cursor, masks)) in pending.iter().enumerate() {
        let k = coef.len() / 3;
        if coef.len() % 3 != 0 || factors.len() != k * FACTOR_VALUES || masks.len() != k || k > MAX_HISTORY {
            return Err(format!(
                "{} pending weight updates with {} coefficients, {} factors and {} slice masks, expected at most \
                 {MAX_HISTORY} with 3, {FACTOR_VALUES} and 1 each",
                Arm::BOTH[i].name(),
                coef.len(),
                factors.len(),
                masks.len()
            ));
        }
        if !(scale.is_finite() && *scale > 0.0 && coef.iter().chain(factors).all(|x| x.is_finite())) {
            return Err(format!("the {} weights: non-finite numbers or a decay <= 0", Arm::BOTH[i].name()));
        }
        if let Some(m) = masks.iter().find(|m| !(m.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(*m))) {
            return Err(format!("slice mask {m}, expected an integer below 2^32"));
        }
        updates[i] = (0..k)
            .map(|e| Update {
                factors: factors_from(&factors[e * FACTOR_VALUES..]),
                coef: vec3(coef, 3 * e),
                unfolded: masks[e] as u32,
            })
            .collect();
        template
            .check_load(n, *cursor, &updates[i])
            .map_err(|e| format!("the {} weights: {e}", Arm::BOTH[i].name()))?;
    }
    Ok(updates)
}

/// The running weight norms `n2` agree with the norms of the exact restored
/// weights, which lie within [`gann::controller::NN_BOUND`].
fn check_norms(
    rbf: &gann::Rbf,
    stored: [&[f64]; 2],
    pending: &[Pending],
    updates: &[Vec<Update>; 2],
    n2: &[f64],
) -> Result<(), String> {
    for (i, (arm, stored)) in [("left", stored[0]), ("right", stored[1])].into_iter().enumerate() {
        let mut exact = gann::rbf::Weights::zeros(rbf);
        exact.load(stored, pending[i].0, pending[i].3, &updates[i]);
        let norm = gann::column_norm_sq(&exact.folded(rbf)).map(f64::sqrt);
        for j in 0..3 {
            if norm[j] >= gann::controller::NN_BOUND {
                return Err(format!(
                    "the {arm} weight column {} has norm {:e}, beyond {:e}",
                    j + 1,
                    norm[j],
                    gann::controller::NN_BOUND
                ));
            }
            let running = n2[3 * i + j].max(0.0).sqrt();
            if (running - norm[j]).abs() > NORM_AGREEMENT * norm[j].max(running) {
                return Err(format!(
                    "the running norm {running:e} of the {arm} weight column {} disagrees with the norm {:e} of its weights",
                    j + 1,
                    norm[j]
                ));
            }
        }
    }
    Ok(())
}

/// The outputs of a restored value buffer that are not functions of the
/// state alone (they were computed from the inputs sampled at the last step),
/// checked against the state and the parameters: `|τ| ≤ tau_max`, bounds
/// `φ_a < 0 < φ_b`, `ξ` the transform (10)-(11) of `e` in those bounds,
/// `outside_funnel` as `ξ` says (after the first step: as the state says),
/// the relaxation 0 in profile 1 and the force-loop correction within
/// `±force.limit` (0, and `force.active` false, with the loop off: docs/model.md §9). The weight norms are rewritten
/// ([`Model::refresh_outputs`]). The layer has checked every saved value
/// finite.
fn check_restored_outputs(values: &[f64], p: &Params, state: &DynamicState) -> Result<(), String> {
    let out = |vr: usize| format!("restored output `{}` = {:e}", fmi_layer::scalar_name(VARIABLES, vr), values[vr]);
    let loop_on = p.force.feedback && p.profile == Profile::Sampled;
    if values[vr!("force.active")] != 0.0 && !loop_on {
        return Err(format!("{} with the internal-force loop off", out(vr!("force.active"))));
    }
    for i in 0..2 {
        for k in 0..3 {
            let vr = arms!("tau")[i] + k;
            if values[vr].abs() > p.tau_max[k] {
                return Err(format!("{} beyond tau_max[{}] = {:e}", out(vr), k + 1, p.tau_max[k]));
            }
        }
    }
    let (e, lower, upper) =
        (vec3(values, vr!("e")), vec3(values, vr!("bound_lower")), vec3(values, vr!("bound_upper")));
    for k in 0..3 {
        if !(lower[k] < 0.0 && upper[k] > 0.0) {
            return Err(format!(
                "restored funnel bounds ({:e}, {:e}) on axis {} do not enclose 0",
                lower[k],
                upper[k],
                k + 1
            ));
        }
        let xi = if e[k] >= 0.0 { e[k] / upper[k] } else { e[k] / lower[k] };
        let vr = vr!("xi") + k;
        if values[vr].to_bits() != xi.to_bits() {
            return Err(format!("{} is not e / bound = {xi:e} of the restored e and bounds (eqs. (10)-(11))", out(vr)));
        }
    }
    let outside = (0..3).any(|k| values[vr!("xi") + k] >= 1.0);
    if (values[vr!("outside_funnel")] != 0.0) != outside || (state.steps > 0 && state.outside_funnel != outside) {
        return Err(format!(
            "restored outside_funnel = {} disagrees with xi (outside: {outside}) or with the state's funnel flag ({})",
            values[vr!("outside_funnel")],
            state.outside_funnel
        ));
    }
    for k in 0..3 {
        let vr = vr!("funnel.relaxation") + k;
        if p.profile == Profile::Paper && values[vr] != 0.0 {
            return Err(format!("{} in profile 1, which never relaxes the funnel", out(vr)));
        }
        let vr = vr!("force.correction") + k;
        let limit = if loop_on { p.force.limit[k] } else { 0.0 };
        if values[vr].abs() > limit {
            return Err(format!("{} beyond +-{limit:e} (force.limit; 0 with the loop off)", out(vr)));
        }
    }
    Ok(())
}

/// Values of one pending update's factors in the FMU state.
const FACTOR_VALUES: usize = (gann::rbf::DIMS_A + gann::rbf::DIMS_B) * MAX_CENTRES;

/// The factors of `S` as [`FACTOR_VALUES`] values: group A's dimensions, then group B's.
fn factor_values(f: &Factors) -> Vec<f64> {
    f.a.iter().chain(&f.b).flatten().copied().collect()
}

/// Inverse of [`factor_values`] (from the first [`FACTOR_VALUES`] of `v`).
fn factors_from(v: &[f64]) -> Factors {
    let dim = |d: usize| std::array::from_fn(|c| v[d * MAX_CENTRES + c]);
    Factors { a: std::array::from_fn(dim), b: std::array::from_fn(|d| dim(gann::rbf::DIMS_A + d)) }
}

/// Write `p` into the parameter slots of a value buffer (inverse of
/// [`GannController::params_from`]).
pub fn params_into(p: &Params, values: &mut [f64]) {
    fmi_layer::params::params_into(VARIABLES, PARAMS, p, values);
}

fmi_layer::export_fmi2!(GannController);
fmi_layer::export_fmi3!(GannController);
