"""BimanualPlant through fmpy: initial pose, rest, initial acceleration, squeeze, bad input.

The expectations are computed here from docs/model.md §2–§4 (numpy, finite differences of an
independent forward kinematics in tests/oracle.py), not from the Rust code.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np
import oracle
import pytest

from bench.fmi2_binding import Slave
from bench.paths import FMU_DIR
from bench.slave import FMUError

PLANT_FMU = FMU_DIR / "BimanualPlant.fmu"
X0 = np.array([0.55, 0.2, 0.2])
ARMS = {"left": oracle.LEFT, "right": oracle.RIGHT}

# docs/model.md §2, lumped links: mass (kg), COM (along, lateral) from the proximal axis (m), Izz (kg m^2).
LINK_MASS = (13.24024, 4.31891, 2.15237)
LINK_IZZ = (0.367794, 0.076794, 0.011053)
LINK_COM = {"left": ((0.15579, 0.0), (0.13900, 0.0), (0.08619, -0.00651)),
            "right": ((0.15579, 0.0), (0.13900, 0.0), (0.08619, 0.00651))}


@pytest.fixture
def plant() -> Iterator[Slave]:
    if not PLANT_FMU.exists():
        pytest.fail(f"{PLANT_FMU} missing: run ./run build")
    slave = Slave(PLANT_FMU, "plant")
    yield slave
    slave.free()


def start(slave: Slave, parameters: Mapping[str, float] | None = None) -> None:
    slave.setup_experiment(0.0, None)
    if parameters:
        slave.set_parameters(parameters)
    slave.enter_initialization_mode()
    slave.exit_initialization_mode()


def outputs(slave: Slave) -> dict[str, float]:
    rows = {t: np.zeros(len(n), dtype=np.float64 if t == "Real" else np.int32) for t, n in slave.outputs.items()}
    slave.read(rows)
    return dict(zip(slave.outputs["Real"], rows["Real"]))


def vec(out: Mapping[str, float], name: str) -> np.ndarray:
    return np.array([out[f"{name}[{k}]"] for k in (1, 2, 3)])


def pose(out: Mapping[str, float]) -> np.ndarray:
    return np.array([out["object.x"], out["object.y"], out["object.theta"]])


def set_torques(slave: Slave, tau: Mapping[str, np.ndarray]) -> None:
    port = slave.input_port([f"{arm}.tau[{k}]" for arm in ARMS for k in (1, 2, 3)])
    port.values[:] = np.concatenate([tau["left"], tau["right"]])
    port.push()


def mass_matrix(arm: str, q: np.ndarray, scale: Mapping[str, float] | None = None) -> np.ndarray:
    """M(q) = sum_k m_k Jv_k^T Jv_k + I_k Jw_k^T Jw_k, Jv by central differences of the COM positions;
    `scale` multiplies the Baxter link data of docs/model.md §2 per field ("mass", "com_along", "com_lateral", "inertia")."""
    kin = ARMS[arm]
    f = {"mass": 1.0, "com_along": 1.0, "com_lateral": 1.0, "inertia": 1.0, **(scale or {})}
    a = kin.heading_matrix()

    def com(qq: np.ndarray, k: int) -> np.ndarray:
        psi = kin.heading_offset + a @ qq
        p = np.array(kin.base, float)
        for j in range(k):
            p = p + oracle.rot(psi[j]) @ np.array((kin.link1, kin.link2)[j])
        along, lateral = LINK_COM[arm][k]
        return p + oracle.rot(psi[k]) @ np.array((f["com_along"] * along, f["com_lateral"] * lateral))

    h = 1e-6
    m = np.zeros((3, 3))
    for k in range(3):
        jv = np.column_stack([(com(q + h * e, k) - com(q - h * e, k)) / (2 * h) for e in np.eye(3)])
        jw = a[k : k + 1]
        m += f["mass"] * LINK_MASS[k] * jv.T @ jv + f["inertia"] * LINK_IZZ[k] * jw.T @ jw
    return m


def test_initializes_at_ik_pose_undeflected(plant: Slave) -> None:
    start(plant)
    out = outputs(plant)
    assert np.allclose(pose(out), X0, atol=1e-12)
    for arm, kin in ARMS.items():
        q = vec(out, f"{arm}.q")
        assert np.allclose(oracle.object_pose(kin, q), X0, atol=1e-12), arm
        assert q[1] > 0, "elbow branch of docs/model.md §2"
        assert np.all(vec(out, f"{arm}.qd") == 0)
        assert np.allclose(vec(out, f"{arm}.f"), 0, atol=1e-9)
    assert out["energy"] == pytest.approx(0, abs=1e-12)


def test_rest_stays_put_for_5_s(plant: Slave) -> None:
    """Zero torque from rest: an exact equilibrium, so the drift bound is round-off, 1e-12."""
    start(plant)
    before = outputs(plant)
    for k in range(5000):
        plant.do_step(k * 1e-3, 1e-3)
    after = outputs(plant)
    drift = max(abs(after[n] - before[n]) for n in before)
    assert drift < 1e-12, f"drift {drift:g} over 5 s"


# Link parameters changed through the FMU (per field, both arms, all links): the plant's mass
# matrix must follow them.
LINK_SCALES = [{}, {"mass": 1.3, "com_along": 0.8, "com_lateral": 1.5, "inertia": 0.7}]


@pytest.mark.parametrize("scale", LINK_SCALES, ids=["baxter", "scaled-links"])
def test_constant_torque_gives_spec_initial_acceleration(plant: Slave, scale: dict[str, float]) -> None:
    """From rest and undeflected, q̈(0) = M(q0)^-1 τ; measured as q̇(h)/h over a 10 µs step.
    Friction and grasp damping are off (both act at first order in h); the grasp spring acts at
    O(h²): about k |J| q̈ h² / 2 ≈ 1e-7 N·m here, far below the 1e-4 relative tolerance."""
    parameters = {f"friction.{kind}[{k}]": 0.0 for kind in ("viscous", "coulomb") for k in (1, 2, 3)}
    parameters.update({"grasp.d_lin": 0.0, "grasp.d_rot": 0.0})
    parameters.update({f"{arm}.link{k + 1}.{field}": factor * value
                       for arm in ARMS for k in range(3) for field, factor in scale.items()
                       for value in [{"mass": LINK_MASS[k], "inertia": LINK_IZZ[k],
                                      "com_along": LINK_COM[arm][k][0], "com_lateral": LINK_COM[arm][k][1]}[field]]})
    start(plant, parameters)
    q0 = {arm: vec(outputs(plant), f"{arm}.q") for arm in ARMS}
    tau = {"left": np.array([3.0, -2.0, 0.5]), "right": np.array([-2.5, 1.5, -0.4])}
    set_torques(plant, tau)
    h = 1e-5
    plant.do_step(0.0, h)
    out = outputs(plant)
    for arm in ARMS:
        expected = np.linalg.solve(mass_matrix(arm, q0[arm], scale), tau[arm])
        measured = vec(out, f"{arm}.qd") / h
        assert np.allclose(measured, expected, rtol=1e-4, atol=1e-6 * np.abs(expected).max()), (arm, measured, expected)


def test_constant_squeeze_settles_to_internal_force(plant: Slave) -> None:
    """τ_i = −J_iᵀ f_di with f_d = (0, ±3, 0): the grasp settles to f_1 ≈ (0, 3, 0).
    Coulomb friction is smooth (tanh), so it holds nothing at rest and the squeeze is reached
    up to the settling residual after 3 s; bound 1 % of |f_d|."""
    start(plant)
    out = outputs(plant)
    fd = {"left": np.array([0.0, 3.0, 0.0]), "right": np.array([0.0, -3.0, 0.0])}
    tau = {arm: -oracle.jacobian(kin, vec(out, f"{arm}.q")).T @ fd[arm] for arm, kin in ARMS.items()}
    set_torques(plant, tau)
    for k in range(3000):
        plant.do_step(k * 1e-3, 1e-3)
    out = outputs(plant)
    f1 = vec(out, "left.f")
    assert np.allclose(f1, fd["left"], atol=0.03), f1
    assert np.allclose(vec(out, "right.f"), -f1)
    assert np.allclose(vec(out, "left.tau_applied"), tau["left"])


QD_MAX = np.array([1.5, 1.5, 4.0])


def elbow_excursion(parameters: Mapping[str, float]) -> tuple[float, float]:
    """Lowest left elbow angle, and the largest speed of a left joint above its limit (URDF:
    1.5, 1.5, 4.0 rad/s), over 2 s under −20 N·m on both elbows."""
    plant = Slave(PLANT_FMU, "plant-limits")
    try:
        start(plant, parameters)
        set_torques(plant, {arm: np.array([0.0, -20.0, 0.0]) for arm in ARMS})
        lowest, fastest = np.inf, 0.0
        for k in range(2000):
            plant.do_step(k * 1e-3, 1e-3)
            out = outputs(plant)
            lowest = min(lowest, out["left.q[2]"])
            fastest = max(fastest, (np.abs(vec(out, "left.qd")) - QD_MAX).max())
        return lowest, fastest
    finally:
        plant.free()


def test_joint_limits_are_off_by_default_and_act_when_on() -> None:
    """The elbow's lower limit is −0.05 rad (URDF). Off (default), −20 N·m drives the elbow far
    past it and the joints far above their speed limits; with the stop the elbow stays within
    0.1 rad of the limit (impact; the static penetration is 2 mrad), with the speed brake every
    joint within 0.5 rad/s of its limit (the brake absorbs the 20 N·m and the grasp's and the
    other joints' reactions at 100 N·m·s/rad)."""
    lowest, excess = elbow_excursion({})
    assert lowest < -1.0 and excess > 5.0, (lowest, excess)
    lowest, _ = elbow_excursion({"limits.position": True})
    assert -0.15 < lowest < -0.05, lowest
    _, excess = elbow_excursion({"limits.velocity": True})
    assert 0.0 < excess < 0.5, excess


def test_nan_torque_is_rejected_and_state_kept(plant: Slave) -> None:
    start(plant)
    plant.do_step(0.0, 1e-3)
    before = outputs(plant)
    port = plant.input_port(["left.tau[2]"])
    port.values[:] = np.nan
    with pytest.raises(FMUError) as err:
        port.push()
    assert "left.tau[2]" in str(err.value) and "nan" in str(err.value).lower()
    assert outputs(plant) == before
    plant.do_step(1e-3, 1e-3)  # still usable


@pytest.mark.parametrize("name", ["grasp.k_lin", "object.mass"])
def test_negative_parameter_is_named(plant: Slave, name: str) -> None:
    plant.setup_experiment(0.0, None)
    with pytest.raises(FMUError) as err:
        plant.set_parameters({name: -1.0})
    assert name in str(err.value)


@pytest.mark.parametrize("name", ["grasp.k_lin", "object.mass", "object.inertia", "right.link2.mass", "left.link3.inertia",
                                  "left.link1.length"])
def test_zero_parameter_is_refused_on_set(plant: Slave, name: str) -> None:
    plant.setup_experiment(0.0, None)
    with pytest.raises(FMUError) as err:
        plant.set_parameters({name: 0.0})
    assert name in str(err.value) and "below its minimum" in str(err.value)


def test_unreachable_initial_pose_is_reported(plant: Slave) -> None:
    plant.setup_experiment(0.0, None)
    plant.set_parameters({"object.x0": 1.6})
    plant.enter_initialization_mode()
    with pytest.raises(FMUError) as err:
        plant.exit_initialization_mode()
    assert "not reachable" in str(err.value) and "1.6" in str(err.value)
