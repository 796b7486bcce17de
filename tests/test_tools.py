"""Independent FMI tools on the real FMUs: fmpy validate, fmutool -check, an fmucontainer of both.

Also: the variable table docs/variables.md is current, and decimated recording (for the soak)
records exactly the samples of a full run.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bench import container, soak, vartable
from bench.master import run
from bench.models import MODELS
from bench.paths import FMU_DIR
from bench.scenarios import circle

BIN = Path(sys.executable).parent
FMUS = [FMU_DIR / f"{m}.fmu" for m in MODELS]
DURATION = 5.0
"""Simulated time (s) of the container runs."""
TOLERANCE = 1e-9
"""Container (sequential) against the bench, on the true object pose (m, rad) and joint angles (rad):
the same FMU binaries get the same calls with the same numbers, so the runs agree bit for bit; the
tolerance only allows for a future non-associative (e.g. multi-threaded) FMU implementation."""
FMUTOOL_LINE = re.compile(r"^(DEBUG|INFO|WARNING|ERROR|CRITICAL)\s*\| (.*)$")


def tool(name: str, *args: str) -> subprocess.CompletedProcess:
    exe = BIN / name
    if not exe.is_file():
        pytest.fail(f"{exe} is missing: the venv lacks the pinned fmpy / fmu-manipulation-toolbox")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, check=False)


def fmpy_validate(fmu: Path) -> list[str]:
    """Problems `fmpy validate` reports (empty: clean)."""
    proc = tool("fmpy", "validate", str(fmu))
    out = (proc.stdout + proc.stderr).strip()
    if proc.returncode == 0 and out == "No problems found.":
        return []
    return [f"exit code {proc.returncode}", *out.splitlines()]


def fmutool_check(fmu: Path) -> list[str]:
    """Everything `fmutool -input X -check` reports beyond its clean INFO lines (empty: clean)."""
    proc = tool("fmutool", "-input", str(fmu), "-check")
    lines = (proc.stdout + proc.stderr).splitlines()
    problems = [] if proc.returncode == 0 else [f"exit code {proc.returncode}"]
    for line in lines:
        m = FMUTOOL_LINE.match(line)
        if m is None:
            problems.append(f"unparsed line: {line!r}")
        elif m.group(1) != "INFO":
            problems.append(line)
    messages = [m.group(2).strip() for m in map(FMUTOOL_LINE.match, lines) if m]
    for expected in ("This FMU seems to be compliant with FMI-2.0.", "No semantic error against the FMI-2 standard."):
        if expected not in messages:
            problems.append(f"missing {expected!r}")
    return problems


@pytest.mark.parametrize("fmu", FMUS, ids=MODELS)
def test_fmpy_validate_reports_nothing(fmu):
    assert fmpy_validate(fmu) == []


@pytest.mark.parametrize("fmu", FMUS, ids=MODELS)
def test_fmutool_check_reports_nothing(fmu):
    assert fmutool_check(fmu) == []


def test_fmutool_check_parser_sees_problems(tmp_path):
    """The parser is not vacuous: a model description with a duplicate name fails the check."""
    import zipfile

    broken = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(FMUS[0]) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'name="left.tau[2]"', b'name="left.tau[1]"', 1)
            dst.writestr(item, data)
    problems = fmutool_check(broken)
    assert any("Name 'left.tau[1]' is used by several variables" in p for p in problems), problems


@pytest.fixture(scope="module")
def fmu_copies(tmp_path_factory) -> Path:
    """The two FMUs in a fresh folder, where the containers are built (build/fmus stays untouched)."""
    d = tmp_path_factory.mktemp("container")
    for fmu in FMUS:
        shutil.copy(fmu, d / fmu.name)
    return d


@pytest.fixture(scope="module")
def bench_run():
    return run(circle("gann", DURATION))


def test_container_description_couples_by_name(fmu_copies):
    spec = container.description(fmu_copies)
    links = {(a, b, c, d) for a, b, c, d in spec["link"]}
    for side in ("left", "right"):
        for k in (1, 2, 3):
            for s in ("q", "qd", "f"):  # f: grasp wrench of the internal-force loop (docs/internal_force.md)
                n = f"{side}.{s}[{k}]"
                assert (container.PLANT, n, container.CONTROLLER, n) in links
            n = f"{side}.tau[{k}]"
            assert (container.CONTROLLER, n, container.PLANT, n) in links
    for n in ("object.x", "object.y", "object.theta", "left.f[1]", "right.f[3]"):
        assert (container.PLANT, n, container.CONTROLLER, n) in links
    assert len(links) == 18 + 3 + 6  # q, qd, tau; measured pose; grasp wrenches
    assert [i[0] for i in spec["input"][:9]] == [f"{b}[{k}]" for b in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3)]
    assert spec["fmu"] == [container.CONTROLLER, container.PLANT] and spec["sequential"] is True


@pytest.fixture(scope="module")
def sequential(fmu_copies) -> Path:
    fmu, log = container.build(fmu_copies)
    assert "is available" in log, log
    return fmu


def test_container_build_reports_no_errors(fmu_copies):
    """fmucontainer sees `left.q[1..3]` as an FMI-2 array aggregate `left.q` and refuses to expose such
    an aggregate in an FMI 2.0 container: auto-wiring (auto_input / auto_output) tries to and logs 20
    'Cannot expose FMI-2 array aggregate' errors; the description exposes the scalar elements by
    explicit rules, so the build logs no error and no warning but the initialization loop's."""
    _, log = container.build(fmu_copies, "GannBimanualLog")
    lines = [ln for ln in log.splitlines() if ln.strip()]
    assert not [ln for ln in lines if ln.startswith(("ERROR", "CRITICAL"))], log
    assert [ln for ln in lines if ln.startswith("WARNING")] == [
        ("WARNING  | Loop of links through the embedded FMU 'GannController.fmu': it is initialized without the "
         "values its inputs get from the loop.")], log


