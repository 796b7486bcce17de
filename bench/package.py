"""Package the release builds of the Rust crates as FMI 2.0 and FMI 3.0 co-simulation FMUs.

Each FMU binary exports, besides the FMI functions, `fmi_rs_model_description(fmiVersion,
generationDateAndTime, buffer, size)`: the model description generated from the Rust declaration
that the binary itself was compiled from. The packager loads the very library it zips and writes
what that library declares, so an FMU cannot carry a description of another build. The GUID /
instantiation token in it is a hash of the declaration, and the binary refuses any other one at
instantiation. The reviewed copies in modeldescription/ are kept equal to the same text (without
generation date) by `cargo test`.

Library directory: `$FMU_LIB_DIR` if set (e.g. target/x86_64-unknown-linux-gnu/release of a
cargo-zigbuild build), else target/release.
"""

from __future__ import annotations

import ctypes
import datetime
import html
import os
import platform
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from .paths import fmu_folder

HERE = Path(__file__).resolve().parent

ROOT = Path(__file__).resolve().parent.parent
MODELS = ("BimanualPlant", "GannController", "CircleReference")
LICENSE = ROOT / "LICENSE"
REFERENCE_DIR = ROOT / "docs" / "reference"
"""The decimated reference result of each FMU, `<Model>.csv` (`python -m bench reference-results`)."""
PAPER = ("C. Yang, Y. Jiang, Z. Li, W. He, C.-Y. Su, “Neural Control of Bimanual Robots with Guaranteed Global "
         "Stability and Motion Precision”, IEEE Transactions on Industrial Informatics 13(3), 2017.")
COUPLING = {
    "BimanualPlant": "Inputs: the joint torques left.tau, right.tau from GannController. Outputs left.q, left.qd, "
                     "right.q, right.qd go to GannController. Per communication step the bench master runs "
                     "Gauss–Seidel: CircleReference and the controller step from t with the plant's outputs at t, "
                     "then the plant steps from t with the controller's new torques. Only tau_applied depends "
                     "directly on an input (tau).",
    "GannController": "A sampled controller: fmi2DoStep / fmi3DoStep(t, h) samples its inputs (q, dq/dt of both "
                      "arms from BimanualPlant; x_d, dx_d/dt, d2x_d/dt2 from CircleReference) at t, sets the torques "
                      "held over [t, t+h) and advances the NN weights to t+h. No output depends directly on an "
                      "input during stepping; at initialization the outputs are computed from the inputs.",
    "CircleReference": "No inputs. Outputs xd, xd_dot, xd_ddot (eq. (45)) are evaluated at the end of each step "
                       "(t+h) and at the start time after initialization, so a master reading them after a step "
                       "sees x_d(t_k) at t_k. Connect them to the GannController inputs of the same names.",
}
REFERENCE_RESULT = """<h2>Reference result</h2>
<p><a href="reference_result.csv">reference_result.csv</a> holds this FMU's inputs and outputs every 50 ms
(t = 0 … 19.95 s, 400 rows) of the default circle task: BimanualPlant, GannController and CircleReference with
every parameter at its default, 20 s, fixed communication step h = 1 ms. Header: <code>name (unit)</code> with
the FMI 2.0 scalar names (in FMI 3.0, <code>left.q[1]</code> is element 1 of the array <code>left.q</code>);
Booleans are 0 / 1.</p>
<p><b>Master, step, order.</b> At each communication point t: read every output at t; set GannController's
inputs (BimanualPlant's q, dq/dt and the other outputs of the same names, CircleReference's x_d, dx_d/dt,
d2x_d/dt2); doStep(t, h) of GannController; set BimanualPlant's torque inputs from GannController's new outputs;
doStep(t, h) of BimanualPlant and of CircleReference (Gauss–Seidel, controller first). A Jacobi master, or
another step, gives another trajectory, not round-off.</p>
<p><b>What a row holds.</b> Row t: the inputs set before doStep(t, h); for BimanualPlant and CircleReference the
outputs at t (read before that doStep; at t = 0 after initialization); for GannController the outputs read after
its doStep(t, h), the torque it holds over [t, t + h) (a tool that records outputs at the end of each step shows
them at t + h).</p>
<p><b>Cross-check.</b> Record the same columns at the rows' times and compare each with
|yours − reference| ≤ 1e-8 × (largest |value| of the column in the CSV; 1 for a column that is 0 throughout).
The FMI 2.0 and 3.0 FMUs give the same numbers bit for bit; the RBF kernel a CPU selects (portable, AVX2, AVX-512)
changes them by at most 7.1e-10 of a column's scale, and a 1e-7 relative change of the object's mass by 1.6e-7
(docs/reference.md in the source repository).</p>
"""
ELF_MACHINES = {3: "x86", 62: "x86_64", 183: "aarch64"}


