"""Sweeps (bench/sweep.py): SPEC checks, resume, and a real Dask cluster that loses a worker.

The cluster test starts `dask scheduler` and two `dask worker` processes on localhost, kills one
worker while the sweep runs, and checks that every draw is there and equal, bit for bit, to a
serial run of the same draws in this process.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd
import pytest

from bench import sweep
from bench.paths import FMU_DIR, ROOT

pytestmark = pytest.mark.skipif(
    not all((FMU_DIR / f).exists() for f in ("BimanualPlant.fmu", "GannController.fmu")), reason="FMUs not built: run ./run build"
)

TIMING = ["setup_time", "sim_time", "wall_time", "started", "ended", "worker"]


def small_spec(draws: int = 3, duration: float = 0.5, **extra) -> dict:
    return {
        "name": "small",
        "draws": draws,
        "seed": 7,
        "scenario": {"duration": duration},
        "vary": [
            {"name": "object", "parameters": ["plant.object.mass", "plant.object.inertia"], "scale": True,
             "uniform": [0.5, 5.0]},
            {"name": "coulomb", "parameters": ["plant.friction.coulomb[*]"], "scale": True, "uniform": [0.0, 3.0]},
        ],
        **extra,
    }


def results_only(rows: pd.DataFrame) -> pd.DataFrame:
    return rows.drop(columns=TIMING).reset_index(drop=True)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda s: s["vary"][0].update(parameters=["plant.object.mas"]),
         r"vary\[0\]\.parameters: 'plant.object.mas' is no parameter of the FMUs; did you mean plant.object.mass"),
        (lambda s: s["vary"][1].update(uniform=[2.0, 2.0]), r"vary\[1\]\.uniform = \[2, 2\] is an empty range"),
        (lambda s: s.update(draws=-3), r"draws = -3 must be a positive whole number"),
        (lambda s: s.update(fixed={"controller.K1": 2.0}), r"fixed: 'controller.K1' is no parameter.*did you mean"),
        (lambda s: s["vary"][0].update(log_uniform=[0.0, 1.0]), r"vary\[0\] needs exactly one of"),
        (lambda s: s["scenario"].update(mode="gan"), r"scenario.mode = 'gan' is not one of"),
        (lambda s: s.update(metrics=["held"]), r"metrics: 'held' needs 'max_ratio'"),
        (lambda s: s.update(fixed={"controller.threads": 2}), r"controller.threads: a sweep keeps it at 1"),
    ],
    ids=["unknown-name", "empty-range", "negative-draws", "unknown-fixed", "two-distributions", "mode", "metrics",
         "threads"],
)
def test_bad_spec_names_the_field_before_anything_runs(tmp_path: Path, change, message: str) -> None:
    spec = small_spec()
    change(spec)
    out = tmp_path / "never.parquet"
    with pytest.raises(sweep.SpecError, match=message):
        sweep.run(spec, out=out, serial=True, progress=False)
    assert not out.exists()


def test_bad_spec_file_through_the_cli(tmp_path: Path) -> None:
    spec = tmp_path / "bad.toml"
    spec.write_text('draws = 2\n[[vary]]\nparameters = ["plant.left.link1.mas"]\nuniform = [1, 2]\n')
    done = subprocess.run([sys.executable, "-m", "bench", "sweep", str(spec), "--serial", "--out",
                           str(tmp_path / "out.parquet")], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode != 0
    assert "error: vary[0].parameters: 'plant.left.link1.mas' is no parameter" in done.stderr
    assert "did you mean plant.left.link1.mass" in done.stderr
    assert not (tmp_path / "out.parquet").exists()


def test_draws_are_reproducible_and_independent_of_their_number() -> None:
    few, more = (sweep.draws(sweep.load_spec(small_spec(n))) for n in (3, 6))
    assert few == more[:3]
    assert len({d.factors["object"] for d in more}) == 6
    d = few[0]
    assert d.plant["object.inertia"] == pytest.approx(d.factors["object"] * 1.06e-4)
    assert d.plant["friction.coulomb[3]"] == pytest.approx(d.factors["coulomb"] * 0.3)


def test_grid_factors_multiply() -> None:
    spec = sweep.load_spec({"draws": 2, "scenario": {"duration": 0.1}, "vary": [
        {"parameters": "controller.K1[1]", "values": [1.0, 2.0, 3.0]},
        {"parameters": "plant.limits.position", "values": [False, True]},
        {"parameters": "plant.object.mass", "uniform": [0.1, 0.2]}]})
    grid = sweep.draws(spec)
    assert spec.n_draws == len(grid) == 12
    assert {(d.controller["K1[1]"], d.plant["limits.position"]) for d in grid} == {
        (k, b) for k in (1.0, 2.0, 3.0) for b in (False, True)}


def test_resume_skips_finished_draws(tmp_path: Path) -> None:
    out = tmp_path / "resume.parquet"
    first = sweep.run(small_spec(3), out=out, serial=True, progress=False)
    assert list(first["draw"]) == [0, 1, 2] and (first["status"] == "ok").all()
    stamps = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    more = sweep.run(small_spec(5), out=out, serial=True, progress=False)
    assert list(more["draw"]) == [0, 1, 2, 3, 4]
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.name in stamps} == stamps, "finished draws rerun"
    assert results_only(more.head(3)).equals(results_only(first))
    again = sweep.run(small_spec(5), out=out, serial=True, progress=False)
    assert results_only(again).equals(results_only(more))
    with pytest.raises(sweep.SpecError, match="results of a different SPEC"):
        sweep.run(small_spec(5, duration=0.2), out=out, serial=True, progress=False)


def test_failed_fmu_call_is_a_row(tmp_path: Path) -> None:
    """An initial pose the arms cannot reach fails in fmi2ExitInitializationMode: that draw is a row
    with its message, the other draws run."""
    spec = small_spec(1)
    spec["vary"].append({"name": "x0", "parameters": "plant.object.x0", "values": [0.55, 1.6]})
    rows = sweep.run(spec, out=tmp_path / "fail.parquet", serial=True, progress=False)
    assert list(rows["status"]) == ["ok", "error"]
    assert "not reachable" in rows["error"][1] and rows["error"][0] == ""


def _start(args: list[str], log: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([str(Path(sys.executable).parent / "dask"), *args], cwd=ROOT, env=env,
                            stdout=log.open("w"), stderr=subprocess.STDOUT)


def _wait_for(condition, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise TimeoutError(what)
        time.sleep(0.1)


def test_dask_cluster_survives_a_killed_worker(tmp_path: Path) -> None:
    scheduler_file = tmp_path / "scheduler.json"
    processes = [_start(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                         "--scheduler-file", str(scheduler_file)], tmp_path / "scheduler.log")]
    try:
        _wait_for(scheduler_file.exists, 120, "the scheduler did not start")
        worker_args = ["worker", "--scheduler-file", str(scheduler_file), "--nthreads", "1", "--no-nanny",
                       "--no-dashboard", "--host", "127.0.0.1"]
        workers = [_start(worker_args, tmp_path / f"worker{i}.log") for i in range(2)]
        processes += workers
        address = json.loads(scheduler_file.read_text())["address"]
        from distributed import Client

        with Client(address) as client:
            _wait_for(lambda: len(client.scheduler_info()["workers"]) == 2, 120, "the workers did not connect")

        out = tmp_path / "cluster.parquet"
        spec = small_spec(8, duration=10.0)  # long enough that the kill lands before the last draw
        outcome: dict = {}
        sweep_thread = threading.Thread(
            target=lambda: outcome.update(rows=sweep.run(spec, out=out, scheduler=address, progress=False)))
        sweep_thread.start()
        _wait_for(lambda: out.exists() and any(out.glob("draw-*.parquet")) or not sweep_thread.is_alive(), 300,
                  "no draw finished")
        n_before_kill = len(list(out.glob("draw-*.parquet")))
        os.kill(workers[0].pid, signal.SIGKILL)
        workers[0].wait(30)
        sweep_thread.join(600)
        assert not sweep_thread.is_alive()
        rows = outcome["rows"]
        print(f"rows before the kill: {n_before_kill}; after: {len(rows)}; workers: "
              f"{rows['worker'].value_counts().to_dict()}")
        assert n_before_kill < 8, "the sweep ended before the kill: nothing was tested"
        assert list(rows["draw"]) == list(range(8))
        assert (rows["status"] == "ok").all(), rows[["draw", "status", "error"]]
    finally:
        for p in reversed(processes):
            if p.poll() is None:
                p.terminate()
        for p in processes:
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                p.kill()
    serial = sweep.run(spec, out=tmp_path / "serial.parquet", serial=True, progress=False)
    assert results_only(rows).equals(results_only(serial))
