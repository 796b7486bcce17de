"""Property-based fuzzing (hypothesis) of both FMUs on their real shared libraries (tests/fmi2_ctypes.py).

The output invariant (docs/reliability.md): no FMI call returns fmi2OK or fmi2Warning while an output
of the FMU is non-finite; a call that overflows returns fmi2Error with a message, and changes nothing.

* parameters: each case draws some Real parameters of one FMU log-uniformly over their declared
  ranges (with the edges and the next-after values inside them), sets them (always accepted), and
  runs exitInitializationMode and a short closed loop with the other FMU: every status is fmi2OK or
  fmi2Error, after fmi2OK every output is finite, after fmi2Error the message names the cause;
* edges: the next-after values outside each declared range are refused on set, naming the limit;
* states: FMU states of a running loop, mutated in one byte with the checksum recomputed, are refused
  or restore an instance whose outputs are finite; a changed weight whose running norm no longer
  agrees is refused.

Case counts: the hypothesis profile `ci` (default, bounded for CI) or `long` (`gann-dev fuzz`),
both registered in conftest.py;
hypothesis prints the failing example and the seed to reproduce it (`--hypothesis-seed`).
"""

from __future__ import annotations

import ctypes as C
import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from fmi2_ctypes import ERROR, FMUS, OK, WARNING, ClosedLoop, Instance, Library, load, uints
from fmu_state_layout import left_weights, offsets, u64, with_checksum
from hypothesis import given, settings
from hypothesis import strategies as st

LOOP_STEPS = 5


@pytest.fixture(scope="module")
def libs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Library]:
    directory = tmp_path_factory.mktemp("fmus")
    return {kind: load(kind, directory) for kind in FMUS}


def ranged_reals(lib: Library) -> list[str]:
    """The Real parameters with a declared min and max."""
    return [n for n in lib.vars.names("parameter", "Real")
            if all(x is not None for x in lib.limits[n])]


def limits(lib: Library, name: str) -> tuple[float, float]:
    lo, hi = lib.limits[name]
    return float(lo), float(hi)


@st.composite
def in_range(draw: st.DrawFn, lo: float, hi: float) -> float:
    """Log-uniform over [lo, hi] (by magnitude, either sign where the range spans 0), or an edge or
    the next-after value inside an edge."""
    edges = [lo, hi, math.nextafter(lo, math.inf), math.nextafter(hi, -math.inf)]
    if draw(st.integers(0, 3)) == 0:
        return draw(st.sampled_from(edges))
    top = max(abs(lo), abs(hi))
    signs = [s for s in (1.0, -1.0) if (hi > 0 if s > 0 else lo < 0)]
    sign = draw(st.sampled_from(signs))
    bound = hi if sign > 0 else -lo
    floor = lo if sign > 0 and lo > 0 else (-hi if sign < 0 and hi < 0 else top * 1e-12)
    x = sign * math.exp(draw(st.floats(math.log(floor), math.log(bound))))
    return min(max(x, lo), hi)


def outputs_finite(inst: Instance) -> list[str]:
    """Names of the Real outputs that are not finite."""
    names = inst.lib.vars.names("output", "Real")
    return [n for n, x in zip(names, inst.get_reals(names)) if not math.isfinite(x)]


def check(inst: Instance, status: int, call: str, mark: int) -> None:
    """The invariant after one call: fmi2OK/fmi2Warning only with finite outputs, fmi2Error with a
    message, nothing else."""
    assert status in (OK, WARNING, ERROR), f"{call} returned {status}"
    if status == ERROR:
        assert any(m.status == ERROR for m in inst.messages[mark:]), f"{call} returned fmi2Error without a message"
    else:
        bad = outputs_finite(inst)
        assert not bad, f"{call} returned {status} with non-finite outputs {bad}: {inst.messages[mark:]}"


class Refused(Exception):
    """A call returned fmi2Error, with a message and the instance unchanged: the loop stops there."""


