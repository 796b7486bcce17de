"""Parameter sweeps and Monte-Carlo studies of the co-simulation on Dask (`docs/studies.md`).

A SPEC (TOML, or the same as a dict) names a scenario, fixed parameters, the factors to vary and
the number of draws. `load_spec` checks every name against the two FMUs' model descriptions and
every range before anything runs. `run(spec)` runs the draws on a dask.distributed cluster (by
default a LocalCluster with one single-threaded worker process per core) and appends one Parquet
row per finished draw to a results dataset (a directory of one file per draw); a second `run`
with the same SPEC skips the draws already there.

Each worker thread keeps one plant and one controller instance and reuses them with fmi2Reset.
The FMUs reach the workers as bytes (scattered once), never through a shared path.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import logging
import math
import os
import re
import tempfile
import threading
import time as clock
import tomllib
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from tqdm import tqdm

from . import analysis
from .fmi2_binding import Slave
from .master import cosimulate
from .models import CONTROLLER, PLANT, PLANTS, PREFIXES
from .paths import MissingFMU, fmu_path
from .scenarios import COUPLINGS, MODES, Circle, Scenario
from .slave import FMUError
from .variables import did_you_mean, model_variables

SIMULATED = ("plant", "controller")
"""The instances a draw runs (`models.PREFIXES`); the reference is the task's own."""
TASKS = {"circle": Circle}
"""Reference tasks by SPEC name."""
DISTRIBUTIONS = ("values", "uniform", "normal", "log_uniform", "integers")
METRICS = ("max_ratio", "held", "rms", "saturated", "internal_force", "outside_nn", "roughness")
"""Metric groups a SPEC may select; all by default. `held` needs `max_ratio`."""
RESULTS = Path("results") / "sweeps"


class SpecError(ValueError):
    """A SPEC that cannot run: the message names the field."""


@dataclass(frozen=True)
class Factor:
    """One varied quantity: a drawn number applied to one or more parameters (`scale`: as a
    factor on each parameter's value so far, else as its value)."""

    name: str
    parameters: tuple[str, ...]
    distribution: str
    args: tuple[Any, ...]
    scale: bool


@dataclass(frozen=True)
class Spec:
    """A checked SPEC. Parameter names carry the prefix `plant.` or `controller.`."""

    name: str
    task: str
    duration: float
    step: float
    coupling: str
    mode: str
    x0: tuple[float, float, float]
    v0: tuple[float, float, float]
    fixed: dict[str, Any]
    factors: tuple[Factor, ...]
    draws: int
    seed: int
    metrics: tuple[str, ...]
    defaults: dict[str, float] = field(repr=False, compare=False)
    plant: str = PLANT
    """The plant FMU (`scenario.plant`): BimanualPlant or BimanualPlantMuJoCo (docs/engines.md)."""

    @property
    def grid(self) -> list[tuple[Any, ...]]:
        """The Cartesian product of the grid factors' values (one empty point without grid factors)."""
        return list(itertools.product(*(f.args for f in self.factors if f.distribution == "values")))

    @property
    def n_draws(self) -> int:
        return len(self.grid) * self.draws

    @property
    def digest(self) -> str:
        """Hash of everything that determines a draw's result except `draws` (so more draws of the
        same SPEC extend its results)."""
        # the default plant is left out: a SPEC naming it hashes as one without `scenario.plant`
        left_out = ("draws", "defaults", "name", *(("plant",) if self.plant == PLANT else ()))
        content = {k: v for k, v in self.__dict__.items() if k not in left_out}
        text = json.dumps(content, sort_keys=True, default=lambda o: o.__dict__)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Draw:
    """One run of a sweep: its index, the factor values drawn and the parameters they give."""

    index: int
    seed: int
    factors: dict[str, Any]
    plant: dict[str, Any]
    controller: dict[str, Any]


