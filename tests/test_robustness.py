"""The funnel guarantee beyond the bench's one setting (docs/robustness.md), on the real FMUs.

Every verdict is the TRUE object pose from the plant against the funnel (9). Each test also runs
the same case without the feature it is about (the paper's law, `profile` = 1, or the kinematic
pose), and checks that the result then differs: the test would fail if the feature were removed.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bench import analysis as a
from bench.master import run
from bench.recording import Result
from bench.robustness import VARIANTS, Case, plant_overrides, torque_smoothness
from bench.scenarios import Circle, Scenario, circle
from bench.sensor import PoseSensor

PAPER_LAW = {"gann": (0.531, 0.482, 0.574), "u1": (0.618, 0.541, 0.640), "u2": (0.785, 1.345, 0.527)}
"""max |e|/bound (x, y, theta) of the paper's law (`profile` = 1) on the 20 s circle at 1 ms (README)."""


@pytest.fixture(scope="module")
def default_circle() -> Result:
    """The 20 s gann circle at 1 ms with the controller's default (profile 0)."""
    return run(circle("gann"))


def true_ratio(r: Result) -> np.ndarray:
    return a.funnel_ratio(a.true_error(r), *a.funnel(r)).max(axis=0)


def run_case(profile: int, step: float, coupling: str, plant: str = "nominal", pose_source: int = 0,
             controller: dict[str, float] | None = None) -> Result:
    """One case of the robustness table, with further `controller` parameters."""
    scenario = Case(profile, step, coupling, plant, plant_overrides(**VARIANTS[plant]), pose_source=pose_source).scenario()
    return run(replace(scenario, controller_params={**scenario.controller_params, **(controller or {})}))


@pytest.mark.parametrize(("step", "coupling"), [(2e-3, "gauss-seidel"), (1e-3, "jacobi")], ids=["2ms-gs", "1ms-jacobi"])
def test_sampled_law_holds_the_true_pose_funnel_where_the_paper_law_does_not(circle_runs, step: float, coupling: str):
    held = true_ratio(run_case(0, step, coupling))
    assert np.all(held < 1.0), f"profile 0, {step * 1e3:g} ms {coupling}: max |e|/bound {held}"
    paper = true_ratio(run_case(1, step, coupling))
    assert paper.max() >= 1.0, f"profile 1 holds here too ({paper}): the test does not exercise profile 0"


def test_paper_profile_reproduces_the_numbers_of_the_paper_law(circle_runs: dict[str, Result], default_circle: Result):
    """circle_runs run `profile` = 1 (tests/conftest.py)."""
    for mode, expected in PAPER_LAW.items():
        got = tuple(round(float(x), 3) for x in true_ratio(circle_runs[mode]))
        assert got == expected, f"{mode}: {got} != {expected}"
    default = tuple(round(float(x), 3) for x in true_ratio(default_circle))
    assert default != PAPER_LAW["gann"], "the default profile gives the paper law's numbers: profile has no effect"


ROUGHNESS = 2000.0
"""Torque roughness target on the nominal plant, N.m/s^2 (docs/robustness.md §1)."""


def test_torques_are_smooth_after_the_start(circle_runs: dict[str, Result], default_circle: Result):
    """After 2 s at 1 ms: saturated < 1 % of the time, torque roughness <= ROUGHNESS; the paper's law
    chatters in its M < 1 dips and exceeds it."""
    saturated, rough = torque_smoothness(default_circle)
    assert saturated < 0.01 and rough <= ROUGHNESS, f"saturated {saturated:.2%}, roughness {rough:.0f} N.m/s^2"
    assert torque_smoothness(circle_runs["gann"])[1] > ROUGHNESS


