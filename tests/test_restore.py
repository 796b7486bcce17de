"""Everything an FMU accepts it can run; what it cannot run it refuses at the door, with a
message (docs/reliability.md, "State format rules" and "Declared ranges").

* restored output values are rewritten from the state (plant) or checked against it and against their
  declared ranges (controller), never handed back as saved;
* restored states that cannot step (a funnel lag or start time of 1e308, a plant joint angle of 1e308)
  are refused at fmi2DeSerializeFMUstate;
* fmi2SetupExperiment refuses start times whose time resolution cannot represent a step;
* every declared range runs in closed loop at both of its ends (the other parameters at their
  defaults), or is refused at the door for a documented reason with a message.

The FMU states come from a closed loop on the real libraries (tests/fmi2_ctypes.py); a field is
changed with the checksum recomputed (tests/fmu_state_layout.py), so only the model's checks stand
between the change and the restored instance.
"""

from __future__ import annotations

import ctypes as C

import pytest
from fmi2_ctypes import ERROR, FMUS, OK, ClosedLoop, Instance, Library, load
from fmu_state_layout import offsets, patch

STEPS = 20


@pytest.fixture(scope="module")
def libs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Library]:
    directory = tmp_path_factory.mktemp("fmus")
    return {kind: load(kind, directory) for kind in FMUS}


@pytest.fixture(scope="module")
def states(libs: dict[str, Library]) -> dict[str, bytes]:
    """The serialized states of both FMUs after STEPS steps of the circle."""
    plant, controller = Instance(libs["plant"], "plant"), Instance(libs["controller"], "controller")
    try:
        loop = ClosedLoop(plant, controller, STEPS + 10)
        loop.start()
        for _ in range(STEPS):
            loop.step()
        out = {}
        for kind, inst in (("plant", plant), ("controller", controller)):
            out[kind] = inst.serialize(state := inst.get_state())
            inst.free_state(state)
        return out
    finally:
        plant.free()
        controller.free()


def restored(lib: Library, data: bytes) -> tuple[Instance, int, str]:
    """A fresh instance, `data` deserialized and set into it if accepted; the status and the last
    message."""
    inst = Instance(lib, "restored")
    state = C.c_void_p()
    status = inst("fmi2DeSerializeFMUstate", data, len(data), C.byref(state))
    if status == OK:
        inst.ok("fmi2SetFMUstate", state)
        inst.free_state(state)
    return inst, status, inst.messages[-1].text if inst.messages else ""


def with_value(lib: Library, data: bytes, kind: str, name: str, x: float) -> bytes:
    """`data` with the saved value of variable `name` set to `x`."""
    return patch(data, offsets(data, kind)["values"] + 8 * lib.vr(name), "<d", x)


def test_the_unchanged_states_restore_and_step(libs: dict[str, Library], states: dict[str, bytes]) -> None:
    for kind, data in states.items():
        inst, status, text = restored(libs[kind], data)
        try:
            assert status == OK, text
            inst.ok("fmi2DoStep", STEPS * 1e-3, 1e-3, 1)
        finally:
            inst.free()


CONTROLLER_OUTPUTS = [
    ("xi[1]", -1.0, "outside its declared range [0, inf]"),
    ("left.switch_weight", 1e308, "outside its declared range [0, 1]"),
    ("left.tau[1]", 1e308, "beyond tau_max[1]"),
    ("xi[2]", 0.5, "is not e / bound"),
    ("bound_upper[1]", -0.1, "do not enclose 0"),
    ("funnel.relaxation[1]", -1.0, "outside its declared range [0, inf]"),
    ("force.correction[1]", 21.0, "(force.limit; 0 with the loop off)"),
]


@pytest.mark.parametrize(("name", "x", "message"), CONTROLLER_OUTPUTS, ids=[n for n, _, _ in CONTROLLER_OUTPUTS])
def test_restored_controller_outputs_are_checked(libs: dict[str, Library], states: dict[str, bytes],
                                                 name: str, x: float, message: str) -> None:
    """The controller's outputs were computed from the inputs at the last step, so they cannot be
    recomputed from the state: a saved output out of its declared range or inconsistent with the
    state and the other outputs is refused, naming it."""
    lib = libs["controller"]
    inst, status, text = restored(lib, with_value(lib, states["controller"], "controller", name, x))
    try:
        assert status == ERROR, f"{name} = {x} restored: {inst.messages}"
        assert message in text and ("`" + name + "`" in text or "bounds" in text), text
    finally:
        inst.free()


def test_restored_plant_outputs_are_rewritten_from_its_state(libs: dict[str, Library], states: dict[str, bytes]) -> None:
    """Every plant output is a function of its state: a changed saved output is rewritten."""
    lib = libs["plant"]
    names = ["left.q[1]", "object.x", "energy", "left.f[1]"]
    inst, status, text = restored(lib, states["plant"])
    try:
        assert status == OK, text
        truth = inst.get_reals(names)
    finally:
        inst.free()
    for name, value in zip(names, truth):
        inst, status, text = restored(lib, with_value(lib, states["plant"], "plant", name, 1e308))
        try:
            assert status == OK, text
            assert inst.get_reals([name])[0] == value, f"{name} read back as saved, not from the state"
        finally:
            inst.free()


