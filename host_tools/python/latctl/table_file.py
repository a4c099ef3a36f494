"""An independent Python reader of the gain-table format (firmware/core/lat_table.h, v2).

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
from .vehicle import interpolate_weights

MAGIC = b"LQRK"
VERSION = 2
HEADER_BYTES = 404
MAX_SEGMENTS = 8
MAX_WEIGHTS = 8
MAX_DELAY_STATES = 16
CERT_FIELDS = ("spectral_radius", "delay_margin_s", "stiffness_factor_low",
               "stiffness_factor_high")
METHOD_NAMES = {0: "care", 1: "dare", 2: "dare-actuator"}

# offset 0: magic, version, header_bytes, total_bytes, n_rows, method, n_segments, n_gains,
# n_delay; 14 float32 (a b cf cr m iz, ts, v_min, v_max, delay, lag, act_phi, act_g0, act_g1);
# act_m, n_weights (uint32); weight_speeds[8], q[8][4], r[8] (float32) — 276 bytes in all
_FIXED = struct.Struct("<4sHHIIBBBB14fII8f32f8f")
_SEGMENT = struct.Struct("<ffII")
assert _FIXED.size + MAX_SEGMENTS * _SEGMENT.size == HEADER_BYTES


class TableFormatError(ValueError):
    """The bytes are not a valid v2 gain table; the message says which check failed."""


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
    method: str
    ts: float
    v_min: float
    v_max: float
    actuator_delay: float
    actuator_lag: float
    act_phi: float
    act_g0: float
    act_g1: float
    act_m: int
    n_delay: int
    weight_speeds: tuple[float, ...]
    q_rows: tuple[tuple[float, float, float, float], ...]
    r_rows: tuple[float, ...]
    segments: tuple[Segment, ...]
    rows: np.ndarray         # (n_rows, n_gains) float64 copies of the stored float32 gains
    certificate: np.ndarray  # (n_rows, 4): CERT_FIELDS per row
    total_bytes: int

    @property
    def n_gains(self) -> int:
        return self.rows.shape[1]

    def grid(self) -> np.ndarray:
        """(n_rows,) grid speed of every row, in row order."""
        return np.concatenate([s.speeds() for s in self.segments])

    def weights_at(self, v: float) -> tuple[np.ndarray, float]:
        """(q, r) of the stored schedule at v (linear, clamped): the file's weights. For a
        dare-actuator table the generator solved with these moved along its robust-design path
        where the file's corners asked for it (gen's robust_knot lines; λ = 0, these exactly,
        wherever it reports "file weights kept")."""
        return interpolate_weights(self.weight_speeds, self.q_rows, self.r_rows, v)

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
    """Validate and decode a table image (size, magic, version, CRC, layout, gain count)."""
    if len(data) < HEADER_BYTES + 4:
        raise TableFormatError(f"size: {len(data)} bytes is shorter than a header")
    fields = _FIXED.unpack_from(data, 0)
    magic, version, header_bytes, total, n_rows, method, n_seg, n_gains, n_delay = fields[:9]
    (a, b, cf, cr, m, iz, ts, v_min, v_max, delay, lag, phi, g0, g1) = (float(f) for f in fields[9:23])
    act_m, n_weights = fields[23:25]
    w_speeds = fields[25:33]
    q_flat = fields[33:65]
    r_all = fields[65:73]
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
    if header_bytes != HEADER_BYTES or total != HEADER_BYTES + (4 * n_gains + 16) * n_rows + 4:
        raise TableFormatError("layout: header_bytes/total_bytes/n_rows/n_gains disagree")
    if method not in METHOD_NAMES or not 1 <= n_seg <= MAX_SEGMENTS:
        raise TableFormatError(f"layout: method {method}, n_seg {n_seg}")
    aware = METHOD_NAMES[method] == "dare-actuator"
    if (aware and not (1 <= n_delay <= MAX_DELAY_STATES and n_gains == 5 + n_delay)) or \
            (not aware and (n_gains, n_delay) != (4, 0)):
        raise TableFormatError(f"layout: {METHOD_NAMES[method]} with n_gains {n_gains}, "
                               f"n_delay {n_delay}")
    if not 1 <= n_weights <= MAX_WEIGHTS:
        raise TableFormatError(f"layout: n_weights {n_weights}")
    if abs(phi + g0 + g1 - 1.0) > 1e-5:
        raise TableFormatError(f"layout: actuator DC gain {phi + g0 + g1}")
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
    rows = np.frombuffer(data, dtype="<f4", count=n_gains * n_rows, offset=HEADER_BYTES)
    cert = np.frombuffer(data, dtype="<f4", count=4 * n_rows,
                         offset=HEADER_BYTES + 4 * n_gains * n_rows)
    q = np.asarray(q_flat, dtype=float).reshape(MAX_WEIGHTS, 4)
    return Table(
        chassis=Chassis(a, b, cf, cr, m, iz), method=METHOD_NAMES[method], ts=ts,
        v_min=v_min, v_max=v_max, actuator_delay=delay, actuator_lag=lag,
        act_phi=phi, act_g0=g0, act_g1=g1, act_m=int(act_m), n_delay=int(n_delay),
        weight_speeds=tuple(float(x) for x in w_speeds[:n_weights]),
        q_rows=tuple(tuple(float(x) for x in row) for row in q[:n_weights]),  # type: ignore[misc]
        r_rows=tuple(float(x) for x in r_all[:n_weights]),
        segments=tuple(segments),
        rows=rows.reshape(n_rows, n_gains).astype(float),
        certificate=cert.reshape(n_rows, 4).astype(float), total_bytes=total,
    )


def load(path: str | Path) -> Table:
    return parse(Path(path).read_bytes())
