"""Every platform the FMUs ship for is run, or for macOS checked, before it ships (docs/tools.md, "Platforms").

* Each FMU (FMI 2.0 and 3.0) carries a library for x86-64 and aarch64 Linux, x86-64 Windows and x86-64
  and arm64 macOS, in the standards' platform folders; FMI 2.0's `darwin64` holds one universal library
  whose slices are the FMI 3.0 ones.
* `cosim-check` (tools/cosim_check), a small FMI 2.0 master built for each runnable platform, runs the 20 s
  circle task on that platform's libraries as packaged: natively on x86-64 Linux, under wine on Windows,
  under qemu-user on aarch64 Linux. The native run matches the committed reference results
  (docs/reference.md); the Windows run (same kernel, another C library) and the aarch64 run (portable
  kernel, another C library) agree with it within the reference results' tolerance, the Windows run from
  last-bit differences at t = 0 (`START_ROUNDING`).
* Under each runner the libraries declare the reviewed model descriptions, and the RBF kernel picked at
  run time is the one the CPU allows (the same as natively under wine, the portable one on aarch64).
* The Windows DLLs export exactly the FMI functions of the Linux libraries and import system DLLs only;
  the macOS libraries, which nothing here can run, export the same C functions (and mangled Rust symbols:
  see the test), load only libSystem, carry the minimum macOS version of `MIN_MACOS` and, for arm64, the
  code signature Apple silicon requires.

The runners come from `./run test` (Debian's wine64, qemu-user and the aarch64 glibc, installed when it
runs as root; the cosim-check builds); a missing runner skips its tests with the reason.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from binary_formats import CPU_ARM64, CPU_X86_64, LC_CODE_SIGNATURE, MH_DYLIB, elf_exports, fat_slices, macho, pe

from bench import reference_results
from bench.models import MODELS
from bench.package import REFERENCE_DIR
from bench.paths import FMU3_DIR, FMU_DIR, ROOT

FOLDERS = {2: {"linux64", "aarch64-linux", "win64", "darwin64"},
           3: {"x86_64-linux", "aarch64-linux", "x86_64-windows", "x86_64-darwin", "aarch64-darwin"}}
SUFFIX = {"linux64": ".so", "x86_64-linux": ".so", "aarch64-linux": ".so", "win64": ".dll", "x86_64-windows": ".dll",
          "darwin64": ".dylib", "x86_64-darwin": ".dylib", "aarch64-darwin": ".dylib"}
"""The library suffix of each platform folder."""
STEP, STEPS = 1e-3, 20000
QEMU_STEPS = 5000
"""aarch64 under qemu-user: the first 5 s (the run is emulated, about 10x slower)."""
START_ROUNDING = 1e-12
"""Largest |Windows − Linux| / signal scale accepted at t = 0: the runs start apart only in the last bits
(the plant's initial pose goes through the C library's `atan2`, `sin`, `cos`: mingw-w64's Universal CRT, here
wine's, against glibc's), and the closed loop then carries that round-off (docs/tools.md, "Platforms")."""
MIN_MACOS = {CPU_X86_64: (13, 0, 0), CPU_ARM64: (13, 0, 0)}
"""Minimum macOS of the libraries (LC_BUILD_VERSION): macOS 13, the default of the zig 0.15 linker (which
ignores rustc's lower deployment targets, 10.12 and 11.0)."""
WINDOWS_SYSTEM_DLLS = re.compile(r"(kernel32|ntdll|bcryptprimitives|advapi32|ws2_32|userenv|msvcrt|"
                                 r"api-ms-win-[a-z0-9-]+)\.dll")
"""DLLs that every Windows 10 or later has; a mingw runtime DLL (libgcc_s, libwinpthread) is not one."""
MACOS_SYSTEM = {"/usr/lib/libSystem.B.dylib", "/usr/lib/libiconv.2.dylib", "/usr/lib/libcharset.1.dylib"}
"""libSystem, and libiconv with its libcharset, which the `libc` crate links on Apple targets: all in every
macOS's /usr/lib."""
MACOS_RUNTIME = {"rust_eh_personality", "__isOSVersionAtLeast", "__isPlatformVersionAtLeast", "__dso_handle",
                 "_mh_dylib_header"}
"""The C-named symbols the macOS libraries export besides the FMI functions: Rust's unwinding personality,
compiler-rt's OS version checks and two symbols the linker defines."""


def fmu_path(model: str, version: int) -> Path:
    return (FMU_DIR if version == 2 else FMU3_DIR) / f"{model}.fmu"


def binaries(model: str, version: int) -> dict[str, bytes]:
    """binaries/<folder>/<file> of an FMU, by folder."""
    with zipfile.ZipFile(fmu_path(model, version)) as z:
        return {Path(n).parent.name: z.read(n) for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}


@pytest.fixture(scope="module", autouse=True)
def built():
    if not fmu_path("GannController", 3).is_file():
        pytest.skip("FMUs not built: run `./run build` first")


@pytest.mark.parametrize("version", (2, 3))
@pytest.mark.parametrize("model", MODELS)
def test_every_platform_is_in_its_folder(model, version):
    with zipfile.ZipFile(fmu_path(model, version)) as z:
        names = {n for n in z.namelist() if n.startswith("binaries/")}
    assert names == {f"binaries/{folder}/{model}{SUFFIX[folder]}" for folder in FOLDERS[version]}


# --- the runners ---------------------------------------------------------------------------------------

WINE_PREFIX = ROOT / "build" / "tools" / "wine"
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")


class Runner:
    """One platform's cosim-check and how to start it; `why_not` says what is missing."""

    def __init__(self, folder: str, target: str, exe: str, command: list[str], needs: list[tuple[Path | str, str]]):
        self.folder, self.exe = folder, ROOT / "target" / target / "release" / exe
        self.command = command
        missing = [why for what, why in [(self.exe, "`./run test` builds it"), *needs]
                   if not (Path(what).exists() if isinstance(what, Path) else shutil.which(what))]
        self.why_not = f"{folder}: " + "; ".join(missing) if missing else ""
        self.path_prefix = "Z:" if folder == "win64" else ""

    def path(self, p: Path) -> str:
        """`p` as the program sees it (wine maps the Unix root to drive Z:)."""
        return self.path_prefix + (str(p).replace("/", "\\") if self.path_prefix else str(p))

    def run(self, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
        if self.why_not:
            pytest.skip(self.why_not)
        env = {**os.environ, "WINEPREFIX": str(WINE_PREFIX), "WINEDEBUG": "-all"}
        done = subprocess.run([*self.command, str(self.exe), *args], capture_output=True, text=True, env=env,
                              timeout=timeout)
        assert done.returncode == 0, done.stderr
        return done


INSTALL = "(`./run test` installs Debian's {} when it runs as root)"
RUNNERS = {
    "linux64": Runner("linux64", "x86_64-unknown-linux-gnu", "cosim-check", [], []),
    "win64": Runner("win64", "x86_64-pc-windows-gnu", "cosim-check.exe", ["wine"],
                    [("wine", "wine is not installed " + INSTALL.format("wine64"))]),
    "aarch64-linux": Runner("aarch64-linux", "aarch64-unknown-linux-gnu", "cosim-check",
                            ["qemu-aarch64", "-L", str(AARCH64_SYSROOT)],
                            [("qemu-aarch64", "qemu-aarch64 is not installed " + INSTALL.format("qemu-user")),
                             (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1",
                              "no aarch64 glibc " + INSTALL.format("libc6-arm64-cross"))]),
}


@pytest.fixture(scope="module")
def libraries(tmp_path_factory) -> Path:
    """Every FMU's FMI 2.0 binaries/ folders, extracted: <dir>/<folder>/<model>.<suffix>."""
    root = tmp_path_factory.mktemp("binaries")
    for model in MODELS:
        for folder, data in binaries(model, 2).items():
            (root / folder).mkdir(exist_ok=True)
            (root / folder / f"{model}{SUFFIX[folder]}").write_bytes(data)
    return root


@pytest.fixture(scope="module")
def wine_stub():
    """bcryptprimitives.dll beside cosim-check.exe: wine 8 lacks the ProcessPrng that Rust's standard library
    imports (tools/wine_stub/bcryptprimitives.c), built with the pinned zig."""
    runner = RUNNERS["win64"]
    if runner.why_not:
        pytest.skip(runner.why_not)
    dll = runner.exe.parent / "bcryptprimitives.dll"
    subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "x86_64-windows-gnu", "-shared", "-o", str(dll),
                    str(ROOT / "tools" / "wine_stub" / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    return dll


def runner(folder: str, request) -> Runner:
    if folder == "win64":
        request.getfixturevalue("wine_stub")
    return RUNNERS[folder]


# --- one declaration, one description --------------------------------------------------------------------


@pytest.mark.parametrize("folder", RUNNERS)
def test_each_platform_declares_the_reviewed_descriptions(folder, libraries, tmp_path, request):
    r = runner(folder, request)
    for model in MODELS:
        for version in (2, 3):
            out = tmp_path / f"{model}-{version}.xml"
            r.run("describe", r.path(libraries / folder / f"{model}{SUFFIX[folder]}"), str(version),
                  r.path(out))
            reviewed = ROOT / "modeldescription" / ("" if version == 2 else "fmi3") / f"{model}.xml"
            assert out.read_text(encoding="utf-8") == reviewed.read_text(encoding="utf-8"), (model, version)


# --- the kernel choice ------------------------------------------------------------------------------------


def cpu_kernels() -> str:
    """The kernels this CPU runs by /proc/cpuinfo, as `cosim-check kernels` prints them."""
    flags = set(re.search(r"^flags\s*:(.*)$", Path("/proc/cpuinfo").read_text(), re.MULTILINE).group(1).split())
    kernels = ["portable"] + (["avx2"] if {"avx2", "fma"} <= flags else []) + (["avx512"] if "avx512f" in flags else [])
    return f"{','.join(kernels)} -> {kernels[-1]}"


@pytest.mark.parametrize("folder", RUNNERS)
def test_the_kernel_choice_is_right_on_each_platform(folder, request):
    printed = runner(folder, request).run("kernels").stdout.strip()
    assert printed == ("portable -> portable" if folder == "aarch64-linux" else cpu_kernels())


# --- the closed loop --------------------------------------------------------------------------------------


def variables(model: str) -> list[tuple[str, int, str]]:
    """(name, value reference, causality) of the Real variables of the reviewed FMI 2.0 description."""
    root = ElementTree.parse(ROOT / "modeldescription" / f"{model}.xml").getroot()
    return [(v.get("name"), int(v.get("valueReference")), v.get("causality")) for v in root.iter("ScalarVariable")
            if v.find("Real") is not None]


ROLES = {"BimanualPlant": "plant", "GannController": "controller", "CircleReference": "reference"}


def plan(folder: str, libraries: Path, steps: int, r: Runner) -> tuple[str, list[tuple[str, str]]]:
    """The plan of the default circle task (connections by name, as the bench couples the FMUs) and the
    recorded columns (FMU role, variable name): every Real output."""
    outputs = {ROLES[m]: {n: vr for n, vr, c in variables(m) if c == "output"} for m in MODELS}
    lines = [f"fmu {ROLES[m]} {r.path(libraries / folder / (m + SUFFIX[folder]))}" for m in MODELS]
    for model in ("GannController", "BimanualPlant"):
        to = ROLES[model]
        for name, vr, causality in variables(model):
            if causality != "input":
                continue
            source = next(s for s in ("reference", "plant", "controller") if s != to and name in outputs[s])
            lines.append(f"link {source} {outputs[source][name]} {to} {vr}")
    columns = [(role, name) for role, names in outputs.items() for name in names]
    lines += [f"record {role} {outputs[role][name]}" for role, name in columns]
    lines.append(f"steps {STEP!r} {steps}")
    return "\n".join(lines) + "\n", columns


def closed_loop(folder: str, libraries: Path, steps: int, tmp_path: Path, request) -> tuple[np.ndarray, list]:
    r = runner(folder, request)
    text, columns = plan(folder, libraries, steps, r)
    (tmp_path / "plan.txt").write_text(text)
    r.run("run", r.path(tmp_path / "plan.txt"), r.path(tmp_path / "out.f64"))
    data = np.fromfile(tmp_path / "out.f64", dtype="<f8").reshape(steps + 1, len(columns))
    return data, columns


@pytest.fixture(scope="module")
def native(libraries, tmp_path_factory, request):
    return closed_loop("linux64", libraries, STEPS, tmp_path_factory.mktemp("native"), request)


def relative_deviation(a: np.ndarray, b: np.ndarray, rows: slice = slice(None)) -> np.ndarray:
    """Per column: max |a − b| over `rows` relative to the column's scale, the largest |b| of all rows (1 where
    b is 0)."""
    scale = np.abs(b).max(axis=0)
    scale[scale == 0] = 1.0
    return (np.abs(a[rows] - b[rows]) / scale).max(axis=0)


def worst(deviation: np.ndarray, columns: list) -> str:
    i = int(np.argmax(deviation))
    return f"{deviation[i]:.2e} ({'.'.join(columns[i])})"


def test_the_native_run_reproduces_the_reference_results(native):
    """Anchors the master: its x86-64 Linux run is the bench's run of docs/reference/ (to its tolerance)."""
    data, columns = native
    role_model = {role: model for model, role in ROLES.items()}
    for role in ROLES.values():
        headers, ref = reference_results.read(REFERENCE_DIR / f"{role_model[role]}.csv")
        names = [h.rsplit(" (", 1)[0] for h in headers]
        picked = [(i, names.index(name)) for i, (r, name) in enumerate(columns) if r == role]
        rows = np.rint(ref[:, 0] / STEP).astype(int)
        ours = data[rows][:, [i for i, _ in picked]]
        theirs = ref[:, [j for _, j in picked]]
        deviation = relative_deviation(ours, theirs)
        print(f"linux64 {role} vs docs/reference:", worst(deviation, [columns[i] for i, _ in picked]))
        assert deviation.max() <= reference_results.TOLERANCE, worst(deviation, [columns[i] for i, _ in picked])


def test_windows_agrees_with_linux(native, libraries, tmp_path, request):
    """Same code, same kernel; only the C library's rounding differs: the runs start within START_ROUNDING
    and stay within the reference results' tolerance."""
    data, columns = closed_loop("win64", libraries, STEPS, tmp_path, request)
    start = relative_deviation(data, native[0], slice(0, 1))
    assert start.max() <= START_ROUNDING, worst(start, columns)
    deviation = relative_deviation(data, native[0])
    print("win64 vs linux64:", worst(deviation, columns))
    assert deviation.max() <= reference_results.TOLERANCE, worst(deviation, columns)


def test_aarch64_agrees_with_linux_x86_64(native, libraries, tmp_path, request):
    data, columns = closed_loop("aarch64-linux", libraries, QEMU_STEPS, tmp_path, request)
    deviation = relative_deviation(data, native[0][:QEMU_STEPS + 1])
    print("aarch64-linux vs linux64:", worst(deviation, columns))
    assert deviation.max() <= reference_results.TOLERANCE, worst(deviation, columns)


# --- what the binaries export and need ----------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
def test_windows_dlls_export_the_linux_functions_and_need_only_windows(model):
    linux, windows = (binaries(model, 3)[f] for f in ("x86_64-linux", "x86_64-windows"))
    assert binaries(model, 2)["win64"] == windows
    dll = pe(windows)
    assert dll.machine == 0x8664
    assert dll.exports == elf_exports(linux)
    assert {"fmi2DoStep", "fmi3DoStep", "fmi_rs_model_description"} <= dll.exports
    assert all(WINDOWS_SYSTEM_DLLS.fullmatch(name) for name in dll.imports), dll.imports


@pytest.mark.parametrize("model", MODELS)
def test_macos_libraries_export_the_linux_functions_and_need_only_system_libraries(model):
    fmi3, fmi2 = binaries(model, 3), binaries(model, 2)
    linux = elf_exports(fmi3["x86_64-linux"])
    slices = fat_slices(fmi2["darwin64"])
    assert slices == {CPU_X86_64: fmi3["x86_64-darwin"], CPU_ARM64: fmi3["aarch64-darwin"]}
    for cpu, data in slices.items():
        lib = macho(data)
        assert (lib.cpu, lib.filetype) == (cpu, MH_DYLIB)
        # zig 0.15's Mach-O linker ignores export lists (cargo-zigbuild drops rustc's): besides the FMI
        # functions, the Rust code's own symbols are exported, mangled (`_R`, `_ZN`) but for MACOS_RUNTIME
        assert {n for n in lib.exports if not n.startswith(("_R", "_ZN"))} == linux | MACOS_RUNTIME
        assert lib.dylibs == MACOS_SYSTEM and not lib.rpaths
        assert lib.min_macos == MIN_MACOS[cpu]
        if cpu == CPU_ARM64:
            assert LC_CODE_SIGNATURE in lib.commands
