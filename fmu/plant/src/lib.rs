//! The bimanual plant: arm dynamics (2) with friction and torque limits, the
//! object dynamics (3), and a stiff compliant grasp (docs/model.md §3) that makes
//! the internal force (5) physical.
//!
//! State apart from the system (as in Drake): [`Plant`] holds parameters and
//! computes; [`State`] is a plain vector of 18 numbers.

mod params;

pub use params::{Encoder, JointLimits, ParamError, PlantParams, PlantSetup, PARAMS};

use kinematics::{baxter_left, baxter_right, cross, perp, rot, wrap_angle, ChainState, IkError, PlanarArm};
use nalgebra::{Matrix2, SVector, Vector2, Vector3};

/// `[q_left, q̇_left, q_right, q̇_right, x_object, ẋ_object]`, each in R³.
pub type State = SVector<f64, 18>;

/// Most RK4 substeps of one communication step (250 s at the default 0.25 ms).
pub const MAX_SUBSTEPS: usize = 1_000_000;

/// Physical bounds of a restored state ([`Plant::validate_state`]): far
/// beyond what a run in the declared ranges reaches (an unstable run fails
/// its step long before), so no reached state is refused, and small enough
/// that the next step's arithmetic stays exact to well below the motion.
pub mod restore {
    /// Joint angles and object heading, rad: 16 turns. The joint stops lie
    /// within ±2π; only an arm without stops winds, one turn per second at
    /// most in the runs of docs/robustness.md.
    pub const JOINT_ANGLE: f64 = 100.0;
    /// Joint velocities and object angular velocity, rad/s: ten times the
    /// largest declared speed limit (`limits.qd_max` ≤ 100 rad/s).
    pub const JOINT_SPEED: f64 = 1e3;
    /// Object position, m: 25 times the reach of the declared links.
    pub const POSITION: f64 = 100.0;
    /// Object speed, m/s: a hundred times the largest declared initial speed.
    pub const SPEED: f64 = 1e3;
}

/// `|x| ≤ bound`, false for NaN.
fn within(x: f64, bound: f64) -> bool {
    x.abs() <= bound
}

/// Arm index: 0 left, 1 right.
pub const ARMS: [usize; 2] = [0, 1];

fn block(s: &State, i: usize) -> Vector3<f64> {
    s.fixed_rows::<3>(3 * i).into_owned()
}

/// Joint angles of arm `i`.
pub fn q(s: &State, i: usize) -> Vector3<f64> {
    block(s, 2 * i)
}
/// Joint velocities of arm `i`.
pub fn qd(s: &State, i: usize) -> Vector3<f64> {
    block(s, 2 * i + 1)
}
/// Object pose `(x, y, θ)`.
pub fn pose(s: &State) -> Vector3<f64> {
    block(s, 4)
}
/// Object velocity `(ẋ, ẏ, θ̇)`.
pub fn velocity(s: &State) -> Vector3<f64> {
    block(s, 5)
}

/// What the grasp of one arm does at a state.
#[derive(Clone, Copy, Debug)]
pub struct Grasp {
    /// Wrench `(F_x, F_y, M_z)` the object exerts on the gripper, at the grasp point.
    pub on_gripper: Vector3<f64>,
    /// The same wrench as a generalized force conjugate to the object pose
    /// through the arm's rigid kinematics: `F_oe,i` with `J_iᵀ F_oe,i = J_gᵀ w`.
    pub on_gripper_at_object: Vector3<f64>,
    /// Generalized force on the object `(F_x, F_y, M_z about its origin)`.
    pub on_object: Vector3<f64>,
    /// Joint torques the grasp applies to the arm.
    pub joint_torque: Vector3<f64>,
    /// Elastic energy of the grasp spring, J.
    pub energy: f64,
}

/// The engaged grasp spring of one arm: its wrench on the gripper and where it acts.
struct Spring {
    /// Force and moment on the gripper, at the grasp point.
    force: Vector2<f64>,
    moment: f64,
    /// Object origin to its grasp point, in the world.
    r: Vector2<f64>,
    /// The gripper's grasp point.
    grip: Vector2<f64>,
    deflection: Vector2<f64>,
    twist: f64,
}

impl Spring {
    /// `(F_x, F_y, M_z)` on the gripper, at the grasp point.
    fn on_gripper(&self) -> Vector3<f64> {
        Vector3::new(self.force.x, self.force.y, self.moment)
    }

    /// Generalized force on the object `(F_x, F_y, M_z about its origin)`: −force at x + r.
    fn on_object(&self) -> Vector3<f64> {
        Vector3::new(-self.force.x, -self.force.y, -self.moment - cross(self.r, self.force))
    }

