"""FMI 2.0 co-simulation binding of the bench: `Slave`, one instance addressed by variable names."""

from __future__ import annotations

import ctypes
import shutil
import sys
import threading
import time as clock
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
from tqdm import tqdm
from fmpy import calloc, extract, free, read_model_description
from fmpy.logging import addLoggerProxy
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from .slave import MAX_PRINTED_WARNINGS, STATUS, FMUError, InputPort, LogMessage, _fmi_call
from .variables import DTYPES, TYPES, read_variables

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
