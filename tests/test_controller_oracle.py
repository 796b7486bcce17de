"""GannController FMU against the independent numpy oracle (tests/oracle.py).

Part (a) checks the oracle itself (no FMU needed): forward kinematics against the joint angles docs/model.md §2
section 2 quotes, J against complex-step derivatives, dJ/dt, d(J^+)/dt and sigma_dot against finite
differences, P odd and 0 at e = 0, alpha_dot against finite differences of alpha along a smooth
consistent trajectory, the RBF regressor (direct formula) against its Kronecker factorisation, the
switching function m.

Part (b) runs build/fmus/GannController.fmu with fmpy for a few hundred 1 ms steps with seeded random
but valid inputs and compares every real output with the oracle.

Tolerance of the comparison: |fmu - oracle| <= RTOL |oracle| + ATOL * scale, RTOL = 1e-9, ATOL = 1e-12,
scale = the largest |oracle| of that output over the run. Both sides evaluate the same closed-form
law in IEEE double; what may differ is the order of operations (Kronecker vs direct RBF, 3x3 inverse or
SVD vs numpy.linalg.pinv, accumulation order of W^T S over 20412 nodes). The condition number of J is
about 10 on the task, and the most sensitive chain (alpha_dot through d(J^+)/dt into the switching
product and the 15-dimensional Gaussian exponent, |exponent| <~ 200) amplifies a rounding error of
~1e-16 to at most ~1e-13 relative; the weights are a sum of <= 300 such terms. 1e-9 leaves a safety
factor >= 1e3 over round-off and is still ~1e5 times smaller than the effect of any formula error
(e.g. a width or centre off by one grid step changes S by O(1), the NN term changes the torque by
~1e-4 relative even with the small weights of a 0.3 s run, and weight_norm by O(1)). The ATOL term
only matters where an output crosses zero.
"""

from __future__ import annotations

import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from bench.scenarios import Circle

sys.path.insert(0, str(Path(__file__).resolve().parent))
import oracle as o

from bench.paths import fmu_folder

FMU_PATH = fmu_folder() / "GannController.fmu"
H = 1e-3
RTOL = 1e-9
ATOL = 1e-12


# =============================================================================================
# (a) self-tests of the oracle
# =============================================================================================


def random_joints(rng: np.random.Generator, arm: str, spread: float = 0.3) -> np.ndarray:
    return o.CENTRE_JOINTS[arm] + rng.uniform(-spread, spread, 3)


@pytest.mark.parametrize("arm", o.ARMS)
def test_fk_matches_spec_circle_centre(arm: str) -> None:
    kin = o.OracleParams().arm(arm, "kin")
    centre = np.array([*Circle().centre, Circle().theta])
    q = o.inverse_kinematics(kin, centre, o.CENTRE_JOINTS[arm])
    # docs/model.md §2 quotes 3 decimals: the IK solution must round to them.
    np.testing.assert_allclose(q, o.CENTRE_JOINTS[arm], atol=5e-4)
    np.testing.assert_allclose(o.object_pose(kin, q), centre, atol=1e-13)
    # and the quoted angles themselves give the centre to within their rounding (|J| ~ 1 m/rad)
    np.testing.assert_allclose(o.object_pose(kin, o.CENTRE_JOINTS[arm]), centre, atol=2e-3)


