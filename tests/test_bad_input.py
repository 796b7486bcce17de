"""Bad-input matrix of both FMUs on their real shared libraries through ctypes (tests/fmi2_ctypes.py).

Every case drives an instance and an undisturbed twin to the same state, makes one bad call on the
instance (after valid preliminaries, e.g. setting a parameter that only exitInitializationMode can
refuse), and checks: the documented status (fmi2Error; fmi2Discard for status kinds the FMU does not
provide), a message logged by that call (category logStatusError, or logStatusDiscard) containing
the relevant names and values, no crash, and then that the same continuation (to stepComplete, three
steps) gives bit-identical outputs on both. A call with a null, foreign or garbage component has no
instance to log to: there the check is that nothing is logged anywhere.

The FMI 2.0 co-simulation state machine as this layer implements it (fmu/fmi_layer/src/core/machine.rs): the
standard's `error` state is never entered (a refused call changes nothing), `fatal` needs a panic.
"""

from __future__ import annotations

import ctypes as C
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
import pytest
from fmi2_ctypes import (
    CS,
    DISCARD,
    DO_STEP_STATUS,
    ERROR,
    FMUS,
    LAST_SUCCESSFUL_TIME,
    ME,
    OK,
    PENDING_STATUS,
    PROTOTYPES,
    TERMINATED,
    Instance,
    Library,
    closed_loop,
    doubles,
    ints,
    load,
    uints,
)

from bench.coupling import REFERENCE, couple
from bench.paths import FMU_DIR
from bench.scenarios import Circle
from bench.variables import read_variables

H = 1e-3
STOP = 100.0
STATES = ("instantiated", "initializationMode", "stepComplete", "terminated")
GETTABLE = ("initializationMode", "initialized", "stepComplete", "terminated")
# per FMU: a Real input, a Real output, a Real parameter the outputs depend on (and another value
# for it), an Integer parameter, a Boolean variable, a settable Boolean parameter (or None)
ROLES = {
    "plant": dict(real_in="left.tau[1]", real_out="object.x", real_par="grasp.k_lin", other=2500.0,
                  int_par="encoder.bits", bool_var="encoder.quantize", bool_par="encoder.quantize"),
    "controller": dict(real_in="xd[1]", real_out="left.tau[1]", real_par="K1[1]", other=12.0,
                       int_par="nn.centres", bool_var="outside_funnel", bool_par=None),
}
TAU = [3.0, -2.0, 0.5, -2.5, 1.5, -0.4]

VARS = {kind: read_variables(kind, FMU_DIR / f"{name}.fmu") for kind, name in FMUS.items()}


def vr(kind: str, name: str) -> int:
    return VARS[kind].by_name[name].vr


def n_vars(kind: str) -> int:
    return len(VARS[kind].by_name)


# --- instances, states, continuation ---------------------------------------------------------


@pytest.fixture(scope="module")
def libs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Library]:
    directory = tmp_path_factory.mktemp("fmus")
    return {kind: load(kind, directory) for kind in FMUS}


@pytest.fixture(scope="module")
def inputs(libs: dict[str, Library]) -> dict[str, dict[str, float]]:
    """Input values of each FMU: torques for the plant; for the controller, the plant's initial joints
    and the circle reference at t = 0 (so e(0) is inside the funnel)."""
    plant = Instance(libs["plant"], "probe")
    try:
        plant.setup()
        plant.ok("fmi2EnterInitializationMode")
        plant.ok("fmi2ExitInitializationMode")
        cp = couple(libs["plant"].vars, libs["controller"].vars)
        controller = dict(zip(cp.controller_from_plant, plant.get_reals(cp.controller_from_plant)))
    finally:
        plant.free()
    reference = np.column_stack(Circle().reference(np.zeros(1)))[0]
    controller.update((n, reference[REFERENCE.index(n)]) for n in cp.controller_from_reference)
    return {"plant": dict(zip(cp.plant_from_controller, TAU)), "controller": controller}


def set_inputs(inst: Instance, values: dict[str, float]) -> None:
    inst.set_reals(list(values), list(values.values()))


def drive(inst: Instance, state: str, values: dict[str, float]) -> None:
    """instantiated -> ... -> `state` ("initialized": stepComplete before the first step)."""
    if state == "instantiated":
        return
    inst.setup(0.0, STOP)
    inst.ok("fmi2EnterInitializationMode")
    if state == "initializationMode":
        return
    set_inputs(inst, values)
    inst.ok("fmi2ExitInitializationMode")
    if state == "initialized":
        return
    for _ in range(2):
        set_inputs(inst, values)
        inst.step(H)
    if state == "terminated":
        inst.ok("fmi2Terminate")


def continuation(inst: Instance, state: str, values: dict[str, float]) -> list[bytes]:
    """From `state` on to three steps of stepComplete; every output on the way."""
    record = [inst.output_bytes()] if state in GETTABLE else []
    if state == "terminated":
        inst.ok("fmi2Reset")
        state = "instantiated"
    if state == "instantiated":
        inst.setup(0.0, STOP)
        inst.ok("fmi2EnterInitializationMode")
        state = "initializationMode"
    if state == "initializationMode":
        set_inputs(inst, values)
        inst.ok("fmi2ExitInitializationMode")
        record.append(inst.output_bytes())
    for _ in range(3):
        set_inputs(inst, values)
        inst.step(H)
        record.append(inst.output_bytes())
    return record


# --- the cases -------------------------------------------------------------------------------

Call = Callable[[Instance, dict[str, Library]], int]


@dataclass(frozen=True)
class Case:
    id: str
    kind: str
    state: str
    call: Call
    expect: tuple[str, ...]  # all in one message of the call; () = there is no instance to log to
    status: int = ERROR
    repair: Callable[[Instance], None] | None = None


