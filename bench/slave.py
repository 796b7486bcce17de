"""What the bench's FMI bindings share: the call-failure error, the kept log messages, the timed
fmpy call, and a port for Real inputs."""

from __future__ import annotations

import ctypes
import time as clock
from collections.abc import Sequence
from dataclasses import dataclass
from functools import wraps
from typing import TYPE_CHECKING

import numpy as np
from fmpy.fmi1 import FMICallException

if TYPE_CHECKING:
    from .fmi2_binding import Slave

STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
MAX_PRINTED_WARNINGS = 5
"""Per instance; further warnings are counted, not printed."""


class FMUError(RuntimeError):
    """An FMI call failed; the message carries what the FMU logged during that call."""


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
