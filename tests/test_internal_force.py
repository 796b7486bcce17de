"""Internal-force loop and per-arm tracking (docs/internal_force.md) on real co-simulations of the
two FMUs: 20 s circle task at 1 ms, last 5 s, true object pose, f_1 - f_d1 from the plant."""

from __future__ import annotations

import numpy as np
import pytest

from bench import analysis as a
from bench import internal_force as study
from bench.master import run
from bench.recording import Result
from bench.scenarios import Scenario

DEFAULT, COULOMB = study.PLANTS
FEEDFORWARD, LOOP, PER_ARM = study.VARIANTS


@pytest.fixture(scope="session")
def force_runs() -> dict[tuple[str, str], Result]:
    """Every controller variant on both plants (profile 0)."""
    return {(v, p): run(study.scenario(v, p)) for p in study.PLANTS for v in study.VARIANTS}


def rows(force_runs: dict[tuple[str, str], Result]) -> dict[tuple[str, str], study.Row]:
    return {key: study.measure(r, *key) for key, r in force_runs.items()}


def test_profile_1_ignores_the_loop(circle_runs):
    """The paper's law with force.feedback on is the circle task's gann run (profile 1) to the bit,
    correction 0 and force.active false."""
    gann = circle_runs["gann"]
    on = run(Scenario(name="paper_feedback_on", controller_params={"profile": 1, "force.feedback": 1}))
    for name in ("plant.object.x", "plant.object.y", "plant.object.theta", "plant.left.f[2]", "controller.left.tau[1]"):
        np.testing.assert_array_equal(on[name], gann[name], err_msg=name)
    assert np.all(on.stack("controller.force.correction[{}]") == 0.0)
    assert not on["controller.force.active"].any()


def test_loop_off_gives_the_feed_forward_band(force_runs):
    """Without the loop f_1 - f_d1 on y swings with RMS about 1.25 N over the last 5 s (the paper's
    law: 1.27 N, README results)."""
    r = rows(force_runs)[FEEDFORWARD, DEFAULT]
    assert 1.2 < r.force_rms[1] < 1.35, f"f_y error RMS {r.force_rms[1]:.3f} N"


@pytest.mark.parametrize("variant", [LOOP, PER_ARM])
@pytest.mark.parametrize("plant,target", [(DEFAULT, 0.3), (COULOMB, 0.5)])
def test_loop_holds_the_squeeze(force_runs, variant: str, plant: str, target: float):
    """Internal-force error RMS on y within the issue's target (measured: 0.03 / 0.02 N default,
    0.08 / 0.05 N with Coulomb x3), and its mean within 0.05 N."""
    r = rows(force_runs)[variant, plant]
    assert r.force_rms[1] <= target, f"f_y error RMS {r.force_rms[1]:.3f} N > {target} N"
    assert abs(r.force_mean[1]) < 0.05, f"f_y error mean {r.force_mean[1]:.3f} N"


@pytest.mark.parametrize("variant", [LOOP, PER_ARM])
@pytest.mark.parametrize("plant", study.PLANTS)
def test_loop_tracks_no_worse_and_holds_the_funnel(force_runs, variant: str, plant: str):
    """Tracking RMS per axis no worse than the feed-forward law on the same plant, funnel held."""
    r, ff = rows(force_runs)[variant, plant], rows(force_runs)[FEEDFORWARD, plant]
    assert np.all(r.tracking_rms <= ff.tracking_rms), f"RMS {r.tracking_rms} vs feed-forward {ff.tracking_rms}"
    assert r.funnel_held, f"max |e|/bound {r.max_ratio}"


def test_without_the_loop_coulomb_x3_leaves_the_funnel(force_runs):
    """What the loop repairs: the grasp twist that the shared error cannot see (measured: theta 1.34)."""
    r = rows(force_runs)[FEEDFORWARD, COULOMB]
    assert not r.funnel_held and r.max_ratio[2] > 1.0, f"max |e|/bound {r.max_ratio}"


def test_per_arm_tracking_with_the_loop_meets_the_reference_run(force_runs):
    """Issue targets: at or better than 0.43 mm / 0.27 mm / 1.1 mrad (measured 0.32 / 0.24 / 0.51)."""
    r = rows(force_runs)[PER_ARM, DEFAULT]
    target = np.array([0.43e-3, 0.27e-3, 1.1e-3])
    assert np.all(r.tracking_rms <= target), f"RMS {r.tracking_rms} vs {target}"


def test_correction_stays_inside_its_bound(force_runs):
    """|u_k| <= force.limit[k] at every sample (the bound the Lyapunov argument uses)."""
    for (variant, plant), r in force_runs.items():
        u = np.abs(r.stack("controller.force.correction[{}]"))
        limit = a.vector(r, "controller.force.limit[{}]")
        assert np.all(u <= limit), f"{variant}, {plant}: max |u| {u.max(axis=0)} vs {limit}"


def start_roughness(coupling: str, **controller: float) -> float:
    """Torque roughness over the start transient (bench.analysis.START_TRANSIENT) of the gann circle at 1 ms."""
    start, end = a.START_TRANSIENT
    r = run(Scenario(name="start", duration=end, coupling=coupling, controller_params=controller))
    return a.torque_roughness(r, after=start)


@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_the_default_start_has_no_torque_burst(coupling: str):
    """The loop's gate flickers where the arms re-enter the NN domain; with its reference f_d at once
    (force.reference_rate = 0) the correction chatters with it (measured 7.9e6 / 8.5e6 N.m/s^2 against
    2.3e5 / 1.7e5 with the loop off). The defaults' walking reference (F0R) engages the loop from the
    measured force: no rougher than 1.5x the loop off (measured 2.4e5 / 2.6e5)."""
    default = start_roughness(coupling)
    at_once = start_roughness(coupling, **{f"force.reference_rate[{k}]": 0.0 for k in (1, 2, 3)})
    off = start_roughness(coupling, **{"force.feedback": 0})
    assert at_once > 10.0 * off, f"R_f = 0: {at_once:.3g}, loop off {off:.3g}: no burst to remove"
    assert default < 1.5 * off, f"default {default:.3g} against the loop off {off:.3g}"