    /// Joint torques on the arm of chain state `cs`.
    fn joint_torque(&self, cs: &ChainState) -> Vector3<f64> {
        cs.rigid_jacobian(self.grip, 2).transpose() * self.on_gripper()
    }
}

/// Two Baxter arms and the object, with their parameters.
#[derive(Clone, Debug)]
pub struct Plant {
    pub arms: [PlanarArm; 2],
    pub params: PlantParams,
}

impl Plant {
    /// A plant with the Baxter arms of docs/model.md §2, their links replaced by
    /// `params.links` (`docs/uncertainty.md` §1); fails on invalid parameters.
    pub fn new(params: PlantParams) -> Result<Self, ParamError> {
        params.validate()?;
        let mut arms = [baxter_left(), baxter_right()];
        for (arm, links) in arms.iter_mut().zip(&params.links) {
            arm.links = links.map(|l| l.link());
        }
        Ok(Plant { arms, params })
    }

    /// Both arms at the inverse kinematics of `pose`, moving with the object at
    /// `velocity` (`q̇_i = J_i⁻¹ ẋ`), the grasp undeflected.
    pub fn initial_state(&self, pose: &Vector3<f64>, velocity: &Vector3<f64>) -> Result<State, (usize, IkError)> {
        let mut s = State::zeros();
        for i in ARMS {
            let q = self.arms[i].inverse_kinematics(pose).map_err(|e| (i, e))?;
            let qd = self.arms[i]
                .object_jacobian(&q)
                .try_inverse()
                .map(|j_inv| j_inv * velocity)
                .ok_or((i, IkError::Singular))?;
            s.fixed_rows_mut::<3>(6 * i).copy_from(&q);
            s.fixed_rows_mut::<3>(6 * i + 3).copy_from(&qd);
        }
        s.fixed_rows_mut::<3>(12).copy_from(pose);
        s.fixed_rows_mut::<3>(15).copy_from(velocity);
        Ok(s)
    }

    /// Torque actually applied: the command saturated to the joint limits.
    pub fn saturate(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        tau.zip_map(&self.params.tau_max, |t, m| t.clamp(-m, m))
    }

    /// Spring-damper between gripper `i` and its grasp frame on the object (docs/model.md §3);
    /// zero once the grasp is released.
    pub fn grasp(&self, i: usize, cs: &ChainState, s: &State) -> Grasp {
        let arm = &self.arms[i];
        let p = &self.params;
        if p.released {
            let zero = Vector3::zeros();
            return Grasp {
                on_gripper: zero,
                on_gripper_at_object: zero,
                on_object: zero,
                joint_torque: zero,
                energy: 0.0,
            };
        }
        let sp = self.spring(i, cs, s, &rot(pose(s).z));
        // Object origin as the arm's rigid kinematics sees it (1).
        let lever = rot(cs.psi[2] - arm.grip_heading) * arm.grasp_point;
        Grasp {
            on_gripper: sp.on_gripper(),
            on_gripper_at_object: Vector3::new(sp.force.x, sp.force.y, sp.moment + cross(lever, sp.force)),
            on_object: sp.on_object(),
            joint_torque: sp.joint_torque(cs),
            energy: 0.5 * p.k_lin * sp.deflection.norm_squared() + 0.5 * p.k_rot * sp.twist * sp.twist,
        }
    }

