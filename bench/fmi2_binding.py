"""FMI 2.0 co-simulation binding of the bench: `Slave`, one instance on fmpy's FMU2Slave.

The logger. fmi2CallbackLogger is variadic in C, and fmpy's proxy that formats the variadic
arguments has one process-wide Python target. Instead each `Slave` passes its own ctypes callback
that takes the variadic text as a sixth argument: the project's FMUs always log as
`logger(env, instance, status, category, "%s", text)` (fmu/fmi_layer/src/log.rs), and on x86-64 and AArch64
Linux and on Windows the first variadic pointer is passed where a sixth fixed argument goes (not
on Apple arm64, whose variadic arguments go on the stack). A message with another format is kept
unformatted.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np
from fmpy import calloc, free
from fmpy.fmi1 import printLogMessage
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy
from fmpy.model_description import ModelDescription

from .slave import BaseSlave, InputPort, RowCall, RowFunction, fmi_call, memory_view
from .variables import TYPES, Variable, Variables, read_variables

LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                          ctypes.c_void_p)
"""fmi2CallbackLogger with the format's one argument (the text of "%s") as a sixth parameter."""
_FMPY_PRINTER = fmi2CallbackLoggerTYPE(printLogMessage)


def restore_fmpy_logger() -> None:
    """Point fmpy's process-wide varargs logger proxy back at fmpy's own printer. fmpy's
    `simulate_fmu(logger=...)` (FMI 2.0) leaves the proxy calling that logger after it returns and
    the logger is gone; every later fmpy instance on fmpy's default callbacks (simulate_ssp's
    components, for one) logs through the proxy."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _FMPY_PRINTER
    addLoggerProxy(ctypes.byref(callbacks))


class Slave(BaseSlave):
    """One FMI 2.0 co-simulation instance, addressed by variable names (see bench.slave.BaseSlave).

    Besides the shared interface: `set_real` and `input_port` (fmi2SetReal of given value
    references), and `reset` (fmi2Reset).
    """

    fmpy_class = FMU2Slave
    instantiate_function = "fmi2Instantiate"

    def _variable_table(self, fmu: Path, md: ModelDescription) -> Variables:
        return read_variables(self.name, md)

    def _log(self, _env, _instance, status: int, category: bytes | None, message: bytes | None, text: int | None) -> None:
        """The logger of this instance: the text of a "%s" message, or the message as it is."""
        self._keep(status, category, ctypes.string_at(text) if message == b"%s" and text else message)

    def _instantiate_fmu(self, fmu: FMU2Slave, logging_on: bool) -> None:
        self._logger = LOGGER(self._log)  # kept alive as long as the instance
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = ctypes.cast(self._logger, fmi2CallbackLoggerTYPE)
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)

    def _bind_raw(self) -> None:
        bind, vp, size = self._bind, ctypes.c_void_p, ctypes.c_size_t
        self._c_do_step = bind("fmi2DoStep", vp, ctypes.c_double, ctypes.c_double, ctypes.c_int)
        self._c_set_real = bind("fmi2SetReal", vp, vp, size, vp)
        self._row_set = self._untyped("fmi2SetReal")
        self._row_get = {t: self._untyped(f"fmi2Get{t}") for t in TYPES}
        self._instance = vp(self._component)
        self._out_vrs = {
            t: np.array([self.vars.by_name[n].vr for n in names], dtype=np.uint32) for t, names in self.outputs.items()
        }

    @fmi_call
    def setup_experiment(self, start: float, stop: float | None) -> None:
        self._fmu.setupExperiment(startTime=start, stopTime=stop)

    @fmi_call
    def enter_initialization_mode(self) -> None:
        self._fmu.enterInitializationMode()

    def reset(self) -> None:
        """fmi2Reset: back to the state after instantiation, for the next run; the messages,
        warning count and call times start again from zero."""
        self._reset()
        self.messages.clear()
        self.warnings = 0
        self.call_time = self.step_time = 0.0

    @fmi_call
    def _reset(self) -> None:
        self._fmu.reset()

    def do_step(self, t: float, h: float) -> None:
        self._raw_step("fmi2DoStep", self._c_do_step, self._component, t, h, 1)

    def set_real(self, vrs, n: int, values) -> None:
        """fmi2SetReal; `vrs` and `values`: ctypes pointers (or addresses) of n value references / doubles."""
        self._raw("fmi2SetReal", self._c_set_real, self._component, vrs, n, values)

    def _set_values(self, pairs: list[tuple[Variable, float | int | bool]]) -> None:
        """One set call per type."""
        by_type: dict[str, list[tuple[int, float | int | bool]]] = {}
        for var, value in pairs:
            by_type.setdefault(var.type, []).append((var.vr, value))
        for type_, typed in by_type.items():
            vrs, vals = zip(*typed)
            self._set(type_, list(vrs), list(vals))

    @fmi_call
    def _set(self, type_: str, vrs: list[int], values: list) -> None:
        if type_ == "Real":
            self._fmu.setReal(vrs, [float(v) for v in values])
        elif type_ == "Integer":
            self._fmu.setInteger(vrs, [int(v) for v in values])
        elif type_ == "Boolean":
            self._fmu.setBoolean(vrs, [bool(v) for v in values])
        else:
            raise TypeError(f"{self.name}: cannot set a {type_} variable")

    def input_port(self, names: list[str]) -> InputPort:
        """A port for the Real inputs `names` (resolved now; unknown names raise)."""
        return InputPort(self, names)

    def _row_function(self, function, name: str, vrs: np.ndarray) -> RowFunction:
        """`function(instance, vrs, len(vrs), values)`."""
        before = (self._instance, ctypes.c_void_p(vrs.ctypes.data), ctypes.c_size_t(len(vrs)))
        return RowFunction(function, name, before, (), vrs)

    def _getters(self, type_: str, array: np.ndarray) -> list[RowCall]:
        """One fmi2Get<type> of all outputs of the type, straight into the row."""
        call = self._row_function(self._row_get[type_], f"fmi2Get{type_}", self._out_vrs[type_])
        return [RowCall(call, memory_view(array), 0, array.strides[0])]

    def _real_setter(self, names: list[str]) -> RowFunction:
        vrs = np.array([v.vr for v in self.vars.resolve(names, "input")], dtype=np.uint32)
        return self._row_function(self._row_set, "fmi2SetReal", vrs)
