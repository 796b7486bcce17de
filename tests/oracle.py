"""Independent numpy reference ("oracle") for one communication step of the GannController FMU.

Written only from docs/model.md (§1, §2, §3, §5, §6), the paper (section III) and
the variable-name contract (now docs/variables.md), without looking at the Rust sources, so that the FMU can be checked against a
second, independent reading of the control law. It favours the plainest formula over speed:

* J_i and dJ_i/dt are analytic (planar chain, see `jacobian` / `jacobian_dot`);
* J_i^+ is numpy.linalg.pinv, and d(J^+)/dt is the general Golub-Pereyra formula;
* the RBF regressor S is evaluated by the direct formula over all 3^6 + 3^9 = 20412 nodes
  (the FMU uses the Kronecker factorisation; that is exactly what this oracle checks).

Timing convention of one step (what the FMU is expected to do in fmi2DoStep(t, h)):
  the inputs set at t are sampled, the torques and all other outputs are computed from the weights
  W(t) *before* adaptation, then the weights are advanced by one explicit Euler step
  W <- W + h Theta (M S z^T - gamma W).
  The outputs `<arm>.weight_norm[j]` = ||W_{i,j}|| (column j) are reported AFTER that update
  (WEIGHT_NORM_AFTER_UPDATE below; this was detected by testing the FMU, see
  tests/test_controller_oracle.py::test_weight_norm_convention).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from bench.scenarios import Circle

ARMS = ("left", "right")

#: `<arm>.weight_norm[j]` is ||W_ij|| after the Euler update of the step (True) or before (False).
WEIGHT_NORM_AFTER_UPDATE = True

Vec = np.ndarray  # a 1-D float array


# --------------------------------------------------------------------------------------------
# Kinematics (docs/model.md §2 and 3)
# --------------------------------------------------------------------------------------------


def rot(angle: float) -> np.ndarray:
    """2-D rotation matrix (works for complex angles too, for complex-step checks)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


#: d/dψ R(ψ) = E R(ψ)
E90 = np.array([[0.0, -1.0], [1.0, 0.0]])


@dataclass(frozen=True)
class ArmKinematics:
    """Planar 3-joint arm (s0, e1, w1) holding the object rigidly.

    Link headings: psi1 = heading_offset + s0, psi2 = psi1 + turn * e1, psi3 = psi2 + turn * w1
    (turn = -1 left arm, +1 right arm). Link vectors are (along, lateral) in their link frame.
    The gripper heading is psi3 = theta + grip_heading, and the grasp point (end of link 3) sits
    at `grasp` in the object frame.
    """

    base: tuple[float, float]
    heading_offset: float
    turn: float
    link1: tuple[float, float]
    link2: tuple[float, float]
    link3: tuple[float, float]
    grasp: tuple[float, float]
    grip_heading: float

    def heading_matrix(self) -> np.ndarray:
        """A with psi = heading_offset + A q."""
        s = self.turn
        return np.array([[1.0, 0.0, 0.0], [1.0, s, 0.0], [1.0, s, s]])

    def effective_links(self) -> list[np.ndarray]:
        """Link vectors L_k such that object origin = base + sum_k R(psi_k) L_k.

        The object origin is the grasp point minus R(theta) grasp, and R(theta) = R(psi3) R(-grip_heading),
        so the grasp offset folds into the third link.
        """
        l3 = np.asarray(self.link3) - rot(-self.grip_heading) @ np.asarray(self.grasp)
        return [np.asarray(self.link1, float), np.asarray(self.link2, float), l3]


LEFT = ArmKinematics(
    base=(0.064027, 0.259027),
    heading_offset=np.pi / 4,
    turn=-1.0,
    link1=(0.43342, -0.069),
    link2=(0.37429, -0.010),
    link3=(0.254525, 0.0),
    grasp=(0.0, 0.05),
    grip_heading=-np.pi / 2,
)
RIGHT = ArmKinematics(
    base=(0.064027, -0.259027),
    heading_offset=-np.pi / 4,
    turn=+1.0,
    link1=(0.43342, 0.069),
    link2=(0.37429, 0.010),
    link3=(0.254525, 0.0),
    grasp=(0.0, -0.05),
    grip_heading=+np.pi / 2,
)

#: Joint angles at the circle's centre (0.65, 0, 0) quoted by docs/model.md §2 (3 decimals).
CENTRE_JOINTS = {"left": np.array([0.140, 1.664, 0.833]), "right": np.array([-0.140, 1.664, 0.833])}