def test_fk_arms_are_mirror_images() -> None:
    """Right arm = left arm mirrored in y = 0: (s0, e1, w1) -> (-s0, e1, w1), (x, y, th) -> (x, -y, -th)."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = random_joints(rng, "left")
        pl = o.object_pose(o.LEFT, q)
        pr = o.object_pose(o.RIGHT, q * np.array([-1.0, 1.0, 1.0]))
        np.testing.assert_allclose(pr, pl * np.array([1.0, -1.0, -1.0]), atol=1e-15)


def test_grasp_points_of_both_arms_coincide_with_object_frame() -> None:
    """At the IK solution of one pose the two arms' grasp points are 0.1 m apart along the object y axis
    and the grippers face each other (headings differ by pi)."""
    pose = np.array([0.6, 0.05, 0.2])
    grasp_points, grip_headings = [], []
    for arm in o.ARMS:
        kin = o.OracleParams().arm(arm, "kin")
        q = o.inverse_kinematics(kin, pose, o.CENTRE_JOINTS[arm])
        psi = o.headings(kin, q)
        g = np.asarray(kin.base) + sum(o.rot(p) @ np.asarray(link) for p, link in zip(psi, (kin.link1, kin.link2, kin.link3)))
        grasp_points.append(g)
        grip_headings.append(psi[2])
    np.testing.assert_allclose(grasp_points[0] - grasp_points[1], o.rot(pose[2]) @ np.array([0.0, 0.1]), atol=1e-13)
    np.testing.assert_allclose(grip_headings[1] - grip_headings[0], np.pi, atol=1e-13)


@pytest.mark.parametrize("arm", o.ARMS)
def test_jacobian_vs_complex_step(arm: str) -> None:
    kin = o.OracleParams().arm(arm, "kin")
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = random_joints(rng, arm)
        step = 1e-30
        numeric = np.column_stack(
            [np.imag(o.object_pose(kin, q + 1j * step * np.eye(3)[k])) / step for k in range(3)]
        )
        np.testing.assert_allclose(o.jacobian(kin, q), numeric, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("arm", o.ARMS)
def test_jacobian_dot_vs_finite_differences(arm: str) -> None:
    kin = o.OracleParams().arm(arm, "kin")
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, qd = random_joints(rng, arm), rng.uniform(-1.5, 1.5, 3)
        d = 1e-5
        numeric = (o.jacobian(kin, q + d * qd) - o.jacobian(kin, q - d * qd)) / (2 * d)
        np.testing.assert_allclose(o.jacobian_dot(kin, q, qd), numeric, rtol=0, atol=1e-9)


def test_pinv_dot_vs_finite_differences() -> None:
    """Square (the case of this controller) and rectangular full-rank A(t) = A0 + t A1 + t^2 A2."""
    rng = np.random.default_rng(4)
    for shape in ((3, 3), (3, 2), (2, 3)):
        a0, a1, a2 = (rng.normal(size=shape) for _ in range(3))
        def a(t: float, a0: np.ndarray = a0, a1: np.ndarray = a1, a2: np.ndarray = a2) -> np.ndarray:
            return a0 + t * a1 + t * t * a2

        t, d = 0.3, 1e-5
        numeric = (np.linalg.pinv(a(t + d)) - np.linalg.pinv(a(t - d))) / (2 * d)
        analytic = o.pinv_dot(a(t), a1 + 2 * t * a2, np.linalg.pinv(a(t)))
        np.testing.assert_allclose(analytic, numeric, rtol=0, atol=1e-7 * np.max(np.abs(numeric)))


def test_funnel_and_sigma() -> None:
    p = o.OracleParams()
    f0 = o.funnel(p, 0.0)
    np.testing.assert_allclose(f0.upper, p.beta2 * p.rho0, rtol=1e-15)
    np.testing.assert_allclose(f0.lower, -p.beta1 * p.rho0, rtol=1e-15)
    np.testing.assert_allclose(o.funnel(p, 100.0).upper, p.rho_inf, rtol=1e-12)
    np.testing.assert_allclose(o.funnel(p, 100.0).sigma, np.sqrt(p.k_a), rtol=1e-12)
    for t in (0.0, 0.1, 0.7, 3.0):
        d = 1e-6
        numeric = (o.funnel(p, t + d).sigma - o.funnel(p, max(t - d, 0.0)).sigma) / (t + d - max(t - d, 0.0))
        np.testing.assert_allclose(o.funnel(p, t).sigma_dot, numeric, rtol=1e-5, atol=1e-9)


def test_transient_control_is_odd_and_zero_at_zero() -> None:
    p = o.OracleParams()
    fun = o.funnel(p, 0.4)
    xi, pc, outside = o.transformed_error(p, fun, np.zeros(3))
    assert np.all(pc == 0.0) and np.all(xi == 0.0) and not outside
    rng = np.random.default_rng(5)
    for _ in range(50):
        e = rng.uniform(-0.95, 0.95, 3) * fun.phi
        xi, pc, outside = o.transformed_error(p, fun, e)
        xi_m, pc_m, _ = o.transformed_error(p, fun, -e)
        assert not outside
        np.testing.assert_allclose(pc_m, -pc, rtol=1e-15)  # beta1 = beta2: P is odd
        np.testing.assert_allclose(xi_m, xi, rtol=1e-15)
        # the docs/model.md §5.4 form equals the paper's (15) xi^2 / ((1 - xi^2) e) away from e = 0
        np.testing.assert_allclose(pc, xi**2 / ((1 - xi**2) * e), rtol=1e-13)
        assert np.all(pc * e > 0)  # P pushes e back to 0
    # outside the funnel: P from xi clamped to xi_max, finite, flagged; xi itself reported unclamped
    e = np.array([2.0, -2.0, 0.0]) * fun.phi
    xi, pc, outside = o.transformed_error(p, fun, e)
    assert outside and np.all(np.isfinite(pc))
    np.testing.assert_allclose(xi, [2.0, 2.0, 0.0], rtol=1e-15)
    np.testing.assert_allclose(pc, [1, -1, 0] * (p.xi_max / ((1 - p.xi_max**2) * fun.phi)), rtol=1e-15)


def smooth_trajectory(t: float) -> tuple[dict, dict]:
    """Smooth joint trajectories near the circle-centre configuration and their exact derivatives."""
    amp = {"left": np.array([0.05, 0.08, -0.06]), "right": np.array([-0.04, 0.07, 0.05])}
    freq = {"left": np.array([1.3, 2.1, 2.9]), "right": np.array([1.7, 2.5, 3.3])}
    phase = {"left": np.array([0.2, 1.0, 2.0]), "right": np.array([0.5, 1.5, 2.5])}
    q = {a: o.CENTRE_JOINTS[a] + amp[a] * np.sin(freq[a] * t + phase[a]) for a in o.ARMS}
    qd = {a: amp[a] * freq[a] * np.cos(freq[a] * t + phase[a]) for a in o.ARMS}
    return q, qd


def alpha_along(p: o.OracleParams, t: float) -> dict:
    q, qd = smooth_trajectory(t)
    xd, xd_dot, xd_ddot = o.circle_reference(t)
    inp = o.OracleInputs(q["left"], qd["left"], q["right"], qd["right"], xd, xd_dot, xd_ddot)
    _, e, e_dot = o.pose_error(p, inp)
    fun = o.funnel(p, t)
    sigma, sigma_dot = (fun.sigma, fun.sigma_dot) if p.mode != 2 else (np.zeros(3), np.zeros(3))
    return {
        a: o.virtual_control(p.arm(a, "kin"), q[a], qd[a], p.K1 + sigma, sigma_dot, e, e_dot, xd_dot, xd_ddot)
        for a in o.ARMS
    }


@pytest.mark.parametrize("mode", [0, 2])
def test_alpha_dot_vs_finite_differences_along_trajectory(mode: int) -> None:
    p = o.OracleParams(mode=mode)
    d = 1e-5
    for t in (0.05, 0.3, 1.1, 2.4):
        now, ahead, behind = alpha_along(p, t), alpha_along(p, t + d), alpha_along(p, t - d)
        for a in o.ARMS:
            numeric = (ahead[a][0] - behind[a][0]) / (2 * d)
            analytic = now[a][1]
            np.testing.assert_allclose(analytic, numeric, rtol=0, atol=1e-7 * np.max(np.abs(analytic)))


def test_e_dot_is_derivative_of_e() -> None:
    p = o.OracleParams()

    def err(t):
        q, qd = smooth_trajectory(t)
        xd, xd_dot, xd_ddot = o.circle_reference(t)
        return o.pose_error(p, o.OracleInputs(q["left"], qd["left"], q["right"], qd["right"], xd, xd_dot, xd_ddot))

    d = 1e-5
    for t in (0.1, 0.9):
        numeric = (err(t + d)[1] - err(t - d)[1]) / (2 * d)
        np.testing.assert_allclose(err(t)[2], numeric, rtol=0, atol=1e-9)


def test_rbf_grid_and_kronecker_factorisation() -> None:
    p = o.OracleParams()
    groups = o.make_rbf(p)
    assert [len(g.centres) for g in groups] == [729, 19683]
    lo, hi = p.z_ranges()
    np.testing.assert_allclose(groups[0].centres[:, 0][[0, 243, 486]], [lo[0], 0.0, hi[0]])
    np.testing.assert_allclose(groups[1].widths[:3], (hi[:3] - lo[:3]) / 2)
    np.testing.assert_allclose(groups[1].widths[3:], 1.5)
    rng = np.random.default_rng(6)
    for _ in range(5):
        z = np.concatenate([rng.uniform(lo[:3], hi[:3]), rng.uniform(-2, 2, 9)])
        s = o.rbf_regressor(groups, z)
        assert s.shape == (20412,)
        kron_parts = []
        for g in groups:
            factor = np.array([1.0])
            for dim, c in enumerate(g.z_index):
                axis = np.linspace(lo[c], hi[c], p.nn_centres)
                factor = np.kron(factor, np.exp(-(((z[c] - axis) / g.widths[dim]) ** 2)))
            kron_parts.append(factor)
        np.testing.assert_allclose(s, np.concatenate(kron_parts), rtol=1e-13, atol=1e-300)
    # 1 exactly at a node centre
    z = np.zeros(12)
    z[:3] = 0.5 * (lo[:3] + hi[:3])
    assert np.max(o.rbf_regressor(groups, z)) == 1.0


def test_switch_factor() -> None:
    d1, d2 = np.array([1.5]), np.array([2.25])
    m = lambda x: o.switch_factor(np.array([x]), d1, d2, 1.0)[0]
    assert m(0.0) == 1.0 and m(1.5) == 1.0 and m(-1.49) == 1.0
    assert m(2.25) == 0.0 and m(-3.0) == 0.0 and m(1e6) == 0.0
    assert abs(m(1.5 + 1e-9) - 1) < 1e-8 and abs(m(2.25 - 1e-9)) < 1e-8  # continuous
    xs = np.linspace(1.5, 2.25, 200)
    values = o.switch_factor(xs, d1, d2, 1.0)
    assert np.all(np.diff(values) < 0) and np.all((values >= 0) & (values <= 1))
    # M is the product over the 12 NN inputs centred on the middle of their ranges
    p = o.OracleParams()
    lo, hi = p.z_ranges()
    mid = 0.5 * (lo + hi)
    assert o.switch_weight(p, mid) == 1.0
    z = mid.copy()
    z[11] = 1.8
    assert o.switch_weight(p, z) == pytest.approx(m(1.8), rel=1e-15)
    z[1] = hi[1] + 0.5 * (hi[1] - lo[1])  # e1 at 1.5 half-widths from the centre: m = 0
    assert o.switch_weight(p, z) == 0.0


def test_gann_with_zero_weights_inside_domain_equals_u1() -> None:
    """With W = 0 and M = 1 the NN and robust terms vanish: gann torque = u1 torque."""
    rng = np.random.default_rng(7)
    for _ in range(100):  # draw until both arms' NN inputs are inside the domain
        inp = make_inputs(rng, 0.0, regime=0)
        outs = {}
        for mode in (0, 1):
            p = o.OracleParams(mode=mode)
            outs[mode] = o.step(p, o.OracleState.initial(p), inp, 0.0, H)
        if outs[0]["left.switch_weight"] == 1.0 and outs[0]["right.switch_weight"] == 1.0:
            break
    assert outs[0]["left.switch_weight"] == 1.0 and outs[0]["right.switch_weight"] == 1.0
    assert np.max(np.abs(outs[0]["_left.z"])) > 1e-3  # the robust term would not vanish by itself
    for arm in o.ARMS:
        for k in (1, 2, 3):
            assert outs[0][f"{arm}.tau[{k}]"] == pytest.approx(outs[1][f"{arm}.tau[{k}]"], rel=1e-14)
            assert outs[1][f"{arm}.weight_norm[{k}]"] == 0.0


# =============================================================================================
# Random valid inputs
# =============================================================================================


def make_inputs(rng: np.random.Generator, t: float, regime: int, q_guess: dict | None = None) -> o.OracleInputs:
    """Inputs at t: both arms at the IK of x_d(t) + a pose error inside the funnel (plus grasp-like and
    encoder-like noise), joint velocities = alpha-like value plus noise, clipped to +-1 rad/s.

    regime 0: small errors and velocities near alpha (NN inputs inside the domain, M = 1),
    regime 1: moderate (often 0 < M < 1), regime 2: large (mostly M = 0).
    """
    p = o.OracleParams()
    q_guess = q_guess or o.CENTRE_JOINTS
    xd, xd_dot, xd_ddot = o.circle_reference(t)
    fun = o.funnel(p, t)
    err_scale = (0.02, 0.1, 0.5)[regime]
    vel_scale = (0.02, 0.2, 1.0)[regime]
    while True:
        target = xd + rng.uniform(-1, 1, 3) * err_scale * fun.phi
        q = {
            a: o.inverse_kinematics(p.arm(a, "kin"), target + rng.normal(0, 1e-3, 3), q_guess[a])
            + rng.normal(0, 1e-3, 3)
            for a in o.ARMS
        }
        probe = o.OracleInputs(q["left"], np.zeros(3), q["right"], np.zeros(3), xd, xd_dot, xd_ddot)
        _, e, _ = o.pose_error(p, probe)
        if np.all(np.abs(e) < 0.8 * fun.phi):
            break
    qd = {}
    for a in o.ARMS:
        alpha_like = np.linalg.pinv(o.jacobian(p.arm(a, "kin"), q[a])) @ (xd_dot - (p.K1 + fun.sigma) * e)
        qd[a] = np.clip(alpha_like + rng.uniform(-1, 1, 3) * vel_scale, -1.0, 1.0)
    return o.OracleInputs(q["left"], qd["left"], q["right"], qd["right"], xd, xd_dot, xd_ddot)


def input_sequence(seed: int, n_steps: int, t0: float = 0.0) -> list[tuple[float, o.OracleInputs]]:
    """(funnel time, inputs) for n_steps consecutive steps of H."""
    rng = np.random.default_rng(seed)
    seq, q_guess = [], None
    for k in range(n_steps):
        t = t0 + k * H
        inp = make_inputs(rng, t, regime=int(rng.choice(3, p=[0.45, 0.35, 0.2])), q_guess=q_guess)
        q_guess = {"left": inp.left_q, "right": inp.right_q}
        seq.append((t, inp))
    return seq


# =============================================================================================
# (b) FMU against the oracle
# =============================================================================================

REAL_OUTPUTS = (
    [f"{arm}.tau[{k}]" for arm in o.ARMS for k in (1, 2, 3)]
    + [f"{name}[{k}]" for name in ("e", "bound_lower", "bound_upper", "xi", "xhat") for k in (1, 2, 3)]
    + [f"{arm}.switch_weight" for arm in o.ARMS]
    + [f"{arm}.weight_norm[{k}]" for arm in o.ARMS for k in (1, 2, 3)]
)
BOOLEAN_OUTPUTS = ["outside_funnel"] + [f"{arm}.{flag}" for arm in o.ARMS for flag in ("saturated", "outside_nn_domain")]


@pytest.fixture(scope="module")
def fmu_path() -> Path:
    if not FMU_PATH.is_file():
        pytest.skip(f"{FMU_PATH} does not exist: run `./run build` first")
    return FMU_PATH


class Controller:
    """The GannController FMU driven through fmpy, variables addressed by name."""

    def __init__(self, path: Path, mode: int = 0, start_time: float = 0.0, reals: dict[str, float] | None = None) -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.unzip_dir = extract(str(path))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="oracle_comparison",
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.setInteger([self.vr("mode")], [mode])
        self.fmu.setInteger([self.vr("profile")], [1])  # the oracle is the paper's law
        for name, value in (reals or {}).items():
            self.fmu.setReal([self.vr(name)], [value])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def do_step(self, t: float, h: float, inputs: dict[str, float]) -> dict:
        names = list(inputs)
        self.fmu.setReal([self.vr(n) for n in names], [inputs[n] for n in names])
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        reals = self.fmu.getReal([self.vr(n) for n in REAL_OUTPUTS])
        bools = self.fmu.getBoolean([self.vr(n) for n in BOOLEAN_OUTPUTS])
        return dict(zip(REAL_OUTPUTS, reals)) | dict(zip(BOOLEAN_OUTPUTS, bools))

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


@dataclass
class Run:
    fmu: list[dict]
    oracle: list[dict]


def run_both(path: Path, mode: int, n_steps: int, seed: int, start_time: float = 0.0) -> Run:
    params = o.OracleParams(mode=mode)
    state = o.OracleState.initial(params)
    ctrl = Controller(path, mode=mode, start_time=start_time)
    run = Run(fmu=[], oracle=[])
    try:
        for k, (t_funnel, inp) in enumerate(input_sequence(seed, n_steps)):
            run.fmu.append(ctrl.do_step(start_time + k * H, H, inp.fmu_values()))
            run.oracle.append(o.step(params, state, inp, t_funnel, H))
    finally:
        ctrl.close()
    return run


def compare(run: Run, label: str) -> None:
    """Assert every real output within RTOL/ATOL, every Boolean equal; print the largest deviations."""
    worst_rel, worst_name, failures = 0.0, "", []
    print(f"\n[{label}] {len(run.fmu)} steps, RTOL {RTOL:g}, ATOL {ATOL:g} x max|oracle|")
    for name in REAL_OUTPUTS:
        ref = np.array([float(r[name]) for r in run.oracle])
        got = np.array([float(r[name]) for r in run.fmu])
        scale = max(np.max(np.abs(ref)), 1e-300)
        dev = np.abs(got - ref)
        allowed = RTOL * np.abs(ref) + ATOL * scale
        rel = dev / np.maximum(np.abs(ref), ATOL / RTOL * scale)
        i = int(np.argmax(dev / allowed))
        print(f"  {name:22s} max|dev| {np.max(dev):9.2e}  max rel {np.max(rel):9.2e}  (scale {scale:8.2e})")
        if np.max(rel) > worst_rel:
            worst_rel, worst_name = float(np.max(rel)), name
        if not np.all(np.isfinite(got)) or np.any(dev > allowed):
            failures.append(f"{name}: step {i} fmu {got[i]!r} oracle {ref[i]!r} (|dev| {dev[i]:.3e}, allowed {allowed[i]:.3e})")
    for name in BOOLEAN_OUTPUTS:
        bad = [k for k, (f, r) in enumerate(zip(run.fmu, run.oracle)) if bool(f[name]) != bool(r[name])]
        if bad:
            failures.append(f"{name}: differs at steps {bad[:10]} (first: fmu {run.fmu[bad[0]][name]}, oracle {run.oracle[bad[0]][name]})")
    print(f"[{label}] largest relative deviation {worst_rel:.3e} ({worst_name})")
    assert not failures, f"[{label}] FMU differs from the oracle:\n  " + "\n  ".join(failures)


def test_model_description_contract(fmu_path: Path) -> None:
    """The names this test relies on exist, and the parameter defaults are those the oracle assumes."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu_path))
    variables = {v.name: v for v in md.modelVariables}
    inputs = [n for n in o.OracleInputs(*[np.zeros(3)] * 7).fmu_values()]
    for name in inputs:
        assert variables[name].causality == "input", name
    for name in REAL_OUTPUTS + BOOLEAN_OUTPUTS:
        assert variables[name].causality == "output", name
    p = o.OracleParams()
    expected = {"mode": 0, "k_a": p.k_a, "varpi": p.varpi, "nn.centres": p.nn_centres, "nn.v_max": p.nn_v_max,
                "nn.width_scale": p.nn_width_scale, "switch.d1_scale": p.switch_d1_scale,
                "switch.d2_scale": p.switch_d2_scale, "switch.omega": p.switch_omega, "xi_max": p.xi_max}
    vectors = {"K1": p.K1, "rho0": p.rho0, "rho_inf": p.rho_inf, "a": p.a, "beta1": p.beta1, "beta2": p.beta2,
               "nn.q_min": p.nn_q_min, "nn.q_max": p.nn_q_max, "fU.c0": p.fU_c0, "fU.c1": p.fU_c1,
               "fU.c2": p.fU_c2, "tau_max": p.tau_max}
    for arm in o.ARMS:
        expected[f"{arm}.Theta"] = p.arm(arm, "Theta")
        expected[f"{arm}.gamma"] = p.arm(arm, "gamma")
        vectors[f"{arm}.K2"] = p.arm(arm, "K2")
        vectors[f"{arm}.fd"] = p.arm(arm, "fd")
        kin = p.arm(arm, "kin")
        expected[f"kin.{arm}.heading_offset"] = kin.heading_offset
        expected[f"kin.{arm}.grip_heading"] = kin.grip_heading
        for part in ("base", "link1", "link2", "link3", "grasp"):
            vectors[f"kin.{arm}.{part}"] = getattr(kin, part)
    for name, values in vectors.items():
        for k, value in enumerate(values, start=1):
            expected[f"{name}[{k}]"] = value
    mismatches = []
    for name, value in expected.items():
        if name not in variables:
            mismatches.append(f"{name}: missing")
        elif abs(float(variables[name].start) - float(value)) > 1e-12 * max(1.0, abs(float(value))):
            mismatches.append(f"{name}: start {variables[name].start} != {value}")
    assert not mismatches, "model description vs oracle defaults:\n  " + "\n  ".join(mismatches)


