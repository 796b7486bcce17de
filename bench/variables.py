"""The variable table of an FMU: its model description's variables by name, with name resolution
that fails clearly (the nearest names as a hint)."""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.model_description import ModelDescription

TYPES = ("Real", "Integer", "Boolean")
"""FMI base types the bench handles; Integer and Boolean are stored as int32."""
DTYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}


class UnknownVariable(KeyError):
    """A name that the model description does not declare (or declares with another causality)."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


@dataclass(frozen=True)
class Variable:
    """One scalar variable of a model description."""

    name: str
    vr: int
    type: str
    causality: str
    start: str | None = None


class Variables:
    """Name -> variable table of one FMU, with name resolution that fails clearly."""

    def __init__(self, instance: str, variables: Iterable[Variable]):
        self.instance = instance
        self.by_name = {v.name: v for v in variables}

    def names(self, causality: str, type_: str | None = None) -> list[str]:
        """Names of the given causality (and type), in value-reference order."""
        found = [v for v in self.by_name.values() if v.causality == causality and type_ in (None, v.type)]
        return [v.name for v in sorted(found, key=lambda v: v.vr)]

    def resolve(self, names: Sequence[str], causality: str | Iterable[str]) -> list[Variable]:
        """The variables called `names`; `UnknownVariable` names the culprit and similar names."""
        allowed = {causality} if isinstance(causality, str) else set(causality)
        out = []
        for name in names:
            var = self.by_name.get(name)
            if var is None:
                close = difflib.get_close_matches(name, self.by_name, n=4)
                hint = f"; similar: {', '.join(close)}" if close else ""
                raise UnknownVariable(f"{self.instance}: no variable named {name!r}{hint}")
            if var.causality not in allowed:
                raise UnknownVariable(
                    f"{self.instance}: {name!r} is a {var.causality}, expected {' or '.join(sorted(allowed))}"
                )
            out.append(var)
        return out

    def start_values(self, causality: str = "parameter") -> dict[str, float]:
        """Start values (as numbers) of all variables of `causality`."""
        values = {}
        for name in self.names(causality):
            start = self.by_name[name].start
            if start is not None:
                values[name] = float({"true": 1, "false": 0}.get(start, start))
        return values


def _value_type(md: ModelDescription, type_: str) -> str:
    """The FMI base type a variable is read and written as: an FMI 2.0 Enumeration is an Integer (FMI 3.0
    keeps "Enumeration", read and written as Int64)."""
    return "Integer" if type_ == "Enumeration" and md.fmiVersion == "2.0" else type_


def read_variables(instance: str, fmu: Path | ModelDescription) -> Variables:
    """The variable table of an FMU (or of its parsed model description)."""
    md = fmu if isinstance(fmu, ModelDescription) else read_model_description(str(fmu))
    return Variables(
        instance,
        (Variable(v.name, v.valueReference, _value_type(md, v.type), v.causality, v.start) for v in md.modelVariables),
    )
