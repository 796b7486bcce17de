"""Co-simulation master: the plant and the controller FMU coupled by variable name.

Gauss-Seidel order at each communication point t_k = k h, k = 0 .. N-1 (N h = duration):

1. read the plant outputs y_p(t_k)                          (recorded at t_k)
2. set the controller inputs: plant outputs of the same name, and the reference
   x_d, xd_dot, xd_ddot at t_k computed by the master from the task
3. controller.doStep(t_k, h): a sampled controller, it samples its inputs at t_k
   and outputs the torque it holds over [t_k, t_k + h)
4. read the controller outputs                              (recorded at t_k)
5. set the plant inputs: controller outputs of the same name
6. plant.doStep(t_k, h)

Jacobi (`Scenario.coupling = "jacobi"`): step 5 moves before step 3 and uses the controller
outputs of t_{k-1} (at t_0 its initial outputs): both FMUs step from the values of the previous
communication point, one step of delay in the loop.

At t_N = duration, steps 1-4 run once more so that the last communication point
is recorded as well; the controller's experiment therefore ends at duration + h.

Initialization: instantiate both, setupExperiment, set the parameters, enter
initialization mode (both), exit it for the plant, read the plant outputs, set
the controller inputs, exit initialization mode for the controller.

"""

from __future__ import annotations

import ctypes
import difflib
import json
import shutil
import sys
import threading
import time as clock
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field
from functools import wraps
from pathlib import Path

import numpy as np
from tqdm import tqdm
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.logging import addLoggerProxy
from fmpy.model_description import ModelDescription
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from .paths import FMI_VERSIONS, fmu_folder, fmu_path
from .scenarios import Scenario

TYPES = ("Real", "Integer", "Boolean")
"""FMI base types the bench handles; Integer and Boolean are stored as int32."""
DTYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}
STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
REFERENCE = tuple(f"{base}[{k}]" for base in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3))
"""Controller inputs the master computes from the task, in the order of `Task.reference`."""
MAX_PRINTED_WARNINGS = 5
"""Per instance; further warnings are counted, not printed."""


class FMUError(RuntimeError):
    """An FMI call failed; the message carries what the FMU logged during that call."""


class UnknownVariable(KeyError):
    """A name that the model description does not declare (or declares with another causality)."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


@dataclass(frozen=True)
class Variable:
    """One scalar variable of a model description."""

    name: str
    vr: int
    type: str
    causality: str
    start: str | None = None


class Variables:
    """Name -> variable table of one FMU, with name resolution that fails clearly."""

    def __init__(self, instance: str, variables: Iterable[Variable]):
        self.instance = instance
        self.by_name = {v.name: v for v in variables}

    def names(self, causality: str, type_: str | None = None) -> list[str]:
        """Names of the given causality (and type), in value-reference order."""
        found = [v for v in self.by_name.values() if v.causality == causality and type_ in (None, v.type)]
        return [v.name for v in sorted(found, key=lambda v: v.vr)]

    def resolve(self, names: Sequence[str], causality: str | Iterable[str]) -> list[Variable]:
        """The variables called `names`; `UnknownVariable` names the culprit and similar names."""
        allowed = {causality} if isinstance(causality, str) else set(causality)
        out = []
        for name in names:
            var = self.by_name.get(name)
            if var is None:
                close = difflib.get_close_matches(name, self.by_name, n=4)
                hint = f"; similar: {', '.join(close)}" if close else ""
                raise UnknownVariable(f"{self.instance}: no variable named {name!r}{hint}")
            if var.causality not in allowed:
                raise UnknownVariable(
                    f"{self.instance}: {name!r} is a {var.causality}, expected {' or '.join(sorted(allowed))}"
                )
            out.append(var)
        return out

    def start_values(self, causality: str = "parameter") -> dict[str, float]:
        """Start values (as numbers) of all variables of `causality`."""
        values = {}
        for name in self.names(causality):
            start = self.by_name[name].start
            if start is not None:
                values[name] = float({"true": 1, "false": 0}.get(start, start))
        return values


def read_variables(instance: str, fmu: Path | ModelDescription) -> Variables:
    """The variable table of an FMU (or of its parsed model description)."""
    md = fmu if isinstance(fmu, ModelDescription) else read_model_description(str(fmu))
    return Variables(
        instance,
        (Variable(v.name, v.valueReference, v.type, v.causality, v.start) for v in md.modelVariables),
    )


@dataclass(frozen=True)
class LogMessage:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{STATUS[self.status] if self.status < len(STATUS) else self.status}] {self.category}: {self.message}"


def _fmi_call(method):
    """Time the call and turn fmpy's FMICallException into an FMUError with the logged messages."""

    @wraps(method)
    def wrapper(self, *args):
        start, mark = clock.perf_counter(), len(self.messages)
        try:
            return method(self, *args)
        except FMICallException as err:
            logged = "\n  ".join(map(str, self.messages[mark:])) or "(nothing logged)"
            raise FMUError(f"{self.name}: {err.function} returned {STATUS[err.status]}:\n  {logged}") from None
        finally:
            self.call_time += clock.perf_counter() - start

    return wrapper