def __getattr__(name: str) -> Path:
    """`FMU_DIR` and `FMU3_DIR` (for the tests): the FMU folders of `bench.paths`, resolved when read."""
    if name in ("FMU_DIR", "FMU3_DIR"):
        return fmu_folder(2 if name == "FMU_DIR" else 3)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def machine(lib: Path | None = None) -> str:
    """CPU architecture of `lib` (from its ELF header) or, for other formats, of this machine."""
    if lib is not None and lib.is_file():
        head = lib.read_bytes()[:20]
        if head[:4] == b"\x7fELF":
            code = int.from_bytes(head[18:20], "little" if head[5] == 1 else "big")
            if code not in ELF_MACHINES:
                raise ValueError(f"{lib}: unknown ELF machine {code}")
            return ELF_MACHINES[code]
    arch = platform.machine().lower()
    return {"amd64": "x86_64", "arm64": "aarch64", "i386": "x86", "i686": "x86"}.get(arch, arch)


def system() -> str:
    return {"Linux": "linux", "Darwin": "darwin", "Windows": "windows"}[platform.system()]


def platform_folder(fmi_version: int, lib: Path | None = None) -> str:
    """binaries/ folder name: FMI 3.0 `<arch>-<sys>`; FMI 2.0.4 `linux64`, `win32`, ... where the standard
    names the platform (x86 and x86_64), else the FMI 3.0 name (FMI 2.0.4 recommends it for others)."""
    arch, sys_ = machine(lib), system()
    if fmi_version == 3 or arch not in ("x86", "x86_64"):
        return f"{arch}-{sys_}"
    bits = "64" if arch == "x86_64" else "32"
    return {"linux": "linux", "darwin": "darwin", "windows": "win"}[sys_] + bits


def lib_dir() -> Path:
    return Path(os.environ["FMU_LIB_DIR"]) if os.environ.get("FMU_LIB_DIR") else ROOT / "target" / "release"


def shared_library(model: str, target: Path | None = None) -> Path:
    """Path of the cdylib cargo built for `model`."""
    prefix, suffix = {"linux": ("lib", ".so"), "darwin": ("lib", ".dylib"), "windows": ("", ".dll")}[system()]
    return (target or lib_dir()) / f"{prefix}{model}{suffix}"