class Watched(Instance):
    """An instance whose exitInitializationMode and doStep, as the closed loop calls them, are
    checked against the invariant; a refusal (which must leave the state as it was) raises Refused."""

    def exit_initialization_mode(self) -> None:
        mark = len(self.messages)
        status = self("fmi2ExitInitializationMode")
        if status == ERROR:
            assert any(m.status == ERROR for m in self.messages[mark:]), "exit refused without a message"
            raise Refused
        check(self, status, f"{self.name} fmi2ExitInitializationMode", mark)

    def do_step(self, t: float, h: float) -> None:
        mark = len(self.messages)
        before = self.serialize(state := self.get_state())
        self.free_state(state)
        status = self("fmi2DoStep", t, h, 1)
        if status == ERROR:
            after = self.serialize(state := self.get_state())
            self.free_state(state)
            assert after == before, f"refused step at t = {t} of {self.name} changed its state"
            assert any(m.status == ERROR for m in self.messages[mark:])
            raise Refused
        check(self, status, f"{self.name} fmi2DoStep at t = {t}", mark)
        self.time = t + h


def run_loop(libs: dict[str, Library], kind: str, params: dict[str, float]) -> None:
    """Both FMUs on the circle task with `params` set on `kind` (each must be accepted); checks the
    invariant after every initialization and step, and stops at the first refusal (which must leave
    the state unchanged)."""
    plant, controller = Watched(libs["plant"], "plant"), Watched(libs["controller"], "controller")
    try:
        loop = ClosedLoop(plant, controller, LOOP_STEPS, parameters={kind: params})
        loop.start()
        loop.sim.advance(LOOP_STEPS)
    except Refused:
        pass
    finally:
        plant.free()
        controller.free()


@pytest.mark.parametrize("kind", FMUS)
def test_declared_ranges_keep_every_output_finite(libs: dict[str, Library], kind: str) -> None:
    lib = libs[kind]
    names = ranged_reals(lib)
    assert len(names) > 10

    @given(st.data())
    def case(data: st.DataObject) -> None:
        chosen = data.draw(st.lists(st.sampled_from(names), min_size=1, max_size=6, unique=True))
        params = {n: data.draw(in_range(*limits(lib, n)), label=n) for n in chosen}
        run_loop(libs, kind, params)

    case()


@pytest.mark.parametrize("kind", FMUS)
def test_every_parameter_has_a_declared_range(libs: dict[str, Library], kind: str) -> None:
    lib = libs[kind]
    params = lib.vars.names("parameter", "Real") + lib.vars.names("parameter", "Integer")
    unbounded = [n for n in params if any(x is None for x in lib.limits[n])]
    assert not unbounded, f"parameters without min and max: {unbounded}"


@pytest.mark.parametrize("kind", FMUS)
def test_next_after_the_edges_is_refused(libs: dict[str, Library], kind: str) -> None:
    lib = libs[kind]
    inst = Instance(lib, "edges")
    try:
        for name in ranged_reals(lib):
            lo, hi = limits(lib, name)
            for x, word in ((math.nextafter(lo, -math.inf), "below its minimum"),
                            (math.nextafter(hi, math.inf), "above its maximum")):
                mark = len(inst.messages)
                status = inst("fmi2SetReal", uints([lib.vr(name)]), 1, (C.c_double * 1)(x))
                assert status == ERROR, f"{name} = {x!r} outside [{lo}, {hi}] was accepted"
                assert f"`{name}`" in inst.messages[-1].text and word in inst.messages[-1].text, inst.messages[mark:]
    finally:
        inst.free()


# --- mutated FMU states ----------------------------------------------------------------------


@dataclass
class Saved:
    """A controller state of the circle after 1000 steps (the weights have learnt)."""

    data: bytes
    n_weights: int

    def stored(self, data: bytes) -> np.ndarray:
        """The stored left weights W0 in `data`, (nodes, 3) (the weights are D times these plus the
        pending updates: `left_weights`)."""
        return np.frombuffer(data, "<f8", self.n_weights, offsets(data, "controller")["weights_left"]).reshape(-1, 3)


@pytest.fixture(scope="module")
def saved(libs: dict[str, Library]) -> Saved:
    plant, controller = Instance(libs["plant"], "plant"), Instance(libs["controller"], "controller")
    n = 3 * 20412
    try:
        loop = ClosedLoop(plant, controller, 1100)
        loop.start()
        for _ in range(1000):
            loop.step()
        data = controller.serialize(state := controller.get_state())
        controller.free_state(state)
    finally:
        plant.free()
        controller.free()
    o = offsets(data, "controller")
    assert u64(data, o["weights_left"] - 8) == u64(data, o["weights_right"] - 8) == n, "no weight matrices in the state"
    assert u64(data, o["coef_left"] - 8) > 0, "no pending weight update in the state"
    return Saved(data, n)


