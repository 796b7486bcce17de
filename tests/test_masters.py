"""Third-party masters run the FMUs as the bench does (bench/masters.py, docs/tools.md).

Tolerances, and why:

* STANDALONE = 1e-9 (outputs in their units): one FMU driven by fmpy's simulate_fmu or fmi-sim with
  the inputs the bench fed it. Same binary, same input values at the same communication points;
  the masters interpolate their input tables linearly, which at the sample times reproduces the
  samples up to one rounding (1e-16 relative), and the plant integrates that open loop.
* FMI_VERSIONS = 1e-12 (m, rad): the bench on the FMI 3.0 FMUs against the FMI 2.0 ones; the same
  model code behind both layers, so the trajectories agree to round-off.
* LIBCOSIM = 1e-12 (m, rad): libcosim from the SSP against `jacobi_run`, the same Jacobi coupling
  in the bench's loop with libcosim's communication points (integer nanoseconds / 1e9; with t = k h
  instead the Jacobi loop, which chatters at 1 ms, drifts by up to 1e-2 rad in 20 s: sensitivity to
  round-off, not a different coupling).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bench import analysis, masters, ssp
from bench.master import fmu_folder, run
from bench.models import MODELS
from bench.paths import FMU_DIR, ROOT
from bench.scenarios import circle

STANDALONE = 1e-9
FMI_VERSIONS = 1e-12
LIBCOSIM = 1e-12
DURATION = 20.0
SCENARIO = circle("gann", DURATION, profile=1)  # the session's bench run (conftest.circle_runs): the paper's law
ERROR_STATUS = 2
"""fmpy log status from which a message is a failure (Discard and above)."""


def _require(fmi: int, model: str):
    path = fmu_folder(fmi) / f"{model}.fmu"
    if not (FMU_DIR / "GannController.fmu").is_file():
        pytest.skip("FMUs not built: run `./run build` first")
    assert path.is_file(), f"{path} is missing: `./run build` writes it"
    return path


class BenchRuns(dict):
    """The gann circle task in the bench, by FMI version, run on first use (FMI 2.0: the session's run)."""

    def __init__(self, circle_runs):
        super().__init__()
        self.circle_runs = circle_runs

    def __missing__(self, fmi: int):
        _require(fmi, "GannController")
        self[fmi] = self.circle_runs["gann"] if fmi == 2 else run(SCENARIO, fmi=fmi)
        return self[fmi]


@pytest.fixture(scope="module")
def bench_runs(circle_runs):
    return BenchRuns(circle_runs)


@pytest.fixture(scope="module")
def ssp_file(tmp_path_factory):
    for model in MODELS:
        _require(2, model)
    return ssp.build(out=tmp_path_factory.mktemp("ssp") / "GannCircle.ssp", scenario=SCENARIO)


def test_fmi3_bench_run_equals_fmi2(bench_runs):
    a, b = bench_runs[2], bench_runs[3]
    assert np.array_equal(a.time, b.time)
    d = masters.pose_difference(masters.bench_pose(b), masters.bench_pose(a))
    assert max(d.values()) <= FMI_VERSIONS, d
    taus = [n for n in a.signals if n.startswith("controller.") and ".tau[" in n]
    assert taus and max(np.abs(a[n] - b[n]).max() for n in taus) <= 1e3 * FMI_VERSIONS  # N.m


@pytest.mark.parametrize("fmi", (2, 3))
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_simulate_fmu_standalone(bench_runs, model, fmi):
    _require(fmi, model)
    a = masters.fmpy_standalone(model, bench_runs[fmi], SCENARIO, fmi)
    _, expected = masters.standalone_io(model, bench_runs[fmi])
    assert set(a.max_difference) == set(expected), "outputs the standalone run did not record"
    assert a.worst <= STANDALONE, sorted(a.max_difference.items(), key=lambda x: -x[1])[:5]
    assert not [m for m in a.messages if int(m[1]) >= ERROR_STATUS], a.messages


def test_ssp_connects_every_input(ssp_file):
    from fmpy.ssp.ssd import read_ssd

    d = read_ssd(str(ssp_file))  # validates against the SSP 1.0 schema
    components = {c.name: c for c in d.system.elements}
    assert list(components) == [name for name, _ in ssp.COMPONENTS]
    ends = {(c.endElement, c.endConnector) for c in d.system.connections}
    for comp in components.values():
        for connector in comp.connectors:
            if connector.kind == "input":
                assert (comp.name, connector.name) in ends, f"{comp.name}.{connector.name} is not connected"
    assert ("controller", "xd[1]") in ends and ("plant", "left.tau[3]") in ends
    plant_params = {p.name: p.value for b in components["plant"].parameterBindings for s in b.parameterValues
                    for p in s.parameters}
    assert float(plant_params["object.x0"]) == SCENARIO.x0[0]


def test_libcosim_runs_the_ssp_as_the_bench_jacobi_loop(ssp_file):
    a, pose = masters.libcosim_agreement(ssp_file, SCENARIO)
    assert len(pose["time"]) >= round(DURATION / SCENARIO.step)
    assert a.worst <= LIBCOSIM, a.max_difference
    assert not [m for m in a.messages if "error" in m.lower() or "fatal" in m.lower()], a.messages


def test_libcosim_coupling_is_not_the_bench_gauss_seidel(ssp_file, bench_runs):
    """libcosim's Jacobi order is a different loop from the bench's Gauss-Seidel one, and at 1 ms the
    marginal one (README, "Coupling order"): the heading error leaves the funnel, which it never does
    in the bench; so the exact agreement above is with the right reference, not a vacuous one."""
    got, _, _ = masters.libcosim_run(ssp_file, SCENARIO)
    bench = bench_runs[2]
    n = len(got["time"])
    assert max(masters.pose_difference(got, masters.bench_pose(bench)).values()) > 1e-3
    e = np.column_stack([got[p] for p in masters.POSE]) - SCENARIO.task.reference(got["time"])[0]
    lower, upper = (x[:n] for x in analysis.funnel(bench))
    ratio = analysis.funnel_ratio(e, lower, upper).max(axis=0)
    assert ratio[2] > 1 and ratio[:2].max() < 1, ratio
    assert analysis.funnel_ratio(analysis.true_error(bench), *analysis.funnel(bench)).max() < 1


def _true_pose_ratio(got: dict[str, np.ndarray], scenario) -> np.ndarray:
    """Per axis, max |e|/bound of a libcosim run's object pose against the bench's funnel."""
    e = np.column_stack([got[p] for p in masters.POSE]) - scenario.task.reference(got["time"])[0]
    bench = run(scenario)
    n = min(len(got["time"]), len(bench.time))
    lower, upper = (x[:n] for x in analysis.funnel(bench))
    return analysis.funnel_ratio(e[:n], lower, upper).max(axis=0)


def test_libcosim_holds_the_funnel_with_the_sampled_data_law(tmp_path):
    """The controller's default law (profile 0, docs/model.md §7) holds the true-pose funnel under
    libcosim's Jacobi coupling at 1 ms, where the paper's law (above) lets the heading leave it."""
    scenario = circle("gann", DURATION)
    path = ssp.build(out=tmp_path / "GannCircle.ssp", scenario=scenario)
    got, _, _ = masters.libcosim_run(path, scenario)
    ratio = _true_pose_ratio(got, scenario)
    assert ratio.max() < 1, ratio


def test_libcosim_holds_the_funnel_on_the_measured_pose(tmp_path):
    """The measured-pose SSP (`pose.source` = 1, the plant's object pose wired into the controller's
    `object.x/y/theta`) holds the true-pose funnel under libcosim's Jacobi coupling at 1 ms, and its
    run is not the kinematic estimate's (the parameter set takes effect)."""
    scenario = circle("gann", DURATION)
    measured = ssp.measured_pose(scenario)
    got, _, _ = masters.libcosim_run(ssp.build(out=tmp_path / ssp.MEASURED_POSE_SSP_NAME, scenario=measured), measured)
    kinematic, _, _ = masters.libcosim_run(ssp.build(out=tmp_path / ssp.SSP_NAME, scenario=scenario), scenario)
    ratio = _true_pose_ratio(got, scenario)
    assert ratio.max() < 1, ratio
    assert max(masters.pose_difference(got, kinematic).values()) > 1e-6


def test_fmpy_simulate_ssp_stops_at_its_zero_first_exchange(ssp_file):
    """fmpy 0.3.32's simulate_ssp writes 0.0 into every connected input before each component's
    first doStep (docs/tools.md): the controller sees q = 0, x_d = 0 and refuses the first step
    because e(t0) is outside the funnel. If fmpy ever feeds the initial values, this test fails
    and the SSP should be compared with the bench's Jacobi loop instead."""
    result, error, log = masters.fmpy_ssp(ssp_file, circle("gann", 0.01))
    assert result is None, "simulate_ssp ran: compare it with masters.jacobi_run"
    assert "fmi2DoStep" in error, error
    assert any("initial tracking error e(0)" in line and "not strictly inside the funnel" in line for line in log), log


@pytest.mark.parametrize("model", MODELS)
def test_fmi_sim_standalone(bench_runs, model):
    _require(2, model)
    unavailable = ROOT / "build" / "tools" / "fmi-sim.unavailable"
    if unavailable.is_file():
        pytest.skip(f"fmi-sim could not be built here: {unavailable.read_text().strip()}")
    exe = masters.fmi_sim()
    assert exe is not None, "build/tools/bin/fmi-sim is missing: `./run test` installs it (cargo install fmi-sim)"
    a = masters.fmi_sim_standalone(model, bench_runs[2], SCENARIO, exe)
    _, expected = masters.standalone_io(model, bench_runs[2])
    assert set(a.max_difference) == set(expected), "outputs fmi-sim did not record"
    assert a.worst <= STANDALONE, sorted(a.max_difference.items(), key=lambda x: -x[1])[:5]
    assert a.messages == [f"({len(bench_runs[2].time)} lines 'Recorded outputs at time <t>', fmi-sim's per-row print)"]


WRENCHES = tuple(f"{arm}.f[{k}]" for arm in ("left", "right") for k in (1, 2, 3))


def test_unconnected_wrenches_give_the_feed_forward_law(tmp_path):
    """A user who wires only the paper's signals (q, qd, x_d; no left.f, right.f) under libcosim gets
    the feed-forward law exactly: the same object pose, to the bit, as force.feedback = false with
    every connection, with one warning that says so; the fully wired default differs (the loop acts)."""
    scenario = circle("gann", DURATION)
    bare = masters.libcosim_run(ssp.build(out=tmp_path / "bare.ssp", scenario=scenario, unconnected=WRENCHES), scenario)
    off = replace(scenario, controller_params={**scenario.controller_params, "force.feedback": 0})
    feed_forward = masters.libcosim_run(ssp.build(out=tmp_path / "off.ssp", scenario=off), off)
    wired = masters.libcosim_run(ssp.build(out=tmp_path / "wired.ssp", scenario=scenario), scenario)
    assert masters.pose_difference(bare[0], feed_forward[0]) == {p: 0.0 for p in masters.POSE}
    warnings = [line for line in bare[1] if "left.f and right.f are all 0" in line]
    assert len(warnings) == 1, bare[1]
    assert not [line for line in wired[1] if "left.f and right.f" in line], wired[1]
    assert max(masters.pose_difference(wired[0], feed_forward[0]).values()) > 1e-6
