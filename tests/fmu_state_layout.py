"""Where the fields of a serialized FMU state of the project's FMUs sit, and byte edits of one that
keep its checksum consistent (for tests/test_fmu_state.py and tests/test_fuzz.py).

The layer's part is laid out as the crate doc of fmu/fmi2/src/lib.rs describes; the model part is
GannController's `serialize` (fmu/gann_controller/src/lib.rs) or the plant state. The last 8 bytes
are the FNV-1a 64 checksum of everything before them.
"""

from __future__ import annotations

import struct


def fnv1a64(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def u64(data: bytes, at: int) -> int:
    return struct.unpack_from("<Q", data, at)[0]


def offsets(data: bytes, kind: str) -> dict[str, int]:
    """Byte offsets of the fields of a serialized state of `kind` ("plant" or "controller"), and of
    the model part's fields. An array field's offset is that of its first element (its u64 length
    prefix sits 8 bytes before)."""
    o = {"version": 6, "length": 10}
    at = 18
    at += 8 + u64(data, at)  # GUID
    o["machine_state"], at = at, at + 4
    o["start"], at = at, at + 8
    o["stop_flag"], at = at, at + 4 + 8
    o["time"], at = at, at + 8
    o["values"], at = at + 8, at + 8 + 8 * u64(data, at)
    o["model"], at = at + 8, at + 8 + u64(data, at)
    o["checksum"] = at
    m = o["model"]
    if kind == "controller":  # initialized: version, controller flag, start time, ... (parameters: in the values)
        assert struct.unpack_from("<II", data, m) == (2, 1)
        at = m + 8
        o["model_start"], at = at, at + 8
        o["steps"], at = at, at + 8
        o["funnel_flag"], at = at, at + 4
        at += 8 + 8 * u64(data, at)  # squared weight norms
        o["funnel_lag"], at = at, at + 8
        o["pose_offset"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["force_loop"], at = at + 8, at + 8 + 8 * u64(data, at)  # integrator v, per-arm offset delta_0
        o["weights_left"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["weights_right"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["scale_left"] = at  # then the left arm's pending updates, the right arm's scale and updates
    else:
        o["plant_state"] = m + 8
    return o


def pending_coefficients(data: bytes) -> int:
    """How many coefficients of deferred weight updates of the left arm a controller state holds
    (3 per update not yet folded into the weights)."""
    return u64(data, offsets(data, "controller")["scale_left"] + 8)


def left_folded(data: bytes) -> bool:
    """A controller state whose left arm has no pending updates and no scalar decay: its stored
    left weights are the weights."""
    scale, n_coefficients = struct.unpack_from("<dQ", data, offsets(data, "controller")["scale_left"])
    return scale == 1.0 and n_coefficients == 0


def with_checksum(data: bytes | bytearray) -> bytes:
    """`data` with its checksum recomputed."""
    out = bytearray(data)
    struct.pack_into("<Q", out, len(out) - 8, fnv1a64(bytes(out[:-8])))
    return bytes(out)


def patch(data: bytes, at: int, fmt: str, value, fix_checksum: bool = True) -> bytes:
    out = bytearray(data)
    struct.pack_into(fmt, out, at, value)
    return with_checksum(out) if fix_checksum else bytes(out)


def flip(data: bytes, at: int) -> bytes:
    out = bytearray(data)
    out[at] ^= 0x10
    return bytes(out)
