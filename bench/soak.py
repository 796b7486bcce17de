"""Soak test: one hour of simulated time of the gann circle task, statistics per 10-minute block.

The run records every `every`-th communication point only (`cosimulate(record_every=...)`):
3.6e6 steps at 1 ms with every = 10 keep 360 001 samples per signal. The funnel, the error
and the weight norms are evaluated on those samples (every 10 ms); the controller's own
funnel check runs at every step and logs a warning at each exit, and the FMU warnings are
counted over all steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from . import analysis
from .master import run
from .overrides import NO_OVERRIDES, Overrides
from .recording import Result
from .scenarios import circle

BLOCK = 600.0
"""Length (s) of a statistics block."""
WEIGHT_GROWTH = 1.05
"""Largest ratio of the weight norms' maximum in the last block to that in the block before."""
PASS, FAIL, NOT_RUN = "PASS", "FAIL", "NOT RUN"
INCOMPLETE = "INCOMPLETE"
"""The overall verdict when no check failed but some did not run."""


@dataclass(frozen=True)
class Check:
    """One check of the soak: its status (PASS, FAIL or NOT RUN) and what it measured or why it did not run."""

    name: str
    status: str
    detail: str

    def __str__(self) -> str:
        return f"- {self.status}: {self.name}: {self.detail}"


@dataclass(frozen=True)
class Block:
    start: float
    end: float
    max_ratio: np.ndarray  # max |e|/bound per axis (true pose, funnel (9))
    max_error: np.ndarray  # max |e| per axis
    rms_error: np.ndarray
    weight_end: np.ndarray  # ||W_ij|| at the block's last sample, L1 L2 L3 R1 R2 R3
    weight_max: np.ndarray  # max over the block
    force_rms: np.ndarray  # RMS of f_1 - f_d1 per component
    saturated: np.ndarray  # fraction of samples with a saturated torque, per arm
    outside_nn: np.ndarray  # fraction of samples outside the NN domain, per arm


def non_finite(r: Result) -> dict[str, float]:
    """Signals with a non-finite sample -> time of the first one."""
    bad = {}
    for name, x in r.signals.items():
        if x.dtype.kind == "f" and not np.isfinite(x).all():
            bad[name] = float(r.time[np.flatnonzero(~np.isfinite(x))[0]])
    return bad


def blocks(r: Result, block: float = BLOCK) -> list[Block]:
    lower, upper = analysis.funnel(r)
    e = analysis.true_error(r)
    ratio = analysis.funnel_ratio(e, lower, upper)
    w = np.column_stack([r.stack(f"controller.{side}.weight_norm[{{}}]") for side in analysis.SIDES])
    f = analysis.internal_force_error(r)
    sat = np.column_stack([r[f"controller.{s}.saturated"] for s in analysis.SIDES])
    nn = np.column_stack([r[f"controller.{s}.outside_nn_domain"] for s in analysis.SIDES])
    t_end = float(r.time[-1])
    out = []
    n_blocks = max(1, int(np.ceil(t_end / block - 1e-9)))
    for b in range(n_blocks):
        t0, t1 = b * block, min((b + 1) * block, t_end)
        m = (r.time >= t0 - 1e-9) & ((r.time < t1 - 1e-9) if b < n_blocks - 1 else (r.time <= t_end))
        out.append(Block(t0, t1, ratio[m].max(axis=0), np.abs(e[m]).max(axis=0), analysis.rms(e[m]),
                         w[m][-1], w[m].max(axis=0), analysis.rms(f[m]), sat[m].mean(axis=0), nn[m].mean(axis=0)))
    return out