def parameter_names(fmu_dir: Path | None = None) -> dict[str, float]:
    """Every settable parameter of both FMUs, `plant.<name>` / `controller.<name>`, with its start value."""
    names = {}
    for prefix in SIMULATED:
        try:
            start = model_variables(prefix, fmu_dir).start_values()
        except MissingFMU as err:
            raise SpecError(str(err)) from None
        names.update({f"{prefix}.{name}": value for name, value in start.items()})
    return names


def _glob(pattern: str) -> re.Pattern[str]:
    """`*` any run of characters, `?` one character; everything else literal (so `coulomb[*]`
    matches `coulomb[1]` .. `coulomb[3]`)."""
    return re.compile("".join(".*" if c == "*" else "." if c == "?" else re.escape(c) for c in pattern))


def _number(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SpecError(f"{where} = {value!r} must be a finite number")
    return float(value)


def _pair(where: str, value: Any) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise SpecError(f"{where} = {value!r} must be a list of two numbers")
    return _number(f"{where}[0]", value[0]), _number(f"{where}[1]", value[1])


def _factor(i: int, entry: Any, known: Mapping[str, float]) -> Factor:
    where = f"vary[{i}]"
    if not isinstance(entry, dict):
        raise SpecError(f"{where} must be a table ([[vary]])")
    unknown = set(entry) - {"name", "parameters", "scale", *DISTRIBUTIONS}
    if unknown:
        raise SpecError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
    patterns = entry.get("parameters")
    if isinstance(patterns, str):
        patterns = [patterns]
    if not patterns or not all(isinstance(p, str) for p in patterns):
        raise SpecError(f"{where}.parameters must name at least one parameter (a name or a list; * and ? match)")
    matched: list[str] = []
    for pattern in patterns:
        regex = _glob(pattern)
        hits = sorted(n for n in known if regex.fullmatch(n))
        if not hits:
            raise SpecError(f"{where}.parameters: {pattern!r} is no parameter of the FMUs{did_you_mean(pattern, known)}")
        matched += [h for h in hits if h not in matched]
    kinds = [d for d in DISTRIBUTIONS if d in entry]
    if len(kinds) != 1:
        raise SpecError(f"{where} needs exactly one of {', '.join(DISTRIBUTIONS)} (has {', '.join(kinds) or 'none'})")
    kind = kinds[0]
    value = entry[kind]
    at = f"{where}.{kind}"
    if kind == "values":
        if not isinstance(value, list) or not value:
            raise SpecError(f"{at} must be a non-empty list")
        args = tuple(v if isinstance(v, bool) else _number(f"{at}[{j}]", v) for j, v in enumerate(value))
    else:
        lo, hi = _pair(at, value)
        if kind == "normal":
            if hi <= 0:
                raise SpecError(f"{at} = [mean, sd] needs sd > 0 (got {hi:g})")
        elif lo >= hi:
            raise SpecError(f"{at} = [{lo:g}, {hi:g}] is an empty range: the first bound must be below the second")
        elif kind == "log_uniform" and lo <= 0:
            raise SpecError(f"{at} = [{lo:g}, {hi:g}] needs positive bounds")
        elif kind == "integers" and not (lo.is_integer() and hi.is_integer()):
            raise SpecError(f"{at} = [{lo:g}, {hi:g}] needs whole-number bounds")
        args = (lo, hi)
    scale = entry.get("scale", False)
    if not isinstance(scale, bool):
        raise SpecError(f"{where}.scale must be true or false")
    name = entry.get("name", patterns[0])
    if not isinstance(name, str) or not name:
        raise SpecError(f"{where}.name must be a non-empty string")
    return Factor(name, tuple(matched), kind, args, scale)


def _triple(where: str, value: Any) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise SpecError(f"{where} = {value!r} must be a list of three numbers")
    return tuple(_number(f"{where}[{k}]", v) for k, v in enumerate(value))  # type: ignore[return-value]


def load_spec(spec: Path | str | Mapping[str, Any], fmu_dir: Path | None = None) -> Spec:
    """Parse and check a SPEC (a TOML file or its content as a dict); raises SpecError naming the field."""
    if isinstance(spec, (str, Path)):
        path = Path(spec)
        try:
            raw = tomllib.loads(path.read_text())
        except (OSError, tomllib.TOMLDecodeError) as err:
            raise SpecError(f"{path}: {err}") from None
        default_name = path.stem
    else:
        raw, default_name = dict(spec), "sweep"
    unknown = set(raw) - {"name", "scenario", "fixed", "vary", "draws", "seed", "metrics"}
    if unknown:
        raise SpecError(f"unknown top-level key(s) {', '.join(sorted(unknown))}")
    known = parameter_names(fmu_dir)

    scenario = raw.get("scenario", {})
    if not isinstance(scenario, dict):
        raise SpecError("[scenario] must be a table")
    extra = set(scenario) - {"task", "duration", "step", "coupling", "mode", "profile", "x0", "v0", "plant"}
    if extra:
        raise SpecError(f"scenario: unknown key(s) {', '.join(sorted(extra))}")
    task = scenario.get("task", "circle")
    if task not in TASKS:
        raise SpecError(f"scenario.task = {task!r} is not one of {', '.join(TASKS)}")
    duration = _number("scenario.duration", scenario.get("duration", 20.0))
    step = _number("scenario.step", scenario.get("step", 1e-3))
    if step <= 0 or duration <= 0 or abs(round(duration / step) * step - duration) > 1e-9 * duration:
        raise SpecError(f"scenario.duration = {duration:g} s must be a positive whole number of scenario.step = {step:g} s")
    coupling = scenario.get("coupling", "gauss-seidel")
    if coupling not in COUPLINGS:
        raise SpecError(f"scenario.coupling = {coupling!r} is not one of {', '.join(COUPLINGS)}")
    mode = scenario.get("mode", "gann")
    if mode not in MODES:
        raise SpecError(f"scenario.mode = {mode!r} is not one of {', '.join(MODES)}")
    plant = scenario.get("plant", PLANT)
    if plant not in PLANTS.values():
        raise SpecError(f"scenario.plant = {plant!r} is not one of {', '.join(PLANTS.values())}")
    x0 = _triple("scenario.x0", scenario.get("x0", list(Scenario("").x0)))
    v0 = _triple("scenario.v0", scenario.get("v0", list(Scenario("").v0)))

    fixed_raw = raw.get("fixed", {})
    if not isinstance(fixed_raw, dict):
        raise SpecError("[fixed] must be a table of parameter = value")
    fixed = dict(fixed_raw)
    if "profile" in scenario:
        fixed["controller.profile"] = scenario["profile"]
    for name, value in fixed.items():
        if name not in known:
            raise SpecError(f"fixed: {name!r} is no parameter of the FMUs{did_you_mean(name, known)}")
        if not isinstance(value, bool):
            _number(f"fixed.{name}", value)

    vary = raw.get("vary", [])
    if not isinstance(vary, list):
        raise SpecError("vary must be an array of tables ([[vary]])")
    factors = tuple(_factor(i, entry, known) for i, entry in enumerate(vary))
    names = [f.name for f in factors]
    if len(set(names)) != len(names):
        raise SpecError(f"vary: factor names must differ (got {names}); give each a name")
    owners: dict[str, str] = {}
    for f in factors:
        for p in f.parameters:
            if (p in owners or p in fixed) and not f.scale:
                raise SpecError(f"vary[{names.index(f.name)}]: {p} is also set by {owners.get(p, 'fixed')} "
                                "(a later factor may only scale it: scale = true)")
            owners.setdefault(p, f.name)
    if "controller.threads" in fixed or "controller.threads" in owners:
        raise SpecError("controller.threads: a sweep keeps it at 1 (its draws, one per core, already fill the cores: "
                        "a second thread per draw only adds contention; docs/performance.md §5)")

    draws = raw.get("draws", 1)
    if isinstance(draws, bool) or not isinstance(draws, int) or draws < 1:
        raise SpecError(f"draws = {draws!r} must be a positive whole number")
    seed = raw.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SpecError(f"seed = {seed!r} must be a non-negative whole number")
    metrics = raw.get("metrics", list(METRICS))
    if not isinstance(metrics, list) or not metrics:
        raise SpecError("metrics must be a non-empty list")
    for m in metrics:
        if m not in METRICS:
            raise SpecError(f"metrics: {m!r} is not one of {', '.join(METRICS)}{did_you_mean(str(m), METRICS)}")
    if "held" in metrics and "max_ratio" not in metrics:
        raise SpecError("metrics: 'held' needs 'max_ratio'")
    name = raw.get("name", default_name)
    if not isinstance(name, str) or not name or "/" in name:
        raise SpecError(f"name = {name!r} must be a non-empty string without '/'")
    return Spec(name, task, duration, step, coupling, mode, x0, v0, fixed, factors, draws, seed, tuple(metrics), known,
                plant)


def _sample(f: Factor, rng: np.random.Generator) -> float:
    lo, hi = f.args
    if f.distribution == "uniform":
        return float(rng.uniform(lo, hi))
    if f.distribution == "normal":
        return float(rng.normal(lo, hi))
    if f.distribution == "integers":
        return float(rng.integers(int(lo), int(hi), endpoint=True))
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def draws(spec: Spec) -> list[Draw]:
    """Every draw of the SPEC in index order: grid point g, replicate r -> index g * draws + r.
    Random factors come from the stream numpy.random.default_rng([seed, index]), so a draw does not
    depend on how many there are or where it runs."""
    out = []
    for g, point in enumerate(spec.grid):
        for r in range(spec.draws):
            index = g * spec.draws + r
            rng = np.random.default_rng([spec.seed, index])
            grid = iter(point)
            values = {f.name: next(grid) if f.distribution == "values" else _sample(f, rng) for f in spec.factors}
            params: dict[str, Any] = dict(spec.fixed)
            for f in spec.factors:
                for p in f.parameters:
                    params[p] = values[f.name] * params.get(p, spec.defaults[p]) if f.scale else values[f.name]
            split = {prefix: {k.split(".", 1)[1]: v for k, v in params.items() if k.startswith(prefix + ".")}
                     for prefix in SIMULATED}
            out.append(Draw(index, spec.seed, values, split["plant"], split["controller"]))
    return out


def scenario(spec: Spec, draw: Draw) -> Scenario:
    return Scenario(
        name=f"{spec.name}#{draw.index}", task=TASKS[spec.task](), x0=spec.x0, v0=spec.v0, mode=spec.mode,
        controller_params=draw.controller, plant_params=draw.plant, duration=spec.duration, step=spec.step,
        coupling=spec.coupling,
    )


# --- worker side ---------------------------------------------------------------------------------

@dataclass
class _Slaves:
    """A worker thread's two instances and the FMUs they came from."""
    fmus: Mapping[str, bytes]
    digest: str
    folder: tempfile.TemporaryDirectory
    plant: Slave
    controller: Slave


_LOCAL = threading.local()
"""Per worker thread: its `_Slaves`, reused from run to run."""


def _digest(fmus: Mapping[str, bytes]) -> str:
    return hashlib.sha256(b"".join(fmus[k] for k in SIMULATED)).hexdigest()


def _slaves(fmus: Mapping[str, bytes]) -> tuple[Slave, Slave, float]:
    """This thread's plant and controller, reset for a new run (created on first use or when the FMUs
    change), and the seconds that took. The FMUs are hashed only when a run brings other bytes objects
    than the last (a worker receives the scattered FMUs once and passes the same objects to every run;
    the FMUs of all platforms are megabytes, a hash per run would cost milliseconds)."""
    start = clock.perf_counter()
    cached: _Slaves | None = getattr(_LOCAL, "slaves", None)
    if cached and (all(cached.fmus[k] is fmus[k] for k in SIMULATED) or cached.digest == _digest(fmus)):
        cached.fmus = dict(fmus)
        cached.plant.reset()
        cached.controller.reset()
        return cached.plant, cached.controller, clock.perf_counter() - start
    _drop_slaves()
    folder = tempfile.TemporaryDirectory(prefix="sweep-fmus-")
    paths = {}
    for key in SIMULATED:
        paths[key] = Path(folder.name) / f"{PREFIXES[key]}.fmu"
        paths[key].write_bytes(fmus[key])
    plant = Slave(paths["plant"], "plant")
    try:
        controller = Slave(paths["controller"], "controller")
    except BaseException:
        plant.free()
        raise
    _LOCAL.slaves = _Slaves(dict(fmus), _digest(fmus), folder, plant, controller)
    return plant, controller, clock.perf_counter() - start


def _drop_slaves() -> None:
    cached: _Slaves | None = getattr(_LOCAL, "slaves", None)
    _LOCAL.slaves = None
    if cached:
        cached.plant.free()
        cached.controller.free()
        cached.folder.cleanup()


def metrics(result, selected: Sequence[str]) -> dict[str, Any]:
    """The row's metric columns of one recorded run (analysis.summarize on the true pose)."""
    s = analysis.summarize(result)
    row: dict[str, Any] = {}
    axes = analysis.AXES
    if "max_ratio" in selected:
        row.update({f"max_ratio_{a}": float(v) for a, v in zip(axes, s.max_ratio)})
        row["worst_ratio"] = float(s.max_ratio.max())
    if "held" in selected:
        row["held"] = bool(np.all(s.max_ratio < 1.0))
    if "rms" in selected:
        row.update({f"rms_last_{a}": float(v) for a, v in zip(axes, s.last_rms)})
    if "saturated" in selected:
        row["saturated"] = float(s.saturated.max())
    if "internal_force" in selected:
        row.update({f"force_rms_{a}": float(v) for a, v in zip(("x", "y", "m"), s.force_rms)})
        row.update({f"force_mean_{a}": float(v) for a, v in zip(("x", "y", "m"), s.force_mean)})
    if "outside_nn" in selected:
        row["outside_nn"] = float(s.outside_nn.max())
    if "roughness" in selected:
        row["roughness"] = s.roughness
    return row


def _row_head(spec: Spec, draw: Draw) -> dict[str, Any]:
    """The columns of a row that say which draw it is: index, seed, SPEC hash, factors, parameters."""
    row: dict[str, Any] = {"draw": draw.index, "seed": draw.seed, "spec": spec.digest}
    row.update({f"factor.{k}": v for k, v in draw.factors.items()})
    row.update({f"plant.{k}": v for k, v in draw.plant.items()})
    row.update({f"controller.{k}": v for k, v in draw.controller.items()})
    return row


def run_draw(spec: Spec, draw: Draw, fmus: Mapping[str, bytes]) -> dict[str, Any]:
    """Run one draw on this thread's instances; a failure is a row with status 'error' and the message."""
    start, started = clock.perf_counter(), clock.time()
    row = _row_head(spec, draw)
    setup = simulate = 0.0
    try:
        plant, controller, setup = _slaves(fmus)
        t0 = clock.perf_counter()
        result = cosimulate(plant, controller, scenario(spec, draw))
        simulate = clock.perf_counter() - t0
        row.update(metrics(result, spec.metrics))
        row.update(status="ok", error="")
    except (FMUError, ValueError, ArithmeticError) as err:
        _drop_slaves()  # an instance after an error is not reused
        row.update(status="error", error=str(err).strip() or type(err).__name__)
    except Exception as err:  # noqa: BLE001 -- any failure of one draw is that draw's row
        _drop_slaves()
        row.update(status="error", error="".join(traceback.format_exception_only(err)).strip())
    row.update(setup_time=setup, sim_time=simulate, wall_time=clock.perf_counter() - start, started=started,
               ended=clock.time(), worker=f"{os.uname().nodename}:{os.getpid()}")
    return row


# --- master side ---------------------------------------------------------------------------------


def results_path(spec: Spec, out: Path | None = None) -> Path:
    return out if out is not None else RESULTS / f"{spec.name}.parquet"


def read_results(path: Path) -> pd.DataFrame:
    """All rows of a results dataset, sorted by draw (empty without rows)."""
    files = sorted(path.glob("draw-*.parquet")) if path.is_dir() else []
    if not files:
        return pd.DataFrame()
    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True).sort_values("draw", ignore_index=True)