def test_weight_norm_convention(fmu_path: Path) -> None:
    """Pins the timing of `<arm>.weight_norm`: the norm AFTER the Euler update of the same doStep.

    After the first doStep W(0) = 0 has been updated once, so 'before' would read 0 and 'after' reads
    h Theta M ||S|| |z_j| > 0 (the first inputs are chosen inside the NN domain, M = 1).
    """
    assert o.WEIGHT_NORM_AFTER_UPDATE
    run = run_both(fmu_path, mode=0, n_steps=3, seed=11)
    assert run.oracle[0]["left.switch_weight"] > 0 or run.oracle[0]["right.switch_weight"] > 0
    for step_fmu, step_oracle in zip(run.fmu, run.oracle):
        for arm in o.ARMS:
            got = np.array([step_fmu[f"{arm}.weight_norm[{k}]"] for k in (1, 2, 3)])
            after = step_oracle[f"_{arm}.weight_norm_after"]
            before = step_oracle[f"_{arm}.weight_norm_before"]
            assert np.max(np.abs(after - before)) > 1e-6 * np.max(after)  # the two readings are distinguishable
            np.testing.assert_allclose(got, after, rtol=RTOL, atol=ATOL * np.max(after))


@pytest.mark.parametrize(("mode", "n_steps"), [(0, 300), (1, 60), (2, 60)], ids=["gann", "u1", "u2"])
def test_fmu_matches_oracle(fmu_path: Path, mode: int, n_steps: int) -> None:
    run = run_both(fmu_path, mode=mode, n_steps=n_steps, seed=2017 + mode)
    m = np.array([[r[f"{arm}.switch_weight"] for arm in o.ARMS] for r in run.oracle]).ravel()
    n_one, n_partial, n_zero = int(np.sum(m == 1.0)), int(np.sum((m > 0) & (m < 1))), int(np.sum(m == 0.0))
    print(f"\n[mode {mode}] switch weights: {n_one} x M = 1, {n_partial} x 0 < M < 1, {n_zero} x M = 0")
    assert not any(r["outside_funnel"] for r in run.oracle), "inputs must keep e inside the funnel"
    if mode == 0:
        # the run must exercise all three branches of the switching and a nonzero network
        assert n_one >= 20 and n_partial >= 20 and n_zero >= 20
        assert run.oracle[-1]["left.weight_norm[1]"] > 0 and run.oracle[-1]["right.weight_norm[1]"] > 0
    compare(run, ["gann", "u1", "u2"][mode])


