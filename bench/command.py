"""What the bench's two command-line tools share: `gann-bench` (bench/cli.py) and `gann-dev` (bench/dev.py).

A tool is a `Tool`, a registry of commands; each command is declared once, by the decorator
`Tool.command`, with its name, one-line help, arguments (`arg`) and checks, above the function
that runs it. The parser, the help, the checks before anything runs, the output folder and the
one-line errors (docs/cli.md) follow from those declarations:

* a command that takes `--set` simulates: its `--set` values are checked against the model
  descriptions and the FMUs it runs must exist;
* `--duration` must be a whole number of `--step`s;
* `out="folder"` (or `"file"`): `--out` (or its folder) is created after every check has passed and
  removed again, if still empty, when the command fails;
* `checkout=True`: the command needs the repository (cargo builds, tests/, modeldescription/).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, NoReturn

from . import paths
from .models import CONTROLLER, PLANT, PLANTS
from .scenarios import Scenario

TRACEBACK_ENV = "GANN_BENCH_TRACEBACK"
"""Set (to anything) to get the Python traceback of an unexpected failure instead of its one line."""

Fail = Callable[[str], NoReturn]
Check = Callable[[argparse.Namespace, Fail], None]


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


class CommandError(Exception):
    """A command's one-line refusal of its input (exit status 2)."""


# ----------------------------------------------------------------------------------------------
# argument types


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


def assignment(text: str) -> str:
    """The form of a `--set` (fmu.NAME=VALUE); the name and value are checked against the FMUs later."""
    from .overrides import OverrideError, split

    try:
        split(text)
    except OverrideError as err:
        raise argparse.ArgumentTypeError(f"must be fmu.NAME=VALUE: {err}") from None
    return text


# ----------------------------------------------------------------------------------------------
# arguments and checks that several commands share


@dataclass(frozen=True)
class Arg:
    """One argument of a command: `add_argument(*flags, **settings)`."""

    flags: tuple[str, ...]
    settings: dict[str, Any]


def arg(*flags: str, **settings: Any) -> Arg:
    return Arg(flags, settings)


def duration(default: float = 20.0) -> Arg:
    return arg("--duration", type=positive_seconds, default=default, help="simulated time (s)")


STEP = arg("--step", type=positive_seconds, default=1e-3, help="communication step (s)")
OUT = arg("--out", type=Path, default=Path("results"), help="output folder (default: ./results)")
FMI = arg("--fmi", type=int, choices=paths.FMI_VERSIONS, default=2,
          help="FMI version of the FMUs (2: the FMU folder, 3: its fmi3/)")
SET = arg("--set", type=assignment, action="append", default=[], metavar="FMU.NAME=VALUE",
          help="parameter override, repeatable; FMU is plant, controller or reference (e.g. --set plant.object.mass=0.3)")


def simulation(simulated: float = 20.0, out: bool = True, fmi: bool = True) -> tuple[Arg, ...]:
    """The arguments of a command that simulates: `--duration`, `--out` (a folder), `--fmi`, `--set`."""
    return (duration(simulated), *((OUT,) if out else ()), *((FMI,) if fmi else ()), SET)


def whole_steps(fail: Fail, simulated: float, step: float, step_option: str) -> None:
    """`simulated` must be a whole number of `step`s: the master's communication grid (bench/master.py)."""
    n = round(simulated / step)
    if n < 1 or abs(n * step - simulated) > 1e-9 * max(simulated, 1.0):
        fail(f"--duration {simulated:g} s must be a whole number of {step_option} {step:g} s steps")


def fixed_step(args: argparse.Namespace, fail: Fail) -> None:
    """A command that runs at the bench's fixed 1 ms step."""
    whole_steps(fail, args.duration, 1e-3, "the fixed step")


# ----------------------------------------------------------------------------------------------
# commands and tools


@dataclass(frozen=True)
class Command:
    """One command of a tool: what `Tool.command` declares."""

    name: str
    help: str
    run: Callable[[argparse.Namespace], None]
    args: tuple[Arg, ...] = ()
    out: Literal["folder", "file"] | None = None
    """What `--out` names, created before the command runs; None: the command creates its output itself."""
    checks: tuple[Check, ...] = ()
    """Checks across its options, after those of every command (see the module docstring)."""
    checkout: bool = False


