"""The paper's claims (docs/model.md §6) on real co-simulations of the two FMUs.

Every tracking error here is the TRUE object pose from the plant minus x_d, compared with
the funnel (9); the controller's own estimate e is not used for the claims.
"""

from __future__ import annotations

import numpy as np
import oracle
import pytest

from bench import analysis as a
from bench.recording import Result


def test_controller_reports_the_funnel_of_eq_9(circle_runs: dict[str, Result]):
    """bound_lower/bound_upper at t equal (9) recomputed from the parameters at the same t."""
    for r in circle_runs.values():
        for reported, recomputed in zip(a.controller_bounds(r), a.funnel(r)):
            np.testing.assert_allclose(reported, recomputed, rtol=0, atol=1e-12)


def test_no_recorded_signal_is_ever_non_finite(circle_runs: dict[str, Result], global_run: Result):
    for r in [*circle_runs.values(), global_run]:
        bad = [name for name, x in r.signals.items() if not np.all(np.isfinite(x))]
        assert not bad, f"{r.scenario}: non-finite samples in {bad}"


def test_gann_true_error_stays_inside_the_funnel(circle_runs: dict[str, Result]):
    r = circle_runs["gann"]
    ratio = a.funnel_ratio(a.true_error(r), *a.funnel(r))
    worst = ratio.max(axis=0)
    assert np.all(worst < 1.0), f"max |e|/bound per axis {worst} (>= 1 leaves the funnel)"


def test_gann_true_error_is_inside_rho_inf_over_the_last_5_s(circle_runs: dict[str, Result]):
    """The bound at the end is rho_inf + (rho0 - rho_inf) exp(-a 20 s) = rho_inf to 1e-22."""
    r = circle_runs["gann"]
    end = a.last(r)
    worst = np.abs(a.true_error(r)[end]).max(axis=0)
    rho_inf = a.vector(r, "controller.rho_inf[{}]")
    assert np.all(worst < rho_inf), f"max |e| over the last 5 s {worst} vs rho_inf {rho_inf}"


def coulomb_band(r: Result) -> np.ndarray:
    """B_k(t) = 1/2 sum_i (|J_i(q_i(t))^-T| tau_c)_k: the internal wrench Coulomb friction alone can hold."""
    tau_c = a.vector(r, "plant.friction.coulomb[{}]")
    band = np.zeros((len(r.time), 3))
    for side in a.SIDES:
        kin = {"left": oracle.LEFT, "right": oracle.RIGHT}[side]
        for k, q in enumerate(r.stack(f"plant.{side}.q[{{}}]")):
            band[k] += 0.5 * np.abs(np.linalg.inv(oracle.jacobian(kin, q).T)) @ tau_c
    return band


def test_gann_internal_force_error_is_within_the_friction_band(circle_runs: dict[str, Result]):
    """Over the last 5 s, |f_1 - f_d1| stays inside the band that joint Coulomb friction alone explains.

    Physics: the controller holds the squeeze by the feed-forward -J_i^T f_di only. No force is
    measured, and the shared pose error e (x_hat is the mean of both arms' poses) is blind to the
    internal (squeeze) mode, so nothing feeds back on it. In quasi-static balance
    f_1 - f_d1 = 1/2 (J_1^-T r_1 - J_2^-T r_2), where r_i are the joint torques of arm i that the
    control law leaves unbalanced. Once the network compensates the arm dynamics (Theorem 2), the
    residual the controller cannot model is the joint friction, whose Coulomb part tau_c
    (1, 1, 0.3 N.m) alone gives |f_1 - f_d1|_k <= B_k(t) = 1/2 sum_i (|J_i^-T(q_i(t))| tau_c)_k.
    Along this circle B is about (5.0-7.3 N, 2.1-2.9 N, 1.8-2.5 N.m), i.e. of the order of f_d itself
    (3 N): this is all the accuracy a force-feed-forward squeeze can claim on this plant.
    Measured (20 s, 1 ms): max |f~|/B = 0.28, 0.83, 0.06; f~_y oscillates by about +-2.4 N.
    """
    r = circle_runs["gann"]
    end = a.last(r)
    ratio = np.abs(a.internal_force_error(r)[end]) / coulomb_band(r)[end]
    assert np.all(ratio.max(axis=0) < 1.0), f"max |f_1 - f_d1| / B per component: {ratio.max(axis=0)}"


