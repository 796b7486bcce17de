"""Pure-Python stand-ins with the slave interface of `bench.slave.BaseSlave`, for testing the master alone.

FakePlant: every joint a unit inertia, qd += tau h, q += qd h (semi-implicit Euler);
`clock` outputs the plant's time. FakeController: tau = -kp (q - q_ref) - kd qd with
q_ref = xd[k]; `sample_time` outputs the t of its last doStep, `e[k]` = left.q[k] - xd[k].
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from bench.slave import InputPort
from bench.variables import TYPES, Variable, Variables

ARM = [f"{side}.{s}[{k}]" for side in ("left", "right") for s in ("q", "qd") for k in (1, 2, 3)]
TAU = [f"{side}.tau[{k}]" for side in ("left", "right") for k in (1, 2, 3)]
REF = [f"{b}[{k}]" for b in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3)]


class FakeSlave:
    """Values live in `self.v[name]`; subclasses define `_init` and `_step`."""

    def __init__(self, name: str, spec: list[tuple[str, str, str, str | None]]):
        self.name = name
        self.vars = Variables(name, (Variable(n, i, t, c, s) for i, (n, t, c, s) in enumerate(spec)))
        self.outputs = {t: self.vars.names("output", t) for t in TYPES}
        self.v = {n: float(s or 0.0) for n, _, _, s in spec}
        self.messages, self.warnings, self.call_time, self.step_time = [], 0, 0.0, 0.0
        self.calls: list[str] = []
        self.stop_time = None

    def setup_experiment(self, start: float, stop: float | None) -> None:
        self.calls.append("setup")
        self.t, self.stop_time = start, stop

    def enter_initialization_mode(self) -> None:
        self.calls.append("enter")

    def exit_initialization_mode(self) -> None:
        self.calls.append("exit")
        self._init()

    def terminate(self) -> None:
        self.calls.append("terminate")

    def set_parameters(self, values: Mapping[str, float]) -> None:
        for var, value in zip(self.vars.resolve(list(values), ("parameter", "input")), values.values()):
            self.v[var.name] = float(value)

    def input_port(self, names) -> InputPort:
        return InputPort(self, names)

    def set_real(self, vrs, n: int, values) -> None:
        names = list(self.vars.by_name)
        for vr, value in zip(vrs[:n], values[:n]):
            self.v[names[vr]] = value

    def read(self, rows) -> None:
        for t, row in rows.items():
            row[:] = [self.v[n] for n in self.outputs[t]]

    def do_step(self, t: float, h: float) -> None:
        assert abs(t - self.t) < 1e-12, f"{self.name}: doStep at {t}, expected {self.t}"
        assert self.stop_time is None or t + h <= self.stop_time + 1e-12
        self._step(t, h)
        self.t = t + h


class FakePlant(FakeSlave):
    def __init__(self):
        spec = [(n, "Real", "input", "0") for n in TAU]
        spec += [(n, "Real", "output", None) for n in ARM + ["object.x", "object.y", "object.theta", "clock"]]
        spec += [(f"object.{p}0", "Real", "parameter", s) for p, s in (("x", "0.55"), ("y", "0.2"), ("theta", "0.2"))]
        spec += [(f"object.{p}0", "Real", "parameter", "0") for p in ("vx", "vy", "omega")]
        super().__init__("plant", spec)

    def _init(self) -> None:
        for side, sign in (("left", 1.0), ("right", -1.0)):
            for k in (1, 2, 3):
                self.v[f"{side}.q[{k}]"] = sign * 0.1 * k
        self._outputs()

    def _outputs(self) -> None:
        self.v["object.x"] = self.v["object.x0"] + self.v["left.q[1]"]
        self.v["object.y"] = self.v["object.y0"] + self.v["left.q[2]"]
        self.v["object.theta"] = self.v["object.theta0"] + self.v["left.q[3]"]
        self.v["clock"] = self.t

    def _step(self, t: float, h: float) -> None:
        for side in ("left", "right"):
            for k in (1, 2, 3):
                self.v[f"{side}.qd[{k}]"] += self.v[f"{side}.tau[{k}]"] * h
                self.v[f"{side}.q[{k}]"] += self.v[f"{side}.qd[{k}]"] * h
        self.t = t + h
        self._outputs()


class FakeController(FakeSlave):
    def __init__(self):
        spec = [(n, "Real", "input", "0") for n in ARM + REF]
        spec += [(n, "Real", "output", None) for n in TAU + ["e[1]", "e[2]", "e[3]", "sample_time"]]
        spec += [("outside_funnel", "Boolean", "output", None), ("mode", "Integer", "parameter", "0")]
        spec += [("kp", "Real", "parameter", "40"), ("kd", "Real", "parameter", "12")]
        super().__init__("controller", spec)

    def _init(self) -> None:
        self._step(self.t, 0.0)

    def _step(self, t: float, h: float) -> None:
        kp, kd = self.v["kp"], self.v["kd"]
        for side in ("left", "right"):
            for k in (1, 2, 3):
                err = self.v[f"{side}.q[{k}]"] - self.v[f"xd[{k}]"]
                self.v[f"{side}.tau[{k}]"] = -kp * err - kd * self.v[f"{side}.qd[{k}]"]
        for k in (1, 2, 3):
            self.v[f"e[{k}]"] = self.v[f"left.q[{k}]"] - self.v[f"xd[{k}]"]
        self.v["outside_funnel"] = float(any(abs(self.v[f"e[{k}]"]) > 0.05 for k in (1, 2, 3)))
        self.v["sample_time"] = t


def closed_loop(time: np.ndarray, xd: np.ndarray, kp: float = 40.0, kd: float = 12.0,
                jacobi: bool = False) -> np.ndarray:
    """The fakes' closed loop written out directly: left.q[1..3] at every time of `time`. Gauss-Seidel:
    the plant integrates the torque sampled at t_k; `jacobi`: the one of t_{k-1} (at t_0: the
    controller's initial output, the same formula at t_0)."""
    h = time[1] - time[0]
    q, qd = np.array([0.1, 0.2, 0.3]), np.zeros(3)
    previous = -kp * (q - xd[0]) - kd * qd
    out = np.empty((len(time), 3))
    for k in range(len(time)):
        out[k] = q
        tau = -kp * (q - xd[k]) - kd * qd
        qd = qd + (previous if jacobi else tau) * h
        q = q + qd * h
        previous = tau
    return out
