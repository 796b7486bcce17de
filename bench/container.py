"""The two FMUs as one FMU: an fmu-manipulation-toolbox container, checked against the bench.

`description()` writes the container description (fmucontainer's JSON format) from the two
model descriptions, by variable name, with the same coupling as `bench.master.couple`:

* every controller input that is a plant output (`left.q[k]`, `left.qd[k]`, ...) is linked
  to that plant output, every plant input (`left.tau[k]`, ...) to the controller output of
  the same name;
* the reference `xd[k]`, `xd_dot[k]`, `xd_ddot[k]` becomes a container input of the same name
  (the container has no signal source: the importer feeds it, here fmpy's `simulate_fmu`
  with an `input=` table sampled from the task on the communication grid);
* every output of both FMUs is exposed as `plant.<name>` / `controller.<name>` (the bench's
  signal names), every parameter as `plant.<name>` / `controller.<name>`.

Scheduling. The container is a fixed-step master with the communication step h = 1 ms.
By default fmucontainer schedules "in parallel" (Jacobi): all embedded FMUs get their inputs
from the values of the previous communication point, then all step. The plant would then step
over [t, t+h) with the torque the controller computed at t - h: one step of delay compared to
the bench's Gauss-Seidel order. With `sequential` (the default here) the FMUs step one after
the other in the order of the description, each with the outputs just computed by the previous
ones; the controller comes first, so at each communication point t the container does

    controller inputs <- plant outputs y(t), x_d(t);  controller.doStep(t, h) -> tau(t)
    plant inputs <- tau(t);                            plant.doStep(t, h)      -> y(t + h)

which is the bench's order exactly (bench/master.py). The container's outputs at t are then
the plant's outputs at t and the controller's outputs of the step that started at t - h (the
torque held over [t - h, t)): controller signals are shifted by one sample against the bench's.

Initialization. The links form a loop (plant -> controller -> plant); fmucontainer cuts it
before the first FMU of the description, the controller, which therefore leaves its
initialization mode before the plant's initial outputs are linked to it (and warns about it).
That changes the controller's initial *outputs* only (evaluated once, without adaptation, see
fmu/gann_controller/src/lib.rs): its first doStep at t0 samples the plant's initial outputs,
and the plant's first step uses that step's torque, so the trajectory is that of the bench.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

from .master import REFERENCE, Result, couple, read_variables, run
from .package import FMU_DIR
from .scenarios import Scenario, circle

PLANT, CONTROLLER = "BimanualPlant.fmu", "GannController.fmu"
NAME = "GannBimanual"
STEP = 1e-3


def description(fmu_dir: Path = FMU_DIR, name: str = NAME, sequential: bool = True, step: float = STEP) -> dict:
    """fmucontainer's JSON description of controller + plant (see the module docstring)."""
    plant = read_variables("plant", fmu_dir / PLANT)
    controller = read_variables("controller", fmu_dir / CONTROLLER)
    coupling = couple(plant, controller)
    prefixed = []
    for fmu, prefix, vars_ in ((CONTROLLER, "controller", controller), (PLANT, "plant", plant)):
        for causality in ("output", "parameter"):
            prefixed += [(fmu, n, f"{prefix}.{n}", causality) for n in vars_.names(causality)]
    return {
        "name": f"{name}.fmu",
        "step_size": step,
        "sequential": sequential,
        "mt": False,
        "auto_link": False,
        "auto_input": False,
        "auto_output": False,
        "auto_parameter": False,
        "auto_local": False,
        # Order matters in sequential mode: the controller steps first (Gauss-Seidel plant -> controller -> plant).
        "fmu": [CONTROLLER, PLANT],
        "link": [[PLANT, n, CONTROLLER, n] for n in coupling.controller_from_plant]
        + [[CONTROLLER, n, PLANT, n] for n in coupling.plant_from_controller],
        "input": [[n, CONTROLLER, n] for n in coupling.controller_from_reference]
        + [[exposed, fmu, n] for fmu, n, exposed, c in prefixed if c == "parameter"],
        "output": [[fmu, n, exposed] for fmu, n, exposed, c in prefixed if c == "output"],
    }


def fmucontainer() -> list[str]:
    """Command line of the fmucontainer of this Python environment."""
    exe = Path(sys.executable).parent / "fmucontainer"
    return [str(exe)] if exe.is_file() else [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer"]


def build(fmu_dir: Path = FMU_DIR, name: str = NAME, sequential: bool = True, step: float = STEP) -> tuple[Path, str]:
    """Write `<fmu_dir>/<name>.json` and build `<fmu_dir>/<name>.fmu` from it; returns the FMU and the tool's log."""
    spec = fmu_dir / f"{name}.json"
    spec.write_text(json.dumps(description(fmu_dir, name, sequential, step), indent=2) + "\n")
    fmu = fmu_dir / f"{name}.fmu"
    fmu.unlink(missing_ok=True)
    proc = subprocess.run([*fmucontainer(), "-container", spec.name, "-fmu-directory", str(fmu_dir)],
                          capture_output=True, text=True, check=False)
    log = proc.stdout + proc.stderr
    if proc.returncode != 0 or not fmu.is_file():
        raise RuntimeError(f"fmucontainer failed (exit code {proc.returncode}):\n{log}")
    return fmu, log


def reference_input(scenario: Scenario) -> np.ndarray:
    """The reference of `scenario` on the communication grid, as fmpy's structured `input=` array."""
    n = round(scenario.duration / scenario.step)
    time = np.arange(n + 1) * scenario.step
    values = np.column_stack(scenario.task.reference(time))
    table = np.zeros(len(time), dtype=[("time", np.float64)] + [(r, np.float64) for r in REFERENCE])
    table["time"] = time
    for j, r in enumerate(REFERENCE):
        table[r] = values[:, j]
    return table


def simulate(fmu: Path, scenario: Scenario, outputs: list[str] | None = None) -> np.ndarray:
    """fmpy's simulate_fmu on the container with the reference of `scenario` as input."""
    start = {f"plant.{k}": v for k, v in scenario.plant_parameters().items()}
    start.update({f"controller.{k}": v for k, v in scenario.controller_parameters().items()})
    return simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=scenario.duration,
        output_interval=scenario.step,
        input=reference_input(scenario),
        start_values=start,
        output=outputs,
    )
