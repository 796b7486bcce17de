"""The packaged Linux libraries load on glibc 2.17 (manylinux2014): no symbol needs a newer GLIBC_ version.

`./run build` links them with cargo-zigbuild against glibc 2.17; a plain `cargo build` on this
machine links against the machine's glibc (2.34 or newer symbols), which this test refuses.
BimanualPlantMuJoCo.fmu is left out: its library is pythonfmu's, as pythonfmu ships it (it needs
glibc 2.32, docs/engines.md §2).
"""

from __future__ import annotations

import io
import sys
import zipfile
from pathlib import Path

import pytest
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

from bench.models import MODELS
from bench.paths import FMU_DIR

GLIBC_LEVEL = (2, 17)
"""Highest glibc symbol version a shipped library may need."""


def glibc_versions(elf: ELFFile) -> set[tuple[int, ...]]:
    """The GLIBC_x.y[.z] versions that the ELF file's version-needed section lists."""
    found = set()
    for section in elf.iter_sections():
        if isinstance(section, GNUVerNeedSection):
            for _library, auxiliaries in section.iter_versions():
                for aux in auxiliaries:
                    name = aux.name
                    if name.startswith("GLIBC_") and name[6:7].isdigit():
                        found.add(tuple(int(x) for x in name[6:].split(".")))
    return found


def packaged_libraries() -> list[tuple[str, bytes]]:
    """(fmu/member, bytes) of every Linux shared library inside the FMUs of the crates, build/fmus/**/<MODEL>.fmu."""
    libs = []
    for fmu in sorted(f for f in FMU_DIR.rglob("*.fmu") if f.stem in MODELS):
        with zipfile.ZipFile(fmu) as z:
            for member in z.namelist():
                if member.startswith("binaries/") and member.endswith(".so"):
                    libs.append((f"{fmu.relative_to(FMU_DIR)}:{member}", z.read(member)))
    return libs


LIBRARIES = packaged_libraries()


def test_fmus_ship_linux_libraries():
    if not LIBRARIES:
        pytest.skip("no FMUs built: run `./run build` first")
    assert {name.split(":")[0] for name, _ in LIBRARIES} >= {"BimanualPlant.fmu", "GannController.fmu"}


@pytest.mark.parametrize("name,data", LIBRARIES, ids=[n for n, _ in LIBRARIES])
def test_library_needs_at_most_glibc_2_17(name, data):
    versions = glibc_versions(ELFFile(io.BytesIO(data)))
    assert versions, f"{name}: no GLIBC_ version needed at all: not a glibc-linked library?"
    newest = max(versions)
    assert newest <= GLIBC_LEVEL, f"{name} needs GLIBC_{'.'.join(map(str, newest))}"


def test_reader_sees_a_newer_glibc():
    """The reader is not vacuous: this machine's Python interpreter, linked against the machine's
    glibc, needs versions above 2.17."""
    exe = Path(sys.executable).resolve()
    with exe.open("rb") as f:
        versions = glibc_versions(ELFFile(f))
    if not versions:
        pytest.skip(f"{exe} is statically linked")
    assert max(versions) > GLIBC_LEVEL, versions
