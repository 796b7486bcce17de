"""PNG figures mirroring the paper's Figs. 6-9, and the global-stability and step-study plots."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import AXES, SIDES, controller_bounds, funnel, funnel_ratio, internal_force_error, true_error  # noqa: E402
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
        for mode, r in results.items():
            pose = np.column_stack([r["plant.object.x"], r["plant.object.y"], r["plant.object.theta"]])
            ax.plot(r.time, pose[:, k], color=COLOURS.get(mode), lw=1.0, label=mode)
        ax.plot(ref.time, xd[:, k], "k--", lw=1.0, label="x_d", zorder=5)
        ax.set(xlabel="t (s)", ylabel=AXIS_LABELS[k], title=f"({'abc'[k]}) {AXES[k]}")
        ax.grid(alpha=0.3)
    axes[1, 0].legend(loc="upper right", fontsize=9)
    ax = axes[1, 1]
    for mode, r in results.items():
        ax.plot(r["plant.object.x"], r["plant.object.y"], color=COLOURS.get(mode), lw=1.0, label=mode)
    ax.plot(xd[:, 0], xd[:, 1], "k--", lw=1.0, label="x_d", zorder=5)
    ax.plot(ref["plant.object.x"][0], ref["plant.object.y"][0], "ko", label="start (0.55, 0.2)")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="(d) task-space path", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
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


def fig8_torques_forces(results: Mapping[str, Result], path: Path, mode: str = "gann", zoom_from: float = 2.0) -> Path:
    """Applied joint torques of both arms and the internal force error f_1 - f_d1; right column from `zoom_from`."""
    r = results[mode]
    f = internal_force_error(r)
    fig, axes = plt.subplots(3, 2, figsize=(15, 9), sharex="col", constrained_layout=True,
                             gridspec_kw={"width_ratios": [1, 2]})
    for col, sel in enumerate((r.time >= 0, r.time >= zoom_from)):
        t = r.time[sel]
        for row, side in enumerate(SIDES):
            ax = axes[row, col]
            for k in range(3):
                ax.plot(t, r[f"plant.{side}.tau_applied[{k + 1}]"][sel], color=JOINT_COLOURS[k], lw=0.8,
                        label=f"τ_{side},{k + 1}")
            ax.set(ylabel="N·m", title=f"({'ab'[row]}) {mode}: {side} arm torque (applied)"
                   + (f", t ≥ {zoom_from:g} s" if col else ""))
        for k, label in enumerate(("f_x − f_dx (N)", "f_y − f_dy (N)", "m_z − m_dz (N·m)")):
            axes[2, col].plot(t, f[sel, k], color=JOINT_COLOURS[k], lw=0.8, label=label)
        axes[2, col].set(xlabel="t (s)", ylabel="N, N·m", title=f"(c) {mode}: internal force error f_1 − f_d1"
                         + (f", t ≥ {zoom_from:g} s" if col else ""))
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[:, 1]:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return _save(fig, path)


def fig8_internal_force(runs: Mapping[str, Result], path: Path, zoom_from: float = 15.0) -> Path:
    """Internal force f_1 of the plant against f_d1 for each controller variant (docs/internal_force.md);
    right column from `zoom_from`."""
    labels = ("f_1,x (N)", "f_1,y (N)", "m_1,z (N·m)")
    colours = ("tab:orange", "tab:blue", "tab:green", "tab:purple")
    fig, axes = plt.subplots(3, 2, figsize=(15, 9), sharex="col", constrained_layout=True,
                             gridspec_kw={"width_ratios": [1, 2]})
    for col in range(2):
        for (name, r), colour in zip(runs.items(), colours):
            sel = r.time >= (zoom_from if col else 0.0)
            f = r.stack("plant.left.f[{}]")[sel]
            for k in range(3):
                axes[k, col].plot(r.time[sel], f[:, k], color=colour, lw=0.8, label=name)
        r = next(iter(runs.values()))
        fd = [r.parameters[f"controller.left.fd[{k + 1}]"] for k in range(3)]
        for k in range(3):
            axes[k, col].axhline(fd[k], color="k", ls="--", lw=1.0, label="f_d1")
            axes[k, col].set(ylabel=labels[k], title=f"({'abc'[k]}) internal force f_1 against f_d1"
                             + (f", t ≥ {zoom_from:g} s" if col else ""))
        axes[2, col].set(xlabel="t (s)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[:, 1]:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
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
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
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
    ax.set(xlabel="t (s)", ylabel="M_i", title="(a) switching weight", ylim=(-0.05, 1.05), xlim=(0, 2))
    ax.legend(loc="lower right", fontsize=8)
    ax = axes[0, 1]
    for side, ls in zip(SIDES, ("-", "--")):
        for k in range(3):
            ax.plot(r.time, r[f"plant.{side}.qd[{k + 1}]"], color=JOINT_COLOURS[k], ls=ls, lw=1.0,
                    label=f"q̇_{side},{k + 1}")
    for y, style, label in ((v_max, ":", "NN range (d1)"), (d2 * v_max, "-.", "M = 0 beyond (d2)")):
        ax.axhline(y, color="k", lw=0.8, ls=style, label=label)
        ax.axhline(-y, color="k", lw=0.8, ls=style)
    ax.set(xlabel="t (s)", ylabel="rad/s", title="(b) joint velocities", xlim=(0, 2))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    lower, upper = funnel(r)
    e = true_error(r)
    ax = axes[1, 0]
    ratio = funnel_ratio(e, lower, upper)
    for k in range(3):
        ax.plot(r.time, ratio[:, k], color=JOINT_COLOURS[k], lw=1.0, label=f"ξ_{AXES[k]}")
    ax.axhline(1.0, **BOUND, label="funnel edge")
    ax.set(xlabel="t (s)", ylabel="|e| / bound", title="(c) true error relative to the funnel", ylim=(0, 1.1))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax = axes[1, 1]
    ax.plot(r.time, e[:, 0], color=JOINT_COLOURS[0], lw=1.0, label="true e_x")
    ax.plot(r.time, r["controller.e[1]"], color="0.3", lw=0.8, ls=":", label="controller e_x")
    ax.plot(r.time, upper[:, 0], **BOUND, label="funnel")
    ax.plot(r.time, lower[:, 0], **BOUND)
    ax.set(xlabel="t (s)", ylabel="m", title="(d) x error: true pose vs the controller's estimate",
           ylim=(-3 * upper[-1, 0], 3 * upper[-1, 0]))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    return _save(fig, path)
