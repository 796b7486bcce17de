"""The two arms as numbers, read from the FMUs' model descriptions, for the engines that rebuild the
plant from them: Pinocchio in the tests and MuJoCo in `bench.mujoco_plant` (docs/engines.md).

The links (length, offset, mass, centre of mass, inertia) are BimanualPlant's parameters
`{left,right}.link{1,2,3}.*`, given as a mapping of parameter names to values (start values, or a
draw of a study). The fixed frames, which the plant does not expose, are GannController's nominal
kinematics `kin.*`: the s0 axis (`base`), the heading of link 1 at s0 = 0 (`heading_offset`), the
grasp point in the object frame (`grasp`) and the gripper's heading relative to the object
(`grip_heading`); the plant's arms are built from the same Baxter data (docs/model.md §2), and the
Pinocchio test checks that the two agree. The joints' turning senses are the table of
docs/model.md §2: ψ1 = ψ0 + s0, then ψ2 = ψ1 − e1, ψ3 = ψ2 − w1 for the left arm and + for the right.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

SIDES = ("left", "right")
LINK_FIELDS = ("length", "offset", "mass", "com_along", "com_lateral", "inertia")
"""A link's parameters `<side>.link<k>.*`, in the order of the plant crate's table `plant::PARAMS`."""
JOINT_SIGNS = {"left": (1.0, -1.0, -1.0), "right": (1.0, 1.0, 1.0)}
"""s_k of ψ_k = ψ0 + Σ_{j≤k} s_j q_j (docs/model.md §2)."""


@dataclass(frozen=True)
class Link:
    length: float
    offset: float
    mass: float
    com_along: float
    com_lateral: float
    inertia: float

    def values(self) -> tuple[float, ...]:
        """The six numbers in the order of `LINK_FIELDS`."""
        return tuple(getattr(self, f) for f in LINK_FIELDS)


@dataclass(frozen=True)
class Arm:
    side: str
    base: tuple[float, float]
    heading_offset: float
    signs: tuple[float, float, float]
    links: tuple[Link, Link, Link]
    grasp: tuple[float, float]
    grip_heading: float


def frames(controller: Mapping[str, float]) -> dict[str, dict[str, float]]:
    """Per side, the fixed frames of the arm from GannController's `kin.*` parameter values."""
    return {
        side: {name: controller[f"kin.{side}.{name}"] for name in
               ("base[1]", "base[2]", "heading_offset", "grasp[1]", "grasp[2]", "grip_heading")}
        for side in SIDES
    }


def arm(side: str, plant: Mapping[str, float], frame: Mapping[str, float]) -> Arm:
    """Arm `side` from BimanualPlant's link parameter values `plant` and its fixed frames `frame`."""
    links = tuple(Link(*(float(plant[f"{side}.link{k}.{f}"]) for f in LINK_FIELDS)) for k in (1, 2, 3))
    return Arm(
        side=side,
        base=(frame["base[1]"], frame["base[2]"]),
        heading_offset=frame["heading_offset"],
        signs=JOINT_SIGNS[side],
        links=links,
        grasp=(frame["grasp[1]"], frame["grasp[2]"]),
        grip_heading=frame["grip_heading"],
    )


def arms(plant: Mapping[str, float], frame: Mapping[str, Mapping[str, float]]) -> tuple[Arm, Arm]:
    """Both arms from the plant's parameter values and the fixed frames of `frames`."""
    return arm("left", plant, frame["left"]), arm("right", plant, frame["right"])
