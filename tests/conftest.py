"""Shared fixtures. The co-simulation fixtures run each long scenario once per session."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, settings

from bench.master import run
from bench.paths import FMU_DIR
from bench.recording import Result
from bench.scenarios import MODES, circle, global_stability

# tests/test_fuzz.py: bounded for CI, or long (`gann-dev fuzz`, --hypothesis-profile=long)
for _name, _examples in (("ci", 60), ("long", 3000)):
    settings.register_profile(_name, max_examples=_examples, deadline=None, print_blob=True,
                              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
settings.load_profile("ci")


def _require_fmus() -> None:
    missing = [p.name for p in (FMU_DIR / "BimanualPlant.fmu", FMU_DIR / "GannController.fmu") if not p.exists()]
    if missing:
        pytest.skip(f"{', '.join(missing)} not built: run `./run build` first")


@pytest.fixture(scope="session")
def circle_runs() -> dict[str, Result]:
    """The 20 s circle task with gann, u1 and u2 (1 ms step, the paper's parameters and its law: profile 1)."""
    _require_fmus()
    return {mode: run(circle(mode, profile=1)) for mode in MODES}


@pytest.fixture(scope="session")
def global_run() -> Result:
    """The global-stability scenario (bench.scenarios.global_stability), the controller's default profile."""
    _require_fmus()
    return run(global_stability())


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "valgrind: memory check of both FMU libraries under valgrind (deselect with -m 'not valgrind')"
    )


def pytest_terminal_summary(terminalreporter, exitstatus, config: pytest.Config) -> None:
    """How many bad-input cases ran (tests/test_bad_input.py)."""
    reports = [r for key in ("passed", "failed", "xfailed", "xpassed") for r in terminalreporter.stats.get(key, [])]
    n = sum(r.when == "call" and r.nodeid.split("::")[0].endswith("test_bad_input.py") for r in reports)
    if n:
        terminalreporter.write_line(f"bad-input cases run: {n}")
