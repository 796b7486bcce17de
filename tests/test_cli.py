"""The command line (`gann-bench` = `python -m bench`, `gann-dev` = `python -m bench.dev`, `./run`): strict
checks before anything runs, `--set`, the FMU folder, the soak's verdict, the help, the two tools' commands,
and `pip install .` into a fresh environment.

Every case runs the real command in a subprocess, in a temporary folder; the runs that simulate are
0.2 s long.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from bench import cli, dev, paths
from bench import command as commands
from bench.recording import Result

ROOT = Path(__file__).resolve().parent.parent
FMUS = ROOT / "build" / "fmus"
needs_fmus = pytest.mark.skipif(not (FMUS / "GannController.fmu").is_file() or not (FMUS / "BimanualPlant.fmu").is_file(),
                                reason="FMUs not built: run ./run build")
SHORT = ["--duration", "0.2"]
TOOLS = (cli.TOOL, dev.TOOL)
MODULES = {cli.TOOL.prog: "bench", dev.TOOL.prog: "bench.dev"}


def tool_of(name: str) -> commands.Tool:
    """The tool that declares the command `name`."""
    return next(tool for tool in TOOLS if name in tool.commands)


def bench(*args: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """`python -m bench ARGS`, or `python -m bench.dev ARGS` for a developer's command, in `cwd` with the
    checkout on the path and the checkout's FMU folder."""
    environment = {**os.environ, "PYTHONPATH": str(ROOT), paths.ENV: str(FMUS), **(env or {})}
    names = [a for a in args if a in cli.TOOL.commands or a in dev.TOOL.commands]
    module = MODULES[tool_of(names[0]).prog] if names else "bench"
    return subprocess.run([sys.executable, "-m", module, *args], cwd=cwd, env=environment, capture_output=True,
                          text=True, timeout=600)


def assert_one_line_error(p: subprocess.CompletedProcess, name: str, *fragments: str) -> str:
    """Exit status 2, exactly one line on stderr naming the command, no traceback; returns the line."""
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    assert lines[0].startswith(f"{tool_of(name).prog} {name}: error: "), lines[0]
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


BAD_VALUES = [
    (["circle", "--step", "-1"], "--step must be a positive number of seconds (got -1)"),
    (["circle", "--step", "0"], "--step must be a positive number of seconds (got 0)"),
    (["circle", "--step", "inf"], "--step must be a positive number of seconds (got inf)"),
    (["circle", "--step", "nan"], "--step must be a positive number of seconds (got nan)"),
    (["circle", "--duration", "0"], "--duration must be a positive number of seconds (got 0)"),
    (["circle", "--duration", "0.0015"], "--duration 0.0015 s must be a whole number of --step 0.001 s steps"),
    (["circle", "--modes", "u3"], "invalid choice: 'u3'"),
    (["circle", "--fmi", "4"], "invalid choice: 4"),
    (["global", "--step", "-0.001"], "--step must be a positive number of seconds (got -0.001)"),
    (["internal-force", "--duration", "-2"], "--duration must be a positive number of seconds (got -2)"),
    (["steps", "--steps", "1", "0"], "--steps must be a positive number of milliseconds (got 0)"),
    (["steps", "--duration", "1", "--steps", "0.3"], "must be a whole number of --steps (ms) 0.0003 s steps"),
    (["timing", "--runs", "0"], "--runs must be a whole number >= 1 (got 0)"),
    (["timing", "--runs", "1.5"], "--runs must be a whole number >= 1 (got 1.5)"),
    (["soak", "--every", "0"], "--every must be a whole number >= 1 (got 0)"),
    (["soak", "--block", "0"], "--block must be a positive number of seconds (got 0)"),
    (["soak", "--duration", "1", "--every", "7"], "--every 7 must divide the 1000 communication steps"),
    (["robustness", "--draws", "-1"], "--draws must be a whole number >= 0 (got -1)"),
    (["robustness", "--jobs", "0"], "--jobs must be a whole number >= 1 (got 0)"),
    (["robustness", "--steps", "-1"], "--steps must be a positive number of milliseconds (got -1)"),
    (["robustness", "--mc", "2,1,jacobi"], "--mc must be PROFILE,STEP_MS,COUPLING"),
    (["robustness", "--mc", "0,1,sideways"], "--mc must be PROFILE,STEP_MS,COUPLING"),
    (["container", "--duration", "0.0005"], "must be a whole number of the fixed step"),
    (["masters", "--duration", "0"], "--duration must be a positive number of seconds (got 0)"),
    (["oracle-ratio", "--reps", "0"], "--reps must be a whole number >= 1 (got 0)"),
    (["fuzz", "--cases", "0"], "--cases must be a whole number >= 1 (got 0)"),
    (["sweep-bench", "--draws", "0"], "--draws must be a whole number >= 1 (got 0)"),
    (["sweep", "spec.toml", "--workers", "0"], "--workers must be a whole number >= 1 (got 0)"),
]