def table(bs: list[Block]) -> str:
    def v(x, fmt):
        return " / ".join(format(y, fmt) for y in x)

    headers = ["block (min)", "max abs(e)/bound x / y / theta", "max abs(e) x / y / theta", "RMS e x / y / theta",
               "norm W at block end L1 / L2 / L3 / R1 / R2 / R3", "max norm W in block", "RMS f1 - fd1 x / y / m",
               "saturated L / R", "outside NN L / R"]
    rows = [[f"{b.start / 60:.4g}-{b.end / 60:.4g}", v(b.max_ratio, ".3f"), v(b.max_error, ".2e"), v(b.rms_error, ".2e"),
             v(b.weight_end, ".4g"), v(b.weight_max, ".4g"), v(b.force_rms, ".3f"), v(b.saturated, ".4f"),
             v(b.outside_nn, ".4f")] for b in bs]
    return analysis.markdown(headers, rows)


def checks(r: Result, bs: list[Block]) -> list[Check]:
    """The soak's checks on the run `r` and its blocks `bs`."""
    bad = non_finite(r)
    where = ", ".join(f"{k} from t = {t:g} s" for k, t in bad.items())
    held = max(float(b.max_ratio.max()) for b in bs)
    out = [Check("non-finite samples", FAIL if bad else PASS, where or "none"),
           Check("funnel (9) on the true object pose", PASS if held < 1 else FAIL,
                 f"max abs(e)/bound = {held:.3f} over the whole run")]
    name = f"weight norms bounded (max in the last block / max in the block before <= {WEIGHT_GROWTH:g})"
    if len(bs) < 2:
        out.append(Check(name, NOT_RUN, f"needs two statistics blocks; the run has one "
                                        f"({float(r.time[-1]):g} s simulated, blocks of {bs[0].end - bs[0].start:g} s)"))
    else:
        last, before = bs[-1].weight_max, bs[-2].weight_max
        growth = np.divide(last, before, out=np.where(last > 0, np.inf, 1.0), where=before > 0)
        out.append(Check(name, PASS if np.all(growth <= WEIGHT_GROWTH) else FAIL,
                         " / ".join(f"{g:.4f}" for g in growth)))
    return out


def overall(cs: list[Check]) -> str:
    """PASS only if every check ran and passed; FAIL if one failed; else INCOMPLETE."""
    statuses = {c.status for c in cs}
    return FAIL if FAIL in statuses else INCOMPLETE if NOT_RUN in statuses else PASS


def report(r: Result, every: int, block: float = BLOCK) -> tuple[str, str]:
    """(overall verdict, Markdown report) of the soak run `r`."""
    bs = blocks(r, block)
    cs = checks(r, bs)
    result = overall(cs)
    n_steps = round(float(r.time[-1]) / (float(r.time[1] - r.time[0]) / every))
    warnings = sum(r.warnings.values())
    text = (f"# Soak: gann circle task, {r.time[-1] / 3600:g} h simulated ({n_steps} steps)\n\n"
            f"Recorded every {every}th communication point ({len(r.time)} samples); errors on the true object pose "
            f"from the plant, bounds from (9). Wall time {r.wall_time:.0f} s (real-time factor "
            f"{r.real_time_factor:.1f}).\n\n" + table(bs) + "\n\n" + "\n".join(map(str, cs)) + "\n"
            f"- FMU warnings over all steps (the controller warns at every funnel exit of its own e): {warnings}\n\n"
            f"Result: {result}" + (" (a check did not run)" if result == INCOMPLETE else "") + "\n")
    return result, text


def main(duration: float, step: float, every: int, block: float, out: Path, fmi: int = 2,
         overrides: Overrides = NO_OVERRIDES) -> str:
    """Run the soak, write `out`/soak.md; returns the overall verdict (PASS, FAIL or INCOMPLETE)."""
    scenario = overrides.apply(circle("gann", duration, step))
    with tqdm(total=round(duration / step), desc="soak", unit="step", unit_scale=True, mininterval=5) as bar:
        r = run(scenario, progress=bar.update, record_every=every, fmi=fmi)
    result, text = report(r, every, block)
    print(text)
    out.mkdir(parents=True, exist_ok=True)
    (out / "soak.md").write_text(text)
    print("wrote", out / "soak.md")
    return result
