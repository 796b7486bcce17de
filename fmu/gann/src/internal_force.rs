//! Internal-force loop and per-arm tracking (docs/internal_force.md), two
//! options on top of the paper's law (32): the loop is on by default in
//! profile 0 (never in profile 1), per-arm tracking is off by default.
//!
//! * **Internal-force loop** (`force.feedback`): the measured grasp wrenches
//!   `F_1`, `F_2` (inputs `left.f`, `right.f`) give the internal force
//!   `f̄ = ½ (F_1 − F_2)` (5) (with `D_i = ½ I`), its error against
//!   `f_d = ½ (f_d1 − f_d2)` is `f̃ = f̄ − f_d`, and a PI law with a clamped
//!   integrator
//!
//!   `u = M̲ sat_L(v − K_F,P f̃)`,  `v̇ = −M̲ K_F,I f̃`,  `|v_k| ≤ L_k`,
//!
//!   gated by `M̲ = min(M_1, M_2)` of the switching (30) in mode gann (1 in
//!   u1/u2): outside the NN region the robust term (33) acts alone,
//!   adds the wrench pair `(u, −u)` to the commanded internal force, i.e.
//!   `τ_1 −= J_1ᵀ u` and `τ_2 += J_2ᵀ u`. The pair lies in the null space of
//!   the grasp map `G = [I I]` (the two pose-conjugate wrenches sum to the
//!   net force on the object), so it does not accelerate the object; in the
//!   Lyapunov derivative (36) it adds `−(J_1 z_1 − J_2 z_2)ᵀ u`, zero under
//!   the rigid grasp of Assumption 1 and bounded by `|u| ≤ L` otherwise.
//! * **Per-arm tracking** (`tracking = 1`): each arm's virtual control (19)
//!   and transient control (15) use its own error `e_i = p_i(q_i) − x_d`,
//!   minus its share `±½ δ_0` of a slow average of the internal offset
//!   `δ = p_1 − p_2` (`δ̇_0 = (δ − δ_0)/T_δ`), instead of the shared
//!   `e = x̂ − x_d`: the arms track each other's pose at the fast time scales
//!   and leave the steady grasp deflection, which carries the squeeze, to the
//!   force loop.

use nalgebra::Vector3;

/// Which pose error each arm tracks (FMI Integer `tracking`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tracking {
    /// Both arms use `e = x̂ − x_d`, `x̂ = ½ (p_1 + p_2)` (the paper's choice, docs/model.md §5).
    #[default]
    Shared = 0,
    /// Arm `i` uses `e_i = p_i(q_i) − x_d`.
    PerArm = 1,
}

paramtable::choice!(Tracking = "Tracking" for "tracking" {
    Shared: "shared", "the shared error e = xhat - x_d of the paper",
    PerArm: "per_arm", "each arm's own error e_i = p_i(q_i) - x_d -+ delta_0/2",
});

/// Gains of the internal-force loop; components are (x, y, moment) in the
/// pose-conjugate coordinates of the object (docs/model.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceLoopParams {
    /// Loop on in profile 0 (FMI Boolean `force.feedback`); off, and always in
    /// profile 1: law (32) unchanged.
    pub feedback: bool,
    /// Proportional gain `K_F,P`, N/N (FMI `force.kp`, ≥ 0).
    pub kp: Vector3<f64>,
    /// Integral gain `K_F,I`, 1/s (FMI `force.ki`, ≥ 0).
    pub ki: Vector3<f64>,
    /// Bound `L` of the integrator and of the correction `u`, N, N, N·m (FMI `force.limit`, > 0).
    pub limit: Vector3<f64>,
    /// `h_FP`, s: at step `h` the proportional gain acts scaled by
    /// `min(1, √(h_FP / h))` (FMI `force.kp_step`, docs/robustness.md §2).
    pub kp_step: f64,
    /// `h_FI`, s: at step `h` the integral gain acts scaled by `min(1, h_FI / h)`
    /// (FMI `force.ki_step`).
    pub ki_step: f64,
    /// `r_F`: the proportional path acts on `f̃` low-passed with coefficient
    /// `c_F = min(1, r_F / (1 + c_P K_F,P))` per component, which puts the pole
    /// of that path on a rigid grasp (`f̄_{k+1} − f̄_k = u_k − u_{k−1}`) at
    /// `1 − r_F` (FMI `force.kp_filter`, 0 ≤ r_F < 2; 0: no filter,
    /// docs/internal_force.md §2).
    pub kp_filter: f64,
    /// `T_g`, s: in profile 0 the loop's gate `M̲` (at most the smaller
    /// switching weight `min(M_1, M_2)`, 1 inside both NN domains) rises by at
    /// most `h / T_g` per step and falls at once (FMI `force.gate_time`; 0:
    /// `M̲ = min(M_1, M_2)`).
    pub gate_time: f64,
    /// Rate `R_f` of the loop's reference, N/s, N/s, N·m/s: in profile 0,
    /// until the loop first acts on a measurement, the reference is the
    /// measured internal force (the loop's error 0, so it engages without a
    /// jump); from there it walks to `f_d` by at most `R_f h` per step (FMI
    /// `force.reference_rate`, ≥ 0; a component 0: that component's reference
    /// is `f_d` at every step, docs/internal_force.md (F0R)).
    pub reference_rate: Vector3<f64>,
}

