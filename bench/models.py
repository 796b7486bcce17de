"""The FMUs of the project, by model name and by the prefix that names their instance in the bench.

The prefix is the instance name of an FMU in a co-simulation, the first part of a `--set` or SPEC
parameter name (`plant.object.mass`) and of a recorded signal, and the component name in the SSP.
"""

from __future__ import annotations

PLANT = "BimanualPlant"
CONTROLLER = "GannController"
REFERENCE = "CircleReference"
MUJOCO_PLANT = "BimanualPlantMuJoCo"
"""BimanualPlant on MuJoCo with BimanualPlant's variables, FMI 2.0 only (docs/engines.md §2)."""

MODELS = (PLANT, CONTROLLER, REFERENCE)
"""The FMUs built from the Rust crates, for FMI 2.0 and 3.0."""
PREFIXES = {"plant": PLANT, "controller": CONTROLLER, "reference": REFERENCE}
"""Instance prefix -> model."""
PLANTS = {"rust": PLANT, "mujoco": MUJOCO_PLANT}
"""The plant FMUs by engine (`circle --plant`, a SPEC's `scenario.plant` names the model)."""
