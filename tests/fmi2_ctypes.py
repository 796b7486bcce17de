"""The FMI 2.0 co-simulation C API of the project's FMUs through ctypes, without fmpy's wrappers.

`Library` loads binaries/linux64/<modelIdentifier>.so of an extracted FMU once and declares every
fmi2 prototype; `Instance` is one fmi2Component with its own logger callback collecting messages.
The logger is variadic in C (`logger(env, name, status, category, message, ...)`); the FMUs always
call it as `(..., "%s", text)`, so a CFUNCTYPE with the five fixed arguments plus one char* reads it.
An `Instance` also has the slave interface that bench.coupling.CoSimulation steps (each call
asserting fmi2OK); `ClosedLoop` runs a plant and a controller instance in that loop, the bench's.
"""

from __future__ import annotations

import ctypes as C
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bench.coupling import CoSimulation
from bench.paths import FMU_DIR
from bench.scenarios import Scenario
from bench.slave import InputPort
from bench.variables import TYPES, Variables, read_variables

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
ME, CS = 0, 1
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = range(4)
FMUS = {"plant": "BimanualPlant", "controller": "GannController"}

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [
        ("logger", LOGGER),
        ("allocateMemory", C.c_void_p),
        ("freeMemory", C.c_void_p),
        ("stepFinished", C.c_void_p),
        ("componentEnvironment", C.c_void_p),
    ]


VRS, INTS, REALS = C.POINTER(C.c_uint), C.POINTER(C.c_int), C.POINTER(C.c_double)
_c, _st, _sz = C.c_void_p, C.c_int, C.c_size_t
PROTOTYPES: dict[str, tuple[type | None, list[type]]] = {
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2SetDebugLogging": (_st, [_c, C.c_int, _sz, C.POINTER(C.c_char_p)]),
    "fmi2Instantiate": (_c, [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.POINTER(Callbacks), C.c_int, C.c_int]),
    "fmi2FreeInstance": (None, [_c]),
    "fmi2SetupExperiment": (_st, [_c, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]),
    "fmi2EnterInitializationMode": (_st, [_c]),
    "fmi2ExitInitializationMode": (_st, [_c]),
    "fmi2Terminate": (_st, [_c]),
    "fmi2Reset": (_st, [_c]),
    "fmi2GetReal": (_st, [_c, VRS, _sz, REALS]),
    "fmi2GetInteger": (_st, [_c, VRS, _sz, INTS]),
    "fmi2GetBoolean": (_st, [_c, VRS, _sz, INTS]),
    "fmi2GetString": (_st, [_c, VRS, _sz, C.POINTER(C.c_char_p)]),
    "fmi2SetReal": (_st, [_c, VRS, _sz, REALS]),
    "fmi2SetInteger": (_st, [_c, VRS, _sz, INTS]),
    "fmi2SetBoolean": (_st, [_c, VRS, _sz, INTS]),
    "fmi2SetString": (_st, [_c, VRS, _sz, C.POINTER(C.c_char_p)]),
    "fmi2GetFMUstate": (_st, [_c, C.POINTER(C.c_void_p)]),
    "fmi2SetFMUstate": (_st, [_c, C.c_void_p]),
    "fmi2FreeFMUstate": (_st, [_c, C.POINTER(C.c_void_p)]),
    "fmi2SerializedFMUstateSize": (_st, [_c, C.c_void_p, C.POINTER(C.c_size_t)]),
    "fmi2SerializeFMUstate": (_st, [_c, C.c_void_p, C.c_void_p, _sz]),
    "fmi2DeSerializeFMUstate": (_st, [_c, C.c_void_p, _sz, C.POINTER(C.c_void_p)]),
    "fmi2GetDirectionalDerivative": (_st, [_c, VRS, _sz, VRS, _sz, REALS, REALS]),
    "fmi2SetRealInputDerivatives": (_st, [_c, VRS, _sz, INTS, REALS]),
    "fmi2GetRealOutputDerivatives": (_st, [_c, VRS, _sz, INTS, REALS]),
    "fmi2DoStep": (_st, [_c, C.c_double, C.c_double, C.c_int]),
    "fmi2CancelStep": (_st, [_c]),
    "fmi2GetStatus": (_st, [_c, C.c_int, INTS]),
    "fmi2GetRealStatus": (_st, [_c, C.c_int, REALS]),
    "fmi2GetIntegerStatus": (_st, [_c, C.c_int, INTS]),
    "fmi2GetBooleanStatus": (_st, [_c, C.c_int, INTS]),
    "fmi2GetStringStatus": (_st, [_c, C.c_int, C.POINTER(C.c_char_p)]),
}


