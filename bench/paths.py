"""Where the bench finds the FMUs: the one resolution every command and module goes through.

The FMU folder is, in this order: the `--fmus DIR` option of `gann-bench` (which sets the
environment variable below, so worker processes see it too), `$GANN_BENCH_FMUS`, the `build/fmus`
of the checkout the bench runs from (`python -m bench` or an editable install), else `build/fmus`
in the current folder. FMI 2.0 FMUs lie in that folder, FMI 3.0 ones in its `fmi3/`, the SSP in the
`ssp/` folder beside it (`build/ssp/GannCircle.ssp` of a checkout).
"""

from __future__ import annotations

import os
from pathlib import Path

ENV = "GANN_BENCH_FMUS"
"""Environment variable naming the FMU folder."""
FMI_VERSIONS = (2, 3)
PACKAGE = Path(__file__).resolve().parent
ROOT = PACKAGE.parent
"""The repository root when the bench runs from a checkout (see CHECKOUT); the developer commands'
files (cargo's `target/`, `docs/`, `modeldescription/`, `tests/`) lie below it."""
CHECKOUT = ROOT if (ROOT / "Cargo.toml").is_file() and (ROOT / "fmu").is_dir() else None
"""The repository the bench is imported from, or None for an installed copy."""


class MissingFMU(FileNotFoundError):
    """An FMU the command needs is not in the FMU folder."""

    def __str__(self) -> str:
        return str(self.args[0])


def use_fmus(folder: Path) -> None:
    """Make `folder` the FMU folder of this process and of the processes it starts (`--fmus`)."""
    os.environ[ENV] = str(Path(folder).resolve())


def fmu_folder(fmi: int = 2) -> Path:
    """The folder of the FMUs of FMI version `fmi` (see the module docstring)."""
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"FMI version {fmi} is not one of {FMI_VERSIONS}")
    if os.environ.get(ENV):
        root = Path(os.environ[ENV])
    elif CHECKOUT is not None:
        root = CHECKOUT / "build" / "fmus"
    else:
        root = Path.cwd() / "build" / "fmus"
    return root if fmi == 2 else root / "fmi3"


def ssp_folder() -> Path:
    """Where `gann-dev ssp` writes GannCircle.ssp: `ssp/` beside the FMU folder."""
    return fmu_folder(2).parent / "ssp"


def description(model: str, folder: Path | None = None) -> Path:
    """Where to read the FMI 2.0 model description of `model`: its FMU, or before the first build the
    checkout's reviewed copy `modeldescription/<model>.xml` (a test keeps the two equal)."""
    path = (fmu_folder(2) if folder is None else folder) / f"{model}.fmu"
    reviewed = CHECKOUT / "modeldescription" / f"{model}.xml" if CHECKOUT is not None else None
    if not path.is_file() and folder is None and reviewed is not None and reviewed.is_file():
        return reviewed
    return fmu_path(model, 2, folder)


def fmu_path(model: str, fmi: int = 2, folder: Path | None = None) -> Path:
    """`<folder>/<model>.fmu` (default folder: `fmu_folder(fmi)`); `MissingFMU` if it is not there."""
    folder = fmu_folder(fmi) if folder is None else folder
    path = folder / f"{model}.fmu"
    if not path.is_file():
        raise MissingFMU(f"{model}.fmu not found in {folder}: run `./run build`, or pass --fmus DIR "
                         f"(or set {ENV}) naming the folder of the FMUs")
    return path


def shown(path: Path) -> Path:
    """`path` relative to the current folder where it lies inside it."""
    return path.relative_to(Path.cwd()) if path.is_relative_to(Path.cwd()) else path


def __getattr__(name: str) -> Path:
    """`FMU_DIR` and `FMU3_DIR` (for the tests): `fmu_folder(2)` and `fmu_folder(3)`, resolved when read."""
    if name in ("FMU_DIR", "FMU3_DIR"):
        return fmu_folder(2 if name == "FMU_DIR" else 3)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
