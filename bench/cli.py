"""gann-bench: co-simulation bench of the GANN bimanual controller FMUs (also `python -m bench`).

Every numeric option is checked before anything runs; a bad value, an unknown `--set` name, a
missing FMU or an output folder that cannot be written is a one-line error with exit status 2.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import NoReturn

from . import paths
from .scenarios import COUPLINGS, MODES, Scenario, circle, global_stability

PROG = "gann-bench"
TRACEBACK_ENV = "GANN_BENCH_TRACEBACK"
"""Set (to anything) to get the Python traceback of an unexpected failure instead of its one line."""
SIMULATING = ("circle", "internal-force", "global", "steps", "timing", "soak", "robustness", "container", "masters")
"""Commands that run the FMUs and take `--set`."""
IN_CHECKOUT = ("package", "fuzz", "oracle-ratio", "vartable")
"""Commands that need the repository (cargo builds, tests/, modeldescription/), not only the FMUs."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, `<prog>: error: <what>`, with exit status 2."""

    def error(self, message: str) -> NoReturn:
        own = re.fullmatch(r"argument (\S+): (must .*)", message)  # the checks below say "must ..."
        self.exit(2, f"{self.prog}: error: {f'{own[1]} {own[2]}' if own else message}\n")


class Formatter(argparse.RawDescriptionHelpFormatter):
    """Help with one line per sub-command and option."""

    def __init__(self, prog: str):
        super().__init__(prog, max_help_position=24, width=120)
        self._action_max_length = 22  # room for the longest sub-command name at its deeper indent


def positive(unit: str) -> Callable[[str], float]:
    """A type: a finite number > 0 of `unit`s."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"must be a positive number of {unit} (got {text})")
        return value

    parse.__name__ = f"positive number of {unit}"
    return parse


positive_seconds, positive_milliseconds = positive("seconds"), positive("milliseconds")


def whole(minimum: int) -> Callable[[str], int]:
    """A type: a whole number >= `minimum`."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be a whole number >= {minimum} (got {text})")
        return value

    parse.__name__ = f"whole number >= {minimum}"
    return parse


count, non_negative = whole(1), whole(0)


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


def assignment(text: str) -> str:
    """The form of a `--set` (fmu.NAME=VALUE); the name and value are checked against the FMUs later."""
    from .overrides import OverrideError, split

    try:
        split(text)
    except OverrideError as err:
        raise argparse.ArgumentTypeError(f"must be fmu.NAME=VALUE: {err}") from None
    return text


def whole_steps(fail: Callable[[str], NoReturn], duration: float, step: float, step_option: str) -> None:
    """`duration` must be a whole number of `step`s: the master's communication grid (bench/master.py)."""
    n = round(duration / step)
    if n < 1 or abs(n * step - duration) > 1e-9 * max(duration, 1.0):
        fail(f"--duration {duration:g} s must be a whole number of {step_option} {step:g} s steps")


def check(args: argparse.Namespace, fail: Callable[[str], NoReturn], with_fmus: bool = True) -> None:
    """Checks across options and, `with_fmus`, that the FMUs exist, before anything runs; `--set` against
    the model descriptions (sets `args.overrides`), before the first build those of the checkout."""
    if args.command in IN_CHECKOUT and paths.CHECKOUT is None:
        fail(f"needs the repository checkout, this bench is installed in {paths.PACKAGE.parent} "
             "(run `python -m bench` or an editable install from the repository)")
    step = getattr(args, "step", None)
    if step is not None:
        whole_steps(fail, args.duration, step, "--step")
    if args.command in ("steps", "robustness"):
        for ms in args.steps:
            whole_steps(fail, args.duration, ms * 1e-3, "--steps (ms)")
    for setting in getattr(args, "mc", None) or []:
        whole_steps(fail, args.duration, float(setting.split(",")[1]) * 1e-3, "--mc step (ms)")
    if args.command in ("internal-force", "container", "masters", "sweep-bench"):
        whole_steps(fail, args.duration, 1e-3, "the fixed step")
    if args.command == "soak":
        steps = round(args.duration / args.step)
        if steps % args.every:
            fail(f"--every {args.every} must divide the {steps} communication steps of --duration / --step")
    if args.command in SIMULATING:
        from .overrides import parse

        if getattr(args, "plant", "rust") == "mujoco" and getattr(args, "fmi", 2) != 2:
            fail("--plant mujoco: BimanualPlantMuJoCo is an FMI 2.0 FMU only (use --fmi 2)")
        if with_fmus:
            fmi = getattr(args, "fmi", 2)
            plant = "BimanualPlantMuJoCo" if getattr(args, "plant", "rust") == "mujoco" else "BimanualPlant"
            for model in (plant, "GannController"):
                paths.fmu_path(model, fmi)
        if with_fmus or paths.CHECKOUT is not None:  # before the first build: the reviewed descriptions
            args.overrides = parse(args.set)
            if args.set:
                shared_parameters_agree(args.overrides, fail)


