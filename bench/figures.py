"""PNG figures mirroring the paper's Figs. 6-9, and the global-stability and step-study plots."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import AXES, SIDES, controller_bounds, internal_force_error, true_error  # noqa: E402
from .master import Result  # noqa: E402

COLOURS = {"gann": "tab:blue", "u1": "tab:orange", "u2": "tab:green"}
JOINT_COLOURS = ("tab:blue", "tab:orange", "tab:green")
AXIS_LABELS = ("x (m)", "y (m)", "θ (rad)")
ERROR_LABELS = ("e_x (m)", "e_y (m)", "e_θ (rad)")
BOUND = dict(color="tab:red", ls="--", lw=1.0)


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig6_tracking(results: Mapping[str, Result], path: Path) -> Path:
    """x, y, theta of the object against x_d, and the path in the plane."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), constrained_layout=True)
    ref = next(iter(results.values()))
    xd = ref.stack("reference.xd[{}]")
    for k, ax in enumerate(axes.flat[:3]):
        ax.plot(ref.time, xd[:, k], "k--", lw=1.2, label="x_d")
        for mode, r in results.items():
            pose = np.column_stack([r["plant.object.x"], r["plant.object.y"], r["plant.object.theta"]])
            ax.plot(r.time, pose[:, k], color=COLOURS.get(mode), lw=1.0, label=mode)
        ax.set(xlabel="t (s)", ylabel=AXIS_LABELS[k], title=f"({'abc'[k]}) {AXES[k]}")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right")
    ax = axes[1, 1]
    ax.plot(xd[:, 0], xd[:, 1], "k--", lw=1.2, label="x_d")
    for mode, r in results.items():
        ax.plot(r["plant.object.x"], r["plant.object.y"], color=COLOURS.get(mode), lw=1.0, label=mode)
    ax.plot(ref["plant.object.x"][0], ref["plant.object.y"][0], "ko", label="start")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="(d) task-space path", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    return _save(fig, path)


def _error_panel(ax: plt.Axes, r: Result, k: int, t_from: float = 0.0) -> None:
    sel = r.time >= t_from
    lower, upper = controller_bounds(r)
    ax.plot(r.time[sel], true_error(r)[sel, k], color=COLOURS.get(r.mode), lw=1.0, label="true e")
    ax.plot(r.time[sel], r[f"controller.e[{k + 1}]"][sel], color="0.4", lw=0.6, ls=":", label="controller e")
    ax.plot(r.time[sel], upper[sel, k], **BOUND, label="funnel")
    ax.plot(r.time[sel], lower[sel, k], **BOUND)
    ax.axhline(0.0, color="k", lw=0.4)
    ax.grid(alpha=0.3)


def fig7_errors(results: Mapping[str, Result], path: Path, t_from: float = 0.0) -> Path:
    """True object-pose errors inside the funnel: one column per mode, one row per axis."""
    fig, axes = plt.subplots(3, len(results), figsize=(4.5 * len(results), 8.5), sharex=True, constrained_layout=True,
                             squeeze=False)
    for j, (mode, r) in enumerate(results.items()):
        for k in range(3):
            ax = axes[k, j]
            _error_panel(ax, r, k, t_from)
            ax.set(title=f"{mode}: {ERROR_LABELS[k]}" if k == 0 else ERROR_LABELS[k])
            if t_from > 0:
                rho_inf = r.parameters[f"controller.rho_inf[{k + 1}]"]
                ax.set_ylim(-2.5 * rho_inf, 2.5 * rho_inf)
        axes[2, j].set_xlabel("t (s)")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def fig8_torques_forces(results: Mapping[str, Result], path: Path, mode: str = "gann") -> Path:
    """Applied joint torques of both arms and the internal force error f_1 - f_d1."""
    r = results[mode]
    fig, axes = plt.subplots(3, 1, figsize=(11, 9), sharex=True, constrained_layout=True)
    for ax, side in zip(axes[:2], SIDES):
        for k in range(3):
            ax.plot(r.time, r[f"plant.{side}.tau_applied[{k + 1}]"], color=JOINT_COLOURS[k], lw=0.8,
                    label=f"τ_{side},{k + 1}")
        ax.set(ylabel="N·m", title=f"({'ab'[SIDES.index(side)]}) {mode}: {side} arm torque (applied)")
        ax.legend(loc="upper right", ncol=3, fontsize=8)
        ax.grid(alpha=0.3)
    f = internal_force_error(r)
    for k, label in enumerate(("f_x − f_dx (N)", "f_y − f_dy (N)", "m_z − m_dz (N·m)")):
        axes[2].plot(r.time, f[:, k], color=JOINT_COLOURS[k], lw=0.8, label=label)
    axes[2].set(xlabel="t (s)", ylabel="N, N·m", title=f"(c) {mode}: internal force error f_1 − f_d1")
    span = max(1.0, 3 * np.abs(f[r.time >= 2.0]).max())
    axes[2].set_ylim(-span, span)
    axes[2].legend(loc="upper right", ncol=3, fontsize=8)
    axes[2].grid(alpha=0.3)
    return _save(fig, path)


