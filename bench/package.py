"""Package the release builds of the Rust crates as FMI 2.0 and FMI 3.0 co-simulation FMUs.

Each FMU binary exports, besides the FMI functions, `fmi_rs_model_description(fmiVersion,
generationDateAndTime, buffer, size)`: the model description generated from the Rust declaration
that the binary itself was compiled from. The packager loads the library it zips for this machine and
writes what that library declares, so an FMU cannot carry a description of another build; the
libraries of the other platforms come from the same cargo invocation of the same source (and the
tests have each declare the same text on its own platform, tests/test_platforms.py). The GUID /
instantiation token in it is a hash of the declaration, and the binary refuses any other one at
instantiation. The reviewed copies in modeldescription/ are kept equal to the same text (without
generation date) by `cargo test`.

Library folders: `$FMU_LIB_DIR` if set, one folder per platform separated by `os.pathsep` (`./run build`
sets target/<target>/release of each cargo-zigbuild target), else target/release. The platform of each
library, and so its binaries/ folder, is read from its header.
"""

from __future__ import annotations

import csv
import ctypes
import datetime
import html
import io
import os
import platform
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from .models import CONTROLLER, MODELS, MUJOCO_PLANT, PLANT, REFERENCE
from .paths import PACKAGE, ROOT, fmu_folder, shown

LICENSE = ROOT / "LICENSE"
REFERENCE_DIR = ROOT / "docs" / "reference"
"""The decimated reference result of each FMU, `<Model>.csv` (`gann-dev reference-results`)."""
PAPER = ("C. Yang, Y. Jiang, Z. Li, W. He, C.-Y. Su, “Neural Control of Bimanual Robots with Guaranteed Global "
         "Stability and Motion Precision”, IEEE Transactions on Industrial Informatics 13(3), 2017.")