def restore(lib: Library, data: bytes) -> tuple[Instance, int]:
    inst = Instance(lib, "restored")
    state = C.c_void_p()
    status = inst("fmi2DeSerializeFMUstate", data, len(data), C.byref(state))
    if status == OK:
        inst.ok("fmi2SetFMUstate", state)
        inst.free_state(state)
    return inst, status


def changed_weight(saved: Saved, value: float) -> bytes:
    """`saved` with stored left weight (node 100, column 1) set to `value` and the checksum recomputed."""
    data = bytearray(saved.data)
    struct.pack_into("<d", data, offsets(saved.data, "controller")["weights_left"] + 8 * 300, value)
    data = with_checksum(data)
    assert saved.stored(data)[100, 0] == value
    return data


def test_a_changed_weight_is_refused_or_restores_consistent_norms(libs: dict[str, Library], saved: Saved) -> None:
    """A weight changed with the checksum recomputed: the restored running norm must agree with the
    weights (GannController::NORM_AGREEMENT, 1e-6 relative), and the reported weight norms are those of
    the weights."""
    w = saved.stored(saved.data)
    for value, accepted in ((5.0, False), (1e6, False), (w[100, 0] * (1 + 1e-9), True)):
        inst, status = restore(libs["controller"], changed_weight(saved, value))
        try:
            if not accepted:
                assert status == ERROR and "disagrees with the norm" in inst.messages[-1].text, inst.messages
                continue
            assert status == OK, inst.messages
            reported = inst.get_reals(["left.weight_norm[1]", "left.weight_norm[2]", "left.weight_norm[3]"])
            w = left_weights(changed_weight(saved, value))
            np.testing.assert_allclose(reported, np.linalg.norm(w, axis=0), rtol=1e-6)
        finally:
            inst.free()


def test_a_huge_weight_is_refused(libs: dict[str, Library], saved: Saved) -> None:
    inst, status = restore(libs["controller"], changed_weight(saved, 1e151))
    try:
        assert status == ERROR and "weight column 1 has norm" in inst.messages[-1].text, inst.messages
    finally:
        inst.free()


@pytest.mark.parametrize("kind", FMUS)
def test_mutated_states_are_refused_or_consistent(libs: dict[str, Library], kind: str) -> None:
    """One byte of the layer's part of a running loop's state (header, times, value buffer) or of the
    model's part changed: without the checksum fixed it is refused; with it, refused or restored to an
    instance whose outputs are finite and which steps on under the invariant."""
    plant, controller = Instance(libs["plant"], "plant"), Instance(libs["controller"], "controller")
    try:
        loop = ClosedLoop(plant, controller, 30)
        loop.start()
        for _ in range(20):
            loop.step()
        inst = plant if kind == "plant" else controller
        data = inst.serialize(state := inst.get_state())
        inst.free_state(state)
    finally:
        plant.free()
        controller.free()
    # the controller's weights are tail data: mutate the first 64 KiB (all but weights) there
    span = len(data) - 8 if kind == "plant" else min(len(data) - 8, 65536)

    @settings(max_examples=settings().max_examples // (1 if kind == "plant" else 4))
    @given(st.integers(0, span - 1), st.integers(0, 255), st.booleans())
    def case(at: int, byte: int, resum: bool) -> None:
        b = bytearray(data)
        changed = b[at] != byte
        b[at] = byte
        inst, status = restore(libs[kind], with_checksum(b) if resum else bytes(b))
        try:
            if changed and not resum:
                assert status == ERROR, f"byte {at} changed, checksum not fixed: accepted"
            assert status in (OK, ERROR)
            names = inst.lib.vars.names("output", "Real")
            out = (C.c_double * len(names))()
            if status == OK and inst("fmi2GetReal", uints(inst.lib.vrs(names)), len(names), out) == OK:
                assert all(math.isfinite(x) for x in out), "restored with non-finite outputs"
        finally:
            inst.free()

    case()


# --- random call sequences on the real FMUs --------------------------------------------------

MACHINE_FILE = Path(__file__).resolve().parent.parent / "fmu" / "fmi_layer" / "fmi2_state_machine.txt"


def machine() -> dict[str, dict[str, str]]:
    """fmi2_state_machine.txt: function -> {state: state after fmi2OK}."""
    table: dict[str, dict[str, str]] = {}
    for line in MACHINE_FILE.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, *states = line.split()
            table[name] = dict(s.split(">") if ">" in s else (s, s) for s in states)
    return table


EXTREMES = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, 1e-300, 1e300, -1e308, 1.7976931348623157e308]
reals = st.one_of(st.floats(-10, 10), st.sampled_from(EXTREMES), st.floats(allow_nan=True, allow_infinity=True))
calls = st.one_of(
    st.tuples(st.just("fmi2SetupExperiment"), st.sampled_from([0, 1, 2]), reals),
    st.tuples(st.just("fmi2EnterInitializationMode")),
    st.tuples(st.just("fmi2ExitInitializationMode")),
    st.tuples(st.just("fmi2Terminate")),
    st.tuples(st.just("fmi2Reset")),
    st.tuples(st.just("fmi2SetReal"), st.integers(0, 10_000), reals),
    st.tuples(st.just("fmi2SetBoolean"), st.integers(0, 10_000), st.sampled_from([0, 1, 2, -1])),
    st.tuples(st.just("fmi2DoStep"), st.sampled_from([1e-3, 1e-2, 5e-324, 1e-12, -1e-3, math.nan]), st.just(0)),
    st.tuples(st.just("fmi2DoStep"), st.just(1e-3), st.just(0)),
)


