"""The FMU BimanualPlantMuJoCo (docs/engines.md §2): `bench.mujoco_plant` as an FMI 2.0 co-simulation
slave through pythonfmu, with BimanualPlant's variables (names, units, start values, causalities;
read from its model description, which the FMU carries as `resources/BimanualPlant.xml`), so a
master wires it by name in BimanualPlant's place.

This script is the FMU's slave module: it runs in the FMU's resources folder beside `arms.py` and
`mujoco_plant.py` (imported as top-level modules) and `frames.json` (the arms' fixed frames, written
by `bench.package` from GannController's `kin.*`). `bench.package` builds the FMU from it.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import arms
import mujoco_plant
import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real

TYPES = {"Real": (Real, float), "Boolean": (Boolean, lambda s: s == "true"), "Integer": (Integer, int)}


class BimanualPlantMuJoCo(Fmi2Slave):
    description = "BimanualPlant on MuJoCo: the same two planar Baxter arms and object, grasped by soft welds"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        resources = Path(self.resources)
        self.values: dict[str, float | bool | int] = {}
        self.kinds: dict[str, str] = {}
        self.frames = json.loads((resources / "frames.json").read_text())
        for v in ET.parse(resources / "BimanualPlant.xml").getroot().iter("ScalarVariable"):
            kind = next(iter(v))
            cls, parse = TYPES[kind.tag]
            name = v.get("name")
            self.kinds[name] = v.get("causality")
            if "start" in kind.attrib:
                self.values[name] = parse(kind.get("start"))
            else:
                self.values[name] = parse("false") if kind.tag == "Boolean" else 0.0
            initial = v.get("initial")
            self.register_variable(cls(
                name,
                causality=Fmi2Causality[v.get("causality")],
                variability=Fmi2Variability[v.get("variability", "continuous")],
                initial=Fmi2Initial[initial] if initial else None,
                getter=lambda n=name: self.values[n],
                setter=lambda x, n=name: self.values.__setitem__(n, x),
            ))
        self.plant: mujoco_plant.MuJoCoPlant | None = None

    def exit_initialization_mode(self):
        p = {k: float(v) for k, v in self.values.items() if self.kinds[k] == "parameter"}
        self.plant = mujoco_plant.MuJoCoPlant(arms.arms(p, self.frames), p)
        self.write_outputs()

    def torques(self) -> np.ndarray:
        return np.array([self.values[f"{side}.tau[{k}]"] for side in mujoco_plant.SIDES for k in (1, 2, 3)])

    def write_outputs(self) -> None:
        plant, data = self.plant, self.plant.data
        q = data.qpos[:6].copy()
        if self.values["encoder.quantize"]:
            tick = 2 * np.pi / 2 ** min(int(self.values["encoder.bits"]), 31)
            q = np.round(q / tick) * tick
        applied, f1 = plant.applied(self.torques()), plant.internal_force()
        for i, side in enumerate(mujoco_plant.SIDES):
            for k in range(3):
                self.values[f"{side}.q[{k + 1}]"] = float(q[3 * i + k])
                self.values[f"{side}.qd[{k + 1}]"] = float(data.qvel[3 * i + k])
                self.values[f"{side}.tau_applied[{k + 1}]"] = float(applied[3 * i + k])
                self.values[f"{side}.f[{k + 1}]"] = float(f1[k] if i == 0 else -f1[k])
        for k, name in enumerate(("x", "y", "theta")):
            self.values[f"object.{name}"] = float(data.qpos[6 + k])
        for k, name in enumerate(("vx", "vy", "omega")):
            self.values[f"object.{name}"] = float(data.qvel[6 + k])
        self.values["energy"] = plant.energy()

    def do_step(self, current_time, step_size):
        self.plant.step(self.torques(), step_size)
        if not np.all(np.isfinite(self.plant.data.qpos)):
            self.log(f"the MuJoCo state became non-finite in the step from t = {current_time} s")
            return False
        self.write_outputs()
        return True
