"""The two FMUs as one FMU: an fmu-manipulation-toolbox container, checked against the bench.

`description()` writes the container description (fmucontainer's JSON format) from the two
model descriptions, by variable name, with the same coupling as `bench.coupling.couple`:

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

which is the bench's order exactly (bench/coupling.py). The container's outputs at t are then
the plant's outputs at t and the controller's outputs of the step that started at t - h (the
torque held over [t - h, t)): controller signals are shifted by one sample against the bench's.

Initialization. The links form a loop (plant -> controller -> plant); fmucontainer cuts it
before the first FMU of the description, the controller, which therefore leaves its
initialization mode before the plant's initial outputs are linked to it (and warns about it).
That changes the controller's initial *outputs* only (evaluated once, without adaptation, see
fmu/gann_controller/src/lib.rs): its first doStep at t0 samples the plant's initial outputs,
and the plant's first step uses that step's torque, so the trajectory is that of the bench.

Measured (`python -m bench container`, results/container.md): the sequential container
reproduces the bench bit for bit; the parallel (Jacobi) one, at h = 1 ms, makes the torques
chatter and the heading error leave the funnel.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from . import analysis, models
from .coupling import REFERENCE, couple
from .fmi2_binding import restore_fmpy_logger
from .master import run
from .overrides import NO_OVERRIDES, Overrides
from .paths import fmu_folder
from .recording import Result
from .scenarios import Scenario, circle
from .variables import model_variables, read_variables

PLANT, CONTROLLER = f"{models.PLANT}.fmu", f"{models.CONTROLLER}.fmu"
NAME = "GannBimanual"
STEP = 1e-3


def description(fmu_dir: Path, name: str = NAME, sequential: bool = True, step: float = STEP) -> dict:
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


def build(fmu_dir: Path, name: str = NAME, sequential: bool = True, step: float = STEP) -> tuple[Path, str]:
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


def simulate(
    fmu: Path, scenario: Scenario, outputs: list[str] | None = None, log: list[tuple[int, str, str]] | None = None
) -> np.ndarray:
    """fmpy's simulate_fmu on the container with the reference of `scenario` as input.

    The communication step is the scenario's (fmpy steps at its `output_interval`); the parameters
    of the scenario are set as start values of the container's `plant.*` / `controller.*` parameters.
    The container's log messages (status, category, message) go to `log` (through fmpy's varargs
    logger proxy, pointed back at fmpy's printer afterwards: `restore_fmpy_logger`).
    """
    start = {f"plant.{k}": v for k, v in scenario.plant_parameters().items()}
    start.update({f"controller.{k}": v for k, v in scenario.controller_parameters().items()})
    messages = log if log is not None else []

    def logger(_env, _instance, status, category, message):
        text = [(x or b"").decode(errors="replace") for x in (category, message)]
        messages.append((int(status), *text))

    try:
        return simulate_fmu(
            str(fmu),
            start_time=0.0,
            stop_time=scenario.duration,
            output_interval=scenario.step,
            input=reference_input(scenario),
            start_values=start,
            output=outputs,
            logger=logger,
        )
    finally:
        restore_fmpy_logger()


def to_result(table: np.ndarray, scenario: Scenario, fmu_dir: Path) -> Result:
    """The container's record as a bench `Result` on t_0 .. t_{N-1}, aligned with the bench's.

    The plant's outputs at row k are at t_k; the controller's outputs at row k + 1 are those of
    its step at t_k (see the module docstring), so they move back by one row. The last
    communication point has no controller step and is left out.
    """
    signals: dict[str, np.ndarray] = {}
    for name in table.dtype.names:
        if name.startswith("plant."):
            signals[name] = np.ascontiguousarray(table[name][:-1])
        elif name.startswith("controller."):
            signals[name] = np.ascontiguousarray(table[name][1:])
    reference = reference_input(scenario)[:-1]
    signals.update({f"reference.{r}": np.ascontiguousarray(reference[r]) for r in REFERENCE})
    parameters: dict[str, float] = {}
    for prefix, overrides in (("plant", scenario.plant_parameters()), ("controller", scenario.controller_parameters())):
        values = {**model_variables(prefix, fmu_dir).start_values(), **overrides}
        parameters.update({f"{prefix}.{k}": float(v) for k, v in values.items()})
    return Result(scenario=scenario.name, mode=scenario.mode, time=np.ascontiguousarray(table["time"][:-1]),
                  signals=signals, parameters=parameters, wall_time=float("nan"))


@dataclass(frozen=True)
class Deviation:
    """Container run against the bench run, on the common communication points t_0 .. t_{N-1}."""

    error: np.ndarray  # max |e_container - e_bench| per axis, true object pose (m, m, rad)
    joints: float  # max |q_container - q_bench| over the 6 joints (rad)
    torque: float  # max |tau_container - tau_bench| over the 6 commanded torques (N.m)
    container: analysis.Summary
    bench: analysis.Summary


def compare(c: Result, b: Result) -> Deviation:
    n = len(c.time)
    if not np.array_equal(c.time, b.time[:n]):
        raise ValueError("the container and the bench runs are not on the same communication points")
    joints = [f"plant.{s}.q[{k}]" for s in analysis.SIDES for k in (1, 2, 3)]
    torques = [f"controller.{s}.tau[{k}]" for s in analysis.SIDES for k in (1, 2, 3)]
    return Deviation(
        error=np.abs(analysis.true_error(c) - analysis.true_error(b)[:n]).max(axis=0),
        joints=float(max(np.abs(c[j] - b[j][:n]).max() for j in joints)),
        torque=float(max(np.abs(c[j] - b[j][:n]).max() for j in torques)),
        container=analysis.summarize(c),
        bench=analysis.summarize(b),
    )


def _vec(x: np.ndarray, fmt: str) -> str:
    return " / ".join(format(v, fmt) for v in x)


def _summary_cells(s: analysis.Summary) -> list[str]:
    return [_vec(s.max_ratio, ".3f"), "yes" if s.max_ratio.max() < 1 else "no", _vec(s.last_max, ".2e"),
            _vec(s.saturated, ".3f")]


def report(duration: float = 20.0, out: Path = Path("results"), fmu_dir: Path | None = None,
           overrides: Overrides = NO_OVERRIDES) -> str:
    """Build the container and its Jacobi variant from the FMUs of `fmu_dir` (default: the FMU folder) in a
    temporary folder, run both and the bench, compare; the container is kept as `out`/GannBimanual.fmu (the FMU
    folder is left as built)."""
    fmu_dir = fmu_folder() if fmu_dir is None else fmu_dir
    scenario = overrides.apply(circle("gann", duration, STEP))
    bench = run(scenario, fmu_dir)
    rows, logged = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for name in (PLANT, CONTROLLER):
            shutil.copy(fmu_dir / name, Path(tmp) / name)
        fmu, _ = build(Path(tmp))
        jacobi, _ = build(Path(tmp), f"{NAME}Jacobi", sequential=False)
        for label, path in ((f"{NAME}.fmu: sequential, controller first (Gauss-Seidel)", fmu),
                            ("same, fmucontainer's default parallel mode (Jacobi)", jacobi)):
            d = compare(to_result(simulate(path, scenario, log=logged), scenario, fmu_dir), bench)
            rows.append([label, *(f"{x:.2e}" for x in d.error), f"{d.joints:.2e}", f"{d.torque:.2e}",
                         *_summary_cells(d.container)])
        out.mkdir(parents=True, exist_ok=True)
        for built in (fmu, fmu.with_suffix(".json")):
            shutil.copy(built, out / built.name)
    print(f"built {out / fmu.name} from {out / fmu.with_suffix('.json').name}")
    rows.append(["bench.master.run (reference)", "-", "-", "-", "-", "-", *_summary_cells(d.bench)])
    headers = ["run", "max abs(de) x (m)", "y (m)", "theta (rad)", "max abs(dq) (rad)", "max abs(dtau) (N.m)",
               "max abs(e)/bound x / y / theta", "funnel held", "max abs(e) last 5 s x / y / theta",
               "saturated L / R"]
    messages = sorted({f"[{m[0]}] {m[1]}: {m[2]}" for m in logged})
    text = (f"# Container FMU against the bench (gann circle, {duration:g} s, h = {STEP * 1e3:g} ms)\n\n"
            "fmpy `simulate_fmu` on the fmucontainer FMU of controller + plant, x_d fed as container inputs;\n"
            "differences against `bench.master.run` on the true object pose (plant outputs), the joint angles and\n"
            "the commanded torques, on the communication points t_0 .. t_{N-1} (controller outputs aligned).\n\n"
            + analysis.markdown(headers, rows)
            + "\n\nMessages the container logged (status 0 OK .. 4 Fatal; nothing from the embedded FMUs):\n\n"
            + "\n".join(f"- `{m}`" for m in messages) + "\n")
    out.mkdir(parents=True, exist_ok=True)
    (out / "container.md").write_text(text)
    return text
