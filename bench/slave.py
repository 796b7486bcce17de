"""What the bench's two FMI bindings share (`bench.fmi2_binding.Slave`, `bench.fmi3_binding.Slave3`).

`BaseSlave` holds one co-simulation instance addressed by scalar variable names: it keeps the
instance's log messages (its own callback, no routing through process-wide state), reports a
failed call with the messages logged during it, times every FMI call (`call_time`; the DoStep
calls alone also in `step_time`), sets parameters by name,
and reads outputs into / writes inputs from rows of preallocated arrays. A binding supplies the
variable table, the instantiation, the raw function pointers of the per-step calls and the few
calls whose signatures differ between FMI 2.0 and 3.0.

The per-step calls (`do_step`, and the closures of `row_reader` and `row_writer`) call the
library's functions directly through ctypes function pointers bound once (fmpy's per-call wrapper
costs a few µs per call); a status above Warning raises `FMUError` with the messages logged during
the call, as the other calls do through fmpy.
"""

from __future__ import annotations

import ctypes
import shutil
import sys
import time as clock
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import wraps
from itertools import pairwise
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.model_description import ModelDescription
from tqdm import tqdm

from .variables import DTYPES, TYPES, Variable, Variables

STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
MAX_PRINTED_WARNINGS = 5
"""Per instance; further warnings are counted, not printed."""
MAX_RUNS = 3
"""A row writer sets at most this many runs of consecutive columns in place, one call each (a
call costs less than gathering the row; more runs are gathered into one call)."""


class FMUError(RuntimeError):
    """An FMI call failed; the message carries what the FMU logged during that call."""


@dataclass(frozen=True)
class LogMessage:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{STATUS[self.status] if self.status < len(STATUS) else self.status}] {self.category}: {self.message}"


def fmi_call(method):
    """Time the call and turn fmpy's FMICallException into an FMUError with the logged messages."""

    @wraps(method)
    def wrapper(self, *args):
        start, mark = clock.perf_counter(), len(self.messages)
        try:
            return method(self, *args)
        except FMICallException as err:
            raise FMUError(f"{self.name}: {err.function} returned {STATUS[err.status]}:\n  {self._logged(mark)}") from None
        finally:
            self.call_time += clock.perf_counter() - start

    return wrapper


class RowFunction(NamedTuple):
    """An FMI get or set call with every argument but the values bound:
    `function(*before, pointer to the values, *after)` returns the status. `function` is an
    untyped ctypes function pointer (`BaseSlave._untyped`), so every argument is a ctypes object
    (ctypes converts nothing per call)."""

    function: Callable[..., int]
    name: str
    """The FMI function, for error messages."""
    before: tuple
    after: tuple
    keep: object = None
    """What the pointers among the arguments point into (value references), kept alive with it."""


class RowCall(NamedTuple):
    """A `RowFunction` whose values are row k of a buffer: the `view` of its memory, `offset` bytes
    to row 0 and `stride` bytes per row (0: one row for every k); `copy(k)`, if any, then moves
    the values from that buffer into row k of the caller's array."""

    call: RowFunction
    view: ctypes.Array
    offset: int
    stride: int
    copy: Callable[[int], None] | None = None


def memory_view(array: np.ndarray) -> ctypes.Array:
    """The memory of a C-contiguous `array` as a ctypes byte array (no copy; the caller keeps
    `array` alive as long as the view is used)."""
    if not array.flags.c_contiguous:
        raise ValueError("a C-contiguous array is needed")
    return (ctypes.c_char * max(array.nbytes, 1)).from_address(array.ctypes.data)