COUPLING = {
    PLANT: "Inputs: the joint torques left.tau, right.tau from GannController. Outputs left.q, left.qd, "
           "right.q, right.qd go to GannController. Per communication step the bench master runs "
           "Gauss–Seidel: CircleReference and the controller step from t with the plant's outputs at t, "
           "then the plant steps from t with the controller's new torques. Only tau_applied depends "
           "directly on an input (tau).",
    CONTROLLER: "A sampled controller: fmi2DoStep / fmi3DoStep(t, h) samples its inputs (q, dq/dt of both "
           "arms from BimanualPlant; x_d, dx_d/dt, d2x_d/dt2 from CircleReference) at t, sets the torques "
           "held over [t, t+h) and advances the NN weights to t+h. No output depends directly on an "
           "input during stepping; at initialization the outputs are computed from the inputs.",
    REFERENCE: "No inputs. Outputs xd, xd_dot, xd_ddot (eq. (45)) are evaluated at the end of each step "
           "(t+h) and at the start time after initialization, so a master reading them after a step "
           "sees x_d(t_k) at t_k. Connect them to the GannController inputs of the same names.",
}
LS_REF = "extra/org.fmi-standard.fmi-ls-ref"
"""The folder of the FMI layered standard for reference files, FMI-LS-REF 1.0.0-alpha.1 (a draft): its manifest
`fmi-ls-manifest.xml` lists the related files; the experiment is in the MA-HS-Experiments format (docs/reference.md,
"Inside each FMU")."""
LS_REF_MANIFEST = """<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest" fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
  fmi-ls:fmi-ls-version="1.0.0-alpha.1"
  fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
  <Related type="application/x-ma-hs-experiments" source="circle.exp" role="experiment/validation"
    description="The default circle task: the three FMUs of the system, defaults, 20 s, Gauss-Seidel at 1 ms"/>
  <Related type="text/csv" source="circle_out.csv" role="result"
    description="This FMU's outputs every 50 ms of the circle experiment"/>
  <Related type="text/html" source="../../documentation/fmi-ls-ref.html" role="document"
    description="How to run the experiment and compare with the result (master, order, tolerance)"/>
</fmiReferences>
"""
LS_REF_EXPERIMENT = """<?xml version="1.0" encoding="UTF-8"?>
<Experiments xmlns="http://modelica.org/HSExperiments1/HSExperiments" name="{model}"
  description="Reference experiments of {model} (documentation/fmi-ls-ref.html)">
  <TransientExperiment name="circle" startTime="0" stopTime="20" stepSize="0.001"
    description="The default circle task: BimanualPlant, GannController and CircleReference with every parameter at
its start value, coupled by name, Gauss-Seidel with the controller stepped first, communication step 1 ms. {stimuli}
Compare each output: |yours - reference| &lt;= 1e-8 x (largest |value| of the column; 1 for a column that is 0).">
{elements}  </TransientExperiment>
</Experiments>
"""
LS_REF_DOCUMENT = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{model}: reference experiment</title></head>
<body>
<h1>{model}: reference experiment (FMI-LS-REF)</h1>
<p><code>extra/org.fmi-standard.fmi-ls-ref/</code> holds, per the FMI layered standard for reference files
(FMI-LS-REF 1.0.0-alpha.1, a draft): <code>fmi-ls-manifest.xml</code>; <code>circle.exp</code>, the experiment
(MA-HS-Experiments format); <code>circle_out.csv</code>, this FMU's outputs every 50 ms (t = 0 … 19.95 s, 400
rows){inputs}. Header: <code>time</code>, then the FMI 2.0 scalar names (in FMI 3.0, <code>left.q[1]</code> is
element 1 of the array <code>left.q</code>); Booleans are 0 / 1; 12 significant digits.</p>
<p><b>The experiment.</b> The default circle task: BimanualPlant, GannController and CircleReference with every
parameter at its start value in modelDescription.xml, 20 s, fixed communication step h = 1 ms.</p>
<p><b>Master, step, order.</b> At each communication point t: read every output at t; set GannController's
inputs (BimanualPlant's q, dq/dt and the other outputs of the same names, CircleReference's x_d, dx_d/dt,
d2x_d/dt2); doStep(t, h) of GannController; set BimanualPlant's torque inputs from GannController's new outputs;
doStep(t, h) of BimanualPlant and of CircleReference (Gauss–Seidel, controller first). A Jacobi master, or
another step, gives another trajectory, not round-off.</p>
<p><b>What a row holds.</b> Row t: the inputs set before doStep(t, h); for BimanualPlant and CircleReference the
outputs at t (read before that doStep; at t = 0 after initialization); for GannController the outputs read after
its doStep(t, h), the torque it holds over [t, t + h) (a tool that records outputs at the end of each step shows
them at t + h).</p>
<p><b>Stimuli.</b> The inputs are those of the closed loop; they change at every 1 ms step, so a run of this FMU
alone, driven by the 50 ms rows, is not the experiment: run the closed loop and use the stimuli to check what
your master feeds in.</p>
<p><b>Cross-check.</b> Record the outputs at the rows' times and compare each with
|yours − reference| ≤ 1e-8 × (largest |value| of the column in the CSV; 1 for a column that is 0 throughout).
The FMI 2.0 and 3.0 FMUs give the same numbers bit for bit; the RBF kernel a CPU selects (portable, AVX2, AVX-512)
changes them by at most 7.1e-10 of a column's scale, and a 1e-7 relative change of the object's mass by 1.6e-7
(docs/reference.md in the source repository).</p>
</body></html>
"""
REFERENCE_RESULT = """<h2>Reference result</h2>
<p>A reference experiment, the default circle task, and this FMU's results of it are in
<a href="../extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml">extra/org.fmi-standard.fmi-ls-ref/</a>
(FMI-LS-REF): <a href="fmi-ls-ref.html">fmi-ls-ref.html</a> says how to run it and compare.</p>
"""


def ls_ref_files(model: str, xml: str, reference: Path) -> dict[str, bytes]:
    """The FMI-LS-REF files of `model` (model description `xml`) from its reference CSV
    (docs/reference/<Model>.csv, header `name (unit)` with FMI 2.0 names): the manifest, the experiment, the
    outputs and (if any) the inputs as CSV with a `time` column and the names alone, and
    documentation/fmi-ls-ref.html."""
    with open(reference, newline="") as f:
        table = list(csv.reader(f))
    names = [h.rsplit(" (", 1)[0] for h in table[0]]
    # FMI 2.0 names each element (`left.q[1]`), FMI 3.0 the array (`left.q`)
    causality = {v.get("name"): v.get("causality") for v in ElementTree.fromstring(xml).iter() if v.get("causality")}
    causality = {n: causality.get(n, causality.get(n.split("[")[0])) for n in names}
    files: dict[str, bytes] = {}
    elements = ""
    for kind, part, tag in (("input", "circle_in.csv", "Stimuli"), ("output", "circle_out.csv", "References")):
        keep = [0] + [i for i, n in enumerate(names) if causality.get(n) == kind]
        if len(keep) == 1:
            continue
        text = io.StringIO()
        w = csv.writer(text, lineterminator="\n")
        w.writerows([row[i] for i in keep] for row in [["time", *names[1:]], *table[1:]])
        files[f"{LS_REF}/{part}"] = text.getvalue().encode()
        elements += f'    <{tag} source="{part}" type="text/csv"/>\n'
    stimuli = ("The stimuli are the inputs of the closed loop at the references' instants: they change at every "
               "step, so this FMU driven by them alone is not the experiment." if f"{LS_REF}/circle_in.csv" in files
               else "No inputs.")
    files[f"{LS_REF}/fmi-ls-manifest.xml"] = LS_REF_MANIFEST.encode()
    files[f"{LS_REF}/circle.exp"] = LS_REF_EXPERIMENT.format(model=model, stimuli=stimuli, elements=elements).encode()
    inputs = ", and <code>circle_in.csv</code>, the inputs it was given at the same instants (the experiment's stimuli)"
    files["documentation/fmi-ls-ref.html"] = LS_REF_DOCUMENT.format(
        model=model, inputs=inputs if f"{LS_REF}/circle_in.csv" in files else "").encode()
    return dict(sorted(files.items()))


ELF_MACHINES = {3: "x86", 62: "x86_64", 183: "aarch64"}
PE_MACHINES = {0x14C: "x86", 0x8664: "x86_64", 0xAA64: "aarch64"}
MACHO_CPUS = {7: "x86", 0x01000007: "x86_64", 0x0100000C: "aarch64"}
"""CPU codes of the three binary formats: ELF e_machine, PE (COFF) Machine, Mach-O cputype."""
LIBRARY_NAMES = {"linux": "lib{}.so", "windows": "{}.dll", "darwin": "lib{}.dylib"}
"""cargo's file name of a cdylib `{}` on each system."""


