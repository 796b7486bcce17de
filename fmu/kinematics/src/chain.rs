//! A planar 3-joint serial chain holding an object rigidly.

use crate::{perp, rot, wrap_angle};
use nalgebra::{Matrix2, Matrix2x3, Matrix3, RowVector3, Vector2, Vector3};

/// One rigid link, described in its own frame (x along the heading).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// From this link's joint to the next joint (or to the grasp point), m.
    pub vector: Vector2<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass from this link's joint, m.
    pub com: Vector2<f64>,
    /// Inertia about the centre of mass, kg·m².
    pub izz: f64,
}

/// A planar arm: kinematic and inertial data, plus how it holds the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarArm {
    /// Position of joint 1 in the world, m.
    pub base: Vector2<f64>,
    /// `psi_0`: heading of link 1 at `q_1 = 0`, rad.
    pub heading_offset: f64,
    /// `s_j = ±1`: `psi_k = psi_0 + sum_{j<=k} s_j q_j`.
    pub joint_signs: Vector3<f64>,
    pub links: [Link; 3],
    /// Grasp point in the object frame, m.
    pub grasp_point: Vector2<f64>,
    /// Gripper heading minus object heading (`psi_3 - theta`), rad.
    pub grip_heading: f64,
    /// Inverse-kinematics branch: the elbow joint `q_2` positive.
    pub elbow_positive: bool,
    /// Joint limits, rad.
    pub q_min: Vector3<f64>,
    pub q_max: Vector3<f64>,
}

/// Why inverse kinematics has no answer.
#[derive(Clone, Debug, PartialEq)]
pub enum IkError {
    /// The wrist lies beyond the reach of links 1-2 (`cos` of the elbow angle).
    Unreachable { cos_elbow: f64 },
    /// A solution exists but violates a joint limit.
    JointLimit { joint: usize, angle: f64 },
    /// An input was NaN or infinite.
    NotFinite,
    /// The object Jacobian is singular there: no joint velocity moves the object as asked.
    Singular,
}

impl std::fmt::Display for IkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IkError::Unreachable { cos_elbow } => {
                write!(f, "pose out of reach (cosine of the elbow angle {cos_elbow:.4} outside [-1, 1])")
            }
            IkError::JointLimit { joint, angle } => {
                write!(f, "joint {joint} would be at {angle:.4} rad, beyond its limit")
            }
            IkError::NotFinite => write!(f, "pose is not finite"),
            IkError::Singular => write!(f, "the arm is singular at this pose"),
        }
    }
}

/// Everything about an arm at one `(q, q̇)`: headings, joint positions, link
/// vectors in the world and heading rates. All Jacobians derive from it.
#[derive(Clone, Copy, Debug)]
pub struct ChainState {
    /// Link headings `psi_k`.
    pub psi: Vector3<f64>,
    /// Heading rates `psi_dot_k`.
    pub psi_dot: Vector3<f64>,
    /// Joint positions `j_k` (joint k at the start of link k).
    pub joint: [Vector2<f64>; 3],
    /// Link rotations `R(psi_k)`.
    pub rot: [Matrix2<f64>; 3],
    /// Link vectors `R(psi_k) L_k` in the world; the last ends at the grasp point.
    pub seg: [Vector2<f64>; 3],
    pub signs: Vector3<f64>,
}

/// The object's pose and first-order kinematics through one arm (1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectMotion {
    /// `p_i(q_i) = (x, y, theta)`.
    pub pose: Vector3<f64>,
    /// `J_i = ∂p_i/∂q_i`.
    pub jacobian: Matrix3<f64>,
    /// `J̇_i`.
    pub jacobian_rate: Matrix3<f64>,
    /// `J̇_i q̇_i`.
    pub bias: Vector3<f64>,
}

