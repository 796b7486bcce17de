"""The FMUs under co-simulation masters written by others, against the bench (`python -m bench masters`).

Standalone runs (one FMU, inputs from a file or table): each FMU is driven with the inputs the
bench fed it in a bench run, and its outputs are compared with what it gave in that run:

* BimanualPlant: inputs `left.tau[k]`, `right.tau[k]` = the bench's controller torques at t_k
  (held over [t_k, t_k + h)); outputs at t_k;
* GannController: inputs = the plant outputs and the reference at t_k; its outputs after the
  step at t_k, which a standalone master records at t_k + h;
* CircleReference: no inputs; outputs x_d, ẋ_d, ẍ_d at the end of each step (eq. (45)).

Coupled runs (the object pose of the plant): fmucontainer's container (bench/container.py), and the
SSP build/ssp/GannCircle.ssp under OSP libcosim. libcosim's fixed-step algorithm is Jacobi: all
components step from the values of the previous communication point, so the plant integrates over
[t_k, t_k + h) the torque the controller computed at t_{k-1} (over [t_0, t_1): the controller's
output after initialization). `jacobi_run` re-enacts libcosim's algorithm (its initialization,
its communication points, the CircleReference FMU as a third component) on the bench's slaves:
the reference the libcosim run is compared with.
"""

from __future__ import annotations

import contextlib
import csv
import io
import os
import shutil
import subprocess
import sys
import tempfile
import time as clock
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import models
from .coupling import REFERENCE, couple
from .fmi2_binding import restore_fmpy_logger
from .master import fmu_folder, open_slave, run
from .overrides import NO_OVERRIDES, Overrides
from .paths import ROOT, fmu_path
from .recording import Result
from .scenarios import Scenario, circle, reference_parameters

POSE = ("object.x", "object.y", "object.theta")
TOOLS_BIN = ROOT / "build" / "tools" / "bin"


@dataclass
class Agreement:
    """One master's run against the bench: largest absolute differences and what the tool reported."""

    master: str
    what: str
    max_difference: dict[str, float]
    messages: list[str] = field(default_factory=list)
    wall_time: float = float("nan")

    @property
    def worst(self) -> float:
        return max(self.max_difference.values())


# ----------------------------------------------------------------------------------------------
# standalone tables


def standalone_io(model: str, bench: Result) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(inputs, expected outputs) of `model` driven standalone with the inputs of the bench run
    `bench`, on the standalone master's rows t_0 .. t_N (see the module docstring)."""
    if model == models.PLANT:
        plant_inputs = [n_ for n_ in bench.signals if n_.startswith("controller.") and n_.endswith("]")
                        and ".tau[" in n_]
        inputs = {name.removeprefix("controller."): bench[name] for name in plant_inputs}
        outputs = {name.removeprefix("plant."): bench[name] for name in bench.signals if name.startswith("plant.")}
        for name in outputs:
            if name.split("[")[0].endswith("tau_applied"):
                # depends directly on the input: a standalone master sets tau(t_0) before leaving
                # initialization, the bench after it, so row 0 differs by design
                outputs[name] = np.concatenate([[np.nan], outputs[name][1:]])
        return inputs, outputs
    if model == models.CONTROLLER:
        names = [s.removeprefix("plant.") for s in bench.signals if s.startswith("plant.")]
        inputs = {name: bench[f"plant.{name}"] for name in names if _controller_input(name)}
        inputs.update({r: bench[f"reference.{r}"] for r in REFERENCE})
        # the output of the step at t_k is recorded at t_{k+1}: row 0 (initialization) is not compared
        outputs = {name.removeprefix("controller."): np.concatenate([[np.nan], bench[name][:-1]])
                   for name in bench.signals if name.startswith("controller.")}
        return inputs, outputs
    if model == models.REFERENCE:
        return {}, {r: bench[f"reference.{r}"] for r in REFERENCE}
    raise ValueError(f"unknown model {model!r}")


def _controller_input(name: str) -> bool:
    return any(name.startswith(f"{side}.{s}[") for side in ("left", "right") for s in ("q", "qd"))


def compare_outputs(got: dict[str, np.ndarray], expected: dict[str, np.ndarray]) -> dict[str, float]:
    """Max |got - expected| per output present in both (rows where `expected` is NaN are skipped)."""
    out = {}
    for name, want in expected.items():
        if name not in got:
            continue
        have = np.asarray(got[name], dtype=float)
        m = min(len(have), len(want))
        rows = ~np.isnan(want[:m])
        out[name] = float(np.max(np.abs(have[:m][rows] - want[:m][rows]), initial=0.0))
    return out


