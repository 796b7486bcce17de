"""The build reproduces the committed reference results docs/reference/<Model>.csv (docs/reference.md).

Each FMU's CSV is compared column by column: |run − CSV| / (largest |value| of the column) must stay within
`reference_results.TOLERANCE` (1e-8), set from the measured difference between the RBF kernels a CI machine
may select (at most 7.1e-10) with a margin for other round-off. A negative control shows that the comparison
fails for a 1e-6 relative change of one plant parameter. The packaged FMUs carry the same files.
"""

from __future__ import annotations

import csv
import io
import zipfile
from dataclasses import replace
from xml.etree import ElementTree

import pytest

from bench import reference_results
from bench.master import fmu_folder, run
from bench.models import MODELS
from bench.package import REFERENCE_DIR
from bench.paths import FMU3_DIR, FMU_DIR
from bench.scenarios import circle

LS = "http://fmi-standard.org/fmi-ls-manifest"
HS = "http://modelica.org/HSExperiments1/HSExperiments"


@pytest.fixture(scope="module")
def tables() -> dict[str, reference_results.Table]:
    if not (FMU_DIR / "GannController.fmu").exists():
        pytest.skip("FMUs not built: run `./run build` first")
    return {t.model: t for t in reference_results.compute()}


def out_of_tolerance(table: reference_results.Table) -> dict[str, float]:
    deviation = reference_results.deviation(table, REFERENCE_DIR / f"{table.model}.csv")
    return {name: d for name, d in deviation.items() if d > reference_results.TOLERANCE}


@pytest.mark.parametrize("model", MODELS)
def test_the_build_matches_the_committed_reference(tables, model):
    table = tables[model]
    assert len(table.time) == 400 and table.time[-1] == pytest.approx(19.95)
    assert {c.causality for c in table.columns} == ({"output"} if model == "CircleReference" else {"input", "output"})
    assert out_of_tolerance(table) == {}


def test_the_controller_sees_the_reference_fmu_and_the_plant_sees_the_controller(tables):
    """The coupling the CSVs document: the controller's x_d inputs are CircleReference's outputs, the
    plant's torque inputs the controller's outputs, the controller's q inputs the plant's outputs (same rows)."""
    plant, controller, reference = (tables[m] for m in MODELS)
    for name in ("xd[1]", "xd[2]", "xd_dot[1]", "xd_ddot[2]"):
        assert abs(controller.column(name) - reference.column(name)).max() < 1e-12, name
    for name in ("left.tau[1]", "right.tau[3]", "left.q[2]", "right.qd[3]", "object.theta", "left.f[2]"):
        assert (plant.column(name) == controller.column(name)).all(), name


def test_a_small_parameter_change_is_out_of_tolerance():
    """Negative control: object mass × (1 + 1e-6) moves the closed loop by ≈ 1.6e-6 of a column's scale."""
    if not (FMU_DIR / "GannController.fmu").exists():
        pytest.skip("FMUs not built: run `./run build` first")
    scenario = replace(circle("gann", reference_results.DURATION, reference_results.STEP),
                       plant_params={"object.mass": 0.1 * (1 + 1e-6)})
    plant, controller = reference_results.closed_loop_tables(run(scenario), fmu_folder(2))
    assert out_of_tolerance(plant) and out_of_tolerance(controller)


@pytest.mark.parametrize("folder", [FMU_DIR, FMU3_DIR], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("model", MODELS)
def test_each_fmu_carries_its_reference_result(folder, model):
    fmu = folder / f"{model}.fmu"
    if not fmu.exists():
        pytest.skip(f"{fmu} not built: run `./run build` first")
    folder = "extra/org.fmi-standard.fmi-ls-ref"
    with zipfile.ZipFile(fmu) as z:
        files = {n.removeprefix(folder + "/"): z.read(n) for n in z.namelist() if n.startswith(folder)}
        index = z.read("documentation/index.html").decode()
        assert "circle" in z.read("documentation/fmi-ls-ref.html").decode()
    manifest = ElementTree.fromstring(files["fmi-ls-manifest.xml"])
    assert manifest.get(f"{{{LS}}}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    sources = {r.get("role"): r.get("source") for r in manifest.iter("Related")}
    assert sources == {"experiment/validation": "circle.exp", "result": "circle_out.csv",
                       "document": "../../documentation/fmi-ls-ref.html"}
    experiment = ElementTree.fromstring(files["circle.exp"]).find(f"{{{HS}}}TransientExperiment")
    assert (experiment.get("stopTime"), experiment.get("stepSize")) == ("20", "0.001")
    parts = {e.tag.split("}")[1]: e.get("source") for e in experiment}
    assert parts == ({"References": "circle_out.csv"} if model == "CircleReference"
                     else {"Stimuli": "circle_in.csv", "References": "circle_out.csv"})
    # the stimuli and references are the committed CSV's columns, inputs and outputs, with the names alone
    headers, values = reference_results.read(REFERENCE_DIR / f"{model}.csv")
    shipped = {}
    for part in parts.values():
        with io.StringIO(files[part].decode()) as f:
            head, *rows = list(csv.reader(f))
        assert head[0] == "time"
        shipped.update({name: [float(r[i]) for r in rows] for i, name in enumerate(head)})
    assert shipped == {h.rsplit(" (", 1)[0] if i else "time": values[:, i].tolist() for i, h in enumerate(headers)}
    assert 'href="fmi-ls-ref.html"' in index and "../extra/org.fmi-standard.fmi-ls-ref/" in index