def binary_platform(lib: Path) -> tuple[str, str]:
    """(architecture, system) of the shared library `lib` from its header: ELF (Linux), PE (Windows) or a
    one-architecture Mach-O (macOS)."""
    head = lib.read_bytes()[:4096]
    if head[:4] == b"\x7fELF":
        code, table, system_ = int.from_bytes(head[18:20], "little" if head[5] == 1 else "big"), ELF_MACHINES, "linux"
    elif head[:2] == b"MZ":
        pe = int.from_bytes(head[0x3C:0x40], "little")
        if head[pe:pe + 4] != b"PE\0\0":
            raise ValueError(f"{lib}: MZ header without a PE header")
        code, table, system_ = int.from_bytes(head[pe + 4:pe + 6], "little"), PE_MACHINES, "windows"
    elif head[:4] in (b"\xcf\xfa\xed\xfe", b"\xce\xfa\xed\xfe"):
        code, table, system_ = int.from_bytes(head[4:8], "little"), MACHO_CPUS, "darwin"
    else:
        raise ValueError(f"{lib}: not an ELF, PE or one-architecture Mach-O file")
    if code not in table:
        raise ValueError(f"{lib}: unknown {system_} machine {code:#x}")
    return table[code], system_


def host_platform() -> tuple[str, str]:
    """(architecture, system) of this machine, in the names of `binary_platform`."""
    arch = platform.machine().lower()
    arch = {"amd64": "x86_64", "arm64": "aarch64", "i386": "x86", "i686": "x86"}.get(arch, arch)
    return arch, {"Linux": "linux", "Darwin": "darwin", "Windows": "windows"}[platform.system()]


def platform_folder(fmi_version: int, arch: str, system_: str) -> str:
    """binaries/ folder of a library of (arch, system): FMI 3.0 `<arch>-<sys>`; FMI 2.0.4 `linux64`, `win32`,
    `darwin64`, ... where the standard names the platform (x86 and x86-64), else the FMI 3.0 name (FMI 2.0.4
    recommends it for others). FMI 2.0 has one macOS folder, `darwin64`, whatever the architecture
    (`binaries` puts a universal library there)."""
    if fmi_version == 2 and system_ == "darwin":
        return "darwin64"
    if fmi_version == 3 or arch not in ("x86", "x86_64"):
        return f"{arch}-{system_}"
    return {"linux": "linux", "darwin": "darwin", "windows": "win"}[system_] + ("64" if arch == "x86_64" else "32")


def lib_dirs() -> list[Path]:
    """The library folders: `$FMU_LIB_DIR`, one folder per platform separated by `os.pathsep`, else
    target/release."""
    spec = os.environ.get("FMU_LIB_DIR")
    return [Path(d) for d in spec.split(os.pathsep) if d] if spec else [ROOT / "target" / "release"]


def libraries(model: str, dirs: list[Path] | None = None) -> dict[tuple[str, str], Path]:
    """The cdylibs cargo built for `model`, by (architecture, system): at most one per folder, found by
    cargo's file name of each system."""
    found: dict[tuple[str, str], Path] = {}
    for folder in dirs or lib_dirs():
        for name in LIBRARY_NAMES.values():
            lib = folder / name.format(model)
            if lib.is_file():
                key = binary_platform(lib)
                if key in found:
                    raise ValueError(f"{found[key]} and {lib} are both {key[0]}-{key[1]} libraries of {model}")
                found[key] = lib
    return found


