"""BimanualPlant rebuilt in MuJoCo (docs/engines.md §2): the same arms and object as an MJCF model
generated from the plant's parameters, the grasp as MuJoCo does it (a soft weld per gripper), joint
friction and torque limits as MuJoCo's `damping`, `frictionloss` and actuator `ctrlrange`.

This module imports nothing of the bench: the FMU BimanualPlantMuJoCo carries it, with
`bench/arms.py`, as resources (`bench/mujoco_fmu.py`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

SIDES = ("left", "right")
JOINTS = ("s0", "e1", "w1")


def _v(*xs: float) -> str:
    return " ".join(repr(float(x)) for x in xs)


def weld_solref(p: Mapping[str, float]) -> tuple[float, float]:
    """MuJoCo's (timeconst, dampratio) of the grasp welds, from BimanualPlant's grasp springs: the
    time constant and damping ratio of the object's translational mode between the two grasps
    (arms much heavier than the object), 1/ω with ω = √(2 k_lin / m) and ζ = d_lin / √(2 k_lin m)."""
    k, d, m = p["grasp.k_lin"], p["grasp.d_lin"], p["object.mass"]
    return math.sqrt(m / (2 * k)), d / math.sqrt(2 * k * m)


def mjcf(arms: Sequence, p: Mapping[str, float], timestep: float) -> str:
    """The MJCF of the two arms (`bench.arms.Arm`) and the object for BimanualPlant's parameter values `p`."""
    timeconst, dampratio = weld_solref(p)
    limited = p["limits.position"] != 0.0
    bodies, sites, welds, motors = [], [], [], []
    for a in arms:
        close = []
        pos, euler = _v(*a.base, 0.0), _v(0.0, 0.0, a.heading_offset)
        for k, (link, s) in enumerate(zip(a.links, a.signs)):
            j = f"{a.side}.{JOINTS[k]}"
            limits = f' range="{_v(p[f"limits.q_min[{k + 1}]"], p[f"limits.q_max[{k + 1}]"])}"' if limited else ""
            bodies.append(
                f'<body name="{a.side}.link{k + 1}" pos="{pos}" euler="{euler}">'
                f'<joint name="{j}" type="hinge" axis="{_v(0, 0, s)}" damping="{p[f"friction.viscous[{k + 1}]"]!r}" '
                f'frictionloss="{p[f"friction.coulomb[{k + 1}]"]!r}" limited="{str(limited).lower()}"{limits}/>'
                f'<inertial pos="{_v(link.com_along, link.com_lateral, 0)}" mass="{link.mass!r}" '
                f'diaginertia="{_v(link.inertia, link.inertia, link.inertia)}"/>')
            close.append("</body>")
            pos, euler = _v(link.length, link.offset, 0.0), _v(0, 0, 0)
            tau_max = p[f"tau_max[{k + 1}]"]
            motors.append(f'<motor name="{j}" joint="{j}" ctrllimited="true" ctrlrange="{_v(-tau_max, tau_max)}"/>')
        tip = np.array([a.links[2].length, a.links[2].offset])
        turn = -a.grip_heading  # the object frame in link 3's frame, through the rigid grasp (1)
        c, s = math.cos(turn), math.sin(turn)
        origin = tip - np.array([c * a.grasp[0] - s * a.grasp[1], s * a.grasp[0] + c * a.grasp[1]])
        bodies.append(f'<site name="{a.side}.grip" pos="{_v(*tip, 0)}"/>'
                      f'<site name="{a.side}.rigid_object" pos="{_v(*origin, 0)}" euler="{_v(0, 0, turn)}"/>')
        bodies.extend(close)
        sites.append(f'<site name="{a.side}.hold" pos="{_v(*a.grasp, 0)}" euler="{_v(0, 0, a.grip_heading)}"/>')
        welds.append(f'<weld name="{a.side}.grasp" site1="{a.side}.grip" site2="{a.side}.hold" '
                     f'solref="{_v(timeconst, dampratio)}" active="{str(p["grasp.released"] == 0.0).lower()}"/>')
    inertia = p["object.inertia"]
    return f"""<mujoco model="BimanualPlantMuJoCo">
  <compiler angle="radian"/>
  <option timestep="{timestep!r}" integrator="RK4" gravity="0 0 0" jacobian="dense">
    <flag energy="enable"/>
  </option>
  <worldbody>
    {"".join(bodies)}
    <body name="object">
      <joint name="object.x" type="slide" axis="1 0 0"/>
      <joint name="object.y" type="slide" axis="0 1 0"/>
      <joint name="object.theta" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{p["object.mass"]!r}" diaginertia="{_v(inertia, inertia, inertia)}"/>
      {"".join(sites)}
    </body>
  </worldbody>
  <equality>{"".join(welds)}</equality>
  <actuator>{"".join(motors)}</actuator>
</mujoco>
"""


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def inverse_kinematics(a, pose: Sequence[float], lo: Sequence[float], hi: Sequence[float]) -> np.ndarray:
    """Joint angles of arm `a` holding the object at `pose` through the rigid grasp (1), on the
    branch with the elbow joint e1 ≥ 0 (docs/model.md §2); ValueError out of reach or limits."""
    x, y, theta = pose
    psi3 = theta + a.grip_heading
    c, s = math.cos(theta), math.sin(theta)
    grasp = np.array([x + c * a.grasp[0] - s * a.grasp[1], y + s * a.grasp[0] + c * a.grasp[1]])
    l3 = np.array([a.links[2].length, a.links[2].offset])
    c3, s3 = math.cos(psi3), math.sin(psi3)
    d = grasp - np.array([c3 * l3[0] - s3 * l3[1], s3 * l3[0] + c3 * l3[1]]) - np.array(a.base)
    (l1, d1), (l2, d2) = [(math.hypot(k.length, k.offset), math.atan2(k.offset, k.length)) for k in a.links[:2]]
    cos_elbow = (d @ d - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1.0 <= cos_elbow <= 1.0:
        raise ValueError(f"{a.side} arm: pose {tuple(pose)} out of reach")
    sg = a.signs
    for branch in (1.0, -1.0):
        rel = branch * math.acos(cos_elbow)
        a1 = math.atan2(d[1], d[0]) - math.atan2(l2 * math.sin(rel), l1 + l2 * math.cos(rel))
        psi1, psi2 = a1 - d1, a1 + rel - d2
        q = np.array([wrap((psi1 - a.heading_offset) / sg[0]), wrap((psi2 - psi1) / sg[1]), wrap((psi3 - psi2) / sg[2])])
        if q[1] >= 0.0:
            break
    if np.any(q < lo) or np.any(q > hi):
        raise ValueError(f"{a.side} arm: pose {tuple(pose)} needs joints {q} beyond their limits")
    return q


class MuJoCoPlant:
    """The plant on MuJoCo: built from BimanualPlant's parameter values `p` (its FMI names) and the
    arms, started at the inverse kinematics of the initial object pose and velocity."""

    def __init__(self, arms: Sequence, p: Mapping[str, float]):
        if p["limits.velocity"] != 0.0:
            raise ValueError("limits.velocity: MuJoCo has no joint speed limit, the MuJoCo plant does not model it")
        self.p = dict(p)
        self.arms = arms
        self.model = mujoco.MjModel.from_xml_string(mjcf(arms, p, p["h_internal"]))
        self.data = mujoco.MjData(self.model)
        self.tau_max = np.array([p[f"tau_max[{k}]"] for k in (1, 2, 3)] * 2)
        pose = np.array([p["object.x0"], p["object.y0"], p["object.theta0"]])
        velocity = np.array([p["object.vx0"], p["object.vy0"], p["object.omega0"]])
        lo = np.array([p[f"limits.q_min[{k}]"] for k in (1, 2, 3)])
        hi = np.array([p[f"limits.q_max[{k}]"] for k in (1, 2, 3)])
        qpos = np.concatenate([inverse_kinematics(a, pose, lo, hi) for a in arms] + [pose])
        self.data.qpos[:] = qpos
        mujoco.mj_forward(self.model, self.data)
        qvel = [np.linalg.solve(self.object_jacobian(i), velocity) for i in range(2)]
        self.data.qvel[:] = np.concatenate(qvel + [velocity])
        mujoco.mj_forward(self.model, self.data)

    def object_jacobian(self, i: int) -> np.ndarray:
        """J_i of (1): the object pose through arm i's rigid grasp, over arm i's joints (3 x 3)."""
        jp, jr = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        site = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, f"{SIDES[i]}.rigid_object")
        mujoco.mj_jacSite(self.model, self.data, jp, jr, site)
        return np.vstack([jp[:2], jr[2:]])[:, 3 * i:3 * i + 3]

    def step(self, tau: np.ndarray, h: float) -> None:
        """Advance by `h` under the commanded torques (6: left, right) held: MuJoCo's RK4 in equal
        substeps no longer than h_internal, the actuators clamping to ±tau_max."""
        n = max(1, math.ceil(h / self.p["h_internal"] - 1e-9))
        self.model.opt.timestep = h / n
        self.data.ctrl[:] = tau
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)  # the constraint forces at the new state

    def applied(self, tau: np.ndarray) -> np.ndarray:
        return np.clip(tau, -self.tau_max, self.tau_max)

    def grasp_torques(self) -> np.ndarray:
        """Joint torques (6) the two welds apply to the arms: Jᵀ f of their constraint rows."""
        d = self.data
        rows = d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        jac = d.efc_J[:d.nefc * self.model.nv].reshape(d.nefc, self.model.nv)
        return (jac[rows].T @ d.efc_force[:d.nefc][rows])[:6]

    def internal_force(self) -> np.ndarray:
        """f_1 = ½ (F_oe,1 − F_oe,2) of (5), F_oe,i the weld's wrench on gripper i as a generalized
        force on the object pose through arm i's rigid kinematics: J_iᵀ F_oe,i = τ_grasp,i."""
        tau = self.grasp_torques()
        f = [np.linalg.solve(self.object_jacobian(i).T, tau[3 * i:3 * i + 3]) for i in range(2)]
        return 0.5 * (f[0] - f[1])

    def energy(self) -> float:
        """Kinetic energy of links and object (MuJoCo's soft welds store no elastic energy)."""
        return float(self.data.energy[0] + self.data.energy[1])