def fig9_joints_weights(results: Mapping[str, Result], path: Path, mode: str = "gann") -> Path:
    """Joint angles q_ij and NN weight norms ||W_ij||."""
    r = results[mode]
    fig, axes = plt.subplots(2, 1, figsize=(11, 7.5), sharex=True, constrained_layout=True)
    for side, ls in zip(SIDES, ("-", "--")):
        for k in range(3):
            axes[0].plot(r.time, r[f"plant.{side}.q[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                         label=f"q_{side},{k + 1}")
            axes[1].plot(r.time, r[f"controller.{side}.weight_norm[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls,
                         lw=1.0, label=f"‖W_{side},{k + 1}‖")
    axes[0].set(ylabel="rad", title=f"(a) {mode}: joint angles")
    axes[1].set(xlabel="t (s)", ylabel="‖W‖", title=f"(b) {mode}: NN weight norms")
    for ax in axes:
        ax.legend(loc="upper right", ncol=3, fontsize=8)
        ax.grid(alpha=0.3)
    return _save(fig, path)


def global_figure(r: Result, path: Path, v_max: float) -> Path:
    """Switching weights, joint velocities against the NN domain, errors in the funnel."""
    fig, axes = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
    ax = axes[0, 0]
    for side, ls in zip(SIDES, ("-", "--")):
        ax.plot(r.time, r[f"controller.{side}.switch_weight"], ls=ls, label=f"M_{side}")
        ax.fill_between(r.time, 0, 1, where=r[f"controller.{side}.outside_nn_domain"], alpha=0.12,
                        label=f"{side} outside NN domain")
    ax.set(xlabel="t (s)", ylabel="M_i", title="(a) switching weight", ylim=(-0.05, 1.05))
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    for side, ls in zip(SIDES, ("-", "--")):
        for k in range(3):
            ax.plot(r.time, r[f"plant.{side}.qd[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                    label=f"q̇_{side},{k + 1}")
    for y in (v_max, -v_max):
        ax.axhline(y, color="k", lw=0.8, ls=":")
    ax.set(xlabel="t (s)", ylabel="rad/s", title=f"(b) joint velocities (NN range ±{v_max:g} rad/s)")
    ax.legend(ncol=2, fontsize=7)
    ax = axes[1, 0]
    lower, upper = controller_bounds(r)
    e = true_error(r)
    for k in range(3):
        ratio = np.where(e[:, k] >= 0, e[:, k] / upper[:, k], e[:, k] / lower[:, k])
        ax.plot(r.time, ratio, color=JOINT_COLOURS[k], lw=1.0, label=f"ξ_{AXES[k]}")
    ax.axhline(1.0, **BOUND, label="funnel edge")
    ax.set(xlabel="t (s)", ylabel="|e| / bound", title="(c) true error relative to the funnel", ylim=(0, 1.1))
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    for k in range(3):
        ax.plot(r.time, e[:, k] / upper[:, k], color=JOINT_COLOURS[k], lw=1.0, label=f"e_{AXES[k]} / φ_{AXES[k]}")
    ax.axhline(1.0, **BOUND)
    ax.axhline(-1.0, **BOUND)
    ax.set(xlabel="t (s)", ylabel="e / φ", title="(d) signed true error / φ", ylim=(-1.1, 1.1))
    ax.legend(fontsize=8)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    return _save(fig, path)
