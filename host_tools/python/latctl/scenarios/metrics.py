"""Figures of one run, from the emulator's true vehicle state against the exact path.

e_d is the signed distance (left positive) from the CoG to the path polyline (projection onto
the nearest segment), e_φ the heading minus the segment's heading, both in float64 in the map
frame — independent of latctld's own error computation, which is what is being tested.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..paths import Path2D
from .base import Criteria, Scenario

NEAREST_WINDOW = 200            # points either side of the last match (≥ 100 m at 0.5 m)
REVERSAL_MIN_SWING_RAD = 0.005  # a reversal counts when δ swings back by more than this
REVERSAL_SMOOTH_S = 0.1         # over a 100 ms moving average: the signal quantisation's
                                # one-LSB chatter is not an oscillation of the loop


def path_errors(path: Path2D, x: np.ndarray, y: np.ndarray, phi: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(e_d, e_φ, κ at the projection) for every pose. The nearest point is searched in a
    window ahead of the previous one's (the poses are consecutive; a full search first), so a
    path passing near itself cannot steal the match. numpy only: this also runs in the VM."""
    px, py = path.x, path.y
    n = len(px)
    idx = np.empty(len(x), dtype=int)
    lo, hi = 0, n
    for j, (xj, yj) in enumerate(zip(x, y)):
        i = lo + int(np.argmin((px[lo:hi] - xj) ** 2 + (py[lo:hi] - yj) ** 2))
        idx[j] = i
        lo, hi = max(0, i - NEAREST_WINDOW), min(n, i + NEAREST_WINDOW)
    e_d = np.empty(len(x))
    e_phi = np.empty(len(x))
    kap = np.empty(len(x))
    for j, (i, xj, yj) in enumerate(zip(idx, x, y)):
        best = (math.inf, 0.0, 0.0, 0.0)
        for a in (i - 1, i):  # the two segments around the nearest point
            if a < 0 or a + 1 >= n:
                continue
            sx, sy = px[a + 1] - px[a], py[a + 1] - py[a]
            L2 = sx * sx + sy * sy
            u = min(max(((xj - px[a]) * sx + (yj - py[a]) * sy) / L2, 0.0), 1.0)
            dx, dy = xj - (px[a] + u * sx), yj - (py[a] + u * sy)
            dist = math.hypot(dx, dy)
            if dist < best[0]:
                chord = math.atan2(sy, sx)
                side = math.copysign(1.0, -math.sin(chord) * dx + math.cos(chord) * dy)
                # the path's own heading, interpolated: a chord's heading is piecewise
                # constant and would add a sawtooth of half the heading change per point
                dth = math.remainder(path.theta[a + 1] - path.theta[a], 2 * math.pi)
                k = path.kappa[a] + u * (path.kappa[a + 1] - path.kappa[a])
                best = (dist, side * dist, path.theta[a] + u * dth, k)
        e_d[j] = best[1]
        e_phi[j] = math.remainder(phi[j] - best[2], 2 * math.pi)
        kap[j] = best[3]
    return e_d, e_phi, kap


@dataclass
class Figures:
    max_abs_e_d_m: float
    rms_e_d_m: float
    max_abs_e_phi_rad: float
    max_steer_rate_rad_s: float      # of the commanded angle, while ACTIVE
    max_wheel_rate_rad_s: float      # of the actuator's road-wheel angle
    steady_max_abs_e_d_m: float      # from criteria.steady_from_s (nan when not set)
    settle_max_abs_e_d_m: float      # over the last settle_s seconds
    steering_reversals: int          # swings > 0.005 rad of the 100 ms-averaged commanded δ
    peak_lat_accel_m_s2: float       # path's v²·|κ| at the speeds driven
    engaged_at_s: float              # first ACTIVE=1 (nan: never)
    faults_seen: int                 # OR of every FAULTS word after INIT
    bad_frames: int                  # latctld frames with a wrong CRC or counter
    cycles: int

    def as_dict(self) -> dict:
        return {k: (None if isinstance(v, float) and math.isnan(v) else v)
                for k, v in asdict(self).items()}


def _reversals(delta: np.ndarray) -> int:
    """Direction changes of δ whose swing from the last turning point exceeds
    REVERSAL_MIN_SWING_RAD (a hysteresis counter: small ripple does not count)."""
    count, direction = 0, 0
    extreme = float(delta[0]) if len(delta) else 0.0
    for d in delta:
        if direction >= 0 and d < extreme - REVERSAL_MIN_SWING_RAD:
            count += direction > 0
            direction, extreme = -1, d
        elif direction <= 0 and d > extreme + REVERSAL_MIN_SWING_RAD:
            count += direction < 0
            direction, extreme = 1, d
        elif (direction > 0 and d > extreme) or (direction < 0 and d < extreme):
            extreme = d
    return int(count)