def assert_reports_the_true_error(r: Result, atol: float | np.ndarray, after: float = 0.0) -> None:
    """The controller's e is the plant's true error (the heading compared as an angle) to `atol` per
    axis from `after` s on, and outside_funnel is what the true error says against the reported bounds."""
    late = r.time >= after
    diff = (r.stack("controller.e[{}]") - a.true_error(r))[late]
    diff[:, 2] = np.angle(np.exp(1j * diff[:, 2]))
    assert np.all(np.abs(diff).max(axis=0) <= atol), np.abs(diff).max(axis=0)
    if np.all(np.asarray(atol) <= 1e-12):
        outside = a.funnel_ratio(a.true_error(r), *a.controller_bounds(r)).max(axis=1) >= 1.0
        np.testing.assert_array_equal(r["controller.outside_funnel"][late], outside[late])


@pytest.mark.parametrize("coupling, step", [("gauss-seidel", 5e-4), ("gauss-seidel", 1e-3), ("gauss-seidel", 2e-3),
                                            ("jacobi", 1e-3)])
def test_measured_pose_closes_the_loop(coupling: str, step: float):
    """pose.source = 1, defaults otherwise (docs/model.md §8): the nominal 20 s circle holds the true-pose
    funnel, and the controller's e, xi and outside_funnel are the true ones. The paper's law on the same
    measured pose (profile 1, e of (8) from x_m alone) diverges."""
    measured = run_case(0, step, coupling, pose_source=1)
    assert np.all(true_ratio(measured) < 1.0), true_ratio(measured)
    assert not measured["controller.outside_funnel"].any()
    assert_reports_the_true_error(measured, 1e-12)
    if (coupling, step) == ("gauss-seidel", 1e-3):
        assert true_ratio(run_case(1, step, coupling, pose_source=1)).max() >= 1.0


def test_measured_pose_holds_the_funnel_under_friction_and_a_soft_grasp():
    """Coulomb x3, grasp x0.5: with pose.source = 1 the true-pose funnel holds and the controller's e is
    the true error."""
    measured = run_case(0, 1e-3, "gauss-seidel", "Coulomb x3, grasp x0.5", pose_source=1)
    assert np.all(true_ratio(measured) < 1.0), true_ratio(measured)
    assert_reports_the_true_error(measured, 1e-12)


MOCAP = PoseSensor(sigma=(5e-4, 5e-4, 1e-3), delay=2, period=0.01, seed=24)
"""A 100 Hz motion capture (bench.sensor): white noise 0.5 mm / 0.5 mm / 1 mrad, 2 steps of latency,
sample-and-hold 10 ms (at a 1 ms step)."""


def test_measured_pose_survives_noise_latency_and_a_low_rate():
    """MOCAP: the nominal circle holds the funnel, and e is the true error to the noise, the latency and
    the hold once the start transient is over (t >= 1 s: |v| <= 0.16 m/s, 0.05 rad/s over 12 ms, plus
    5 sigma); the sensor is deterministic."""
    noisy = run(replace(Case(0, 1e-3, "gauss-seidel", "nominal", {}, pose_source=1).scenario(), pose_sensor=MOCAP))
    assert np.all(true_ratio(noisy) < 1.0), true_ratio(noisy)
    assert_reports_the_true_error(noisy, np.array([0.16 * 0.012 + 2.5e-3, 0.16 * 0.012 + 2.5e-3, 0.05 * 0.012 + 5e-3]), after=1.0)
    again = run(replace(Case(0, 1e-3, "gauss-seidel", "nominal", {}, pose_source=1, duration=0.1).scenario(),
                        pose_sensor=MOCAP))
    np.testing.assert_array_equal(again.stack("controller.e[{}]"), noisy.stack("controller.e[{}]")[: len(again.time)])


def test_measured_pose_torques_stay_smooth_under_noise_latency_and_a_low_rate():
    """MOCAP: the torque roughness stays within 2x the exact measurement's (the two-stage low-pass of
    (8M) turns each new sample into a step of d'' only; one stage made it a step of d', 2.9x)."""
    exact = run_case(0, 1e-3, "gauss-seidel", pose_source=1)
    noisy = run(replace(Case(0, 1e-3, "gauss-seidel", "nominal", {}, pose_source=1).scenario(), pose_sensor=MOCAP))
    rough, rough_exact = a.torque_roughness(noisy), a.torque_roughness(exact)
    assert rough <= 2.0 * rough_exact, (rough, rough_exact)


