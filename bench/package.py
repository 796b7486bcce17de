"""Package the release builds of the Rust crates as FMI 2.0 co-simulation FMUs."""

from __future__ import annotations

import os
import platform
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = ROOT / "build" / "fmus"
MODELS = ("BimanualPlant", "GannController")


def platform_folder() -> str:
    """FMI 2.0 binaries folder name of this machine."""
    system = {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}[platform.system()]
    return system + ("64" if platform.architecture()[0] == "64bit" else "32")


def shared_library(model: str, target: Path) -> Path:
    """Path of the cdylib cargo built for `model`."""
    prefix, suffix = {"linux": ("lib", ".so"), "darwin": ("lib", ".dylib"), "win": ("", ".dll")}[
        platform_folder()[:-2]
    ]
    return target / f"{prefix}{model}{suffix}"


def package(model: str, out_dir: Path = FMU_DIR, target: Path = ROOT / "target" / "release") -> Path:
    """Write `<out_dir>/<model>.fmu` from modeldescription/<model>.xml and the release library."""
    xml = ROOT / "modeldescription" / f"{model}.xml"
    lib = shared_library(model, target)
    for path in (xml, lib):
        if not path.is_file():
            raise FileNotFoundError(f"{path} is missing: run `cargo build --release` first")
    out_dir.mkdir(parents=True, exist_ok=True)
    fmu = out_dir / f"{model}.fmu"
    tmp = fmu.with_suffix(f".{os.getpid()}.tmp")  # unique: concurrent builds must not share it
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(xml, "modelDescription.xml")
        z.write(lib, f"binaries/{platform_folder()}/{model}{lib.suffix}")
    tmp.replace(fmu)
    return fmu


def main() -> None:
    for model in MODELS:
        fmu = package(model)
        print(f"{fmu.relative_to(ROOT)}  {fmu.stat().st_size / 1024:.0f} KiB")