def _scalar_columns(table: np.ndarray) -> dict[str, np.ndarray]:
    """Columns of an fmpy result by scalar name (FMI 3.0 arrays split into `name[k]`)."""
    cols = {}
    for name in table.dtype.names:
        column = table[name]
        if column.ndim == 1:
            cols[name] = column
        else:
            for k in range(column.shape[1]):
                cols[f"{name}[{k + 1}]"] = column[:, k]
    return cols


def _input_table(time: np.ndarray, inputs: dict[str, np.ndarray], fmi: int) -> np.ndarray | None:
    """fmpy's structured `input=` array; FMI 3.0: one field per array variable."""
    if not inputs:
        return None
    fields: dict[str, list[str]] = {}
    for name in inputs:
        base = name.split("[")[0] if fmi == 3 else name
        fields.setdefault(base, []).append(name)
    dtype = [("time", np.float64)] + [(b, np.float64, (len(ns),)) if fmi == 3 else (b, np.float64)
                                      for b, ns in fields.items()]
    table = np.zeros(len(time), dtype=dtype)
    table["time"] = time
    for base, names in fields.items():
        table[base] = np.column_stack([inputs[n] for n in names]) if fmi == 3 else inputs[names[0]]
    return table


def model_parameters(model: str, scenario: Scenario) -> dict[str, float]:
    """The scenario's parameter overrides of `model`."""
    return {models.PLANT: scenario.plant_parameters, models.CONTROLLER: scenario.controller_parameters,
            models.REFERENCE: lambda: reference_parameters(scenario.task)}[model]()


def _start_values(params: dict[str, float], fmi: int, fmu: Path) -> dict:
    """fmpy start values; FMI 3.0 array parameters are set whole."""
    if fmi == 2:
        return dict(params)
    from fmpy import read_model_description

    arrays = {v.name for v in read_model_description(str(fmu)).modelVariables if v.dimensions}
    out = {}
    for name, value in params.items():
        base = name.split("[")[0]
        if base in arrays:
            raise ValueError(f"{name}: element-wise start values of FMI 3.0 arrays are not supported here")
        out[name] = value
    return out


def fmpy_standalone(model: str, bench: Result, scenario: Scenario, fmi: int = 2) -> Agreement:
    """fmpy's simulate_fmu on `model` with the bench's inputs (see the module docstring)."""
    from fmpy import simulate_fmu

    fmu = fmu_path(model, fmi)
    inputs, expected = standalone_io(model, bench)
    messages: list[str] = []

    def logger(*args):
        status, category, message = args[-3:]
        messages.append(f"[{int(status)}] {(category or b'').decode()}: {(message or b'').decode()}")

    start = clock.perf_counter()
    table = simulate_fmu(str(fmu), start_time=0.0, stop_time=scenario.duration, output_interval=scenario.step,
                         input=_input_table(bench.time, inputs, fmi),
                         start_values=_start_values(model_parameters(model, scenario), fmi, fmu),
                         output=None, logger=logger)
    wall = clock.perf_counter() - start
    if fmi == 2:
        restore_fmpy_logger()
    return Agreement(f"fmpy simulate_fmu, FMI {fmi}", model, compare_outputs(_scalar_columns(table), expected),
                     messages, wall)


# ----------------------------------------------------------------------------------------------
# fmi-sim (rust-fmi)


def fmi_sim() -> Path | None:
    """The fmi-sim executable that `./run` installs into build/tools (None if absent)."""
    exe = TOOLS_BIN / "fmi-sim"
    return exe if exe.is_file() else None


