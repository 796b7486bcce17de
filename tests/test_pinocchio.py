"""The arm dynamics and kinematics of the plant and kinematics crates against Pinocchio
(docs/engines.md §1).

Each arm is rebuilt as a Pinocchio model from the parameters in the model descriptions
(`bench.arms`): BimanualPlant's links, GannController's `kin.*` frames. The crates' numbers come
from the example `arm_dynamics` of the plant crate (not part of any FMU), which builds the arm with
`Plant::new` from the same link values. Compared at sampled states (q, q̇, τ), a quarter of them
with a joint within 1 mrad of a limit: M(q) (CRBA), C(q, q̇)q̇ (RNEA with q̈ = 0, no gravity),
q̈ (ABA), the object pose p_i(q) of (1) and the grasp point, and their Jacobians.

Tolerance: 1e-10 of the ∞-norm of Pinocchio's value (for the headings, of π). Both sides compute
in double precision; their different algorithms (Lagrangian sums here, spatial recursions there)
differ by round-off, about 1e-16 times the condition number of M (below 1e4 on these states) for
q̈, so 1e-10 leaves a margin of 100 over what round-off can produce. A parameter taken wrongly
(a sign, an offset, a centre of mass lateral instead of along) changes these quantities by more
than 1e-6 relative: the Baxter numbers have five to six significant digits.
"""

from __future__ import annotations

import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from bench import arms, sweep
from bench.paths import CHECKOUT, description
from bench.variables import read_variables

REPO = Path(__file__).resolve().parent.parent
TOLERANCE = 1e-10
STATES_NOMINAL = 2000
"""Per arm, on the nominal links."""
VARIANTS = 10
"""Per arm and kind of perturbation (the Monte-Carlo's inertia draws; random geometry)."""
STATES_VARIANT = 100


def pinocchio_arm(a: arms.Arm) -> tuple[pin.Model, int, int]:
    """The arm as a Pinocchio chain of three revolute joints about ±z (the signs s_k), links as
    bodies with their mass, centre of mass and z inertia (x and y inertias are never excited by
    joints about z: any positive value), and two frames on link 3: the object origin seen through
    the rigid grasp (1) and the grasp point."""
    model = pin.Model()
    model.gravity = pin.Motion.Zero()
    placement = pin.SE3(pin.utils.rotate("z", a.heading_offset), np.array([*a.base, 0.0]))
    parent = 0
    for k, (link, s) in enumerate(zip(a.links, a.signs)):
        joint = model.addJoint(parent, pin.JointModelRevoluteUnaligned(np.array([0.0, 0.0, s])), placement, f"j{k}")
        inertia = pin.Inertia(link.mass, np.array([link.com_along, link.com_lateral, 0.0]), np.eye(3) * link.inertia)
        model.appendBodyToJoint(joint, inertia, pin.SE3.Identity())
        placement = pin.SE3(np.eye(3), np.array([link.length, link.offset, 0.0]))
        parent = joint
    tip = placement.translation
    turn = pin.utils.rotate("z", -a.grip_heading)  # object frame in link 3's frame
    origin = tip - turn @ np.array([*a.grasp, 0.0])
    obj = model.addFrame(pin.Frame("object", parent, pin.SE3(turn, origin), pin.FrameType.OP_FRAME))
    grasp = model.addFrame(pin.Frame("grasp", parent, pin.SE3(np.eye(3), tip), pin.FrameType.OP_FRAME))
    return model, obj, grasp


