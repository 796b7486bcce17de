"""The co-simulation master on pure-Python fakes (fast), plus name coupling on the real FMUs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fakes import ARM, REF, TAU, FakeController, FakePlant, closed_loop

from bench.coupling import REFERENCE, check_shared_parameters, couple
from bench.master import cosimulate, run
from bench.paths import FMU_DIR
from bench.recording import Result
from bench.scenarios import Scenario, circle
from bench.variables import UnknownVariable, Variable, Variables, read_variables


def fake_run(duration: float = 0.05, step: float = 1e-3) -> tuple[Result, FakePlant, FakeController]:
    plant, controller = FakePlant(), FakeController()
    result = cosimulate(plant, controller, Scenario("fake", duration=duration, step=step))
    return result, plant, controller


def test_coupling_resolves_every_input_of_the_fakes():
    c = couple(FakePlant().vars, FakeController().vars)
    assert sorted(c.controller_from_plant) == sorted(ARM)
    assert sorted(c.controller_from_reference) == sorted(REF) == sorted(REFERENCE)
    assert sorted(c.plant_from_controller) == sorted(TAU)


def test_input_without_source_is_a_clear_error():
    plant, controller = FakePlant(), FakeController()
    controller.vars.by_name["left.qdd[1]"] = Variable("left.qdd[1]", 999, "Real", "input")
    with pytest.raises(UnknownVariable, match=r"controller input 'left.qdd\[1\]' has no source"):
        couple(plant.vars, controller.vars)


def test_unknown_name_names_it_and_suggests_neighbours():
    with pytest.raises(UnknownVariable) as info:
        FakePlant().set_parameters({"object.x_0": 0.5})
    assert "plant: no variable named 'object.x_0'" in str(info.value)
    assert "object.x0" in str(info.value)


def test_wrong_causality_is_an_error():
    with pytest.raises(UnknownVariable, match="is a output, expected input or parameter"):
        FakePlant().set_parameters({"object.x": 0.5})


def test_recorded_arrays_have_one_row_per_communication_point():
    result, plant, controller = fake_run(duration=0.05, step=1e-3)
    n = 51
    assert result.time.shape == (n,) and result.time[0] == 0.0 and result.time[-1] == pytest.approx(0.05)
    expected = {f"plant.{v}" for t in plant.outputs.values() for v in t}
    expected |= {f"controller.{v}" for t in controller.outputs.values() for v in t}
    expected |= {f"reference.{v}" for v in REFERENCE}
    assert set(result.signals) == expected
    assert all(s.shape == (n,) for s in result.signals.values())
    assert result.signals["controller.outside_funnel"].dtype == bool


def test_gauss_seidel_order_and_initialization():
    """The controller samples the plant at t_k; the plant integrates the torque of that sample."""
    result, plant, controller = fake_run(duration=0.2, step=1e-3)
    np.testing.assert_allclose(result["plant.clock"], result.time, atol=1e-12)
    np.testing.assert_allclose(result["controller.sample_time"], result.time, atol=1e-12)
    xd = result.stack("reference.xd[{}]")
    np.testing.assert_allclose(result.stack("plant.left.q[{}]"), closed_loop(result.time, xd), rtol=1e-12)
    assert plant.calls == ["setup", "enter", "exit", "terminate"]
    assert controller.calls == ["setup", "enter", "exit", "terminate"]
    assert controller.stop_time == pytest.approx(0.2 + 1e-3) and plant.stop_time == pytest.approx(0.2)


@pytest.mark.parametrize("record_every", [1, 5])
def test_jacobi_order_delays_the_torque_by_one_step(record_every: int):
    """Jacobi: the plant integrates the torque the controller sampled one communication point
    earlier; recording every 5th point keeps exactly those rows of the full run."""
    scenario = Scenario("fake", duration=0.2, step=1e-3, coupling="jacobi")
    result = cosimulate(FakePlant(), FakeController(), scenario, record_every=record_every)
    time = np.arange(201) * 1e-3
    xd = np.column_stack(scenario.task.reference(time))[:, :3]
    expected = closed_loop(time, xd, jacobi=True)[::record_every]
    np.testing.assert_allclose(result.stack("plant.left.q[{}]"), expected, rtol=1e-12)
    assert not np.allclose(expected, closed_loop(time, xd)[::record_every], rtol=1e-6)  # the delay shows


def test_reference_is_the_circle_with_consistent_derivatives():
    result, _, _ = fake_run(duration=1.0, step=1e-3)
    xd, xd_dot, xd_ddot = (result.stack(f"reference.{b}[{{}}]") for b in ("xd", "xd_dot", "xd_ddot"))
    np.testing.assert_allclose(xd[0], [0.65, 0.12, 0.0])
    np.testing.assert_allclose(np.gradient(xd, result.time, axis=0)[1:-1], xd_dot[1:-1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(xd_dot, result.time, axis=0)[1:-1], xd_ddot[1:-1], atol=1e-5)


def test_scenario_parameters_reach_the_fmus():
    plant, controller = FakePlant(), FakeController()
    s = Scenario("fake", x0=(0.5, 0.1, 0.0), mode="u2", duration=0.01, controller_params={"kp": 10.0})
    result = cosimulate(plant, controller, s)
    assert plant.v["object.x0"] == 0.5 and controller.v["mode"] == 2 and controller.v["kp"] == 10.0
    assert result.parameters["controller.kp"] == 10.0 and result.parameters["plant.object.y0"] == 0.1


def test_step_must_divide_duration():
    with pytest.raises(ValueError, match="whole number"):
        cosimulate(FakePlant(), FakeController(), Scenario("fake", duration=0.0105, step=1e-3))


def test_result_round_trips_through_npz(tmp_path):
    result, _, _ = fake_run()
    result.save(tmp_path / "r.npz")
    back = Result.load(tmp_path / "r.npz")
    assert back.scenario == result.scenario and back.parameters == result.parameters
    assert back.signals.keys() == result.signals.keys()
    for k, v in result.signals.items():
        np.testing.assert_array_equal(back.signals[k], v)
        assert back.signals[k].dtype == v.dtype


def test_variables_list_outputs_in_value_reference_order():
    table = Variables("x", [Variable("b", 2, "Real", "output"), Variable("a", 1, "Real", "output")])
    assert table.names("output") == ["a", "b"]


@pytest.mark.skipif(not (FMU_DIR / "GannController.fmu").exists(), reason="FMUs not built (./run build)")
def test_coupling_resolves_every_input_of_the_real_fmus():
    plant = read_variables("plant", FMU_DIR / "BimanualPlant.fmu")
    controller = read_variables("controller", FMU_DIR / "GannController.fmu")
    c = couple(plant, controller)
    # q, qd of both arms, the measured object pose object.x, object.y, object.theta, and the grasp
    # wrenches left.f, right.f of the internal-force loop
    assert len(c.controller_from_plant) == 12 + 3 + 6 and len(c.controller_from_reference) == 9
    assert {"object.x", "object.y", "object.theta", "left.f[2]", "right.f[3]"} <= set(c.controller_from_plant)
    assert len(c.plant_from_controller) == 6


needs_fmus = pytest.mark.skipif(not (FMU_DIR / "GannController.fmu").exists(), reason="FMUs not built (./run build)")


@needs_fmus
def test_real_run_records_every_output_at_every_point():
    from bench.master import run

    r = run(Scenario("short", duration=0.01))
    plant = read_variables("plant", FMU_DIR / "BimanualPlant.fmu")
    controller = read_variables("controller", FMU_DIR / "GannController.fmu")
    expected = {f"plant.{n}" for n in plant.names("output")} | {f"controller.{n}" for n in controller.names("output")}
    assert set(r.signals) == expected | {f"reference.{n}" for n in REFERENCE}
    assert r.time.shape == (11,) and all(x.shape == (11,) for x in r.signals.values())


@needs_fmus
def test_unknown_parameter_of_a_real_fmu_is_a_clear_error():
    from bench.master import run

    with pytest.raises(UnknownVariable, match=r"controller: no variable named 'K1\[4\]'; did you mean .*K1\[1\]"):
        run(Scenario("bad", duration=0.01, controller_params={"K1[4]": 1.0}))


@needs_fmus
def test_fmu_errors_carry_the_logged_message():
    from bench.master import run
    from bench.slave import FMUError

    with pytest.raises(FMUError, match="not strictly inside the funnel"):
        run(Scenario("outside", x0=(0.3, 0.2, 0.2), duration=0.01))


@needs_fmus
def test_each_instance_gets_its_own_log_messages():
    """Each slave owns its logger callback: a message reaches the instance that logged it only,
    also when another instance has the same name."""
    from bench.fmi2_binding import Slave
    from bench.slave import FMUError

    plant = Slave(FMU_DIR / "BimanualPlant.fmu", "plant")
    controller = Slave(FMU_DIR / "GannController.fmu", "controller")
    twin = Slave(FMU_DIR / "BimanualPlant.fmu", "plant")
    try:
        with pytest.raises(FMUError, match=r"plant: fmi2DoStep returned Error:\n  \[Error\] .*not allowed"):
            plant.do_step(0.0, 1e-3)
        assert any("not allowed" in m.message for m in plant.messages)
        assert not any("not allowed" in m.message for m in controller.messages + twin.messages)
    finally:
        plant.free()
        controller.free()
        twin.free()


@needs_fmus
def test_runs_on_two_threads_equal_serial_runs():
    """Two `run` calls at once on two threads (each with its own instances and log routing) give
    the same results, bit for bit, as the same runs one after the other."""
    from concurrent.futures import ThreadPoolExecutor

    from bench.master import run

    scenarios = [Scenario("a", duration=0.5), Scenario("b", duration=0.5, plant_params={"object.mass": 0.3})]
    serial = [run(s) for s in scenarios]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(run, scenarios))
    for one, other in zip(serial, threaded):
        assert one.signals.keys() == other.signals.keys()
        for name in one.signals:
            assert np.array_equal(one[name], other[name]), name
    assert not np.array_equal(serial[0]["plant.object.x"], serial[1]["plant.object.x"])


@needs_fmus
def test_reset_gives_an_identical_rerun():
    """fmi2Reset on both instances, then the same scenario again: the same result bit for bit,
    and the instance's log and counters start from zero."""
    from bench.fmi2_binding import Slave
    from bench.master import cosimulate

    plant = Slave(FMU_DIR / "BimanualPlant.fmu", "plant")
    controller = Slave(FMU_DIR / "GannController.fmu", "controller")
    try:
        scenario = Scenario("reset", duration=0.5)
        first = cosimulate(plant, controller, scenario)
        plant.reset()
        controller.reset()
        assert plant.call_time == 0.0 and not plant.messages
        second = cosimulate(plant, controller, scenario)
        for name in first.signals:
            assert np.array_equal(first[name], second[name]), name
    finally:
        plant.free()
        controller.free()


def test_shared_parameters_must_agree() -> None:
    """tau_max[k] exists in both FMUs: a run that sets it in one only is refused before it starts."""
    check_shared_parameters({"plant.tau_max[1]": 50.0, "controller.tau_max[1]": 50.0, "plant.object.mass": 0.1})
    with pytest.raises(ValueError, match=r"tau_max\[3\] = 15 in the plant, 10 in the controller"):
        check_shared_parameters({"plant.tau_max[3]": 15.0, "controller.tau_max[3]": 10.0})
    scenario = replace(circle("gann", duration=0.01), controller_params={"tau_max[2]": 40.0})
    with pytest.raises(ValueError, match=r"tau_max\[2\] = 50 in the plant, 40 in the controller"):
        run(scenario)