class Library:
    """One FMU's shared library (loaded once per path) and its variable table."""

    def __init__(self, fmu: Path, directory: Path):
        with zipfile.ZipFile(fmu) as z:
            z.extractall(directory)
        self.vars: Variables = read_variables(fmu.stem, fmu)
        from fmpy import read_model_description

        md = read_model_description(str(fmu))
        self.guid: str = md.guid
        self.identifier: str = md.coSimulation.modelIdentifier
        self.limits = {v.name: (v.min, v.max) for v in md.modelVariables}
        self.outputs = {t: self.vars.names("output", t) for t in TYPES}
        self.path = directory / "binaries" / "linux64" / f"{self.identifier}.so"
        self.dll = C.CDLL(str(self.path))
        for name, (restype, argtypes) in PROTOTYPES.items():
            f = getattr(self.dll, name)
            f.restype, f.argtypes = restype, argtypes

    def vr(self, name: str) -> int:
        return self.vars.by_name[name].vr

    def vrs(self, names: list[str]) -> list[int]:
        return [self.vr(n) for n in names]

    @property
    def n_vars(self) -> int:
        return len(self.vars.by_name)


def load(kind: str, directory: Path) -> Library:
    return Library(FMU_DIR / f"{FMUS[kind]}.fmu", directory / kind)


def uints(values: list[int]) -> C.Array:
    return (C.c_uint * max(1, len(values)))(*values)


def doubles(values: list[float]) -> C.Array:
    return (C.c_double * max(1, len(values)))(*values)


def ints(values: list[int]) -> C.Array:
    return (C.c_int * max(1, len(values)))(*values)


@dataclass(frozen=True)
class Message:
    instance: str
    status: int
    category: str
    text: str
    format: str = "%s"


