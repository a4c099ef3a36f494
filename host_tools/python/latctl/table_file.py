"""An independent Python reader of the gain-table format (firmware/core/lat_table.h, v1).

It shares no code with the C reader: the layout is read with `struct` from the header's offset
table, the CRC is zlib.crc32, and `gain_at` interpolates in float64 over the stored float32
gains. Tests use it to check the generator's header and the C core's lookup.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .lqr import Chassis

MAGIC = b"LQRK"
VERSION = 1
HEADER_BYTES = 204
MAX_SEGMENTS = 8
METHOD_NAMES = {0: "care", 1: "dare"}

# offset 0: magic, version, header_bytes, total_bytes, n_rows, method, n_segments, reserved,
# then 14 float32 (a b cf cr m iz, q[4], r, ts, v_min, v_max) — 76 bytes in all
_FIXED = struct.Struct("<4sHHIIBBH14f")
_SEGMENT = struct.Struct("<ffII")
assert _FIXED.size + MAX_SEGMENTS * _SEGMENT.size == HEADER_BYTES


class TableFormatError(ValueError):
    """The bytes are not a valid v1 gain table; the message says which check failed."""


@dataclass(frozen=True)
class Segment:
    v0: float
    dv: float
    n_points: int
    first_row: int

    def speeds(self) -> np.ndarray:
        """Grid speeds as the C computes them: float32 v0 + dv·j (in float64 here)."""
        return self.v0 + self.dv * np.arange(self.n_points, dtype=float)


@dataclass(frozen=True)
class Table:
    chassis: Chassis
    q: tuple[float, ...]
    r: float
    method: str
    ts: float
    v_min: float
    v_max: float
    segments: tuple[Segment, ...]
    rows: np.ndarray  # (n_rows, 4) float64 copies of the stored float32 gains
    total_bytes: int

    def grid(self) -> np.ndarray:
        """(n_rows,) grid speed of every row, in row order."""
        return np.concatenate([s.speeds() for s in self.segments])

    def gain_at(self, vx: float) -> np.ndarray:
        """K at vx, float64: clamp to [v_min, v_max], pick the last segment starting at or
        below v, interpolate linearly between the two grid rows around v."""
        v = min(max(float(vx), self.v_min), self.v_max)
        seg = self.segments[0]
        for s in self.segments[1:]:
            if v >= s.v0:
                seg = s
        u = max((v - seg.v0) / seg.dv, 0.0)
        cell = min(int(np.floor(u)), seg.n_points - 2)
        frac = min(u - cell, 1.0)
        lo = self.rows[seg.first_row + cell]
        hi = self.rows[seg.first_row + cell + 1]
        return lo + frac * (hi - lo)


def parse(data: bytes) -> Table:
    """Validate and decode a table image (size, magic, version, CRC, segment layout)."""
    if len(data) < HEADER_BYTES + 4:
        raise TableFormatError(f"size: {len(data)} bytes is shorter than a header")
    (magic, version, header_bytes, total, n_rows, method, n_seg, reserved,
     *floats) = _FIXED.unpack_from(data, 0)
    if magic != MAGIC:
        raise TableFormatError(f"magic: {magic!r}")
    if version != VERSION:
        raise TableFormatError(f"version: {version}")
    if total != len(data):
        raise TableFormatError(f"size: total_bytes {total} but {len(data)} bytes given")
    crc_stored = struct.unpack_from("<I", data, len(data) - 4)[0]
    crc = zlib.crc32(data[:-4]) & 0xFFFFFFFF
    if crc != crc_stored:
        raise TableFormatError(f"crc: stored {crc_stored:#010x}, computed {crc:#010x}")
    if header_bytes != HEADER_BYTES or total != HEADER_BYTES + 16 * n_rows + 4:
        raise TableFormatError("layout: header_bytes/total_bytes/n_rows disagree")
    if method not in METHOD_NAMES or reserved != 0 or not 1 <= n_seg <= MAX_SEGMENTS:
        raise TableFormatError(f"layout: method {method}, reserved {reserved}, n_seg {n_seg}")
    a, b, cf, cr, m, iz, q0, q1, q2, q3, r, ts, v_min, v_max = (float(f) for f in floats)
    segments = []
    next_row = 0
    for i in range(MAX_SEGMENTS):
        raw = data[_FIXED.size + i * _SEGMENT.size:_FIXED.size + (i + 1) * _SEGMENT.size]
        if i >= n_seg:
            if raw != bytes(_SEGMENT.size):
                raise TableFormatError(f"layout: unused segment {i} is not zero")
            continue
        s = Segment(*_SEGMENT.unpack(raw))
        if not (s.dv > 0 and s.n_points >= 2 and s.first_row == next_row):
            raise TableFormatError(f"layout: segment {i} {s}")
        next_row += s.n_points
        segments.append(s)
    if next_row != n_rows:
        raise TableFormatError(f"layout: segments cover {next_row} rows of {n_rows}")
    rows = np.frombuffer(data, dtype="<f4", count=4 * n_rows, offset=HEADER_BYTES)
    return Table(
        chassis=Chassis(a, b, cf, cr, m, iz),
        q=(q0, q1, q2, q3), r=r, method=METHOD_NAMES[method], ts=ts,
        v_min=v_min, v_max=v_max, segments=tuple(segments),
        rows=rows.reshape(n_rows, 4).astype(float), total_bytes=total,
    )


def load(path: str | Path) -> Table:
    return parse(Path(path).read_bytes())
