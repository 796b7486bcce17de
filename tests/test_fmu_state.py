"""FMU state and communication steps of both FMUs, through fmpy on the real FMUs, on the gann circle task.

`Loop` steps controller + plant one communication point at a time with the bench's loop,
bench.coupling.CoSimulation, on bench.fmi2_binding's Slave (test_loop_is_the_bench_master checks
that it reproduces bench.master.run bit for bit). FMU states are taken at a communication point
k, after the plant step to t_k and before the controller samples the plant at t_k.

Comparisons are bit-identical (bytes of every recorded output of both FMUs, weight norms included).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2FMUstate
from fmu_state_layout import flip, offsets, patch, pending_coefficients

from bench.coupling import CoSimulation
from bench.fmi2_binding import Slave
from bench.master import run
from bench.paths import FMU_DIR
from bench.scenarios import Scenario, circle
from bench.slave import FMUError

FMUS = {"plant": FMU_DIR / "BimanualPlant.fmu", "controller": FMU_DIR / "GannController.fmu"}
H = 1e-3
K_SAVE, K_END = 5000, 6000  # t = 5 s and 6 s
K_SHORT = K_SAVE + 200  # continuation checked after a refused call (0.2 s)
WEIGHT_NORMS = [f"controller.{arm}.weight_norm[{j}]" for arm in ("left", "right") for j in (1, 2, 3)]
LAST_SUCCESSFUL_TIME = 2


class Loop:
    """Plant + controller on the communication points `times` (default: the scenario's), steps
    `steps[k]` from `times[k]`, set up without a stop time."""

    def __init__(self, scenario: Scenario, times: np.ndarray | None = None, steps: np.ndarray | None = None):
        self.plant = Slave(FMUS["plant"], "plant", logging_on=False)
        self.controller = Slave(FMUS["controller"], "controller", logging_on=False)
        self.slaves = {"plant": self.plant, "controller": self.controller}
        self.sim = CoSimulation(self.plant, self.controller, scenario, times=times, steps=steps, stop_time=False)
        self.times = self.sim.times

    def start(self) -> None:
        self.sim.start()

    def advance(self, k_end: int) -> None:
        """Communication points k .. k_end - 1: record both FMUs there and step on to t_k_end."""
        self.sim.advance(k_end)

    def recorded(self, k0: int, k1: int) -> dict[str, np.ndarray]:
        return {name: signal[k0:k1].copy() for name, signal in self.sim.recorder.signals().items()}

    # FMU states of both slaves, through fmpy's FMU2Slave
    def get_states(self) -> dict[str, fmi2FMUstate]:
        return {kind: s._fmu.getFMUstate() for kind, s in self.slaves.items()}

    def set_states(self, states: dict[str, fmi2FMUstate], k: int) -> None:
        for kind, s in self.slaves.items():
            s._fmu.setFMUstate(states[kind])
        self.sim.k = k

    def free_states(self, states: dict[str, fmi2FMUstate]) -> None:
        for kind, s in self.slaves.items():
            s._fmu.freeFMUstate(states[kind])

    def serialize(self, states: dict[str, fmi2FMUstate]) -> dict[str, bytes]:
        return {kind: s._fmu.serializeFMUstate(states[kind]) for kind, s in self.slaves.items()}

    def deserialize(self, data: dict[str, bytes]) -> dict[str, fmi2FMUstate]:
        return {kind: s._fmu.deSerializeFMUstate(data[kind]) for kind, s in self.slaves.items()}

    def fmu_time(self, kind: str) -> float:
        return self.slaves[kind]._fmu.getRealStatus(LAST_SUCCESSFUL_TIME)

    def free(self) -> None:
        for s in self.slaves.values():
            s.free()


def assert_bit_identical(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    differing = [n for n in a if a[n].tobytes() != b[n].tobytes()]
    assert not differing, f"{len(differing)} signals differ, e.g. {differing[:5]}"


def circle_loop() -> Loop:
    return Loop(circle("gann", duration=K_END * H, step=H))


@dataclass
class AtFiveSeconds:
    """The run to 5 s, its FMU states serialized, and the continuation to 6 s recorded twice:
    straight on, and again after fmi2SetFMUstate of the states taken at 5 s."""

    data: dict[str, bytes]
    straight: dict[str, np.ndarray]
    replayed: dict[str, np.ndarray]
    fmu_times: list[float]


@pytest.fixture(scope="module")
def at_5s() -> AtFiveSeconds:
    loop = circle_loop()
    try:
        loop.start()
        loop.advance(K_SAVE)
        states = loop.get_states()
        data = loop.serialize(states)
        loop.advance(K_END)
        straight = loop.recorded(K_SAVE, K_END)
        loop.set_states(states, K_SAVE)
        times = [loop.fmu_time(kind) for kind in ("plant", "controller")]
        loop.advance(K_END)
        replayed = loop.recorded(K_SAVE, K_END)
        loop.free_states(states)
    finally:
        loop.free()  # the instances are gone: every further test starts from the serialized bytes
    return AtFiveSeconds(data, straight, replayed, times)


@pytest.fixture(scope="module")
def restored(at_5s: AtFiveSeconds) -> Iterator[tuple[Loop, dict[str, fmi2FMUstate]]]:
    """New instances (never initialized) holding the deserialized states of 5 s."""
    loop = circle_loop()
    states = loop.deserialize(at_5s.data)
    yield loop, states
    loop.free_states(states)
    loop.free()


def test_loop_is_the_bench_master() -> None:
    scenario = circle("gann", duration=0.3, step=H)
    master = run(scenario)
    loop = Loop(scenario)
    try:
        loop.start()
        loop.advance(len(loop.times) - 1)
        mine = loop.recorded(0, len(loop.times) - 1)
    finally:
        loop.free()
    assert_bit_identical(mine, {k: v[:-1] for k, v in master.signals.items() if k in mine})


def test_bench_slave_gets_its_own_messages() -> None:
    first = Slave(FMUS["plant"], "first", logging_on=False)
    second = Slave(FMUS["plant"], "second", logging_on=False)
    try:
        with pytest.raises(FMUError) as err:
            first.do_step(0.0, 1e-3)  # not allowed in state instantiated
        assert "not allowed in state instantiated" in str(err.value)
        assert [m.message for m in first.messages] == ["fmi2DoStep is not allowed in state instantiated"]
        assert second.messages == []
    finally:
        first.free()
        second.free()


def test_set_state_replays_bit_identically(at_5s: AtFiveSeconds) -> None:
    assert at_5s.fmu_times == [5.0, 5.0]
    assert_bit_identical(at_5s.straight, at_5s.replayed)
    # the weights adapt over the second (so a restore without them would show)
    for name in WEIGHT_NORMS:
        w = at_5s.straight[name]
        assert w[0] > 0 and w[-1] != w[0] and np.all(np.isfinite(w)), name


def test_state_holds_the_weights(at_5s: AtFiveSeconds) -> None:
    data = at_5s.data["controller"]
    n_weights = 2 * 3 * 20412  # two arms, 3 joints, 3^6 + 3^9 RBF nodes
    assert len(data) > 8 * n_weights
    assert len(at_5s.data["plant"]) < 2000
    # the deferred weight updates not yet folded everywhere (3 coefficients each, at most one per
    # slice: 9 for the default grid)
    pending = pending_coefficients(data)
    assert pending % 3 == 0 and 0 < pending <= 3 * 9


def test_state_saved_mid_history_replays_bit_identically() -> None:
    """A controller state taken between two folds of the deferred weight updates (the first
    communication point after 5 s where updates are pending) restores and replays bit for bit."""
    loop = circle_loop()
    try:
        loop.start()
        k = K_SAVE
        loop.advance(k)
        states = loop.get_states()
        while pending_coefficients(loop.serialize(states)["controller"]) // 3 == 0:
            assert k < K_SAVE + 32, "no pending weight update within 32 steps"
            loop.free_states(states)
            k += 1
            loop.advance(k)
            states = loop.get_states()
        loop.advance(k + 200)
        straight = loop.recorded(k, k + 200)
        loop.set_states(states, k)
        loop.advance(k + 200)
        assert_bit_identical(straight, loop.recorded(k, k + 200))
        loop.free_states(states)
    finally:
        loop.free()


@pytest.mark.parametrize("target", ["instantiated", "initialized_otherwise"])
def test_serialized_state_continues_in_new_instances(at_5s: AtFiveSeconds, target: str) -> None:
    """fmi2DeSerializeFMUstate + fmi2SetFMUstate into new instances (of a new load of each library):
    straight after instantiation, or after an initialization with other parameters (u1, other x0),
    which the state overrides."""
    loop = circle_loop()
    try:
        if target == "initialized_otherwise":
            loop.sim.scenario = Scenario("other", x0=(0.6, 0.1, 0.1), mode="u1", controller_params={"K1[1]": 5.0})
            loop.start()
            loop.advance(3)
        states = loop.deserialize(at_5s.data)
        loop.set_states(states, K_SAVE)
        loop.free_states(states)
        assert [loop.fmu_time(kind) for kind in ("plant", "controller")] == [5.0, 5.0]
        loop.advance(K_END)
        assert_bit_identical(loop.recorded(K_SAVE, K_END), at_5s.straight)
    finally:
        loop.free()


# --- refused FMU state bytes ------------------------------------------------------------------


# (name, FMUs it applies to, bad bytes from the good ones, expected text in the error message)
CORRUPTIONS = [
    ("empty", ("plant", "controller"), lambda d, o: b"", 'does not start with "FMI2RS"'),
    ("truncated_to_10", ("plant", "controller"), lambda d, o: d[:10], "truncated"),
    ("truncated_half", ("plant", "controller"), lambda d, o: d[: len(d) // 2], "truncated or padded"),
    ("truncated_by_1", ("plant", "controller"), lambda d, o: d[:-1], "truncated or padded"),
    ("padded", ("plant", "controller"), lambda d, o: d + b"\0", "truncated or padded"),
    ("flip_magic", ("plant", "controller"), lambda d, o: flip(d, 0), 'does not start with "FMI2RS"'),
    ("flip_version", ("plant", "controller"), lambda d, o: flip(d, o["version"]), "format version 17"),
    ("flip_length", ("plant", "controller"), lambda d, o: flip(d, o["length"]), "truncated or padded"),
    ("flip_guid", ("plant", "controller"), lambda d, o: flip(d, 30), "checksum mismatch"),
    ("flip_time", ("plant", "controller"), lambda d, o: flip(d, o["time"] + 7), "checksum mismatch"),
    ("flip_value_buffer", ("plant", "controller"), lambda d, o: flip(d, o["values"] + 3), "checksum mismatch"),
    ("flip_plant_state", ("plant",), lambda d, o: flip(d, o["plant_state"] + 5), "checksum mismatch"),
    ("flip_weights_left", ("controller",), lambda d, o: flip(d, o["weights_left"] + 8 * 1000 + 6), "checksum mismatch"),
    ("flip_weights_right", ("controller",), lambda d, o: flip(d, o["scale_left"] - 10), "checksum mismatch"),
    ("flip_force_loop", ("controller",), lambda d, o: flip(d, o["force_loop"] + 10), "checksum mismatch"),
    ("flip_pending_updates", ("controller",), lambda d, o: flip(d, o["checksum"] - 2), "checksum mismatch"),
    ("flip_checksum", ("plant", "controller"), lambda d, o: flip(d, len(d) - 1), "checksum mismatch"),
    # consistent checksum: the inner checks of the layer and of the models
    ("version_2", ("plant", "controller"), lambda d, o: patch(d, o["version"], "<I", 2), "format version 2"),
    ("machine_state_3", ("plant", "controller"), lambda d, o: patch(d, o["machine_state"], "<I", 3),
     "machine state code 3"),
    ("stop_flag_2", ("plant", "controller"), lambda d, o: patch(d, o["stop_flag"], "<I", 2), "stop time flag"),
    ("nan_time", ("plant", "controller"), lambda d, o: patch(d, o["time"], "<d", float("nan")), "non-finite"),
    ("nan_value", ("plant", "controller"), lambda d, o: patch(d, o["values"] + 8, "<d", float("inf")), "non-finite"),
    ("model_version_1", ("controller",), lambda d, o: patch(d, o["model"], "<I", 1), "GannController state: version 1"),
    ("model_version_2", ("controller",), lambda d, o: patch(d, o["model"], "<I", 2), "GannController state: version 2"),
    ("model_version_3", ("controller",), lambda d, o: patch(d, o["model"], "<I", 3), "GannController state: version 3"),
    ("model_version_4", ("controller",), lambda d, o: patch(d, o["model"], "<I", 4), "GannController state: version 4"),
    ("model_version_5", ("controller",), lambda d, o: patch(d, o["model"], "<I", 5), "GannController state: version 5"),
    ("model_version_6", ("controller",), lambda d, o: patch(d, o["model"], "<I", 6), "GannController state: version 6"),
    ("model_version_7", ("controller",), lambda d, o: patch(d, o["model"], "<I", 7), "GannController state: version 7"),
    ("model_version_9", ("controller",), lambda d, o: patch(d, o["model"], "<I", 9), "GannController state: version 9"),
    ("joint_angle_estimate_without_encoder", ("controller",),
     lambda d, o: patch(d, o["joint_angles"], "<d", 0.25), "joint-angle estimate"),
    ("cursor_9", ("controller",), lambda d, o: patch(d, o["cursor_left"], "<I", 9), "next slice 9, expected < 9"),
    ("mask_0", ("controller",), lambda d, o: patch(d, o["masks_left"], "<d", 0.0), "slice mask 0x0"),
    ("mask_beyond_the_slices", ("controller",), lambda d, o: patch(d, o["masks_left"], "<d", 1024.0),
     "slice mask 0x400"),
    ("mask_fraction", ("controller",), lambda d, o: patch(d, o["masks_left"], "<d", 1.5), "slice mask 1.5"),
    ("negative_weight_scale", ("controller",), lambda d, o: patch(d, o["scale_left"], "<d", -1.0), "decay <= 0"),
    ("nan_weight_scale", ("controller",), lambda d, o: patch(d, o["scale_left"], "<d", float("nan")),
     "non-finite numbers"),
    ("negative_funnel_lag", ("controller",), lambda d, o: patch(d, o["funnel_lag"], "<d", -1.0), "funnel lag -1"),
    ("nan_pose_offset", ("controller",), lambda d, o: patch(d, o["pose_offset"] + 8, "<d", float("nan")),
     "non-finite numbers"),
    ("funnel_flag_7", ("controller",), lambda d, o: patch(d, o["funnel_flag"], "<I", 7), "funnel flag 7"),
    ("nan_weight", ("controller",), lambda d, o: patch(d, o["weights_right"] + 8 * 4321, "<d", float("nan")),
     "non-finite numbers"),
    ("invalid_parameter_in_values", ("controller",),
     lambda d, o: patch(d, o["values"] + 8 * value_index("controller", "rho_inf[1]"), "<d", 0.5), "rho_inf[1] = 0.5"),
    ("nan_force_integral", ("controller",), lambda d, o: patch(d, o["force_loop"] + 8, "<d", float("nan")),
     "non-finite numbers"),
    ("filter_state_without_filter", ("controller",), lambda d, o: patch(d, o["force_loop"] + 8 * 7, "<d", 0.5),
     "internal-force filter state"),
    # force.reference_rate[2] = 0 in the saved values: the reference offset's y component must then be 0
    ("reference_offset_without_walk", ("controller",),
     lambda d, o: patch(patch(d, o["values"] + 8 * value_index("controller", "force.reference_rate[2]"), "<d", 0.0),
                        o["force_loop"] + 8 * 11, "<d", 0.5),
     "internal-force reference offset component 2"),
    ("engagement_flag_half", ("controller",), lambda d, o: patch(d, o["force_loop"] + 8 * 13, "<d", 0.5),
     "engagement flag 0.5"),
    # at 5 s the loop has engaged and integrated: a state saying it has not is inconsistent
    ("integrator_before_engagement", ("controller",), lambda d, o: patch(d, o["force_loop"] + 8 * 13, "<d", 0.0),
     "before the loop has engaged"),
    ("nan_plant_state", ("plant",), lambda d, o: patch(d, o["plant_state"] + 16, "<d", float("nan")),
     "non-finite"),
    ("invalid_mass_in_values", ("plant",),
     lambda d, o: patch(d, o["values"] + 8 * value_index("plant", "object.mass"), "<d", -1.0), "`object.mass` = -1.0 is not a value it can be set to"),
]


def value_index(kind: str, name: str) -> int:
    """Value reference of a variable: its position in the saved value buffer (the models read their
    parameters from there when a state is restored)."""
    from bench.variables import read_variables

    return read_variables(kind, FMUS[kind]).by_name[name].vr


CORRUPTION_CASES = [pytest.param(kind, bad, text, id=f"{kind}-{name}")
                    for name, kinds, bad, text in CORRUPTIONS for kind in kinds]


@pytest.mark.parametrize(("kind", "bad", "text"), CORRUPTION_CASES)
def test_bad_state_bytes_are_refused_and_change_nothing(restored, at_5s: AtFiveSeconds, kind, bad, text) -> None:
    loop, states = restored
    loop.set_states(states, K_SAVE)
    good = at_5s.data[kind]
    data = bad(good, offsets(good, kind))
    assert data != good
    fmu = loop.slaves[kind]._fmu
    messages = loop.slaves[kind].messages
    reused = fmu.getFMUstate()  # a live state of 5 s that a refused call must leave as it is
    for slot in (None, reused):
        pointer = None if slot is None else slot.value
        mark = len(messages)
        with pytest.raises(FMICallException) as err:
            fmu.deSerializeFMUstate(data, slot)
        assert err.value.status == 3, err.value
        logged = [m for m in messages[mark:] if m.status == 3 and m.category == "logStatusError"]
        assert logged and "fmi2DeSerializeFMUstate" in logged[-1].message, messages[mark:]
        assert text in logged[-1].message, logged[-1].message
        if slot is not None:
            assert slot.value == pointer
    assert loop.fmu_time(kind) == 5.0
    fmu.setFMUstate(reused)  # what the slot holds is still the state of 5 s
    fmu.freeFMUstate(reused)
    loop.advance(K_SHORT)
    assert_bit_identical(loop.recorded(K_SAVE, K_SHORT), {n: s[: K_SHORT - K_SAVE] for n, s in at_5s.straight.items()})


def test_state_of_the_other_fmu_is_refused(restored) -> None:
    loop, states = restored
    loop.set_states(states, K_SAVE)
    for kind, other in (("plant", "controller"), ("controller", "plant")):
        slave = loop.slaves[kind]
        mark = len(slave.messages)
        with pytest.raises(FMICallException):
            slave._fmu.setFMUstate(states[other])
        assert "not made by this FMU" in slave.messages[-1].message, slave.messages[mark:]
        data = loop.serialize(states)[other]
        with pytest.raises(FMICallException):
            slave._fmu.deSerializeFMUstate(data)
        assert "GUID" in slave.messages[-1].message and loop.fmu_time(kind) == 5.0


# --- communication steps ---------------------------------------------------------------------


def test_variable_steps_stay_inside_the_funnel() -> None:
    """Steps alternating 0.5 / 1 / 2 ms over 6 s of the circle task (more than one lap)."""
    steps = np.tile([0.5e-3, 1e-3, 2e-3], 1715)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    loop = Loop(circle("gann", duration=times[-1]), times, steps)
    try:
        loop.start()
        loop.advance(len(steps))
        out = loop.recorded(0, len(steps))
        assert loop.fmu_time("plant") == loop.fmu_time("controller") == times[-1]
    finally:
        loop.free()
    assert not out["controller.outside_funnel"].any()
    for k in (1, 2, 3):
        e = out[f"controller.e[{k}]"]
        assert np.all(out[f"controller.bound_lower[{k}]"] < e) and np.all(e < out[f"controller.bound_upper[{k}]"])
    assert all(np.all(np.isfinite(out[n])) and out[n][-1] > 0 for n in WEIGHT_NORMS)


BAD_STEPS = [
    ("h_zero", lambda t: (t, 0.0), "communicationStepSize = 0.0 must be finite and > 0"),
    ("h_negative", lambda t: (t, -1e-3), "communicationStepSize = -0.001 must be finite and > 0"),
    ("h_nan", lambda t: (t, float("nan")), "communicationStepSize = NaN"),
    ("h_inf", lambda t: (t, float("inf")), "communicationStepSize = inf"),
    ("t_ahead", lambda t: (t + 1e-3, 1e-3), "currentCommunicationPoint = 5.001 differs from the FMU's time 5.0"),
    ("t_behind", lambda t: (t - 1e-3, 1e-3), "currentCommunicationPoint = 4.999 differs from the FMU's time 5.0"),
    ("t_nan", lambda t: (float("nan"), 1e-3), "currentCommunicationPoint = NaN differs"),
]


@pytest.mark.parametrize("kind", ["plant", "controller"])
@pytest.mark.parametrize(("bad", "text"), [pytest.param(b, t, id=n) for n, b, t in BAD_STEPS])
def test_do_step_refuses_bad_steps_and_stays_usable(restored, at_5s: AtFiveSeconds, kind, bad, text) -> None:
    loop, states = restored
    loop.set_states(states, K_SAVE)
    with pytest.raises(FMUError, match="fmi2DoStep returned Error") as err:
        loop.slaves[kind].do_step(*bad(5.0))
    assert text in str(err.value)
    loop.advance(K_SHORT)
    assert_bit_identical(loop.recorded(K_SAVE, K_SHORT), {n: s[: K_SHORT - K_SAVE] for n, s in at_5s.straight.items()})
