"""The variable table of an FMU: its model description's variables by name, with name resolution
that fails clearly (the nearest names as a hint).

`model_variables` is the one way the bench learns which parameters an FMU declares (for `--set`,
a SPEC, start values), and `did_you_mean` the one hint for a misspelt name.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.model_description import ModelDescription

from .models import PREFIXES
from .paths import description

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
    min: str | None = None
    """Declared minimum (the variable's own, else its type's), as written in the model description."""
    max: str | None = None
    unit: str | None = None
    items: tuple[tuple[str, int], ...] = ()
    """An Enumeration's items: (name, value)."""


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """The hint for a misspelt `name`: `; did you mean A or B?` with the closest of `known`, or ''."""
    close = difflib.get_close_matches(name, list(known), n=3)
    return f"; did you mean {' or '.join(close)}?" if close else ""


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
                raise UnknownVariable(f"{self.instance}: no variable named {name!r}{did_you_mean(name, self.by_name)}")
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


def read_variables(instance: str, fmu: Path | ModelDescription) -> Variables:
    """The variable table of an FMU (or of its parsed model description)."""
    md = fmu if isinstance(fmu, ModelDescription) else read_model_description(str(fmu))
    return Variables(instance, (variable_of(v, md.fmiVersion) for v in md.modelVariables))


def variable_of(v, fmi_version: str = "2.0") -> Variable:
    """A `Variable` of an fmpy ModelVariable of a model description of `fmi_version`: an FMI 2.0
    Enumeration is read and written as an Integer (FMI 3.0 keeps "Enumeration", read and written as
    Int64)."""
    declared = v.declaredType
    items = tuple((item.name, int(item.value)) for item in declared.items) if v.type == "Enumeration" and declared else ()
    low = v.min if v.min is not None else getattr(declared, "min", None)
    high = v.max if v.max is not None else getattr(declared, "max", None)
    type_ = "Integer" if v.type == "Enumeration" and fmi_version == "2.0" else v.type
    return Variable(v.name, v.valueReference, type_, v.causality, v.start, low, high, v.unit, items)


def model_variables(prefix: str, folder: Path | None = None) -> Variables:
    """The variable table of the FMU of instance `prefix` (`models.PREFIXES`), from its FMI 2.0 model
    description (`paths.description`: in `folder`, by default the FMU folder or, before the first build,
    the checkout's reviewed copy). FMI 3.0 runs take the same scalar names."""
    md = read_model_description(str(description(PREFIXES[prefix], folder)), validate=False)
    return read_variables(prefix, md)