def generation_date() -> str:
    """generationDateAndTime: $SOURCE_DATE_EPOCH, else the date of the last git commit (so that repeated
    builds of one commit give equal files), else the Unix epoch."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        try:
            epoch = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%ct"], capture_output=True,
                                   text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            epoch = "0"
    moment = datetime.datetime.fromtimestamp(int(epoch or 0), tz=datetime.UTC)
    return moment.strftime("%Y-%m-%dT%H:%M:%SZ")


def declared_description(lib: Path, fmi_version: int, generated: str | None) -> str:
    """The model description that the library `lib` declares (its `fmi_rs_model_description`)."""
    dll = ctypes.CDLL(str(lib))
    f = dll.fmi_rs_model_description
    f.restype = ctypes.c_size_t
    f.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    date = generated.encode() if generated is not None else None
    size = f(fmi_version, date, None, 0)
    if size == 0:
        raise RuntimeError(f"{lib}: fmi_rs_model_description({fmi_version}) failed")
    buf = ctypes.create_string_buffer(size)
    if f(fmi_version, date, buf, size) != size:
        raise RuntimeError(f"{lib}: fmi_rs_model_description changed its size")
    return buf.value.decode()


def documentation(xml: str, fmi_version: int, reference_result: bool = True) -> str:
    """documentation/index.html: interface, parameters with units and ranges, coupling, the reference result
    (if `reference_result`), paper reference."""
    root = ElementTree.fromstring(xml)
    model = root.get("modelName", "")
    rows: dict[str, list[str]] = {"input": [], "output": [], "parameter": []}
    elements = root.find("ModelVariables")
    assert elements is not None
    for v in elements:
        if v.get("causality") == "independent":
            continue
        if fmi_version == 2:
            t = next(iter(v))
            ty, attrs = t.tag, {**v.attrib, **t.attrib}
        else:
            ty, attrs = v.tag, dict(v.attrib)
            dim = v.find("Dimension")
            if dim is not None:
                ty += f"[{dim.get('start')}]"
        bounds = f"{attrs.get('min', '-∞')} … {attrs.get('max', '∞')}" if "min" in attrs or "max" in attrs else ""
        cells = [attrs["name"], attrs["valueReference"], ty, attrs.get("unit", ""), attrs.get("start", ""), bounds,
                 attrs.get("description", "")]
        rows[attrs["causality"]].append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
    head = "<tr><th>name</th><th>value reference</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>"
    sections = "".join(
        f"<h2>{title}</h2>\n<table>\n{head}\n" + "\n".join(rows[c]) + "\n</table>\n"
        for c, title in (("input", "Inputs"), ("output", "Outputs"), ("parameter", "Parameters")) if rows[c])
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(model)}</title>
<style>table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head>
<body>
<h1>{html.escape(model)} (FMI {fmi_version}.0 co-simulation)</h1>
<p>{html.escape(root.get("description", ""))}</p>
<p>Version {html.escape(root.get("version", ""))}, {html.escape(root.get("author", ""))}, licence {html.escape(root.get("license", ""))}
(<a href="licenses/license.txt">licenses/license.txt</a>). Generated from the variable declaration of the binary.</p>
<h2>Coupling</h2>
<p>{html.escape(COUPLING[model])}</p>
{REFERENCE_RESULT if reference_result else ""}<h2>Reference</h2>
<p>{html.escape(PAPER)}</p>
{sections}</body></html>
"""


def package(model: str, fmi_version: int = 2, out_dir: Path | None = None, target: Path | None = None) -> Path:
    """Write `<out_dir>/<model>.fmu` (FMI `fmi_version`) from the library and what it declares."""
    lib = shared_library(model, target)
    if not lib.is_file():
        raise FileNotFoundError(f"{lib} is missing: run `cargo build --release` first")
    out_dir = out_dir or fmu_folder(fmi_version)
    generated = generation_date()
    xml = declared_description(lib, fmi_version, generated)
    reference = REFERENCE_DIR / f"{model}.csv"
    if not reference.is_file():
        print(f"warning: {reference} is missing (`python -m bench reference-results` writes it): "
              f"{model}.fmu has no reference result", file=sys.stderr)
    out_dir.mkdir(parents=True, exist_ok=True)
    fmu = out_dir / f"{model}.fmu"
    tmp = fmu.with_suffix(f".{os.getpid()}.tmp")  # unique: concurrent builds must not share it
    stamp = (int(generated[:4]), int(generated[5:7]), int(generated[8:10]), 0, 0, 0)
    stamp = max(stamp, (1980, 1, 1, 0, 0, 0))  # ZIP cannot store earlier dates
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        def put(name: str, data: bytes) -> None:
            info = zipfile.ZipInfo(name, stamp)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, data)
        put("modelDescription.xml", xml.encode())
        put(f"binaries/{platform_folder(fmi_version, lib)}/{model}{lib.suffix}", lib.read_bytes())
        put("documentation/index.html", documentation(xml, fmi_version, reference.is_file()).encode())
        put("documentation/licenses/license.txt", LICENSE.read_bytes())
        if reference.is_file():
            put("documentation/reference_result.csv", reference.read_bytes())
    tmp.replace(fmu)
    return fmu