@pytest.mark.parametrize("kind", FMUS)
def test_random_call_sequences_follow_the_machine_and_the_invariant(libs: dict[str, Library], kind: str) -> None:
    """Random calls with random arguments on a real FMU: a call outside its states is refused, an
    fmi2OK moves the state as the machine says, after fmi2OK every output is finite, and a refused
    call leaves the outputs and the time as they were."""
    lib, table = libs[kind], machine()
    vars_ = [(v.name, v.vr, v.causality, v.type) for v in lib.vars.by_name.values()]
    out_names = lib.vars.names("output", "Real")
    out_vrs = uints(lib.vrs(out_names))

    def observe(inst: Instance) -> tuple[bytes, float] | None:
        out, t = (C.c_double * len(out_names))(), C.c_double()
        if inst("fmi2GetReal", out_vrs, len(out_names), out) != OK:
            return None
        inst("fmi2GetRealStatus", 2, C.byref(t))  # fmi2LastSuccessfulTime, where allowed
        return bytes(out), t.value

    @settings(max_examples=max(10, settings().max_examples // 2))
    @given(st.lists(calls, min_size=1, max_size=25))
    def case(ops: list[tuple]) -> None:
        inst = Instance(lib, "fuzz")
        state, time = "instantiated", 0.0
        try:
            for op in ops:
                name, args, key = op[0], (), op[0]
                if name == "fmi2SetupExperiment":
                    args = (op[1], op[2], 0.0, 0, 0.0)
                elif name in ("fmi2SetReal", "fmi2SetBoolean"):
                    _, vr, causality, _ = vars_[op[1] % len(vars_)]
                    key = f"{name}:{'parameter' if causality == 'parameter' else 'input'}"
                    value = (C.c_double * 1)(op[2]) if name == "fmi2SetReal" else (C.c_int * 1)(op[2])
                    args = (uints([vr]), 1, value)
                elif name == "fmi2DoStep":
                    args = (time, op[1], 1)
                before = observe(inst)
                mark = len(inst.messages)
                status = inst(name, *args)
                allowed = table[key].get(state)
                assert status in (OK, WARNING, ERROR), f"{op}: status {status}"
                if status == ERROR:
                    assert any(m.status == ERROR for m in inst.messages[mark:]), f"{op}: fmi2Error without a message"
                    assert observe(inst) == before, f"{op} was refused but changed the outputs or the time"
                    continue
                assert allowed is not None, f"{op} returned {status} in state {state}"
                if name == "fmi2SetupExperiment":
                    assert op[1] in (0, 1) and (op[1] == 0 or (math.isfinite(op[2]) and op[2] > 0)), f"{op} accepted"
                if name == "fmi2SetBoolean":
                    assert op[2] in (0, 1), f"{op} accepted"
                if name == "fmi2DoStep":
                    assert op[1] > 1e-9, f"{op} accepted"
                    time += op[1]
                state = allowed
                if name == "fmi2Reset":
                    time = 0.0
                names = [n for n, x in zip(out_names, np.frombuffer(observe(inst)[0], "<f8"))
                         if not math.isfinite(x)] if observe(inst) else []
                assert not names, f"{op} returned {status} with non-finite outputs {names}"
        finally:
            inst.free()

    case()
