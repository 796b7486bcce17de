//! The FMU `GannController`: wiring of the [`gann`] crate (the GANN
//! bimanual controller of paper section III / SPEC section 5) to the FMI 2.0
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
//!   matrices (`fmi2::bytes`). The running norms are kept (a recomputed norm
//!   differs from the running one in the last bits, and a restored run must
//!   replay bit-identically) but must agree with the norms of the weights
//!   ([`NORM_AGREEMENT`]); the outputs `*.weight_norm` are rewritten from
//!   them. A state is validated completely before anything changes.

#![allow(non_snake_case)] // the library is named after the FMU's modelIdentifier

#[cfg(test)]
mod builder;
mod layout;
mod variables;

use fmi2::bytes::{Reader, Writer};
use fmi2::{Log, LogLevel, Model, Unit, Variable};
use gann::{Arm, Controller, DynamicState, Inputs, Mode, Outputs, Params, StepError};
use kinematics::{baxter_left, baxter_right};
use nalgebra::{Vector2, Vector3};
pub use layout::{KinLayout, Layout};
pub use variables::{layout, variables, UNITS};

/// The model behind the FMU: the controller exists after initialization.
pub struct GannController {
    controller: Option<Controller>,
}

/// Version of the model part of the serialized FMU state.
const STATE_VERSION: u32 = 1;

/// Largest relative difference between a restored running weight norm and
/// the norm of the restored weights (the running update (34) accumulates
/// about 1e-16 per step; a soak hour stays below 1e-12).
pub const NORM_AGREEMENT: f64 = 1e-6;

fn vec3(values: &[f64], first: usize) -> Vector3<f64> {
    Vector3::new(values[first], values[first + 1], values[first + 2])
}

fn vec2(values: &[f64], first: usize) -> Vector2<f64> {
    Vector2::new(values[first], values[first + 1])
}