def shared_parameters_agree(overrides, fail: Callable[[str], NoReturn]) -> None:
    """The `--set` values keep the parameters both FMUs declare equal (`coupling.check_shared_parameters`)."""
    from .coupling import check_shared_parameters
    from .variables import read_variables

    values = {}
    for prefix, model in (("plant", "BimanualPlant"), ("controller", "GannController")):
        start = read_variables(prefix, paths.description(model)).start_values()
        values.update({f"{prefix}.{k}": float(v) for k, v in {**start, **getattr(overrides, prefix)}.items()})
    try:
        check_shared_parameters(values)
    except ValueError as err:
        fail(f"{err} (--set both)")


WRITES_FOLDER = (*SIMULATING, "sweep-report", "reference-results")
"""Commands whose `--out` is a folder (`vartable`'s is a file)."""


def output_path(args: argparse.Namespace) -> Path | None:
    """The folder a command writes into, checked and created before it runs (None: its default)."""
    out = getattr(args, "out", None)
    if out is None or args.command not in (*WRITES_FOLDER, "vartable"):
        return None
    return out.parent if args.command == "vartable" else out


@contextmanager
def output_folder(path: Path | None, fail: Callable[[str], NoReturn]) -> Iterator[None]:
    """Create the output folder `path` (and its missing parents) now; if the command then fails, remove
    what it created that is still empty."""
    if path is None:
        yield
        return
    created = [p for p in (path, *path.parents) if not p.exists()]  # deepest first

    def remove_empty() -> None:
        for p in created:
            try:
                p.rmdir()
            except OSError:
                return

    if path.exists() and not path.is_dir():
        fail(f"--out {path} is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as err:
        remove_empty()
        fail(f"--out {path}: cannot write there ({err.strerror or err})")
    try:
        yield
    except BaseException:
        remove_empty()
        raise


# ----------------------------------------------------------------------------------------------
# commands


def run_with_bar(scenario: Scenario, fmi: int = 2, plant: str = "rust"):
    """Run one scenario on the FMUs of FMI version `fmi`, the plant of engine `plant`
    (`master.PLANTS`), with a tqdm progress bar."""
    from tqdm import tqdm

    from .master import PLANTS, run

    with tqdm(total=round(scenario.duration / scenario.step), desc=scenario.name, unit="step", unit_scale=True,
              leave=False) as bar:
        result = run(scenario, progress=bar.update, fmi=fmi, plant_model=PLANTS[plant])
    print(f"{scenario.name} (FMI {fmi}): {scenario.duration:g} s simulated in {result.wall_time:.2f} s "
          f"(real-time factor {result.real_time_factor:.1f})")
    return result


def save_run(result, out: Path) -> None:
    from . import analysis

    result.save(out / f"{result.scenario}.npz")
    analysis.write_signals_csv(out / f"{result.scenario}.csv", result)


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


def cmd_internal_force(args: argparse.Namespace) -> None:
    """Feed-forward squeeze against the internal-force loop, shared and per-arm tracking, two plants; Fig. 8."""
    from . import figures, internal_force

    rows, runs = internal_force.study(lambda s: run_with_bar(args.overrides.apply(s), args.fmi), args.duration)
    text = internal_force.report(rows, args.duration)
    print(text)
    (args.out / "internal_force.md").write_text(text)
    print("wrote", args.out / "internal_force.md", figures.fig8_internal_force(runs, args.out / "fig8_internal_force.png"))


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


def cmd_timing(args: argparse.Namespace) -> None:
    """Median wall time of the gann circle run under fmpy, split between the FMUs' steps, the get/set
    calls and the master's Python loop."""
    from . import analysis

    whole_runs, walls, parts = [], [], {k: [] for k in ("plant", "controller", "plant.step", "controller.step")}
    for _ in range(args.runs):
        start = time.perf_counter()
        r = run_with_bar(args.overrides.apply(circle("gann", args.duration, args.step)), args.fmi)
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
    print(f"gann circle, {args.duration:g} s at {args.step * 1e3:g} ms, {args.runs} runs "
          f"(median real-time factor {args.duration / statistics.median(walls):.1f})")
    print(analysis.markdown(["part", "median (s)", "min (s)", "max (s)", "of co-simulation", "per step (us)"], rows))


def cmd_soak(args: argparse.Namespace) -> None:
    from . import soak

    verdict = soak.main(args.duration, args.step, args.every, args.block, args.out, args.fmi, args.overrides)
    raise SystemExit(0 if verdict == soak.PASS else 1)


def cmd_robustness(args: argparse.Namespace) -> None:
    from . import robustness

    print(robustness.main(args.steps, args.duration, args.draws, args.seed, args.jobs, args.out,
                          args.mc or robustness.MC_SETTINGS, not args.no_table, args.overrides))


def cmd_container(args: argparse.Namespace) -> None:
    from . import container

    print(container.report(args.duration, args.out, overrides=args.overrides))


def cmd_masters(args: argparse.Namespace) -> None:
    from . import masters

    print(masters.report(args.duration, args.out, args.overrides))


def cmd_package(_args: argparse.Namespace) -> None:
    from . import package

    package.main()


def cmd_ssp(_args: argparse.Namespace) -> None:
    from . import ssp

    ssp.main()


def cmd_fuzz(args: argparse.Namespace) -> None:
    from . import fuzz

    raise SystemExit(0 if fuzz.main(args.cases, args.seed) else 1)


def cmd_oracle_ratio(args: argparse.Namespace) -> None:
    from . import oracle_ratio

    print(oracle_ratio.main(args.steps, args.reps, args.cargo))


def cmd_reference_results(args: argparse.Namespace) -> None:
    from . import reference_results

    print("wrote", ", ".join(str(p) for p in reference_results.main(args.out)))


def cmd_vartable(args: argparse.Namespace) -> None:
    from . import vartable

    print("wrote", vartable.main(args.out))


class CommandError(Exception):
    """A command's one-line refusal of its input (exit status 2)."""


def cmd_sweep(args: argparse.Namespace) -> None:
    from . import sweep, sweep_report

    try:
        print(sweep_report.headline(sweep.run(args.spec, args.out, args.scheduler, args.workers, args.serial)))
    except sweep.SpecError as err:
        raise CommandError(str(err)) from None


def cmd_sweep_report(args: argparse.Namespace) -> None:
    from . import sweep, sweep_report

    if not args.results.exists():
        raise CommandError(f"{args.results}: no such results dataset (write one with `{PROG} sweep SPEC`)")
    try:
        print("wrote", ", ".join(str(p) for p in sweep_report.main(args.results, args.out)))
    except sweep.SpecError as err:
        raise CommandError(str(err)) from None
    except (OSError, ValueError) as err:  # pyarrow's ArrowInvalid is a ValueError
        raise CommandError(f"{args.results}: not a results dataset written by `{PROG} sweep` ({err})") from None


def cmd_sweep_bench(args: argparse.Namespace) -> None:
    from . import sweep_report

    print(sweep_report.bench(args.draws, args.reps, args.workers, args.duration))


# ----------------------------------------------------------------------------------------------
# parser


def parser() -> tuple[Parser, dict[str, Parser]]:
    """The parser of `gann-bench` and its sub-command parsers by name."""
    fmus_help = (f"folder of the FMUs (default: ${paths.ENV}, else build/fmus of the checkout, else ./build/fmus); "
                 "FMI 3.0 FMUs in its fmi3/")
    main_parser = Parser(prog=PROG, description=__doc__, formatter_class=Formatter)
    main_parser.add_argument("--fmus", type=Path, metavar="DIR", help=fmus_help)
    main_parser.add_argument("--check", action="store_true",
                             help="only check the command's options and exit; without the FMUs, the checks of --set "
                                  "and of the FMU folder wait for the run (./run checks before it builds)")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--fmus", type=Path, metavar="DIR", default=argparse.SUPPRESS, help=fmus_help)
    sub = main_parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    subs: dict[str, Parser] = {}

    def add(name: str, help_: str) -> Parser:
        subs[name] = sub.add_parser(name, help=help_, description=help_, parents=[common], formatter_class=Formatter)
        return subs[name]

    def simulation(name: str, help_: str, duration: float = 20.0, out: bool = True, fmi: bool = True) -> Parser:
        p = add(name, help_)
        p.add_argument("--duration", type=positive_seconds, default=duration, help="simulated time (s)")
        if out:
            p.add_argument("--out", type=Path, default=Path("results"), help="output folder (default: ./results)")
        if fmi:
            p.add_argument("--fmi", type=int, choices=paths.FMI_VERSIONS, default=2,
                           help="FMI version of the FMUs (2: the FMU folder, 3: its fmi3/)")
        p.add_argument("--set", type=assignment, action="append", default=[], metavar="FMU.NAME=VALUE",
                       help="parameter override, repeatable; FMU is plant, controller or reference "
                            "(e.g. --set plant.object.mass=0.3)")
        return p

    def step_option(p: Parser) -> None:
        p.add_argument("--step", type=positive_seconds, default=1e-3, help="communication step (s)")

    add("package", "package the release builds as FMUs into the FMU folder (build/fmus/)")
    add("ssp", "write the circle task as an SSP 1.0 archive, ssp/GannCircle.ssp beside the FMU folder")
    p = simulation("circle", "circle task with gann, u1, u2: results, summary, figures")
    step_option(p)
    p.add_argument("--modes", nargs="+", choices=list(MODES), default=list(MODES))
    p.add_argument("--profile", type=int, choices=[0, 1], default=None,
                   help="controller law: 0 sampled-data (the FMU default), 1 the paper's (docs/robustness.md)")
    p.add_argument("--plant", choices=["rust", "mujoco"], default="rust",
                   help="plant FMU: BimanualPlant (rust, default) or BimanualPlantMuJoCo (mujoco, FMI 2.0 only; "
                        "docs/engines.md)")
    simulation("internal-force", "internal-force loop and per-arm tracking against the feed-forward squeeze, Fig. 8")
    step_option(simulation("global", "global-stability scenario (start outside the NN domain)", duration=10.0))
    p = simulation("steps", "communication-step study of the gann circle task")
    p.add_argument("--steps", type=positive_milliseconds, nargs="+", default=[0.5, 1.0, 2.0, 5.0], help="steps (ms)")
    p = simulation("timing", "time the gann circle co-simulation", out=False)
    step_option(p)
    p.add_argument("--runs", type=count, default=5, help="timed runs (>= 1)")
    p = add("oracle-ratio", "time the Rust controller step (FMU) against the numpy oracle, same inputs")
    p.add_argument("--steps", type=count, default=200, help="communication points of the gann circle task replayed")
    p.add_argument("--reps", type=count, default=5, help="fresh FMU instances replaying them")
    p.add_argument("--cargo", action="store_true", help="also run `cargo bench -p gann` for the step without FMU")
    simulation("container", "container FMU of controller + plant (fmucontainer) against the bench", fmi=False)
    simulation("masters", "every third-party master (fmpy, fmucontainer, libcosim, fmi-sim) against the bench", fmi=False)
    p = simulation("soak", "one hour of the gann circle task: funnel, weights, finiteness per block", duration=3600.0)
    step_option(p)
    p.add_argument("--every", type=count, default=10, help="record every n-th communication point")
    p.add_argument("--block", type=positive_seconds, default=600.0, help="statistics block (s)")
    p = simulation("robustness", "funnel on the true pose: step x coupling x plant for both profiles, Monte-Carlo")
    p.add_argument("--steps", type=positive_milliseconds, nargs="+", default=[0.5, 1.0, 2.0, 5.0], help="steps (ms)")
    p.add_argument("--draws", type=non_negative, default=100, help="Monte-Carlo draws (0: none)")
    p.add_argument("--seed", type=non_negative, default=10)
    p.add_argument("--jobs", type=count, default=2, help="worker processes")
    p.add_argument("--mc", type=mc_setting, nargs="+", default=None, metavar="PROFILE,STEP_MS,COUPLING",
                   help="Monte-Carlo settings (default: 0,1,gauss-seidel 0,2,gauss-seidel 0,1,jacobi 1,1,gauss-seidel)")
    p.add_argument("--no-table", action="store_true", help="only the Monte-Carlo (written to monte_carlo.md)")
    p = add("fuzz", "long run of the fuzz tests (layer call sequences, both FMUs, negative control)")
    p.add_argument("--cases", type=count, default=100_000, help="call-sequence cases of the layer fuzz")
    p.add_argument("--seed", type=non_negative, default=None, help="fixed seed (default: drawn, printed on failure)")
    p = add("reference-results", "write docs/reference/<Model>.csv, the decimated default circle run")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: docs/reference)")
    p = add("vartable", "write docs/variables.md from the model descriptions of the checkout")
    p.add_argument("--out", type=Path, default=None, help="output file (default: docs/variables.md)")
    p = add("sweep", "run the draws of a sweep SPEC (TOML) on Dask, one Parquet row per draw")
    p.add_argument("spec", type=Path, help="SPEC file (docs/studies.md)")
    p.add_argument("--out", type=Path, default=None, help="results dataset (default: ./results/sweeps/<name>.parquet)")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=count, default=None, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--serial", action="store_true", help="run the draws one after the other in this process")
    p = add("sweep-report", "PNG + Markdown summary of a sweep's results")
    p.add_argument("results", type=Path, help="results dataset written by `sweep`")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: <results>_report)")
    p = add("sweep-bench", "sweep throughput on 1 and N workers and the per-run overhead")
    p.add_argument("--draws", type=count, default=8, help="draws per measurement")
    p.add_argument("--reps", type=count, default=3, help="interleaved repetitions")
    p.add_argument("--workers", type=count, default=None, help="workers of the parallel case (default: one per core)")
    p.add_argument("--duration", type=positive_seconds, default=20.0, help="simulated time per draw (s)")
    return main_parser, subs


