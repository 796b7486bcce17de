"""`python -m bench <command>`: package, ssp, circle, internal-force, global, steps, timing, robustness,
oracle-ratio, container, masters, soak, reference-results, vartable, sweep, sweep-report, sweep-bench, fuzz."""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from tqdm import tqdm

from . import analysis, figures, package
from .master import FMI_VERSIONS, Result, run
from .scenarios import MODES, Scenario, circle, global_stability


def run_with_bar(scenario: Scenario, fmi: int = 2) -> Result:
    """Run one scenario on the FMUs of FMI version `fmi` with a tqdm progress bar."""
    with tqdm(total=round(scenario.duration / scenario.step), desc=scenario.name, unit="step", unit_scale=True,
              leave=False) as bar:
        result = run(scenario, progress=bar.update, fmi=fmi)
    print(f"{scenario.name} (FMI {fmi}): {scenario.duration:g} s simulated in {result.wall_time:.2f} s "
          f"(real-time factor {result.real_time_factor:.1f})")
    return result


def save_run(result: Result, out: Path) -> None:
    result.save(out / f"{result.scenario}.npz")
    analysis.write_signals_csv(out / f"{result.scenario}.csv", result)


def cmd_circle(args: argparse.Namespace) -> None:
    """The circle task with gann, u1 and u2: results, summary table, Figs. 6-9."""
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for mode in args.modes:
        results[mode] = run_with_bar(circle(mode, args.duration, args.step, args.profile), args.fmi)
        save_run(results[mode], out)
    summaries = [analysis.summarize(r) for r in results.values()]
    law = {None: "controller default", 0: "profile 0, sampled-data law", 1: "profile 1, the paper's law"}[args.profile]
    text = (f"# Circle task: {args.duration:g} s, step {args.step * 1e3:g} ms ({law})\n\n"
            "Errors are measured on the true object pose from the plant; bounds are the funnel (9).\n\n"
            f"{analysis.markdown(*analysis.tracking_table(summaries))}\n\n"
            f"{analysis.markdown(*analysis.run_table(summaries))}\n")
    print(text)
    (out / "summary.md").write_text(text)
    analysis.write_summary_csv(out / "summary.csv", summaries)
    paths = [figures.fig6_tracking(results, out / "fig6_tracking.png"),
             figures.fig7_errors(results, out / "fig7_errors.png"),
             figures.fig7_errors_steady(results, out / "fig7_errors_steady.png")]
    if "gann" in results:
        paths += [figures.fig8_torques_forces(results, out / "fig8_torques_forces.png"),
                  figures.fig9_joints_weights(results, out / "fig9_joints_weights.png")]
    print("wrote", ", ".join(str(p) for p in [out / "summary.md", out / "summary.csv", *paths]))


def cmd_internal_force(args: argparse.Namespace) -> None:
    """Feed-forward squeeze against the internal-force loop, shared and per-arm tracking, two plants; Fig. 8."""
    from . import internal_force

    args.out.mkdir(parents=True, exist_ok=True)
    rows, runs = internal_force.study(run_with_bar, args.duration)
    text = internal_force.report(rows, args.duration)
    print(text)
    (args.out / "internal_force.md").write_text(text)
    print("wrote", args.out / "internal_force.md", figures.fig8_internal_force(runs, args.out / "fig8_internal_force.png"))


def cmd_global(args: argparse.Namespace) -> None:
    """Start outside the NN domain with the error inside the funnel; plot the recovery."""
    args.out.mkdir(parents=True, exist_ok=True)
    r = run_with_bar(global_stability(args.duration, args.step), args.fmi)
    save_run(r, args.out)
    g = analysis.global_metrics(r)
    rows = [[side, f"{g.switch_initial[i]:.3f}", f"{g.switch_min[i]:.3f}", f"{g.back_in_domain[i]:.3f}",
             f"{g.inside_after[i]:.3f}", f"{g.outside_nn[i]:.3f}", f"{g.switch_final[i]:.3f}"] for i, side in enumerate(analysis.SIDES)]
    print(analysis.markdown(["arm", "M(0)", "min M", "first M = 1 (s)", "M = 1 after that (frac)", "time outside NN (frac)", "M(end)"], rows))
    print("max |e|/bound per axis:", " / ".join(f"{x:.3f}" for x in g.max_ratio))
    print("wrote", figures.global_figure(r, args.out / "global.png"))


