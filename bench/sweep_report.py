"""`sweep-report`: what a sweep's results say (fraction held, worst ratios, factors), and
`sweep-bench`: the sweep's throughput on 1 and N workers and its per-run overhead."""

from __future__ import annotations

import itertools
import logging
import math
import os
import statistics
import tempfile
import time as clock
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

from . import sweep
from .analysis import markdown

Z95 = 1.959963984540054
"""Two-sided 95 % quantile of the standard normal distribution."""
WORST = 10
"""Rows of the table of worst draws."""


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k / n (also sound at k = 0 or k = n)."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, centre - half), min(1.0, centre + half))


def spearman(a: pd.Series, b: pd.Series) -> float:
    """Spearman's rank correlation: Pearson's on the ranks (ties get their mean rank)."""
    return float(a.rank().corr(b.rank()))


def factor_columns(rows: pd.DataFrame) -> list[str]:
    return [c for c in rows.columns if c.startswith("factor.")]


def headline(rows: pd.DataFrame) -> str:
    """One paragraph: draws, failures, fraction held with its 95 % interval, worst ratio, and the
    median and 95th percentile of the torque roughness and the internal force where measured."""
    if rows.empty:
        return "no draws"
    ok = rows[rows["status"] == "ok"]
    text = f"{len(rows)} draws, {len(ok)} ran, {len(rows) - len(ok)} failed"
    if "held" in ok and len(ok):
        k = int(ok["held"].sum())
        lo, hi = wilson(k, len(ok))
        text += f"; funnel held in {k} / {len(ok)} = {k / len(ok):.1%} (95 % CI {lo:.1%} - {hi:.1%}, Wilson)"
    if "worst_ratio" in ok and len(ok):
        worst = ok.loc[ok["worst_ratio"].idxmax()]
        text += (f"; worst max|e|/bound median {ok['worst_ratio'].median():.3f}, "
                 f"max {worst['worst_ratio']:.3f} (draw {int(worst['draw'])})")
    for column, what, unit in (("roughness", "torque roughness", "N.m/s^2"), ("force_rms_y", "f_1 - f_d1 RMS on y", "N")):
        if column in ok and len(ok):
            q = ok[column].quantile([0.5, 0.95])
            text += f"; {what} median {q[0.5]:.3g}, 95th percentile {q[0.95]:.3g} {unit}"
    return text


def _label(column: str) -> str:
    return column.removeprefix("factor.")


