"""Metrics of recorded runs, measured on the TRUE object pose from the plant."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .recording import Result

AXES = ("x", "y", "theta")
SIDES = ("left", "right")
LAST = 5.0
"""Length (s) of the steady-state window at the end of a run."""


def vector(r: Result, fmt: str) -> np.ndarray:
    """Parameter vector `fmt.format(k)`, k = 1..3, e.g. vector(r, 'controller.rho0[{}]')."""
    return np.array([r.parameters[fmt.format(k)] for k in (1, 2, 3)])


def funnel(r: Result) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bound (n, 3) of eq. (9) recomputed from the controller parameters."""
    rho0, rho_inf, a = (vector(r, f"controller.{p}[{{}}]") for p in ("rho0", "rho_inf", "a"))
    phi = (rho0 - rho_inf) * np.exp(-np.outer(r.time, a)) + rho_inf
    return -vector(r, "controller.beta1[{}]") * phi, vector(r, "controller.beta2[{}]") * phi


def controller_bounds(r: Result) -> tuple[np.ndarray, np.ndarray]:
    """The bounds the controller reported, (n, 3) each."""
    return r.stack("controller.bound_lower[{}]"), r.stack("controller.bound_upper[{}]")


def true_error(r: Result) -> np.ndarray:
    """Plant object pose minus x_d, (n, 3); the heading difference wrapped to (-pi, pi]."""
    e = np.column_stack([r["plant.object.x"], r["plant.object.y"], r["plant.object.theta"]]) - r.stack(
        "reference.xd[{}]"
    )
    e[:, 2] = -np.remainder(-e[:, 2] + np.pi, 2 * np.pi) + np.pi
    return e


