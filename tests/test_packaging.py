"""The packaged FMUs carry what their binaries declare, and nothing else is accepted.

* The modelDescription.xml inside each of the six FMUs is, byte for byte, what the binary inside the
  same FMU returns from `fmi_rs_model_description` (with the FMU's generation date), and the
  reviewed copies in modeldescription/ are that text without the date.
* A GUID (FMI 2.0) or instantiation token (FMI 3.0) that is not the binary's is refused at
  instantiation; the packaged one is accepted.
* FMI 3.0 FMUs validate with fmpy; both versions have documentation, licence, metadata, and the
  platform folder of the standard; packaging twice gives identical files.
"""

from __future__ import annotations

import ctypes as C
import os
import re
import shutil
import zipfile
from pathlib import Path

import pytest
from test_tools import fmpy_validate

from bench import package
from bench.models import MODELS
from bench.paths import FMU3_DIR, FMU_DIR, ROOT

FMUS = [(v, FMU_DIR / f"{m}.fmu" if v == 2 else FMU3_DIR / f"{m}.fmu") for v in (2, 3) for m in MODELS]
IDS = [f"fmi{v}-{p.stem}" for v, p in FMUS]
TOKEN = {2: "guid", 3: "instantiationToken"}


def unpack(fmu: Path, into: Path) -> tuple[str, Path]:
    """modelDescription.xml text and the shared library of `fmu` for this machine, extracted into `into`."""
    with zipfile.ZipFile(fmu) as z:
        z.extractall(into)
    libs = [p for p in (into / "binaries").rglob("*") if p.is_file() and p.suffix == ".so"
            and package.binary_platform(p) == package.host_platform()]
    assert len(libs) == 1, libs
    return (into / "modelDescription.xml").read_text(encoding="utf-8"), libs[0]


def attribute(xml: str, name: str) -> str:
    m = re.search(rf'<fmiModelDescription[^>]* {name}="([^"]*)"', xml)
    assert m, name
    return m.group(1)


@pytest.mark.parametrize(("version", "fmu"), FMUS, ids=IDS)
def test_packaged_description_is_what_the_binary_declares(version, fmu, tmp_path):
    xml, lib = unpack(fmu, tmp_path)
    date = attribute(xml, "generationDateAndTime")
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", date)
    assert package.declared_description(lib, version, date) == xml
    reviewed = ROOT / "modeldescription" / ("" if version == 2 else "fmi3") / f"{fmu.stem}.xml"
    assert package.declared_description(lib, version, None) == reviewed.read_text(encoding="utf-8")
    assert xml.replace(f' generationDateAndTime="{date}"', "") == reviewed.read_text(encoding="utf-8")


LOGGER2 = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)
LOGGER3 = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)


class Callbacks2(C.Structure):
    _fields_ = [("logger", LOGGER2), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p), ("componentEnvironment", C.c_void_p)]


def instantiate(lib: Path, version: int, token: str, messages: list[str]):
    """An instance (or None) from the FMU binary `lib` with `token`; logged texts go to `messages`."""
    dll = C.CDLL(str(lib))
    if version == 2:
        log2 = LOGGER2(lambda env, name, status, cat, fmt, text: messages.append(text.decode()))
        callbacks = Callbacks2(log2, None, None, None, None)
        f = dll.fmi2Instantiate
        f.restype, f.argtypes = C.c_void_p, [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_void_p, C.c_int, C.c_int]
        c = f(b"t", 1, token.encode(), b"", C.byref(callbacks), 0, 0)
        free = dll.fmi2FreeInstance
    else:
        log3 = LOGGER3(lambda env, status, cat, text: messages.append(text.decode()))
        f = dll.fmi3InstantiateCoSimulation
        f.restype = C.c_void_p
        f.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool, C.c_bool, C.c_bool, C.c_void_p,
                      C.c_size_t, C.c_void_p, LOGGER3, C.c_void_p]
        c = f(b"t", token.encode(), b"", False, False, False, False, None, 0, None, log3, None)
        free = dll.fmi3FreeInstance
    free.argtypes = [C.c_void_p]
    if c:
        free(c)
    return c


@pytest.mark.parametrize(("version", "fmu"), FMUS, ids=IDS)
def test_a_token_that_is_not_the_binarys_is_refused(version, fmu, tmp_path):
    xml, lib = unpack(fmu, tmp_path)
    token = attribute(xml, TOKEN[version])
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", token)
    messages: list[str] = []
    assert instantiate(lib, version, token, messages), messages
    stale = token[:-2] + ("0" if token[-2] != "0" else "1") + "}"
    assert not instantiate(lib, version, stale, messages)
    assert "the model description is not this binary's" in messages[-1], messages