def fmi_sim_standalone(model: str, bench: Result, scenario: Scenario, exe: Path) -> Agreement:
    """rust-fmi's fmi-sim, co-simulation, on the FMI 2.0 `model` with the bench's inputs as a CSV file."""
    fmu = fmu_path(model)
    inputs, expected = standalone_io(model, bench)
    with tempfile.TemporaryDirectory() as tmp:
        args = [str(exe), "-q", "--model", str(fmu)]
        if inputs:
            table = Path(tmp) / "input.csv"
            names = list(inputs)
            data = np.column_stack([bench.time] + [inputs[n] for n in names])
            header = ",".join(["time"] + [f'"{n}"' for n in names])
            # every number with an exponent: fmi-sim infers each column's type from its first rows
            np.savetxt(table, data, delimiter=",", header=header, comments="", fmt="%.17e")
            args += ["--input-file", str(table)]
        out = Path(tmp) / "output.csv"
        args += ["--output-file", str(out), "co-simulation", "-s", "0", "-f", repr(scenario.duration),
                 "--step", repr(scenario.step), "-n", str(round(scenario.duration / scenario.step))]
        args += [f"--init-values={k}={_literal(v)}" for k, v in model_parameters(model, scenario).items()]
        start = clock.perf_counter()
        proc = subprocess.run(args, capture_output=True, text=True, check=False)
        wall = clock.perf_counter() - start
        lines = [line for line in (proc.stdout + proc.stderr).splitlines() if line.strip()]
        # fmi-sim 0.7.0 prints one such line per recorded row (a println! in its FMI 2 recorder)
        recorded = [line for line in lines if line.startswith("Recorded outputs at time ")]
        messages = [line for line in lines if line not in recorded]
        messages.append(f"({len(recorded)} lines 'Recorded outputs at time <t>', fmi-sim's per-row print)")
        if proc.returncode != 0 or not out.is_file():
            raise RuntimeError(f"fmi-sim failed (exit code {proc.returncode}): {' '.join(args)}\n" + "\n".join(messages))
        got = _read_csv(out)
    return Agreement("fmi-sim (rust-fmi), FMI 2", model, compare_outputs(got, expected), messages, wall)


def _literal(value: float) -> str:
    return repr(float(value)) if isinstance(value, float) else str(value)


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of fmi-sim's output CSV by name (Booleans as 0 / 1)."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    booleans = {"true": 1.0, "false": 0.0}
    values = [[booleans[x] if x in booleans else float(x) for x in row] for row in rows[1:] if row]
    data = np.array(values, dtype=float)
    return {name: data[:, j] for j, name in enumerate(header)}


# ----------------------------------------------------------------------------------------------
# coupled: Jacobi in the bench, libcosim from the SSP, fmpy's simulate_ssp


def libcosim_times(scenario: Scenario) -> np.ndarray:
    """The communication points as libcosim passes them: integer nanoseconds, divided by 1e9."""
    n = round(scenario.duration / scenario.step)
    return (np.arange(n + 1, dtype=np.int64) * round(scenario.step * 1e9)) / 1e9


def jacobi_run(scenario: Scenario, fmu_dir: Path | None = None, time: np.ndarray | None = None,
               reference_fmu: bool = False) -> dict[str, np.ndarray]:
    """The plant's object pose at `time` (default t_k = k h) under a Jacobi coupling of the bench's
    FMUs, in libcosim's order (module docstring); the step from t_k is t_{k+1} - t_k. x_d comes from
    the scenario's task or, with `reference_fmu`, from the CircleReference FMU stepped in the loop
    (its outputs after the step from t_k are x_d(t_{k+1}))."""
    with contextlib.ExitStack() as stack:
        def slave(model: str):
            s = open_slave(fmu_path(model, 2, fmu_dir), f"jacobi_{model}", logging_on=False)
            stack.callback(s.free)
            return s

        plant, controller = slave(models.PLANT), slave(models.CONTROLLER)
        reference = slave(models.REFERENCE) if reference_fmu else None
        c = couple(plant.vars, controller.vars)
        n = round(scenario.duration / scenario.step)
        time = np.arange(n + 1) * scenario.step if time is None else time
        times = time.tolist()
        task = np.column_stack(scenario.task.reference(time))
        task_cols = [REFERENCE.index(r) for r in c.controller_from_reference]
        plant_out = np.zeros((1, len(plant.outputs["Real"])))
        ctrl_out = np.zeros((1, len(controller.outputs["Real"])))
        rows = {t: np.zeros((1, len(controller.outputs[t])), dtype=np.int32) for t in ("Integer", "Boolean")}
        read_plant = plant.row_reader({"Real": plant_out})
        read_ctrl = controller.row_reader({"Real": ctrl_out, **rows})
        if reference is not None:
            ref_out = np.zeros((1, len(reference.outputs["Real"])))
            read_reference = reference.row_reader({"Real": ref_out})
            ref_cols = [reference.outputs["Real"].index(r) for r in c.controller_from_reference]
        p_cols = [plant.outputs["Real"].index(x) for x in c.controller_from_plant]
        t_cols = [controller.outputs["Real"].index(x) for x in c.plant_from_controller]
        pose = [plant.outputs["Real"].index(x) for x in POSE]
        ctrl_in = controller.input_port(c.controller_from_plant + c.controller_from_reference)
        plant_in = plant.input_port(c.plant_from_controller)
        n_from_plant = len(p_cols)

        def exchange(k: int) -> None:
            """Outputs after step k - 1 (or initialization) to the inputs of step k."""
            read_plant(0)
            read_ctrl(0)
            ctrl_in.values[:n_from_plant] = plant_out[0, p_cols]
            if reference is None:
                ctrl_in.values[n_from_plant:] = task[k, task_cols]
            else:
                read_reference(0)
                ctrl_in.values[n_from_plant:] = ref_out[0, ref_cols]
            ctrl_in.push()
            plant_in.values[:] = ctrl_out[0, t_cols]
            plant_in.push()
            record[k] = plant_out[0, pose]

        record = np.zeros((n + 1, 3))
        slaves = [s for s in (reference, controller, plant) if s is not None]
        for s in slaves:
            s.setup_experiment(0.0, scenario.duration)
        plant.set_parameters(scenario.plant_parameters())
        controller.set_parameters(scenario.controller_parameters())
        if reference is not None:
            reference.set_parameters(reference_parameters(scenario.task))
        for s in slaves:
            s.enter_initialization_mode()
        exchange(0)  # libcosim's initial-value iterations: the controller leaves initialization with y(t_0)
        for s in slaves:
            s.exit_initialization_mode()
        exchange(0)
        for k in range(n):
            h = times[k + 1] - times[k]
            for s in slaves:
                s.do_step(times[k], h)
            exchange(k + 1)
        return {"time": time, **{p: record[:, j] for j, p in enumerate(POSE)}}