def _append(path: Path, row: Mapping[str, Any]) -> None:
    """Write one row as `draw-NNNNNN.parquet`, atomically (a crash leaves no partial file)."""
    target = path / f"draw-{row['draw']:06d}.parquet"
    tmp = target.with_suffix(".tmp")
    pd.DataFrame([row]).to_parquet(tmp, index=False)
    os.replace(tmp, target)


def _pending(spec: Spec, path: Path) -> tuple[list[Draw], int]:
    """The draws not in the results yet, and how many are; refuses results of another SPEC."""
    done = read_results(path)
    if not done.empty:
        other = set(done["spec"]) - {spec.digest}
        if other:
            raise SpecError(f"{path} holds results of a different SPEC (hash {min(other)}, this one "
                            f"{spec.digest}): give another output path or delete it")
    finished = set(done["draw"]) if not done.empty else set()
    return [d for d in draws(spec) if d.index not in finished], len(finished)


def fmu_bytes(fmu_dir: Path | None = None, plant: str = PLANT) -> dict[str, bytes]:
    """The two FMUs' files, the plant's from `plant`.fmu (its variables are BimanualPlant's)."""
    models = {"plant": plant, "controller": CONTROLLER}
    return {key: fmu_path(models[key], 2, fmu_dir).read_bytes() for key in SIMULATED}