class BaseSlave(ABC):
    """One co-simulation instance on fmpy, addressed by variable names; see the module docstring.

    `outputs[type]` lists the outputs of each type in value-reference order; `read()` fetches all
    of them. `call_time` accumulates the time spent in FMI calls, `step_time` in the DoStep calls. With `logging_on` the FMU logs
    every declared category except `quiet` (by default its per-call trace `logCalls`); errors are
    logged in any case. Each instance owns its logger callback, so slaves on different threads are
    independent (each also loads its own copy of the library) and names need not be unique.
    """

    def __init__(self, fmu: Path, name: str, logging_on: bool = True, quiet: Sequence[str] = ("logCalls",)):
        self.name = name
        self.messages: list[LogMessage] = []
        self.warnings = 0
        self.call_time = 0.0
        self.step_time = 0.0
        self._instantiated = False
        self._unzipdir: str | None = None
        try:
            md = read_model_description(str(fmu))
            self.vars = self._variable_table(fmu, md)
            self.outputs = {t: self.vars.names("output", t) for t in TYPES}
            self._unzipdir = extract(str(fmu))
            self._fmu = self._instantiate(md, logging_on)
            self._instantiated = True
            self._component = self._fmu.component
            self._bind_raw()
            if logging_on:
                self._set_debug_logging([c.name for c in md.logCategories if c.name not in quiet])
        except BaseException:
            self.free()
            raise

    # -- what a binding supplies -----------------------------------------------------------------

    fmpy_class: type
    """fmpy's slave class of the FMI version."""
    instantiate_function: str
    """The FMI function that instantiates, for the error message."""

    @abstractmethod
    def _variable_table(self, fmu: Path, md: ModelDescription) -> Variables:
        """The scalar variable table of the FMU."""

    @abstractmethod
    def _instantiate_fmu(self, fmu: Any, logging_on: bool) -> None:
        """Instantiate the fmpy slave `fmu` with this instance's logger (`_keep`)."""

    @abstractmethod
    def _bind_raw(self) -> None:
        """The ctypes function pointers of the per-step calls (`_bind`)."""

    @abstractmethod
    def _getters(self, type_: str, array: np.ndarray) -> list[RowCall]:
        """The get calls that fill a row of `array` (C-contiguous, (rows, outputs)) with the
        outputs of `type_`."""

    @abstractmethod
    def _real_setter(self, names: list[str]) -> RowFunction:
        """The set call of len(names) doubles for the Real inputs `names`; unknown names raise."""

    @abstractmethod
    def _set_values(self, pairs: list[tuple[Variable, float | int | bool]]) -> None:
        """Set the resolved parameters or inputs `pairs`."""

    @abstractmethod
    def setup_experiment(self, start: float, stop: float | None) -> None:
        """The experiment's start and stop time (None: no stop time)."""

    @abstractmethod
    def enter_initialization_mode(self) -> None:
        """Enter initialization mode."""

    @abstractmethod
    def do_step(self, t: float, h: float) -> None:
        """The step from the communication point `t` to t + h."""

    def _instantiate(self, md: ModelDescription, logging_on: bool) -> Any:
        """The instantiated fmpy slave."""
        fmu = self.fmpy_class(guid=md.guid, modelIdentifier=md.coSimulation.modelIdentifier,
                              unzipDirectory=self._unzipdir, instanceName=self.name)
        try:
            self._instantiate_fmu(fmu, logging_on)
        except Exception as err:  # noqa: BLE001 (whatever failed, the library is freed and the log kept)
            fmu.freeLibrary()
            raise FMUError(f"{self.name}: {self.instantiate_function} failed ({err}):\n  {self._logged()}") from None
        return fmu

    def _bind(self, name: str, *argtypes) -> Callable[..., int]:
        """The library's function `name` returning a status, as our own function pointer object
        (item access makes a new one; attribute access would share fmpy's and its argtypes)."""
        function = self._fmu.dll[name]
        function.argtypes, function.restype = argtypes, ctypes.c_int
        return function

    def _untyped(self, name: str) -> Callable[..., int]:
        """`_bind` without argument types, for the per-step calls of `RowFunction`: every argument
        must be a ctypes object of the parameter's C type (a Python int would pass as a C int)."""
        function = self._fmu.dll[name]
        function.argtypes, function.restype = None, ctypes.c_int
        return function

    # -- messages and failures -------------------------------------------------------------------

    def _keep(self, status: int, category: bytes | None, message: bytes | None) -> None:
        """Keep a message of this instance; print the first warnings."""
        entry = LogMessage(status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace"))
        self.messages.append(entry)
        if status == 1:
            self.warnings += 1
            if self.warnings <= MAX_PRINTED_WARNINGS:
                suffix = " (further warnings are counted, not printed)" if self.warnings == MAX_PRINTED_WARNINGS else ""
                tqdm.write(f"{self.name}: {entry}{suffix}", file=sys.stderr)  # keeps a progress bar intact

    def _logged(self, mark: int = 0) -> str:
        """The messages logged since `mark`, one per line, for an error message."""
        return "\n  ".join(map(str, self.messages[mark:])) or "(nothing logged)"

    def _failed(self, function: str, status: int, mark: int) -> FMUError:
        """The error of a raw call that returned `status` (> Warning); `mark`: messages before the call."""
        name = STATUS[status] if 0 <= status < len(STATUS) else str(status)
        return FMUError(f"{self.name}: {function} returned {name}:\n  {self._logged(mark)}")

    def _raw(self, function: str, call: Callable[..., int], *args) -> None:
        """`call(*args)` timed; a status above Warning raises `FMUError` named after `function`."""
        start, mark = clock.perf_counter(), len(self.messages)
        status = call(*args)
        self.call_time += clock.perf_counter() - start
        if status > 1:
            raise self._failed(function, status, mark)

    def _raw_step(self, function: str, call: Callable[..., int], *args) -> None:
        """`_raw` for the DoStep call: its time also counts in `step_time`."""
        start, mark = clock.perf_counter(), len(self.messages)
        status = call(*args)
        elapsed = clock.perf_counter() - start
        self.call_time += elapsed
        self.step_time += elapsed
        if status > 1:
            raise self._failed(function, status, mark)

    # -- the calls both versions make alike ------------------------------------------------------

    @fmi_call
    def _set_debug_logging(self, categories: list[str]) -> None:
        self._fmu.setDebugLogging(True, categories)

    @fmi_call
    def exit_initialization_mode(self) -> None:
        self._fmu.exitInitializationMode()

    @fmi_call
    def terminate(self) -> None:
        self._fmu.terminate()

    def set_parameters(self, values: Mapping[str, float | int | bool]) -> None:
        """Set parameters (or inputs' start values) by name."""
        self._set_values(list(zip(self.vars.resolve(list(values), ("parameter", "input")), values.values())))

    def read(self, rows: Mapping[str, np.ndarray]) -> None:
        """Write all outputs into `rows[type]` (contiguous rows of the types' dtypes)."""
        for type_, row in rows.items():
            if row.ndim != 1 or not row.flags.c_contiguous:
                raise ValueError(f"{self.name}: {type_} outputs need a contiguous row")
        self.row_reader({t: row.reshape(1, -1) for t, row in rows.items()})(0)

    def row_reader(self, arrays: Mapping[str, np.ndarray]) -> Callable[[int], None]:
        """`read_row(k)`: all outputs into row k of `arrays[type]` (C-contiguous (rows, n_outputs)
        arrays of the type's dtype, kept alive by the closure), without per-call dictionaries or
        argument conversions (`RowCall`)."""
        calls: list[RowCall] = []
        for type_, array in arrays.items():
            n = len(self.outputs[type_])
            if n == 0:
                continue
            if array.dtype != DTYPES[type_] or array.ndim != 2 or array.shape[1] != n or not array.flags.c_contiguous:
                raise ValueError(f"{self.name}: {type_} outputs need a C-contiguous (rows, {n}) array")
            calls.extend(self._getters(type_, array))
        n_rows = min((len(a) for a in arrays.values()), default=0)
        return self._row_exchange(calls, n_rows, arrays)

    def row_writer(self, names: Sequence[str], source: np.ndarray, columns: Sequence[int]) -> Callable[[int], None]:
        """`write_row(k)`: set the Real inputs `names` to `source[k, columns]`. Where `columns` fall
        into at most MAX_RUNS runs of consecutive columns of a C-contiguous float64 `source` (and the
        binding can set each run alone: FMI 3.0 sets whole arrays), the FMU reads each run in place,
        one set call per run; otherwise they are gathered into a buffer first, one set call."""
        names = list(names)
        cols = np.asarray(columns, dtype=np.intp)
        if source.dtype != np.float64 or source.ndim != 2 or len(cols) != len(names):
            raise ValueError(f"{self.name}: a float64 (rows, columns) source with one column per input is needed")
        calls = self._run_setters(names, source, cols)
        gather = None
        if calls is None:
            call = self._real_setter(names)
            buffer = np.zeros(len(names))
            calls = [RowCall(call, memory_view(buffer), 0, 0)]

            def gather(k: int) -> None:
                np.take(source[k], cols, out=buffer)

        return self._row_exchange(calls, len(source), (source, cols, gather), gather)

    def _run_setters(self, names: list[str], source: np.ndarray, cols: np.ndarray) -> list[RowCall] | None:
        """One set call per run of consecutive columns, straight from `source`, or None (gather)."""
        if not source.flags.c_contiguous or len(cols) == 0:
            return None
        breaks = [0, *(np.flatnonzero(np.diff(cols) != 1) + 1).tolist(), len(cols)]
        if len(breaks) - 1 > MAX_RUNS:
            return None
        view, calls = memory_view(source), []
        for i, j in pairwise(breaks):
            try:
                call = self._real_setter(names[i:j])
            except ValueError:
                return None
            calls.append(RowCall(call, view, int(cols[i]) * source.itemsize, source.strides[0]))
        return calls

    def _row_exchange(self, calls: list[RowCall], n_rows: int, keep: object,
                      prepare: Callable[[int], None] | None = None) -> Callable[[int], None]:
        """`exchange(k)` for k < n_rows: `prepare(k)` if any, then `calls` on row k, timed in
        `call_time`; a status above Warning raises `FMUError` with the messages logged since the
        first call. One call with nothing to prepare or copy (the common case) runs on a shorter path."""
        messages, perf_counter, byref, failed = self.messages, clock.perf_counter, ctypes.byref, self._failed

        def out_of_range(k: int) -> IndexError:
            return IndexError(f"{self.name}: row {k} of {n_rows}")

        single = len(calls) == 1 and calls[0].copy is None and prepare is None and len(calls[0].call.before) == 3
        if single:
            ((function, name, (a, b, c), after, _), view, offset, stride, _), = calls

            def exchange(k: int) -> None:
                if not 0 <= k < n_rows:
                    raise out_of_range(k)
                start, mark = perf_counter(), len(messages)
                status = function(a, b, c, byref(view, offset + k * stride), *after)
                self.call_time += perf_counter() - start
                if status > 1:
                    raise failed(name, status, mark)
        else:
            def exchange(k: int) -> None:
                if not 0 <= k < n_rows:
                    raise out_of_range(k)
                if prepare is not None:
                    prepare(k)
                start, mark = perf_counter(), len(messages)
                try:
                    for (function, name, before, after, _), view, offset, stride, copy in calls:
                        status = function(*before, byref(view, offset + k * stride), *after)
                        if status > 1:
                            raise failed(name, status, mark)
                        if copy is not None:
                            copy(k)
                finally:
                    self.call_time += perf_counter() - start

        exchange.keep = (calls, keep)  # type: ignore[attr-defined]
        return exchange

    def free(self) -> None:
        """Free the instance, unload the library and delete the extracted FMU (idempotent)."""
        if self._instantiated:
            self._instantiated = False
            self._fmu.freeInstance()
        if self._unzipdir:
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            self._unzipdir = None


class InputPort:
    """Values for a fixed list of Real inputs, resolved once to value references.

    Fill `values` in place, then `push()` sends them in one `set_real` call of `slave` (an object
    with `vars` and `set_real(vrs, n, values)`, such as `bench.fmi2_binding.Slave`).
    """

    def __init__(self, slave, names: Sequence[str]):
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
