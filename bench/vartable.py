"""`./run vartable`: the variable tables of the FMUs as docs/variables.md.

Read from modeldescription/*.xml (themselves generated from the Rust variable tables), so the
document cannot drift from the FMUs: tests/test_tools.py checks that the file is current.
Vectors `name[1..n]` are collapsed into one row; where the components' descriptions differ
word by word, the differing words are joined with '/'. The paper symbol of each group comes
from `modeldescription/<model>.symbols` where the model crate's parameter table writes one (a test keeps it
current), else from `SYMBOLS` below (a new variable without a symbol is an error, on purpose).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from fmpy import read_model_description

from .models import MODELS
from .paths import ROOT

SOURCE = ROOT / "modeldescription"
TARGET = ROOT / "docs" / "variables.md"

# Paper symbol per input and output (the parameters' symbols are their tables'), keyed by "<model>:<name without [k]>" with the arm replaced by "{arm}";
# "{i}" becomes the paper's arm index (left = 1, right = 2). "-" = not a symbol of the paper.
SYMBOLS = {
    # BimanualPlant
    "BimanualPlant:{arm}.tau": "τ_{i}, eq. (2) (commanded)",
    "BimanualPlant:{arm}.q": "q_{i}",
    "BimanualPlant:{arm}.qd": "q̇_{i}",
    "BimanualPlant:object.x": "x (1st component of the object pose x)",
    "BimanualPlant:object.y": "x (2nd component)",
    "BimanualPlant:object.theta": "x (3rd component, θ)",
    "BimanualPlant:object.vx": "ẋ (1st component)",
    "BimanualPlant:object.vy": "ẋ (2nd component)",
    "BimanualPlant:object.omega": "ẋ (3rd component, θ̇)",
    "BimanualPlant:{arm}.f": "f_{i}, eq. (5)",
    "BimanualPlant:{arm}.tau_applied": "τ_{i} after the torque limit",
    "BimanualPlant:energy": "-",
    # GannController
    "GannController:{arm}.q": "q_{i}",
    "GannController:{arm}.qd": "q̇_{i}",
    "GannController:xd": "x_d, eq. (45)",
    "GannController:xd_dot": "ẋ_d",
    "GannController:xd_ddot": "ẍ_d",
    "GannController:{arm}.tau": "τ_{i}, eq. (32)",
    "GannController:e": "e, eq. (8)",
    "GannController:bound_lower": "φ_a,k = -β_1k φ_k, eq. (9)",
    "GannController:bound_upper": "φ_b,k = β_2k φ_k, eq. (9)",
    "GannController:xi": "ξ_k, eqs. (10)-(11)",
    "GannController:xhat": "x̂ (x from the kinematics (1))",
    "GannController:{arm}.switch_weight": "M_{i}, eq. (30)",
    "GannController:{arm}.weight_norm": "‖Ŵ_{i},j‖, eq. (34)",
    "GannController:outside_funnel": "ξ_k ≥ 1",
    "GannController:{arm}.saturated": "-",
    "GannController:{arm}.outside_nn_domain": "M_{i} < 1",
    "GannController:{arm}.near_singular": "J_{i}^+ of eq. (19)",
    "GannController:object.x": "x_m (1st component of the measured pose)",
    "GannController:object.y": "x_m (2nd component)",
    "GannController:object.theta": "x_m (3rd component, θ)",
    "GannController:funnel.relaxation": "r_k = φ_k(t − λ) − φ_k(t)",
    "GannController:funnel.relaxing": "λ̇ = 1 (saturated)",
    "GannController:{arm}.f": "F_oe,{i} (measured), eq. (5)",
    "GannController:force.correction": "u (internal-force loop)",
    "GannController:force.active": "- (f̃ from a measurement)",
    # CircleReference
    "CircleReference:xd": "x_d, eq. (45)",
    "CircleReference:xd_dot": "ẋ_d",
    "CircleReference:xd_ddot": "ẍ_d",
}
ARMS = {"left": "1", "right": "2"}
CAUSALITIES = ("input", "output", "parameter")
_INDEX = re.compile(r"^(.*)\[(\d+)\]$")
_TOKENS = re.compile(r"\w+|\s+|[^\w\s]")


@dataclass
class Group:
    """One scalar or one vector `base[1..n]` of equal causality and type."""

    base: str
    causality: str
    type: str
    names: list[str]
    units: list[str]
    starts: list[str | None]
    descriptions: list[str]


def groups(xml: Path) -> list[Group]:
    md = read_model_description(str(xml), validate=False)
    out: list[Group] = []
    by_key: dict[tuple[str, str, str], Group] = {}
    for v in md.modelVariables:
        m = _INDEX.match(v.name)
        base = m.group(1) if m else v.name
        key = (base, v.causality, v.type)
        if m and key in by_key:
            g = by_key[key]
        else:
            g = Group(base, v.causality, v.type, [], [], [], [])
            out.append(g)
            if m:
                by_key[key] = g
        g.names.append(v.name)
        g.units.append(v.unit or "")
        g.starts.append(v.start)
        g.descriptions.append(v.description or "")
    return out


def collapse(texts: Sequence[str]) -> str:
    """One description for all components: equal texts as they are; texts that differ in single
    words only, with those words joined by '/'; else each text after its index."""
    if len(set(texts)) == 1:
        return texts[0]
    tokens = [_TOKENS.findall(t) for t in texts]
    if len({len(t) for t in tokens}) != 1:
        return "; ".join(f"[{k}] {t}" for k, t in enumerate(texts, start=1))
    merged = []
    for column in zip(*tokens):
        merged.append(column[0] if len(set(column)) == 1 else "/".join(dict.fromkeys(column)))
    return "".join(merged)


def table_symbols(model: str, source: Path = SOURCE) -> dict[str, str]:
    """name -> paper symbol of the parameters of `model`'s table, if it writes one."""
    path = source / f"{model}.symbols"
    if not path.exists():
        return {}
    return dict(line.split("\t", 1) for line in path.read_text(encoding="utf-8").splitlines())