@contextlib.contextmanager
def captured_output() -> Iterator[list[str]]:
    """Everything printed meanwhile, as lines: by C libraries to file descriptors 1 and 2, and by
    Python code to sys.stdout / sys.stderr (whatever those are, e.g. pytest's capture)."""
    lines: list[str] = []
    text = io.StringIO()
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile(mode="w+b") as sink, contextlib.redirect_stdout(text), \
            contextlib.redirect_stderr(text):
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            sink.seek(0)
            lines.extend(sink.read().decode(errors="replace").splitlines())
            lines.extend(text.getvalue().splitlines())


def libcosim_run(ssp: Path, scenario: Scenario) -> tuple[dict[str, np.ndarray], list[str], float]:
    """OSP libcosim (libcosimpy) on the SSP: the plant's object pose at t_0 .. t_N, the log (warnings
    and above), wall time."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    n = round(scenario.duration / scenario.step)
    with captured_output() as log:
        log_output_level(CosimLogLevel.WARNING)
        start = clock.perf_counter()
        execution = CosimExecution.from_ssp_file(str(ssp))
        index = {s.name.decode(): s.index for s in execution.slave_infos()}
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index["plant"])}
        observer = CosimObserver.create_time_series(buffer_size=n + 10)
        execution.add_observer(observer)
        for name in POSE:
            observer.start_time_series(index["plant"], refs[name], CosimVariableType.REAL)
        ok = execution.simulate_until(round(scenario.duration * 1e9))
        wall = clock.perf_counter() - start
        status = execution.status()
        samples = {name: observer.time_series_real_samples(index["plant"], refs[name], 0, n + 1) for name in POSE}
    if not ok:
        raise RuntimeError(f"libcosim stopped: {status}\n" + "\n".join(log))
    time_ns = np.array(samples[POSE[0]][0], dtype=np.int64)
    out = {"time": time_ns * 1e-9, **{name: np.array(samples[name][2]) for name in POSE}}
    return out, log, wall


def pose_difference(got: dict[str, np.ndarray], want: dict[str, np.ndarray]) -> dict[str, float]:
    """Max |got - want| per pose component on the common times (same grid required)."""
    m = min(len(got["time"]), len(want["time"]))
    if not np.allclose(got["time"][:m], want["time"][:m], rtol=0, atol=1e-12):
        raise ValueError("the runs are not on the same time grid")
    return {name: float(np.max(np.abs(got[name][:m] - want[name][:m]))) for name in POSE}


def bench_pose(result: Result) -> dict[str, np.ndarray]:
    return {"time": result.time, **{name: result[f"plant.{name}"] for name in POSE}}


def libcosim_agreement(ssp: Path, scenario: Scenario) -> tuple[Agreement, dict[str, np.ndarray]]:
    got, log, wall = libcosim_run(ssp, scenario)
    want = jacobi_run(scenario, time=libcosim_times(scenario), reference_fmu=True)
    return Agreement("OSP libcosim (libcosimpy), SSP", "object pose vs bench Jacobi coupling",
                     pose_difference(got, want), log, wall), got


def fmpy_ssp(ssp: Path, scenario: Scenario) -> tuple[np.ndarray | None, str, list[str]]:
    """fmpy's simulate_ssp on the SSP with the SSD's parameter sets passed as its `parameter_set`
    (fmpy applies no ParameterBinding by itself): (result or None, the error it stopped with, the
    lines fmpy and the FMUs printed)."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import ParameterSet, read_ssd

    ssd = read_ssd(str(ssp))
    parameters = ParameterSet(name="GannCircle")
    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    p.name = f"{component.name}.{p.name}"
                    p.value = {"true": 1.0, "false": 0.0}.get(p.value, p.value)
                    parameters.parameters.append(p)
    result, error = None, ""
    with captured_output() as log:
        try:
            result = simulate_ssp(str(ssp), stop_time=scenario.duration, step_size=scenario.step,
                                  parameter_set=parameters)
        except Exception as err:  # noqa: BLE001 (fmpy raises plain Exceptions for the FMU's status)
            error = f"{type(err).__name__}: {err}"
    return result, error, log