MUJOCO = "BimanualPlantMuJoCo"
"""BimanualPlant on MuJoCo (docs/engines.md §2), FMI 2.0 only, built by pythonfmu from bench/mujoco_fmu.py."""


def mujoco_description(built: str, plant: str) -> str:
    """BimanualPlant's model description `plant` made the MuJoCo FMU's: its variables in their order
    (names, units, start values, causalities, the model structure by index), each numbered by its
    position as pythonfmu numbers them; the header, the CoSimulation element and the log categories
    of pythonfmu's description `built`."""
    ours, theirs = ElementTree.fromstring(built), ElementTree.fromstring(plant)
    for key in ("modelName", "guid", "generationTool", "generationDateAndTime", "description"):
        theirs.set(key, ours.get(key))
    theirs[:] = [ours.find(e.tag) if e.tag in ("CoSimulation", "LogCategories") else e for e in theirs]
    for index, v in enumerate(theirs.iter("ScalarVariable")):
        v.set("valueReference", str(index))
    return ElementTree.tostring(theirs, encoding="unicode", xml_declaration=True)


def package_mujoco(out_dir: Path | None = None) -> Path:
    """Write `<out_dir>/BimanualPlantMuJoCo.fmu` from bench/mujoco_fmu.py, bench/mujoco_plant.py,
    bench/arms.py, the model description of `<out_dir>/BimanualPlant.fmu` (its variables) and the
    arms' fixed frames from GannController.fmu's `kin.*` start values."""
    import json
    import tempfile

    from pythonfmu.builder import FmuBuilder

    from . import arms
    from .variables import read_variables

    out_dir = out_dir or fmu_folder(2)
    with zipfile.ZipFile(out_dir / "BimanualPlant.fmu") as z:
        plant_xml = z.read("modelDescription.xml").decode()
    frames = arms.frames(read_variables("controller", out_dir / "GannController.fmu").start_values())
    fmu = out_dir / f"{MUJOCO}.fmu"
    with tempfile.TemporaryDirectory(prefix="mujoco-fmu-") as tmp:
        folder = Path(tmp)
        (folder / "BimanualPlant.xml").write_text(plant_xml)
        (folder / "frames.json").write_text(json.dumps(frames, indent=1))
        built = FmuBuilder.build_FMU(
            HERE / "mujoco_fmu.py", folder / "built.fmu",
            project_files=[HERE / "arms.py", HERE / "mujoco_plant.py", folder / "BimanualPlant.xml",
                           folder / "frames.json"])
        tmp_fmu = fmu.with_suffix(f".{os.getpid()}.tmp")
        with zipfile.ZipFile(built) as src, zipfile.ZipFile(tmp_fmu, "w", zipfile.ZIP_DEFLATED) as dst:
            for item in src.infolist():
                data = src.read(item)
                if item.filename == "modelDescription.xml":
                    data = mujoco_description(data.decode(), plant_xml).encode()
                dst.writestr(item, data)
            dst.writestr("documentation/licenses/license.txt", LICENSE.read_bytes())
        tmp_fmu.replace(fmu)
    return fmu


def main() -> None:
    for version in (2, 3):
        for model in MODELS:
            fmu = package(model, version)
            print(f"{shown(fmu)}  {fmu.stat().st_size / 1024:.0f} KiB")
    fmu = package_mujoco()
    print(f"{shown(fmu)}  {fmu.stat().st_size / 1024:.0f} KiB")


def shown(path: Path) -> Path:
    """`path` relative to the current folder where it lies inside it."""
    return path.relative_to(Path.cwd()) if path.is_relative_to(Path.cwd()) else path
