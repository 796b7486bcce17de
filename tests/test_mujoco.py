"""BimanualPlantMuJoCo against BimanualPlant (docs/engines.md §2-§3): the same interface, the same
arm dynamics where both model the same thing, and the controller's guarantee on MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description

from bench import analysis
from bench.master import cosimulate, open_slave
from bench.paths import fmu_path
from bench.scenarios import circle

MUJOCO = "BimanualPlantMuJoCo"
JOINT_SIGNALS = [f"{side}.{what}[{k}]" for side in ("left", "right") for what in ("q", "qd") for k in (1, 2, 3)]


def test_interface_is_bimanual_plants():
    """Every variable of BimanualPlant, in its order, with its type, causality, variability,
    initial, unit, range and start value, and nothing else: a master wires one in the other's place."""
    def table(model):
        md = read_model_description(str(fmu_path(model)))
        return [(v.name, v.type, v.causality, v.variability, v.initial, v.unit, v.min, v.max, v.start)
                for v in md.modelVariables]

    assert table(MUJOCO) == table("BimanualPlant")


def free_run(model: str, torques: np.ndarray, h: float, settings: dict[str, float]) -> np.ndarray:
    """The joint outputs (rows: communication points) of `model` alone under the torque rows `torques`
    (left then right, each held over one step h)."""
    plant = open_slave(fmu_path(model), "plant")
    try:
        plant.setup_experiment(0.0, None)
        plant.set_parameters(settings)
        plant.enter_initialization_mode()
        plant.exit_initialization_mode()
        names = [f"{side}.tau[{k}]" for side in ("left", "right") for k in (1, 2, 3)]
        rows = np.zeros((len(torques) + 1, len(plant.outputs["Real"])))
        write = plant.row_writer(names, torques, list(range(6)))
        read = plant.row_reader({"Real": rows})
        read(0)
        for k in range(len(torques)):
            write(k)
            plant.do_step(k * h, h)
            read(k + 1)
        plant.terminate()
    finally:
        plant.free()
    return rows[:, [plant.outputs["Real"].index(n) for n in JOINT_SIGNALS]]


def torque_sequence(n: int, h: float, rng: np.random.Generator) -> np.ndarray:
    """n steps of torques: per joint a sum of three sines (0.2-3 Hz) of up to a third of the torque
    limit each, so that the arms sweep a good part of their range without saturating."""
    t = np.arange(n)[:, None] * h
    limits = np.array([50.0, 50.0, 15.0] * 2)
    out = np.zeros((n, 6))
    for _ in range(3):
        out += rng.uniform(-1, 1, 6) * limits / 3 * np.sin(2 * np.pi * rng.uniform(0.2, 3.0, 6) * t + rng.uniform(0, 6.3, 6))
    return out


def test_released_arms_agree_within_integrator_error():
    """Grasp released, friction off: the arms under the same 2 s of torques. Both plants integrate
    the same ODE (checked against Pinocchio in tests/test_pinocchio.py) with RK4 at h_internal;
    MuJoCo's integration error is estimated by Richardson extrapolation from a run at h_internal / 2
    (RK4 is fourth order: error(h) ≈ 16/15 |x_h − x_{h/2}|). The two plants must agree within that
    error, at every communication point and for every joint angle and speed."""
    h = 1e-3
    torques = torque_sequence(2000, h, np.random.default_rng(29))
    settings = {"grasp.released": True, **{f"friction.{f}[{k}]": 0.0 for f in ("viscous", "coulomb") for k in (1, 2, 3)}}
    rust = free_run("BimanualPlant", torques, h, settings)
    mj = free_run(MUJOCO, torques, h, settings)
    mj_half = free_run(MUJOCO, torques, h, {**settings, "h_internal": 0.125e-3})
    integration_error = 16 / 15 * np.abs(mj - mj_half).max(axis=0)
    difference = np.abs(rust - mj).max(axis=0)
    travel = np.ptp(rust[:, [0, 1, 2, 6, 7, 8]], axis=0)
    print("difference", difference, "integration error", integration_error, "travel", travel)
    assert travel.min() > 0.3, "the torques must move every joint"
    assert np.all(difference <= integration_error), dict(zip(JOINT_SIGNALS, difference / integration_error))


@pytest.fixture(scope="module")
def held_runs():
    """The recommended (default) controller on both plants: the circle task, 5 s at 1 ms."""
    out = {}
    for model in ("BimanualPlant", MUJOCO):
        plant = open_slave(fmu_path(model), "plant")
        controller = open_slave(fmu_path("GannController"), "controller")
        try:
            out[model] = cosimulate(plant, controller, circle("gann", 5.0, 1e-3))
        finally:
            plant.free()
            controller.free()
    return out


def test_funnel_holds_on_mujoco(held_runs):
    """The true object pose stays inside the funnel (9) on the MuJoCo plant."""
    s = analysis.summarize(held_runs[MUJOCO])
    print("max |e|/bound on MuJoCo", s.max_ratio)
    assert np.all(s.max_ratio < 1.0)


SETTLED = 2.0
"""s: the end of the funnel's transient: by then φ − ρ∞ of (9) is e^{−5} < 1 % of ρ0 − ρ∞ (a = 2.5 /s, docs/model.md §5)."""
SHARE = 0.05
"""Of ρ∞: how much the plant engine may change the controller's own tracking error once settled."""


def test_held_object_under_the_controller_agrees(held_runs):
    """The controller's own error e (its rigid-kinematics estimate p_i(q) of (1) minus x_d) agrees
    on the two plants to 5 % of ρ∞ per axis after the transient: the engine changes the closed loop by
    a twentieth of the performance bound. The true poses differ by that plus the two grasps'
    deflections (|true e − controller's e|), which differ by construction: the spring of
    docs/model.md §3 gives more than MuJoCo's weld (docs/engines.md §3, the measured numbers)."""
    rust, mj = held_runs["BimanualPlant"], held_runs[MUJOCO]
    settled = rust.time >= SETTLED
    own = [r.stack("controller.e[{}]")[settled] for r in (rust, mj)]
    difference = np.abs(own[0] - own[1]).max(axis=0)
    pose = [np.column_stack([r.signals[f"plant.object.{a}"] for a in ("x", "y", "theta")])[settled] for r in (rust, mj)]
    deflection = [np.abs(o - analysis.true_error(r)[settled]).max(axis=0) for o, r in zip(own, (rust, mj))]
    rho_inf = analysis.summarize(rust).rho_inf
    print("controller's e difference", difference, "pose difference", np.abs(pose[0] - pose[1]).max(axis=0),
          "grasp deflections", deflection, "rho_inf", rho_inf)
    assert np.all(difference <= SHARE * rho_inf)
