"""Several instances in one process, from several threads, and memory (valgrind) of both FMUs.

The FMUs keep no global state (fmu/fmi_layer/src/lib.rs), so instances of one loaded library, stepped
interleaved in one thread or concurrently from several Python threads (ctypes releases the GIL for
the duration of each foreign call), must give the bit-identical results of separate sequential runs.
Each closed loop (plant + controller, tests/fmi2_ctypes.py) starts from another object pose, so
cross-talk between instances would show. Controllers with `threads` = 2 (each with its own worker
thread) must give the results of `threads` = 1 bit for bit.

tests/valgrind/run.sh runs a C driver under valgrind memcheck (see there); those tests are marked
`valgrind`: `pytest -m "not valgrind"` skips them for quick local runs.
"""

from __future__ import annotations

import subprocess
import threading
from pathlib import Path

import pytest
from fmi2_ctypes import ClosedLoop, Instance, Library, closed_loop, load

N_STEPS = 600
POSES = [(0.55, 0.2, 0.2), (0.6, 0.15, 0.1), (0.62, 0.05, -0.1), (0.5, 0.1, 0.3)]
VALGRIND = Path(__file__).resolve().parent / "valgrind" / "run.sh"


@pytest.fixture(scope="module")
def libs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Library]:
    directory = tmp_path_factory.mktemp("fmus")
    return {kind: load(kind, directory) for kind in ("plant", "controller")}


def pair(libs: dict[str, Library], name: str, logging_on: bool = False) -> tuple[Instance, Instance]:
    return (Instance(libs["plant"], f"plant-{name}", logging_on=logging_on),
            Instance(libs["controller"], f"controller-{name}", logging_on=logging_on))


@pytest.fixture(scope="module")
def sequential(libs: dict[str, Library]) -> list[list[bytes]]:
    """Each pose on its own: instantiate, run, free, then the next."""
    runs = []
    for i, x0 in enumerate(POSES):
        plant, controller = pair(libs, f"alone{i}")
        try:
            runs.append(closed_loop(plant, controller, N_STEPS, x0=x0))
        finally:
            plant.free()
            controller.free()
    return runs


def test_the_poses_give_different_runs(sequential: list[list[bytes]]) -> None:
    assert len({run[-1] for run in sequential}) == len(POSES)


def test_interleaved_instances_equal_sequential_runs(libs: dict[str, Library], sequential: list[list[bytes]]) -> None:
    """All pairs alive at once, initialized one after the other, then stepped round-robin."""
    pairs = [pair(libs, f"interleaved{i}") for i in range(len(POSES))]
    try:
        loops = [ClosedLoop(p, c, N_STEPS, x0=x0) for (p, c), x0 in zip(pairs, POSES)]
        for loop in loops:
            loop.start()
        runs = [[] for _ in loops]
        for _ in range(N_STEPS):
            for loop, run in zip(loops, runs):
                run.append(loop.step())
    finally:
        for p, c in pairs:
            p.free()
            c.free()
    for i, (got, expected) in enumerate(zip(runs, sequential)):
        assert got == expected, f"pose {i}"


def test_two_thread_controllers_equal_sequential_runs(libs: dict[str, Library], sequential: list[list[bytes]]) -> None:
    """All pairs alive at once with `threads` = 2, stepped round-robin, then one reset, re-run and
    freed: the runs of `threads` = 1, bit for bit."""
    pairs = [pair(libs, f"two-threads{i}") for i in range(len(POSES))]
    try:
        for reset in (False, True):
            if reset:
                for p, c in pairs:
                    p.ok("fmi2Reset")
                    c.ok("fmi2Reset")
            loops = [ClosedLoop(p, c, N_STEPS, x0=x0, parameters={"controller": {"threads": 2}})
                     for (p, c), x0 in zip(pairs, POSES)]
            for loop in loops:
                loop.start()
            runs = [[loop.step() for _ in range(N_STEPS)] for loop in loops] if reset else [[] for _ in loops]
            if not reset:
                for _ in range(N_STEPS):
                    for loop, run in zip(loops, runs):
                        run.append(loop.step())
            for i, (got, expected) in enumerate(zip(runs, sequential)):
                assert got == expected, f"pose {i}, {'after a reset' if reset else 'interleaved'}"
    finally:
        for p, c in pairs:
            p.free()
            c.free()


@pytest.mark.parametrize("logging_on", [False, True], ids=["quiet", "logging-every-call"])
def test_threads_equal_sequential_runs(libs: dict[str, Library], sequential: list[list[bytes]],
                                       logging_on: bool) -> None:
    """One thread per pair, all released at once by a barrier after their initialization. With
    logging on, every call reaches its instance's Python logger from that thread: each instance
    must receive only its own messages."""
    pairs = [pair(libs, f"thread{i}", logging_on) for i in range(len(POSES))]
    barrier = threading.Barrier(len(POSES))
    runs: list[list[bytes] | None] = [None] * len(POSES)
    failures: list[BaseException] = []

    def work(i: int) -> None:
        try:
            runs[i] = closed_loop(*pairs[i], N_STEPS, x0=POSES[i], barrier=barrier)
        except BaseException as err:  # noqa: BLE001 (any failure is reported by the main thread)
            failures.append(err)
            barrier.abort()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(POSES))]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert not failures, failures
        for i, (got, expected) in enumerate(zip(runs, sequential)):
            assert got == expected, f"pose {i}"
        for p, c in pairs:
            for inst in (p, c):
                assert {m.instance for m in inst.messages} == ({inst.name} if logging_on else set())
                assert not inst.errors()
                if logging_on:  # logCalls: one message per call, among them every doStep
                    assert sum("fmi2DoStep(" in m.text for m in inst.messages) == N_STEPS
    finally:
        for p, c in pairs:
            p.free()
            c.free()


def valgrind(mode: str) -> None:
    proc = subprocess.run(["bash", str(VALGRIND), mode], capture_output=True, text=True, timeout=900)
    lines = (proc.stdout + proc.stderr).splitlines()
    summary = [line for line in lines if any(key in line for key in ("ERROR SUMMARY", "definitely lost:",
                                                                    "indirectly lost:", "driver:", "run.sh"))]
    print("\n".join(summary))
    assert proc.returncode == 0, "\n".join(lines[-150:])
    assert any("ERROR SUMMARY: 0 errors" in line for line in summary), summary


@pytest.mark.valgrind
def test_valgrind_cycles() -> None:
    """100 cycles of instantiate / setup / init / steps / refused calls / FMU state round trip / free,
    both libraries loaded once: no definite or indirect leak, no invalid access."""
    valgrind("cycles")


@pytest.mark.valgrind
def test_valgrind_reload() -> None:
    """Load, run briefly and unload both libraries three times: nothing may stay allocated."""
    valgrind("reload")