COMMANDS: dict[str, Callable[[argparse.Namespace], None]] = {
    "package": cmd_package, "ssp": cmd_ssp, "circle": cmd_circle, "internal-force": cmd_internal_force,
    "global": cmd_global, "steps": cmd_steps, "timing": cmd_timing, "oracle-ratio": cmd_oracle_ratio,
    "container": cmd_container, "masters": cmd_masters, "soak": cmd_soak, "robustness": cmd_robustness,
    "fuzz": cmd_fuzz, "reference-results": cmd_reference_results, "vartable": cmd_vartable, "sweep": cmd_sweep, "sweep-report": cmd_sweep_report,
    "sweep-bench": cmd_sweep_bench,
}


def main(argv: list[str] | None = None) -> None:
    main_parser, subs = parser()
    args = main_parser.parse_args(argv)
    command = subs[args.command]
    if args.fmus is not None:
        if not args.fmus.is_dir():
            command.error(f"--fmus {args.fmus} is not a folder")
        paths.use_fmus(args.fmus)
    from .overrides import OverrideError
    from .slave import FMUError

    try:
        if args.check:
            fmi = getattr(args, "fmi", 2)
            built = all((paths.fmu_folder(fmi) / f"{m}.fmu").is_file() for m in ("BimanualPlant", "GannController"))
            check(args, command.error, with_fmus=built)
            return
        check(args, command.error)
        out = output_path(args)
        with output_folder(out, command.error):
            COMMANDS[args.command](args)
    except (paths.MissingFMU, OverrideError, CommandError) as err:
        command.error(str(err))
    except FMUError as err:
        print(f"{command.prog}: error: {err}", file=sys.stderr)
        raise SystemExit(1) from None
    except KeyboardInterrupt:
        command.exit(130, f"{command.prog}: interrupted\n")
    except OSError as err:  # a file or folder a command reads or writes
        command.error(f"{err.strerror or err}{f': {err.filename}' if err.filename else ''}")
    except Exception as err:  # never a traceback (docs/cli.md); the environment variable shows it
        if os.environ.get(TRACEBACK_ENV):
            raise
        first = (str(err).strip().splitlines() or [""])[0]
        command.error(f"{type(err).__name__}: {first} (an unexpected failure: {TRACEBACK_ENV}=1 shows the traceback)")