def test_force_loop_holds_the_funnel_under_friction_and_a_soft_grasp():
    """Coulomb x3, grasp x0.5: with the feed-forward squeeze alone (force.feedback off) the true heading
    leaves the funnel (the twist in the grasp, docs/robustness.md); the defaults, with the grasp wrenches
    connected and the internal-force loop on (docs/internal_force.md), hold it on every axis."""
    without = true_ratio(run_case(0, 1e-3, "gauss-seidel", "Coulomb x3, grasp x0.5", controller={"force.feedback": 0}))
    assert without.max() >= 1.0, f"the funnel holds without the loop ({without}): the test does not exercise it"
    held = true_ratio(run_case(0, 1e-3, "gauss-seidel", "Coulomb x3, grasp x0.5"))
    assert np.all(held < 1.0), f"force loop on: max |e|/bound {held}"


def test_saturation_flag_rises_on_an_edge_start_and_the_error_stays_in_the_relaxed_funnel():
    """x(0) at 0.9 rho0 below x_d(0): the torques saturate at once; profile 0 stops the funnel clock
    (funnel.relaxing) and reports the widening, and the true error stays inside the bounds it reports."""
    edge = (Circle().centre[0] - 0.9 * 0.2, 0.2, 0.2)  # x_d(0) starts at the centre in x
    r = run(Scenario(name="edge", x0=edge, duration=2.0))
    assert r["controller.funnel.relaxing"][:50].any(), "no relaxation while the start saturates"
    saturated = r["controller.left.saturated"] | r["controller.right.saturated"]
    np.testing.assert_array_equal(r["controller.funnel.relaxing"], saturated)
    ratio = a.funnel_ratio(a.true_error(r), *a.controller_bounds(r)).max(axis=0)
    assert np.all(ratio < 1.0), f"true error against the reported (relaxed) funnel {ratio}"
    relaxation = r.stack("controller.funnel.relaxation[{}]")
    _, upper = a.funnel(r)
    np.testing.assert_allclose(r.stack("controller.bound_upper[{}]"), upper + relaxation, rtol=0, atol=1e-12)
    paper = run(Scenario(name="edge", x0=edge, duration=2.0, controller_params={"profile": 1}))
    assert paper["controller.left.saturated"].any() and not paper["controller.funnel.relaxing"].any()


def test_step_beyond_the_validated_step_warns_once():
    r = run(Scenario(name="long_step", step=10e-3, duration=0.1))
    assert r.warnings["controller"] == 1
    short = run(Scenario(name="short_step", step=5e-3, duration=0.1))
    assert short.warnings["controller"] == 0


def test_the_joint_angle_estimate_keeps_the_torques_smooth_with_14_bit_encoders():
    """The plant reads its joint angles with Baxter's 14-bit encoders and the controller is told so
    (`encoder.quantize`, the same parameter in both FMUs; docs/model.md §7.7): the nominal 20 s circle at
    1 ms holds the true-pose funnel and its torques stay within the roughness target. The same angles
    used as read are 2e6 N.m/s^2 (fmu/gann/tests/recommended.rs); the bench refuses to tell only the plant."""
    quantized = {"encoder.quantize": 1, "encoder.bits": 14}
    scenario = replace(circle("gann"), plant_params=quantized, controller_params=quantized)
    estimated = run(scenario)
    assert np.all(true_ratio(estimated) < 1.0), true_ratio(estimated)
    assert a.torque_roughness(estimated) <= ROUGHNESS, a.torque_roughness(estimated)
    with pytest.raises(ValueError, match="encoder.quantize = 1 in the plant, 0 in the controller"):
        run(replace(scenario, controller_params={}))
