"""gann-bench: co-simulation bench of the GANN bimanual controller FMUs (also `python -m bench`).

Every numeric option is checked before anything runs; a bad value, an unknown `--set` name, a
missing FMU or an output folder that cannot be written is a one-line error with exit status 2.
The developer's commands (packaging, SSP, tables, reference results, fuzzing, timing) are gann-dev's.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .command import (
    STEP,
    CommandError,
    Fail,
    Tool,
    arg,
    count,
    fixed_step,
    non_negative,
    positive_milliseconds,
    positive_seconds,
    run_with_bar,
    simulation,
    whole_steps,
)
from .models import PLANTS
from .scenarios import COUPLINGS, MODES, circle, global_stability

TOOL = Tool("gann-bench", __doc__)
STEPS_MS = arg("--steps", type=positive_milliseconds, nargs="+", default=[0.5, 1.0, 2.0, 5.0], help="steps (ms)")


def on_steps_grid(args: argparse.Namespace, fail: Fail) -> None:
    """`--duration` is a whole number of each of `--steps` (ms)."""
    for ms in args.steps:
        whole_steps(fail, args.duration, ms * 1e-3, "--steps (ms)")


def mc_setting(text: str) -> str:
    """A Monte-Carlo setting PROFILE,STEP_MS,COUPLING of `robustness --mc`."""
    parts = text.split(",")
    try:
        ok = len(parts) == 3 and parts[0] in ("0", "1") and positive_milliseconds(parts[1]) and parts[2] in COUPLINGS
    except argparse.ArgumentTypeError:
        ok = False
    if not ok:
        raise argparse.ArgumentTypeError(f"must be PROFILE,STEP_MS,COUPLING with PROFILE 0 or 1, STEP_MS > 0 and "
                                         f"COUPLING one of {', '.join(COUPLINGS)} (got {text})")
    return text


def save_run(result, out: Path) -> None:
    from . import analysis

    result.save(out / f"{result.scenario}.npz")
    analysis.write_signals_csv(out / f"{result.scenario}.csv", result)


@TOOL.command(
    "circle", "circle task with gann, u1, u2: results, summary, figures", *simulation(), STEP,
    arg("--modes", nargs="+", choices=list(MODES), default=list(MODES)),
    arg("--profile", type=int, choices=[0, 1], default=None,
        help="controller law: 0 sampled-data (the FMU default), 1 the paper's (docs/robustness.md)"),
    arg("--plant", choices=list(PLANTS), default="rust",
        help="plant FMU: BimanualPlant (rust, default) or BimanualPlantMuJoCo (mujoco, FMI 2.0 only; docs/engines.md)"),
    out="folder")
def cmd_circle(args: argparse.Namespace) -> None:
    """The circle task with gann, u1 and u2: results, summary table, Figs. 6-9."""
    from . import analysis, figures

    out: Path = args.out
    results = {}
    for mode in args.modes:
        results[mode] = run_with_bar(args.overrides.apply(circle(mode, args.duration, args.step, args.profile)), args.fmi,
                                     args.plant)
        save_run(results[mode], out)
    summaries = [analysis.summarize(r) for r in results.values()]
    law = {None: "controller default", 0: "profile 0, sampled-data law", 1: "profile 1, the paper's law"}[args.profile]
    settings = "".join(f", {a}" for a in args.set) + (", MuJoCo plant" if args.plant == "mujoco" else "")
    text = (f"# Circle task: {args.duration:g} s, step {args.step * 1e3:g} ms ({law}{settings})\n\n"
            "Errors are measured on the true object pose from the plant; bounds are the funnel (9).\n\n"
            f"{analysis.markdown(*analysis.tracking_table(summaries))}\n\n"
            f"{analysis.markdown(*analysis.run_table(summaries))}\n")
    print(text)
    (out / "summary.md").write_text(text)
    analysis.write_summary_csv(out / "summary.csv", summaries)
    plots = [figures.fig6_tracking(results, out / "fig6_tracking.png"),
             figures.fig7_errors(results, out / "fig7_errors.png"),
             figures.fig7_errors_steady(results, out / "fig7_errors_steady.png")]
    if "gann" in results:
        plots += [figures.fig8_torques_forces(results, out / "fig8_torques_forces.png"),
                  figures.fig9_joints_weights(results, out / "fig9_joints_weights.png")]
    print("wrote", ", ".join(str(p) for p in [out / "summary.md", out / "summary.csv", *plots]))


@TOOL.command("internal-force", "internal-force loop and per-arm tracking against the feed-forward squeeze, Fig. 8",
              *simulation(), out="folder", checks=(fixed_step,))
def cmd_internal_force(args: argparse.Namespace) -> None:
    """Feed-forward squeeze against the internal-force loop, shared and per-arm tracking, two plants; Fig. 8."""
    from . import figures, internal_force

    rows, runs = internal_force.study(lambda s: run_with_bar(args.overrides.apply(s), args.fmi), args.duration)
    text = internal_force.report(rows, args.duration)
    print(text)
    (args.out / "internal_force.md").write_text(text)
    print("wrote", args.out / "internal_force.md", figures.fig8_internal_force(runs, args.out / "fig8_internal_force.png"))


@TOOL.command("global", "global-stability scenario (start outside the NN domain)", *simulation(10.0), STEP,
              out="folder")
def cmd_global(args: argparse.Namespace) -> None:
    """Start outside the NN domain with the error inside the funnel; plot the recovery."""
    from . import analysis, figures

    r = run_with_bar(args.overrides.apply(global_stability(args.duration, args.step)), args.fmi)
    save_run(r, args.out)
    g = analysis.global_metrics(r)
    rows = [[side, f"{g.switch_initial[i]:.3f}", f"{g.switch_min[i]:.3f}", f"{g.back_in_domain[i]:.3f}",
             f"{g.inside_after[i]:.3f}", f"{g.outside_nn[i]:.3f}", f"{g.switch_final[i]:.3f}"] for i, side in enumerate(analysis.SIDES)]
    print(analysis.markdown(["arm", "M(0)", "min M", "first M = 1 (s)", "M = 1 after that (frac)", "time outside NN (frac)", "M(end)"], rows))
    print("max |e|/bound per axis:", " / ".join(f"{x:.3f}" for x in g.max_ratio))
    print("wrote", figures.global_figure(r, args.out / "global.png"))


@TOOL.command("steps", "communication-step study of the gann circle task", *simulation(), STEPS_MS, out="folder",
              checks=(on_steps_grid,))
def cmd_steps(args: argparse.Namespace) -> None:
    """The gann circle task at several communication steps: does the funnel hold?"""
    from . import analysis

    rows = []
    for step_ms in args.steps:
        r = run_with_bar(args.overrides.apply(circle("gann", args.duration, step_ms * 1e-3)), args.fmi)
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


@TOOL.command("container", "container FMU of controller + plant (fmucontainer) against the bench",
              *simulation(fmi=False), out="folder", checks=(fixed_step,))
def cmd_container(args: argparse.Namespace) -> None:
    from . import container

    print(container.report(args.duration, args.out, overrides=args.overrides))


@TOOL.command("masters", "every third-party master (fmpy, fmucontainer, libcosim, fmi-sim) against the bench",
              *simulation(fmi=False), out="folder", checks=(fixed_step,))
def cmd_masters(args: argparse.Namespace) -> None:
    from . import masters

    print(masters.report(args.duration, args.out, args.overrides))


def every_divides(args: argparse.Namespace, fail: Fail) -> None:
    """`soak --every` divides the number of communication steps."""
    steps = round(args.duration / args.step)
    if steps % args.every:
        fail(f"--every {args.every} must divide the {steps} communication steps of --duration / --step")


@TOOL.command(
    "soak", "one hour of the gann circle task: funnel, weights, finiteness per block", *simulation(3600.0), STEP,
    arg("--every", type=count, default=10, help="record every n-th communication point"),
    arg("--block", type=positive_seconds, default=600.0, help="statistics block (s)"),
    out="folder", checks=(every_divides,))
def cmd_soak(args: argparse.Namespace) -> None:
    from . import soak

    verdict = soak.main(args.duration, args.step, args.every, args.block, args.out, args.fmi, args.overrides)
    raise SystemExit(0 if verdict == soak.PASS else 1)


def on_mc_grid(args: argparse.Namespace, fail: Fail) -> None:
    """`--duration` is a whole number of the step of each `robustness --mc` setting."""
    for setting in args.mc or []:
        whole_steps(fail, args.duration, float(setting.split(",")[1]) * 1e-3, "--mc step (ms)")


@TOOL.command(
    "robustness", "funnel on the true pose: step x coupling x plant for both profiles, Monte-Carlo", *simulation(),
    STEPS_MS,
    arg("--draws", type=non_negative, default=100, help="Monte-Carlo draws (0: none)"),
    arg("--seed", type=non_negative, default=10),
    arg("--jobs", type=count, default=2, help="worker processes"),
    arg("--mc", type=mc_setting, nargs="+", default=None, metavar="PROFILE,STEP_MS,COUPLING",
        help="Monte-Carlo settings (default: 0,1,gauss-seidel 0,2,gauss-seidel 0,1,jacobi 1,1,gauss-seidel)"),
    arg("--no-table", action="store_true", help="only the Monte-Carlo (written to monte_carlo.md)"),
    out="folder", checks=(on_steps_grid, on_mc_grid))
def cmd_robustness(args: argparse.Namespace) -> None:
    from . import robustness

    print(robustness.main(args.steps, args.duration, args.draws, args.seed, args.jobs, args.out,
                          args.mc or robustness.MC_SETTINGS, not args.no_table, args.overrides))


@TOOL.command(
    "sweep", "run the draws of a sweep SPEC (TOML) on Dask, one Parquet row per draw",
    arg("spec", type=Path, help="SPEC file (docs/studies.md)"),
    arg("--out", type=Path, default=None, help="results dataset (default: ./results/sweeps/<name>.parquet)"),
    arg("--scheduler", default=None, help="address of an existing Dask scheduler (default: a LocalCluster)"),
    arg("--workers", type=count, default=None, help="LocalCluster worker processes (default: one per core)"),
    arg("--serial", action="store_true", help="run the draws one after the other in this process"))
def cmd_sweep(args: argparse.Namespace) -> None:
    from . import sweep, sweep_report

    try:
        print(sweep_report.headline(sweep.run(args.spec, args.out, args.scheduler, args.workers, args.serial)))
    except sweep.SpecError as err:
        raise CommandError(str(err)) from None


@TOOL.command(
    "sweep-report", "PNG + Markdown summary of a sweep's results",
    arg("results", type=Path, help="results dataset written by `sweep`"),
    arg("--out", type=Path, default=None, help="output folder (default: <results>_report)"),
    out="folder")
def cmd_sweep_report(args: argparse.Namespace) -> None:
    from . import sweep, sweep_report

    if not args.results.exists():
        raise CommandError(f"{args.results}: no such results dataset (write one with `{TOOL.prog} sweep SPEC`)")
    try:
        print("wrote", ", ".join(str(p) for p in sweep_report.main(args.results, args.out)))
    except sweep.SpecError as err:
        raise CommandError(str(err)) from None
    except (OSError, ValueError) as err:  # pyarrow's ArrowInvalid is a ValueError
        raise CommandError(f"{args.results}: not a results dataset written by `{TOOL.prog} sweep` ({err})") from None


def main(argv: list[str] | None = None) -> None:
    TOOL.main(argv)