@needs_fmus
@pytest.mark.parametrize(("args", "message"), BAD_VALUES, ids=[" ".join(a) for a, _ in BAD_VALUES])
def test_a_bad_value_is_one_line_with_exit_2_and_no_folder(tmp_path, args, message):
    out = tmp_path / "out"
    extra = ["--out", str(out)] if tool_of(args[0]).commands[args[0]].out == "folder" and args[0] != "sweep-report" else []
    p = bench(*args, *extra, cwd=tmp_path)
    assert_one_line_error(p, args[0], message)
    assert sorted(tmp_path.iterdir()) == [], "a refused command created something"


@needs_fmus
def test_an_unwritable_output_folder_is_one_line_with_exit_2(tmp_path):
    p = bench("circle", *SHORT, "--out", "/proc/nope", cwd=tmp_path)
    assert_one_line_error(p, "circle", "--out /proc/nope: cannot write there")
    assert not Path("/proc/nope").exists()
    (tmp_path / "file").write_text("")
    p = bench("global", *SHORT, "--out", str(tmp_path / "file"), cwd=tmp_path)
    assert_one_line_error(p, "global", "is not a folder")
    p = bench("soak", *SHORT, "--out", str(tmp_path / "file" / "below"), cwd=tmp_path)
    assert_one_line_error(p, "soak", "cannot write there")


@pytest.mark.parametrize("command", [["sweep-report", "missing.parquet"], ["reference-results"], ["vartable"]])
def test_the_writing_commands_check_their_output_before_running(tmp_path, command):
    out = "/proc/nope/x.md" if command == ["vartable"] else "/proc/nope"
    p = bench(*command, "--out", out, cwd=tmp_path)
    assert_one_line_error(p, command[0], "--out /proc/nope: cannot write there")
    assert not Path("/proc/nope").exists()


def _failure_inputs(tmp_path: Path) -> None:
    """The inputs the failure paths below read: an empty folder, an empty and a garbage file, and specs
    that are not TOML or hold an unknown key."""
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty.parquet").write_text("")
    (tmp_path / "garbage.parquet").write_bytes(b"PAR1 not really")
    (tmp_path / "bad.toml").write_text("x y\n")
    (tmp_path / "unknown.toml").write_text("[x]\ny = 1\n")


FAILURE_PATHS = [
    (["sweep-report", "missing.parquet"], "missing.parquet: no such results dataset"),
    (["sweep-report", "empty"], "empty: no results"),
    (["sweep-report", "empty.parquet"], "empty.parquet: no results"),
    (["sweep-report", "garbage.parquet"], "garbage.parquet: "),
    (["sweep", "missing.toml"], "missing.toml: "),
    (["sweep", "bad.toml"], "bad.toml: "),
    (["sweep", "unknown.toml"], "unknown top-level key(s) x"),
]


