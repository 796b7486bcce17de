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
from .recording import Result
from .scenarios import circle

BLOCK = 600.0
"""Length (s) of a statistics block."""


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


def verdict(r: Result, bs: list[Block]) -> tuple[bool, list[str]]:
    """Pass/fail and the lines saying why."""
    bad = non_finite(r)
    held = max(float(b.max_ratio.max()) for b in bs)
    where = ", ".join(f"{k} from t = {t:g} s" for k, t in bad.items())
    lines = [f"- non-finite samples: {where or 'none'}",
             f"- funnel (9) on the true object pose: max abs(e)/bound = {held:.3f} over the whole run "
             f"({'held' if held < 1 else 'VIOLATED'})"]
    ok = not bad and held < 1
    if len(bs) >= 2:
        last, before = bs[-1].weight_max, bs[-2].weight_max
        growth = np.divide(last, before, out=np.where(last > 0, np.inf, 1.0), where=before > 0)
        bounded = bool(np.all(growth <= 1.05))
        lines.append("- weight norms: max in the last block / max in the block before = "
                     + " / ".join(f"{g:.4f}" for g in growth)
                     + (" (bounded: <= 1.05)" if bounded else " (STILL GROWING)"))
        ok = ok and bounded
    warnings = sum(r.warnings.values())
    lines.append(f"- FMU warnings over all steps (the controller warns at every funnel exit of its own e): {warnings}")
    return ok, lines


def report(r: Result, every: int, block: float = BLOCK) -> tuple[bool, str]:
    bs = blocks(r, block)
    ok, lines = verdict(r, bs)
    n_steps = round(float(r.time[-1]) / (float(r.time[1] - r.time[0]) / every))
    text = (f"# Soak: gann circle task, {r.time[-1] / 3600:g} h simulated ({n_steps} steps)\n\n"
            f"Recorded every {every}th communication point ({len(r.time)} samples); errors on the true object pose "
            f"from the plant, bounds from (9). Wall time {r.wall_time:.0f} s (real-time factor "
            f"{r.real_time_factor:.1f}).\n\n" + table(bs) + "\n\n" + "\n".join(lines) + "\n\n"
            + f"Result: {'PASS' if ok else 'FAIL'}\n")
    return ok, text


def main(duration: float, step: float, every: int, block: float, out: Path, fmi: int = 2) -> bool:
    scenario = circle("gann", duration, step)
    with tqdm(total=round(duration / step), desc="soak", unit="step", unit_scale=True, mininterval=5) as bar:
        r = run(scenario, progress=bar.update, record_every=every, fmi=fmi)
    ok, text = report(r, every, block)
    print(text)
    out.mkdir(parents=True, exist_ok=True)
    (out / "soak.md").write_text(text)
    print("wrote", out / "soak.md")
    return ok
