"""Dare-actuator gain tables made by the tests themselves, for the core tests that must not lean
on the generator they would then only repeat (tests/python/test_core_vs_reference.py,
test_fixed_vs_float.py).

The gains are solved here with scipy from the design spec's model: the 4-state error model
driven by the road-wheel angle δ, δ̇ = (w − δ)/τ, w(t) = u(t − D), discretised exactly (ZOH with
the fractional delay D = m·ts + θ), augmented with the command history and the command increment
as the input, cost Σ eᵀQe·ts + r·(Δu/ts)²·ts. The table image is written in format v2
(firmware/core/lat_table.h) with its actuator fields, a plausible certificate and the CRC.
"""

from __future__ import annotations

import math
import re
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg

HEADER_BYTES = 404


@dataclass(frozen=True)
class Vehicle:
    a: float
    b: float
    cf: float
    cr: float
    m: float
    iz: float
    delay: float
    lag: float


def error_model(v: Vehicle, vx: float) -> tuple[np.ndarray, np.ndarray]:
    c_sum, c_mom = v.cf + v.cr, v.a * v.cf - v.b * v.cr
    c_in = v.a * v.a * v.cf + v.b * v.b * v.cr
    A = np.array([[0, 1, 0, 0],
                  [0, c_sum / (v.m * vx), -c_sum / v.m, c_mom / (v.m * vx)],
                  [0, 0, 0, 1],
                  [0, c_mom / (v.iz * vx), -c_mom / v.iz, c_in / (v.iz * vx)]])
    B = np.array([0, -v.cf / v.m, 0, -v.a * v.cf / v.iz])
    return A, B


def split_delay(delay: float, ts: float) -> tuple[int, float]:
    m = int(math.floor(delay / ts + 1e-9))
    theta = max(delay - m * ts, 0.0)
    return (m, 0.0) if theta < 1e-9 * ts else (m, theta)


def n_delay_states(delay: float, ts: float) -> int:
    m, theta = split_delay(delay, ts)
    return max(m + (1 if theta > 0 else 0), 1)


def design(v: Vehicle, vx: float, ts: float, q, r: float) -> np.ndarray:
    """K (5 + n_delay) of the augmented DARE at speed vx."""
    A, B = error_model(v, vx)
    Ac = np.zeros((5, 5))
    Ac[:4, :4], Ac[:4, 4], Ac[4, 4] = A, B, -1.0 / v.lag
    Bc = np.zeros(5)
    Bc[4] = 1.0 / v.lag

    def integral(t: float) -> tuple[np.ndarray, np.ndarray]:  # e^{Ac t}, ∫0^t e^{Ac s}ds·Bc
        M = np.zeros((6, 6))
        M[:5, :5], M[:5, 5] = Ac, Bc
        E = scipy.linalg.expm(M * t)
        return E[:5, :5], E[:5, 5]

    m, theta = split_delay(v.delay, ts)
    Phi_a, G0 = integral(ts - theta)
    if theta > 0:
        Phi_b, Gt = integral(theta)
        Phi, G1 = Phi_a @ Phi_b, Phi_a @ Gt
    else:
        Phi, G1 = Phi_a, np.zeros(5)
    nd = n_delay_states(v.delay, ts)
    n = 5 + nd
    F, G = np.zeros((n, n)), np.zeros(n)
    F[:5, :5] = Phi
    for j, g in ((m, G0), (m + 1, G1)):  # u[k−j]: j = 0 is c0 + Δu, j ≥ 1 the chain's c_{j−1}
        if not np.any(g):
            continue
        if j == 0:
            F[:5, 5] += g
            G[:5] += g
        else:
            F[:5, 5 + j - 1] += g
    F[5, 5], G[5] = 1.0, 1.0
    for i in range(1, nd):
        F[5 + i, 5 + i - 1] = 1.0
    Q = np.zeros((n, n))
    Q[:4, :4] = np.diag(q) * ts
    R = np.array([[r / ts]])
    P = scipy.linalg.solve_discrete_are(F, G[:, None], Q, R)
    return np.linalg.solve(R + G[None, :] @ P @ G[:, None], G[None, :] @ P @ F).ravel()


