"""A float64 reference of the controller's six modules, the oracle the C core is tested against.

Written from the equations of the core issue (README "The algorithm"), not from the C: errors,
nearest point, feedforward, output and limits, prediction; the gains come from a callable
(scipy's exact K from latctl.lqr, or a table's interpolated K from latctl.table_file).

Where the algorithm leaves a choice, this mirrors the contract of firmware/core/lat_types.h and
lat_cycle.h so that outputs are comparable:
- the inputs are what the core receives: pose in integer mm in the map frame, the trajectory as
  an integer-mm origin plus float32 local points; `quantise_state`/`Trajectory.from_map` apply
  that rounding, everything after it is float64;
- nearest point: the full search (no window), lowest index wins a tie;
- flags and holds as lat_types.h: BAD_INPUT (non-finite state or dt ≤ 0) and REVERSE (vx < 0)
  and BELOW_ENGAGE (0 ≤ vx < engage speed) hold the last output; the errors are still computed
  when the state is finite; PATH_END when the match is the first or last point; CURV_GUARD when
  1 − κ·e_d < MIN_DENOM (then MIN_DENOM is used); FULL_SEARCH always (this search is full);
- limits: clamp to ±max_steer, then limit the change from the last output to max_steer_rate·dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .vehicle import VehicleFile

# lat_types.h result flags
FLAG_BELOW_ENGAGE = 1 << 0
FLAG_REVERSE = 1 << 1
FLAG_ANGLE_LIMIT = 1 << 2
FLAG_RATE_LIMIT = 1 << 3
FLAG_FULL_SEARCH = 1 << 4
FLAG_PATH_END = 1 << 5
FLAG_CURV_GUARD = 1 << 6
FLAG_BAD_INPUT = 1 << 7
HOLD_FLAGS = FLAG_BELOW_ENGAGE | FLAG_REVERSE | FLAG_BAD_INPUT

MIN_DENOM = 0.1  # smallest 1 − κ·e_d used for ṡ (lat_errors.h)

GainFn = Callable[[float], np.ndarray]


def wrap(angle: float) -> float:
    """Angle wrapped to (−π, π]."""
    r = math.remainder(angle, 2 * math.pi)  # [−π, π]
    return math.pi if r == -math.pi else r


@dataclass(frozen=True)
class Trajectory:
    """What the core sees: an integer-mm origin and (N, 4) local points (float32 values)."""

    origin_x_mm: int
    origin_y_mm: int
    points: np.ndarray  # (N, 4) float64 holding float32-representable x, y, theta, kappa

    @classmethod
    def from_map(cls, map_points: np.ndarray) -> "Trajectory":
        """The project's rule: origin = first point rounded to the nearest mm; points stored as
        float32 of (x − origin), θ and κ as float32."""
        mp = np.asarray(map_points, dtype=float)
        ox = int(round(mp[0, 0] * 1000.0))
        oy = int(round(mp[0, 1] * 1000.0))
        pts = np.column_stack([mp[:, 0] - ox / 1000.0, mp[:, 1] - oy / 1000.0, mp[:, 2], mp[:, 3]])
        return cls(ox, oy, pts.astype(np.float32).astype(float))


@dataclass(frozen=True)
class State:
    """One sample as the core receives it: mm pose in the map frame, float32 everything else."""

    x_mm: int
    y_mm: int
    phi: float
    vx: float
    vy: float
    yaw_rate: float


def quantise_state(x: float, y: float, phi: float, vx: float, vy: float,
                   yaw_rate: float) -> State:
    """Map metres → mm (nearest), the rest → float32 values, as a CAN decoder would deliver."""
    f = lambda v: float(np.float32(v))  # noqa: E731
    return State(int(round(x * 1000.0)), int(round(y * 1000.0)), f(phi), f(vx), f(vy),
                 f(yaw_rate))


@dataclass
class Context:
    """What persists between cycles (the reference needs only the last output)."""

    last_delta: float = 0.0


@dataclass
class Result:
    delta: float = 0.0
    delta_unlimited: float = 0.0
    delta_ff: float = 0.0
    e: np.ndarray = field(default_factory=lambda: np.zeros(4))  # e_d, ė_d, e_φ, ė_φ
    e_s: float = 0.0
    k_r: float = 0.0
    k: np.ndarray = field(default_factory=lambda: np.zeros(4))
    pred: tuple[float, float, float] = (0.0, 0.0, 0.0)  # local x, y, φ (φ not wrapped)
    match_index: int = 0
    flags: int = 0


def predict(x: float, y: float, phi: float, vx: float, vy: float, yaw_rate: float,
            t_s: float) -> tuple[float, float, float]:
    """Module 6: constant-velocity pose after t_s (t_s ≤ 0: the pose itself)."""
    if not t_s > 0:
        return x, y, phi
    c, s = math.cos(phi), math.sin(phi)
    return (x + vx * t_s * c - vy * t_s * s, y + vy * t_s * c + vx * t_s * s,
            phi + yaw_rate * t_s)


def squared_distances(points: np.ndarray, x: float, y: float) -> np.ndarray:
    return (x - points[:, 0]) ** 2 + (y - points[:, 1]) ** 2


def nearest(points: np.ndarray, x: float, y: float) -> int:
    """Module 3a: index of the nearest point, full search, lowest index on a tie."""
    return int(np.argmin(squared_distances(points, x, y)))  # argmin returns the first minimum


def errors(point: np.ndarray, x: float, y: float, phi: float, vx: float, vy: float,
           yaw_rate: float, theta_ref: str) -> tuple[np.ndarray, float, bool]:
    """Module 3b: (e = [e_d, ė_d, e_φ, ė_φ], e_s, curvature guard acted) at one point."""
    xr, yr, th, kap = (float(v) for v in point)
    c, s = math.cos(th), math.sin(th)
    dx, dy = x - xr, y - yr
    e_d = -s * dx + c * dy
    e_s = c * dx + s * dy
    theta_r = th + kap * e_s if theta_ref == "seed" else th
    he = wrap(phi - theta_r)
    e_d_dot = vy * math.cos(he) + vx * math.sin(he)
    denom = 1.0 - kap * e_d
    guarded = denom < MIN_DENOM
    if guarded:
        denom = MIN_DENOM
    s_dot = (vx * math.cos(he) - vy * math.sin(he)) / denom
    return np.array([e_d, e_d_dot, he, yaw_rate - kap * s_dot]), e_s, guarded


def feedforward(vf: VehicleFile, vx: float, k_r: float, k: np.ndarray) -> float:
    """Module 4: δ_f = k_r·[a + b − b·k3 − (m·vx²/(a+b))·(b/Cf + (a/Cr)·k3 − a/Cr)]."""
    ch = vf.chassis
    L = ch.a + ch.b
    k3 = float(k[2])
    return k_r * (L - ch.b * k3
                  - (ch.m * vx * vx / L) * (ch.b / ch.cf + (ch.a / ch.cr) * k3 - ch.a / ch.cr))


def limit(delta: float, last: float, max_steer: float, max_rate: float,
          dt: float) -> tuple[float, int]:
    """Module 5b: clamp to ±max_steer, then the change from `last` to ±max_rate·dt."""
    flags = 0
    if abs(delta) > max_steer:
        delta = math.copysign(max_steer, delta)
        flags |= FLAG_ANGLE_LIMIT
    step = max_rate * dt
    if delta > last + step:
        delta, flags = last + step, flags | FLAG_RATE_LIMIT
    elif delta < last - step:
        delta, flags = last - step, flags | FLAG_RATE_LIMIT
    return delta, flags


def cycle(ctx: Context, vf: VehicleFile, gain_fn: GainFn, traj: Trajectory, st: State,
          dt: float, use_feedforward: bool = True, force_index: int | None = None) -> Result:
    """One control cycle: predict → nearest → errors → K(vx) → feedforward → output → limits.
    use_feedforward=False drops δ_f (to show what it is for; the core always applies it);
    force_index evaluates at that point instead of the nearest (to compare with a float32
    search that picked the other of two points at equal distance)."""
    res = Result(delta=ctx.last_delta)
    if not all(math.isfinite(v) for v in (st.phi, st.vx, st.vy, st.yaw_rate)):
        res.flags = FLAG_BAD_INPUT
        return res
    x = (st.x_mm - traj.origin_x_mm) / 1000.0
    y = (st.y_mm - traj.origin_y_mm) / 1000.0
    px, py, pphi = predict(x, y, st.phi, st.vx, st.vy, st.yaw_rate, vf.preview_time)
    res.pred = (px, py, pphi)
    i = nearest(traj.points, px, py) if force_index is None else force_index
    flags = FLAG_FULL_SEARCH
    if i in (0, len(traj.points) - 1):
        flags |= FLAG_PATH_END
    res.match_index = i
    res.e, res.e_s, guarded = errors(traj.points[i], px, py, pphi, st.vx, st.vy, st.yaw_rate,
                                     vf.theta_ref)
    if guarded:
        flags |= FLAG_CURV_GUARD
    res.k_r = float(traj.points[i, 3])
    res.k = np.asarray(gain_fn(st.vx), dtype=float)
    res.delta_ff = feedforward(vf, st.vx, res.k_r, res.k) if use_feedforward else 0.0
    res.delta_unlimited = res.delta_ff - float(res.k @ res.e)
    if not (math.isfinite(dt) and dt > 0) or not np.all(np.isfinite(res.e)):
        flags |= FLAG_BAD_INPUT
    if st.vx < 0:
        flags |= FLAG_REVERSE
    elif st.vx < vf.engage_speed:
        flags |= FLAG_BELOW_ENGAGE
    if not flags & HOLD_FLAGS:
        res.delta, lim = limit(res.delta_unlimited, ctx.last_delta, vf.max_steer,
                               vf.max_steer_rate, dt)
        flags |= lim
        ctx.last_delta = res.delta
    res.flags = flags
    return res
