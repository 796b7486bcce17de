"""Parameter overrides from the command line: `--set plant.NAME=VALUE` (or `controller.`, `reference.`).

Each name is checked against the model description of its FMU (FMI 2.0 scalar names, which the
FMI 3.0 binding takes as well); only parameters (causality `parameter`, fixed or tunable) may be
set. The value is parsed by the variable's type and checked against its declared range.

What the values replace: the FMUs' start values and the task's defaults (the reference circle of
eq. (45), docs/model.md §6, and the object's initial pose and velocity). What a command varies
itself from run to run (modes, profiles, communication steps, plant variants, Monte-Carlo draws) is
applied on top of them.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from .models import PREFIXES
from .scenarios import SHAPES, Circle, Scenario, reference_parameters
from .variables import Variable, Variables, did_you_mean, model_variables

INITIAL_POSE = {"object.x0": ("x0", 0), "object.y0": ("x0", 1), "object.theta0": ("x0", 2),
                "object.vx0": ("v0", 0), "object.vy0": ("v0", 1), "object.omega0": ("v0", 2)}
"""Plant parameters that are fields of the scenario (its initial object pose and velocity)."""
CHOSEN_BY_COMMAND = {"controller.mode": "the commands choose the controller variant (circle: --modes)"}


class OverrideError(ValueError):
    """A `--set` that names no parameter, or whose value does not fit the parameter."""


@dataclass(frozen=True)
class Overrides:
    """Checked values by FMU: `plant`, `controller`, `reference` (parameter name -> value)."""

    plant: dict[str, float | int | bool] = field(default_factory=dict)
    controller: dict[str, float | int | bool] = field(default_factory=dict)
    reference: dict[str, float | int | bool] = field(default_factory=dict)

    def apply(self, scenario: Scenario) -> Scenario:
        """`scenario` with these values under its own parameter overrides (see the module docstring)."""
        pose = {"x0": list(scenario.x0), "v0": list(scenario.v0)}
        plant = {}
        for name, value in self.plant.items():
            if name in INITIAL_POSE:
                key, k = INITIAL_POSE[name]
                pose[key][k] = float(value)
            else:
                plant[name] = value
        task = scenario.task
        if self.reference:
            if not isinstance(task, Circle):
                raise OverrideError(f"reference parameters need the circle task (the scenario has {type(task).__name__})")
            p = {**reference_parameters(task), **self.reference}
            task = Circle(centre=(p["centre.x"], p["centre.y"]), amplitude=(p["amplitude.x"], p["amplitude.y"]),
                          period=p["period"], theta=p["heading"])
        return dataclasses.replace(
            scenario, task=task, x0=tuple(pose["x0"]), v0=tuple(pose["v0"]),
            plant_params={**plant, **scenario.plant_params},
            controller_params={**self.controller, **scenario.controller_params})


NO_OVERRIDES = Overrides()
"""No `--set`: the FMUs' start values and the task's defaults."""


def split(text: str) -> tuple[str, str, str]:
    """`fmu.NAME=VALUE` -> (fmu, NAME, VALUE text); OverrideError if the form is wrong."""
    name, sep, value = text.partition("=")
    prefix, dot, rest = name.strip().partition(".")
    if not sep or not value.strip():
        raise OverrideError(f"{text!r} is not of the form NAME=VALUE (e.g. plant.object.mass=0.3)")
    if not dot or prefix not in PREFIXES or not rest:
        raise OverrideError(f"{name.strip()!r} must start with one of {', '.join(p + '.' for p in PREFIXES)}")
    return prefix, rest, value.strip()


def _number(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def parse_value(name: str, variable: Variable, text: str) -> float | int | bool:
    """`text` as a value of `variable`, within its declared range."""
    items = dict(variable.items)
    kind = "Enumeration" if items else variable.type  # an FMI 2.0 Enumeration is read and written as an Integer
    try:
        if kind == "Boolean":
            return {"true": True, "1": True, "false": False, "0": False}[text.lower()]
        value: float | int = items[text] if text in items else int(text) if kind in ("Integer", "Enumeration") \
            else _number(text)
    except (KeyError, ValueError):
        what = {"Boolean": "true or false", "Integer": "a whole number", "Enumeration": "an item of its enumeration"}
        raise OverrideError(f"{name} needs {what.get(kind, 'a finite number')} (got {text!r})") from None
    if items and value not in items.values():
        raise OverrideError(f"{name} = {text} is no item of its enumeration "
                            f"({', '.join(f'{v} {n}' for n, v in items.items())})")
    low, high = variable.min, variable.max
    if (low is not None and value < float(low)) or (high is not None and value > float(high)):
        unit = f" {variable.unit}" if variable.unit else ""
        raise OverrideError(f"{name} = {text} is outside its range [{low if low is not None else '-inf'}, "
                            f"{high if high is not None else 'inf'}]{unit}")
    return value


def parse(assignments: Iterable[str], fmu_dir: Path | None = None) -> Overrides:
    """Check `fmu.NAME=VALUE` assignments against the model descriptions of the FMI 2.0 FMUs in
    `fmu_dir` (default: the FMU folder of `bench.paths`); OverrideError names the first bad one."""
    values: dict[str, dict[str, float | int | bool]] = {prefix: {} for prefix in PREFIXES}
    tables: dict[str, Variables] = {}
    for text in assignments:
        prefix, name, raw = split(text)
        full = f"{prefix}.{name}"
        if full in CHOSEN_BY_COMMAND:
            raise OverrideError(f"{full} cannot be set: {CHOSEN_BY_COMMAND[full]}")
        if prefix not in tables:
            tables[prefix] = model_variables(prefix, fmu_dir)
        table = tables[prefix]
        variable = table.by_name.get(name)
        if variable is None:
            hint = did_you_mean(full, (f"{prefix}.{n}" for n in table.names("parameter")))
            raise OverrideError(f"{PREFIXES[prefix]} has no parameter {name!r}{hint}")
        if variable.causality != "parameter":
            raise OverrideError(f"{full} has causality {variable.causality}: only parameters can be set")
        value = parse_value(full, variable, raw)
        if prefix == "reference" and name == "shape" and value != SHAPES["circle"]:
            raise OverrideError(f"{full} = {raw}: the bench feeds the controller the circle of eq. (45) only")
        values[prefix][name] = value
    return Overrides(**values)