    /// What the grasp of arm `i` applies `(to its joints, to the object)`, the object turned by
    /// `object_rot` = R(θ): [`Plant::grasp`]'s `joint_torque` and `on_object`, without the
    /// quantities only the outputs need.
    fn grasp_load(
        &self,
        i: usize,
        cs: &ChainState,
        s: &State,
        object_rot: &Matrix2<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        if self.params.released {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let sp = self.spring(i, cs, s, object_rot);
        (sp.joint_torque(cs), sp.on_object())
    }

    /// The grasp spring of arm `i` (engaged), the object turned by `object_rot` = R(θ).
    fn spring(&self, i: usize, cs: &ChainState, s: &State, object_rot: &Matrix2<f64>) -> Spring {
        let arm = &self.arms[i];
        let p = &self.params;
        let (x, v) = (pose(s), velocity(s));
        let r = object_rot * arm.grasp_point;
        let grip = arm.grasp_position(cs);
        let deflection = grip - (Vector2::new(x.x, x.y) + r);
        let slip = cs.point_velocity(grip, 2) - (Vector2::new(v.x, v.y) + v.z * perp(r));
        let twist = wrap_angle(cs.psi[2] - (x.z + arm.grip_heading));
        let twist_rate = cs.psi_dot[2] - v.z;
        let force = -p.k_lin * deflection - p.d_lin * slip;
        let moment = -p.k_rot * twist - p.d_rot * twist_rate;
        Spring { force, moment, r, grip, deflection, twist }
    }

    /// Joint friction `b q̇ + τ_c tanh(q̇ / v_c)` (docs/model.md §4).
    pub fn friction(&self, qd: &Vector3<f64>) -> Vector3<f64> {
        let p = &self.params;
        Vector3::from_fn(|k, _| p.viscous[k] * qd[k] + p.coulomb[k] * (qd[k] / p.v_coulomb).tanh())
    }

    /// Torque of the joint stops and speed brakes (`docs/uncertainty.md` §2),
    /// each only where enabled: a one-sided spring-damper `−max(0, k δ + d δ̇)`
    /// beyond a position limit (penetration δ), and `−c (q̇ − clamp(q̇, ±q̇_max))`
    /// beyond a speed limit. Zero inside the limits.
    pub fn limit_torque(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        let l = &self.params.limits;
        Vector3::from_fn(|k, _| {
            let mut t = 0.0;
            if l.position {
                let (above, below) = (q[k] - l.q_max[k], l.q_min[k] - q[k]);
                if above > 0.0 {
                    t -= (l.stiffness * above + l.damping * qd[k]).max(0.0);
                } else if below > 0.0 {
                    t += (l.stiffness * below - l.damping * qd[k]).max(0.0);
                }
            }
            if l.velocity {
                t -= l.velocity_damping * (qd[k] - qd[k].clamp(-l.qd_max[k], l.qd_max[k]));
            }
            t
        })
    }

    /// Elastic energy stored in the position stops of one arm, J (zero when they are off).
    pub fn stop_energy(&self, q: &Vector3<f64>) -> f64 {
        let l = &self.params.limits;
        if !l.position {
            return 0.0;
        }
        (0..3)
            .map(|k| {
                let depth = (q[k] - l.q_max[k]).max(l.q_min[k] - q[k]).max(0.0);
                0.5 * l.stiffness * depth * depth
            })
            .sum()
    }

    /// `ṡ` for applied (already saturated) torques: (2) for each arm with the
    /// grasp wrench, (3) for the object (no Coriolis term in world coordinates, G = 0).
    pub fn derivative(&self, s: &State, tau: &[Vector3<f64>; 2]) -> State {
        let mut ds = State::zeros();
        let mut object_force = Vector3::zeros();
        let object_rot = rot(pose(s).z);
        for i in ARMS {
            let (q, qd) = (q(s, i), qd(s, i));
            let cs = self.arms[i].state(&q, &qd);
            let (m, bias) = self.arms[i].mass_and_bias(&cs);
            let (grasp_torque, on_object) = self.grasp_load(i, &cs, s, &object_rot);
            object_force += on_object;
            // The forward dynamics of `PlanarArm::forward_dynamics`, with the terms summed in this
            // order (the results of profile 1 are reproduced to the last bit, docs/model.md §7).
            let mut rhs = tau[i] - bias - self.friction(&qd) + grasp_torque;
            if self.params.limits.position || self.params.limits.velocity {
                rhs += self.limit_torque(&q, &qd);
            }
            // M(q) is positive definite for every finite q; no factor means a non-finite state
            // (a diverging integration): propagate NaN, so the caller sees a non-finite state.
            let Some(chol) = m.cholesky() else {
                return State::from_element(f64::NAN);
            };
            let qdd = chol.solve(&rhs);
            ds.fixed_rows_mut::<3>(6 * i).copy_from(&qd);
            ds.fixed_rows_mut::<3>(6 * i + 3).copy_from(&qdd);
        }
        let p = &self.params;
        let acc = Vector3::new(
            object_force.x / p.object_mass,
            object_force.y / p.object_mass,
            object_force.z / p.object_inertia,
        );
        ds.fixed_rows_mut::<3>(12).copy_from(&velocity(s));
        ds.fixed_rows_mut::<3>(15).copy_from(&acc);
        ds
    }

    /// Number of equal RK4 substeps, no longer than `h_internal`, that make up
    /// a step `h`; `None` beyond [`MAX_SUBSTEPS`].
    pub fn substeps(&self, h: f64) -> Option<usize> {
        let n = (h / self.params.h_internal - 1e-9).ceil().max(1.0);
        (n <= MAX_SUBSTEPS as f64).then_some(n as usize)
    }

    /// Advance `s` by `h` under the commanded torques held constant: RK4 with
    /// equal substeps no longer than `h_internal` (at most [`MAX_SUBSTEPS`]).
    pub fn advance(&self, s: &State, tau_cmd: &[Vector3<f64>; 2], h: f64) -> State {
        let tau = [self.saturate(&tau_cmd[0]), self.saturate(&tau_cmd[1])];
        let n = self.substeps(h).unwrap_or(MAX_SUBSTEPS);
        let dt = h / n as f64;
        let mut x = *s;
        for _ in 0..n {
            let k1 = self.derivative(&x, &tau);
            let k2 = self.derivative(&(x + 0.5 * dt * k1), &tau);
            let k3 = self.derivative(&(x + 0.5 * dt * k2), &tau);
            let k4 = self.derivative(&(x + dt * k3), &tau);
            x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        x
    }

    /// Grasp of both arms at `s`.
    pub fn grasps(&self, s: &State) -> [Grasp; 2] {
        ARMS.map(|i| self.grasp(i, &self.arms[i].state(&q(s, i), &qd(s, i)), s))
    }

    /// Internal force (5) with `D_1 = D_2 = ½ I`: `f_1 = ½ (F_oe,1 − F_oe,2)`, `f_2 = −f_1`.
    pub fn internal_force(&self, s: &State) -> Vector3<f64> {
        let [l, r] = self.grasps(s);
        0.5 * (l.on_gripper_at_object - r.on_gripper_at_object)
    }

    /// Total mechanical energy: links, object, grasp springs and joint stops, J.
    pub fn energy(&self, s: &State) -> f64 {
        let p = &self.params;
        let v = velocity(s);
        let object = 0.5 * p.object_mass * (v.x * v.x + v.y * v.y) + 0.5 * p.object_inertia * v.z * v.z;
        let grasps = self.grasps(s);
        object
            + ARMS
                .iter()
                .map(|&i| {
                    self.arms[i].kinetic_energy(&q(s, i), &qd(s, i)) + grasps[i].energy + self.stop_energy(&q(s, i))
                })
                .sum::<f64>()
    }

    /// A restored state (docs/reliability.md, "State format rules"): every
    /// number within the physical bounds of [`restore`] and, under the
    /// commanded torques `tau_cmd`, a finite derivative, internal force and
    /// energy (a state the next step can start from).
    pub fn validate_state(&self, s: &State, tau_cmd: &[Vector3<f64>; 2]) -> Result<(), String> {
        let names = ["left", "right"];
        for i in ARMS {
            let (q, qd) = (q(s, i), qd(s, i));
            if let Some(k) = (0..3).find(|&k| !within(q[k], restore::JOINT_ANGLE)) {
                return Err(format!(
                    "{} joint {} angle {:e} rad is beyond +-{:e} rad",
                    names[i],
                    k + 1,
                    q[k],
                    restore::JOINT_ANGLE
                ));
            }
            if let Some(k) = (0..3).find(|&k| !within(qd[k], restore::JOINT_SPEED)) {
                return Err(format!(
                    "{} joint {} velocity {:e} rad/s is beyond +-{:e} rad/s",
                    names[i],
                    k + 1,
                    qd[k],
                    restore::JOINT_SPEED
                ));
            }
        }
        let (x, v) = (pose(s), velocity(s));
        let bounds = [restore::POSITION, restore::POSITION, restore::JOINT_ANGLE];
        let speeds = [restore::SPEED, restore::SPEED, restore::JOINT_SPEED];
        let axes = ["x", "y", "theta"];
        if let Some(k) = (0..3).find(|&k| !within(x[k], bounds[k])) {
            return Err(format!("object pose {} = {:e} is beyond +-{:e}", axes[k], x[k], bounds[k]));
        }
        if let Some(k) = (0..3).find(|&k| !within(v[k], speeds[k])) {
            return Err(format!("object velocity {} = {:e} is beyond +-{:e}", axes[k], v[k], speeds[k]));
        }
        let tau = tau_cmd.map(|t| self.saturate(&t));
        let finite = self.derivative(s, &tau).iter().all(|d| d.is_finite())
            && self.internal_force(s).iter().all(|f| f.is_finite())
            && self.energy(s).is_finite();
        if !finite {
            return Err("the state's derivative, internal force or energy is not finite".into());
        }
        Ok(())
    }

    /// Joint angles as an encoder of `bits` per turn reports them.
    pub fn quantize(q: &Vector3<f64>, bits: u32) -> Vector3<f64> {
        let tick = kinematics::encoder_tick(bits);
        q.map(|a| (a / tick).round() * tick)
    }
}
