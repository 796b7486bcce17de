"""Co-simulation master: the plant and the controller FMU coupled by variable name.

Gauss-Seidel order at each communication point t_k = k h, k = 0 .. N-1 (N h = duration):

1. read the plant outputs y_p(t_k)                          (recorded at t_k)
2. set the controller inputs: plant outputs of the same name, and the reference
   x_d, xd_dot, xd_ddot at t_k computed by the master from the task
3. controller.doStep(t_k, h): a sampled controller, it samples its inputs at t_k
   and outputs the torque it holds over [t_k, t_k + h)
4. read the controller outputs                              (recorded at t_k)
5. set the plant inputs: controller outputs of the same name
6. plant.doStep(t_k, h)

Jacobi (`Scenario.coupling = "jacobi"`): step 5 moves before step 3 and uses the controller
outputs of t_{k-1} (at t_0 its initial outputs): both FMUs step from the values of the previous
communication point, one step of delay in the loop.

At t_N = duration, steps 1-4 run once more so that the last communication point
is recorded as well; the controller's experiment therefore ends at duration + h.

Initialization: instantiate both, setupExperiment, set the parameters, enter
initialization mode (both), exit it for the plant, read the plant outputs, set
the controller inputs, exit initialization mode for the controller.

"""

from __future__ import annotations

import time as clock
from collections.abc import Callable
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from .coupling import REFERENCE, _row_reader, _row_writer, check_shared_parameters, couple
from .fmi2_binding import Slave
from .package import FMU_DIR
from .recording import Recorder, Result
from .scenarios import Scenario

def cosimulate(
    plant: Slave,
    controller: Slave,
    scenario: Scenario,
    progress: Callable[[int], None] | None = None,
    record_every: int = 1,
) -> Result:
    """Run `scenario` on two instantiated slaves (see the module docstring for the order).

    `progress(n)` is called now and then with the number of steps done since the last call.
    `record_every` = m > 1 records only the communication points t = 0, m h, 2 m h, ... (the
    number of steps must be a multiple of m): a long run keeps n/m samples in memory, not n.
    The coupling itself is unchanged (every step goes through a one-row buffer).
    """
    h, duration = scenario.step, scenario.duration
    n_steps = round(duration / h)
    if n_steps < 1 or abs(n_steps * h - duration) > 1e-9 * max(duration, 1.0):
        raise ValueError(f"duration {duration} s is not a whole number of {h} s steps")
    every = record_every
    if every < 1 or n_steps % every:
        raise ValueError(f"record_every = {every} does not divide the {n_steps} steps")
    time = np.arange(n_steps + 1) * h
    reference = np.column_stack(scenario.task.reference(time))
    coupling = couple(plant.vars, controller.vars)
    ref_cols = [REFERENCE.index(n) for n in coupling.controller_from_reference]

    outputs = {"plant": plant.outputs, "controller": controller.outputs}
    rec = Recorder(n_steps // every + 1, outputs)
    live = rec if every == 1 else Recorder(1, outputs)  # the rows the coupling goes through
    from_plant = np.array([plant.outputs["Real"].index(n) for n in coupling.controller_from_plant], dtype=np.intp)
    from_controller = np.array(
        [controller.outputs["Real"].index(n) for n in coupling.plant_from_controller], dtype=np.intp
    )
    reference_in = np.ascontiguousarray(reference[:, ref_cols])
    # Per-step transfers, bound once: outputs into row j of `live`, inputs from rows of arrays.
    # The controller's plant-sourced inputs are set in the plant's column order, so that they
    # are one run of consecutive columns that the FMU reads in place.
    read_plant, read_controller = _row_reader(plant, live, "plant"), _row_reader(controller, live, "controller")
    plant_real, controller_real = live.arrays["plant", "Real"], live.arrays["controller", "Real"]
    order = np.argsort(from_plant, kind="stable")
    feed_from_plant = _row_writer(
        controller, [coupling.controller_from_plant[i] for i in order], plant_real, from_plant[order]
    )
    feed_reference = _row_writer(
        controller, coupling.controller_from_reference, reference_in, np.arange(reference_in.shape[1])
    )
    feed_plant = _row_writer(plant, coupling.plant_from_controller, controller_real, from_controller)
    plant_params, controller_params = scenario.plant_parameters(), scenario.controller_parameters()
    parameters = {f"plant.{k}": float(v) for k, v in {**plant.vars.start_values(), **plant_params}.items()}
    parameters.update(
        {f"controller.{k}": float(v) for k, v in {**controller.vars.start_values(), **controller_params}.items()}
    )
    check_shared_parameters(parameters)

    start = clock.perf_counter()
    plant.setup_experiment(0.0, duration)
    controller.setup_experiment(0.0, duration + h)
    plant.set_parameters(plant_params)
    controller.set_parameters(controller_params)
    plant.enter_initialization_mode()
    controller.enter_initialization_mode()
    plant.exit_initialization_mode()
    read_plant(0)
    feed_from_plant(0)
    feed_reference(0)
    controller.exit_initialization_mode()
    jacobi = scenario.coupling == "jacobi"
    if jacobi:
        read_controller(0)  # its initial outputs drive the plant over [t_0, t_1)

    report_every = max(1, n_steps // 200)
    times = time.tolist()  # Python floats: no numpy scalar per step
    for k in range(n_steps + 1):
        t = times[k]
        j = k if every == 1 else 0
        if k:
            read_plant(j)
            feed_from_plant(j)
            feed_reference(k)
        if jacobi and k < n_steps:
            feed_plant(j - 1 if every == 1 and k else j)  # the controller outputs of t_{k-1}
        controller.do_step(t, h)
        read_controller(j)
        if every > 1 and k % every == 0:
            rec.store(k // every, live)
        if k == n_steps:
            break
        if not jacobi:
            feed_plant(j)
        plant.do_step(t, h)
        if progress and (k + 1) % report_every == 0:
            progress(report_every)
    plant.terminate()
    controller.terminate()
    wall = clock.perf_counter() - start
    if progress:
        progress(n_steps - (n_steps // report_every) * report_every)

    signals = rec.signals()
    recorded = reference[::every]
    signals.update({f"reference.{n}": np.ascontiguousarray(recorded[:, j]) for j, n in enumerate(REFERENCE)})
    return Result(
        scenario=scenario.name,
        mode=scenario.mode,
        time=np.ascontiguousarray(time[::every]),
        signals=signals,
        parameters=parameters,
        wall_time=wall,
        fmu_time={"plant": plant.call_time, "controller": controller.call_time},
        warnings={"plant": plant.warnings, "controller": controller.warnings},
    )


FMI_VERSIONS = (2, 3)


def fmu_folder(fmi: int = 2) -> Path:
    """Where `./run build` puts the FMUs of FMI version `fmi`."""
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"FMI version {fmi} is not one of {FMI_VERSIONS}")
    return FMU_DIR if fmi == 2 else FMU_DIR / "fmi3"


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
) -> Result:
    """Instantiate both FMUs of FMI version `fmi` from `fmu_dir` (default: `fmu_folder(fmi)`), run
    `scenario`, free the instances (`record_every`: see cosimulate)."""
    fmu_dir = fmu_folder(fmi) if fmu_dir is None else fmu_dir
    with ExitStack() as stack:
        plant = open_slave(fmu_dir / "BimanualPlant.fmu", "plant", fmi)
        stack.callback(plant.free)
        controller = open_slave(fmu_dir / "GannController.fmu", "controller", fmi)
        stack.callback(controller.free)
        return cosimulate(plant, controller, scenario, progress, record_every)