def funnel_ratio(e: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """xi of eq. (10)-(11): e / upper for e >= 0, e / lower otherwise; < 1 inside the funnel."""
    return np.where(e >= 0, e / upper, e / lower)


def internal_force_error(r: Result) -> np.ndarray:
    """Plant f_1 (left.f) minus the desired f_d1 (controller left.fd), (n, 3)."""
    return r.stack("plant.left.f[{}]") - vector(r, "controller.left.fd[{}]")


def weight_norms(r: Result) -> np.ndarray:
    """‖Ŵ_ij‖ (N·m), (n, 6): left s0, e1, w1, then right."""
    return np.column_stack([r.stack(f"controller.{side}.weight_norm[{{}}]") for side in SIDES])


def weight_change(r: Result, window: float = LAST) -> np.ndarray:
    """(‖Ŵ‖(t) − ‖Ŵ‖(t − window)) / ‖Ŵ‖(t), (n, 6); nan for t < window and where ‖Ŵ‖(t) = 0."""
    w = weight_norms(r)
    before = np.searchsorted(r.time, r.time - window - 1e-9)
    change = np.full_like(w, np.nan)
    valid = r.time >= r.time[0] + window - 1e-9
    diff = w[valid] - w[before[valid]]
    change[valid] = np.divide(diff, w[valid], out=np.full_like(diff, np.nan), where=w[valid] > 0)
    return change


def last(r: Result, seconds: float = LAST) -> np.ndarray:
    """Mask of the samples in the last `seconds` of the run."""
    return r.time >= r.time[-1] - seconds - 1e-9


def rms(x: np.ndarray, axis: int = 0) -> np.ndarray:
    return np.sqrt(np.mean(np.square(x), axis=axis))


ROUGHNESS_AFTER = 2.0
"""Start (s) of the torque-roughness measurement: after the funnel's transient."""
ROUGHNESS_WINDOW = 0.05
"""Window (s) of the torque-roughness measurement."""
START_TRANSIENT = (0.2, 1.2)
"""The start transient (s), where the arms (re-)enter the NN domain: the window of the start roughness
(docs/internal_force.md §2; testkit::metrics::START_TRANSIENT)."""


def torque_roughness(r: Result, after: float = ROUGHNESS_AFTER, window: float = ROUGHNESS_WINDOW) -> float:
    """Torque roughness, N.m/s^2: the largest, over the six joints and over windows of `window` s from
    `after` on, of the RMS of the commanded torque's second difference divided by h^2. For a smooth
    torque it estimates max |tau''| whatever the step; chatter and bursts make it grow as 1/h^2.
    nan for a run shorter than one window."""
    late = r.time >= after
    tau = np.column_stack([r.stack(f"controller.{s}.tau[{{}}]") for s in SIDES])[late]
    if len(tau) < 3:
        return float("nan")
    h = float(np.median(np.diff(r.time[late])))
    d2 = np.diff(tau, 2, axis=0) / h**2
    n = max(1, round(window / h))
    blocks = len(d2) // n
    if blocks == 0:
        return float("nan")
    per_window = np.sqrt(np.mean(np.square(d2[: blocks * n].reshape(blocks, n, -1)), axis=1))
    return float(per_window.max())


@dataclass
class Summary:
    """Per-run metrics. Arrays are per axis (x, y, theta), per joint (left 1-3, right 1-3) or per arm (left, right)."""

    mode: str
    max_ratio: np.ndarray  # max over the run of |e| / bound (true pose, recomputed funnel)
    first_exit: np.ndarray  # first time (s) the true error left the funnel, nan if never
    max_ratio_controller: np.ndarray  # max of |e| / bound with the controller's own e
    last_rms: np.ndarray  # RMS |e| over the last LAST s (m, m, rad)
    last_max: np.ndarray  # max |e| over the last LAST s
    rho_inf: np.ndarray
    force_mean: np.ndarray  # internal force error over the last LAST s (N, N, N.m)
    force_rms: np.ndarray
    tau_max: np.ndarray  # max |applied torque| per joint (N.m)
    roughness: float  # torque_roughness (N.m/s^2)
    saturated: np.ndarray  # fraction of time the controller saturated, per arm
    weight_final: np.ndarray  # ||W_ij|| at the end, per joint
    weight_last_growth: np.ndarray  # ||W_ij||(end) / ||W_ij||(end - LAST), per joint
    outside_nn: np.ndarray  # fraction of time outside the NN domain, per arm
    switch_min: np.ndarray  # min switching weight M_i, per arm
    funnel_mismatch: float  # max |controller bound - recomputed (9)|
    estimate_error: np.ndarray  # max |controller e - true e| per axis
    wall_time: float
    real_time_factor: float


def summarize(r: Result, window: float = LAST) -> Summary:
    lower, upper = funnel(r)
    c_lower, c_upper = controller_bounds(r)
    e = true_error(r)
    ratio = funnel_ratio(e, lower, upper)
    end = last(r, window)
    f = internal_force_error(r)
    w = weight_norms(r)
    w_start = w[np.argmax(end)]
    return Summary(
        mode=r.mode,
        max_ratio=ratio.max(axis=0),
        first_exit=np.array([r.time[np.argmax(out)] if out.any() else np.nan for out in (ratio >= 1.0).T]),
        max_ratio_controller=funnel_ratio(r.stack("controller.e[{}]"), c_lower, c_upper).max(axis=0),
        last_rms=rms(e[end]),
        last_max=np.abs(e[end]).max(axis=0),
        rho_inf=vector(r, "controller.rho_inf[{}]"),
        force_mean=f[end].mean(axis=0),
        force_rms=rms(f[end]),
        tau_max=np.abs(np.column_stack([r.stack(f"plant.{s}.tau_applied[{{}}]") for s in SIDES])).max(axis=0),
        roughness=torque_roughness(r),
        saturated=np.array([r[f"controller.{s}.saturated"].mean() for s in SIDES]),
        weight_final=w[-1],
        weight_last_growth=np.divide(w[-1], w_start, out=np.full(6, np.nan), where=w_start > 0),
        outside_nn=np.array([r[f"controller.{s}.outside_nn_domain"].mean() for s in SIDES]),
        switch_min=np.array([r[f"controller.{s}.switch_weight"].min() for s in SIDES]),
        funnel_mismatch=float(max(np.abs(c_lower - lower).max(), np.abs(c_upper - upper).max())),
        estimate_error=np.abs(r.stack("controller.e[{}]") - e).max(axis=0),
        wall_time=r.wall_time,
        real_time_factor=r.real_time_factor,
    )


def markdown(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    cells = [[str(c) for c in row] for row in rows]
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in cells])


def tracking_table(summaries: Sequence[Summary]) -> tuple[list[str], list[list[object]]]:
    """Per mode and axis: funnel ratio over the run, steady-state error."""
    headers = ["mode", "axis", "max abs(e)/bound", "first exit (s)", "RMS abs(e) last 5 s", "max abs(e) last 5 s",
               "rho_inf", "max abs(e_ctrl - e_true)"]
    rows = []
    for s in summaries:
        for k, axis in enumerate(AXES):
            rows.append([s.mode, axis, f"{s.max_ratio[k]:.3f}", "-" if np.isnan(s.first_exit[k]) else f"{s.first_exit[k]:.3f}",
                         f"{s.last_rms[k]:.2e}", f"{s.last_max[k]:.2e}", f"{s.rho_inf[k]:g}", f"{s.estimate_error[k]:.1e}"])
    return headers, rows