def headings(kin: ArmKinematics, q: Vec) -> Vec:
    return kin.heading_offset + kin.heading_matrix() @ q


def object_pose(kin: ArmKinematics, q: Vec) -> Vec:
    """p_i(q_i): object pose (x, y, theta) implied by arm i through its rigid grasp."""
    psi = headings(kin, q)
    xy = np.asarray(kin.base, dtype=np.result_type(q, float))
    for psi_k, link in zip(psi, kin.effective_links()):
        xy = xy + rot(psi_k) @ link
    return np.array([xy[0], xy[1], psi[2] - kin.grip_heading])


def jacobian(kin: ArmKinematics, q: Vec) -> np.ndarray:
    """J_i = dp_i/dq_i (3x3), analytic: column k of dp/dpsi is (E R(psi_k) L_k, [k == 3])."""
    psi = headings(kin, q)
    j_psi = np.zeros((3, 3))
    for k, (psi_k, link) in enumerate(zip(psi, kin.effective_links())):
        j_psi[:2, k] = E90 @ rot(psi_k) @ link
    j_psi[2, 2] = 1.0
    return j_psi @ kin.heading_matrix()


def jacobian_dot(kin: ArmKinematics, q: Vec, qd: Vec) -> np.ndarray:
    """dJ_i/dt along q_dot, analytic: d/dt (E R(psi_k) L_k) = E E R(psi_k) L_k psi_dot_k."""
    a = kin.heading_matrix()
    psi = headings(kin, q)
    psi_dot = a @ qd
    jd_psi = np.zeros((3, 3))
    for k, (psi_k, link) in enumerate(zip(psi, kin.effective_links())):
        jd_psi[:2, k] = -(rot(psi_k) @ link) * psi_dot[k]
    return jd_psi @ a


def inverse_kinematics(kin: ArmKinematics, pose: Vec, q0: Vec, tol: float = 1e-14) -> Vec:
    """Newton iteration on object_pose(q) = pose, from q0 (stays on q0's elbow branch)."""
    q = np.array(q0, dtype=float)
    for _ in range(50):
        r = object_pose(kin, q) - pose
        if np.max(np.abs(r)) < tol:
            return q
        q = q - np.linalg.solve(jacobian(kin, q), r)
    raise RuntimeError(f"IK did not converge for pose {pose}")


def pinv_dot(a: np.ndarray, a_dot: np.ndarray, a_pinv: np.ndarray) -> np.ndarray:
    """d(A^+)/dt for A(t) of constant rank (Golub & Pereyra 1973)."""
    n_rows, n_cols = a.shape
    return (
        -a_pinv @ a_dot @ a_pinv
        + a_pinv @ a_pinv.T @ a_dot.T @ (np.eye(n_rows) - a @ a_pinv)
        + (np.eye(n_cols) - a_pinv @ a) @ a_dot.T @ a_pinv.T @ a_pinv
    )


# --------------------------------------------------------------------------------------------
# Parameters, state, inputs
# --------------------------------------------------------------------------------------------


def _v(*values: float):
    return field(default_factory=lambda: np.array(values, dtype=float))


