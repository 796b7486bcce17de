"""Tasks and scenarios of the bench (docs/model.md §6)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .sensor import PoseSensor

MODES = {"gann": 0, "u1": 1, "u2": 2}
"""Controller variants: GANN, u1 = no NN, u2 = no NN and no transient control."""
COUPLINGS = ("gauss-seidel", "jacobi")
SHAPES = {"circle": 0, "line": 1, "figure-eight": 2}
"""CircleReference's `shape` parameter."""


class Task(Protocol):
    def reference(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """x_d, xd_dot, xd_ddot at the times `t`, each of shape (len(t), 3)."""


@dataclass(frozen=True)
class Circle:
    """Paper eq. (45): x_d = (cx + ax sin(w t), cy + ay cos(w t), theta), w = 2 pi / period."""

    centre: tuple[float, float] = (0.65, 0.0)
    amplitude: tuple[float, float] = (0.1, 0.12)
    period: float = 5.0
    theta: float = 0.0

    def reference(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        w = 2.0 * math.pi / self.period
        (cx, cy), (ax, ay) = self.centre, self.amplitude
        s, c, zero = np.sin(w * t), np.cos(w * t), np.zeros_like(t)
        xd = np.column_stack([cx + ax * s, cy + ay * c, zero + self.theta])
        xd_dot = np.column_stack([ax * w * c, -ay * w * s, zero])
        xd_ddot = np.column_stack([-ax * w * w * s, -ay * w * w * c, zero])
        return xd, xd_dot, xd_ddot


def reference_parameters(task: Circle) -> dict[str, float]:
    """CircleReference parameters that reproduce the bench's task (eq. (45))."""
    if not isinstance(task, Circle):
        raise TypeError(f"CircleReference carries the circle task only, not {type(task).__name__}")
    return {"centre.x": task.centre[0], "centre.y": task.centre[1], "amplitude.x": task.amplitude[0],
            "amplitude.y": task.amplitude[1], "period": task.period, "heading": task.theta,
            "shape": SHAPES["circle"]}


@dataclass(frozen=True)
class Scenario:
    """One co-simulation: task, initial object pose, controller variant and parameter overrides."""

    name: str
    task: Task = field(default_factory=Circle)
    x0: tuple[float, float, float] = (0.55, 0.2, 0.2)
    v0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mode: str = "gann"
    controller_params: dict[str, float] = field(default_factory=dict)
    plant_params: dict[str, float] = field(default_factory=dict)
    duration: float = 20.0
    step: float = 1e-3
    coupling: str = "gauss-seidel"
    """Master algorithm: "gauss-seidel" (controller first, no delay) or "jacobi" (one step of delay)."""
    pose_sensor: PoseSensor | None = None
    """Noise, latency and sample rate of the controller's measured pose inputs (bench.sensor); None: exact."""

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode {self.mode!r} is not one of {', '.join(MODES)}")
        if self.coupling not in COUPLINGS:
            raise ValueError(f"coupling {self.coupling!r} is not one of {', '.join(COUPLINGS)}")

    def plant_parameters(self) -> dict[str, float]:
        (x, y, theta), (vx, vy, omega) = self.x0, self.v0
        initial = {"object.x0": x, "object.y0": y, "object.theta0": theta}
        initial.update({"object.vx0": vx, "object.vy0": vy, "object.omega0": omega})
        return {**initial, **self.plant_params}

    def controller_parameters(self) -> dict[str, float]:
        return {"mode": MODES[self.mode], **self.controller_params}


def circle(mode: str = "gann", duration: float = 20.0, step: float = 1e-3, profile: int | None = None) -> Scenario:
    """The paper's circle task with the paper's parameters (the FMUs' defaults); `profile` 1 runs the
    paper's law exactly, 0 the sampled-data law (docs/robustness.md), None the controller's default (0)."""
    params = {} if profile is None else {"profile": profile}
    return Scenario(name=f"circle_{mode}", mode=mode, duration=duration, step=step, controller_params=params)


def global_stability(duration: float = 10.0, step: float = 1e-3) -> Scenario:
    """The circle task entered from a moving state outside the NN domain, error inside the funnel.

    The object starts at the paper's pose moving at 0.8 m/s along x, the arms with it
    (plant parameters object.vx0 ...): the w1 joints start beyond the switching's
    d2 = 2.25 rad/s, so M_i(0) = 0, while the error (-0.1, 0.08, 0.2) is inside the funnel
    (0.2, 0.2, 0.4).
    """
    return Scenario(name="global", v0=(0.8, 0.0, 0.0), duration=duration, step=step)