def test_container_passes_the_checks_too(sequential):
    assert fmpy_validate(sequential) == []
    assert fmutool_check(sequential) == []


def test_container_reproduces_the_bench(sequential, bench_run, fmu_copies):
    scenario = circle("gann", DURATION)
    log: list = []
    table = container.simulate(sequential, scenario, log=log)
    assert len(table) == len(bench_run.time)
    # plant outputs row by row; at the end the container's time grid is the bench's
    assert np.array_equal(table["time"], bench_run.time)
    d = container.compare(container.to_result(table, scenario, fmu_copies), bench_run)
    assert d.error.max() <= TOLERANCE and d.joints <= TOLERANCE, d
    assert d.torque <= 1e3 * TOLERANCE, d  # N.m
    assert d.container.max_ratio.max() < 1
    assert not [m for m in log if m[0] >= 3 and m[2] != "Solver configure...."], log


def test_jacobi_container_lags_one_step(fmu_copies, bench_run):
    """fmucontainer's default (parallel) mode feeds the plant the torque of the previous point."""
    fmu, _ = container.build(fmu_copies, "GannBimanualJacobi", sequential=False)
    scenario = circle("gann", DURATION)
    d = container.compare(container.to_result(container.simulate(fmu, scenario), scenario, fmu_copies), bench_run)
    assert d.error.max() > 1e-4  # it is a different coupling ...
    assert d.error[:2].max() < 0.01  # ... of the same loop (m)


def test_variable_table_is_current():
    current = vartable.TARGET.read_text(encoding="utf-8") if vartable.TARGET.is_file() else ""
    assert current == vartable.render(), "docs/variables.md is stale: run `./run vartable`"


def test_variable_table_lists_every_variable():
    text = vartable.render()
    for model in MODELS:
        n = sum(len(g.names) for g in vartable.groups(vartable.SOURCE / f"{model}.xml"))
        assert f"{n} scalar variables." in text
    assert "`left.tau[1..3]` | output | Real | N.m | (calculated)" in text


def test_decimated_recording_keeps_the_samples_of_a_full_run():
    full = run(circle("gann", 0.5))
    every = run(circle("gann", 0.5), record_every=10)
    assert np.array_equal(every.time, full.time[::10])
    assert set(every.signals) == set(full.signals)
    for name, x in every.signals.items():
        assert np.array_equal(x, full[name][::10]), name


def test_decimation_must_divide_the_steps():
    with pytest.raises(ValueError, match="does not divide"):
        run(circle("gann", 0.005), record_every=3)


def test_soak_statistics_on_a_short_run():
    r = run(circle("gann", 1.0), record_every=10)
    bs = soak.blocks(r, 0.5)
    assert [(b.start, b.end) for b in bs] == [(0.0, 0.5), (0.5, 1.0)]
    assert all(b.max_ratio.max() < 1 for b in bs)
    assert soak.non_finite(r) == {}
    r.signals["plant.object.x"][50] = np.nan
    assert soak.non_finite(r) == {"plant.object.x": float(r.time[50])}
    result, text = soak.report(r, 10, 0.5)
    assert result == soak.FAIL and "plant.object.x from t = 0.5 s" in text