@dataclass
class OracleParams:
    """Controller parameters; defaults are those of docs/model.md §5 (listed in docs/variables.md)."""

    mode: int = 0  # 0 gann, 1 u1 (no NN, no robust term, no adaptation), 2 u2 (u1 and P = 0, sigma = 0)
    K1: Vec = _v(10.0, 9.0, 9.0)
    left_K2: Vec = _v(9.0, 4.5, 1.2)
    right_K2: Vec = _v(9.0, 4.5, 1.2)
    rho0: Vec = _v(0.2, 0.2, 0.4)
    rho_inf: Vec = _v(0.012, 0.012, 0.025)
    a: Vec = _v(2.5, 2.5, 2.5)
    beta1: Vec = _v(1.0, 1.0, 1.0)
    beta2: Vec = _v(1.0, 1.0, 1.0)
    k_a: float = 0.1
    left_Theta: float = 2.0
    right_Theta: float = 2.0
    left_gamma: float = 0.01
    right_gamma: float = 0.01
    varpi: float = 0.1
    left_fd: Vec = _v(0.0, 3.0, 0.0)
    right_fd: Vec = _v(0.0, -3.0, 0.0)
    nn_centres: int = 3
    nn_q_min: Vec = _v(-1.7, -1.05, -1.57)
    nn_q_max: Vec = _v(1.7, 2.61, 2.09)
    nn_v_max: float = 1.5
    nn_width_scale: float = 1.0
    switch_d1_scale: float = 1.0
    switch_d2_scale: float = 1.5
    switch_omega: float = 1.0
    fU_c0: Vec = _v(2.0, 2.0, 2.0)
    fU_c1: Vec = _v(1.0, 1.0, 1.0)
    fU_c2: Vec = _v(1.0, 1.0, 1.0)
    tau_max: Vec = _v(50.0, 50.0, 15.0)
    xi_max: float = 0.999
    left_kin: ArmKinematics = LEFT
    right_kin: ArmKinematics = RIGHT

    def arm(self, arm: str, name: str):
        return getattr(self, f"{arm}_{name}")

    def z_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) of the 12 NN inputs Z = (q, qd, alpha, alpha_dot)."""
        v = np.full(3, self.nn_v_max)
        return (np.concatenate([self.nn_q_min, -v, -v, -v]), np.concatenate([self.nn_q_max, v, v, v]))


@dataclass
class RbfGroup:
    """Gaussian RBF nodes on a tensor grid over some components of Z."""

    z_index: np.ndarray  # which components of Z (0..11) feed this group
    centres: np.ndarray  # (n_nodes, dim)
    widths: np.ndarray  # (dim,)

    def evaluate(self, z: Vec) -> Vec:
        """Direct formula s = exp(-sum_d (Z_d - mu_d)^2 / width_d^2) over all nodes."""
        d = (z[self.z_index] - self.centres) / self.widths
        return np.exp(-np.sum(d * d, axis=1))


def make_rbf(params: OracleParams) -> list[RbfGroup]:
    """Group A = (q, alpha_dot), group B = (q, qd, alpha) (paper section IV; docs/model.md §5.9)."""
    lo, hi = params.z_ranges()
    n = params.nn_centres
    groups = []
    for z_index in (np.r_[0:3, 9:12], np.r_[0:3, 3:6, 6:9]):
        axes = [np.linspace(lo[c], hi[c], n) for c in z_index]
        centres = np.array(list(itertools.product(*axes)))
        widths = params.nn_width_scale * (hi[z_index] - lo[z_index]) / (n - 1)
        groups.append(RbfGroup(z_index=z_index, centres=centres, widths=widths))
    return groups


def rbf_regressor(groups: list[RbfGroup], z: Vec) -> Vec:
    """S(Z) of length 3^6 + 3^9 = 20412 (group A nodes first, then group B)."""
    return np.concatenate([g.evaluate(z) for g in groups])


@dataclass
class OracleState:
    """Adaptive weights W_i (n_nodes x 3) per arm, W(0) = 0, plus the RBF node grid."""

    rbf: list[RbfGroup]
    weights: dict[str, np.ndarray]

    @classmethod
    def initial(cls, params: OracleParams) -> OracleState:
        rbf = make_rbf(params)
        n_nodes = sum(len(g.centres) for g in rbf)
        return cls(rbf=rbf, weights={arm: np.zeros((n_nodes, 3)) for arm in ARMS})


@dataclass
class OracleInputs:
    left_q: Vec
    left_qd: Vec
    right_q: Vec
    right_qd: Vec
    xd: Vec
    xd_dot: Vec
    xd_ddot: Vec

    def arm(self, arm: str, name: str) -> Vec:
        return getattr(self, f"{arm}_{name}")

    def fmu_values(self) -> dict[str, float]:
        """Input values keyed by FMU variable name (docs/variables.md)."""
        out: dict[str, float] = {}
        for attr, name in (
            ("left_q", "left.q"),
            ("left_qd", "left.qd"),
            ("right_q", "right.q"),
            ("right_qd", "right.qd"),
            ("xd", "xd"),
            ("xd_dot", "xd_dot"),
            ("xd_ddot", "xd_ddot"),
        ):
            for k, value in enumerate(getattr(self, attr), start=1):
                out[f"{name}[{k}]"] = float(value)
        return out


# --------------------------------------------------------------------------------------------
# The control law (docs/model.md §5, items 1-13)
# --------------------------------------------------------------------------------------------


@dataclass
class Funnel:
    phi: Vec
    lower: Vec  # varphi_a = -beta1 phi
    upper: Vec  # varphi_b = +beta2 phi
    sigma: Vec  # (19)
    sigma_dot: Vec


def funnel(params: OracleParams, t: float) -> Funnel:
    """Performance function (9), its bounds and sigma (19) with its time derivative."""
    decay = (params.rho0 - params.rho_inf) * np.exp(-params.a * t)
    phi = decay + params.rho_inf
    phi_dot = -params.a * decay
    phi_ddot = params.a**2 * decay
    lower, upper = -params.beta1 * phi, params.beta2 * phi
    lower_dot, upper_dot = -params.beta1 * phi_dot, params.beta2 * phi_dot
    lower_ddot, upper_ddot = -params.beta1 * phi_ddot, params.beta2 * phi_ddot
    ra, rb = lower_dot / lower, upper_dot / upper  # phi_a'/phi_a, phi_b'/phi_b
    ra_dot = lower_ddot / lower - ra**2
    rb_dot = upper_ddot / upper - rb**2
    sigma = np.sqrt(ra**2 + rb**2 + params.k_a)
    sigma_dot = (ra * ra_dot + rb * rb_dot) / sigma
    return Funnel(phi=phi, lower=lower, upper=upper, sigma=sigma, sigma_dot=sigma_dot)


def transformed_error(params: OracleParams, fun: Funnel, e: Vec) -> tuple[Vec, Vec, bool]:
    """xi (10)-(11) (unclamped), transient control P (15) in the docs/model.md §5.4 form, outside-funnel flag.

    Outside the funnel (xi >= 1) P uses xi clamped to xi_max (docs/model.md §5.4); the returned xi (the FMU
    output `xi`) is the unclamped value, so that it shows how far outside the error is.
    """
    side = np.where(e >= 0, fun.upper, -fun.lower)  # |varphi| on e's side
    xi = np.abs(e) / side  # = e/varphi_b if e >= 0 else e/varphi_a
    outside = bool(np.any(xi >= 1.0))
    xi_c = np.minimum(xi, params.xi_max)
    p = np.sign(e) * xi_c / ((1.0 - xi_c**2) * side)
    return xi, p, outside


def virtual_control(
    kin: ArmKinematics,
    q: Vec,
    qd: Vec,
    gain: Vec,
    gain_dot: Vec,
    e: Vec,
    e_dot: Vec,
    xd_dot: Vec,
    xd_ddot: Vec,
) -> tuple[Vec, Vec]:
    """alpha = J^+ v with v = xd_dot - gain * e (gain = K1 + sigma), and its analytic derivative.

    alpha_dot = d(J^+)/dt v + J^+ v_dot, v_dot = xd_ddot - gain * e_dot - gain_dot * e.
    """
    j = jacobian(kin, q)
    j_dot = jacobian_dot(kin, q, qd)
    j_pinv = np.linalg.pinv(j)
    v = xd_dot - gain * e
    v_dot = xd_ddot - gain * e_dot - gain_dot * e
    alpha = j_pinv @ v
    alpha_dot = pinv_dot(j, j_dot, j_pinv) @ v + j_pinv @ v_dot
    return alpha, alpha_dot


def pose_error(params: OracleParams, inp: OracleInputs) -> tuple[Vec, Vec, Vec]:
    """x_hat = (p_1 + p_2)/2, e = x_hat - x_d, e_dot = (J_1 qd_1 + J_2 qd_2)/2 - xd_dot."""
    x_hat = np.zeros(3)
    x_hat_dot = np.zeros(3)
    for arm in ARMS:
        kin = params.arm(arm, "kin")
        q, qd = inp.arm(arm, "q"), inp.arm(arm, "qd")
        x_hat = x_hat + 0.5 * object_pose(kin, q)
        x_hat_dot = x_hat_dot + 0.5 * jacobian(kin, q) @ qd
    return x_hat, x_hat - inp.xd, x_hat_dot - inp.xd_dot


def switch_factor(x: Vec, d1: Vec, d2: Vec, omega: float) -> Vec:
    """m(x) of (31): 1 for |x| <= d1, 0 for |x| >= d2, the paper's formula in between."""
    d12, d22 = d1 * d1, d2 * d2
    x2 = np.clip(x * x, d12, d22)  # the clip only keeps the unused branch of np.where finite
    between = (d22 - x2) / (d22 - d12) * np.exp(((x2 - d12) / (omega * (d22 - d12))) ** 2)
    return np.where(np.abs(x) <= d1, 1.0, np.where(np.abs(x) >= d2, 0.0, between))