impl Default for ForceLoopParams {
    fn default() -> Self {
        ForceLoopParams {
            feedback: true,
            kp: Vector3::new(8.0, 8.0, 8.0),
            ki: Vector3::new(160.0, 160.0, 160.0),
            limit: Vector3::new(20.0, 20.0, 5.0),
            kp_step: 0.5e-3,
            ki_step: 1e-3,
            kp_filter: 0.0,
            gate_time: 0.0,
            reference_rate: Vector3::new(30.0, 30.0, 7.5),
        }
    }
}

/// Measured internal force `f̄ = ½ (F_1 − F_2)` of (5) with `D_1 = D_2 = ½ I`.
/// The same formula holds for the two grasp wrenches and for the plant's
/// outputs `f_1`, `f_2 = −f_1`.
pub fn measured(wrench: &[Vector3<f64>; 2]) -> Vector3<f64> {
    0.5 * (wrench[0] - wrench[1])
}

/// The wrench inputs carry a measurement: not all six components at their
/// start value 0 (an unconnected input keeps it; a real wrench is never exactly 0).
pub fn is_measured(wrench: &[Vector3<f64>; 2]) -> bool {
    wrench.iter().any(|w| w.iter().any(|&x| x != 0.0))
}

/// Desired internal force `f_d = ½ (f_d1 − f_d2)` (`= f_d1` when `f_d2 = −f_d1`).
pub fn desired(fd: [&Vector3<f64>; 2]) -> Vector3<f64> {
    0.5 * (fd[0] - fd[1])
}

/// The gate `min(M_1, M_2, M̲ + h / T_g)` after the gate `M̲` of the previous
/// step: it rises by at most `h / T_g` and falls at once (`T_g` = 0:
/// `min(M_1, M_2)`), docs/internal_force.md (F3G).
pub fn gate(p: &ForceLoopParams, previous: f64, weights: f64, h: f64) -> f64 {
    if p.gate_time > 0.0 {
        weights.min(previous + h / p.gate_time)
    } else {
        weights
    }
}

/// The reference's offset `f_r − f_d` at this step after `previous` at the
/// last one, for the error `f̃ = f̄ − f_d`: `f̃` until the loop has acted on a
/// measurement (`engaged` false), else `previous` moved to 0 by at most `R_f h`
/// per component; 0 in a component whose `R_f` is 0 (docs/internal_force.md
/// (F0R)). The loop acts on `f̃ − (f_r − f_d)`.
pub fn reference_offset(
    p: &ForceLoopParams,
    previous: &Vector3<f64>,
    engaged: bool,
    error: &Vector3<f64>,
    h: f64,
) -> Vector3<f64> {
    Vector3::from_fn(|k, _| {
        let walk = p.reference_rate[k] * h;
        if walk == 0.0 {
            0.0
        } else if !engaged {
            error[k]
        } else {
            previous[k] - previous[k].clamp(-walk, walk)
        }
    })
}

/// Correction `u = sat_L(v − c_P K_F,P f̃_F)` for the integrator state `v`
/// and the proportional path's input `f̃_F` ([`filtered`]).
pub fn correction(p: &ForceLoopParams, v: &Vector3<f64>, error: &Vector3<f64>, scale: f64) -> Vector3<f64> {
    Vector3::from_fn(|k, _| (v[k] - scale * p.kp[k] * error[k]).clamp(-p.limit[k], p.limit[k]))
}

/// The proportional path's input `f̃_F,k = f̃_F,k−1 + c_F (f̃_k − f̃_F,k−1)`,
/// `c_F = min(1, r_F / (1 + c_P K_F,P))` per component (`scale` = `c_P`), from
/// `previous` = `f̃_F,k−1` (docs/internal_force.md §2, (F1F)). `r_F` = 0 or
/// `c_F` = 1: `f̃_F = f̃` exactly.
pub fn filtered(p: &ForceLoopParams, previous: &Vector3<f64>, error: &Vector3<f64>, scale: f64) -> Vector3<f64> {
    Vector3::from_fn(|k, _| {
        let c = p.kp_filter / (1.0 + scale * p.kp[k]);
        if p.kp_filter == 0.0 || c >= 1.0 {
            error[k]
        } else {
            previous[k] + c * (error[k] - previous[k])
        }
    })
}

/// Integrator after one explicit-Euler step `h` of `v̇ = −K_F,I f̃`, clamped to
/// `±L` (the gate `M̲` of the law enters as `h = M̲ × step`).
pub fn integrate(p: &ForceLoopParams, v: &Vector3<f64>, error: &Vector3<f64>, h: f64) -> Vector3<f64> {
    Vector3::from_fn(|k, _| (v[k] - h * p.ki[k] * error[k]).clamp(-p.limit[k], p.limit[k]))
}

/// Sign of arm `i`'s share of the null-space pair `(u, −u)`.
pub fn arm_sign(i: usize) -> f64 {
    if i == 0 {
        1.0
    } else {
        -1.0
    }
}
