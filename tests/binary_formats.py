"""What a shared library exports and needs, read from its bytes: ELF (pyelftools), PE32+ and Mach-O (here).

Only the parts the platform tests read (tests/test_platforms.py): exported function names, imported
libraries, and for Mach-O the architecture, the load commands and the minimum macOS version. Layouts: the
PE format of Microsoft's "PE Format" specification (COFF header, PE32+ optional header, export and import
directories) and Apple's `<mach-o/loader.h>`, `<mach-o/nlist.h>`, `<mach-o/fat.h>`.
"""

from __future__ import annotations

import io
import struct
from dataclasses import dataclass, field

from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile


def elf_exports(data: bytes) -> set[str]:
    """Names of the functions an ELF shared library defines in its dynamic symbol table."""
    elf = ELFFile(io.BytesIO(data))
    table = elf.get_section_by_name(".dynsym")
    return {s.name for s in table.iter_symbols()
            if s["st_shndx"] != "SHN_UNDEF" and s["st_info"]["type"] == "STT_FUNC"
            and s["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK")}


def elf_needed(data: bytes) -> set[str]:
    """DT_NEEDED entries of an ELF shared library."""
    elf = ELFFile(io.BytesIO(data))
    return {tag.needed for section in elf.iter_sections() if isinstance(section, DynamicSection)
            for tag in section.iter_tags() if tag.entry.d_tag == "DT_NEEDED"}


@dataclass
class Pe:
    machine: int
    exports: set[str]
    imports: set[str]
    """Imported DLL names, lower case."""
    os_version: tuple[int, int]
    """MajorOperatingSystemVersion, MinorOperatingSystemVersion of the optional header."""


def pe(data: bytes) -> Pe:
    """The export names, imported DLLs and declared OS version of a PE32+ DLL."""
    head = struct.unpack_from("<I", data, 0x3C)[0]
    assert data[head:head + 4] == b"PE\0\0", "no PE signature"
    machine, n_sections, _, _, _, optional_size, _ = struct.unpack_from("<HHIIIHH", data, head + 4)
    optional = head + 24
    assert struct.unpack_from("<H", data, optional)[0] == 0x20B, "not PE32+"
    os_version = struct.unpack_from("<HH", data, optional + 40)
    directories = [struct.unpack_from("<II", data, optional + 112 + 8 * i) for i in range(2)]
    sections = [struct.unpack_from("<8sIIII", data, optional + optional_size + 40 * i) for i in range(n_sections)]

    def offset(rva: int) -> int:
        for _, size, address, raw_size, raw in sections:
            if address <= rva < address + max(size, raw_size):
                return rva - address + raw
        raise ValueError(f"RVA {rva:#x} in no section")

    def text(rva: int) -> str:
        start = offset(rva)
        return data[start:data.index(b"\0", start)].decode()

    exports: set[str] = set()
    export_rva, export_size = directories[0]
    if export_size:
        n_names, _, names, _ = struct.unpack_from("<4I", data, offset(export_rva) + 24)
        exports = {text(struct.unpack_from("<I", data, offset(names) + 4 * i)[0]) for i in range(n_names)}
    imports: set[str] = set()
    import_rva, import_size = directories[1]
    entry = offset(import_rva) if import_size else None
    while entry is not None:
        name_rva = struct.unpack_from("<5I", data, entry)[3]
        if name_rva == 0:
            break
        imports.add(text(name_rva).lower())
        entry += 20
    return Pe(machine, exports, imports, tuple(os_version))


CPU_ARM64, CPU_X86_64 = 0x0100000C, 0x01000007
LC_SYMTAB, LC_LOAD_DYLIB, LC_ID_DYLIB, LC_CODE_SIGNATURE, LC_BUILD_VERSION = 0x2, 0xC, 0xD, 0x1D, 0x32
LC_VERSION_MIN_MACOSX, LC_RPATH, LC_LOAD_WEAK_DYLIB, LC_REEXPORT_DYLIB = 0x24, 0x8000001C, 0x80000018, 0x8000001F
LC_DYLD_INFO_ONLY, LC_DYLD_EXPORTS_TRIE = 0x80000022, 0x80000033
MH_DYLIB = 6