def switch_weight(params: OracleParams, z_nn: Vec) -> float:
    """M_i = prod_c m(Z_c - centre_c) over the 12 NN inputs (30)-(31)."""
    lo, hi = params.z_ranges()
    half = 0.5 * (hi - lo)
    m = switch_factor(z_nn - 0.5 * (lo + hi), params.switch_d1_scale * half, params.switch_d2_scale * half,
                      params.switch_omega)
    return float(np.prod(m))


def step(params: OracleParams, state: OracleState, inp: OracleInputs, t: float, h: float) -> dict:
    """One communication step [t, t+h): outputs keyed by FMU variable name; updates state.weights.

    t is the funnel time (communication point minus startTime). Extra diagnostic values that are
    not FMU outputs are returned under keys starting with '_'.
    """
    gann = params.mode == 0
    transient = params.mode != 2
    fun = funnel(params, t)
    x_hat, e, e_dot = pose_error(params, inp)
    xi, p, outside = transformed_error(params, fun, e)
    sigma, sigma_dot = (fun.sigma, fun.sigma_dot) if transient else (np.zeros(3), np.zeros(3))
    if not transient:
        p = np.zeros(3)

    out: dict = {"outside_funnel": outside}
    for k in range(3):
        out[f"e[{k + 1}]"] = e[k]
        out[f"bound_lower[{k + 1}]"] = fun.lower[k]
        out[f"bound_upper[{k + 1}]"] = fun.upper[k]
        out[f"xi[{k + 1}]"] = xi[k]
        out[f"xhat[{k + 1}]"] = x_hat[k]

    for arm in ARMS:
        kin = params.arm(arm, "kin")
        q, qd = inp.arm(arm, "q"), inp.arm(arm, "qd")
        j = jacobian(kin, q)
        alpha, alpha_dot = virtual_control(
            kin, q, qd, params.K1 + sigma, sigma_dot, e, e_dot, inp.xd_dot, inp.xd_ddot
        )
        z = qd - alpha
        z_nn = np.concatenate([q, qd, alpha, alpha_dot])
        m_sw = switch_weight(params, z_nn)

        tau = -params.arm(arm, "K2") * z - j.T @ p - j.T @ params.arm(arm, "fd")
        w = state.weights[arm]
        s = None
        if gann:
            s = rbf_regressor(state.rbf, z_nn)
            f_hat = w.T @ s
            f_u = (params.fU_c0 + params.fU_c1 * np.linalg.norm(alpha_dot)
                   + params.fU_c2 * np.linalg.norm(qd) * np.linalg.norm(alpha))
            phi_b = f_u * np.tanh(f_u * z / params.varpi)
            tau = tau - m_sw * f_hat - (1.0 - m_sw) * phi_b
        tau_sat = np.clip(tau, -params.tau_max, params.tau_max)

        norm_before = np.linalg.norm(w, axis=0)
        if gann:
            theta, gamma = params.arm(arm, "Theta"), params.arm(arm, "gamma")
            w = w + h * theta * (m_sw * np.outer(s, z) - gamma * w)
            state.weights[arm] = w
        norm_after = np.linalg.norm(w, axis=0)
        norm = norm_after if WEIGHT_NORM_AFTER_UPDATE else norm_before

        out[f"{arm}.switch_weight"] = m_sw
        out[f"{arm}.saturated"] = bool(np.any(np.abs(tau) > params.tau_max))
        out[f"{arm}.outside_nn_domain"] = m_sw < 1.0  # Z_i has left the inner NN domain (Omega_1)
        for k in range(3):
            out[f"{arm}.tau[{k + 1}]"] = tau_sat[k]
            out[f"{arm}.weight_norm[{k + 1}]"] = norm[k]
        out[f"_{arm}.alpha"] = alpha
        out[f"_{arm}.alpha_dot"] = alpha_dot
        out[f"_{arm}.z"] = z
        out[f"_{arm}.tau_unsat"] = tau
        out[f"_{arm}.weight_norm_before"] = norm_before
        out[f"_{arm}.weight_norm_after"] = norm_after
    return out


# --------------------------------------------------------------------------------------------
# The circle task (docs/model.md §6)
# --------------------------------------------------------------------------------------------


def circle_reference(t: float) -> tuple[Vec, Vec, Vec]:
    """x_d, ẋ_d, ẍ_d of the circle task at the time t: the bench's eq. (45), bench.scenarios.Circle
    (the reference is an input of the controller, not part of the law this oracle re-derives)."""
    xd, xd_dot, xd_ddot = Circle().reference(np.array([t], dtype=float))
    return xd[0], xd_dot[0], xd_ddot[0]