fn put3(values: &mut [f64], first: usize, v: &Vector3<f64>) {
    values[first..first + 3].copy_from_slice(v.as_slice());
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// An FMI Integer parameter (stored as `f64`) as `i64`, or an error naming it.
fn integer(values: &[f64], vr: usize) -> Result<i64, String> {
    let x = values[vr];
    if x.fract() != 0.0 || !x.is_finite() {
        return Err(format!("parameter {} = {x} is not an integer", variables()[vr].name));
    }
    Ok(x as i64)
}

impl GannController {
    /// The controller parameters held in a value buffer (unvalidated, apart
    /// from the integer parameters' conversion).
    #[allow(clippy::field_reassign_with_default)]
    pub fn params_from(values: &[f64]) -> Result<Params, String> {
        let l = layout();
        let mut p = Params::default();
        p.mode = Mode::from_index(integer(values, l.mode)?).map_err(|e| e.to_string())?;
        p.k1 = vec3(values, l.k1);
        p.funnel.rho0 = vec3(values, l.rho0);
        p.funnel.rho_inf = vec3(values, l.rho_inf);
        p.funnel.a = vec3(values, l.a);
        p.funnel.beta1 = vec3(values, l.beta1);
        p.funnel.beta2 = vec3(values, l.beta2);
        p.k_a = values[l.k_a];
        p.varpi = values[l.varpi];
        let centres = integer(values, l.nn_centres)?;
        p.nn.centres = usize::try_from(centres).unwrap_or(0);
        if !(2..=4).contains(&centres) {
            return Err(format!("parameter nn.centres = {centres} is invalid: it must be an integer in 2..=4"));
        }
        p.nn.q_min = vec3(values, l.nn_q_min);
        p.nn.q_max = vec3(values, l.nn_q_max);
        p.nn.v_max = values[l.nn_v_max];
        p.nn.width_scale = values[l.nn_width_scale];
        p.switch.d1_scale = values[l.d1_scale];
        p.switch.d2_scale = values[l.d2_scale];
        p.switch.omega = values[l.omega];
        p.robust.c0 = vec3(values, l.c0);
        p.robust.c1 = vec3(values, l.c1);
        p.robust.c2 = vec3(values, l.c2);
        p.tau_max = vec3(values, l.tau_max);
        p.xi_max = values[l.xi_max];
        for (i, base) in [baxter_left(), baxter_right()].into_iter().enumerate() {
            let a = &mut p.arms[i];
            a.k2 = vec3(values, l.k2[i]);
            a.theta = values[l.theta[i]];
            a.gamma = values[l.gamma[i]];
            a.fd = vec3(values, l.fd[i]);
            // Joint signs, limits, IK branch and inertias stay Baxter's.
            let k = &l.kin[i];
            let mut kin = base;
            kin.base = vec2(values, k.base);
            kin.heading_offset = values[k.heading_offset];
            for j in 0..3 {
                kin.links[j].vector = vec2(values, k.link[j]);
            }
            kin.grasp_point = vec2(values, k.grasp);
            kin.grip_heading = values[k.grip_heading];
            a.kinematics = kin;
        }
        Ok(p)
    }

    fn inputs_from(values: &[f64]) -> Inputs {
        let l = layout();
        Inputs {
            q: [vec3(values, l.q[0]), vec3(values, l.q[1])],
            qd: [vec3(values, l.qd[0]), vec3(values, l.qd[1])],
            xd: vec3(values, l.xd),
            xd_dot: vec3(values, l.xd_dot),
            xd_ddot: vec3(values, l.xd_ddot),
        }
    }

    fn write_outputs(values: &mut [f64], o: &Outputs) {
        let l = layout();
        for arm in Arm::BOTH {
            let (i, a) = (arm.index(), &o.arms[arm.index()]);
            put3(values, l.tau[i], &a.tau);
            values[l.switch_weight[i]] = a.switch_weight;
            put3(values, l.weight_norm[i], &a.weight_norm);
            values[l.saturated[i]] = flag(a.saturated);
            values[l.outside_nn_domain[i]] = flag(a.outside_nn_domain);
            values[l.near_singular[i]] = flag(a.pseudo_inverse_svd);
        }
        put3(values, l.e, &o.e);
        put3(values, l.bound_lower, &o.bound_lower);
        put3(values, l.bound_upper, &o.bound_upper);
        put3(values, l.xi, &o.xi);
        put3(values, l.xhat, &o.xhat);
        values[l.outside_funnel] = flag(o.outside_funnel);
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
        StepError::Numerical { .. } => format!("{e} ({})", fmi2::suspects::<GannController>(values, true)),
        _ => e.to_string(),
    }
}

impl Model for GannController {
    const MODEL_IDENTIFIER: &'static str = "GannController";
    const GUID: &'static str = "{fac6f4ce-fdac-44aa-911a-ec51a2526177}";
    const DESCRIPTION: &'static str = "Global adaptive neural-network (GANN) controller of two planar Baxter arms holding one object, \
        with prescribed-performance funnel (Yang et al., IEEE TII 2017); a sampled controller";

    fn variables() -> &'static [Variable] {
        variables()
    }

    fn units() -> &'static [Unit] {
        &UNITS
    }

    fn new() -> Self {
        GannController { controller: None }
    }

    fn initialize(&mut self, values: &mut [f64], start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let params = Self::params_from(values)?;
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
        let was_outside = c.dynamic_state().outside_funnel;
        let out = c.step(&Self::inputs_from(values), t, h).map_err(|e| step_error(e, values))?;
        Self::write_outputs(values, &out);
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
    /// controller: the parameter values (f64s, table order), start time,
    /// step count (u64), funnel flag (u32), squared running weight norms
    /// (f64s, 6), left and right weights (f64s each).
    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.put_u32(STATE_VERSION);
        let Some(c) = &self.controller else {
            w.put_u32(0);
            return;
        };
        w.put_u32(1);
        let mut values = vec![0.0; variables().len()];
        params_into(c.params(), &mut values);
        let params: Vec<f64> = layout().parameters.iter().map(|&vr| values[vr]).collect();
        w.put_f64s(&params);
        let s = c.dynamic_state();
        w.put_f64(s.start_time);
        w.put_u64(s.steps);
        w.put_u32(s.outside_funnel.into());
        let n2 = [s.weight_norm_sq[0].as_slice(), s.weight_norm_sq[1].as_slice()].concat();
        w.put_f64s(&n2);
        w.put_f64s(c.weights(Arm::Left));
        w.put_f64s(c.weights(Arm::Right));
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<(), String> {
        let bad = |what: String| format!("GannController state: {what}");
        let mut r = Reader::new(bytes);
        let version = r.get_u32()?;
        if version != STATE_VERSION {
            return Err(bad(format!("version {version}, this FMU reads version {STATE_VERSION}")));
        }
        match r.get_u32()? {
            0 => {
                r.finish()?;
                self.controller = None;
                return Ok(());
            }
            1 => {}
            x => return Err(bad(format!("controller flag {x}"))),
        }
        let params = r.get_f64s()?;
        let l = layout();
        if params.len() != l.parameters.len() {
            return Err(bad(format!("{} parameters, expected {}", params.len(), l.parameters.len())));
        }
        let mut values: Vec<f64> = variables().iter().map(|v| v.start).collect();
        for (&vr, &x) in l.parameters.iter().zip(&params) {
            values[vr] = x;
        }
        let params = Self::params_from(&values).map_err(bad)?;
        let start_time = r.get_f64()?;
        let steps = r.get_u64()?;
        let outside = match r.get_u32()? {
            0 => false,
            1 => true,
            x => return Err(bad(format!("funnel flag {x}"))),
        };
        let n2 = r.get_f64s()?;
        let wl = r.get_f64s()?;
        let wr = r.get_f64s()?;
        r.finish()?;
        if n2.len() != 6 {
            return Err(bad(format!("{} weight norms, expected 6", n2.len())));
        }
        params.validate().map_err(|e| bad(e.to_string()))?;
        let n = gann::Rbf::new(&params.nn).weight_len();
        if wl.len() != n || wr.len() != n {
            return Err(bad(format!("weight matrices of {} and {} entries, expected {n}", wl.len(), wr.len())));
        }
        if !(start_time.is_finite() && n2.iter().chain(&wl).chain(&wr).all(|x| x.is_finite())) {
            return Err(bad("non-finite numbers".into()));
        }
        for (i, (arm, w)) in [("left", &wl), ("right", &wr)].into_iter().enumerate() {
            let norm = gann::column_norm_sq(w).map(f64::sqrt);
            for j in 0..3 {
                if norm[j] >= gann::controller::NN_BOUND {
                    return Err(bad(format!("the {arm} weight column {} has norm {:e}, beyond {:e}", j + 1, norm[j], gann::controller::NN_BOUND)));
                }
                let running = n2[3 * i + j].max(0.0).sqrt();
                if (running - norm[j]).abs() > NORM_AGREEMENT * norm[j].max(running) {
                    return Err(bad(format!(
                        "the running norm {running:e} of the {arm} weight column {} disagrees with the norm {:e} of its weights",
                        j + 1,
                        norm[j]
                    )));
                }
            }
        }
        // Everything is valid. Reuse the current controller when it was built
        // with the same parameters (no allocation).
        let reuse = self.controller.as_ref().is_some_and(|c| *c.params() == params);
        let mut c = match self.controller.take() {
            Some(c) if reuse => c,
            _ => Controller::new(params).map_err(|e| bad(e.to_string()))?,
        };
        let state = DynamicState {
            start_time,
            steps,
            outside_funnel: outside,
            weight_norm_sq: [Vector3::new(n2[0], n2[1], n2[2]), Vector3::new(n2[3], n2[4], n2[5])],
        };
        c.restore(state, |l, r| {
            l.copy_from_slice(&wl);
            r.copy_from_slice(&wr);
        });
        self.controller = Some(c);
        Ok(())
    }

    /// The outputs `*.weight_norm` from the restored (checked) norms.
    fn refresh_outputs(&self, values: &mut [f64]) {
        if let Some(c) = &self.controller {
            for arm in Arm::BOTH {
                put3(values, layout().weight_norm[arm.index()], &c.weight_norm(arm));
            }
        }
    }
}