class InputPort:
    """Values for a fixed list of Real inputs, resolved once to value references.

    Fill `values` in place, then `push()` sends them in one fmi2SetReal call.
    """

    def __init__(self, slave: Slave, names: Sequence[str]):
        self.names = list(names)
        self.values = np.zeros(len(self.names))
        vrs = np.array([v.vr for v in slave.vars.resolve(self.names, "input")], dtype=np.uint32)
        self._vrs = vrs  # keeps the buffer alive
        self._args = (
            vrs.ctypes.data_as(ctypes.POINTER(ctypes.c_uint)),
            len(vrs),
            self.values.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
        )
        self._slave = slave

    def push(self) -> None:
        self._slave.set_real(*self._args)


_LIVE: dict[bytes, Slave] = {}
"""Instantiated slaves by instance name, for the logger (the only process-wide state of the
master; changed only under `_LIVE_LOCK`, so slaves may be created and freed on any thread)."""
_LIVE_LOCK = threading.Lock()


def _register(slave: Slave, name: str, unique: bool) -> str:
    """Enter `slave` under `name`, or with `unique` under the first free `name`, `name-2`, ...;
    returns the name. A taken name without `unique` raises ValueError."""
    with _LIVE_LOCK:
        candidate, n = name, 1
        while candidate.encode() in _LIVE:
            if not unique:
                raise ValueError(f"an instance named {name!r} already exists: instance names route the log")
            n += 1
            candidate = f"{name}-{n}"
        _LIVE[candidate.encode()] = slave
        return candidate


def _unregister(slave: Slave) -> None:
    with _LIVE_LOCK:
        if _LIVE.get(slave.name.encode()) is slave:
            del _LIVE[slave.name.encode()]


def _dispatch(_env, instance: bytes, status: int, category: bytes, message: bytes) -> None:
    """The one logger of all slaves: fmpy's varargs proxy keeps a single, process-wide Python target,
    so every slave registers this function and messages are routed by instance name."""
    slave = _LIVE.get(instance)
    if slave is None:
        print(f"{(instance or b'?').decode(errors='replace')}: {(message or b'').decode(errors='replace')}",
              file=sys.stderr)
    else:
        slave._log(_env, instance, status, category, message)


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)