@pytest.mark.parametrize("fmu", [f for v, f in FMUS if v == 3], ids=[i for i in IDS if i.startswith("fmi3")])
def test_fmi3_fmpy_validate_reports_nothing(fmu):
    assert fmpy_validate(fmu) == []


@pytest.mark.parametrize(("version", "fmu"), FMUS, ids=IDS)
def test_contents_and_metadata(version, fmu):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        xml = z.read("modelDescription.xml").decode()
        doc = z.read("documentation/index.html").decode()
        licence = z.read("documentation/licenses/license.txt")
    assert f"binaries/{package.platform_folder(version, *package.host_platform())}/{fmu.stem}.so" in names
    assert licence == (ROOT / "LICENSE").read_bytes() and b"MIT License" in licence
    for attr in ("version", "author", "license", "generationDateAndTime"):
        assert attribute(xml, attr)
    for text in ("Yang", "Coupling", "Outputs", "Parameters"):
        assert text in doc
    names = re.findall(r'<(?:ScalarVariable|Float64|Int32|Boolean|Enumeration) name="([^"]+)"', xml)
    assert len(names) > 10
    for name in names:
        assert name == "time" or f"<td>{name}</td>" in doc, name


def test_platform_folder_follows_the_library(tmp_path):
    """The folder comes from the library's header (ELF, PE, Mach-O): an aarch64 library is never called linux64."""
    elf = bytearray(64)
    elf[:4], elf[4], elf[5] = b"\x7fELF", 2, 1
    dll = bytearray(0x100)
    dll[:2], dll[0x3C:0x40], dll[0x80:0x84] = b"MZ", (0x80).to_bytes(4, "little"), b"PE\0\0"
    dylib = bytearray(32)
    dylib[:4] = b"\xcf\xfa\xed\xfe"
    cases = [(elf, 18, 2, 183, ("aarch64-linux", "aarch64-linux")), (elf, 18, 2, 62, ("linux64", "x86_64-linux")),
             (dll, 0x84, 2, 0x8664, ("win64", "x86_64-windows")),
             (dylib, 4, 4, 0x0100000C, ("darwin64", "aarch64-darwin")),
             (dylib, 4, 4, 0x01000007, ("darwin64", "x86_64-darwin"))]
    for head, at, size, code, folders in cases:
        head[at:at + size] = code.to_bytes(size, "little")
        lib = tmp_path / "lib"
        lib.write_bytes(bytes(head))
        assert tuple(package.platform_folder(v, *package.binary_platform(lib)) for v in (2, 3)) == folders, code
    lib.write_bytes(b"#!/bin/sh\n")
    with pytest.raises(ValueError, match="not an ELF"):
        package.binary_platform(lib)


def test_universal_library_holds_each_slice_aligned(tmp_path):
    """FMI 2.0's darwin64 library: both Mach-O slices, each at a page boundary (16 KiB for arm64)."""
    from binary_formats import fat_slices

    slices = [b"\xcf\xfa\xed\xfe" + cpu.to_bytes(4, "little") + bytes(100 + i) for i, cpu in
              enumerate((0x01000007, 0x0100000C))]
    fat = package.universal_macho(slices)
    assert fat_slices(fat) == {0x01000007: slices[0], 0x0100000C: slices[1]}
    assert fat.index(slices[1]) % (1 << 14) == 0 and fat.index(slices[0]) % (1 << 12) == 0


def test_packaging_is_repeatable_and_reads_fmu_lib_dir(tmp_path, monkeypatch):
    """FMU_LIB_DIR selects the library directory; the same commit packs into identical bytes."""
    libs = tmp_path / "libs"
    libs.mkdir()
    model = MODELS[2]
    shutil.copy(package.shared_library(model), libs)  # the build's FMU_LIB_DIR (./run exports it)
    monkeypatch.setenv("FMU_LIB_DIR", f"{tmp_path / 'empty'}{os.pathsep}{libs}")
    assert package.shared_library(model) == libs / f"lib{model}.so"
    a = package.package(model, 3, tmp_path / "a").read_bytes()
    b = package.package(model, 3, tmp_path / "b").read_bytes()
    assert a == b
    monkeypatch.setenv("FMU_LIB_DIR", str(tmp_path / "empty"))
    with pytest.raises(FileNotFoundError):
        package.package(model, 3, tmp_path / "c")