@dataclass
class MachO:
    cpu: int
    filetype: int
    commands: set[int] = field(default_factory=set)
    """The load command codes present."""
    dylibs: set[str] = field(default_factory=set)
    """Libraries loaded (LC_LOAD_DYLIB, weak and re-exported ones)."""
    rpaths: set[str] = field(default_factory=set)
    min_macos: tuple[int, int, int] | None = None
    """LC_BUILD_VERSION minos (or LC_VERSION_MIN_MACOSX version) as (major, minor, patch)."""
    exports: set[str] = field(default_factory=set)
    """The symbols of the export trie (what the dynamic loader resolves), without the leading underscore of C
    names."""


def fat_slices(data: bytes) -> dict[int, bytes]:
    """The one-architecture slices of a universal Mach-O, by CPU type."""
    magic, count = struct.unpack_from(">II", data, 0)
    assert magic == 0xCAFEBABE, "not a universal Mach-O"
    slices = {}
    for i in range(count):
        cpu, _, start, size, align = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        assert start % (1 << align) == 0, f"slice {i} at {start} is not aligned to 2^{align}"
        slices[cpu] = data[start:start + size]
    return slices


def uleb128(data: bytes, at: int) -> tuple[int, int]:
    value, shift = 0, 0
    while True:
        byte = data[at]
        value |= (byte & 0x7F) << shift
        at, shift = at + 1, shift + 7
        if byte < 0x80:
            return value, at


def export_trie(trie: bytes) -> set[str]:
    """The names of a Mach-O export trie: each node a terminal-info size (ULEB128; non-zero where a name
    ends) and info, a child count, then per child its edge label (C string) and node offset (ULEB128)."""
    names, stack = set(), [(0, "")]
    while stack:
        node, prefix = stack.pop()
        size, at = uleb128(trie, node)
        if size:
            names.add(prefix)
        at += size
        count, at = trie[at], at + 1
        for _ in range(count):
            end = trie.index(b"\0", at)
            label = trie[at:end].decode()
            child, at = uleb128(trie, end + 1)
            stack.append((child, prefix + label))
    return names


def macho(data: bytes) -> MachO:
    """The load commands and exported symbols of a 64-bit one-architecture Mach-O file."""
    magic, cpu, _, filetype, n_commands, _, _, _ = struct.unpack_from("<8I", data, 0)
    assert magic == 0xFEEDFACF, "not a 64-bit little-endian Mach-O"
    info = MachO(cpu, filetype)
    position = 32

    def string(command: int, at: int) -> str:
        start = command + struct.unpack_from("<I", data, at)[0]
        return data[start:data.index(b"\0", start)].decode()

    for _ in range(n_commands):
        code, size = struct.unpack_from("<II", data, position)
        info.commands.add(code)
        if code in (LC_LOAD_DYLIB, LC_LOAD_WEAK_DYLIB, LC_REEXPORT_DYLIB):
            info.dylibs.add(string(position, position + 8))
        elif code == LC_RPATH:
            info.rpaths.add(string(position, position + 8))
        elif code in (LC_BUILD_VERSION, LC_VERSION_MIN_MACOSX):
            version = struct.unpack_from("<I", data, position + (12 if code == LC_BUILD_VERSION else 8))[0]
            info.min_macos = (version >> 16, (version >> 8) & 0xFF, version & 0xFF)
        elif code in (LC_DYLD_INFO_ONLY, LC_DYLD_EXPORTS_TRIE):
            trie, length = struct.unpack_from("<II", data, position + (40 if code == LC_DYLD_INFO_ONLY else 8))
            info.exports = {name.removeprefix("_") for name in export_trie(data[trie:trie + length])}
        position += size
    return info