impl PlanarArm {
    /// Evaluate the chain at `(q, q̇)`.
    pub fn state(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> ChainState {
        let s = self.joint_signs;
        let mut psi = Vector3::zeros();
        let mut psi_dot = Vector3::zeros();
        let (mut h, mut hd) = (self.heading_offset, 0.0);
        for k in 0..3 {
            h += s[k] * q[k];
            hd += s[k] * qd[k];
            psi[k] = h;
            psi_dot[k] = hd;
        }
        let rot = [0, 1, 2].map(|k| rot(psi[k]));
        let seg = [0, 1, 2].map(|k| rot[k] * self.links[k].vector);
        let joint = [self.base, self.base + seg[0], self.base + seg[0] + seg[1]];
        ChainState { psi, psi_dot, joint, rot, seg, signs: s }
    }

    /// Object pose `p_i(q_i)` through the rigid grasp (1): `(x, y, theta)`.
    pub fn object_pose(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let cs = self.state(q, &Vector3::zeros());
        self.pose_at(&cs, self.object_origin(&cs))
    }

    /// The object pose at a chain state whose object origin is `o`.
    fn pose_at(&self, cs: &ChainState, o: Vector2<f64>) -> Vector3<f64> {
        Vector3::new(o.x, o.y, self.object_heading(cs))
    }

    /// Object heading at this chain state.
    fn object_heading(&self, cs: &ChainState) -> f64 {
        cs.psi[2] - self.grip_heading
    }

    /// Object origin in the world.
    pub fn object_origin(&self, cs: &ChainState) -> Vector2<f64> {
        self.grasp_position(cs) - rot(self.object_heading(cs)) * self.grasp_point
    }

    /// Gripper grasp point in the world.
    pub fn grasp_position(&self, cs: &ChainState) -> Vector2<f64> {
        cs.joint[2] + cs.seg[2]
    }

    /// Object Jacobian `J_i = ∂p_i/∂q_i` of (1).
    pub fn object_jacobian(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let cs = self.state(q, &Vector3::zeros());
        cs.rigid_jacobian(self.object_origin(&cs), 2)
    }

    /// `(p_i, J_i, J̇_i, J̇_i q̇_i)` of the object at `(q, q̇)`, from one chain state (the pose is
    /// [`Self::object_pose`]'s: it does not depend on `q̇`).
    pub fn object_motion(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> ObjectMotion {
        let cs = self.state(q, qd);
        let o = self.object_origin(&cs);
        ObjectMotion {
            pose: self.pose_at(&cs, o),
            jacobian: cs.rigid_jacobian(o, 2),
            jacobian_rate: cs.rigid_jacobian_dot(o, 2),
            bias: cs.rigid_bias(o, 2),
        }
    }

    /// Inverse kinematics of the object pose `x = (x, y, theta)` on the elbow
    /// branch `elbow_positive`, within the joint limits.
    pub fn inverse_kinematics(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, IkError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(IkError::NotFinite);
        }
        let theta = x.z;
        let psi3 = theta + self.grip_heading;
        let grasp = Vector2::new(x.x, x.y) + rot(theta) * self.grasp_point;
        let wrist = grasp - rot(psi3) * self.links[2].vector;
        let d = wrist - self.base;
        let (l1, l2) = (self.links[0].vector.norm(), self.links[1].vector.norm());
        let (d1, d2) = (
            self.links[0].vector.y.atan2(self.links[0].vector.x),
            self.links[1].vector.y.atan2(self.links[1].vector.x),
        );
        let cos_elbow = (d.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0..=1.0).contains(&cos_elbow) {
            return Err(IkError::Unreachable { cos_elbow });
        }
        // a_k = psi_k + delta_k is the heading of the straight line joint k -> k+1.
        let s = self.joint_signs;
        let branch = |sign: f64| -> Vector3<f64> {
            let rel = sign * cos_elbow.acos();
            let a1 = d.y.atan2(d.x) - (l2 * rel.sin()).atan2(l1 + l2 * rel.cos());
            let psi1 = a1 - d1;
            let psi2 = a1 + rel - d2;
            Vector3::new(
                wrap_angle((psi1 - self.heading_offset) / s[0]),
                wrap_angle((psi2 - psi1) / s[1]),
                wrap_angle((psi3 - psi2) / s[2]),
            )
        };
        let q = [branch(1.0), branch(-1.0)]
            .into_iter()
            .find(|q| (q[1] >= 0.0) == self.elbow_positive)
            .unwrap_or_else(|| branch(1.0));
        for k in 0..3 {
            if q[k] < self.q_min[k] || q[k] > self.q_max[k] {
                return Err(IkError::JointLimit { joint: k + 1, angle: q[k] });
            }
        }
        Ok(q)
    }

    /// Joint-space mass matrix `M_i(q_i)` of (2) (arm links only).
    pub fn mass_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        self.mass_and_bias(&self.state(q, &Vector3::zeros())).0
    }

    /// Coriolis/centrifugal matrix `C_i(q_i, q̇_i)` of (2), `C = Σ m Jvᵀ J̇v`,
    /// for which `Ṁ − 2C` is skew-symmetric (Property 1).
    pub fn coriolis_matrix(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        let cs = self.state(q, qd);
        let mut c = Matrix3::zeros();
        for k in 0..3 {
            let p = self.link_com(&cs, k);
            c += self.links[k].mass * cs.point_jacobian(p, k).transpose() * cs.point_jacobian_dot(p, k);
        }
        c
    }