def run_table(summaries: Sequence[Summary]) -> tuple[list[str], list[list[object]]]:
    """Per mode: internal force, torques, weights, NN domain, timing."""
    def vec(v: np.ndarray, fmt: str) -> str:
        return " / ".join(format(x, fmt) for x in v)

    headers = ["mode", "f err mean last 5 s (x/y/m)", "f err RMS last 5 s", "max abs(tau) L1/L2/L3/R1/R2/R3",
               "torque roughness (N.m/s^2)",
               "final abs(W) L1/L2/L3/R1/R2/R3", "outside NN L/R", "min switch L/R", "saturated L/R",
               "funnel mismatch", "wall (s)", "RTF"]
    rows = [[s.mode, vec(s.force_mean, ".3f"), vec(s.force_rms, ".3f"), vec(s.tau_max, ".1f"), f"{s.roughness:.0f}",
             vec(s.weight_final, ".3g"), vec(s.outside_nn, ".3f"), vec(s.switch_min, ".2f"), vec(s.saturated, ".3f"),
             f"{s.funnel_mismatch:.1e}", f"{s.wall_time:.2f}", f"{s.real_time_factor:.1f}"] for s in summaries]
    return headers, rows


def write_csv(path: Path, headers: Sequence[str], rows: Sequence[Sequence[object]]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(headers)
        w.writerows(rows)


def write_summary_csv(path: Path, summaries: Sequence[Summary]) -> None:
    """Long format, full precision: mode, quantity, index, value."""
    rows = []
    for s in summaries:
        for name, value in asdict(s).items():
            if name == "mode":
                continue
            for i, v in enumerate(np.atleast_1d(value), start=1):
                rows.append([s.mode, name, i, repr(float(v))])
    write_csv(path, ["mode", "quantity", "index", "value"], rows)


MAIN_SIGNALS = (
    [f"reference.xd[{k}]" for k in (1, 2, 3)]
    + ["plant.object.x", "plant.object.y", "plant.object.theta"]
    + [f"controller.{b}[{k}]" for b in ("e", "bound_lower", "bound_upper") for k in (1, 2, 3)]
    + [f"plant.{s}.{v}[{k}]" for v in ("q", "qd", "tau_applied", "f") for s in ("left", "right") for k in (1, 2, 3)]
    + [f"controller.{s}.weight_norm[{k}]" for s in ("left", "right") for k in (1, 2, 3)]
    + [f"controller.{s}.{v}" for v in ("switch_weight", "outside_nn_domain", "saturated") for s in ("left", "right")]
    + ["controller.outside_funnel"]
)


def write_signals_csv(path: Path, r: Result) -> None:
    """The main signals plus the true error (e_true[k]) at every communication point."""
    names = ["time", *MAIN_SIGNALS, "e_true[1]", "e_true[2]", "e_true[3]"]
    data = np.column_stack([r.time, *(r[n].astype(float) for n in MAIN_SIGNALS), true_error(r)])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.9g")


@dataclass
class GlobalMetrics:
    """Switching behaviour of a run, per arm (left, right)."""

    switch_initial: np.ndarray  # M_i at t = 0
    switch_min: np.ndarray
    back_in_domain: np.ndarray  # first time M_i = 1 (s): the robust term has brought Z_i back
    inside_after: np.ndarray  # fraction of the time after that with M_i = 1
    outside_nn: np.ndarray  # fraction of time outside the NN domain
    switch_final: np.ndarray
    max_ratio: np.ndarray  # max |e|/bound per axis (true pose)


def global_metrics(r: Result) -> GlobalMetrics:
    m = np.column_stack([r[f"controller.{s}.switch_weight"] for s in SIDES])
    back, inside = [], []
    for i in range(2):
        first = int(np.argmax(m[:, i] >= 1.0)) if np.any(m[:, i] >= 1.0) else len(r.time) - 1
        back.append(r.time[first])
        inside.append(float(np.mean(m[first:, i] >= 1.0)))
    return GlobalMetrics(
        switch_initial=m[0],
        switch_min=m.min(axis=0),
        back_in_domain=np.array(back),
        inside_after=np.array(inside),
        outside_nn=np.array([r[f"controller.{s}.outside_nn_domain"].mean() for s in SIDES]),
        switch_final=m[-1],
        max_ratio=funnel_ratio(true_error(r), *funnel(r)).max(axis=0),
    )