/// Write `p` into the parameter slots of a value buffer (inverse of
/// [`GannController::params_from`]).
pub fn params_into(p: &Params, values: &mut [f64]) {
    let l = layout();
    values[l.mode] = p.mode.index() as f64;
    put3(values, l.k1, &p.k1);
    put3(values, l.rho0, &p.funnel.rho0);
    put3(values, l.rho_inf, &p.funnel.rho_inf);
    put3(values, l.a, &p.funnel.a);
    put3(values, l.beta1, &p.funnel.beta1);
    put3(values, l.beta2, &p.funnel.beta2);
    values[l.k_a] = p.k_a;
    values[l.varpi] = p.varpi;
    values[l.nn_centres] = p.nn.centres as f64;
    put3(values, l.nn_q_min, &p.nn.q_min);
    put3(values, l.nn_q_max, &p.nn.q_max);
    values[l.nn_v_max] = p.nn.v_max;
    values[l.nn_width_scale] = p.nn.width_scale;
    values[l.d1_scale] = p.switch.d1_scale;
    values[l.d2_scale] = p.switch.d2_scale;
    values[l.omega] = p.switch.omega;
    put3(values, l.c0, &p.robust.c0);
    put3(values, l.c1, &p.robust.c1);
    put3(values, l.c2, &p.robust.c2);
    put3(values, l.tau_max, &p.tau_max);
    values[l.xi_max] = p.xi_max;
    for i in 0..2 {
        let a = &p.arms[i];
        put3(values, l.k2[i], &a.k2);
        values[l.theta[i]] = a.theta;
        values[l.gamma[i]] = a.gamma;
        put3(values, l.fd[i], &a.fd);
        let k = &l.kin[i];
        values[k.base..k.base + 2].copy_from_slice(a.kinematics.base.as_slice());
        values[k.heading_offset] = a.kinematics.heading_offset;
        for j in 0..3 {
            values[k.link[j]..k.link[j] + 2].copy_from_slice(a.kinematics.links[j].vector.as_slice());
        }
        values[k.grasp..k.grasp + 2].copy_from_slice(a.kinematics.grasp_point.as_slice());
        values[k.grip_heading] = a.kinematics.grip_heading;
    }
}

fmi2::export_fmi2!(GannController);