class Slave:
    """One FMI 2.0 co-simulation instance on fmpy's FMU2Slave, addressed by variable names.

    `outputs[type]` lists the outputs of each type in value-reference order; `read()`
    fetches all of them with one get call per type. `call_time` accumulates the time
    spent in FMI calls. With `logging_on` the FMU logs every declared category except
    `quiet` (by default its per-call trace `logCalls`); errors are logged in any case.

    The per-step calls (`do_step`, `set_real`, `read`, and the closures of `row_reader`
    and `row_writer`) call the library's functions directly through ctypes function
    pointers bound once (fmpy's per-call wrapper costs a few µs per call); a status
    above Warning raises `FMUError` with the messages logged during the call, as the
    other calls do through fmpy.

    Instance names route the log, so they are unique in the process: a taken `name` raises
    ValueError, or with `unique` the instance is named `name-2`, `name-3`, ... instead. Slaves on
    different threads are independent (each loads its own copy of the library).
    """

    def __init__(self, fmu: Path, name: str, logging_on: bool = True, quiet: Sequence[str] = ("logCalls",),
                 unique: bool = False):
        self.messages: list[LogMessage] = []
        self._instantiated = False
        self._unzipdir = None
        self.name = _register(self, name, unique)
        try:
            self._open(fmu, logging_on, quiet)
        except BaseException:
            self.free()
            raise

    def _open(self, fmu: Path, logging_on: bool, quiet: Sequence[str]) -> None:
        name = self.name
        md = read_model_description(str(fmu))
        self.vars = read_variables(name, md)
        self.warnings = 0
        self.call_time = 0.0
        self.outputs = {t: self.vars.names("output", t) for t in TYPES}
        self._out_vrs = {
            t: np.array([self.vars.by_name[n].vr for n in names], dtype=np.uint32)
            for t, names in self.outputs.items()
        }
        self._out_vr_ptrs = {t: v.ctypes.data_as(ctypes.POINTER(ctypes.c_uint)) for t, v in self._out_vrs.items()}
        self._unzipdir = extract(str(fmu))
        self._fmu = FMU2Slave(
            guid=md.guid,
            modelIdentifier=md.coSimulation.modelIdentifier,
            unzipDirectory=self._unzipdir,
            instanceName=name,
        )
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = _LOGGER
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self._callbacks))
        self._instantiate(logging_on)
        self._bind_raw()
        if logging_on:
            self._set_debug_logging([c.name for c in md.logCategories if c.name not in quiet])

    def _log(self, _env, _instance, status: int, category: bytes, message: bytes) -> None:
        """The FMI 2.0 logger of this instance: [`_keep`]."""
        self._keep(status, category, message)

    def _keep(self, status: int, category: bytes, message: bytes) -> None:
        """Keep a message of this instance; print the first warnings (shared with the FMI 3.0 binding)."""
        entry = LogMessage(status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace"))
        self.messages.append(entry)
        if status == 1:
            self.warnings += 1
            if self.warnings <= MAX_PRINTED_WARNINGS:
                suffix = " (further warnings are counted, not printed)" if self.warnings == MAX_PRINTED_WARNINGS else ""
                tqdm.write(f"{self.name}: {entry}{suffix}", file=sys.stderr)  # keeps a progress bar intact

    def _instantiate(self, logging_on: bool) -> None:
        try:
            self._fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        except Exception as err:
            logged = "\n  ".join(map(str, self.messages)) or "(nothing logged)"
            raise FMUError(f"{self.name}: fmi2Instantiate failed ({err}):\n  {logged}") from None
        self._instantiated = True

    def _bind_raw(self) -> None:
        """ctypes function pointers of the per-step calls (our own objects: fmpy's are left alone)."""
        dll, vp, size = self._fmu.dll, ctypes.c_void_p, ctypes.c_size_t

        def bind(name: str, *argtypes):
            function = dll[name]  # a new function pointer object (attribute access would share fmpy's)
            function.argtypes, function.restype = argtypes, ctypes.c_int
            return function

        self._component = self._fmu.component
        self._c_do_step = bind("fmi2DoStep", vp, ctypes.c_double, ctypes.c_double, ctypes.c_int)
        self._c_set_real = bind("fmi2SetReal", vp, vp, size, vp)
        self._c_get = {t: bind(f"fmi2Get{t}", vp, vp, size, vp) for t in TYPES}

    def _failed(self, function: str, status: int, mark: int) -> FMUError:
        """The error of a raw call that returned `status` (> Warning); `mark`: messages before the call."""
        logged = "\n  ".join(map(str, self.messages[mark:])) or "(nothing logged)"
        name = STATUS[status] if 0 <= status < len(STATUS) else str(status)
        return FMUError(f"{self.name}: {function} returned {name}:\n  {logged}")

    @_fmi_call
    def _set_debug_logging(self, categories: list[str]) -> None:
        self._fmu.setDebugLogging(True, categories)

    @_fmi_call
    def setup_experiment(self, start: float, stop: float | None) -> None:
        self._fmu.setupExperiment(startTime=start, stopTime=stop)

    @_fmi_call
    def enter_initialization_mode(self) -> None:
        self._fmu.enterInitializationMode()

    @_fmi_call
    def exit_initialization_mode(self) -> None:
        self._fmu.exitInitializationMode()

    @_fmi_call
    def terminate(self) -> None:
        self._fmu.terminate()

    def reset(self) -> None:
        """fmi2Reset: back to the state after instantiation, for the next run; the messages,
        warning count and call time start again from zero."""
        self._reset()
        self.messages.clear()
        self.warnings = 0
        self.call_time = 0.0

    @_fmi_call
    def _reset(self) -> None:
        self._fmu.reset()

    def do_step(self, t: float, h: float) -> None:
        start, mark = clock.perf_counter(), len(self.messages)
        status = self._c_do_step(self._component, t, h, 1)
        self.call_time += clock.perf_counter() - start
        if status > 1:
            raise self._failed("fmi2DoStep", status, mark)

    def set_real(self, vrs, n: int, values) -> None:
        """fmi2SetReal; `vrs` and `values`: ctypes pointers (or addresses) of n value references / doubles."""
        start, mark = clock.perf_counter(), len(self.messages)
        status = self._c_set_real(self._component, vrs, n, values)
        self.call_time += clock.perf_counter() - start
        if status > 1:
            raise self._failed("fmi2SetReal", status, mark)

    def set_parameters(self, values: Mapping[str, float | int | bool]) -> None:
        """Set parameters (or inputs' start values) by name, one set call per type."""
        by_type: dict[str, list[tuple[int, float]]] = {}
        for var, value in zip(self.vars.resolve(list(values), ("parameter", "input")), values.values()):
            by_type.setdefault(var.type, []).append((var.vr, value))
        for type_, pairs in by_type.items():
            vrs, vals = zip(*pairs)
            self._set(type_, list(vrs), list(vals))

    @_fmi_call
    def _set(self, type_: str, vrs: list[int], values: list) -> None:
        if type_ == "Real":
            self._fmu.setReal(vrs, [float(v) for v in values])
        elif type_ == "Integer":
            self._fmu.setInteger(vrs, [int(v) for v in values])
        elif type_ == "Boolean":
            self._fmu.setBoolean(vrs, [bool(v) for v in values])
        else:
            raise TypeError(f"{self.name}: cannot set a {type_} variable")

    def input_port(self, names: Sequence[str]) -> InputPort:
        """A port for the Real inputs `names` (resolved now; unknown names raise)."""
        return InputPort(self, names)

    def read(self, rows: Mapping[str, np.ndarray]) -> None:
        """Write all outputs into `rows[type]` (contiguous float64 / int32 rows)."""
        start, mark = clock.perf_counter(), len(self.messages)
        try:
            for type_, row in rows.items():
                n = len(self._out_vrs[type_])
                if n == 0:
                    continue
                if row.dtype != DTYPES[type_] or row.shape != (n,) or not row.flags.c_contiguous:
                    raise ValueError(f"{self.name}: {type_} outputs need a contiguous {DTYPES[type_].__name__} row of {n}")
                status = self._c_get[type_](self._component, self._out_vr_ptrs[type_], n, row.ctypes.data)
                if status > 1:
                    raise self._failed(f"fmi2Get{type_}", status, mark)
        finally:
            self.call_time += clock.perf_counter() - start

    def row_reader(self, arrays: Mapping[str, np.ndarray]) -> Callable[[int], None]:
        """`read_row(k)`: all outputs into row k of `arrays[type]` (C-contiguous (rows, n_outputs)
        arrays of the type's dtype, kept alive by the closure); what `read` does, without the
        per-call dictionary and ctypes pointer objects (the addresses are computed)."""
        calls = []
        n_rows = min((len(a) for a in arrays.values()), default=0)
        for type_, array in arrays.items():
            n = len(self._out_vrs[type_])
            if n == 0:
                continue
            if array.dtype != DTYPES[type_] or array.ndim != 2 or array.shape[1] != n or not array.flags.c_contiguous:
                raise ValueError(f"{self.name}: {type_} outputs need a C-contiguous (rows, {n}) array")
            calls.append((self._c_get[type_], f"fmi2Get{type_}", self._out_vr_ptrs[type_], n, array.ctypes.data,
                          array.strides[0], array))
        component, messages, perf_counter = self._component, self.messages, clock.perf_counter

        def read_row(k: int) -> None:
            if not 0 <= k < n_rows:
                raise IndexError(f"row {k} of {n_rows}")
            start, mark = perf_counter(), len(messages)
            try:
                for function, name, vrs, n, base, stride, _ in calls:
                    status = function(component, vrs, n, base + k * stride)
                    if status > 1:
                        raise self._failed(name, status, mark)
            finally:
                self.call_time += perf_counter() - start

        return read_row

    def row_writer(self, names: Sequence[str], source: np.ndarray, columns: Sequence[int]) -> Callable[[int], None]:
        """`write_row(k)`: set the Real inputs `names` to `source[k, columns]` in one fmi2SetReal call.
        Where `columns` is a run of consecutive columns of a C-contiguous float64 `source`, the FMU
        reads them in place; otherwise they are gathered into a buffer first."""
        vrs = np.array([v.vr for v in self.vars.resolve(list(names), "input")], dtype=np.uint32)
        cols = np.asarray(columns, dtype=np.intp)
        if source.dtype != np.float64 or source.ndim != 2 or len(cols) != len(vrs):
            raise ValueError(f"{self.name}: a float64 (rows, columns) source with one column per input is needed")
        n, n_rows = len(vrs), len(source)
        set_real, component, vr_ptr = self._c_set_real, self._component, vrs.ctypes.data
        in_place = source.flags.c_contiguous and n > 0 and bool(np.all(cols == cols[0] + np.arange(n)))
        if in_place:
            base, stride = source.ctypes.data + int(cols[0]) * 8, source.strides[0]
        else:
            buffer = np.zeros(n)
            base, stride = buffer.ctypes.data, 0
        messages, perf_counter = self.messages, clock.perf_counter

        def write_row(k: int) -> None:
            if not 0 <= k < n_rows:
                raise IndexError(f"row {k} of {n_rows}")
            if not in_place:
                np.take(source[k], cols, out=buffer)
            start, mark = perf_counter(), len(messages)
            status = set_real(component, vr_ptr, n, base + k * stride)
            self.call_time += perf_counter() - start
            if status > 1:
                raise self._failed("fmi2SetReal", status, mark)

        write_row.keep = (vrs, source, cols, None if in_place else buffer)  # type: ignore[attr-defined]
        return write_row

    def free(self) -> None:
        """Free the instance, unload the library and delete the extracted FMU (idempotent)."""
        if self._instantiated:
            self._instantiated = False
            self._fmu.freeInstance()
        _unregister(self)
        if self._unzipdir:
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            self._unzipdir = None


@dataclass(frozen=True)
class Coupling:
    """Where each input comes from. Names are equal on both sides of a connection."""

    controller_from_plant: list[str]
    controller_from_reference: list[str]
    plant_from_controller: list[str]


def couple(plant: Variables, controller: Variables) -> Coupling:
    """Connect every Real input by name; any input without a source raises `UnknownVariable`."""
    from_plant, from_reference = [], []
    plant_outputs = set(plant.names("output", "Real"))
    controller_outputs = set(controller.names("output", "Real"))
    for kind, vars_ in (("controller", controller), ("plant", plant)):
        other = [n for n in vars_.names("input") if vars_.by_name[n].type != "Real"]
        if other:
            raise UnknownVariable(f"{kind}: non-Real inputs are not coupled: {other}")
    for name in controller.names("input", "Real"):
        if name in REFERENCE:
            from_reference.append(name)
        elif name in plant_outputs:
            from_plant.append(name)
        else:
            raise UnknownVariable(f"controller input {name!r} has no source: no plant output and no reference of that name")
    missing = [n for n in plant.names("input", "Real") if n not in controller_outputs]
    if missing:
        raise UnknownVariable(f"plant inputs without a controller output of the same name: {missing}")
    return Coupling(from_plant, from_reference, plant.names("input", "Real"))


@dataclass
class Result:
    """Recorded co-simulation: `signals['<fmu>.<variable>'][k]` at `time[k]`.

    `<fmu>` is 'plant', 'controller' or 'reference' (the x_d fed to the controller).
    `parameters['<fmu>.<name>']` are the parameter values in effect (start values
    with the scenario's overrides). `fmu_time` is the wall time spent in each FMU's calls.
    """

    scenario: str
    mode: str
    time: np.ndarray
    signals: dict[str, np.ndarray]
    parameters: dict[str, float]
    wall_time: float
    fmu_time: dict[str, float] = field(default_factory=dict)
    warnings: dict[str, int] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def stack(self, fmt: str, indices: Iterable[int] = (1, 2, 3)) -> np.ndarray:
        """Columns `fmt.format(k)` side by side, e.g. stack('plant.left.q[{}]') -> (n, 3)."""
        return np.column_stack([self.signals[fmt.format(k)] for k in indices])

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return float(self.time[-1] - self.time[0]) / self.wall_time

    def save(self, path: Path) -> None:
        meta = {k: getattr(self, k) for k in ("scenario", "mode", "parameters", "wall_time", "fmu_time", "warnings")}
        np.savez_compressed(
            path, time=self.time, meta=np.array(json.dumps(meta)), **{f"signal:{k}": v for k, v in self.signals.items()}
        )

    @classmethod
    def load(cls, path: Path) -> Result:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            signals = {k.removeprefix("signal:"): z[k] for k in z.files if k.startswith("signal:")}
            return cls(time=z["time"], signals=signals, **meta)


class Recorder:
    """Preallocated (n_points, n_outputs) arrays, one per FMU and type."""

    def __init__(self, n: int, outputs: Mapping[str, Mapping[str, list[str]]]):
        self.outputs = outputs
        self.arrays = {
            (fmu, t): np.zeros((n, len(names)), dtype=DTYPES[t])
            for fmu, by_type in outputs.items()
            for t, names in by_type.items()
        }

    def rows(self, fmu: str, k: int) -> dict[str, np.ndarray]:
        return {t: self.arrays[fmu, t][k] for t in self.outputs[fmu]}

    def store(self, k: int, source: Recorder, j: int = 0) -> None:
        """Copy row `j` of `source` (same outputs) into row `k`."""
        for key, array in self.arrays.items():
            array[k] = source.arrays[key][j]

    def signals(self) -> dict[str, np.ndarray]:
        out = {}
        for (fmu, t), array in self.arrays.items():
            for j, name in enumerate(self.outputs[fmu][t]):
                column = np.ascontiguousarray(array[:, j])
                out[f"{fmu}.{name}"] = column.astype(bool) if t == "Boolean" else column
        return out


def _row_reader(slave, recorder: Recorder, fmu: str) -> Callable[[int], None]:
    """`read(k)`: the outputs of `slave` into row k of `recorder` (`Slave.row_reader`, or
    `read(rows)` for other objects with the Slave interface, such as the tests' fakes)."""
    if hasattr(slave, "row_reader"):
        return slave.row_reader({t: recorder.arrays[fmu, t] for t in recorder.outputs[fmu]})
    return lambda k: slave.read(recorder.rows(fmu, k))


def _row_writer(slave, names: Sequence[str], source: np.ndarray, columns: np.ndarray) -> Callable[[int], None]:
    """`write(k)`: the inputs `names` of `slave` from `source[k, columns]` (`Slave.row_writer`, or an
    input port for other objects with the Slave interface)."""
    if hasattr(slave, "row_writer"):
        return slave.row_writer(names, source, columns)
    port, cols = slave.input_port(names), np.asarray(columns, dtype=np.intp)

    def write(k: int) -> None:
        np.take(source[k], cols, out=port.values)
        port.push()

    return write


def check_shared_parameters(parameters: Mapping[str, float]) -> None:
    """Parameters that both FMUs declare under one name (the torque limits `tau_max[k]`) describe
    one physical quantity: raise ValueError, naming each, unless they have the same value."""
    differ = [
        f"{name} = {parameters['plant.' + name]:g} in the plant, {parameters[key]:g} in the controller"
        for key in parameters
        if key.startswith("controller.")
        and (name := key.removeprefix("controller.")) in {k.removeprefix("plant.") for k in parameters if k.startswith("plant.")}
        and parameters["plant." + name] != parameters[key]
    ]
    if differ:
        raise ValueError("parameters shared by both FMUs must agree: " + "; ".join(differ))


def cosimulate(
    plant: Slave,
    controller: Slave,
    scenario: Scenario,
    progress: Callable[[int], None] | None = None,
    record_every: int = 1,
) -> Result:
    """Run `scenario` on two instantiated slaves (see the module docstring for the order).

    `progress(n)` is called now and then with the number of steps done since the last call.
    `record_every` = m > 1 records only the communication points t = 0, m h, 2 m h, ... (the
    number of steps must be a multiple of m): a long run keeps n/m samples in memory, not n.
    The coupling itself is unchanged (every step goes through a one-row buffer).
    """
    h, duration = scenario.step, scenario.duration
    n_steps = round(duration / h)
    if n_steps < 1 or abs(n_steps * h - duration) > 1e-9 * max(duration, 1.0):
        raise ValueError(f"duration {duration} s is not a whole number of {h} s steps")
    every = record_every
    if every < 1 or n_steps % every:
        raise ValueError(f"record_every = {every} does not divide the {n_steps} steps")
    time = np.arange(n_steps + 1) * h
    reference = np.column_stack(scenario.task.reference(time))
    coupling = couple(plant.vars, controller.vars)
    ref_cols = [REFERENCE.index(n) for n in coupling.controller_from_reference]

    outputs = {"plant": plant.outputs, "controller": controller.outputs}
    rec = Recorder(n_steps // every + 1, outputs)
    live = rec if every == 1 else Recorder(1, outputs)  # the rows the coupling goes through
    from_plant = np.array([plant.outputs["Real"].index(n) for n in coupling.controller_from_plant], dtype=np.intp)
    from_controller = np.array(
        [controller.outputs["Real"].index(n) for n in coupling.plant_from_controller], dtype=np.intp
    )
    reference_in = np.ascontiguousarray(reference[:, ref_cols])
    # Per-step transfers, bound once: outputs into row j of `live`, inputs from rows of arrays.
    # The controller's plant-sourced inputs are set in the plant's column order, so that they
    # are one run of consecutive columns that the FMU reads in place.
    read_plant, read_controller = _row_reader(plant, live, "plant"), _row_reader(controller, live, "controller")
    plant_real, controller_real = live.arrays["plant", "Real"], live.arrays["controller", "Real"]
    order = np.argsort(from_plant, kind="stable")
    feed_from_plant = _row_writer(
        controller, [coupling.controller_from_plant[i] for i in order], plant_real, from_plant[order]
    )
    feed_reference = _row_writer(
        controller, coupling.controller_from_reference, reference_in, np.arange(reference_in.shape[1])
    )
    feed_plant = _row_writer(plant, coupling.plant_from_controller, controller_real, from_controller)
    plant_params, controller_params = scenario.plant_parameters(), scenario.controller_parameters()
    parameters = {f"plant.{k}": float(v) for k, v in {**plant.vars.start_values(), **plant_params}.items()}
    parameters.update(
        {f"controller.{k}": float(v) for k, v in {**controller.vars.start_values(), **controller_params}.items()}
    )
    check_shared_parameters(parameters)

    start = clock.perf_counter()
    plant.setup_experiment(0.0, duration)
    controller.setup_experiment(0.0, duration + h)
    plant.set_parameters(plant_params)
    controller.set_parameters(controller_params)
    plant.enter_initialization_mode()
    controller.enter_initialization_mode()
    plant.exit_initialization_mode()
    read_plant(0)
    feed_from_plant(0)
    feed_reference(0)
    controller.exit_initialization_mode()
    jacobi = scenario.coupling == "jacobi"
    if jacobi:
        read_controller(0)  # its initial outputs drive the plant over [t_0, t_1)

    report_every = max(1, n_steps // 200)
    times = time.tolist()  # Python floats: no numpy scalar per step
    for k in range(n_steps + 1):
        t = times[k]
        j = k if every == 1 else 0
        if k:
            read_plant(j)
            feed_from_plant(j)
            feed_reference(k)
        if jacobi and k < n_steps:
            feed_plant(j - 1 if every == 1 and k else j)  # the controller outputs of t_{k-1}
        controller.do_step(t, h)
        read_controller(j)
        if every > 1 and k % every == 0:
            rec.store(k // every, live)
        if k == n_steps:
            break
        if not jacobi:
            feed_plant(j)
        plant.do_step(t, h)
        if progress and (k + 1) % report_every == 0:
            progress(report_every)
    plant.terminate()
    controller.terminate()
    wall = clock.perf_counter() - start
    if progress:
        progress(n_steps - (n_steps // report_every) * report_every)

    signals = rec.signals()
    recorded = reference[::every]
    signals.update({f"reference.{n}": np.ascontiguousarray(recorded[:, j]) for j, n in enumerate(REFERENCE)})
    return Result(
        scenario=scenario.name,
        mode=scenario.mode,
        time=np.ascontiguousarray(time[::every]),
        signals=signals,
        parameters=parameters,
        wall_time=wall,
        fmu_time={"plant": plant.call_time, "controller": controller.call_time},
        warnings={"plant": plant.warnings, "controller": controller.warnings},
    )


def open_slave(fmu: Path, name: str, fmi: int = 2, **kwargs) -> Slave:
    """A `Slave` (FMI 2.0) or a `bench.fmi3_binding.Slave3` (FMI 3.0, same interface) of `fmu`."""
    if fmi == 3:
        from .fmi3_binding import Slave3

        kwargs.pop("unique", None)  # its logger is per instance: names need not be unique
        return Slave3(fmu, name, **kwargs)
    fmu_folder(fmi)
    return Slave(fmu, name, **kwargs)


def run(
    scenario: Scenario,
    fmu_dir: Path | None = None,
    progress: Callable[[int], None] | None = None,
    record_every: int = 1,
    fmi: int = 2,
) -> Result:
    """Instantiate both FMUs of FMI version `fmi` from `fmu_dir` (default: `fmu_folder(fmi)`), run
    `scenario`, free the instances (`record_every`: see cosimulate)."""
    with ExitStack() as stack:
        plant = open_slave(fmu_path("BimanualPlant", fmi, fmu_dir), "plant", fmi, unique=True)
        stack.callback(plant.free)
        controller = open_slave(fmu_path("GannController", fmi, fmu_dir), "controller", fmi, unique=True)
        stack.callback(controller.free)
        return cosimulate(plant, controller, scenario, progress, record_every)
