"""What a co-simulation records: the preallocated rows of the outputs, and the result."""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .variables import DTYPES


@dataclass
class Result:
    """Recorded co-simulation: `signals['<fmu>.<variable>'][k]` at `time[k]`.

    `<fmu>` is 'plant', 'controller' or 'reference' (the x_d fed to the controller).
    `parameters['<fmu>.<name>']` are the parameter values in effect (start values
    with the scenario's overrides). `fmu_time` is the wall time spent in each FMU's calls
(`'<fmu>'`) and in its DoStep calls alone (`'<fmu>.step'`).
    """

    scenario: str
    mode: str
    time: np.ndarray
    signals: dict[str, np.ndarray]
    parameters: dict[str, float]
    wall_time: float
    fmu_time: dict[str, float] = field(default_factory=dict)
    warnings: dict[str, int] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def stack(self, fmt: str, indices: Iterable[int] = (1, 2, 3)) -> np.ndarray:
        """Columns `fmt.format(k)` side by side, e.g. stack('plant.left.q[{}]') -> (n, 3)."""
        return np.column_stack([self.signals[fmt.format(k)] for k in indices])

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return float(self.time[-1] - self.time[0]) / self.wall_time

    def save(self, path: Path) -> None:
        meta = {k: getattr(self, k) for k in ("scenario", "mode", "parameters", "wall_time", "fmu_time", "warnings")}
        np.savez_compressed(
            path, time=self.time, meta=np.array(json.dumps(meta)), **{f"signal:{k}": v for k, v in self.signals.items()}
        )

    @classmethod
    def load(cls, path: Path) -> Result:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            signals = {k.removeprefix("signal:"): z[k] for k in z.files if k.startswith("signal:")}
            return cls(time=z["time"], signals=signals, **meta)


class Recorder:
    """Preallocated (n_points, n_outputs) arrays, one per FMU and type."""

    def __init__(self, n: int, outputs: Mapping[str, Mapping[str, list[str]]]):
        self.outputs = outputs
        self.arrays = {
            (fmu, t): np.zeros((n, len(names)), dtype=DTYPES[t])
            for fmu, by_type in outputs.items()
            for t, names in by_type.items()
        }

    def rows(self, fmu: str, k: int) -> dict[str, np.ndarray]:
        return {t: self.arrays[fmu, t][k] for t in self.outputs[fmu]}

    def store(self, k: int, source: Recorder, j: int = 0) -> None:
        """Copy row `j` of `source` (same outputs) into row `k`."""
        for key, array in self.arrays.items():
            array[k] = source.arrays[key][j]

    def signals(self) -> dict[str, np.ndarray]:
        out = {}
        for (fmu, t), array in self.arrays.items():
            for j, name in enumerate(self.outputs[fmu][t]):
                column = np.ascontiguousarray(array[:, j])
                out[f"{fmu}.{name}"] = column.astype(bool) if t == "Boolean" else column
        return out
