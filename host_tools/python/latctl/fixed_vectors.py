"""Test inputs shared by the fixed-point core's checks: tests/python/test_fixed_vs_float.py (host,
float vs fixed vs the float64 reference) and tests/arm/make_vectors.py (the vectors the Cortex-M
images run under qemu). States come as the core receives them (latctl.reference.State: mm pose,
float32 angles and speeds); the paths are placed far from the map origin so that the mm → local
frame step matters.
"""

from __future__ import annotations

import math

import numpy as np

from . import paths
from . import reference as ref

ORIGIN_M = (1_234_567.891, -987_654.321)  # map position of a path's start
HEADING_RAD = 0.7  # the paths are rotated by this


def far_away(p: paths.Path2D) -> np.ndarray:
    """(N, 4) map-frame points of `p` moved to ORIGIN_M and rotated by HEADING_RAD."""
    return p.moved(ORIGIN_M[0], ORIGIN_M[1], heading=HEADING_RAD).as_array()


def drive_states(pts: np.ndarray, rng: np.random.Generator, n: int, dt: float) -> list[ref.State]:
    """n consecutive samples moving along the path at one random speed (1 … 40 m/s), with noisy
    lateral offset (σ 0.4 m), heading (σ 0.05 rad), speeds and yaw rate (κ·v + σ 0.05)."""
    speed = rng.uniform(1.0, 40.0)
    s_of = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1])))])
    s = rng.uniform(0.0, 0.2 * s_of[-1])
    out = []
    for _ in range(n):
        s = min(s + speed * dt, s_of[-1])
        x, y, th, kap = pts[min(int(np.searchsorted(s_of, s)), len(pts) - 1)]
        off = rng.normal(0.0, 0.4)
        out.append(ref.quantise_state(x - math.sin(th) * off, y + math.cos(th) * off,
                                      th + rng.normal(0.0, 0.05), speed + rng.normal(0.0, 0.2),
                                      rng.normal(0.0, 0.2), kap * speed + rng.normal(0.0, 0.05)))
    return out


def random_states(pts: np.ndarray, rng: np.random.Generator, n: int) -> list[ref.State]:
    """n independent states anywhere near the path: offset σ 1.5 m, heading error σ 0.3 rad,
    any speed up to 50 m/s (meant to be run each from a fresh context)."""
    out = []
    for _ in range(n):
        x, y, th, kap = pts[rng.integers(len(pts))]
        off = rng.normal(0.0, 1.5)
        vx = rng.uniform(0.0, 50.0)
        out.append(ref.quantise_state(x - math.sin(th) * off, y + math.cos(th) * off,
                                      th + rng.normal(0.0, 0.3), vx, rng.normal(0.0, 0.5),
                                      kap * vx + rng.normal(0.0, 0.2)))
    return out


def unambiguous(traj: ref.Trajectory, pred_xy: tuple[float, float], rel: float = 1e-4) -> bool:
    """True when the nearest point is clearly nearer than the second nearest (no near-tie that
    float32 or Q rounding could resolve either way)."""
    d2 = np.sort(ref.squared_distances(traj.points, *pred_xy))
    return bool(d2[1] - d2[0] > rel * (1.0 + d2[0]))
