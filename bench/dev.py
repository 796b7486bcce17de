"""gann-dev: the developer's commands of the bench (also `python -m bench.dev`): packaging the FMUs, the SSP,
the variable table, the reference results, the long fuzz run and the timings. The user's commands are
gann-bench's (bench/cli.py); both share bench/command.py.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from .command import STEP, Tool, arg, count, fixed_step, non_negative, positive_seconds, run_with_bar, simulation
from .scenarios import MODES, circle

TOOL = Tool("gann-dev", __doc__)


@TOOL.command("package", "package the release builds as FMUs into the FMU folder (build/fmus/)", checkout=True)
def cmd_package(_args: argparse.Namespace) -> None:
    from . import package

    package.main()


@TOOL.command("ssp", "write the circle task as an SSP 1.0 archive, ssp/GannCircle.ssp beside the FMU folder")
def cmd_ssp(_args: argparse.Namespace) -> None:
    from . import ssp

    ssp.main()


@TOOL.command("vartable", "write docs/variables.md from the model descriptions of the checkout",
              arg("--out", type=Path, default=None, help="output file (default: docs/variables.md)"),
              out="file", checkout=True)
def cmd_vartable(args: argparse.Namespace) -> None:
    from . import vartable

    print("wrote", vartable.main(args.out))


@TOOL.command("reference-results", "write docs/reference/<Model>.csv, the decimated default circle run",
              arg("--out", type=Path, default=None, help="output folder (default: docs/reference)"), out="folder")
def cmd_reference_results(args: argparse.Namespace) -> None:
    from . import reference_results

    print("wrote", ", ".join(str(p) for p in reference_results.main(args.out)))


@TOOL.command(
    "fuzz", "long run of the fuzz tests (layer call sequences, both FMUs, negative control)",
    arg("--cases", type=count, default=100_000, help="call-sequence cases of the layer fuzz"),
    arg("--seed", type=non_negative, default=None, help="fixed seed (default: drawn, printed on failure)"),
    checkout=True)
def cmd_fuzz(args: argparse.Namespace) -> None:
    from . import fuzz

    raise SystemExit(0 if fuzz.main(args.cases, args.seed) else 1)


@TOOL.command(
    "oracle-ratio", "time the Rust controller step (FMU) against the numpy oracle, same inputs",
    arg("--steps", type=count, default=200, help="communication points of the gann circle task replayed"),
    arg("--reps", type=count, default=5, help="fresh FMU instances replaying them"),
    arg("--cargo", action="store_true", help="also run `cargo bench -p gann` for the step without FMU"),
    checkout=True)
def cmd_oracle_ratio(args: argparse.Namespace) -> None:
    from . import oracle_ratio

    print(oracle_ratio.main(args.steps, args.reps, args.cargo))


@TOOL.command(
    "sweep-bench", "sweep throughput on 1 and N workers and the per-run overhead",
    arg("--draws", type=count, default=8, help="draws per measurement"),
    arg("--reps", type=count, default=3, help="interleaved repetitions"),
    arg("--workers", type=count, default=None, help="workers of the parallel case (default: one per core)"),
    arg("--duration", type=positive_seconds, default=20.0, help="simulated time per draw (s)"), checks=(fixed_step,))
def cmd_sweep_bench(args: argparse.Namespace) -> None:
    from . import sweep_report

    print(sweep_report.bench(args.draws, args.reps, args.workers, args.duration))


@TOOL.command("timing", "time the circle co-simulation", *simulation(out=False), STEP,
              arg("--runs", type=count, default=5, help="timed runs (>= 1)"),
              arg("--mode", choices=list(MODES), default="gann",
                  help="controller mode (u1: the same loop without the network's 957 KiB of weights)"))
def cmd_timing(args: argparse.Namespace) -> None:
    """Median wall time of the circle run under fmpy, split between the FMUs' steps, the get/set
    calls and the master's Python loop."""
    from . import analysis

    whole_runs, walls, parts = [], [], {k: [] for k in ("plant", "controller", "plant.step", "controller.step")}
    for _ in range(args.runs):
        start = time.perf_counter()
        r = run_with_bar(args.overrides.apply(circle(args.mode, args.duration, args.step)), args.fmi)
        whole_runs.append(time.perf_counter() - start)
        walls.append(r.wall_time)
        for k, xs in parts.items():
            xs.append(r.fmu_time[k])
    exchange = [p + c - ps - cs for p, c, ps, cs in
                zip(parts["plant"], parts["controller"], parts["plant.step"], parts["controller.step"])]
    master = [w - p - c for w, p, c in zip(walls, parts["plant"], parts["controller"])]
    n_steps = round(args.duration / args.step)
    rows = []
    for name, xs in (("run() incl. extract, instantiate, free", whole_runs), ("co-simulation (setup to terminate)", walls),
                     ("  plant DoStep", parts["plant.step"]), ("  controller DoStep", parts["controller.step"]),
                     ("  get and set calls (both FMUs)", exchange),
                     ("  master's Python loop (outside FMU calls)", master)):
        med = statistics.median(xs)
        rows.append([name, f"{med:.3f}", f"{min(xs):.3f}", f"{max(xs):.3f}", f"{med / statistics.median(walls):.1%}",
                     f"{med / n_steps * 1e6:.1f}"])
    print(f"{args.mode} circle, {args.duration:g} s at {args.step * 1e3:g} ms, {args.runs} runs "
          f"(median real-time factor {args.duration / statistics.median(walls):.1f})")
    print(analysis.markdown(["part", "median (s)", "min (s)", "max (s)", "of co-simulation", "per step (us)"], rows))


def main(argv: list[str] | None = None) -> None:
    TOOL.main(argv)


if __name__ == "__main__":
    main()
