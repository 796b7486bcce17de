"""`gann-dev ssp`: the whole circle task as an SSP 1.0 archive, build/ssp/GannCircle.ssp.

Contents:

* `SystemStructure.ssd` (SSP 1.0): one system of three components, `reference`
  (CircleReference.fmu), `controller` (GannController.fmu), `plant` (BimanualPlant.fmu), the
  FMI 2.0 FMUs under `resources/`;
* the connections, by variable name as in `bench.coupling.couple`: `reference.xd[k]`,
  `xd_dot[k]`, `xd_ddot[k]` -> the controller's inputs of the same name; every plant output of the
  name of a controller input -> that input (`left.q[k]`, `left.qd[k]`, ...); every controller
  output of the name of a plant input -> that input (`left.tau[k]`, ...);
* connectors for those, plus the plant's object pose `object.x`, `object.y`, `object.theta`
  (masters that record connectors only, such as fmpy's, record the pose too);
* one parameter set per component, `resources/<component>.ssv`, bound to the component: every
  parameter of the FMU with the value of the bench's scenario (the FMUs' start values, i.e. the
  paper's parameters, with the scenario's overrides: initial pose, mode; the reference's centre,
  amplitude, period and heading of eq. (45));
* a default experiment 0 .. duration with the OSP annotation of a fixed-step algorithm of the
  bench's communication step (used by OSP libcosim).

Beside it, `GannCircleMeasuredPose.ssp` is the same system with the controller's `pose.source` = 1:
the controller closes the loop on the plant's object pose, wired into its `object.x`, `object.y`,
`object.theta` inputs (docs/model.md §8), as a motion-capture system would feed it.

The SSD fixes no order of execution: a master that steps all components from the values of the
previous communication point (Jacobi, e.g. libcosim's fixed-step algorithm) feeds the plant the
torque of the previous point; see docs/tools.md for the consequences and for fmpy's
`simulate_ssp`.
"""

from __future__ import annotations

import os
import zipfile
from collections.abc import Collection
from dataclasses import dataclass, replace
from pathlib import Path
from xml.etree import ElementTree as ET

from .coupling import couple
from .models import PREFIXES
from .paths import fmu_path, shown, ssp_folder
from .scenarios import Scenario, circle, reference_parameters
from .variables import Variables, read_variables

SSP_NAME = "GannCircle.ssp"
MEASURED_POSE_SSP_NAME = "GannCircleMeasuredPose.ssp"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
COMPONENTS = tuple((prefix, PREFIXES[prefix]) for prefix in ("reference", "controller", "plant"))
"""(component name, model) in the order of the SSD."""
POSE = ("object.x", "object.y", "object.theta")


@dataclass(frozen=True)
class Connection:
    start: tuple[str, str]
    end: tuple[str, str]


def connections(reference: Variables, controller: Variables, plant: Variables) -> list[Connection]:
    """All connections of the task, by name (see the module docstring)."""
    coupling = couple(plant, controller)
    missing = [n for n in coupling.controller_from_reference if n not in reference.names("output")]
    if missing:
        raise KeyError(f"CircleReference has no output for the controller inputs {missing}")
    out = [Connection(("reference", n), ("controller", n)) for n in coupling.controller_from_reference]
    out += [Connection(("plant", n), ("controller", n)) for n in coupling.controller_from_plant]
    out += [Connection(("controller", n), ("plant", n)) for n in coupling.plant_from_controller]
    return out


def parameter_values(scenario: Scenario, tables: dict[str, Variables]) -> dict[str, dict[str, float]]:
    """Per component: every parameter's value in the scenario (start values with its overrides)."""
    overrides = {"reference": reference_parameters(scenario.task), "controller": scenario.controller_parameters(),
                 "plant": scenario.plant_parameters()}
    values = {}
    for component, table in tables.items():
        table.resolve(list(overrides[component]), "parameter")
        values[component] = {**table.start_values(), **overrides[component]}
    return values


def _number(type_: str, value: float) -> tuple[str, str]:
    """(ssv element, value literal) of a parameter of FMI type `type_`."""
    if type_ == "Real":
        return "Real", repr(float(value))
    if type_ == "Boolean":
        return "Boolean", "true" if value else "false"
    if float(value) != int(value):
        raise ValueError(f"{value} is not an integer")
    return "Integer", str(int(value))


def ssv(name: str, values: dict[str, float], table: Variables) -> bytes:
    """An SSP 1.0 parameter set (.ssv) of `values`."""
    root = ET.Element(f"{{{NS['ssv']}}}ParameterSet", {"version": "1.0", "name": name})
    params = ET.SubElement(root, f"{{{NS['ssv']}}}Parameters")
    for pname, value in values.items():
        p = ET.SubElement(params, f"{{{NS['ssv']}}}Parameter", {"name": pname})
        kind, literal = _number(table.by_name[pname].type, value)
        ET.SubElement(p, f"{{{NS['ssv']}}}{kind}", {"value": literal})
    return _xml(root)


