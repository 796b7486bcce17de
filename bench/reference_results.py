"""Decimated reference results of the default circle task, one CSV per FMU (docs/reference/<Model>.csv).

The run: `circle("gann")` with every parameter at its FMU default, 20 s, Gauss–Seidel at h = 1 ms with
the controller stepped before the plant (bench/master.py). Row t_k (every `EVERY`-th communication point,
t = 0 … 19.95 s) of each FMU's CSV holds the inputs set before its doStep(t_k, h) and, for the plant and
CircleReference, the outputs at t_k (read before that doStep); for the controller, the outputs read after
its doStep(t_k, h): the torque τ(t_k) it holds over [t_k, t_k + h) (docs/model.md §5, Sampling).
Header: `name (unit)` with the FMU's variable names (FMI 2.0 scalar names). docs/reference.md says how
another tool uses them and what tolerance to expect.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

from .master import fmu_folder, run
from .models import CONTROLLER, PLANT, REFERENCE
from .package import REFERENCE_DIR
from .recording import Result
from .scenarios import circle

EVERY = 50
"""Communication points (of h = 1 ms) between two rows: one row per 50 ms."""
DURATION = 20.0
STEP = 1e-3


@dataclass(frozen=True)
class Column:
    """One CSV column: an FMU variable (input or output, FMI 2.0 name) and its unit."""

    name: str
    unit: str
    causality: str

    @property
    def header(self) -> str:
        return f"{self.name} ({self.unit or '-'})"


@dataclass(frozen=True)
class Table:
    """A reference result: `values[row, column]` at `time[row]`."""

    model: str
    time: np.ndarray
    columns: list[Column]
    values: np.ndarray

    def column(self, name: str) -> np.ndarray:
        return self.values[:, [c.name for c in self.columns].index(name)]


def interface(fmu: Path) -> list[Column]:
    """The inputs, then the outputs of `fmu`, each in value-reference order."""
    md = read_model_description(str(fmu))
    by_causality = {c: sorted((v for v in md.modelVariables if v.causality == c), key=lambda v: v.valueReference)
                    for c in ("input", "output")}
    return [Column(v.name, v.unit or "", c) for c, vs in by_causality.items() for v in vs]


def rows(n_points: int) -> np.ndarray:
    """Indices of the recorded communication points t_k in the CSVs: every EVERY-th, the last doStep's
    start (t_{N-1}) included only if it falls on the grid, t_N never (no doStep starts there)."""
    return np.arange(0, n_points - 1, EVERY)


def closed_loop_tables(result: Result, fmu_dir: Path) -> list[Table]:
    """The plant's and the controller's table from a recorded Gauss–Seidel run (bench.master.run)."""
    k = rows(len(result.time))
    # Under Gauss–Seidel the plant's inputs at t_k are the controller's outputs read after its doStep(t_k),
    # the controller's inputs are the plant's outputs at t_k and the reference x_d(t_k): all in row k.
    sources = {PLANT: {"input": "controller", "output": "plant"}, CONTROLLER: {"input": None, "output": "controller"}}
    tables = []
    for model, source in sources.items():
        columns = interface(fmu_dir / f"{model}.fmu")
        data = []
        for c in columns:
            fmu = source[c.causality]
            if fmu is None:
                fmu = "reference" if f"reference.{c.name}" in result.signals else "plant"
            data.append(result[f"{fmu}.{c.name}"][k].astype(float))
        tables.append(Table(model, result.time[k], columns, np.column_stack(data)))
    return tables


def reference_table(fmu_dir: Path, n_points: int) -> Table:
    """CircleReference run alone with fmpy at h = STEP (it has no inputs): its outputs at t_k."""
    fmu = fmu_dir / f"{REFERENCE}.fmu"
    columns = interface(fmu)
    out = simulate_fmu(str(fmu), stop_time=DURATION, output_interval=STEP, output=[c.name for c in columns])
    k = rows(n_points)
    return Table(REFERENCE, out["time"][k], columns, np.column_stack([out[c.name][k] for c in columns]))


def compute(fmu_dir: Path | None = None) -> list[Table]:
    """Run the default circle task and CircleReference; one table per FMU (order of `models.MODELS`)."""
    fmu_dir = fmu_dir or fmu_folder(2)
    result = run(circle("gann", DURATION, STEP), fmu_dir)
    return [*closed_loop_tables(result, fmu_dir), reference_table(fmu_dir, len(result.time))]


DIGITS = 12
"""Significant digits written: a relative rounding of at most 5e-13, far below TOLERANCE."""
TOLERANCE = 1e-8
"""Largest accepted |run − CSV| / (largest |value| of the column) (docs/reference.md: the RBF kernels of
different CPUs differ by at most 7.1e-10 of a column's scale on this task; 14× that, for other round-off
of the same kind, such as another libm, that could not be measured here)."""


def write(table: Table, path: Path) -> Path:
    """CSV with a `name (unit)` header and DIGITS significant digits."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["time (s)", *(c.header for c in table.columns)])
        for row in np.column_stack([table.time, table.values]) + 0.0:  # + 0.0: no "-0"
            w.writerow([format(float(x), f".{DIGITS}g") for x in row])
    return path


def read(path: Path) -> tuple[list[str], np.ndarray]:
    """Headers and values (rows × columns, time first) of a reference CSV."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        headers = next(reader)
        values = np.array([[float(x) for x in row] for row in reader])
    return headers, values


def main(out: Path | None = None, fmu_dir: Path | None = None) -> list[Path]:
    """Write docs/reference/<Model>.csv (or into `out`) from the FMUs of `fmu_dir` (default: the FMU folder)."""
    out = out or REFERENCE_DIR
    return [write(t, out / f"{t.model}.csv") for t in compute(fmu_dir)]


def deviation(table: Table, path: Path) -> dict[str, float]:
    """Per column of `path`'s CSV (time first): max |table − CSV| over the rows, relative to the column's scale,
    the largest |value| in the CSV (1 for a column that is 0 throughout). Raises ValueError if the header or
    the times differ."""
    headers, ref = read(path)
    expected = ["time (s)", *(c.header for c in table.columns)]
    if headers != expected:
        missing, extra = set(expected) - set(headers), set(headers) - set(expected)
        raise ValueError(f"{path.name}: columns differ from {table.model}'s interface: missing {sorted(missing)}, "
                         f"not in the FMU {sorted(extra)}")
    values = np.column_stack([table.time, table.values])
    if values.shape != ref.shape or not np.allclose(values[:, 0], ref[:, 0], rtol=0, atol=1e-9):
        raise ValueError(f"{path.name}: {ref.shape[0]} rows at other times than the run's {values.shape[0]}")
    scale = np.abs(ref).max(axis=0)
    scale[scale == 0] = 1.0
    worst = (np.abs(values - ref) / scale).max(axis=0)
    return dict(zip(headers[1:], worst[1:].tolist()))