def real(kind: str, name: str) -> tuple[C.Array, int]:
    return uints([vr(kind, name)]), 1


def set_one(fn: str, kind: str, name: str, value) -> Call:
    conv = doubles if fn == "fmi2SetReal" else ints
    return lambda i, _: i(fn, uints([vr(kind, name)]), 1, conv([value]))


def set_batch(kind: str, name: str, value: float, fn: str = "fmi2SetReal") -> Call:
    """`name = value` in one call together with a valid change of the kind's sensitive parameter
    (listed first): refusing the call must leave that one unchanged too."""
    r = ROLES[kind]
    if name == r["real_par"] or fn != "fmi2SetReal":
        return set_one(fn, kind, name, value)
    return lambda i, _: i(fn, uints([vr(kind, r["real_par"]), vr(kind, name)]), 2, doubles([r["other"], value]))


def valid_args(fn: str, kind: str, inst: Instance, cleanup: list[Callable[[], None]]) -> tuple:
    """Arguments after the component with which `fn` is legal in a state that allows it."""
    r = ROLES[kind]

    def state() -> C.c_void_p:
        s = inst.get_state()
        cleanup.append(lambda: inst.free_state(s))
        return s

    one_real = real(kind, r["real_out"])
    table: dict[str, Callable[[], tuple]] = {
        "fmi2SetDebugLogging": lambda: (0, 0, None),
        "fmi2SetupExperiment": lambda: (0, 0.0, 0.0, 0, 0.0),
        "fmi2GetReal": lambda: (*one_real, doubles([0.0])),
        "fmi2GetInteger": lambda: (*real(kind, r["int_par"]), ints([0])),
        "fmi2GetBoolean": lambda: (*real(kind, r["bool_var"]), ints([0])),
        "fmi2GetString": lambda: (None, 0, None),
        "fmi2SetReal": lambda: (*real(kind, r["real_in"]), doubles([0.25])),
        "fmi2SetInteger": lambda: (*real(kind, r["int_par"]), ints([int(float(VARS[kind].by_name[r["int_par"]].start))])),
        "fmi2SetBoolean": lambda: (*real(kind, r["bool_par"]), ints([0])) if r["bool_par"] else (None, 0, None),
        "fmi2SetString": lambda: (None, 0, None),
        "fmi2GetFMUstate": lambda: (C.byref(C.c_void_p()),),
        "fmi2SetFMUstate": lambda: (state(),),
        "fmi2FreeFMUstate": lambda: (C.byref(state()),),
        "fmi2SerializedFMUstateSize": lambda: (state(), C.byref(C.c_size_t())),
        "fmi2SerializeFMUstate": lambda: (lambda s: (s, C.create_string_buffer(len(inst.serialize(s))),
                                                     len(inst.serialize(s))))(state()),
        "fmi2DeSerializeFMUstate": lambda: (lambda b: (b, len(b), C.byref(C.c_void_p())))(inst.serialize(state())),
        "fmi2GetDirectionalDerivative": lambda: (*one_real, *real(kind, r["real_in"]), doubles([1.0]), doubles([0.0])),
        "fmi2SetRealInputDerivatives": lambda: (*real(kind, r["real_in"]), ints([1]), doubles([0.0])),
        "fmi2GetRealOutputDerivatives": lambda: (*one_real, ints([1]), doubles([0.0])),
        "fmi2DoStep": lambda: (inst.time, H, 1),
        "fmi2GetStatus": lambda: (DO_STEP_STATUS, C.byref(C.c_int())),
        "fmi2GetRealStatus": lambda: (LAST_SUCCESSFUL_TIME, C.byref(C.c_double())),
        "fmi2GetIntegerStatus": lambda: (DO_STEP_STATUS, C.byref(C.c_int())),
        "fmi2GetBooleanStatus": lambda: (TERMINATED, C.byref(C.c_int())),
        "fmi2GetStringStatus": lambda: (DO_STEP_STATUS, C.byref(C.c_char_p())),
    }
    return table[fn]() if fn in table else ()


def legal(fn: str, kind: str) -> Call:
    def call(inst: Instance, _) -> int:
        cleanup: list[Callable[[], None]] = []
        status = inst(fn, *valid_args(fn, kind, inst, cleanup))
        for f in cleanup:
            f()
        return status

    return call


ILLEGAL = {
    "fmi2SetupExperiment": ("initializationMode", "stepComplete", "terminated"),
    "fmi2EnterInitializationMode": ("initializationMode", "stepComplete", "terminated"),
    "fmi2ExitInitializationMode": ("instantiated", "stepComplete", "terminated"),
    "fmi2Terminate": ("instantiated", "initializationMode", "terminated"),
    "fmi2DoStep": ("instantiated", "initializationMode", "terminated"),
    **{f"fmi2Get{t}": ("instantiated",) for t in ("Real", "Integer", "Boolean", "String")},
    **{f"fmi2Set{t}": ("terminated",) for t in ("Real", "Integer", "Boolean", "String")},
    **{f"fmi2Get{t}Status": ("instantiated", "initializationMode") for t in ("", "Real", "Integer", "Boolean", "String")},
}
UNSUPPORTED = ("fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
               "fmi2CancelStep")
WITH_COMPONENT = [f for f in PROTOTYPES if f not in ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate",
                                                        "fmi2FreeInstance")]


def state_machine_cases(kind: str) -> Iterator[Case]:
    for fn, states in ILLEGAL.items():
        for state in states:
            yield Case(f"{fn}-in-{state}", kind, state, legal(fn, kind), (fn, f"not allowed in state {state}"))
    for fn in UNSUPPORTED:
        for state in STATES:
            yield Case(f"{fn}-unsupported-in-{state}", kind, state, legal(fn, kind), (fn, "not supported"))