def cmd_steps(args: argparse.Namespace) -> None:
    """The gann circle task at several communication steps: does the funnel hold?"""
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for step_ms in args.steps:
        r = run_with_bar(circle("gann", args.duration, step_ms * 1e-3), args.fmi)
        s = analysis.summarize(r)
        rows.append([f"{step_ms:g}", *(f"{x:.3f}" for x in s.max_ratio), "yes" if s.max_ratio.max() < 1 else "no",
                     f"{s.max_ratio_controller.max():.3f}", *(f"{x:.2e}" for x in s.last_max),
                     f"{s.saturated.max():.3f}", f"{s.outside_nn.max():.3f}", f"{r.wall_time:.2f}"])
    headers = ["step (ms)", "max abs(e)/bound x", "y", "theta", "funnel held", "same, controller's e",
               "max abs(e) last 5 s x", "y", "theta", "saturated", "outside NN", "wall (s)"]
    text = (f"# Communication-step study (gann, circle, {args.duration:g} s)\n\n"
            "True object-pose error against the funnel (9); 'controller's e' is the controller's own estimate\n"
            "(rigid-grasp kinematics). Saturated / outside NN: largest fraction of the run over the two arms.\n\n"
            + analysis.markdown(headers, rows) + "\n")
    print(text)
    (args.out / "step_study.md").write_text(text)