def shared_library(model: str, dirs: list[Path] | None = None) -> Path:
    """The library of `model` for this machine (the one the packager loads for the model description)."""
    found = libraries(model, dirs)
    if host_platform() not in found:
        where = ", ".join(str(d) for d in dirs or lib_dirs())
        raise FileNotFoundError(f"no {'-'.join(host_platform())} library of {model} in {where}: "
                                "run `cargo build --release` first")
    return found[host_platform()]


def universal_macho(slices: list[bytes]) -> bytes:
    """One universal ("fat") Mach-O of one-architecture Mach-O files, as `lipo -create` writes it:
    a big-endian fat header, one fat_arch entry (cputype, cpusubtype, offset, size, log2 alignment) per
    slice, each slice at a multiple of its alignment (16 KiB for arm64's pages, 4 KiB otherwise)."""
    entries, body, offset = [], b"", 8 + 20 * len(slices)
    for data in slices:
        cpu, sub = int.from_bytes(data[4:8], "little"), int.from_bytes(data[8:12], "little")
        align = 14 if cpu == 0x0100000C else 12
        pad = -offset % (1 << align)
        body += b"\0" * pad
        offset += pad
        entries.append(b"".join(x.to_bytes(4, "big") for x in (cpu, sub, offset, len(data), align)))
        body += data
        offset += len(data)
    return (0xCAFEBABE).to_bytes(4, "big") + len(slices).to_bytes(4, "big") + b"".join(entries) + body


def binaries(model: str, fmi_version: int, libs: dict[tuple[str, str], Path]) -> dict[str, bytes]:
    """The files of binaries/ of `model`'s FMU, by path: each library in its platform folder; in FMI 2.0
    the macOS libraries as one universal library in `darwin64`."""
    files: dict[str, bytes] = {}
    darwin = [lib for (_, sys_), lib in sorted(libs.items()) if sys_ == "darwin"]
    for (arch, sys_), lib in sorted(libs.items()):
        if fmi_version == 2 and sys_ == "darwin":
            continue
        files[f"binaries/{platform_folder(fmi_version, arch, sys_)}/{model}{lib.suffix}"] = lib.read_bytes()
    if fmi_version == 2 and darwin:
        data = [lib.read_bytes() for lib in darwin]
        files[f"binaries/darwin64/{model}.dylib"] = data[0] if len(data) == 1 else universal_macho(data)
    return dict(sorted(files.items()))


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


def package(model: str, fmi_version: int = 2, out_dir: Path | None = None, dirs: list[Path] | None = None) -> Path:
    """Write `<out_dir>/<model>.fmu` (FMI `fmi_version`) from the libraries of every platform in `dirs`
    (default `lib_dirs()`) and what this machine's one declares."""
    libs = libraries(model, dirs)
    lib = shared_library(model, dirs)
    out_dir = out_dir or fmu_folder(fmi_version)
    generated = generation_date()
    xml = declared_description(lib, fmi_version, generated)
    reference = REFERENCE_DIR / f"{model}.csv"
    if not reference.is_file():
        print(f"warning: {reference} is missing (`gann-dev reference-results` writes it): "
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
        for name, data in binaries(model, fmi_version, libs).items():
            put(name, data)
        put("documentation/index.html", documentation(xml, fmi_version, reference.is_file()).encode())
        put("documentation/licenses/license.txt", LICENSE.read_bytes())
        if reference.is_file():
            for name, data in ls_ref_files(model, xml, reference).items():
                put(name, data)
    tmp.replace(fmu)
    return fmu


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
    with zipfile.ZipFile(out_dir / f"{PLANT}.fmu") as z:
        plant_xml = z.read("modelDescription.xml").decode()
    frames = arms.frames(read_variables("controller", out_dir / f"{CONTROLLER}.fmu").start_values())
    fmu = out_dir / f"{MUJOCO_PLANT}.fmu"
    with tempfile.TemporaryDirectory(prefix="mujoco-fmu-") as tmp:
        folder = Path(tmp)
        (folder / "BimanualPlant.xml").write_text(plant_xml)
        (folder / "frames.json").write_text(json.dumps(frames, indent=1))
        built = FmuBuilder.build_FMU(
            PACKAGE / "mujoco_fmu.py", folder / "built.fmu",
            project_files=[PACKAGE / "arms.py", PACKAGE / "mujoco_plant.py", folder / "BimanualPlant.xml",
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