# ----------------------------------------------------------------------------------------------
# report


def report(duration: float = 20.0, out: Path = Path("results"), overrides: Overrides = NO_OVERRIDES) -> str:
    """Every master on the gann circle task (with `overrides`) against the bench: `out`/masters.md."""
    from . import container
    from . import ssp as ssp_module

    scenario = overrides.apply(circle("gann", duration))
    bench = {2: run(scenario, fmi=2)}
    if (fmu_folder(3) / f"{models.CONTROLLER}.fmu").is_file():
        bench[3] = run(scenario, fmi=3)
    rows: list[Agreement] = []
    for fmi, result in bench.items():
        for model in models.MODELS:
            if (fmu_folder(fmi) / f"{model}.fmu").is_file():
                rows.append(fmpy_standalone(model, result, scenario, fmi))
    exe = fmi_sim()
    if exe is not None:
        rows += [fmi_sim_standalone(m, bench[2], scenario, exe) for m in models.MODELS if (fmu_folder(2) / f"{m}.fmu").is_file()]
    with tempfile.TemporaryDirectory() as tmp:
        for name in (container.PLANT, container.CONTROLLER):
            shutil.copy(fmu_folder(2) / name, Path(tmp) / name)
        fmu, build_log = container.build(Path(tmp))
        logged: list = []
        c = container.to_result(container.simulate(fmu, scenario, log=logged), scenario, Path(tmp))
        d = container.compare(c, bench[2])
        rows.append(Agreement("fmucontainer (sequential) + fmpy", "object pose vs bench",
                              dict(zip(POSE, map(float, d.error))),
                              [ln for ln in build_log.splitlines() if not ln.startswith("INFO")]
                              + [f"[{m[0]}] {m[1]}: {m[2]}" for m in logged]))
        path = ssp_module.build(out=Path(tmp) / ssp_module.SSP_NAME, scenario=scenario)  # build/ssp stays as built
        agreement, _ = libcosim_agreement(path, scenario)
        rows.append(agreement)
        _, error, log = fmpy_ssp(path, scenario)
        rows.append(Agreement("fmpy simulate_ssp", "stops at the first step" if error else "ran", {}, [error, *log]))
    lines = [f"# Third-party masters against the bench (gann circle, {duration:g} s, h = 1 ms)\n",
             "| master | what | max abs difference | wall (s) |", "|---|---|---|---|"]
    for a in rows:
        worst = f"{a.worst:.2e}" if a.max_difference else "-"
        lines.append(f"| {a.master} | {a.what} | {worst} | {a.wall_time:.2f} |")
    lines.append("\n## Messages\n")
    for a in rows:
        shown = sorted(set(a.messages))[:20]
        lines.append(f"**{a.master}, {a.what}** ({len(a.messages)} lines)" + ("" if shown else ": none"))
        lines += [f"    {m}" for m in shown] + [""]
    text = "\n".join(lines) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "masters.md").write_text(text)
    return text
