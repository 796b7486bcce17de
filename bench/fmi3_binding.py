"""FMI 3.0 co-simulation binding of the bench: `Slave3`, with the interface of `bench.fmi2_binding.Slave`.

The bench addresses variables by scalar name (`left.q[1]`, the FMI 2.0 names). An FMI 3.0 FMU
declares `left.q` as one Float64 array of 3 with one value reference; here every array element
gets its scalar name `left.q[k]` (k = 1 .. n, row-major for more dimensions) and the master's type
groups: Float64 -> "Real", Int32 / Int64 / Enumeration -> "Integer", Boolean -> "Boolean".

Arrays are read and written whole (FMI 3.0 sets all elements of an array variable at once):
the Real outputs are fetched with one fmi3GetFloat64 call whose values land in the row in
value-reference order, and a row writer accepts only names that cover complete arrays, in
element order. Parameters set element-wise are merged into the array's current value first.

What both bindings share (messages, failures, row readers and writers, ...) is
`bench.slave.BaseSlave`; each instance gets its own log callback (fmi3LogMessageCallback is not
variadic).
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.fmi3 import FMU3Slave
from fmpy.model_description import ModelDescription

from .slave import BaseSlave, FMUError, RowCall, RowFunction, fmi_call, memory_view
from .variables import TYPES, Variable, Variables

FMI3_TYPES = {
    "Float64": ("Real", "Float64", ctypes.c_double),
    "Int32": ("Integer", "Int32", ctypes.c_int32),
    "Int64": ("Integer", "Int64", ctypes.c_int64),
    "Enumeration": ("Integer", "Int64", ctypes.c_int64),
    "Boolean": ("Boolean", "Boolean", ctypes.c_bool),
}
"""FMI 3.0 type -> (bench type group, name of the get/set functions, C element type)."""


@dataclass(frozen=True)
class Element:
    """Scalar `name` = element `index` of the array variable `vr` of `size` elements and FMI type `fmi_type`."""

    name: str
    vr: int
    index: int
    size: int
    fmi_type: str


def _shape(variable) -> list[int]:
    shape = []
    for d in variable.dimensions:
        if d.start is None:
            raise ValueError(f"{variable.name}: dimensions set by a structural parameter are not supported")
        shape.append(int(d.start))
    return shape


def _element_names(name: str, shape: list[int]) -> list[str]:
    """`name[i,j,...]` with 1-based indices in row-major order; `name` itself for a scalar."""
    if not shape:
        return [name]
    return [f"{name}[{','.join(str(i + 1) for i in idx)}]" for idx in np.ndindex(*shape)]


def scalar_table(instance: str, md: ModelDescription) -> tuple[Variables, dict[str, Element]]:
    """The scalar variable table of an FMI 3.0 model description (array elements by their scalar
    names, starts split per element) and the element map."""
    scalars, elements = [], {}
    for v in md.modelVariables:
        if v.type not in FMI3_TYPES:
            continue
        shape = _shape(v)
        names = _element_names(v.name, shape)
        starts = v.start.split() if v.start is not None else [None] * len(names)
        if len(starts) == 1 and len(names) > 1:
            starts = starts * len(names)
        if len(starts) != len(names):
            raise ValueError(f"{instance}: {v.name} has {len(starts)} start values for {len(names)} elements")
        group = FMI3_TYPES[v.type][0]
        for i, (n, s) in enumerate(zip(names, starts)):
            scalars.append(Variable(n, v.valueReference, group, v.causality, s))
            elements[n] = Element(n, v.valueReference, i, len(names), FMI3_TYPES[v.type][1])
    return Variables(instance, scalars), elements


def read_variables3(instance: str, fmu: Path | ModelDescription) -> Variables:
    """The scalar variable table of an FMI 3.0 FMU, as `bench.variables.read_variables` for FMI 2.0."""
    md = fmu if isinstance(fmu, ModelDescription) else read_model_description(str(fmu))
    return scalar_table(instance, md)[0]


@dataclass
class _OutputGroup:
    """The outputs of one FMI get function within one bench type: vrs, values, and where they go in the row."""

    function: str
    vrs: np.ndarray
    n_values: int
    positions: np.ndarray
    buffer: ctypes.Array | None


class Slave3(BaseSlave):
    """One FMI 3.0 co-simulation instance on fmpy's FMU3Slave, addressed by scalar names (see the
    module docstring); the interface of `bench.fmi2_binding.Slave` without its FMI 2.0 extras."""

    fmpy_class = FMU3Slave
    instantiate_function = "fmi3InstantiateCoSimulation"
    _start: float = 0.0
    _stop: float | None = None
    """The experiment's times, passed to fmi3EnterInitializationMode."""

    def _variable_table(self, fmu: Path, md: ModelDescription) -> Variables:
        if not md.fmiVersion.startswith("3."):
            raise ValueError(f"{fmu}: FMI {md.fmiVersion}, not 3.0")
        table, self._elements = scalar_table(self.name, md)
        return table

    def _log(self, _env, status: int, category: bytes, message: bytes) -> None:
        """The FMI 3.0 logger of this instance."""
        self._keep(status, category, message)

    def _instantiate_fmu(self, fmu: FMU3Slave, logging_on: bool) -> None:
        fmu.instantiate(loggingOn=logging_on, logMessage=self._log)

    def _bind_raw(self) -> None:
        bind, vp, size = self._bind, ctypes.c_void_p, ctypes.c_size_t
        self._c_do_step = bind("fmi3DoStep", vp, ctypes.c_double, ctypes.c_double, ctypes.c_bool, vp, vp, vp, vp)
        self._flags = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double())
        self._flag_ptrs = tuple(ctypes.addressof(f) for f in self._flags)
        kinds = {k for _, k, _ in FMI3_TYPES.values()}
        self._c_set = {k: bind(f"fmi3Set{k}", vp, vp, size, vp, size) for k in kinds}
        self._row_get = {k: self._untyped(f"fmi3Get{k}") for k in kinds}
        self._row_set = self._untyped("fmi3SetFloat64")
        self._instance = vp(self._component)
        self._groups = {t: self._output_groups(t) for t in TYPES}  # raises unless whole arrays in element order

    def _arrays(self, names: Sequence[str]) -> list[tuple[int, int, str]]:
        """(vr, size, fmi type) of the arrays that `names` cover completely and in element order."""
        arrays, k = [], 0
        while k < len(names):
            head = self._element(names[k])
            run = [self._element(n) for n in names[k:k + head.size]]
            if [(e.vr, e.index) for e in run] != [(head.vr, i) for i in range(head.size)]:
                raise ValueError(f"{self.name}: {names[k]!r} does not start a whole array in element order "
                                 "(FMI 3.0 arrays are exchanged whole)")
            arrays.append((head.vr, head.size, head.fmi_type))
            k += head.size
        return arrays

    def _element(self, name: str) -> Element:
        self.vars.resolve([name], ("input", "output", "parameter", "local", "calculatedParameter",
                                   "independent", "structuralParameter"))
        return self._elements[name]

    def _output_groups(self, type_: str) -> list[_OutputGroup]:
        names = self.outputs[type_]
        groups = []
        for kind in dict.fromkeys(self._elements[n].fmi_type for n in names):
            positions = np.array([i for i, n in enumerate(names) if self._elements[n].fmi_type == kind], dtype=np.intp)
            arrays = self._arrays([names[i] for i in positions])
            vrs = np.array([vr for vr, _, _ in arrays], dtype=np.uint32)
            direct = type_ == "Real" and len(positions) == len(names)  # one call straight into the row
            buffer = None if direct else ({k: c for _, k, c in FMI3_TYPES.values()}[kind] * len(positions))()
            groups.append(_OutputGroup(kind, vrs, len(positions), positions, buffer))
        return groups

    def setup_experiment(self, start: float, stop: float | None) -> None:
        """FMI 3.0 has no setupExperiment: the times go to fmi3EnterInitializationMode."""
        self._start, self._stop = start, stop

    @fmi_call
    def enter_initialization_mode(self) -> None:
        self._fmu.enterInitializationMode(startTime=self._start, stopTime=self._stop)

    def do_step(self, t: float, h: float) -> None:
        self._raw_step("fmi3DoStep", self._c_do_step, self._component, t, h, True, *self._flag_ptrs)
        if self._flags[1].value:
            raise FMUError(f"{self.name}: fmi3DoStep at t = {t} asks to terminate the simulation")

    def _start_array(self, vr: int) -> list:
        """Start values of all elements of array `vr` (the getters are not allowed before initialization)."""
        names = [n for n, e in self._elements.items() if e.vr == vr]
        starts = [self.vars.by_name[n].start for n in names]
        if None in starts:
            raise ValueError(f"{self.name}: {names[0]} has no start value to complete the array")
        return [{"true": 1, "false": 0}.get(x, x) for x in starts]

    def _set_values(self, pairs: list[tuple[Variable, float | int | bool]]) -> None:
        """By scalar name; the other elements of an array set in part keep their start values."""
        arrays: dict[int, tuple[str, list]] = {}
        for var, value in pairs:
            e = self._elements[var.name]
            if e.vr not in arrays:
                arrays[e.vr] = (e.fmi_type, self._start_array(e.vr) if e.size > 1 else [None])
            arrays[e.vr][1][e.index] = value
        for kind in dict.fromkeys(k for k, _ in arrays.values()):
            vrs = [vr for vr, (k, _) in arrays.items() if k == kind]
            flat = [x for vr in vrs for x in arrays[vr][1]]
            ctype = next(c for _, k, c in FMI3_TYPES.values() if k == kind)
            numbers = [float(x) if kind == "Float64" else int(float(x)) for x in flat]  # starts are strings
            buffer, vr_array = (ctype * len(flat))(*numbers), np.array(vrs, dtype=np.uint32)
            self._raw(f"fmi3Set{kind}", self._c_set[kind], self._component, vr_array.ctypes.data, len(vrs), buffer,
                      len(flat))

    def _row_function(self, function, name: str, vrs: np.ndarray, n_values: int) -> RowFunction:
        """`function(instance, vrs, len(vrs), values, n_values)`: the fmi3Get/Set argument order."""
        before = (self._instance, ctypes.c_void_p(vrs.ctypes.data), ctypes.c_size_t(len(vrs)))
        return RowFunction(function, name, before, (ctypes.c_size_t(n_values),), vrs)

    def _getters(self, type_: str, array: np.ndarray) -> list[RowCall]:
        """One get call per FMI type among the outputs of `type_`: the Real outputs straight into the
        row, the others through a typed buffer."""
        calls: list[RowCall] = []
        for g in self._groups[type_]:
            call = self._row_function(self._row_get[g.function], f"fmi3Get{g.function}", g.vrs, g.n_values)
            if g.buffer is None:
                calls.append(RowCall(call, memory_view(array), 0, array.strides[0]))
                continue
            first = int(g.positions[0])
            run = g.positions.tolist() == list(range(first, first + len(g.positions)))
            columns = slice(first, first + len(g.positions)) if run else g.positions  # a slice is faster
            buffered = np.ctypeslib.as_array(g.buffer)

            def copy(k: int, array=array, columns=columns, buffered=buffered) -> None:
                array[k, columns] = buffered

            calls.append(RowCall(call, g.buffer, 0, 0, copy))
        return calls

    def _real_setter(self, names: list[str]) -> RowFunction:
        """The Float64 inputs `names` (whole arrays, in element order) in one fmi3SetFloat64 call."""
        self.vars.resolve(names, "input")
        arrays = self._arrays(names)
        if any(kind != "Float64" for _, _, kind in arrays):
            raise ValueError(f"{self.name}: row writers set Float64 inputs only")
        vrs = np.array([vr for vr, _, _ in arrays], dtype=np.uint32)
        return self._row_function(self._row_set, "fmi3SetFloat64", vrs, len(names))