def _killed_row(spec: Spec, draw: Draw, err: BaseException) -> dict[str, Any]:
    """The row of a draw whose task Dask gave up on (its workers died each time)."""
    row = _row_head(spec, draw)
    row.update(status="killed", error=f"{type(err).__name__}: {err}", setup_time=0.0, sim_time=0.0, wall_time=0.0,
               started=math.nan, ended=math.nan, worker="")
    return row


def run(
    spec: Spec | Path | str | Mapping[str, Any],
    out: Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    fmu_dir: Path | None = None,
    progress: bool = True,
) -> pd.DataFrame:
    """Run every draw of `spec` not yet in the results at `out` (default results/sweeps/<name>.parquet in the current folder)
    and return all rows. `scheduler`: address of an existing Dask scheduler; else a LocalCluster of
    `workers` (default: one per core) single-threaded worker processes; `serial`: in this process."""
    spec = spec if isinstance(spec, Spec) else load_spec(spec, fmu_dir)
    path = results_path(spec, out)
    path.mkdir(parents=True, exist_ok=True)
    todo, n_done = _pending(spec, path)
    fmus = fmu_bytes(fmu_dir, spec.plant)
    failed = 0
    with tqdm(total=spec.n_draws, initial=n_done, desc=spec.name, unit="run", disable=not progress) as bar:
        def finished(row: Mapping[str, Any]) -> None:
            nonlocal failed
            _append(path, row)
            failed += row["status"] != "ok"
            bar.set_postfix(failed=failed)
            bar.update()

        if serial:
            for draw in todo:
                finished(run_draw(spec, draw, fmus))
            _drop_slaves()
        elif todo:
            _run_on_dask(spec, todo, fmus, scheduler, workers, finished)
    return read_results(path)


def _run_on_dask(spec: Spec, todo: Sequence[Draw], fmus: Mapping[str, bytes], scheduler: str | None,
                 workers: int | None, finished) -> None:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        shared = client.scatter(dict(fmus), broadcast=True, hash=False)
        futures = {client.submit(run_draw, spec, d, shared, key=f"{spec.name}-{spec.digest}-{d.index}", pure=False): d
                   for d in todo}
        for future in as_completed(futures):
            draw = futures[future]
            try:
                row = future.result()
            except Exception as err:  # noqa: BLE001 -- e.g. KilledWorker: the draw becomes a 'killed' row
                row = _killed_row(spec, draw, err)
            finished(row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