def cmd_timing(args: argparse.Namespace) -> None:
    """Median wall time of the gann circle run under fmpy, and the master's own share."""
    whole, walls, plant, controller = [], [], [], []
    for _ in range(args.runs):
        start = time.perf_counter()
        r = run_with_bar(circle("gann", args.duration, args.step), args.fmi)
        whole.append(time.perf_counter() - start)
        walls.append(r.wall_time)
        plant.append(r.fmu_time["plant"])
        controller.append(r.fmu_time["controller"])
    master = [w - p - c for w, p, c in zip(walls, plant, controller)]
    n_steps = round(args.duration / args.step)
    rows = []
    for name, xs in (("run() incl. extract, instantiate, free", whole), ("co-simulation (setup to terminate)", walls),
                     ("  plant FMU calls", plant), ("  controller FMU calls", controller),
                     ("  master (outside FMU calls)", master)):
        med = statistics.median(xs)
        rows.append([name, f"{med:.3f}", f"{min(xs):.3f}", f"{max(xs):.3f}", f"{med / statistics.median(walls):.1%}",
                     f"{med / n_steps * 1e6:.1f}"])
    print(f"gann circle, {args.duration:g} s at {args.step * 1e3:g} ms, {args.runs} runs "
          f"(median real-time factor {args.duration / statistics.median(walls):.1f})")
    print(analysis.markdown(["part", "median (s)", "min (s)", "max (s)", "of co-simulation", "per step (us)"], rows))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("package", help="package the release builds as FMUs in build/fmus/")
    sub.add_parser("ssp", help="write the circle task as an SSP 1.0 archive, build/ssp/GannCircle.ssp")

    def command(name: str, help_: str, duration: float = 20.0, out: bool = True,
                fmi: bool = True) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help_)
        p.add_argument("--duration", type=float, default=duration, help="simulated time (s)")
        if out:
            p.add_argument("--out", type=Path, default=Path("results"), help="output folder")
        if fmi:
            p.add_argument("--fmi", type=int, choices=FMI_VERSIONS, default=2,
                           help="FMI version of the FMUs (2: build/fmus, 3: build/fmus/fmi3)")
        return p

    p = command("circle", "circle task with gann, u1, u2: results, summary, figures")
    p.add_argument("--step", type=float, default=1e-3, help="communication step (s)")
    p.add_argument("--modes", nargs="+", choices=list(MODES), default=list(MODES))
    p.add_argument("--profile", type=int, choices=[0, 1], default=None,
                   help="controller law: 0 sampled-data (the FMU default), 1 the paper's (docs/robustness.md)")
    command("internal-force", "internal-force loop and per-arm tracking against the feed-forward squeeze, Fig. 8")
    p = command("global", "global-stability scenario (start outside the NN domain)", duration=10.0)
    p.add_argument("--step", type=float, default=1e-3, help="communication step (s)")
    p = command("steps", "communication-step study of the gann circle task")
    p.add_argument("--steps", type=float, nargs="+", default=[0.5, 1.0, 2.0, 5.0], help="steps (ms)")
    p = command("timing", "time the gann circle co-simulation", out=False)
    p.add_argument("--step", type=float, default=1e-3, help="communication step (s)")
    p.add_argument("--runs", type=int, default=5)

    p = sub.add_parser("oracle-ratio", help="time the Rust controller step (FMU) against the numpy oracle, same inputs")
    p.add_argument("--steps", type=int, default=200, help="communication points of the gann circle task replayed")
    p.add_argument("--reps", type=int, default=5, help="fresh FMU instances replaying them")
    p.add_argument("--cargo", action="store_true", help="also run `cargo bench -p gann` for the step without FMU")

    p = command("container", "container FMU of controller + plant (fmucontainer) against the bench", fmi=False)
    p = command("masters", "every third-party master (fmpy, fmucontainer, libcosim, fmi-sim) against the bench",
                fmi=False)
    p = command("soak", "one hour of the gann circle task: funnel, weights, finiteness per block", duration=3600.0)
    p.add_argument("--step", type=float, default=1e-3, help="communication step (s)")
    p.add_argument("--every", type=int, default=10, help="record every n-th communication point")
    p.add_argument("--block", type=float, default=600.0, help="statistics block (s)")
    p = command("robustness", "funnel on the true pose: step x coupling x plant for both profiles, Monte-Carlo")
    p.add_argument("--steps", type=float, nargs="+", default=[0.5, 1.0, 2.0, 5.0], help="steps (ms)")
    p.add_argument("--draws", type=int, default=100, help="Monte-Carlo draws (0: none)")
    p.add_argument("--seed", type=int, default=10)
    p.add_argument("--jobs", type=int, default=2, help="worker processes")
    p.add_argument("--mc", nargs="+", default=None, metavar="PROFILE,STEP_MS,COUPLING",
                   help="Monte-Carlo settings (default: 0,1,gauss-seidel 0,2,gauss-seidel 0,1,jacobi 1,1,gauss-seidel)")
    p.add_argument("--no-table", action="store_true", help="only the Monte-Carlo (written to monte_carlo.md)")
    p = sub.add_parser("fuzz", help="long run of the fuzz tests (layer call sequences, both FMUs, negative control)")
    p.add_argument("--cases", type=int, default=100_000, help="call-sequence cases of the layer fuzz")
    p.add_argument("--seed", type=int, default=None, help="fixed seed (default: drawn, printed on failure)")
    p = sub.add_parser("reference-results", help="write docs/reference/<Model>.csv, the decimated default circle run")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: docs/reference)")
    p = sub.add_parser("vartable", help="write docs/variables.md from the model descriptions")
    p.add_argument("--out", type=Path, default=None, help="output file (default: docs/variables.md)")

    p = sub.add_parser("sweep", help="run the draws of a sweep SPEC (TOML) on Dask, one Parquet row per draw")
    p.add_argument("spec", type=Path, help="SPEC file (docs/studies.md)")
    p.add_argument("--out", type=Path, default=None, help="results dataset (default: results/sweeps/<name>.parquet)")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--serial", action="store_true", help="run the draws one after the other in this process")
    p = sub.add_parser("sweep-report", help="PNG + Markdown summary of a sweep's results")
    p.add_argument("results", type=Path, help="results dataset written by `sweep`")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: <results>_report)")
    p = sub.add_parser("sweep-bench", help="sweep throughput on 1 and N workers and the per-run overhead")
    p.add_argument("--draws", type=int, default=8, help="draws per measurement")
    p.add_argument("--reps", type=int, default=3, help="interleaved repetitions")
    p.add_argument("--workers", type=int, default=None, help="workers of the parallel case (default: one per core)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated time per draw (s)")

    args = parser.parse_args(argv)
    if args.command == "package":
        package.main()
    elif args.command == "ssp":
        from . import ssp

        ssp.main()
    elif args.command == "fuzz":
        from . import fuzz

        raise SystemExit(0 if fuzz.main(args.cases, args.seed) else 1)
    elif args.command == "reference-results":
        from . import reference_results

        print("wrote", ", ".join(str(p) for p in reference_results.main(args.out)))
    elif args.command == "oracle-ratio":
        from . import oracle_ratio

        print(oracle_ratio.main(args.steps, args.reps, args.cargo))
    elif args.command == "robustness":
        from . import robustness

        print(robustness.main(args.steps, args.duration, args.draws, args.seed, args.jobs, args.out,
                              args.mc or robustness.MC_SETTINGS, not args.no_table))
    elif args.command in ("sweep", "sweep-report", "sweep-bench"):
        from . import sweep, sweep_report

        try:
            if args.command == "sweep":
                rows = sweep.run(args.spec, args.out, args.scheduler, args.workers, args.serial)
                print(sweep_report.headline(rows))
            elif args.command == "sweep-report":
                print("wrote", ", ".join(str(p) for p in sweep_report.main(args.results, args.out)))
            else:
                print(sweep_report.bench(args.draws, args.reps, args.workers, args.duration))
        except sweep.SpecError as err:
            raise SystemExit(f"error: {err}") from None
    elif args.command in ("container", "masters", "soak", "vartable"):
        from . import container, masters, soak, vartable

        if args.command == "masters":
            print(masters.report(args.duration, args.out))
        elif args.command == "container":
            print(container.report(args.duration, args.out))
        elif args.command == "soak":
            raise SystemExit(0 if soak.main(args.duration, args.step, args.every, args.block, args.out, args.fmi) else 1)
        else:
            print("wrote", vartable.main(args.out))
    else:
        {"circle": cmd_circle, "internal-force": cmd_internal_force, "global": cmd_global, "steps": cmd_steps, "timing": cmd_timing}[args.command](args)