def test_restored_states_that_cannot_step_are_refused(libs: dict[str, Library], states: dict[str, bytes]) -> None:
    """The issue's examples: each was restored with fmi2OK and every later step failed."""
    c, p = states["controller"], states["plant"]
    oc, op = offsets(c, "controller"), offsets(p, "plant")
    cases = [
        ("controller", patch(c, oc["funnel_lag"], "<d", 1e308), "funnel lag"),
        ("controller", patch(c, oc["funnel_lag"], "<d", 1.0), "funnel lag"),
        ("controller", patch(c, oc["model_start"], "<d", 1e308), "controller start time"),
        ("controller", patch(c, oc["steps"], "<Q", 0), "a step count is 0 exactly at the start time"),
        ("controller", patch(c, oc["pose_offset"], "<d", 1e308), "measured-pose offset"),
        ("controller", patch(c, oc["start"], "<d", 1e308), "start time = 1e308 is too far from 0"),
        ("controller", patch(c, oc["time"], "<d", -1.0), "before the start time"),
        ("plant", patch(p, op["plant_state"], "<d", 1e308), "angle 1e308 rad is beyond"),
        ("plant", patch(p, op["plant_state"] + 8 * 3, "<d", 1e5), "velocity 1e5 rad/s is beyond"),
        ("plant", patch(p, op["time"], "<d", 1e300), "is too far from 0"),
    ]
    for kind, data, message in cases:
        inst, status, text = restored(libs[kind], data)
        try:
            assert status == ERROR, f"{kind} state with {message!r} restored"
            assert message in text, text
        finally:
            inst.free()


@pytest.mark.parametrize("kind", FMUS)
def test_setup_refuses_start_times_whose_resolution_cannot_represent_a_step(libs: dict[str, Library], kind: str) -> None:
    inst = Instance(libs[kind], "setup")
    try:
        for start in (-1e308, 1e308, 2e6, -2e6):
            status = inst("fmi2SetupExperiment", 0, 0.0, start, 0, 0.0)
            assert status == ERROR, f"startTime = {start} accepted"
            assert "is too far from 0" in inst.messages[-1].text and "startTime" in inst.messages[-1].text
        inst.setup(-1e5)  # the resolution there, 1e-4 s, is shorter than the default step
        inst.ok("fmi2EnterInitializationMode")
        inst.ok("fmi2ExitInitializationMode")
        if kind == "plant":
            inst.step(1e-3)
    finally:
        inst.free()


# --- every declared range runs at its ends -----------------------------------------------------

CORNER_STEPS = 300
DOCUMENTED_REFUSALS = (
    "is invalid: it must be",  # a relation between parameters (rho_inf < rho0, q_min < q_max, d1 < d2)
    "is not reachable by the",  # the plant's start pose out of reach of its arms
    "is not strictly inside the funnel",  # the controller's kinematics disagree with the plant's (Theorem 1)
    "too long for the explicit Euler step",  # h Theta gamma < 1 at the step
)


def corners(lib: Library) -> list[tuple[str, float]]:
    return [(n, float(x)) for n in lib.vars.names("parameter", "Real") if all(v is not None for v in lib.limits[n])
            for x in lib.limits[n]]


@pytest.mark.parametrize("kind", FMUS)
def test_every_declared_range_runs_at_both_ends(libs: dict[str, Library], kind: str) -> None:
    """Each Real parameter at its declared min and max, the others at their defaults: the circle runs
    CORNER_STEPS steps with every status fmi2OK or fmi2Warning, or the FMUs refuse it for one of the
    documented reasons (a relation, reach, the funnel at t = 0, the adaptation's step), with that
    message. Without the relations and ranges, `object.mass` = 1e-3, `object.inertia` = 1e-7,
    `grasp.d_lin` = 1e4, `grasp.d_rot` = 100 and `h_internal` = 1e-2 at a step of that length make the
    plant state non-finite."""
    failed = []
    for name, x in corners(libs[kind]):
        plant, controller = Instance(libs["plant"], "plant"), Instance(libs["controller"], "controller")
        try:
            h = max(1e-3, x) if name == "h_internal" else 1e-3
            loop = ClosedLoop(plant, controller, CORNER_STEPS, h=h, parameters={kind: {name: x}})
            loop.start()
            for _ in range(CORNER_STEPS):
                loop.step()
        except AssertionError:
            errors = [m.text for m in plant.messages + controller.messages if m.status >= ERROR]
            if not errors or not any(r in errors[-1] for r in DOCUMENTED_REFUSALS):
                failed.append(f"{name} = {x!r}: {errors[-1] if errors else 'no message'}")
        finally:
            plant.free()
            controller.free()
    assert not failed, "\n".join(failed)