def histogram(ok: pd.DataFrame, path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist(ok["worst_ratio"], bins=min(40, max(10, len(ok) // 3)), color="tab:blue", edgecolor="white")
    ax.axvline(1.0, color="tab:red", lw=1.5, label="funnel bound")
    ax.set_xlabel("worst max |e| / bound over the axes (true pose)")
    ax.set_ylabel("draws")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def against_factors(ok: pd.DataFrame, factors: list[str], path: Path) -> Path:
    n = len(factors)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), squeeze=False)
    held = ok["held"] if "held" in ok else ok["worst_ratio"] < 1.0
    for ax, column in zip(axes.flat, factors):
        rho = spearman(ok[column], ok["worst_ratio"])
        ax.scatter(ok.loc[held, column], ok.loc[held, "worst_ratio"], s=12, color="tab:blue", label="held")
        ax.scatter(ok.loc[~held, column], ok.loc[~held, "worst_ratio"], s=14, color="tab:red", marker="x",
                   label="left the funnel")
        ax.axhline(1.0, color="tab:red", lw=0.8)
        ax.set_xlabel(_label(column))
        ax.set_ylabel("worst ratio")
        ax.set_title(f"Spearman {rho:+.2f}", fontsize=9)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(results: Path, out: Path | None = None) -> list[Path]:
    """Write report.md, worst_ratio_histogram.png and ratio_vs_factors.png for a results dataset."""
    rows = sweep.read_results(results)
    if rows.empty:
        raise sweep.SpecError(f"{results}: no results")
    out = out or results.with_name(results.name.removesuffix(".parquet") + "_report")
    out.mkdir(parents=True, exist_ok=True)
    ok = rows[rows["status"] == "ok"]
    factors = factor_columns(rows)
    lines = [f"# Sweep {results.name}", "", headline(rows) + ".", ""]
    paths = []
    if "worst_ratio" in ok and len(ok):
        paths.append(histogram(ok, out / "worst_ratio_histogram.png"))
        lines += ["![worst ratio](worst_ratio_histogram.png)", ""]
        if factors:
            paths.append(against_factors(ok, factors, out / "ratio_vs_factors.png"))
            corr = [[_label(c), f"{ok[c].min():.3g} - {ok[c].max():.3g}",
                     f"{spearman(ok[c], ok['worst_ratio']):+.2f}"] for c in factors]
            lines += ["![ratio against factors](ratio_vs_factors.png)", "",
                      markdown(["factor", "range drawn", "Spearman with the worst ratio"], corr), ""]
        worst = ok.sort_values("worst_ratio", ascending=False).head(WORST)
        ratio_cols = [c for c in ("max_ratio_x", "max_ratio_y", "max_ratio_theta") if c in ok]
        table = [[int(r["draw"]), *(f"{r[c]:.3f}" for c in ratio_cols), "yes" if r.get("held", r["worst_ratio"] < 1) else "no",
                  *(f"{r[c]:.3g}" for c in factors)] for _, r in worst.iterrows()]
        lines += [f"## The {len(worst)} worst draws", "",
                  markdown(["draw", *(c.removeprefix("max_ratio_") for c in ratio_cols), "held",
                            *(_label(c) for c in factors)], table), ""]
    failed = rows[rows["status"] != "ok"]
    if len(failed):
        lines += ["## Failed draws", "", markdown(["draw", "status", "message"], [
            [int(r["draw"]), r["status"], str(r["error"]).splitlines()[0][:200].replace("|", "\\|")]
            for _, r in failed.iterrows()]), ""]
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return [report, *paths]


def bench(n_draws: int = 8, reps: int = 3, workers: int | None = None, duration: float = 20.0) -> str:
    """Throughput of `n_draws` circle runs on one worker and on `workers` (default: one per core),
    interleaved `reps` times on one LocalCluster (the one-worker case pins its tasks to one
    worker), and the per-run overhead against the simulation time."""
    from distributed import Client, LocalCluster, as_completed

    workers = workers or os.cpu_count() or 1
    spec = sweep.load_spec({"name": "bench", "scenario": {"duration": duration}, "draws": n_draws,
                            "vary": [{"name": "object mass", "parameters": ["plant.object.mass"],
                                      "uniform": [0.05, 0.5]}]})
    draws = sweep.draws(spec)
    throughput: dict[str, list[float]] = {"1 worker": [], f"{workers} workers": []}
    rows, writes, first_setup, gaps = [], [], [], []
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client, \
            tempfile.TemporaryDirectory() as tmp:
        fmus = client.scatter(sweep.fmu_bytes(), broadcast=True, hash=False)
        addresses = sorted(client.scheduler_info()["workers"])
        warm = [client.submit(sweep.run_draw, spec, draws[0], fmus, workers=[a], pure=False) for a in addresses]
        first_setup = [f.result()["setup_time"] for f in warm]  # instantiation of both FMUs
        for rep in range(reps):
            for case, rates in throughput.items():
                pin = [addresses[0]] if case == "1 worker" else None
                start = clock.perf_counter()
                futures = [client.submit(sweep.run_draw, spec, d, fmus, workers=pin, pure=False) for d in draws]
                for future in as_completed(futures):
                    row = future.result()
                    t0 = clock.perf_counter()
                    sweep._append(Path(tmp), row)
                    writes.append(clock.perf_counter() - t0)
                    if case == "1 worker":
                        rows.append(row)
                rates.append(n_draws / (clock.perf_counter() - start))
                if case == "1 worker":
                    done = sorted(rows[-n_draws:], key=lambda r: r["started"])
                    gaps += [b["started"] - a["ended"] for a, b in itertools.pairwise(done)]
    sim = statistics.median(r["sim_time"] for r in rows)
    reset = statistics.median(r["setup_time"] for r in rows)
    worker_side = statistics.median(r["wall_time"] - r["sim_time"] - r["setup_time"] for r in rows)
    write = statistics.median(writes)
    speedup = statistics.median(throughput[f"{workers} workers"]) / statistics.median(throughput["1 worker"])
    table = [[case, f"{statistics.median(v):.3f}", f"{min(v):.3f}", f"{max(v):.3f}"] for case, v in throughput.items()]
    overhead = [
        ["simulation (cosimulate of one draw)", f"{sim * 1e3:.1f}", "-"],
        ["instantiate both FMUs (first draw of a worker)", f"{statistics.median(first_setup) * 1e3:.1f}",
         f"{statistics.median(first_setup) / n_draws / sim:.2%} over {n_draws} draws"],
        ["fmi2Reset of both (every later draw)", f"{reset * 1e3:.2f}", f"{reset / sim:.2%}"],
        ["metrics and row on the worker", f"{worker_side * 1e3:.2f}", f"{worker_side / sim:.2%}"],
        ["Parquet row write on the client", f"{write * 1e3:.2f}", f"{write / sim:.2%} (overlaps the next run)"],
        ["worker idle between two queued draws (scheduling)", f"{statistics.median(gaps) * 1e3:.2f}",
         f"{statistics.median(gaps) / sim:.2%}"],
    ]
    return (f"sweep-bench: {n_draws} draws of the {duration:g} s gann circle per measurement, {reps} interleaved "
            f"repetitions, LocalCluster of {workers} single-threaded worker processes\n\n"
            + markdown(["case", "median draws/s", "min", "max"], table)
            + f"\n\nspeed-up {workers} workers / 1 worker (medians): {speedup:.2f}x\n\n"
            + markdown(["per-run part", "median (ms)", "of the simulation"], overhead) + "\n")