@dataclass
class Table:
    """The written table: its grid and float32 rows, and K(v) interpolated as the core does
    (in float64 over the float32 rows)."""

    v0: float
    dv: float
    rows: np.ndarray  # (n_rows, n_gains) float32 values

    def gain_at(self, vx: float) -> np.ndarray:
        v_max = self.v0 + self.dv * (len(self.rows) - 1)
        v = min(max(vx, self.v0), v_max) if math.isfinite(vx) else self.v0
        u = (v - self.v0) / self.dv
        cell = min(int(u), len(self.rows) - 2)
        f = u - cell
        return self.rows[cell] + f * (self.rows[cell + 1] - self.rows[cell])


def write(path: Path, v: Vehicle, ts: float, q, r: float, v0: float = 1.0, dv: float = 1.0,
          n_points: int = 50) -> Table:
    """Solve and write a one-segment dare-actuator table (grid v0 + j·dv) to `path`."""
    f32 = lambda x: float(np.float32(x))  # noqa: E731
    nd = n_delay_states(v.delay, ts)
    n_gains = 5 + nd
    rows = np.array([design(v, v0 + j * dv, ts, q, r) for j in range(n_points)],
                    dtype=np.float32).astype(float)
    m, theta = split_delay(v.delay, ts)
    e_new = math.exp(-(ts - theta) / v.lag)
    act = (math.exp(-ts / v.lag), 1.0 - e_new, e_new * (1.0 - math.exp(-theta / v.lag)))
    head = bytearray(HEADER_BYTES)
    total = HEADER_BYTES + n_points * (4 * n_gains + 16) + 4
    struct.pack_into("<4sHHII4B", head, 0, b"LQRK", 2, HEADER_BYTES, total, n_points, 2, 1,
                     n_gains, nd)
    struct.pack_into("<14fII", head, 20, v.a, v.b, v.cf, v.cr, v.m, v.iz, ts, v0,
                     v0 + dv * (n_points - 1), v.delay, v.lag, *act, m, 1)
    struct.pack_into("<4f", head, 116, *q)
    struct.pack_into("<f", head, 244, r)
    struct.pack_into("<ffII", head, 276, v0, dv, n_points, 0)
    body = rows.astype("<f4").tobytes() + np.tile(
        np.array([0.9, 0.05, 0.7, 1.4], dtype="<f4"), n_points).tobytes()
    blob = bytes(head) + body
    path.write_bytes(blob + struct.pack("<I", zlib.crc32(blob)))
    return Table(f32(v0), f32(dv), rows)


def vehicle_toml(template: Path, out: Path, v: Vehicle, ts: float, **controller) -> Path:
    """`template` (a vehicle file) with the chassis, the actuator, ts and any controller keys
    replaced; method dare-actuator and a single weight row (the table's)."""
    text = template.read_text()
    values = dict(a=v.a, b=v.b, cf=v.cf, cr=v.cr, m=v.m, iz=v.iz, actuator_delay=v.delay,
                  actuator_lag=v.lag, ts=ts, method="dare-actuator", **controller)
    for key, val in values.items():
        literal = f'"{val}"' if isinstance(val, str) else repr(val)
        text, n = re.subn(rf"(?m)^{key}\s*=\s*[^#\n]*", f"{key} = {literal} ", text)
        assert n == 1, key
    out.write_text(text)
    return out


@dataclass(frozen=True)
class ControllerView:
    """What latctl.reference.cycle reads of a vehicle file, from the values the test wrote into
    it (float32 as the C parses them)."""

    chassis: object
    method: str
    ts: float
    preview_time: float
    theta_ref: str
    engage_speed: float
    max_steer: float
    max_steer_rate: float
    actuator_delay: float
    actuator_lag: float
    max_feedback_lat_error: float


def controller_view(v: Vehicle, ts: float, *, preview_time: float, theta_ref: str,
                    engage_speed: float, max_steer: float, max_steer_rate: float,
                    max_feedback_lat_error: float) -> ControllerView:
    from latctl.lqr import Chassis

    f = lambda x: float(np.float32(x))  # noqa: E731
    return ControllerView(Chassis(f(v.a), f(v.b), f(v.cf), f(v.cr), f(v.m), f(v.iz)),
                          "dare-actuator", f(ts), f(preview_time), theta_ref, f(engage_speed),
                          f(max_steer), f(max_steer_rate), f(v.delay), f(v.lag),
                          f(max_feedback_lat_error))
