"""How the plant and the controller are coupled: every input connected by name to its source."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .recording import Recorder
from .variables import UnknownVariable, Variables

REFERENCE = tuple(f"{base}[{k}]" for base in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3))
"""Controller inputs the master computes from the task, in the order of `Task.reference`."""


@dataclass(frozen=True)
class Coupling:
    """Where each input comes from. Names are equal on both sides of a connection."""

    controller_from_plant: list[str]
    controller_from_reference: list[str]
    plant_from_controller: list[str]


def couple(plant: Variables, controller: Variables) -> Coupling:
    """Connect every Real input by name; any input without a source raises `UnknownVariable`."""
    from_plant, from_reference = [], []
    plant_outputs = set(plant.names("output", "Real"))
    controller_outputs = set(controller.names("output", "Real"))
    for kind, vars_ in (("controller", controller), ("plant", plant)):
        other = [n for n in vars_.names("input") if vars_.by_name[n].type != "Real"]
        if other:
            raise UnknownVariable(f"{kind}: non-Real inputs are not coupled: {other}")
    for name in controller.names("input", "Real"):
        if name in REFERENCE:
            from_reference.append(name)
        elif name in plant_outputs:
            from_plant.append(name)
        else:
            raise UnknownVariable(f"controller input {name!r} has no source: no plant output and no reference of that name")
    missing = [n for n in plant.names("input", "Real") if n not in controller_outputs]
    if missing:
        raise UnknownVariable(f"plant inputs without a controller output of the same name: {missing}")
    return Coupling(from_plant, from_reference, plant.names("input", "Real"))


def _row_reader(slave, recorder: Recorder, fmu: str) -> Callable[[int], None]:
    """`read(k)`: the outputs of `slave` into row k of `recorder` (`Slave.row_reader`, or
    `read(rows)` for other objects with the Slave interface, such as the tests' fakes)."""
    if hasattr(slave, "row_reader"):
        return slave.row_reader({t: recorder.arrays[fmu, t] for t in recorder.outputs[fmu]})
    return lambda k: slave.read(recorder.rows(fmu, k))


def _row_writer(slave, names: Sequence[str], source: np.ndarray, columns: np.ndarray) -> Callable[[int], None]:
    """`write(k)`: the inputs `names` of `slave` from `source[k, columns]` (`Slave.row_writer`, or an
    input port for other objects with the Slave interface)."""
    if hasattr(slave, "row_writer"):
        return slave.row_writer(names, source, columns)
    port, cols = slave.input_port(names), np.asarray(columns, dtype=np.intp)

    def write(k: int) -> None:
        np.take(source[k], cols, out=port.values)
        port.push()

    return write


def check_shared_parameters(parameters: Mapping[str, float]) -> None:
    """Parameters that both FMUs declare under one name (the torque limits `tau_max[k]`) describe
    one physical quantity: raise ValueError, naming each, unless they have the same value."""
    differ = [
        f"{name} = {parameters['plant.' + name]:g} in the plant, {parameters[key]:g} in the controller"
        for key in parameters
        if key.startswith("controller.")
        and (name := key.removeprefix("controller.")) in {k.removeprefix("plant.") for k in parameters if k.startswith("plant.")}
        and parameters["plant." + name] != parameters[key]
    ]
    if differ:
        raise ValueError("parameters shared by both FMUs must agree: " + "; ".join(differ))
