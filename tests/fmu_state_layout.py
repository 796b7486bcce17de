"""Where the fields of a serialized FMU state of the project's FMUs sit, and byte edits of one that
keep its checksum consistent (for tests/test_fmu_state.py and tests/test_fuzz.py).

The layer's part is laid out as the module doc of fmu/fmi_layer/src/core/snapshot.rs describes; the model part is
GannController's `serialize` (fmu/gann_controller/src/lib.rs) or the plant state. The last 8 bytes
are the FNV-1a 64 checksum of everything before them.
"""

from __future__ import annotations

import struct

import numpy as np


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
        assert struct.unpack_from("<II", data, m) == (8, 1)  # format version 8
        at = m + 8
        o["model_start"], at = at, at + 8
        o["steps"], at = at, at + 8
        o["funnel_flag"], at = at, at + 4
        at += 8 + 8 * u64(data, at)  # squared weight norms
        o["funnel_lag"], at = at, at + 8
        o["pose_offset"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["force_loop"], at = at + 8, at + 8 + 8 * u64(data, at)  # integrator v, per-arm offset delta_0, filtered error, gate, reference offset, engaged
        o["joint_angles"], at = at + 8, at + 8 + 8 * u64(data, at)  # estimates and velocities (encoder.quantize)
        o["weights_left"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["weights_right"], at = at + 8, at + 8 + 8 * u64(data, at)
        # then the left arm's decay D, its pending updates (coefficients, factors), the slice folded
        # next and the updates' slice masks; then the same for the right arm
        o["scale_left"], at = at, at + 8
        o["coef_left"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["factors_left"], at = at + 8, at + 8 + 8 * u64(data, at)
        o["cursor_left"], at = at, at + 4
        o["masks_left"], at = at + 8, at + 8 + 8 * u64(data, at)
    else:
        o["plant_state"] = m + 8
    return o


def pending_coefficients(data: bytes) -> int:
    """How many coefficients of deferred weight updates of the left arm a controller state holds
    (3 per update not yet folded into the weights)."""
    return u64(data, offsets(data, "controller")["scale_left"] + 8)


def left_weights(data: bytes) -> np.ndarray:
    """The exact left weights of a controller state of the default grid (3 centres, 9 slices),
    (nodes, 3): `D·(W0 + Σ_k Σ_(s in U_k) S_k|_s c_kᵀ)` (docs/performance.md "Deferred weight
    updates"); the slice of a node is the centres of its group's first two inner dimensions."""
    o = offsets(data, "controller")
    n = u64(data, o["weights_left"] - 8)
    w = np.frombuffer(data, "<f8", n, o["weights_left"]).reshape(-1, 3).copy()
    scale = struct.unpack_from("<d", data, o["scale_left"])[0]
    k = u64(data, o["coef_left"] - 8) // 3
    coef = np.frombuffer(data, "<f8", 3 * k, o["coef_left"]).reshape(k, 3)
    factors = np.frombuffer(data, "<f8", 60 * k, o["factors_left"]).reshape(k, 15, 4)[:, :, :3]
    masks = np.frombuffer(data, "<f8", k, o["masks_left"]).astype(np.int64)
    groups = [(0, 6), (6, 9)]  # first dimension, dimensions
    for e in range(k):
        parts = []
        for first, dims in groups:
            s = np.ones(1)
            for d in range(first, first + dims):
                s = np.kron(s, factors[e, d])
            digits = np.unravel_index(np.arange(3**dims), (3,) * dims)
            inner = dims - 5
            slice_of = 3 * digits[inner] + digits[inner + 1]
            parts.append(s * ((masks[e] >> slice_of) & 1))
        w += np.outer(np.concatenate(parts), coef[e])
    return scale * w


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
