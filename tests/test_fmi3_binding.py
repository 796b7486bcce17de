"""bench/fmi3_binding.py on a toy FMI 3.0 FMU (tests/fmi3_toy), built here with the C compiler and
fmpy's FMI 3.0 headers: scalar names over arrays, whole-array transfers, parameters set in part,
Boolean outputs, and errors with the FMU's log."""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi3 import _FMU3

from bench.fmi3_binding import Slave3
from bench.slave import FMUError

TOY = Path(__file__).parent / "fmi3_toy"


@pytest.fixture(scope="module")
def toy_fmu(tmp_path_factory) -> Path:
    cc = shutil.which("cc")
    if cc is None:
        pytest.fail("no C compiler (cc) to build the toy FMI 3.0 FMU")
    d = tmp_path_factory.mktemp("toy")
    source = (TOY / "toy.c").read_text()
    defined = set(re.findall(r"^fmi3\w+ (fmi3\w+)\(|^void (fmi3\w+)\(", source, re.MULTILINE))
    defined = {a or b for a, b in defined}
    stubs = "".join(f"int {n}(void) {{ return 3; }}\n" for n in sorted(dir(_FMU3))
                    if n.startswith("fmi3") and n not in defined)  # fmpy binds every FMI 3.0 function
    (d / "stubs.c").write_text(stubs)
    headers = Path(fmpy.__file__).parent / "c-code"
    lib = d / "Toy.so"
    subprocess.run([cc, "-shared", "-fPIC", "-O1", f"-I{headers}", "-o", str(lib), str(TOY / "toy.c"),
                    str(d / "stubs.c")], check=True)
    fmu = d / "Toy.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(TOY / "modelDescription.xml", "modelDescription.xml")
        z.write(lib, "binaries/x86_64-linux/Toy.so")
    return fmu


@pytest.fixture
def toy(toy_fmu):
    slave = Slave3(toy_fmu, "toy")
    yield slave
    slave.free()


def start(slave: Slave3, params: dict) -> None:
    slave.setup_experiment(0.0, 1.0)
    slave.set_parameters(params)
    slave.enter_initialization_mode()
    slave.exit_initialization_mode()


def test_arrays_have_scalar_names(toy):
    assert toy.vars.names("input") == ["u[1]", "u[2]", "u[3]"]
    assert toy.outputs == {"Real": ["y[1]", "y[2]", "y[3]"], "Integer": [], "Boolean": ["big"]}
    assert toy.vars.start_values() == {"mode": 0.0, "gain[1]": 1.0, "gain[2]": 2.0}


def test_rows_in_and_out(toy):
    start(toy, {"mode": 1, "gain[1]": 3.0})  # gain[2] keeps its start value: the array is set whole
    source = np.array([[1.0, 2.0, 3.0], [0.5, 0.5, 0.5], [9.0, 1.0, 2.0]])
    write = toy.row_writer(["u[1]", "u[2]", "u[3]"], source, [0, 1, 2])
    gather = toy.row_writer(["u[1]", "u[2]", "u[3]"], source, [2, 0, 1])
    real, boolean = np.zeros((4, 3)), np.zeros((4, 1), dtype=np.int32)
    read = toy.row_reader({"Real": real, "Boolean": boolean})
    read(0)
    for k, w in enumerate((write, write, gather)):
        w(k)
        toy.do_step(0.1 * k, 0.1)
        read(k + 1)
    factor = 3.0 * 2 * 0.1  # gain[1] (mode + 1) h
    expected = np.cumsum([[0, 0, 0], source[0], source[1], source[2, [2, 0, 1]]], axis=0) * factor
    np.testing.assert_allclose(real, expected, rtol=1e-15)
    assert boolean.ravel().tolist() == [0, 0, 0, 1]
    rows = {"Real": np.zeros(3), "Boolean": np.zeros(1, dtype=np.int32)}
    toy.read(rows)
    np.testing.assert_array_equal(rows["Real"], real[3])


def test_writers_take_whole_arrays_only(toy):
    source = np.zeros((1, 3))
    with pytest.raises(ValueError, match="whole array"):
        toy.row_writer(["u[2]", "u[1]", "u[3]"], source, [0, 1, 2])
    with pytest.raises(ValueError, match="whole array"):
        toy.row_writer(["u[1]", "u[2]"], source, [0, 1])


def test_failed_step_raises_with_the_fmu_log(toy):
    start(toy, {"gain[1]": 100.0})
    toy.row_writer(["u[1]", "u[2]", "u[3]"], np.ones((1, 3)), [0, 1, 2])(0)
    with pytest.raises(FMUError, match=r"fmi3DoStep returned Error:\n  \[Error\] logStatusError: y\[1\] above 5"):
        toy.do_step(0.0, 0.1)


def test_wrong_token_fails_at_instantiation(toy_fmu, tmp_path):
    broken = tmp_path / "Toy.fmu"
    with zipfile.ZipFile(toy_fmu) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b"{toy-1}", b"{toy-2}")
            dst.writestr(item, data)
    with pytest.raises(FMUError, match="fmi3InstantiateCoSimulation failed"):
        Slave3(broken, "toy2")
