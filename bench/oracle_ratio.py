"""`gann-dev oracle-ratio`: the Rust controller step against the numpy oracle, side by side.

In one process and on the same inputs: the first `n` communication points of the gann circle
co-simulation (plant outputs and reference x_d as the controller saw them) are replayed

* through a fresh GannController FMU instance (the Rust step; timed per step: fmi2DoStep alone,
  and fmi2SetReal of the 21 inputs + fmi2DoStep + fmi2GetReal/GetBoolean of the outputs), and
* through `tests/oracle.py` (the independent numpy implementation of the same step: direct RBF
  formula over the 20412 nodes of each arm, numpy.linalg.pinv, ...), from the same zero weights.

Both run the same control law from the same state, so the torques agree to round-off (printed as
a sanity check; the pass/fail comparison is tests/test_controller_oracle.py). With `cargo`, the
figure of `cargo bench -p gann` (the step without FMU layer and Python) is added.
"""

from __future__ import annotations

import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from . import analysis
from .fmi2_binding import Slave
from .master import run
from .models import CONTROLLER
from .paths import ROOT, fmu_path
from .scenarios import circle

ARMS = ("left", "right")
INPUTS = [f"{arm}.{s}[{k}]" for arm in ARMS for s in ("q", "qd") for k in (1, 2, 3)]
REFERENCE = [f"{b}[{k}]" for b in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3)]
TAU = [f"{arm}.tau[{k}]" for arm in ARMS for k in (1, 2, 3)]
FIELDS = ("left.q", "left.qd", "right.q", "right.qd", "xd", "xd_dot", "xd_ddot")
"""Input vectors, named as the fields of oracle.OracleInputs with '.' for '_'."""


def _oracle():
    """tests/oracle.py, imported from the tests folder (it is not part of the bench package)."""
    sys.path.insert(0, str(ROOT / "tests"))
    try:
        import oracle
    finally:
        sys.path.pop(0)
    return oracle


def _quartiles(xs: list[float]) -> tuple[float, float, float]:
    q = statistics.quantiles(xs, n=4)
    return q[0], statistics.median(xs), q[2]


def fmu_steps(
    path: Path, values: np.ndarray, names: list[str], h: float, reps: int
) -> tuple[dict[str, list[float]], dict[str, np.ndarray]]:
    """Replay the input rows `values` (one row per step) through `reps` fresh instances: per-step times (s)
    of fmi2DoStep ('step') and of set + doStep + get ('io'), and the Real outputs of the last replay."""
    times: dict[str, list[float]] = {"step": [], "io": []}
    outputs: dict[str, np.ndarray] = {}
    for rep in range(reps):
        c = Slave(path, f"oracle_ratio_{rep}", logging_on=False)
        try:
            write = c.row_writer(names, values, np.arange(len(names)))
            rows = {t: np.zeros((len(values), len(c.outputs[t])), dtype=np.float64 if t == "Real" else np.int32)
                    for t in c.outputs}
            read = c.row_reader(rows)
            c.setup_experiment(0.0, None)
            c.set_parameters({"mode": 0})
            c.enter_initialization_mode()
            write(0)
            c.exit_initialization_mode()
            perf = time.perf_counter
            for k in range(len(values)):
                t0 = perf()
                if k:
                    write(k)
                t1 = perf()
                c.do_step(k * h, h)
                t2 = perf()
                read(k)
                t3 = perf()
                times["step"].append(t2 - t1)
                times["io"].append(t3 - t0)
            c.terminate()
            outputs = {n: rows["Real"][:, j] for j, n in enumerate(c.outputs["Real"])}
        finally:
            c.free()
    return times, outputs


def cargo_bench_step() -> float | None:
    """Median controller step (µs) of `cargo bench -p gann` (only its step case), or None."""
    try:
        out = subprocess.run(["cargo", "bench", "-q", "-p", "gann", "--bench", "controller_step", "--", "step-only"],
                             cwd=ROOT, capture_output=True, text=True, timeout=900, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    m = re.search(r"controller step, both arms.*?median\s+([0-9.]+)", out)
    return float(m.group(1)) if m else None


def main(n_steps: int = 200, reps: int = 5, cargo: bool = False) -> str:
    o = _oracle()
    h = 1e-3
    # The inputs the controller saw in the co-simulation (communication points 0 .. n-1).
    r = run(circle("gann", duration=n_steps * h, step=h))
    names = INPUTS + REFERENCE
    values = np.column_stack([r[f"plant.{n}"] if n in INPUTS else r[f"reference.{n}"] for n in names])[:n_steps]
    values = np.ascontiguousarray(values)

    fmu, fmu_outputs = fmu_steps(fmu_path(CONTROLLER), values, names, h, reps)

    params = o.OracleParams(mode=0)
    state = o.OracleState.initial(params)
    oracle_times, oracle_tau = [], []
    for k in range(n_steps):
        v = dict(zip(names, values[k]))
        inp = o.OracleInputs(**{f.replace(".", "_"): np.array([v[f"{f}[{j}]"] for j in (1, 2, 3)]) for f in FIELDS})
        t0 = time.perf_counter()
        out = o.step(params, state, inp, k * h, h)
        oracle_times.append(time.perf_counter() - t0)
        oracle_tau.append([out[n] for n in TAU])
    oracle_tau = np.array(oracle_tau)
    fmu_tau = np.column_stack([fmu_outputs[n] for n in TAU])
    deviation = float(np.max(np.abs(fmu_tau - oracle_tau)) / np.max(np.abs(oracle_tau)))

    step_q, io_q, oracle_q = (_quartiles([x * 1e6 for x in xs]) for xs in (fmu["step"], fmu["io"], oracle_times))
    rows = [["Rust, through the FMU: fmi2DoStep", *step_q], ["Rust, through the FMU: set inputs + doStep + get outputs", *io_q]]
    cargo_us = cargo_bench_step() if cargo else None
    if cargo_us is not None:
        rows.append(["Rust, `cargo bench -p gann` (no FMU layer, no Python)", float("nan"), cargo_us, float("nan")])
    rows.append(["numpy oracle, tests/oracle.py `step`", *oracle_q])
    table = [[name, f"{med:.1f}", "" if np.isnan(lo) else f"{lo:.1f} / {hi:.1f}", f"{oracle_q[1] / med:.0f}"]
             for name, lo, med, hi in rows]
    text = (f"Controller step, both arms, gann circle inputs t = 0 .. {(n_steps - 1) * h:g} s; FMU: {reps} fresh "
            f"instances x {n_steps} steps, oracle: {n_steps} steps, same inputs, W(0) = 0\n\n"
            + analysis.markdown(["implementation", "median per step (us)", "quartiles (us)",
                                 "oracle / this"], table)
            + f"\n\nsanity: max |tau_FMU - tau_oracle| / max |tau_oracle| = {deviation:.1e} over the {n_steps} steps\n")
    return text