@dataclass
class Tool:
    """A command-line tool: its name, description and commands, in the order of their declaration."""

    prog: str
    description: str
    commands: dict[str, Command] = field(default_factory=dict)

    def command(self, name: str, help_: str, *args: Arg, out: Literal["folder", "file"] | None = None,
                checks: tuple[Check, ...] = (), checkout: bool = False):
        """Declare the decorated function as the command `name` (see `Command`)."""

        def register(run: Callable[[argparse.Namespace], None]) -> Callable[[argparse.Namespace], None]:
            if name in self.commands:
                raise ValueError(f"{self.prog}: command {name!r} declared twice")
            self.commands[name] = Command(name, help_, run, args, out, checks, checkout)
            return run

        return register

    def parser(self) -> tuple[Parser, dict[str, Parser]]:
        """The parser of the tool and its sub-command parsers by name."""
        fmus_help = (f"folder of the FMUs (default: ${paths.ENV}, else build/fmus of the checkout, else ./build/fmus); "
                     "FMI 3.0 FMUs in its fmi3/")
        main_parser = Parser(prog=self.prog, description=self.description, formatter_class=Formatter)
        main_parser.add_argument("--fmus", type=Path, metavar="DIR", help=fmus_help)
        main_parser.add_argument("--check", action="store_true",
                                 help="only check the command's options and exit; without the FMUs, the checks of "
                                      "--set and of the FMU folder wait for the run (./run checks before it builds)")
        common = argparse.ArgumentParser(add_help=False)
        common.add_argument("--fmus", type=Path, metavar="DIR", default=argparse.SUPPRESS, help=fmus_help)
        sub = main_parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
        subs: dict[str, Parser] = {}
        for c in self.commands.values():
            subs[c.name] = sub.add_parser(c.name, help=c.help, description=c.help, parents=[common],
                                          formatter_class=Formatter)
            for a in c.args:
                subs[c.name].add_argument(*a.flags, **a.settings)
        return main_parser, subs

    def main(self, argv: list[str] | None = None) -> None:
        """Parse `argv` (default: the process's), check, create the output folder and run the command;
        every failure is one line (docs/cli.md)."""
        main_parser, subs = self.parser()
        args = main_parser.parse_args(argv)
        command, sub_parser = self.commands[args.command], subs[args.command]
        if args.fmus is not None:
            if not args.fmus.is_dir():
                sub_parser.error(f"--fmus {args.fmus} is not a folder")
            paths.use_fmus(args.fmus)
        from .overrides import OverrideError
        from .slave import FMUError

        try:
            if args.check:
                fmi = getattr(args, "fmi", 2)
                built = all((paths.fmu_folder(fmi) / f"{m}.fmu").is_file() for m in (PLANT, CONTROLLER))
                check(command, args, sub_parser.error, with_fmus=built)
                return
            check(command, args, sub_parser.error)
            with output_folder(output_path(command, args), sub_parser.error):
                command.run(args)
        except (paths.MissingFMU, OverrideError, CommandError) as err:
            sub_parser.error(str(err))
        except FMUError as err:
            print(f"{sub_parser.prog}: error: {err}", file=sys.stderr)
            raise SystemExit(1) from None
        except KeyboardInterrupt:
            sub_parser.exit(130, f"{sub_parser.prog}: interrupted\n")
        except OSError as err:  # a file or folder a command reads or writes
            sub_parser.error(f"{err.strerror or err}{f': {err.filename}' if err.filename else ''}")
        except Exception as err:  # never a traceback (docs/cli.md); the environment variable shows it
            if os.environ.get(TRACEBACK_ENV):
                raise
            first = (str(err).strip().splitlines() or [""])[0]
            sub_parser.error(f"{type(err).__name__}: {first} (an unexpected failure: {TRACEBACK_ENV}=1 shows the "
                             "traceback)")


def check(command: Command, args: argparse.Namespace, fail: Fail, with_fmus: bool = True) -> None:
    """The checks before anything runs (see the module docstring); `with_fmus`: also that the FMUs exist, and
    `--set` against their model descriptions (before the first build: those of the checkout). Sets
    `args.overrides` of a command that simulates."""
    if command.checkout and paths.CHECKOUT is None:
        fail(f"needs the repository checkout, this bench is installed in {paths.PACKAGE.parent} "
             f"(run `./run {command.name}` in the repository, or an editable install of it)")
    if getattr(args, "step", None) is not None:
        whole_steps(fail, args.duration, args.step, "--step")
    for c in command.checks:
        c(args, fail)
    if "set" in vars(args):
        from .overrides import parse

        fmi, plant = getattr(args, "fmi", 2), PLANTS[getattr(args, "plant", "rust")]
        if plant != PLANT and fmi != 2:
            fail(f"--plant {args.plant}: {plant} is an FMI 2.0 FMU only (use --fmi 2)")
        if with_fmus:
            for model in (plant, CONTROLLER):
                paths.fmu_path(model, fmi)
        if with_fmus or paths.CHECKOUT is not None:  # before the first build: the reviewed descriptions
            args.overrides = parse(args.set)
            if args.set:
                shared_parameters_agree(args.overrides, fail)


def shared_parameters_agree(overrides, fail: Fail) -> None:
    """The `--set` values keep the parameters both FMUs declare equal (`coupling.check_shared_parameters`)."""
    from .coupling import check_shared_parameters
    from .variables import model_variables

    values = {}
    for prefix in ("plant", "controller"):
        start = model_variables(prefix).start_values()
        values.update({f"{prefix}.{k}": float(v) for k, v in {**start, **getattr(overrides, prefix)}.items()})
    try:
        check_shared_parameters(values)
    except ValueError as err:
        fail(f"{err} (--set both)")


def output_path(command: Command, args: argparse.Namespace) -> Path | None:
    """The folder a command writes into, checked and created before it runs (None: none, or its default)."""
    out = getattr(args, "out", None)
    if out is None or command.out is None:
        return None
    return out.parent if command.out == "file" else out


@contextmanager
def output_folder(path: Path | None, fail: Fail) -> Iterator[None]:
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


def run_with_bar(scenario: Scenario, fmi: int = 2, plant: str = "rust"):
    """Run one scenario on the FMUs of FMI version `fmi`, the plant of engine `plant` (`models.PLANTS`),
    with a tqdm progress bar."""
    from tqdm import tqdm

    from .master import run

    with tqdm(total=round(scenario.duration / scenario.step), desc=scenario.name, unit="step", unit_scale=True,
              leave=False) as bar:
        result = run(scenario, progress=bar.update, fmi=fmi, plant_model=PLANTS[plant])
    print(f"{scenario.name} (FMI {fmi}): {scenario.duration:g} s simulated in {result.wall_time:.2f} s "
          f"(real-time factor {result.real_time_factor:.1f})")
    return result