    /// `(M(q), C(q, q̇) q̇)` of (2) at a chain state, from `T = Σ ½ m |v_c|² + ½ I ψ̇²`:
    /// `M = Σ m Jvᵀ Jv + I Jwᵀ Jw`, `C q̇ = Σ m Jvᵀ (J̇v q̇)`.
    pub fn mass_and_bias(&self, cs: &ChainState) -> (Matrix3<f64>, Vector3<f64>) {
        let mut m = Matrix3::zeros();
        let mut bias = Vector3::zeros();
        for k in 0..3 {
            let link = &self.links[k];
            let p = self.link_com(cs, k);
            let jv = cs.point_jacobian(p, k);
            let jw = cs.heading_jacobian(k);
            m += link.mass * jv.transpose() * jv + link.izz * jw.transpose() * jw;
            bias += link.mass * jv.transpose() * cs.point_bias(p, k);
        }
        (m, bias)
    }

    /// Forward dynamics of (2): `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇)` for the total joint torque `τ`
    /// (G = 0 in the plane). `M(q)` is positive definite for every finite `q`; `None` (no
    /// Cholesky factor) means a non-finite state, such as a diverging integration.
    pub fn forward_dynamics(&self, cs: &ChainState, tau: &Vector3<f64>) -> Option<Vector3<f64>> {
        let (m, bias) = self.mass_and_bias(cs);
        m.cholesky().map(|chol| chol.solve(&(tau - bias)))
    }

    /// Centre of mass of link `k` in the world.
    fn link_com(&self, cs: &ChainState, k: usize) -> Vector2<f64> {
        cs.joint[k] + cs.rot[k] * self.links[k].com
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` of the links.
    pub fn kinetic_energy(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }
}

impl ChainState {
    /// Jacobian (2×3) of a point `p` rigidly attached to link `link`:
    /// column k is `s_k perp(p − j_k)` for k ≤ link.
    pub fn point_jacobian(&self, p: Vector2<f64>, link: usize) -> Matrix2x3<f64> {
        let mut j = Matrix2x3::zeros();
        for k in 0..=link {
            j.set_column(k, &(self.signs[k] * perp(p - self.joint[k])));
        }
        j
    }

    /// Time derivative of [`Self::point_jacobian`]: column k is
    /// `−s_k Σ_{m=k..link} psi_dot_m v_m` with `v_m` the link vectors up to `p`.
    pub fn point_jacobian_dot(&self, p: Vector2<f64>, link: usize) -> Matrix2x3<f64> {
        let v = self.vectors_to(p, link);
        let mut jd = Matrix2x3::zeros();
        for k in 0..=link {
            let mut col = Vector2::zeros();
            for (m, vm) in v.iter().enumerate().take(link + 1).skip(k) {
                col -= self.psi_dot[m] * vm;
            }
            jd.set_column(k, &(self.signs[k] * col));
        }
        jd
    }

    /// `J̇ q̇` of a point on `link`: `−Σ_m psi_dot_m² v_m` (centripetal terms).
    pub fn point_bias(&self, p: Vector2<f64>, link: usize) -> Vector2<f64> {
        let v = self.vectors_to(p, link);
        (0..=link).fold(Vector2::zeros(), |acc, m| acc - self.psi_dot[m].powi(2) * v[m])
    }

    /// Row Jacobian of the heading of `link`.
    pub fn heading_jacobian(&self, link: usize) -> RowVector3<f64> {
        RowVector3::from_fn(|_, k| if k <= link { self.signs[k] } else { 0.0 })
    }

    /// Pose Jacobian (3×3) of a frame at `p` rigidly attached to `link`
    /// (position rows, then heading row).
    pub fn rigid_jacobian(&self, p: Vector2<f64>, link: usize) -> Matrix3<f64> {
        stack(&self.point_jacobian(p, link), &self.heading_jacobian(link))
    }

    /// Time derivative of [`Self::rigid_jacobian`] (the heading row is constant).
    pub fn rigid_jacobian_dot(&self, p: Vector2<f64>, link: usize) -> Matrix3<f64> {
        stack(&self.point_jacobian_dot(p, link), &RowVector3::zeros())
    }

    /// `J̇ q̇` of that frame.
    pub fn rigid_bias(&self, p: Vector2<f64>, link: usize) -> Vector3<f64> {
        let b = self.point_bias(p, link);
        Vector3::new(b.x, b.y, 0.0)
    }

    /// Velocity of a point on `link`.
    pub fn point_velocity(&self, p: Vector2<f64>, link: usize) -> Vector2<f64> {
        let v = self.vectors_to(p, link);
        (0..=link).fold(Vector2::zeros(), |acc, m| acc + self.psi_dot[m] * perp(v[m]))
    }

    /// World vectors of links `0..link` followed by `p − j_link`.
    fn vectors_to(&self, p: Vector2<f64>, link: usize) -> [Vector2<f64>; 3] {
        let mut v = self.seg;
        v[link] = p - self.joint[link];
        v
    }
}

fn stack(top: &Matrix2x3<f64>, bottom: &RowVector3<f64>) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    m.fixed_view_mut::<2, 3>(0, 0).copy_from(top);
    m.set_row(2, bottom);
    m
}
