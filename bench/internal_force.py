"""Internal-force study (docs/internal_force.md): feed-forward squeeze of the paper against the
internal-force loop on the measured grasp wrenches, with shared and per-arm tracking, at the default
plant and with three times its Coulomb joint friction."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import analysis
from .recording import Result
from .scenarios import Scenario
from .variables import model_variables

VARIANTS: dict[str, dict[str, float]] = {
    "feedforward only": {"force.feedback": 0},
    "force loop": {"force.feedback": 1},
    "force loop + per-arm tracking": {"force.feedback": 1, "tracking": 1},
}
"""Controller parameter overrides of each variant (everything else at the FMU's defaults)."""

COULOMB_SCALE = 3.0
PLANTS = ("default", f"Coulomb x{COULOMB_SCALE:g}")


def plant_overrides(plant: str, fmu_dir: Path | None = None) -> dict[str, float]:
    """Plant parameter overrides: none, or every friction.coulomb[k] times COULOMB_SCALE (from the FMU's defaults)."""
    if plant == PLANTS[0]:
        return {}
    start = model_variables("plant", fmu_dir).start_values()
    return {f"friction.coulomb[{k}]": COULOMB_SCALE * start[f"friction.coulomb[{k}]"] for k in (1, 2, 3)}


PROFILE = 0
"""The loop is part of the sampled-data law (`profile` = 0, docs/model.md §7); profile 1, the paper's
law, ignores `force.feedback`."""


def scenario(variant: str, plant: str, duration: float = 20.0, step: float = 1e-3, fmu_dir: Path | None = None,
             profile: int = PROFILE) -> Scenario:
    """The paper's circle task with one variant of the controller on one plant."""
    name = f"circle_{variant}_{plant}".replace(" + ", "_").replace(" ", "_").replace("-", "_")
    params = {"profile": profile, **VARIANTS[variant]}
    return Scenario(name=name, controller_params=params, plant_params=plant_overrides(plant, fmu_dir),
                    duration=duration, step=step)


@dataclass
class Row:
    """Internal-force and tracking metrics of one run, over the last analysis.LAST s, true object pose."""

    variant: str
    plant: str
    force_mean: np.ndarray  # f_1 - f_d1: x, y (N), moment (N.m)
    force_rms: np.ndarray
    tracking_rms: np.ndarray  # m, m, rad
    max_ratio: np.ndarray  # max over the run of |e|/bound

    @property
    def funnel_held(self) -> bool:
        return bool(np.all(self.max_ratio < 1.0))


def measure(r: Result, variant: str, plant: str) -> Row:
    s = analysis.summarize(r)
    return Row(variant, plant, s.force_mean, s.force_rms, s.last_rms, s.max_ratio)


def table(rows: list[Row]) -> str:
    headers = ["controller", "plant", "f err mean x / y / m (N, N, N·m)", "f err RMS x / y / m",
               "tracking RMS x / y / θ (mm, mm, mrad)", "max abs(e)/bound x / y / θ", "funnel held"]
    body = [[r.variant, r.plant, " / ".join(f"{v:+.3f}" for v in r.force_mean), " / ".join(f"{v:.3f}" for v in r.force_rms),
             " / ".join(f"{v * 1e3:.3f}" for v in r.tracking_rms), " / ".join(f"{v:.3f}" for v in r.max_ratio),
             "yes" if r.funnel_held else "no"] for r in rows]
    return analysis.markdown(headers, body)


def study(run: Callable[[Scenario], Result], duration: float = 20.0) -> tuple[list[Row], Mapping[str, Result]]:
    """Every variant on every plant; returns the rows and the runs on the default plant by variant."""
    rows, default_runs = [], {}
    for plant in PLANTS:
        for variant in VARIANTS:
            r = run(scenario(variant, plant, duration))
            rows.append(measure(r, variant, plant))
            if plant == PLANTS[0]:
                default_runs[variant] = r
    return rows, default_runs


def report(rows: list[Row], duration: float) -> str:
    return (f"# Internal force: circle task, {duration:g} s, step 1 ms, last {analysis.LAST:g} s\n\n"
            "Internal-force error f_1 − f_d1 from the plant's grasp wrench (5); tracking on the true object pose.\n"
            "Controller variants: docs/internal_force.md.\n\n" + table(rows) + "\n")