def test_gann_weight_norms_are_bounded_and_settling(circle_runs: dict[str, Result]):
    """Finite, nonzero, and growing over the last 5 s by no more than a leaky integrator would.

    With the sigma-modification (34) each column obeys dW/dt = Theta (M S z - gamma W): a
    leaky integrator with time constant 1/(Theta gamma) = 50 s at the paper's Theta = 2,
    gamma = 0.01. Excited uniformly from t = 0 it would grow from T - 5 s to T by
    (1 - exp(-Theta gamma T)) / (1 - exp(-Theta gamma (T - 5))) = 1.27 for T = 20 s; a norm
    growing faster is drifting, not converging. Measured: 1.12-1.20.
    """
    r = circle_runs["gann"]
    end = a.last(r)
    for side in a.SIDES:
        theta, gamma = r.parameters[f"controller.{side}.Theta"], r.parameters[f"controller.{side}.gamma"]
        t_end = r.time[-1]
        factor = (1 - np.exp(-theta * gamma * t_end)) / (1 - np.exp(-theta * gamma * (t_end - a.LAST)))
        w = r.stack(f"controller.{side}.weight_norm[{{}}]")
        assert np.all(np.isfinite(w))
        assert np.all(w[-1] > 0), f"{side}: the network did not learn"
        growth = w[end].max(axis=0) / w[end][0]
        assert np.all(growth <= factor), f"{side}: ||W|| grew by {growth} over the last 5 s (leaky bound {factor:.3f})"


def test_ablations_do_not_learn(circle_runs: dict[str, Result]):
    for mode in ("u1", "u2"):
        r = circle_runs[mode]
        for side in a.SIDES:
            assert np.all(r.stack(f"controller.{side}.weight_norm[{{}}]") == 0.0), f"{mode}: weights moved"


def test_u2_leaves_the_funnel(circle_runs: dict[str, Result]):
    """Without NN and transient control the true error leaves the funnel (measured: on y, max 1.35)."""
    r = circle_runs["u2"]
    ratio = a.funnel_ratio(a.true_error(r), *a.funnel(r))
    assert ratio.max() > 1.0, f"max |e|/bound per axis {ratio.max(axis=0)}"
    assert r["controller.outside_funnel"].any(), "the controller did not flag it"


@pytest.mark.parametrize("axis", [0, 1, 2], ids=a.AXES)
def test_u1_steady_state_error_exceeds_gann(circle_runs: dict[str, Result], axis: int):
    """RMS of the true error over the last 5 s, u1 against gann.

    Measured (20 s, 1 ms): x 4.8e-3 vs 8.5e-4 m (x 5.7), y 3.4e-4 vs 2.6e-4 m (x 1.3),
    theta 8.6e-3 vs 6.4e-3 rad (x 1.3). x shows the paper's claim clearly; on y and theta the
    network gains about 30 %.
    """
    rms = {m: a.rms(a.true_error(circle_runs[m])[a.last(circle_runs[m])])[axis] for m in ("gann", "u1")}
    assert rms["u1"] > rms["gann"], f"{a.AXES[axis]}: RMS u1 {rms['u1']:.3e} vs gann {rms['gann']:.3e}"


def test_global_scenario_starts_outside_the_nn_domain_and_recovers(global_run: Result):
    """Expected from the switching (30)-(33): M_i starts at 0, the robust term brings the state
    back, M_i returns to 1, and the true error never leaves the funnel.

    After the return the state stays in Omega_1 most of the time but not always: along the
    circle the e1 component of dalpha/dt peaks near 1.5-1.8 rad/s^2, at and beyond the NN range
    of +-1.5 (d1), in ~40 ms bursts, so M_i dips there (measured: M = 1 for 96.3 % / 95.7 % of
    the time after the return). The test asks for the return within the first 2 s and M = 1 for
    at least 90 % of the rest: "mostly inside the domain", not "always"."""
    r = global_run
    v_out = r.parameters["controller.switch.d2_scale"] * r.parameters["controller.nn.v_max"]
    qd0 = max(np.abs(r.stack(f"plant.{side}.qd[{{}}]")[0]).max() for side in a.SIDES)
    assert qd0 > v_out, f"initial joint speed {qd0:.2f} rad/s is not beyond d2 = {v_out} rad/s"
    ratio = a.funnel_ratio(a.true_error(r), *a.funnel(r))
    assert ratio[0].max() < 1.0, f"initial error not inside the funnel: {ratio[0]}"
    g = a.global_metrics(r)
    assert np.all(g.switch_initial == 0.0), f"M(0) = {g.switch_initial}"
    assert all(r[f"controller.{side}.outside_nn_domain"][0] for side in a.SIDES)
    assert np.all(g.back_in_domain < 2.0), f"M = 1 first at {g.back_in_domain} s"
    assert np.all(g.inside_after > 0.9), f"M = 1 for only {g.inside_after} of the time after the return"
    assert np.all(ratio.max(axis=0) < 1.0), f"max |e|/bound per axis {ratio.max(axis=0)}"
