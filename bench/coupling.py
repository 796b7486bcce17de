"""How the plant and the controller are coupled: every input connected by name to its source
(`couple`), and the one loop that steps them (`CoSimulation`).

Gauss-Seidel order at each communication point t_k, k = 0 .. N-1 (t_k = k h by default):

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

Initialization: setupExperiment (both), set the parameters, enter initialization mode
(both), exit it for the plant, read the plant outputs, set the controller inputs, exit
initialization mode for the controller.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .recording import Recorder
from .scenarios import Scenario
from .sensor import POSE, Measurement
from .variables import UnknownVariable, Variables

REFERENCE = tuple(f"{base}[{k}]" for base in ("xd", "xd_dot", "xd_ddot") for k in (1, 2, 3))
"""Controller inputs the master computes from the task, in the order of `Task.reference`."""


@dataclass(frozen=True)
class Coupling:
    """Where each input comes from. Names are equal on both sides of a connection."""

    controller_from_plant: list[str]
    controller_from_reference: list[str]
    plant_from_controller: list[str]


def couple(plant: Variables, controller: Variables) -> Coupling:
    """Connect every Real input by name; any input without a source raises `UnknownVariable`."""
    from_plant, from_reference = [], []
    plant_outputs = set(plant.names("output", "Real"))
    controller_outputs = set(controller.names("output", "Real"))
    for kind, vars_ in (("controller", controller), ("plant", plant)):
        other = [n for n in vars_.names("input") if vars_.by_name[n].type != "Real"]
        if other:
            raise UnknownVariable(f"{kind}: non-Real inputs are not coupled: {other}")
    for name in controller.names("input", "Real"):
        if name in REFERENCE:
            from_reference.append(name)
        elif name in plant_outputs:
            from_plant.append(name)
        else:
            raise UnknownVariable(f"controller input {name!r} has no source: no plant output and no reference of that name")
    missing = [n for n in plant.names("input", "Real") if n not in controller_outputs]
    if missing:
        raise UnknownVariable(f"plant inputs without a controller output of the same name: {missing}")
    return Coupling(from_plant, from_reference, plant.names("input", "Real"))


def _row_reader(slave, recorder: Recorder, fmu: str) -> Callable[[int], None]:
    """`read(k)`: the outputs of `slave` into row k of `recorder` (`row_reader` of a bench slave,
    or `read(rows)` of other objects with the slave interface: the tests' fakes and raw instances)."""
    if hasattr(slave, "row_reader"):
        return slave.row_reader({t: recorder.arrays[fmu, t] for t in recorder.outputs[fmu]})
    return lambda k: slave.read(recorder.rows(fmu, k))


def _row_writer(slave, names: Sequence[str], source: np.ndarray, columns: np.ndarray) -> Callable[[int], None]:
    """`write(k)`: the inputs `names` of `slave` from `source[k, columns]` (`row_writer` of a bench
    slave, or an input port of other objects with the slave interface)."""
    if hasattr(slave, "row_writer"):
        return slave.row_writer(names, source, columns)
    port, cols = slave.input_port(names), np.asarray(columns, dtype=np.intp)

    def write(k: int) -> None:
        np.take(source[k], cols, out=port.values)
        port.push()

    return write


def check_shared_parameters(parameters: Mapping[str, float]) -> None:
    """Parameters that both FMUs declare under one name (the torque limits `tau_max[k]`) describe
    one physical quantity: raise ValueError, naming each, unless they have the same value."""
    differ = [
        f"{name} = {parameters['plant.' + name]:g} in the plant, {parameters[key]:g} in the controller"
        for key in parameters
        if key.startswith("controller.")
        and (name := key.removeprefix("controller.")) in {k.removeprefix("plant.") for k in parameters if k.startswith("plant.")}
        and parameters["plant." + name] != parameters[key]
    ]
    if differ:
        raise ValueError("parameters shared by both FMUs must agree: " + "; ".join(differ))


def whole_steps(scenario: Scenario) -> int:
    """The number of steps of `scenario`; ValueError unless its duration is a whole number of them."""
    h, duration = scenario.step, scenario.duration
    n_steps = round(duration / h)
    if n_steps < 1 or abs(n_steps * h - duration) > 1e-9 * max(duration, 1.0):
        raise ValueError(f"duration {duration} s is not a whole number of {h} s steps")
    return n_steps


class CoSimulation:
    """`plant` and `controller` (objects with the interface of bench.slave.BaseSlave, instantiated)
    on `scenario`, coupled by `couple` in the order of the module docstring, one communication
    point at a time.

    `start()` initializes both; `step()` runs the communication point `k` (then k + 1), `advance(k)`
    runs them up to k; communication point N (`n_steps`) only samples the controller. `k` may be
    set back, e.g. after restoring FMU states taken at that point.

    `times` are the communication points t_0 = 0, ..., t_N (default k h, h = `scenario.step`) and
    `steps[k]` the step from t_k (default h; the controller's step at t_N is h). Both FMUs get the
    stop time `scenario.duration` (the controller + h), or none without `stop_time`.

    Recording: `recorder` holds every m-th point (m = `record_every`, which must divide N): row
    k / m holds the plant outputs at t_k and the controller outputs of its step from t_k; `reference`
    is x_d, xd_dot, xd_ddot at every t_k in the order of REFERENCE. With m > 1 every step goes
    through a one-row buffer.
    """

    def __init__(self, plant, controller, scenario: Scenario, record_every: int = 1,
                 times: np.ndarray | None = None, steps: np.ndarray | None = None, stop_time: bool = True):
        h = scenario.step
        times = np.arange(whole_steps(scenario) + 1) * h if times is None else np.asarray(times, dtype=float)
        n_steps = len(times) - 1
        steps = np.full(n_steps, h) if steps is None else np.asarray(steps, dtype=float)
        if len(steps) != n_steps:
            raise ValueError(f"{len(steps)} steps for {len(times)} communication points")
        every = record_every
        if every < 1 or n_steps % every:
            raise ValueError(f"record_every = {every} does not divide the {n_steps} steps")
        self.plant, self.controller, self.scenario = plant, controller, scenario
        self.times, self.n_steps, self.record_every, self.stop_time = times, n_steps, every, stop_time
        self.k = 0
        self._times, self._steps = times.tolist(), steps.tolist() + [h]  # Python floats: no numpy scalar per step
        self.reference = np.column_stack(scenario.task.reference(times))
        coupling = couple(plant.vars, controller.vars)
        outputs = {"plant": plant.outputs, "controller": controller.outputs}
        self.recorder = Recorder(n_steps // every + 1, outputs)
        self._live = self.recorder if every == 1 else Recorder(1, outputs)  # the rows the coupling goes through
        # Per-step transfers, bound once: outputs into rows of `live`, inputs from rows of arrays.
        # The controller's plant-sourced inputs are set in the plant's column order, so that they
        # are one run of consecutive columns that the FMU reads in place.
        live = self._live
        from_plant = np.array([plant.outputs["Real"].index(n) for n in coupling.controller_from_plant], dtype=np.intp)
        from_controller = np.array(
            [controller.outputs["Real"].index(n) for n in coupling.plant_from_controller], dtype=np.intp
        )
        ref_cols = [REFERENCE.index(n) for n in coupling.controller_from_reference]
        reference_in = np.ascontiguousarray(self.reference[:, ref_cols])
        self._read_plant = _row_reader(plant, live, "plant")
        self._read_controller = _row_reader(controller, live, "controller")
        order = np.argsort(from_plant, kind="stable")
        self._feed_from_plant = _row_writer(
            controller, [coupling.controller_from_plant[i] for i in order], live.arrays["plant", "Real"], from_plant[order]
        )
        self._feed_reference = _row_writer(
            controller, coupling.controller_from_reference, reference_in, np.arange(reference_in.shape[1])
        )
        self._feed_plant = _row_writer(plant, coupling.plant_from_controller, live.arrays["controller", "Real"],
                                       from_controller)
        # The measured pose (bench.sensor): the controller's object.* inputs overwritten after the plant's.
        self._sensor, self._measure = None, lambda j, k: None
        if scenario.pose_sensor is not None and set(POSE) <= set(coupling.controller_from_plant):
            self._pose_cols = [plant.outputs["Real"].index(n) for n in POSE]
            self._measured = np.zeros((1, 3))
            feed_pose = _row_writer(controller, list(POSE), self._measured, np.arange(3))
            plant_rows = live.arrays["plant", "Real"]

            def measure(j: int, k: int) -> None:
                self._measured[0] = self._sensor.deliver(k, plant_rows[j, self._pose_cols])
                feed_pose(0)

            self._measure = measure

    @property
    def jacobi(self) -> bool:
        return self.scenario.coupling == "jacobi"

    def start(self) -> None:
        """Initialization (module docstring), with the parameters of `scenario`."""
        plant, controller, duration = self.plant, self.controller, self.scenario.duration
        plant.setup_experiment(0.0, duration if self.stop_time else None)
        controller.setup_experiment(0.0, duration + self.scenario.step if self.stop_time else None)
        plant.set_parameters(self.scenario.plant_parameters())
        controller.set_parameters(self.scenario.controller_parameters())
        plant.enter_initialization_mode()
        controller.enter_initialization_mode()
        plant.exit_initialization_mode()
        self._read_plant(0)
        self._feed_from_plant(0)
        if self.scenario.pose_sensor is not None:
            self._sensor = Measurement(self.scenario.pose_sensor, self.scenario.step)
        self._measure(0, 0)
        self._feed_reference(0)
        controller.exit_initialization_mode()
        if self.jacobi:
            self._read_controller(0)  # its initial outputs drive the plant over [t_0, t_1)
        self.k = 0

    def step(self) -> None:
        """Communication point `k`."""
        self.advance(self.k + 1)

    def advance(self, k_end: int) -> None:
        """Communication points `k` .. k_end - 1 (k_end = n_steps + 1 includes the last one)."""
        n, every, jacobi = self.n_steps, self.record_every, self.jacobi
        if not self.k <= k_end <= n + 1:
            raise ValueError(f"cannot advance from communication point {self.k} to {k_end} of {n + 1}")
        plant, controller, rec, live = self.plant, self.controller, self.recorder, self._live
        read_plant, read_controller = self._read_plant, self._read_controller
        feed_from_plant, feed_reference, feed_plant = self._feed_from_plant, self._feed_reference, self._feed_plant
        measure = self._measure
        times, steps = self._times, self._steps
        for k in range(self.k, k_end):
            t, h = times[k], steps[k]
            j = k if every == 1 else 0
            if k:
                read_plant(j)
                feed_from_plant(j)
                measure(j, k)
                feed_reference(k)
            if jacobi and k < n:
                feed_plant(j - 1 if every == 1 and k else j)  # the controller outputs of t_{k-1}
            controller.do_step(t, h)
            read_controller(j)
            if every > 1 and k % every == 0:
                rec.store(k // every, live)
            if k == n:
                break
            if not jacobi:
                feed_plant(j)
            plant.do_step(t, h)
        self.k = k_end