def _xml(root: ET.Element) -> bytes:
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def ssd(scenario: Scenario, tables: dict[str, Variables], links: list[Connection]) -> bytes:
    """SystemStructure.ssd of the task (see the module docstring)."""
    s, c = NS["ssd"], NS["ssc"]
    root = ET.Element(f"{{{s}}}SystemStructureDescription", {"version": "1.0", "name": "GannCircle"})
    system = ET.SubElement(root, f"{{{s}}}System", {
        "name": "GannCircle",
        "description": "Bimanual Baxter carrying an object along the circle of eq. (45) under the GANN controller"})
    elements = ET.SubElement(system, f"{{{s}}}Elements")
    ends = {(comp, var): kind for link in links for (comp, var), kind in ((link.start, "output"), (link.end, "input"))}
    ends.update({("plant", n): "output" for n in POSE})
    for component, model in COMPONENTS:
        e = ET.SubElement(elements, f"{{{s}}}Component", {
            "name": component, "type": "application/x-fmu-sharedlibrary", "source": f"resources/{model}.fmu"})
        connectors = ET.SubElement(e, f"{{{s}}}Connectors")
        table = tables[component]
        for name in (n for n in table.by_name if (component, n) in ends):
            kind = ends[component, name]
            conn = ET.SubElement(connectors, f"{{{s}}}Connector", {"name": name, "kind": kind})
            ET.SubElement(conn, f"{{{c}}}{table.by_name[name].type}")
        bindings = ET.SubElement(e, f"{{{s}}}ParameterBindings")
        ET.SubElement(bindings, f"{{{s}}}ParameterBinding", {"source": f"resources/{component}.ssv"})
    links_el = ET.SubElement(system, f"{{{s}}}Connections")
    for link in links:
        ET.SubElement(links_el, f"{{{s}}}Connection", {
            "startElement": link.start[0], "startConnector": link.start[1],
            "endElement": link.end[0], "endConnector": link.end[1]})
    experiment = ET.SubElement(root, f"{{{s}}}DefaultExperiment",
                               {"startTime": "0.0", "stopTime": repr(float(scenario.duration))})
    annotations = ET.SubElement(experiment, f"{{{s}}}Annotations")
    annotation = ET.SubElement(annotations, f"{{{c}}}Annotation", {"type": "com.opensimulationplatform"})
    algorithm = ET.SubElement(annotation, f"{{{NS['osp']}}}Algorithm")
    ET.SubElement(algorithm, f"{{{NS['osp']}}}FixedStepAlgorithm", {"baseStepSize": repr(float(scenario.step))})
    return _xml(root)


def build(fmu_dir: Path | None = None, out: Path | None = None, scenario: Scenario | None = None,
          unconnected: Collection[str] = ()) -> Path:
    """Write the SSP of `scenario` (default: the gann circle task) from the FMI 2.0 FMUs in `fmu_dir`
    (default: the FMU folder of `bench.paths`) to `out` (default: GannCircle.ssp in `paths.ssp_folder()`),
    without the connections into the controller inputs named in `unconnected` (e.g. the grasp
    wrenches `left.f[k]`, `right.f[k]`, to run the controller as wired with the paper's signals only)."""
    scenario = scenario or circle("gann")
    out = out or ssp_folder() / SSP_NAME
    fmus = {component: fmu_path(model, 2, fmu_dir) for component, model in COMPONENTS}
    tables = {component: read_variables(component, path) for component, path in fmus.items()}
    links = connections(tables["reference"], tables["controller"], tables["plant"])
    unknown = set(unconnected) - {c.end[1] for c in links if c.end[0] == "controller"}
    if unknown:
        raise KeyError(f"no connection into the controller inputs {sorted(unknown)}")
    links = [c for c in links if not (c.end[0] == "controller" and c.end[1] in unconnected)]
    values = parameter_values(scenario, tables)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(f".{os.getpid()}.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd(scenario, tables, links))
        for component, model in COMPONENTS:
            z.write(fmus[component], f"resources/{model}.fmu")
            z.writestr(f"resources/{component}.ssv", ssv(component, values[component], tables[component]))
    tmp.replace(out)
    return out


def measured_pose(scenario: Scenario) -> Scenario:
    """`scenario` with the controller closing the loop on the measured object pose (`pose.source` = 1)."""
    return replace(scenario, controller_params={**scenario.controller_params, "pose.source": 1})


def main() -> None:
    for path in (build(), build(out=ssp_folder() / MEASURED_POSE_SSP_NAME, scenario=measured_pose(circle("gann")))):
        print(f"{shown(path)}  {path.stat().st_size / 1024:.0f} KiB")