def test_funnel_time_counts_from_start_time(fmu_path: Path) -> None:
    """With startTime = 2 s the funnel (and everything depending on it) starts over at t - startTime = 0."""
    run = run_both(fmu_path, mode=0, n_steps=20, seed=5, start_time=2.0)
    compare(run, "gann, startTime 2 s")


def test_outside_funnel_is_clamped_flagged_and_finite(fmu_path: Path) -> None:
    """docs/model.md §5.4: once e leaves the funnel, P uses xi clamped to xi_max, outputs stay finite and
    outside_funnel is raised. The torque limit is lifted to the top of its declared range (tau_max =
    1e3 on both sides; a larger limit is not physical): the clamped P drives the torques to that
    limit, and the FMU agrees with the oracle on every output. The first step is
    inside the funnel (the FMU refuses an initial error outside the funnel, Theorem 1)."""
    tau_max = 1e3
    params = o.OracleParams(tau_max=np.full(3, tau_max))
    state = o.OracleState.initial(params)
    ctrl = Controller(fmu_path, reals={f"tau_max[{k}]": tau_max for k in (1, 2, 3)})
    run = Run(fmu=[], oracle=[])
    rng = np.random.default_rng(3)
    try:
        for k in range(8):
            t = k * H
            xd, xd_dot, xd_ddot = o.circle_reference(t)
            phi = o.funnel(params, t).phi
            # step 0 inside; then x and y beyond the lower bound, theta inside
            offset = rng.uniform(-0.3, 0.3, 3) * phi if k == 0 else np.array([-1.05, -1.2, 0.5]) * phi
            q = {a: o.inverse_kinematics(params.arm(a, "kin"), xd + offset, o.CENTRE_JOINTS[a]) for a in o.ARMS}
            qd = {a: rng.uniform(-0.3, 0.3, 3) for a in o.ARMS}
            inp = o.OracleInputs(q["left"], qd["left"], q["right"], qd["right"], xd, xd_dot, xd_ddot)
            run.fmu.append(ctrl.do_step(t, H, inp.fmu_values()))
            run.oracle.append(o.step(params, state, inp, t, H))
    finally:
        ctrl.close()
    assert [bool(r["outside_funnel"]) for r in run.fmu] == [False] + [True] * 7
    assert all(np.isfinite(r[name]) for r in run.fmu for name in REAL_OUTPUTS)
    assert max(abs(r["left.tau[1]"]) for r in run.oracle) > 100  # P with xi_max dominates the torque
    compare(run, "outside the funnel, tau_max 1e3")