@pytest.mark.parametrize(("args", "message"), FAILURE_PATHS, ids=[" ".join(a) for a, _ in FAILURE_PATHS])
def test_a_command_whose_input_cannot_be_read_fails_in_one_line(tmp_path, args, message):
    """`sweep-report` of a path without results, a missing or malformed SPEC: one line, nothing left behind."""
    _failure_inputs(tmp_path)
    before = sorted(tmp_path.iterdir())
    p = bench(*args, "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert_one_line_error(p, args[0], message)
    assert sorted(tmp_path.iterdir()) == before, "a failed command left something behind"


def test_an_unexpected_failure_is_one_line_unless_the_traceback_is_asked_for(tmp_path, monkeypatch, capsys):
    """Any other exception of a command (a bug) is one line naming it and the variable that shows the
    traceback; with the variable set it propagates."""
    def broken(_args):
        raise RuntimeError("the bug\nand its second line")

    monkeypatch.setitem(dev.TOOL.commands, "vartable", dataclasses.replace(dev.TOOL.commands["vartable"], run=broken))
    monkeypatch.delenv(commands.TRACEBACK_ENV, raising=False)
    with pytest.raises(SystemExit) as exit_:
        dev.main(["vartable", "--out", str(tmp_path / "v.md")])
    assert exit_.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gann-dev vartable: error: RuntimeError: the bug ("), lines
    assert commands.TRACEBACK_ENV in lines[0]
    monkeypatch.setenv(commands.TRACEBACK_ENV, "1")
    with pytest.raises(RuntimeError, match="the bug"):
        dev.main(["vartable", "--out", str(tmp_path / "v.md")])


@needs_fmus
def test_a_run_that_fails_after_starting_leaves_no_empty_output_folder(tmp_path):
    # the object starts 0.35 m from x_d(0) along x, outside the funnel's 0.2 m: the controller refuses
    # its first step (Theorem 1 assumes e(0) inside the funnel), after the output folder was made
    out = tmp_path / "deep" / "out"
    p = bench("circle", *SHORT, "--modes", "gann", "--set", "plant.object.x0=0.3", "--out", str(out), cwd=tmp_path)
    assert p.returncode == 1 and "Traceback" not in p.stderr, p.stderr
    assert "\ngann-bench circle: error: controller: fmi2DoStep returned Error:" in p.stderr, p.stderr
    assert not (tmp_path / "deep").exists()


@needs_fmus
def test_a_missing_fmu_names_the_folder_and_what_to_do(tmp_path):
    empty = tmp_path / "nofmus"
    empty.mkdir()
    for where in (["--fmus", str(empty), "circle"], ["circle", "--fmus", str(empty)]):
        p = bench(*where, *SHORT, cwd=tmp_path)
        assert_one_line_error(p, "circle", f"BimanualPlant.fmu not found in {empty}", "./run build", "--fmus")
    p = bench("timing", *SHORT, cwd=tmp_path, env={paths.ENV: str(empty)})
    assert_one_line_error(p, "timing", f"not found in {empty}")
    p = bench("--fmus", str(tmp_path / "absent"), "circle", cwd=tmp_path)
    assert_one_line_error(p, "circle", "is not a folder")
    assert sorted(tmp_path.iterdir()) == [empty]


@needs_fmus
def test_the_fmu_folder_option_reaches_the_ssp_writer(tmp_path):
    fmus = tmp_path / "fmus"
    fmus.mkdir()
    for fmu in FMUS.glob("*.fmu"):
        shutil.copy(fmu, fmus / fmu.name)
    p = bench("--fmus", str(fmus), "ssp", cwd=tmp_path, env={paths.ENV: ""})
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "ssp" / "GannCircle.ssp").is_file()


@needs_fmus
@pytest.mark.parametrize(("setting", "fragments"), [
    ("plant.object.mas=0.3", ["BimanualPlant has no parameter 'object.mas'", "did you mean plant.object.mass"]),
    ("controller.profil=1", ["GannController has no parameter 'profil'", "did you mean controller.profile"]),
    ("reference.perod=4", ["CircleReference has no parameter 'perod'", "did you mean reference.period"]),
    ("plant.object.mass=-3", ["plant.object.mass = -3 is outside its range [0.005, 10] kg"]),
    ("plant.object.mass=heavy", ["plant.object.mass needs a finite number (got 'heavy')"]),
    ("plant.object.mass=nan", ["plant.object.mass needs a finite number (got 'nan')"]),
    ("controller.profile=2", ["controller.profile = 2 is outside its range [0, 1]"]),
    ("controller.profile=0.5", ["controller.profile needs a whole number (got '0.5')"]),
    ("controller.nn.centres=5", ["controller.nn.centres = 5 is outside its range [2, 4]"]),
    ("controller.nn.centres=2.5", ["controller.nn.centres needs a whole number (got '2.5')"]),
    ("controller.force.feedback=maybe", ["controller.force.feedback needs true or false (got 'maybe')"]),
    ("plant.left.q[1]=0.1", ["plant.left.q[1] has causality output: only parameters can be set"]),
    ("plant.tau_max[1]=10", ["parameters shared by both FMUs must agree: tau_max[1] = 10 in the plant, 50 in the controller"]),
    ("plant.object.mass", ["--set must be fmu.NAME=VALUE"]),
    ("object.mass=0.3", ["must start with one of plant., controller., reference."]),
    ("reference.shape=1", ["the bench feeds the controller the circle of eq. (45) only"]),
    ("controller.mode=1", ["controller.mode cannot be set"]),
])
def test_set_is_checked_against_the_model_descriptions(tmp_path, setting, fragments):
    p = bench("circle", *SHORT, "--set", setting, "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert_one_line_error(p, "circle", *fragments)
    assert not (tmp_path / "out").exists()


@needs_fmus
def test_set_on_a_study_command_is_checked_too(tmp_path):
    for command in ("internal-force", "global", "steps", "timing", "soak", "robustness", "container", "masters"):
        p = bench(command, "--set", "plant.grasp.k_lin=1e9", cwd=tmp_path)
        assert_one_line_error(p, command, "plant.grasp.k_lin = 1e9 is outside its range")
    assert sorted(tmp_path.iterdir()) == []


@needs_fmus
def test_set_values_reach_the_run(tmp_path):
    base = bench("circle", *SHORT, "--modes", "gann", "--out", "base", cwd=tmp_path)
    assert base.returncode == 0, base.stderr
    varied = bench("circle", *SHORT, "--modes", "gann", "--out", "varied", "--set", "plant.object.mass=0.3",
                   "--set", "controller.profile=1", "--set", "reference.period=4", "--set", "plant.object.y0=0.19",
                   cwd=tmp_path)
    assert varied.returncode == 0, varied.stderr
    a, b = (Result.load(tmp_path / folder / "circle_gann.npz") for folder in ("base", "varied"))
    assert (a.parameters["plant.object.mass"], b.parameters["plant.object.mass"]) == (0.1, 0.3)
    assert (a.parameters["controller.profile"], b.parameters["controller.profile"]) == (0.0, 1.0)
    assert (a.parameters["plant.object.y0"], b.parameters["plant.object.y0"]) == (0.2, 0.19)
    assert b["plant.object.y"][0] == pytest.approx(0.19, abs=1e-9)
    # the reference the controller got is the circle of period 4 s, eq. (45)
    assert np.allclose(b["reference.xd[1]"], 0.65 + 0.1 * np.sin(2 * np.pi * b.time / 4.0), atol=1e-12)
    assert not np.allclose(a["reference.xd[1]"], b["reference.xd[1]"])
    assert np.abs(a["controller.left.tau[1]"] - b["controller.left.tau[1]"]).max() > 1e-3
    assert "plant.object.mass=0.3" in (tmp_path / "varied" / "summary.md").read_text()


@needs_fmus
def test_a_short_soak_does_not_pass_a_check_that_did_not_run(tmp_path):
    p = bench("soak", *SHORT, "--out", "soak", cwd=tmp_path)
    assert p.returncode == 1, p.stderr
    lines = p.stdout.splitlines()
    assert "- PASS: non-finite samples: none" in lines
    assert any(ln.startswith("- PASS: funnel (9) on the true object pose") for ln in lines)
    assert any(ln.startswith("- NOT RUN: weight norms bounded") and "needs two statistics blocks" in ln for ln in lines)
    assert "Result: INCOMPLETE (a check did not run)" in lines
    assert not any(ln.startswith("Result: PASS") for ln in lines)
    assert "Result: INCOMPLETE" in (tmp_path / "soak" / "soak.md").read_text()


@needs_fmus
def test_a_soak_with_two_blocks_runs_every_check(tmp_path):
    p = bench("soak", "--duration", "0.4", "--block", "0.2", "--out", "soak", cwd=tmp_path)
    lines = p.stdout.splitlines()
    assert not any(ln.startswith("- NOT RUN") for ln in lines), p.stdout
    assert any(ln.startswith(("- PASS: weight norms bounded", "- FAIL: weight norms bounded"))
               for ln in lines)
    verdict = next(ln for ln in lines if ln.startswith("Result: "))
    assert (p.returncode == 0) == (verdict == "Result: PASS") and verdict in ("Result: PASS", "Result: FAIL")


@pytest.mark.parametrize("tool", TOOLS, ids=[t.prog for t in TOOLS])
def test_the_help_lists_every_sub_command_on_one_line(tmp_path, tool):
    p = subprocess.run([sys.executable, "-m", MODULES[tool.prog], "--help"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=60, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert p.returncode == 0
    _, subs = tool.parser()
    for name in subs:
        assert any(ln.split()[:1] == [name] and len(ln.split()) > 1 for ln in p.stdout.splitlines()), name
    assert list(subs) == list(tool.commands)


def test_the_user_and_the_developer_commands_are_apart():
    """No command in both tools; the developer's (packaging, SSP, tables, reference results, fuzzing, timing)
    are not in the user's."""
    assert not set(cli.TOOL.commands) & set(dev.TOOL.commands)
    assert {"package", "ssp", "vartable", "reference-results", "fuzz", "oracle-ratio", "sweep-bench",
            "timing"} == set(dev.TOOL.commands)


def test_a_new_command_is_one_declaration():
    """The decorator alone makes a command: its parser, help line and run; declaring a name twice fails."""
    tool = commands.Tool("t", "a tool")
    ran = []

    @tool.command("hello", "say hello", commands.arg("--times", type=commands.count, default=1))
    def hello(args):
        ran.append(args.times)

    tool.main(["hello", "--times", "3"])
    assert ran == [3] and "say hello" in tool.parser()[0].format_help()
    with pytest.raises(ValueError, match="declared twice"):
        tool.command("hello", "again")(hello)


def _tree_state(folder: Path) -> dict[str, float]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in [folder, *folder.rglob("*")]} if folder.exists() else {}


@pytest.mark.skipif(not (ROOT / ".venv" / "bin" / "gann-bench").is_file(), reason="./run has not set up .venv yet")
def test_run_help_lists_every_sub_command_and_builds_nothing_nor_before_a_bad_option():
    before = _tree_state(ROOT / "build"), _tree_state(ROOT / "target")
    env = {**os.environ, "PATH": f"{ROOT / '.venv' / 'bin'}:/usr/bin:/bin"}  # no cargo: a build would fail
    assert shutil.which("cargo", path=env["PATH"]) is None
    names = set(cli.TOOL.commands) | set(dev.TOOL.commands)
    for flag in ("--help", "-h", "help"):
        p = subprocess.run([str(ROOT / "run"), flag], env=env, capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr
        listed = {ln.split()[0] for ln in p.stdout.splitlines() if ln.startswith("  ") and len(ln.split()) > 1}
        assert names | {"circle", "test", "build", "help"} <= listed, names - listed
    p = subprocess.run([str(ROOT / "run"), "circle", "--help"], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "--set FMU.NAME=VALUE" in p.stdout, p.stderr
    p = subprocess.run([str(ROOT / "run"), "circle", "--step", "-1"], env=env, capture_output=True, text=True, timeout=300)
    assert_one_line_error(p, "circle", "--step must be a positive number of seconds (got -1)")  # before any build
    p = subprocess.run([str(ROOT / "run"), "timing", "--runs", "0"], env=env, capture_output=True, text=True, timeout=300)
    assert_one_line_error(p, "timing", "--runs must be a whole number >= 1 (got 0)")  # a developer's command
    p = subprocess.run([str(ROOT / "run"), "ssp", "--help"], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and p.stdout.startswith("usage: gann-dev ssp"), p.stderr
    assert (_tree_state(ROOT / "build"), _tree_state(ROOT / "target")) == before


def test_the_fmu_folder_resolution(monkeypatch, tmp_path):
    monkeypatch.delenv(paths.ENV, raising=False)
    assert paths.CHECKOUT == ROOT
    assert paths.fmu_folder() == ROOT / "build" / "fmus" and paths.fmu_folder(3) == ROOT / "build" / "fmus" / "fmi3"
    monkeypatch.setenv(paths.ENV, str(tmp_path))
    assert (paths.fmu_folder(), paths.fmu_folder(3), paths.ssp_folder()) == (tmp_path, tmp_path / "fmi3", tmp_path.parent / "ssp")
    with pytest.raises(paths.MissingFMU, match="GannController.fmu not found in .*: run `./run build`, or pass --fmus"):
        paths.fmu_path("GannController")
    with pytest.raises(ValueError, match="FMI version 4"):
        paths.fmu_folder(4)


@needs_fmus
def test_pip_install_gives_a_working_gann_bench_outside_the_repository(tmp_path):
    """`pip install .` of a copy of the sources into a fresh venv (no index: the packages of this environment
    are reached through a .pth file, the pinned setuptools builds it), then gann-bench from another folder."""
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    shutil.copytree(ROOT / "bench", source / "bench", ignore=shutil.ignore_patterns("__pycache__"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    (Path(site) / "outer.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", paths.ENV)}
    install = subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--no-index",
                              "--no-deps", "--no-build-isolation", str(source)], env=env, capture_output=True, text=True,
                             timeout=300)
    assert install.returncode == 0, install.stderr
    work = tmp_path / "elsewhere"
    work.mkdir()
    where = subprocess.run([str(python), "-c", "import bench; print(bench.__file__)"], cwd=work, env=env,
                           capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).is_relative_to(venv), where  # the installed copy, not the checkout
    gann_bench = venv / "bin" / "gann-bench"
    p = subprocess.run([str(gann_bench), "--help"], cwd=work, env=env, capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and all(name in p.stdout for name in cli.TOOL.commands), p.stderr
    p = subprocess.run([str(gann_bench), "circle", *SHORT], cwd=work, env=env, capture_output=True, text=True, timeout=60)
    assert_one_line_error(p, "circle", f"BimanualPlant.fmu not found in {work / 'build' / 'fmus'}", "--fmus")
    p = subprocess.run([str(gann_bench), "--fmus", str(FMUS), "circle", *SHORT, "--modes", "gann", "--set",
                        "plant.object.mass=0.2"], cwd=work, env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (work / "results" / "summary.md").is_file() and (work / "results" / "circle_gann.npz").is_file()
    p = subprocess.run([str(venv / "bin" / "gann-dev"), "timing", "--duration", "0.01", "--runs", "1"], cwd=work,
                       env={**env, paths.ENV: str(FMUS)}, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "1 runs" in p.stdout, p.stderr


def test_set_values_are_parsed_by_type_including_enumerations():
    """The parser takes an Enumeration item's name or value; the range is the variable's own where it
    declares one, else its type's (`bench.variables`)."""
    from types import SimpleNamespace

    from bench.overrides import OverrideError, parse_value
    from bench.variables import Variable, variable_of

    shape = Variable("shape", 0, "Enumeration", "parameter", items=(("circle", 0), ("line", 1)))
    assert (parse_value("x.shape", shape, "line"), parse_value("x.shape", shape, "0")) == (1, 0)
    with pytest.raises(OverrideError, match=r"x.shape = 5 is no item of its enumeration \(0 circle, 1 line\)"):
        parse_value("x.shape", shape, "5")
    with pytest.raises(OverrideError, match="x.shape needs an item of its enumeration"):
        parse_value("x.shape", shape, "square")
    flag = Variable("flag", 0, "Boolean", "parameter")
    assert [parse_value("x.flag", flag, t) for t in ("true", "False", "1", "0")] == [True, False, True, False]
    gain = variable_of(SimpleNamespace(name="gain", valueReference=0, type="Real", causality="parameter", start="0",
                                     declaredType=SimpleNamespace(min="0", max="2"), min=None, max="1", unit="1/s"))
    assert parse_value("x.gain", gain, "0.5") == 0.5
    with pytest.raises(OverrideError, match=r"x.gain = 1.5 is outside its range \[0, 1\] 1/s"):
        parse_value("x.gain", gain, "1.5")  # the variable's own max wins over its type's


def test_set_is_checked_before_the_first_build(tmp_path):
    """Without built FMUs (`./run CMD` checks before it builds) `--set` is checked against the checkout's
    reviewed model descriptions: a misspelt name is refused with the hint, a good one passes."""
    empty = {paths.ENV: str(tmp_path)}
    p = bench("--check", "circle", "--set", "controller.nn.v_mx=4.5", cwd=tmp_path, env=empty)
    assert_one_line_error(p, "circle", "'nn.v_mx'", "did you mean controller.nn.v_max")
    p = bench("--check", "circle", "--set", "controller.nn.v_max=4.5", cwd=tmp_path, env=empty)
    assert p.returncode == 0 and not p.stderr, p.stderr
    assert not list(tmp_path.iterdir())
