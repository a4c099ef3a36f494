"""Standard drivable paths as arc-length-sampled (x, y, θ, κ) arrays, and the trajectory CSV.

Every path is smooth enough to drive: heading and curvature are continuous (lane changes use a
transition whose lateral offset has zero curvature at both ends, the S-curve a sine curvature
profile), and θ, κ are exact at the samples, not finite differences. A path is sampled every
`ds` metres of arc length; its peak lateral acceleration at speed v is v²·max|κ|.

CSV (map frame, metres and radians): header `x,y,theta,kappa`, one point per line.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CSV_HEADER = ("x", "y", "theta", "kappa")

# ISO 3888-1 severe double lane change: lengths of the sections along the track (m) and the
# lateral offset of the passing lane (the 3.5 m used by the standard's course layout)
ISO_3888_1_SECTIONS = {"entry": 15.0, "change": 30.0, "passing": 25.0, "back": 25.0,
                       "exit": 30.0}
ISO_3888_1_OFFSET_M = 3.5


@dataclass(frozen=True)
class Path2D:
    """Points along a path: x, y (m), theta (rad, CCW from +x), kappa (1/m, + = left)."""

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    kappa: np.ndarray

    def __len__(self) -> int:
        return len(self.x)

    def as_array(self) -> np.ndarray:
        """(N, 4) float64: columns x, y, theta, kappa."""
        return np.column_stack([self.x, self.y, self.theta, self.kappa])

    def peak_lateral_accel(self, speed_m_s: float) -> float:
        """v²·max|κ| (m/s²): the lateral acceleration needed to follow the path at that speed."""
        return float(speed_m_s) ** 2 * float(np.max(np.abs(self.kappa)))

    def moved(self, x0: float = 0.0, y0: float = 0.0, heading: float = 0.0) -> "Path2D":
        """The same path rotated by `heading` about its local origin, then shifted to (x0, y0)."""
        c, s = math.cos(heading), math.sin(heading)
        theta = np.angle(np.exp(1j * (self.theta + heading)))
        return Path2D(x0 + c * self.x - s * self.y, y0 + s * self.x + c * self.y, theta,
                      self.kappa.copy())


def _check_ds(ds: float, length: float) -> None:
    if not (ds > 0 and length > 0 and length / ds >= 1):
        raise ValueError(f"need ds > 0 and length ≥ ds (ds={ds}, length={length})")


def straight(length: float = 200.0, ds: float = 0.5) -> Path2D:
    """A straight line along +x from the origin."""
    _check_ds(ds, length)
    s = np.arange(0.0, length + 0.5 * ds, ds)
    z = np.zeros_like(s)
    return Path2D(s, z, z.copy(), z.copy())


def circle(radius: float = 50.0, ds: float = 0.5, turns: float = 1.0,
           left: bool = True) -> Path2D:
    """A circle of `radius` starting at the origin heading +x, turning left (or right)."""
    if not radius > 0:
        raise ValueError(f"radius must be > 0, got {radius}")
    length = 2 * math.pi * radius * turns
    _check_ds(ds, length)
    s = np.arange(0.0, length + 0.5 * ds, ds)
    sign = 1.0 if left else -1.0
    ang = s / radius
    return Path2D(radius * np.sin(ang), sign * radius * (1 - np.cos(ang)),
                  np.angle(np.exp(1j * sign * ang)), np.full_like(s, sign / radius))


def _offset_profile(u: np.ndarray, h: float, length: float):
    """Lateral offset of a transition of `length` reaching `h`, as y(u), y'(u), y''(u) for
    u in [0, length]: y = h·(u/L − sin(2πu/L)/(2π)). y' and y'' vanish at both ends, so a
    path made of straights and such transitions has continuous heading and curvature."""
    w = 2 * math.pi / length
    y = h * (u / length - np.sin(w * u) / (2 * math.pi))
    dy = h / length * (1 - np.cos(w * u))
    ddy = h * w / length * np.sin(w * u)
    return y, dy, ddy


def _piecewise_offset(pieces: list[tuple[float, float]], xs: np.ndarray):
    """y, y', y'' at xs of a path made of pieces (length along x, offset change over it;
    0 = straight), each changing piece a transition of _offset_profile."""
    y, dy, ddy = np.zeros_like(xs), np.zeros_like(xs), np.zeros_like(xs)
    x_start, y_start = 0.0, 0.0
    for length, dh in pieces:
        sel = (xs >= x_start) & (xs <= x_start + length)
        y[sel] = y_start
        if dh != 0.0:
            py, dy[sel], ddy[sel] = _offset_profile(xs[sel] - x_start, dh, length)
            y[sel] += py
        else:
            dy[sel], ddy[sel] = 0.0, 0.0
        x_start += length
        y_start += dh
    return y, dy, ddy


def _lateral_path(pieces: list[tuple[float, float]], ds: float) -> Path2D:
    """A path y = f(x) from pieces (see _piecewise_offset), resampled uniformly in arc
    length: s(x) by the trapezoid rule on a grid 64× finer than ds, inverted by interpolation,
    and the profile evaluated exactly at the resampled x."""
    total_x = sum(p[0] for p in pieces)
    xs = np.linspace(0.0, total_x, int(math.ceil(total_x / ds)) * 64 + 1)
    _, dy, _ = _piecewise_offset(pieces, xs)
    speed = np.sqrt(1 + dy * dy)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(xs))])
    x_out = np.interp(np.arange(0.0, s[-1] + 1e-9, ds), s, xs)
    y_out, dy_out, ddy_out = _piecewise_offset(pieces, x_out)
    return Path2D(x_out, y_out, np.arctan(dy_out), ddy_out / (1 + dy_out * dy_out) ** 1.5)


def iso_double_lane_change(ds: float = 0.5, offset: float = ISO_3888_1_OFFSET_M,
                           sections: dict[str, float] | None = None) -> Path2D:
    """ISO 3888-1 double lane change: entry straight, change to the lane `offset` to the left,
    passing lane, change back, exit straight (section lengths: ISO_3888_1_SECTIONS)."""
    sec = dict(ISO_3888_1_SECTIONS, **(sections or {}))
    return _lateral_path([(sec["entry"], 0.0), (sec["change"], offset),
                          (sec["passing"], 0.0), (sec["back"], -offset),
                          (sec["exit"], 0.0)], ds)


def transition_length_for(offset: float, speed: float, peak_accel: float) -> float:
    """Length of one lane-change transition whose peak v²·|κ| equals `peak_accel` at `speed`.
    Small-slope start L = sqrt(2π·h·v²/a), then bisection on the exact curvature."""
    if not (offset > 0 and speed > 0 and peak_accel > 0):
        raise ValueError("offset, speed and peak_accel must be > 0")

    def peak(length: float) -> float:
        u = np.linspace(0.0, length, 4001)
        _, dy, ddy = _offset_profile(u, offset, length)
        return speed ** 2 * float(np.max(np.abs(ddy) / (1 + dy * dy) ** 1.5))

    lo = hi = math.sqrt(2 * math.pi * offset * speed ** 2 / peak_accel)
    while peak(lo) < peak_accel:
        lo *= 0.8
    while peak(hi) > peak_accel:
        hi *= 1.25
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if peak(mid) > peak_accel else (lo, mid)
    return 0.5 * (lo + hi)


def highway_double_lane_change(speed: float = 30.0, peak_accel: float = 2.0,
                               offset: float = 3.5, lane_length: float = 100.0,
                               straight_length: float = 50.0, ds: float = 0.5) -> Path2D:
    """Double lane change for highway speeds: transitions sized so the path's peak lateral
    acceleration at `speed` is `peak_accel`; `lane_length` metres in the passing lane."""
    length = transition_length_for(offset, speed, peak_accel)
    return _lateral_path([(straight_length, 0.0), (length, offset), (lane_length, 0.0),
                          (length, -offset), (straight_length, 0.0)], ds)


def s_curve(radius: float = 40.0, arc_length: float = 60.0, straight_length: float = 20.0,
            ds: float = 0.5) -> Path2D:
    """Left bend then right bend of equal size, curvature κ(s) = κmax·sin(2πs/(2·arc_length))
    (continuous, peak 1/radius), between two straights; the exit heading equals the entry's."""
    if not (radius > 0 and arc_length > 0 and straight_length >= 0):
        raise ValueError("radius, arc_length must be > 0 and straight_length ≥ 0")
    total = 2 * straight_length + 2 * arc_length
    _check_ds(ds, total)
    s = np.arange(0.0, total + 0.5 * ds, ds)
    kappa = np.where((s > straight_length) & (s < straight_length + 2 * arc_length),
                     np.sin(math.pi * (s - straight_length) / arc_length) / radius, 0.0)
    # θ(s) = ∫κ exactly; x, y by integrating (cos θ, sin θ) on a fine grid (Simpson-accurate)
    fine = np.linspace(0.0, s[-1], (len(s) - 1) * 32 + 1)

    def theta_of(t: np.ndarray) -> np.ndarray:
        u = np.clip(t - straight_length, 0.0, 2 * arc_length)
        return arc_length / (math.pi * radius) * (1 - np.cos(math.pi * u / arc_length))

    th = theta_of(fine)
    step = np.diff(fine)
    mid = theta_of(0.5 * (fine[1:] + fine[:-1]))
    dx = step / 6 * (np.cos(th[:-1]) + 4 * np.cos(mid) + np.cos(th[1:]))
    dy = step / 6 * (np.sin(th[:-1]) + 4 * np.sin(mid) + np.sin(th[1:]))
    xs = np.concatenate([[0.0], np.cumsum(dx)])[::32]
    ys = np.concatenate([[0.0], np.cumsum(dy)])[::32]
    return Path2D(xs, ys, theta_of(s), kappa)


KINDS = ("straight", "circle", "iso-dlc", "highway-dlc", "s-curve")


def write_csv(path: str | Path, p: Path2D) -> None:
    """Write x,y,theta,kappa with 12 significant digits (sub-micrometre at ±1e6 m)."""
    with open(path, "w", newline="") as f:
        f.write(",".join(CSV_HEADER) + "\n")
        for row in p.as_array():
            f.write(",".join(f"{v:.12g}" for v in row) + "\n")


def read_csv(path: str | Path) -> Path2D:
    """Read a trajectory CSV; the header must be exactly x,y,theta,kappa."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or tuple(c.strip() for c in rows[0]) != CSV_HEADER:
        raise ValueError(f"{path}: header must be {','.join(CSV_HEADER)}")
    data = np.array([[float(c) for c in r] for r in rows[1:] if r], dtype=float)
    if data.ndim != 2 or data.shape[1] != 4 or len(data) < 2:
        raise ValueError(f"{path}: need at least 2 rows of 4 numbers")
    return Path2D(data[:, 0], data[:, 1], data[:, 2], data[:, 3])
