"""PNG figures mirroring the paper's Figs. 6-9, and the global-stability and step-study plots."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from itertools import count
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .analysis import (
    LAST,
    SIDES,
    controller_bounds,
    funnel,
    funnel_ratio,
    last,
    true_error,
    vector,
    weight_change,
    weight_norms,
)
from .recording import Result

COLOURS = {"gann": "tab:blue", "u1": "tab:orange", "u2": "tab:green"}
JOINT_COLOURS = ("tab:blue", "tab:orange", "tab:green")
JOINTS = ("s0", "e1", "w1")
"""Joint names of each planar Baxter arm (docs/model.md §2), in the order of the FMU vectors [1..3]."""
AXIS_NAMES = ("x", "y", "θ")
AXIS_LABELS = ("x (m)", "y (m)", "θ (rad)")
ERROR_NAMES = tuple(f"e_{a}" for a in AXIS_NAMES)
ERROR_LABELS = ("e_x (m)", "e_y (m)", "e_θ (rad)")
BOUND = dict(color="tab:red", ls="--", lw=1.0)
CONTROLLER_E = dict(color="k", ls=(0, (5, 2, 1, 2)), lw=0.9)
"""Style of the controller's own e (its rigid-grasp estimate x̂ − x_d), against the true e drawn solid."""
LEGEND_RIGHT = dict(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _time_axes(fig: plt.Figure) -> None:
    """Label every x axis that has no label yet as time: each panel shows its units."""
    for ax in fig.axes:
        if not ax.get_xlabel():
            ax.set_xlabel("t (s)")


def _letters() -> Iterator[str]:
    """Panel letters (a), (b), ... in reading order, one per call of next()."""
    return (f"({chr(ord('a') + i)})" for i in count())


def fig6_tracking(results: Mapping[str, Result], path: Path) -> Path:
    """Object pose (plant, true) x, y, θ of every mode against x_d, and the path in the plane."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), constrained_layout=True)
    ref = next(iter(results.values()))
    xd = ref.stack("reference.xd[{}]")
    for k, ax in enumerate(axes.flat[:3]):
        for mode, r in results.items():
            pose = np.column_stack([r["plant.object.x"], r["plant.object.y"], r["plant.object.theta"]])
            ax.plot(r.time, pose[:, k], color=COLOURS.get(mode), lw=1.0, label=mode)
        ax.plot(ref.time, xd[:, k], "k--", lw=1.0, label="x_d", zorder=5)
        ax.set(xlabel="t (s)", ylabel=AXIS_LABELS[k],
               title=f"({'abc'[k]}) object {AXIS_NAMES[k]} (plant) against x_d")
        ax.grid(alpha=0.3)
    axes[1, 0].legend(loc="upper right", fontsize=9)
    ax = axes[1, 1]
    for mode, r in results.items():
        ax.plot(r["plant.object.x"], r["plant.object.y"], color=COLOURS.get(mode), lw=1.0, label=mode)
    ax.plot(xd[:, 0], xd[:, 1], "k--", lw=1.0, label="x_d", zorder=5)
    x0, y0 = ref["plant.object.x"][0], ref["plant.object.y"][0]
    ax.plot(x0, y0, "ko", label=f"start ({x0:.2f}, {y0:.2f})")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="(d) object path in the plane", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(**LEGEND_RIGHT)
    return _save(fig, path)


def _error_panel(ax: plt.Axes, r: Result, k: int, sel: np.ndarray) -> float:
    """True e (solid), the controller's e (dash-dot, black) and the funnel (9) on axis k over the samples
    `sel`; the controller's bounds too where they differ from (9) (funnel.relaxation). Returns the largest
    magnitude drawn."""
    lower, upper = funnel(r)
    c_lower, c_upper = controller_bounds(r)
    t, e, e_c = r.time[sel], true_error(r)[sel, k], r[f"controller.e[{k + 1}]"][sel]
    ax.plot(t, e, color=COLOURS.get(r.mode), lw=1.3, label="true e (plant pose − x_d)")
    ax.plot(t, e_c, **CONTROLLER_E, label="controller's e (its output e, what it believes)")
    ax.plot(t, upper[sel, k], **BOUND, label="funnel (9)")
    ax.plot(t, lower[sel, k], **BOUND)
    if max(np.abs(c_lower - lower)[sel, k].max(), np.abs(c_upper - upper)[sel, k].max()) > 1e-12:
        ax.fill_between(t, lower[sel, k], c_lower[sel, k], color="tab:red", alpha=0.25, lw=0,
                        label="funnel widened while saturated\n(controller's bounds, funnel.relaxation)")
        ax.fill_between(t, upper[sel, k], c_upper[sel, k], color="tab:red", alpha=0.25, lw=0)
    ax.axhline(0.0, color="k", lw=0.4)
    ax.grid(alpha=0.3)
    return float(max(np.abs(e).max(), np.abs(e_c).max(), upper[sel, k].max(), -lower[sel, k].min()))


def _exit_marker(ax: plt.Axes, r: Result, k: int, sel: np.ndarray) -> None:
    """A vertical line and a label where the true error first leaves the funnel (9) within `sel`."""
    out = (funnel_ratio(true_error(r), *funnel(r))[:, k] >= 1.0) & sel
    if out.any():
        t_exit = r.time[np.argmax(out)]
        ax.axvline(t_exit, color="tab:red", lw=0.8, alpha=0.6)
        ax.annotate(f"leaves the funnel at {t_exit:.2f} s", (t_exit, 0.0), xytext=(4, 4), textcoords="offset points",
                    fontsize=8, color="tab:red")


def _error_grid(rows: int, n: int, height: float) -> tuple[plt.Figure, np.ndarray, dict[tuple[int, int], str]]:
    """A rows × n grid of error panels and their letters in reading order."""
    fig, axes = plt.subplots(rows, n, figsize=(4.8 * n + 0.5, height), constrained_layout=True, squeeze=False)
    letters = _letters()
    return fig, axes, {(row, j): next(letters) for row in range(rows) for j in range(n)}


def _scaled_error_panel(ax: plt.Axes, r: Result, k: int, sel: np.ndarray, title: str) -> None:
    """An error panel over `sel` whose scale is set by what it draws (the steady funnel, not ρ0)."""
    reach = _error_panel(ax, r, k, sel)
    ax.set(ylabel=ERROR_LABELS[k], ylim=(-1.15 * reach, 1.15 * reach), xlim=(r.time[sel][0], r.time[sel][-1]),
           title=title)


def _within(r: Result, t: float) -> float:
    """`t`, or half of a run that does not reach it (short runs keep both panels non-empty)."""
    return t if t < r.time[-1] else 0.5 * float(r.time[-1])


def fig7_errors(results: Mapping[str, Result], path: Path, zoom_from: float = 2.0) -> Path:
    """Tracking errors in the funnel, one column per mode: per axis a row for the whole run and a row from
    `zoom_from` on, scaled to the steady funnel, so that ρ∞ and an exit from the funnel are visible."""
    fig, axes, panels = _error_grid(6, len(results), 15)
    for j, (mode, r) in enumerate(results.items()):
        for k in range(3):
            whole, zoom = axes[2 * k, j], axes[2 * k + 1, j]
            _error_panel(whole, r, k, r.time >= 0.0)
            whole.set(ylabel=ERROR_LABELS[k], title=f"{panels[2 * k, j]} {mode}: {ERROR_NAMES[k]}, whole run")
            start = _within(r, zoom_from)
            sel = r.time >= start
            _scaled_error_panel(zoom, r, k, sel,
                                f"{panels[2 * k + 1, j]} {mode}: {ERROR_NAMES[k]}, t ≥ {start:g} s (zoom)")
            _exit_marker(zoom, r, k, sel)
        axes[0, j].legend(loc="upper right", fontsize=7)
    _time_axes(fig)
    fig.suptitle("Object tracking error against the prescribed funnel (9); true e from the plant's object pose")
    return _save(fig, path)


def fig7_errors_steady(results: Mapping[str, Result], path: Path, seconds: float = LAST) -> Path:
    """The last `seconds` of every run: true e, the controller's e and the funnel at the scale of ρ∞."""
    fig, axes, panels = _error_grid(3, len(results), 9)
    for j, (mode, r) in enumerate(results.items()):
        for k in range(3):
            _scaled_error_panel(axes[k, j], r, k, last(r, seconds),
                                f"{panels[k, j]} {mode}: {ERROR_NAMES[k]}, last {seconds:g} s")
        axes[0, j].legend(loc="best", fontsize=7)
    _time_axes(fig)
    fig.suptitle(f"Steady state: tracking error over the last {seconds:g} s, true e against the controller's e")
    return _save(fig, path)


def _fig8_row(ax: plt.Axes, r: Result, row: int, sel: np.ndarray) -> None:
    """Row `row` of Fig. 8 for the samples `sel`: torques of the left (0) or right (1) arm, the internal
    forces f_1,x, f_1,y (2) or the moment m_1,z (3) of the plant against f_d1."""
    t = r.time[sel]
    if row < 2:
        for k in range(3):
            ax.plot(t, r[f"plant.{SIDES[row]}.tau_applied[{k + 1}]"][sel], color=JOINT_COLOURS[k], lw=0.8,
                    label=f"τ {JOINTS[k]}")
        return
    fd = vector(r, "controller.left.fd[{}]")
    for k in ((0, 1) if row == 2 else (2,)):
        name, unit = ("f_1,x", "N") if k == 0 else ("f_1,y", "N") if k == 1 else ("m_1,z", "N·m")
        ax.plot(t, r[f"plant.left.f[{k + 1}]"][sel], color=JOINT_COLOURS[k], lw=0.8, label=f"{name} (plant)")
        ax.axhline(fd[k], color=JOINT_COLOURS[k], ls="--", lw=1.2,
                   label=f"{name.replace('_1', '_d1')} = {fd[k]:g} {unit}")


def fig8_torques_forces(results: Mapping[str, Result], path: Path, modes: Sequence[str] = ("gann", "u1"),
                        split: float = 1.0) -> Path:
    """Per mode: applied joint torques of both arms and the internal force f_1 measured in the plant's grasp
    against the desired f_d1. Each mode has a narrow panel for the transient t < `split` and a wide one after
    it, each at its own scale; the wide panels of a row share theirs across the modes."""
    modes = [m for m in modes if m in results]
    n = len(modes)
    split = _within(results[modes[0]], split)
    fig, axes = plt.subplots(4, 2 * n, figsize=(8.0 * n + 1.5, 12), constrained_layout=True, squeeze=False,
                             gridspec_kw={"width_ratios": [1, 3] * n})
    rows = (("left arm, applied joint torques", "τ (N·m)"), ("right arm, applied joint torques", "τ (N·m)"),
            ("internal force f_1 against f_d1: forces", "force (N)"),
            ("internal force f_1 against f_d1: moment about z", "moment (N·m)"))
    letters = _letters()
    for row, (what, unit) in enumerate(rows):
        for j, mode in enumerate(modes):
            r = results[mode]
            early, later = axes[row, 2 * j], axes[row, 2 * j + 1]
            _fig8_row(early, r, row, r.time <= split)
            _fig8_row(later, r, row, r.time >= split)
            early.set(ylabel=unit, xlim=(0.0, split), title=f"{next(letters)} {mode}, t ≤ {split:g} s")
            later.set(ylabel=unit, xlim=(split, r.time[-1]), title=f"{next(letters)} {mode}: {what}, t ≥ {split:g} s")
            if j:
                later.sharey(axes[row, 1])
        for ax in axes[row, 1::2]:
            ax.autoscale(axis="y")
    _time_axes(fig)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[:, -1]:
        ax.legend(**LEGEND_RIGHT)
    return _save(fig, path)


def fig8_internal_force(runs: Mapping[str, Result], path: Path, zoom_from: float = 15.0) -> Path:
    """Internal force f_1 of the plant against f_d1 for each controller variant (docs/internal_force.md);
    right column from `zoom_from`."""
    labels = ("f_1,x (N)", "f_1,y (N)", "m_1,z (N·m)")
    colours = ("tab:orange", "tab:blue", "tab:green", "tab:purple")
    fig, axes = plt.subplots(3, 2, figsize=(15, 9.5), constrained_layout=True, gridspec_kw={"width_ratios": [1, 2]})
    letters = _letters()
    for k in range(3):
        for col in range(2):
            for (name, r), colour in zip(runs.items(), colours):
                sel = r.time >= (zoom_from if col else 0.0)
                axes[k, col].plot(r.time[sel], r[f"plant.left.f[{k + 1}]"][sel], color=colour, lw=0.8, label=name)
            fd = next(iter(runs.values())).parameters[f"controller.left.fd[{k + 1}]"]
            axes[k, col].axhline(fd, color="k", ls="--", lw=1.0, label="f_d1")
            axes[k, col].set(ylabel=labels[k], title=f"{next(letters)} internal force f_1 against f_d1"
                             + (f", t ≥ {zoom_from:g} s" if col else ""))
    _time_axes(fig)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[:, 1]:
        ax.legend(**LEGEND_RIGHT)
    return _save(fig, path)


def fig9_joints_weights(results: Mapping[str, Result], path: Path, mode: str = "gann", window: float = LAST) -> Path:
    """Joint angles q_ij, the NN weight norms ‖Ŵ_ij‖ and their relative change over the previous `window` s,
    which shows whether (and how far) the weights have settled."""
    r = results[mode]
    window = _within(r, window)
    w = weight_norms(r)
    change = weight_change(r, window)
    fig, axes = plt.subplots(3, 1, figsize=(11, 11), constrained_layout=True)
    for i, (side, ls) in enumerate(zip(SIDES, ("-", "--"))):
        for k in range(3):
            c = 3 * i + k
            axes[0].plot(r.time, r[f"plant.{side}.q[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                         label=f"q {side} {JOINTS[k]}")
            axes[1].plot(r.time, w[:, c], color=JOINT_COLOURS[k], ls=ls, lw=1.0, label=f"‖Ŵ‖ {side} {JOINTS[k]}")
            axes[2].semilogy(r.time, np.abs(change[:, c]), color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                             label=f"{side} {JOINTS[k]}: {change[-1, c]:+.2%} at the end")
    axes[0].set(ylabel="joint angle (rad)", title=f"(a) {mode}: joint angles q of both arms")
    axes[1].set(ylabel="‖Ŵ‖ (N·m)", title=f"(b) {mode}: NN weight norms ‖Ŵ_ij‖ (column j of Ŵ_i, eq. (34))")
    leak = min(r.parameters[f"controller.{side}.Theta"] * r.parameters[f"controller.{side}.gamma"] for side in SIDES)
    low, high, run_length = np.nanmin(change[-1]), np.nanmax(change[-1]), r.time[-1] - r.time[0]
    axes[2].text(0.01, 0.97, f"over the last {window:g} s ‖Ŵ‖ changed\nby {low:+.1%} … {high:+.1%}; "
                 f"the leakage\nof (34) acts with time constant\n1/(Θγ) = {1 / leak:g} s: a {run_length:g} s run\n"
                 "shows the approach; `./run soak`\nchecks the settling over an hour",
                 transform=axes[2].transAxes, fontsize=8, va="top", ha="left",
                 bbox=dict(boxstyle="round", facecolor="white", alpha=0.85, edgecolor="0.7"))
    _time_axes(fig)
    axes[2].set_xlim(axes[0].get_xlim())
    axes[2].set(ylabel="|Δ‖Ŵ‖| / ‖Ŵ‖ (-)",
                title=f"(c) {mode}: relative change of ‖Ŵ_ij‖ over the previous {window:g} s")
    for ax in axes:
        ax.legend(**LEGEND_RIGHT)
        ax.grid(alpha=0.3)
    return _save(fig, path)


def global_figure(r: Result, path: Path) -> Path:
    """Switching weights, joint velocities against the NN domain, true and estimated error in the funnel."""
    v_max, d2 = r.parameters["controller.nn.v_max"], r.parameters["controller.switch.d2_scale"]
    fig, axes = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
    ax = axes[0, 0]
    for side, ls in zip(SIDES, ("-", "--")):
        ax.plot(r.time, r[f"controller.{side}.switch_weight"], ls=ls, label=f"M_{side}")
    ax.fill_between(r.time, 0, 1, where=r["controller.left.outside_nn_domain"], color="0.5", alpha=0.2,
                    label="left outside NN domain")
    ax.set(xlabel="t (s)", ylabel="M_i (-)", title="(a) switching weight M_i of (31)", ylim=(-0.05, 1.05), xlim=(0, 2))
    ax.legend(loc="lower right", fontsize=8)
    ax = axes[0, 1]
    for side, ls in zip(SIDES, ("-", "--")):
        for k in range(3):
            ax.plot(r.time, r[f"plant.{side}.qd[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                    label=f"q̇ {side} {JOINTS[k]}")
    for y, style, label in ((v_max, ":", "NN range (d1)"), (d2 * v_max, "-.", "M = 0 beyond (d2)")):
        ax.axhline(y, color="k", lw=0.8, ls=style, label=label)
        ax.axhline(-y, color="k", lw=0.8, ls=style)
    ax.set(xlabel="t (s)", ylabel="q̇ (rad/s)", title="(b) joint velocities", xlim=(0, 2))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    lower, upper = funnel(r)
    e = true_error(r)
    ax = axes[1, 0]
    ratio = funnel_ratio(e, lower, upper)
    for k in range(3):
        ax.plot(r.time, ratio[:, k], color=JOINT_COLOURS[k], lw=1.0, label=f"ξ_{AXIS_NAMES[k]}")
    ax.axhline(1.0, **BOUND, label="funnel edge")
    ax.set(xlabel="t (s)", ylabel="|e| / bound (-)", title="(c) true error relative to the funnel", ylim=(0, 1.1))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax = axes[1, 1]
    ax.plot(r.time, e[:, 0], color=JOINT_COLOURS[0], lw=1.3, label="true e_x (plant pose − x_d)")
    ax.plot(r.time, r["controller.e[1]"], **CONTROLLER_E, label="controller's e_x (its output e)")
    ax.plot(r.time, upper[:, 0], **BOUND, label="funnel (9)")
    ax.plot(r.time, lower[:, 0], **BOUND)
    ax.set(xlabel="t (s)", ylabel="e_x (m)", title="(d) x error: true pose vs the controller's estimate",
           ylim=(-3 * upper[-1, 0], 3 * upper[-1, 0]))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    return _save(fig, path)
