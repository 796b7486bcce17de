"""Co-simulation master: the plant and the controller FMU of a scenario run by the one loop,
`bench.coupling.CoSimulation` (its module docstring states the order), into a `Result`."""

from __future__ import annotations

import time as clock
from collections.abc import Callable
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from .coupling import REFERENCE, CoSimulation, check_shared_parameters
from .fmi2_binding import Slave
from .models import CONTROLLER, PLANT
from .paths import fmu_folder, fmu_path
from .recording import Result
from .scenarios import Scenario


def cosimulate(
    plant: Slave,
    controller: Slave,
    scenario: Scenario,
    progress: Callable[[int], None] | None = None,
    record_every: int = 1,
) -> Result:
    """Run `scenario` on two instantiated slaves (the order: bench.coupling).

    `progress(n)` is called now and then with the number of steps done since the last call.
    `record_every` = m > 1 records only the communication points t = 0, m h, 2 m h, ... (the
    number of steps must be a multiple of m): a long run keeps n/m samples in memory, not n.
    The coupling itself is unchanged (every step goes through a one-row buffer).
    """
    sim = CoSimulation(plant, controller, scenario, record_every)
    plant_params, controller_params = scenario.plant_parameters(), scenario.controller_parameters()
    parameters = {f"plant.{k}": float(v) for k, v in {**plant.vars.start_values(), **plant_params}.items()}
    parameters.update(
        {f"controller.{k}": float(v) for k, v in {**controller.vars.start_values(), **controller_params}.items()}
    )
    check_shared_parameters(parameters)

    start = clock.perf_counter()
    sim.start()
    n_steps = sim.n_steps
    report_every = max(1, n_steps // 200)
    for k in range(report_every, n_steps + 1, report_every):
        sim.advance(k)
        if progress:
            progress(report_every)
    sim.advance(n_steps + 1)
    plant.terminate()
    controller.terminate()
    wall = clock.perf_counter() - start
    if progress:
        progress(n_steps - (n_steps // report_every) * report_every)

    signals = sim.recorder.signals()
    recorded = sim.reference[::record_every]
    signals.update({f"reference.{n}": np.ascontiguousarray(recorded[:, j]) for j, n in enumerate(REFERENCE)})
    return Result(
        scenario=scenario.name,
        mode=scenario.mode,
        time=np.ascontiguousarray(sim.times[::record_every]),
        signals=signals,
        parameters=parameters,
        wall_time=wall,
        fmu_time={"plant": plant.call_time, "controller": controller.call_time,
                  "plant.step": plant.step_time, "controller.step": controller.step_time},
        warnings={"plant": plant.warnings, "controller": controller.warnings},
    )


def open_slave(fmu: Path, name: str, fmi: int = 2, **kwargs) -> Slave:
    """A `Slave` (FMI 2.0) or a `bench.fmi3_binding.Slave3` (FMI 3.0, same interface) of `fmu`."""
    if fmi == 3:
        from .fmi3_binding import Slave3

        return Slave3(fmu, name, **kwargs)
    fmu_folder(fmi)
    return Slave(fmu, name, **kwargs)


def run(
    scenario: Scenario,
    fmu_dir: Path | None = None,
    progress: Callable[[int], None] | None = None,
    record_every: int = 1,
    fmi: int = 2,
    plant_model: str = PLANT,
) -> Result:
    """Instantiate the controller and `plant_model` (one of `models.PLANTS`) of FMI version `fmi` from
    `fmu_dir` (default: `fmu_folder(fmi)`), run `scenario`, free the instances (`record_every`:
    see cosimulate)."""
    with ExitStack() as stack:
        plant = open_slave(fmu_path(plant_model, fmi, fmu_dir), "plant", fmi)
        stack.callback(plant.free)
        controller = open_slave(fmu_path(CONTROLLER, fmi, fmu_dir), "controller", fmi)
        stack.callback(controller.free)
        return cosimulate(plant, controller, scenario, progress, record_every)