def figures(sc: Scenario, path: Path2D, rec: dict[str, np.ndarray]
            ) -> tuple[Figures, np.ndarray, np.ndarray]:
    """Figures, and the e_d and e_φ series (for the plot). The cycle time is the recording's."""
    c = sc.criteria
    t = rec["t"]
    dt_s = float(np.median(np.diff(t))) if len(t) > 1 else 0.01
    if not len(t):  # latctld refused to start: nothing was driven
        nan = float("nan")
        empty = np.zeros(0)
        return Figures(nan, nan, nan, nan, nan, nan, nan, 0, nan, nan, 0, 0, 0), empty, empty
    e_d, e_phi, kap = path_errors(path, rec["x"], rec["y"], rec["phi"])
    win = t >= c.from_s
    active = rec["active"] > 0.5
    cmd_rate = np.diff(rec["delta_cmd"]) / dt_s
    both_active = active[1:] & active[:-1]
    cmd_rate = cmd_rate[both_active]
    wheel_rate = np.diff(rec["delta"]) / dt_s
    n_avg = max(1, round(REVERSAL_SMOOTH_S / dt_s))
    smooth = np.convolve(rec["delta_cmd"], np.ones(n_avg) / n_avg, mode="valid")
    on = active[n_avg - 1:]
    reversals = _reversals(smooth[on]) if on.any() else 0
    steady = (t >= c.steady_from_s) if c.steady_from_s is not None else np.zeros_like(win)
    settle = t >= t[-1] - c.settle_s
    past_init = rec["state"] != 0  # INIT names the streams it still waits for: not faults
    amax = lambda v: float(np.max(np.abs(v))) if len(v) else 0.0  # noqa: E731
    f = Figures(
        max_abs_e_d_m=amax(e_d[win]),
        rms_e_d_m=float(np.sqrt(np.mean(e_d[win] ** 2))),
        max_abs_e_phi_rad=amax(e_phi[win]),
        max_steer_rate_rad_s=amax(cmd_rate),
        max_wheel_rate_rad_s=amax(wheel_rate),
        steady_max_abs_e_d_m=amax(e_d[steady]) if steady.any() else float("nan"),
        settle_max_abs_e_d_m=amax(e_d[settle]),
        steering_reversals=reversals,
        peak_lat_accel_m_s2=amax(rec["vx"] ** 2 * kap),
        engaged_at_s=float(t[np.argmax(active)]) if active.any() else float("nan"),
        faults_seen=int(np.bitwise_or.reduce(rec["faults"][past_init].astype(np.int64), initial=0)),
        bad_frames=int(np.count_nonzero(rec["frames_ok"] < 0.5)),
        cycles=len(t),
    )
    return f, e_d, e_phi


def check(c: Criteria, f: Figures) -> list[str]:
    """The failed criteria, as sentences (empty: passed)."""
    fails: list[str] = []
    if not f.cycles:  # nothing driven (latctld refused to start): the fault check decides
        return fails

    def bound(name: str, value: float, limit: float | None) -> None:
        if limit is not None and not value <= limit:
            fails.append(f"{name} = {value:.4g} > {limit:.4g}")

    bound("max|e_d| (m)", f.max_abs_e_d_m, c.max_abs_e_d_m)
    bound("RMS e_d (m)", f.rms_e_d_m, c.rms_e_d_m)
    bound("max|e_phi| (rad)", f.max_abs_e_phi_rad, c.max_abs_e_phi_rad)
    bound("max|steer rate| (rad/s)", f.max_steer_rate_rad_s, c.max_steer_rate_rad_s)
    if c.steady_from_s is not None:
        bound("steady max|e_d| (m)", f.steady_max_abs_e_d_m, c.steady_max_abs_e_d_m)
    bound(f"max|e_d| in the last {c.settle_s:g} s (m)", f.settle_max_abs_e_d_m,
          c.settle_max_abs_e_d_m)
    unexpected = f.faults_seen & ~c.allowed_faults
    if unexpected:
        fails.append(f"unexpected FAULTS bits 0x{unexpected:04x}")
    if f.cycles and c.must_engage and math.isnan(f.engaged_at_s):
        fails.append("never ACTIVE")
    if f.bad_frames:
        fails.append(f"{f.bad_frames} latctld frames with a bad CRC or counter")
    return fails