@dataclass
class Instance:
    """One fmi2Component. `messages` collects everything its logger received (None: null logger)."""

    lib: Library
    name: str = "instance"
    logging_on: bool = False
    logger: bool = True
    guid: str | None = None
    messages: list[Message] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._logger = LOGGER(self._log) if self.logger else LOGGER()
        self.callbacks = Callbacks(logger=self._logger)
        guid = (self.guid or self.lib.guid).encode()
        self.c = self.lib.dll.fmi2Instantiate(
            self.name.encode(), CS, guid, b"file:///unused", C.byref(self.callbacks), 0, int(self.logging_on)
        )
        if not self.c:
            raise RuntimeError(f"fmi2Instantiate failed: {self.messages}")
        self.time = 0.0

    def _log(self, _env, name: bytes | None, status: int, category: bytes | None, fmt: bytes | None, text: bytes | None) -> None:
        decode = lambda b: (b or b"").decode(errors="replace")
        self.messages.append(Message(decode(name), status, decode(category), decode(text), decode(fmt)))

    def __call__(self, function: str, *args) -> int:
        """`function(c, *args)`: the raw status."""
        return getattr(self.lib.dll, function)(self.c, *args)

    def ok(self, function: str, *args) -> None:
        mark = len(self.messages)
        status = self(function, *args)
        assert status == OK, f"{self.name}: {function} returned {status}: {self.messages[mark:]}"

    def errors(self) -> list[Message]:
        return [m for m in self.messages if m.status >= ERROR]

    def free(self) -> None:
        if self.c:
            self.lib.dll.fmi2FreeInstance(self.c)
            self.c = None

    # -- convenience, each asserting fmi2OK --------------------------------------------------

    def set_reals(self, names: list[str], values: list[float]) -> None:
        self.ok("fmi2SetReal", uints(self.lib.vrs(names)), len(names), doubles(values))

    def set_ints(self, names: list[str], values: list[int]) -> None:
        self.ok("fmi2SetInteger", uints(self.lib.vrs(names)), len(names), ints(values))

    def get_reals(self, names: list[str]) -> np.ndarray:
        out = (C.c_double * len(names))()
        self.ok("fmi2GetReal", uints(self.lib.vrs(names)), len(names), out)
        return np.array(out)

    def setup(self, start: float = 0.0, stop: float | None = None) -> None:
        self.ok("fmi2SetupExperiment", 0, 0.0, start, int(stop is not None), stop or 0.0)
        self.time = start

    def step(self, h: float) -> None:
        self.ok("fmi2DoStep", self.time, h, 1)
        self.time += h

    def output_bytes(self) -> bytes:
        """Every output, bit-exact: the Reals' bytes, then the Integers' and Booleans'."""
        out = b""
        for type_, ctype, getter in (("Real", C.c_double, "fmi2GetReal"), ("Integer", C.c_int, "fmi2GetInteger"),
                                     ("Boolean", C.c_int, "fmi2GetBoolean")):
            names = self.lib.vars.names("output", type_)
            if names:
                buf = (ctype * len(names))()
                self.ok(getter, uints(self.lib.vrs(names)), len(names), buf)
                out += bytes(buf)
        return out

    def get_state(self) -> C.c_void_p:
        state = C.c_void_p()
        self.ok("fmi2GetFMUstate", C.byref(state))
        return state

    def serialize(self, state: C.c_void_p) -> bytes:
        size = C.c_size_t()
        self.ok("fmi2SerializedFMUstateSize", state, C.byref(size))
        buf = C.create_string_buffer(size.value)
        self.ok("fmi2SerializeFMUstate", state, buf, size)
        return buf.raw

    def deserialize(self, data: bytes) -> C.c_void_p:
        state = C.c_void_p()
        self.ok("fmi2DeSerializeFMUstate", data, len(data), C.byref(state))
        return state

    def free_state(self, state: C.c_void_p) -> None:
        self.ok("fmi2FreeFMUstate", C.byref(state))


    # -- the slave interface of bench.slave.BaseSlave that bench.coupling.CoSimulation uses --------

    @property
    def vars(self) -> Variables:
        return self.lib.vars

    @property
    def outputs(self) -> dict[str, list[str]]:
        return self.lib.outputs

    def setup_experiment(self, start: float, stop: float | None) -> None:
        self.setup(start, stop)

    def set_parameters(self, values: dict[str, float]) -> None:
        """One set call per parameter, each asserting fmi2OK."""
        for var, x in zip(self.lib.vars.resolve(list(values), ("parameter", "input")), values.values()):
            mark = len(self.messages)
            call, value = ("fmi2SetReal", doubles([x])) if var.type == "Real" else (f"fmi2Set{var.type}", ints([int(x)]))
            status = self(call, uints([var.vr]), 1, value)
            assert status == OK, f"{self.name}: {var.name} = {x!r} was refused: {self.messages[mark:]}"

    def enter_initialization_mode(self) -> None:
        self.ok("fmi2EnterInitializationMode")

    def exit_initialization_mode(self) -> None:
        self.ok("fmi2ExitInitializationMode")

    def do_step(self, t: float, h: float) -> None:
        self.ok("fmi2DoStep", t, h, 1)
        self.time = t + h

    def terminate(self) -> None:
        self.ok("fmi2Terminate")

    def read(self, rows: dict[str, np.ndarray]) -> None:
        """All outputs into `rows[type]` (contiguous float64 / int32 rows)."""
        for type_, row in rows.items():
            names = self.lib.outputs[type_]
            if names:
                pointer = row.ctypes.data_as(REALS if type_ == "Real" else INTS)
                self.ok(f"fmi2Get{type_}", uints(self.lib.vrs(names)), len(names), pointer)

    def set_real(self, vrs, n: int, values) -> None:
        self.ok("fmi2SetReal", vrs, n, values)

    def input_port(self, names: list[str]) -> InputPort:
        return InputPort(self, names)


X0 = (0.55, 0.2, 0.2)
"""The object's initial pose of the closed loops (the bench's default)."""


class ClosedLoop:
    """Instantiated `plant` + `controller` on the circle task with steps of `h`, set up without a stop
    time, in the bench's loop (the plant starts at the object pose `x0`; `parameters[kind]`: further
    parameters of the plant or the controller)."""

    def __init__(self, plant: Instance, controller: Instance, n_steps: int, h: float = 1e-3,
                 x0: tuple[float, float, float] = X0, parameters: dict[str, dict[str, float]] | None = None):
        self.plant, self.controller = plant, controller
        parameters = parameters or {}
        scenario = Scenario("closed_loop", x0=x0, duration=n_steps * h, step=h,
                            plant_params=parameters.get("plant", {}), controller_params=parameters.get("controller", {}))
        self.sim = CoSimulation(plant, controller, scenario, stop_time=False)

    def start(self) -> None:
        self.sim.start()

    def step(self) -> bytes:
        """One communication step; the outputs of both FMUs afterwards (see Instance.output_bytes)."""
        self.sim.step()
        return self.plant.output_bytes() + self.controller.output_bytes()


def closed_loop(plant: Instance, controller: Instance, n_steps: int, h: float = 1e-3,
                x0: tuple[float, float, float] = X0, barrier=None) -> list[bytes]:
    """`n_steps` of a ClosedLoop; the outputs after every step. `barrier.wait()` (if given) runs
    between initialization and the first step."""
    loop = ClosedLoop(plant, controller, n_steps, h, x0)
    loop.start()
    if barrier is not None:
        barrier.wait()
    return [loop.step() for _ in range(n_steps)]