def foreign_component(fn: str, kind: str, how: str) -> Call:
    """`fn` with valid arguments but a null component, one of the other FMU, or a zeroed buffer."""

    def call(inst: Instance, libs: dict[str, Library]) -> int:
        cleanup: list[Callable[[], None]] = []
        args = valid_args(fn, kind, inst, cleanup)
        other = None
        if how == "null":
            c = None
        elif how == "other_fmu":
            other = Instance(libs["controller" if kind == "plant" else "plant"], "other")
            c = other.c
        else:
            garbage = C.create_string_buffer(256)
            c = C.addressof(garbage)
        status = getattr(inst.lib.dll, fn)(c, *args)
        if other is not None:
            assert other.messages == [], other.messages
            other.ok("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)  # still alive and in its state
            other.free()
        for f in cleanup:
            f()
        return status

    return call


def component_cases(kind: str) -> Iterator[Case]:
    for fn in WITH_COMPONENT:
        for how in ("null", "other_fmu", "garbage"):
            yield Case(f"{fn}-{how}-component", kind, "stepComplete", foreign_component(fn, kind, how), ())


def null_pointer_cases(kind: str) -> Iterator[Case]:
    r = ROLES[kind]
    for t in ("Real", "Integer", "Boolean", "String"):
        name = {"Real": r["real_out"], "Integer": r["int_par"], "Boolean": r["bool_var"], "String": r["real_out"]}[t]
        buf = {"Real": lambda: doubles([0.0]), "String": lambda: (C.c_char_p * 1)()}.get(t, lambda: ints([0]))
        for op, state in (("Get", "stepComplete"), ("Set", "initializationMode")):
            fn = f"fmi2{op}{t}"
            yield Case(f"{fn}-null-vr", kind, state, lambda i, _, fn=fn, buf=buf: i(fn, None, 1, buf()),
                       (fn, "vr is a null pointer"))
            yield Case(f"{fn}-null-value", kind, state,
                       lambda i, _, fn=fn, name=name: i(fn, uints([vr(kind, name)]), 1, None),
                       (fn, "value is a null pointer"))

    def with_state(f: Callable[[Instance, C.c_void_p], int]) -> Call:
        def call(inst: Instance, _) -> int:
            s = inst.get_state()
            try:
                return f(inst, s)
            finally:
                inst.free_state(s)

        return call

    def serialized(inst: Instance) -> bytes:
        s = inst.get_state()
        data = inst.serialize(s)
        inst.free_state(s)
        return data

    st = "stepComplete"
    yield Case("fmi2GetFMUstate-null", kind, st, lambda i, _: i("fmi2GetFMUstate", None),
               ("fmi2GetFMUstate", "FMUstate is a null pointer"))
    yield Case("fmi2SetFMUstate-null", kind, st, lambda i, _: i("fmi2SetFMUstate", None),
               ("fmi2SetFMUstate", "FMUstate is a null pointer"))
    yield Case("fmi2FreeFMUstate-null", kind, st, lambda i, _: i("fmi2FreeFMUstate", None),
               ("fmi2FreeFMUstate", "FMUstate is a null pointer"))
    yield Case("fmi2SerializedFMUstateSize-null-state", kind, st,
               lambda i, _: i("fmi2SerializedFMUstateSize", None, C.byref(C.c_size_t())), ("FMUstate is a null pointer",))
    yield Case("fmi2SerializedFMUstateSize-null-size", kind, st,
               with_state(lambda i, s: i("fmi2SerializedFMUstateSize", s, None)), ("size is a null pointer",))
    yield Case("fmi2SerializeFMUstate-null-state", kind, st,
               lambda i, _: i("fmi2SerializeFMUstate", None, C.create_string_buffer(16), 16),
               ("fmi2SerializeFMUstate", "FMUstate is a null pointer"))
    yield Case("fmi2SerializeFMUstate-null-buffer", kind, st,
               with_state(lambda i, s: i("fmi2SerializeFMUstate", s, None, len(i.serialize(s)))),
               ("serializedState is a null pointer",))
    yield Case("fmi2SerializeFMUstate-wrong-size", kind, st,
               with_state(lambda i, s: i("fmi2SerializeFMUstate", s, C.create_string_buffer(8), 8)),
               ("size = 8, but the serialized FMU state has",))
    yield Case("fmi2DeSerializeFMUstate-null-bytes", kind, st,
               lambda i, _: i("fmi2DeSerializeFMUstate", None, 100, C.byref(C.c_void_p())),
               ("fmi2DeSerializeFMUstate", "serializedState is a null pointer"))
    yield Case("fmi2DeSerializeFMUstate-null-state", kind, st,
               lambda i, _: (lambda b: i("fmi2DeSerializeFMUstate", b, len(b), None))(serialized(i)),
               ("fmi2DeSerializeFMUstate", "FMUstate is a null pointer"))
    yield Case("fmi2DeSerializeFMUstate-corrupt", kind, st,
               lambda i, _: (lambda b: i("fmi2DeSerializeFMUstate", b, len(b), C.byref(C.c_void_p())))(
                   serialized(i)[:-9] + b"\0" * 9), ("checksum mismatch",))
    for fn in ("fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
               "fmi2GetStringStatus"):
        kind_ok = {"fmi2GetRealStatus": LAST_SUCCESSFUL_TIME, "fmi2GetBooleanStatus": TERMINATED}.get(fn, DO_STEP_STATUS)
        yield Case(f"{fn}-null-value", kind, st, lambda i, _, fn=fn, k=kind_ok: i(fn, k, None),
                   (fn, "value is a null pointer"))
    yield Case("fmi2SetDebugLogging-null-categories", kind, st,
               lambda i, _: i("fmi2SetDebugLogging", 1, 2, None), ("categories is a null pointer",))
    yield Case("fmi2SetDebugLogging-null-category", kind, st,
               lambda i, _: i("fmi2SetDebugLogging", 1, 2, (C.c_char_p * 2)(b"logCalls", None)),
               ("categories[1] is a null pointer",))
    yield Case("fmi2SetDebugLogging-unknown-category", kind, st,
               lambda i, _: i("fmi2SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"logNope")),
               ('unknown log category "logNope"',))


def other_fmu_state_cases(kind: str) -> Iterator[Case]:
    other_kind = "controller" if kind == "plant" else "plant"

    def with_other(f: Callable[[Instance, Instance, C.c_void_p], int]) -> Call:
        def call(inst: Instance, libs: dict[str, Library]) -> int:
            other = Instance(libs[other_kind], "other")
            s = other.get_state()
            try:
                return f(inst, other, s)
            finally:
                other.free_state(s)  # still a valid state of the other FMU
                other.free()

        return call

    st = "stepComplete"
    yield Case("fmi2SetFMUstate-of-other-fmu", kind, st, with_other(lambda i, o, s: i("fmi2SetFMUstate", s)),
               ("fmi2SetFMUstate", "FMUstate was not made by this FMU"))
    yield Case("fmi2FreeFMUstate-of-other-fmu", kind, st,
               with_other(lambda i, o, s: i("fmi2FreeFMUstate", C.byref(C.c_void_p(s.value)))),
               ("fmi2FreeFMUstate", "not made by this FMU"))
    yield Case("fmi2SerializedFMUstateSize-of-other-fmu", kind, st,
               with_other(lambda i, o, s: i("fmi2SerializedFMUstateSize", s, C.byref(C.c_size_t()))),
               ("not made by this FMU",))
    yield Case("fmi2DeSerializeFMUstate-of-other-fmu", kind, st,
               with_other(lambda i, o, s: (lambda b: i("fmi2DeSerializeFMUstate", b, len(b), C.byref(C.c_void_p())))(
                   o.serialize(s))), ("fmi2DeSerializeFMUstate", "serialized FMU state is of GUID"))


def experiment_and_step_cases(kind: str) -> Iterator[Case]:
    nan, inf = math.nan, math.inf
    setups = [("start-nan", (0, 0.0, nan, 0, 0.0), "startTime = NaN is not finite"),
              ("start-inf", (0, 0.0, inf, 0, 0.0), "startTime = inf is not finite"),
              ("stop-nan", (0, 0.0, 0.0, 1, nan), "stopTime = NaN must be finite and greater than startTime = 0.0"),
              ("stop-equal-start", (0, 0.0, 1.0, 1, 1.0), "stopTime = 1.0 must be finite and greater"),
              ("stop-before-start", (0, 0.0, 1.0, 1, 0.5), "stopTime = 0.5 must be finite and greater")]
    for name, args, text in setups:
        yield Case(f"fmi2SetupExperiment-{name}", kind, "instantiated",
                   lambda i, _, a=args: i("fmi2SetupExperiment", *a), ("fmi2SetupExperiment", text))
    steps = [("h-zero", lambda t: (t, 0.0), "communicationStepSize = 0.0 must be finite and > 0"),
             ("h-negative", lambda t: (t, -H), "communicationStepSize = -0.001"),
             ("h-nan", lambda t: (t, nan), "communicationStepSize = NaN"),
             ("h-inf", lambda t: (t, inf), "communicationStepSize = inf"),
             ("h-minus-inf", lambda t: (t, -inf), "communicationStepSize = -inf"),
             ("t-ahead", lambda t: (t + H, H), "currentCommunicationPoint = 0.003 differs from the FMU's time 0.002"),
             ("t-behind", lambda t: (t - H, H), "currentCommunicationPoint = 0.001 differs"),
             ("t-nan", lambda t: (nan, H), "currentCommunicationPoint = NaN differs"),
             ("t-inf", lambda t: (inf, H), "currentCommunicationPoint = inf differs"),
             ("beyond-stop", lambda t: (t, 2 * STOP), "after stopTime = 100.0")]
    for name, args, text in steps:
        yield Case(f"fmi2DoStep-{name}", kind, "stepComplete",
                   lambda i, _, a=args: i("fmi2DoStep", *a(i.time), 1), ("fmi2DoStep", text))
    if kind == "controller":
        def outside(i: Instance, _) -> int:
            i.ok("fmi2SetReal", *real(kind, "xd[1]"), doubles([0.65 + 0.5]))
            return i("fmi2DoStep", 0.0, H, 1)

        yield Case("fmi2DoStep-initial-error-outside-funnel", kind, "initialized", outside,
                   ("fmi2DoStep", "initial tracking error e(0) = (-0.600000", "not strictly inside the funnel"))


def value_cases(kind: str) -> Iterator[Case]:
    r = ROLES[kind]
    nan, inf = math.nan, math.inf
    for x, text in ((nan, "NaN"), (inf, "inf"), (-inf, "-inf")):
        for state in ("initializationMode", "stepComplete"):
            yield Case(f"input-{text}-in-{state}", kind, state, set_one("fmi2SetReal", kind, r["real_in"], x),
                       (f"`{r['real_in']}` = {text} is not a finite number",))
        pars = {"plant": ["object.x0", "object.mass", "grasp.k_lin", "h_internal"],
                "controller": ["rho0[1]", "K1[2]", "nn.q_min[1]", "kin.left.base[1]", "xi_max"]}[kind]
        for p in pars:
            yield Case(f"parameter-{p}-{text}", kind, "instantiated", set_batch(kind, p, x),
                       (f"`{p}` = {text} is not a finite number",))
    # declared min / max of the model description, every parameter that has them
    for v in VARS[kind].by_name.values():
        if v.causality != "parameter" or v.type == "Boolean":
            continue
        lo, hi = LIMITS[kind][v.name]
        fn = "fmi2SetInteger" if v.type == "Integer" else "fmi2SetReal"
        if lo is not None:
            bad = int(lo) - 1 if v.type == "Integer" else lo - 1 if lo <= 0 else lo / 2
            yield Case(f"parameter-{v.name}-below-min", kind, "instantiated", set_batch(kind, v.name, bad, fn),
                       (f"`{v.name}` = {fmt(bad, v.type)} is below its minimum {fmt(lo, v.type)}",))
        if hi is not None:
            bad = int(hi) + 1 if v.type == "Integer" else hi * 2 + 1
            yield Case(f"parameter-{v.name}-above-max", kind, "initializationMode", set_batch(kind, v.name, bad, fn),
                       (f"`{v.name}` = {fmt(bad, v.type)} is above its maximum {fmt(hi, v.type)}",))


def fmt(x: float, type_: str) -> str:
    """As the layer prints values: Rust's `{:?}` (shortest round trip, exponent without sign or
    padding), without a trailing `.0`."""
    if type_ == "Integer":
        return str(int(x))
    s = repr(float(x))
    if "e" in s:
        mantissa, exponent = s.split("e")
        return f"{mantissa}e{int(exponent)}"
    return s.removesuffix(".0")


def exit_initialization_cases(kind: str) -> Iterator[Case]:
    """Parameter combinations the layer accepts but exitInitializationMode refuses; the instance stays in
    initializationMode, the parameters are put back and the next exit succeeds."""
    if kind == "controller":
        checks = [({f"rho_inf[{k}]": v}, (f"rho_inf[{k}] = {fmt(v, 'Real')}", f"< rho0[{k}] = {fmt(r0, 'Real')}"))
                  for k, r0, v in ((1, 0.2, 0.2), (2, 0.2, 0.2), (3, 0.4, 0.4), (1, 0.2, 0.3))]
        checks += [
            ({"rho0[2]": 0.01}, ("rho_inf[2] = 0.012", "< rho0[2] = 0.01")),
            ({"switch.d1_scale": 1.5}, ("switch.d1_scale = 1.5", "< switch.d2_scale = 1.5")),
            ({"switch.d2_scale": 0.5}, ("switch.d1_scale = 1", "< switch.d2_scale = 0.5")),
            ({"nn.q_min[2]": 3.0}, ("nn.q_min[2] = 3", "< nn.q_max[2] = 2.61")),
            ({"nn.q_max[3]": -2.0}, ("nn.q_min[3] = -1.57", "< nn.q_max[3] = -2")),
            ({"kin.left.link2[1]": 0.0, "kin.left.link2[2]": 0.0}, ("kin.left.link2", "non-zero vector")),
            ({"kin.right.link1[1]": 0.0, "kin.right.link1[2]": 0.0}, ("kin.right.link1", "non-zero vector")),
        ]
    else:  # single values outside the declared ranges are refused on set (parameter-*-below-min)
        checks = [({"object.x0": 1.6}, ("object.x0, object.y0, object.theta0) = (1.6, 0.2, 0.2)", "not reachable")),
                   ({"object.y0": -1.5}, ("(0.55, -1.5, 0.2)", "not reachable"))]
    for values, text in checks:
        names = list(values)
        starts = [float(VARS[kind].by_name[n].start) for n in names]

        def call(i: Instance, _, names=names, values=values) -> int:
            i.set_reals(names, [values[n] for n in names])
            return i("fmi2ExitInitializationMode")

        yield Case(f"exit-initialization-{'-'.join(f'{n}={values[n]:g}' for n in names)}", kind, "initializationMode",
                   call, ("fmi2ExitInitializationMode", *text),
                   repair=lambda i, names=names, starts=starts: i.set_reals(names, starts))


def reference_cases(kind: str) -> Iterator[Case]:
    r = ROLES[kind]
    n = n_vars(kind)
    for state in ("initialized", "stepComplete"):
        yield Case(f"real-parameter-after-initialization-{state}", kind, state,
                   set_one("fmi2SetReal", kind, r["real_par"], r["other"]),
                   ((f"`{r['real_par']}` (vr {vr(kind, r['real_par'])}) is a parameter and cannot be set after "
                     "initialization"),))
        yield Case(f"integer-parameter-after-initialization-{state}", kind, state,
                   set_one("fmi2SetInteger", kind, r["int_par"], 1), (f"`{r['int_par']}`", "after initialization"))
    if r["bool_par"]:
        yield Case("boolean-parameter-after-initialization", kind, "stepComplete",
                   set_one("fmi2SetBoolean", kind, r["bool_par"], 1), (f"`{r['bool_par']}`", "after initialization"))
    for state in ("instantiated", "initializationMode", "stepComplete"):
        yield Case(f"set-output-in-{state}", kind, state, set_one("fmi2SetReal", kind, r["real_out"], 0.0),
                   (f"`{r['real_out']}` (vr {vr(kind, r['real_out'])}) is an output and cannot be set",))
    if kind == "controller":
        yield Case("set-boolean-output", kind, "stepComplete", set_one("fmi2SetBoolean", kind, "outside_funnel", 1),
                   ("`outside_funnel`", "is an output and cannot be set"))
    # more references than variables
    for t, buf in (("Real", lambda m: doubles([0.0] * m)), ("Integer", lambda m: ints([0] * m)),
                   ("Boolean", lambda m: ints([0] * m)), ("String", lambda m: (C.c_char_p * m)())):
        for op, state in (("Get", "stepComplete"), ("Set", "initializationMode")):
            fn = f"fmi2{op}{t}"
            yield Case(f"{fn}-nvr-exceeds-variables", kind, state,
                       lambda i, _, fn=fn, buf=buf: i(fn, uints([0] * (n + 1)), n + 1, buf(n + 1)),
                       (fn, f"nvr = {n + 1} exceeds the number of variables ({n})"))
    # unknown value references
    for bad in (n, n + 1000, 2**32 - 1):
        yield Case(f"fmi2GetReal-unknown-vr-{bad}", kind, "stepComplete",
                   lambda i, _, b=bad: i("fmi2GetReal", uints([vr(kind, r["real_out"]), b]), 2, doubles([0, 0])),
                   ("fmi2GetReal", f"unknown value reference {bad} (the model has {n} variables)"))
        yield Case(f"fmi2SetReal-unknown-vr-{bad}", kind, "instantiated",
                   lambda i, _, b=bad: i("fmi2SetReal", uints([vr(kind, r["real_par"]), b]), 2,
                                         doubles([r["other"], 1.0])),
                   ("fmi2SetReal", f"unknown value reference {bad}"))
    yield Case("fmi2SetInteger-unknown-vr", kind, "instantiated", lambda i, _: i("fmi2SetInteger", uints([n]), 1, ints([1])),
               (f"unknown value reference {n}",))
    yield Case("fmi2GetBoolean-unknown-vr", kind, "stepComplete",
               lambda i, _: i("fmi2GetBoolean", uints([99999]), 1, ints([0])), ("unknown value reference 99999",))
    # wrong type
    wrong = [("fmi2GetInteger", r["real_out"], "Real", "Integer", "stepComplete"),
             ("fmi2GetReal", r["int_par"], "Integer", "Real", "stepComplete"),
             ("fmi2GetBoolean", r["real_out"], "Real", "Boolean", "stepComplete"),
             ("fmi2SetReal", r["int_par"], "Integer", "Real", "instantiated"),
             ("fmi2SetInteger", r["real_par"], "Real", "Integer", "instantiated"),
             ("fmi2SetBoolean", r["real_par"], "Real", "Boolean", "instantiated"),
             ("fmi2SetInteger", r["bool_var"], "Boolean", "Integer", "instantiated")]
    for fn, name, has, wanted, state in wrong:
        conv = doubles if fn.endswith("Real") else ints
        yield Case(f"{fn}-on-{has}-{name}", kind, state,
                   lambda i, _, fn=fn, name=name, conv=conv: i(fn, uints([vr(kind, name)]), 1, conv([0])),
                   (fn, f"`{name}` (vr {vr(kind, name)}) is of type {has}, not {wanted}"))
    yield Case("fmi2SetReal-batch-with-integer", kind, "instantiated",
               lambda i, _: i("fmi2SetReal", uints([vr(kind, r["real_par"]), vr(kind, r["int_par"])]), 2,
                              doubles([r["other"], 1.0])), (f"`{r['int_par']}`", "is of type Integer, not Real"))
    for fn, state in (("fmi2GetString", "stepComplete"), ("fmi2SetString", "instantiated")):
        yield Case(f"{fn}-on-Real", kind, state,
                   lambda i, _, fn=fn: i(fn, uints([vr(kind, r["real_out"])]), 1, (C.c_char_p * 1)(b"x")),
                   (fn, "is of type Real, not String (this FMU has no String variables)"))


def status_cases(kind: str) -> Iterator[Case]:
    buffers = {"fmi2GetStatus": C.c_int, "fmi2GetRealStatus": C.c_double, "fmi2GetIntegerStatus": C.c_int,
               "fmi2GetBooleanStatus": C.c_int, "fmi2GetStringStatus": C.c_char_p}
    for fn, ctype in buffers.items():
        for bad in (-1, 4, 99):
            yield Case(f"{fn}-unknown-kind-{bad}", kind, "stepComplete",
                       lambda i, _, fn=fn, b=bad, ct=ctype: i(fn, b, C.byref(ct())), (fn, f"unknown status kind {bad}"))
    names = ["fmi2DoStepStatus", "fmi2PendingStatus", "fmi2LastSuccessfulTime", "fmi2Terminated"]
    available = {("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME), ("fmi2GetBooleanStatus", TERMINATED)}
    for fn, ctype in buffers.items():
        for k in (DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED):
            if (fn, k) in available:
                continue

            def call(i: Instance, _, fn=fn, k=k, ct=ctype) -> int:
                i.ok("fmi2SetDebugLogging", 1, 1, (C.c_char_p * 1)(b"logStatusDiscard"))
                return i(fn, k, C.byref(ct()))

            yield Case(f"{fn}-{names[k]}-discard", kind, "stepComplete", call,
                       (f"{fn}: {names[k]} is not available",), status=DISCARD)


def divergence_cases(kind: str) -> Iterator[Case]:
    """Legal values whose step cannot be computed: fmi2Error (not fmi2Fatal) and nothing changes."""
    if kind == "plant":
        def stiff(i: Instance, _) -> int:  # RK4 at h_internal = 0.25 ms is unstable for this grasp
            i.set_reals(["grasp.k_lin", "object.mass"], [1e6, 5e-3])
            set_inputs(i, dict(zip(VARS[kind].names("input"), TAU)))
            i.ok("fmi2ExitInitializationMode")
            for _ in range(200):  # grows for some steps, then overflows
                before = i.output_bytes()
                status = i("fmi2DoStep", i.time, H, 1)
                if status != OK:
                    assert i.output_bytes() == before
                    return status
                i.time += H
            return status

        def repair(i: Instance) -> None:
            i.step(1e-5)  # a stable step still works from the unchanged state
            i.ok("fmi2Reset")
            i.setup(0.0, STOP)
            i.ok("fmi2EnterInitializationMode")

        yield Case("fmi2DoStep-diverging-stiff-grasp", kind, "initializationMode", stiff,
                   ("fmi2DoStep", "the plant state became non-finite in the step from t ="), repair=repair)
    else:
        for name in ("left.q[1]", "right.qd[2]", "xd[2]", "xd_dot[1]", "xd_ddot[3]"):
            def huge(i: Instance, _, name=name) -> int:
                i.set_reals([name], [1e300])
                return i("fmi2DoStep", i.time, H, 1)

            yield Case(f"fmi2DoStep-huge-input-{name}", kind, "stepComplete", huge, ("fmi2DoStep", "is not finite"))


def all_cases() -> list[Case]:
    out = []
    for kind in FMUS:
        for gen in (state_machine_cases, component_cases, null_pointer_cases, other_fmu_state_cases,
                    experiment_and_step_cases, value_cases, exit_initialization_cases, reference_cases, status_cases,
                    divergence_cases):
            out.extend(gen(kind))
    return out


def _limits() -> dict[str, dict[str, tuple[float | None, float | None]]]:
    from fmpy import read_model_description

    number = lambda x: None if x is None else float(x)
    return {kind: {v.name: (number(v.min), number(v.max)) for v in read_model_description(str(FMU_DIR / f"{name}.fmu")).modelVariables}
            for kind, name in FMUS.items()}


LIMITS = _limits()
CASES = all_cases()
assert len({(c.kind, c.id) for c in CASES}) == len(CASES), "case ids must be unique"


# --- the tests -------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=[f"{c.kind}-{c.id}" for c in CASES])
def test_bad_call(case: Case, libs: dict[str, Library], inputs: dict[str, dict[str, float]]) -> None:
    lib, values = libs[case.kind], inputs[case.kind]
    bad, twin = Instance(lib, "bad"), Instance(lib, "twin")
    try:
        for inst in (bad, twin):
            drive(inst, case.state, values)
        mark = len(bad.messages)
        status = case.call(bad, libs)
        logged = bad.messages[mark:]
        assert status == case.status, logged
        if case.expect:
            category = "logStatusDiscard" if case.status == DISCARD else "logStatusError"
            assert any(m.status == case.status and m.category == category and m.instance == "bad"
                       and all(t in m.text for t in case.expect) for m in logged), (case.expect, logged)
            assert all(m.format == "%s" for m in logged)
        else:
            assert logged == []
        if case.repair:
            case.repair(bad)
        got, expected = continuation(bad, case.state, values), continuation(twin, case.state, values)
        assert len(got) == len(expected)
        for k, (g, e) in enumerate(zip(got, expected)):
            assert g == e, f"outputs differ from the undisturbed twin at record {k} of the continuation"
        assert twin.messages == []
    finally:
        bad.free()
        twin.free()


INSTANTIATE = [
    ("null-callbacks", dict(callbacks=False), ()),
    ("null-instance-name", dict(name=None), ("fmi2Instantiate", "instanceName is a null pointer")),
    ("null-guid", dict(guid=None), ("fmuGUID is a null pointer",)),
    ("wrong-guid", dict(guid=b"{00000000-0000-0000-0000-000000000000}"),
     ('fmuGUID "{00000000-0000-0000-0000-000000000000}" does not match',)),
    ("other-fmus-guid", dict(guid="other"), ("does not match the GUID of this FMU",)),
    ("model-exchange", dict(fmu_type=ME), ("fmuType = 0: this FMU supports only fmi2CoSimulation (1)",)),
    ("unknown-fmu-type", dict(fmu_type=7), ("fmuType = 7",)),
]


@pytest.mark.parametrize("kind", list(FMUS))
@pytest.mark.parametrize(("how", "expect"), [pytest.param(kw, e, id=n) for n, kw, e in INSTANTIATE])
def test_bad_instantiate(kind: str, how: dict, expect: tuple[str, ...], libs: dict[str, Library],
                         inputs: dict[str, dict[str, float]]) -> None:
    """fmi2Instantiate refuses with a null component and a message to the logger it was given (if any);
    instances made afterwards are unaffected."""
    lib = libs[kind]
    probe = Instance(lib, "probe")  # its callbacks (and logger) serve the refused instantiation
    twin = Instance(lib, "twin")
    try:
        guid = how.get("guid", lib.guid.encode())
        if guid == "other":
            guid = libs["controller" if kind == "plant" else "plant"].guid.encode()
        name = how.get("name", b"refused")
        callbacks = C.byref(probe.callbacks) if how.get("callbacks", True) else None
        c = lib.dll.fmi2Instantiate(name, how.get("fmu_type", CS), guid, b"", callbacks, 0, 0)
        assert not c
        if expect:
            assert any(m.status == ERROR and all(t in m.text for t in expect) for m in probe.messages), probe.messages
            if name:
                assert all(m.instance == "refused" for m in probe.messages)
        else:
            assert probe.messages == []
        fresh = Instance(lib, "fresh")
        try:
            drive(fresh, "instantiated", inputs[kind])
            assert continuation(fresh, "instantiated", inputs[kind]) == continuation(twin, "instantiated", inputs[kind])
        finally:
            fresh.free()
    finally:
        probe.free()
        twin.free()


@pytest.mark.parametrize("kind", list(FMUS))
def test_null_logger_and_bad_calls(kind: str, libs: dict[str, Library], inputs: dict[str, dict[str, float]]) -> None:
    """A null logger is allowed: refused calls still return fmi2Error, nothing crashes."""
    lib = libs[kind]
    quiet, twin = Instance(lib, "quiet", logger=False), Instance(lib, "twin")
    try:
        for inst in (quiet, twin):
            drive(inst, "stepComplete", inputs[kind])
        assert quiet("fmi2DoStep", quiet.time, -1.0, 1) == ERROR
        assert quiet("fmi2GetReal", None, 1, doubles([0.0])) == ERROR
        assert quiet("fmi2ExitInitializationMode") == ERROR
        assert quiet("fmi2SetDebugLogging", 1, 0, None) == OK  # all categories on, still no logger
        assert quiet("fmi2DoStep", quiet.time + 1.0, H, 1) == ERROR
        assert continuation(quiet, "stepComplete", inputs[kind]) == continuation(twin, "stepComplete", inputs[kind])
    finally:
        quiet.free()
        twin.free()


@pytest.mark.parametrize("kind", list(FMUS))
def test_free_instance_ignores_null_and_garbage(kind: str, libs: dict[str, Library]) -> None:
    lib = libs[kind]
    garbage = C.create_string_buffer(256)
    lib.dll.fmi2FreeInstance(None)
    lib.dll.fmi2FreeInstance(C.addressof(garbage))
    assert garbage.raw == b"\0" * 256
    assert lib.dll.fmi2GetVersion() == b"2.0" and lib.dll.fmi2GetTypesPlatform() == b"default"


RESET_FROM = ("instantiated", "initializationMode", "initialized", "stepComplete", "terminated", "failed-initialization")


@pytest.mark.parametrize("kind", list(FMUS))
@pytest.mark.parametrize("state", RESET_FROM)
def test_reset_then_new_run_equals_fresh_instance(kind: str, state: str, libs: dict[str, Library],
                                                  inputs: dict[str, dict[str, float]]) -> None:
    """Another parameter value, then fmi2Reset: a default run afterwards equals a fresh instance's,
    and fmi2Reset of a fresh instance (twin) changes nothing either."""
    lib, values, r = libs[kind], inputs[kind], ROLES[kind]
    used, fresh = Instance(lib, "used"), Instance(lib, "fresh")
    try:
        used.setup(0.0, STOP)
        used.set_reals([r["real_par"]], [r["other"]])
        if state == "failed-initialization":
            used.ok("fmi2EnterInitializationMode")
            used.set_reals(*{"plant": (["object.x0"], [1.6]), "controller": (["rho_inf[1]"], [0.3])}[kind])
            assert used("fmi2ExitInitializationMode") == ERROR
        elif state != "instantiated":
            used.ok("fmi2EnterInitializationMode")
            if state != "initializationMode":
                drive_rest = {"initialized": 0, "stepComplete": 5, "terminated": 5}[state]
                set_inputs(used, values)
                used.ok("fmi2ExitInitializationMode")
                for _ in range(drive_rest):
                    set_inputs(used, values)
                    used.step(H)
                if state == "terminated":
                    used.ok("fmi2Terminate")
        used.ok("fmi2Reset")
        assert used("fmi2DoStep", 0.0, H, 1) == ERROR  # back in instantiated
        fresh.ok("fmi2Reset")
        assert continuation(used, "instantiated", values) == continuation(fresh, "instantiated", values)
        assert used.get_reals([r["real_par"]])[0] == float(VARS[kind].by_name[r["real_par"]].start)
    finally:
        used.free()
        fresh.free()


def test_status_available_kinds(libs: dict[str, Library], inputs: dict[str, dict[str, float]]) -> None:
    for kind, lib in libs.items():
        inst = Instance(lib, kind)
        try:
            drive(inst, "stepComplete", inputs[kind])
            t, done = C.c_double(), C.c_int(7)
            inst.ok("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, C.byref(t))
            inst.ok("fmi2GetBooleanStatus", TERMINATED, C.byref(done))
            assert t.value == inst.time == 2 * H and done.value == 0
        finally:
            inst.free()


def test_case_count() -> None:
    """The matrix is as large as designed (guards against generators silently yielding nothing)."""
    per_kind = {kind: sum(c.kind == kind for c in CASES) for kind in FMUS}
    print(f"\nbad-input matrix: {len(CASES)} test_bad_call cases {per_kind}, + "
          f"{len(INSTANTIATE) * 2} instantiate, {len(RESET_FROM) * 2} reset cases")
    assert all(n > 200 for n in per_kind.values()), per_kind


@pytest.mark.parametrize("h", [1e6, 1e100, 1e300])
def test_huge_step_is_refused_and_changes_nothing(h: float, libs: dict[str, Library]) -> None:
    """Without a stopTime any finite h > 0 is legal for the layer. The plant refuses steps that
    need more than plant::MAX_SUBSTEPS internal steps (it would otherwise run for ever), the
    controller steps with h Theta gamma >= 1 (the Euler leakage of (34) would flip the weights);
    both leave the instance as it was, and the next normal step works."""
    plant, controller = Instance(libs["plant"], "plant"), Instance(libs["controller"], "controller")
    try:
        closed_loop(plant, controller, 500)  # non-zero weights
        for inst, text in ((plant, "internal steps of h_internal"), (controller, "too long for the explicit Euler step")):
            before = inst.output_bytes()
            mark = len(inst.messages)
            assert inst("fmi2DoStep", 0.5, h, 1) == ERROR
            assert any(text in m.text for m in inst.messages[mark:]), inst.messages[mark:]
            assert inst.output_bytes() == before
            inst.ok("fmi2DoStep", 0.5, H, 1)
        state = controller.get_state()
        data = controller.serialize(state)
        controller.free_state(state)
        controller.free_state(controller.deserialize(data))  # its own state can be restored
    finally:
        plant.free()
        controller.free()