@pytest.fixture(scope="module")
def crates():
    """`run(lines)`: the example's output lines for the given input lines, as arrays."""
    subprocess.run(["cargo", "build", "--release", "--locked", "--quiet", "-p", "plant", "--example", "arm_dynamics"],
                   cwd=REPO, check=True)
    exe = REPO / "target" / "release" / "examples" / "arm_dynamics"

    def run(lines: list[str]) -> np.ndarray:
        out = subprocess.run([exe], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
        return np.array([[float(w) for w in line.split()] for line in out.stdout.splitlines()])

    return run


@pytest.fixture(scope="module")
def nominal():
    plant = read_variables("plant", description("BimanualPlant")).start_values()
    controller = read_variables("controller", description("GannController")).start_values()
    return plant, arms.frames(controller)


def states(plant: dict[str, float], n: int, rng: np.random.Generator) -> np.ndarray:
    """n rows (q, q̇, τ): q over the joint range widened by 0.1 rad, in a quarter of the rows one
    joint within 1 mrad of a limit (either side); q̇ up to 1.5 x the speed limits, τ up to the torque limits."""
    lo = np.array([plant[f"limits.q_min[{k}]"] for k in (1, 2, 3)])
    hi = np.array([plant[f"limits.q_max[{k}]"] for k in (1, 2, 3)])
    qd_max = np.array([plant[f"limits.qd_max[{k}]"] for k in (1, 2, 3)])
    tau_max = np.array([plant[f"tau_max[{k}]"] for k in (1, 2, 3)])
    q = rng.uniform(lo - 0.1, hi + 0.1, (n, 3))
    near = np.arange(n) % 4 == 0
    joint = rng.integers(0, 3, n)
    limit = np.where(rng.random(n) < 0.5, lo[joint], hi[joint])
    q[near, joint[near]] = limit[near] + rng.uniform(-1e-3, 1e-3, near.sum())
    return np.hstack([q, rng.uniform(-1.5 * qd_max, 1.5 * qd_max, (n, 3)), rng.uniform(-tau_max, tau_max, (n, 3))])


def heading(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def wrapped(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def planar(jacobian: np.ndarray) -> np.ndarray:
    """Rows vx, vy, ωz of a 6 x 3 frame Jacobian (LOCAL_WORLD_ALIGNED)."""
    return jacobian[[0, 1, 5], :]


def worst_errors(a: arms.Arm, rows: np.ndarray, crates, oracle: arms.Arm | None = None) -> dict[str, float]:
    """Largest relative error of each compared quantity over `rows` (see the module docstring)
    between the crates' arm `a` and Pinocchio's arm `oracle` (default: the same arm)."""
    side = arms.SIDES.index(a.side)
    link_values = " ".join(repr(v) for link in a.links for v in link.values())
    out = crates([f"{side} {link_values} " + " ".join(repr(float(v)) for v in r) for r in rows])
    model, obj, grasp = pinocchio_arm(a if oracle is None else oracle)
    data = model.createData()
    worst: dict[str, float] = {}

    def record(name: str, got: np.ndarray, want: np.ndarray, scale: float | None = None) -> None:
        err = np.max(np.abs(got - want)) / (scale if scale is not None else np.max(np.abs(want)))
        worst[name] = max(worst.get(name, 0.0), float(err))

    for r, o in zip(rows, out):
        q, v, tau = r[:3], r[3:6], r[6:]
        m = pin.crba(model, data, q)
        record("M", o[0:9].reshape(3, 3), np.triu(m) + np.triu(m, 1).T)
        record("Cqd", o[9:12], pin.rnea(model, data, q, v, np.zeros(3)))
        record("qdd (ABA)", o[12:15], pin.aba(model, data, q, v, tau))
        pin.framesForwardKinematics(model, data, q)
        pose = data.oMf[obj]
        record("object position", o[15:17], pose.translation[:2])
        record("object heading", wrapped(o[17:18] - heading(pose.rotation)), np.zeros(1), np.pi)
        record("object Jacobian", o[18:27].reshape(3, 3),
               planar(pin.computeFrameJacobian(model, data, q, obj, pin.LOCAL_WORLD_ALIGNED)))
        record("grasp point", o[27:29], data.oMf[grasp].translation[:2])
        record("grasp Jacobian", o[29:38].reshape(3, 3),
               planar(pin.computeFrameJacobian(model, data, q, grasp, pin.LOCAL_WORLD_ALIGNED)))
    return worst


def assert_within(worst: dict[str, float], what: str) -> None:
    bad = {k: v for k, v in worst.items() if not v <= TOLERANCE}
    assert not bad, f"{what}: relative errors above {TOLERANCE:g}: {bad}"


@pytest.mark.parametrize("side", arms.SIDES)
def test_nominal_arm_matches_pinocchio(side, nominal, crates):
    plant, controller = nominal
    a = arms.arms(plant, controller)[arms.SIDES.index(side)]
    worst = worst_errors(a, states(plant, STATES_NOMINAL, np.random.default_rng([29, len(side)])), crates)
    print(side, {k: f"{v:.1e}" for k, v in worst.items()})
    assert_within(worst, f"{side} arm")


def study_links() -> list[dict[str, float]]:
    """Link parameters of the first draws of the Monte-Carlo study (masses and inertias scaled)."""
    spec = tomllib.loads((CHECKOUT / "studies" / "monte_carlo.toml").read_text())
    spec["draws"] = VARIANTS
    return [{k: v for k, v in d.plant.items() if ".link" in k} for d in sweep.draws(sweep.load_spec(spec))]


def geometry_links(plant: dict[str, float], rng: np.random.Generator) -> list[dict[str, float]]:
    """Random link geometry: lengths, offsets and centres of mass each x0.8-1.2 (offsets and lateral
    centres of mass also ±5 mm, so the zero ones change too), masses and inertias x0.5-2."""
    out = []
    for _ in range(VARIANTS):
        draw = {}
        for side in arms.SIDES:
            for k in (1, 2, 3):
                for f in arms.LINK_FIELDS:
                    name = f"{side}.link{k}.{f}"
                    spread = (0.5, 2.0) if f in ("mass", "inertia") else (0.8, 1.2)
                    draw[name] = plant[name] * rng.uniform(*spread)
                    if f in ("offset", "com_lateral"):
                        draw[name] += rng.uniform(-5e-3, 5e-3)
        out.append(draw)
    return out


@pytest.mark.parametrize("kind", ["monte_carlo", "geometry"])
def test_perturbed_arms_match_perturbed_pinocchio(kind, nominal, crates):
    """A perturbed plant matches Pinocchio built from the same perturbed parameters."""
    plant, controller = nominal
    rng = np.random.default_rng([29, 3])
    variants = study_links() if kind == "monte_carlo" else geometry_links(plant, rng)
    changed = [name for name in variants[0] if variants[0][name] != plant[name]]
    assert changed, "the variants change no link parameter"
    worst: dict[str, float] = {}
    for links in variants:
        for a in arms.arms({**plant, **links}, controller):
            for k, v in worst_errors(a, states(plant, STATES_VARIANT, rng), crates).items():
                worst[k] = max(worst.get(k, 0.0), v)
    print(kind, {k: f"{v:.1e}" for k, v in worst.items()})
    assert_within(worst, f"{kind} variants")


def test_a_wrong_parameter_is_seen(nominal, crates):
    """Negative control: Pinocchio built with left link 3's lateral centre of mass off by 1 µm (of
    6.5 mm) disagrees with the crates beyond the tolerance, so the comparison can fail."""
    plant, controller = nominal
    wrong = {**plant, "left.link3.com_lateral": plant["left.link3.com_lateral"] + 1e-6}
    worst = worst_errors(arms.arms(plant, controller)[0], states(plant, 50, np.random.default_rng([29, 4])), crates,
                         oracle=arms.arms(wrong, controller)[0])
    assert worst["qdd (ABA)"] > 100 * TOLERANCE and worst["M"] > 100 * TOLERANCE, worst