def symbol(model: str, base: str, table: dict[str, str] | None = None) -> str:
    if table and base in table:
        return table[base]
    arm = next((a for a in ARMS if base == a or base.startswith(a + ".") or f".{a}." in base), None)
    key = f"{model}:{base.replace(arm, '{arm}', 1)}" if arm else f"{model}:{base}"
    if key not in SYMBOLS:
        raise KeyError(f"no paper symbol for {key!r}: add it to SYMBOLS in bench/vartable.py")
    return SYMBOLS[key].replace("{i}", ARMS[arm]) if arm else SYMBOLS[key]


def cell(text: str) -> str:
    return text.replace("|", "\\|")


def value_list(values: Sequence[str]) -> str:
    return values[0] if len(values) == 1 else "(" + ", ".join(values) + ")"


def row(model: str, g: Group, table: dict[str, str] | None = None) -> list[str]:
    name = g.base if len(g.names) == 1 and g.names[0] == g.base else f"{g.base}[1..{len(g.names)}]"
    units = list(dict.fromkeys(g.units))
    unit = units[0] if len(units) == 1 else ", ".join(u or "1" for u in g.units)
    default = "(calculated)" if g.causality == "output" else value_list([s if s is not None else "-" for s in g.starts])
    meaning = cell(collapse(g.descriptions))
    return [f"`{name}`", g.causality, g.type, unit or "-", default, meaning, symbol(model, g.base, table)]


def render(source: Path = SOURCE) -> str:
    lines = [
        "# Variables of the FMUs",
        "",
        "Generated by `./run vartable` from `modeldescription/*.xml` (generated in turn from the Rust",
        "variable tables); do not edit by hand. `name[1..3]` are the joints (s0, e1, w1) of one arm or the",
        "object-pose components (x, y, θ); arm 1 of the paper is `left`, arm 2 `right`. Inputs have the start",
        "value shown as default; outputs are calculated (available after `fmi2ExitInitializationMode`).",
    ]
    for model in MODELS:
        gs = groups(source / f"{model}.xml")
        table = table_symbols(model, source)
        n = sum(len(g.names) for g in gs)
        lines += ["", f"## {model}", "", f"{n} scalar variables.", "",
                  "| name | causality | type | unit | default | meaning | paper symbol |",
                  "|---|---|---|---|---|---|---|"]
        for causality in CAUSALITIES:
            lines += ["| " + " | ".join(row(model, g, table)) + " |" for g in gs if g.causality == causality]
    return "\n".join(lines) + "\n"


def main(out: Path | None = None) -> Path:
    target = out or TARGET
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(render(), encoding="utf-8")
    return target
