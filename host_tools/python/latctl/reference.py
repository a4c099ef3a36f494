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

The dare-actuator law (vehicle file method "dare-actuator") is written from the v2 design spec's
run-time equations (not from firmware/core): steady-state targets of the linear model on a
circle (e_φ_ss from κ at the matched point, δ_ss from κ walked ahead vx·(delay + lag) plus the
car's own lead, response_lead, along the path), the augmented state x̃ = [clamp(e_d)·α, ė_d·α, (e_φ − e_φ_ss)·α, ė_φ·α, δ̂ − δ_ss,
c − δ_ss], Δu = −K·x̃ limited to ±max_steer_rate·dt, u = clamp(c_0 + Δu, ±max_steer), and the
exact ZOH road-wheel model δ̂' = φ·δ̂ + g0·u[k−m] + g1·u[k−m−1], whose coefficients this module
computes itself from the delay and lag (the C core reads them from the table header).
Prediction is on the arc of constant yaw rate, integrated here as a complex exponential.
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
MAX_DELAY_STATES = 16  # commands the history keeps (lat_types.h)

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
    """What persists between cycles: the last output, the commands sent (newest first), the
    road-wheel angle estimate; blend and measured angle are set by the caller per cycle."""

    last_delta: float = 0.0
    hist: list[float] = field(default_factory=lambda: [0.0] * MAX_DELAY_STATES)
    act_pred: float = 0.0   # the model's δ for the next cycle
    act_delta: float = 0.0  # δ̂ the last cycle used
    blend: float = 1.0      # the caller's, per cycle
    measured: float | None = None  # the caller's: a fresh measured road-wheel angle, rad


def hold(ctx: Context, angle: float) -> None:
    """Not steering: the held angle is the last output, every past command and the estimate."""
    ctx.last_delta = angle
    ctx.hist = [angle] * MAX_DELAY_STATES
    ctx.act_pred = ctx.act_delta = angle


@dataclass(frozen=True)
class ActuatorModel:
    """δ[k+1] = φ·δ[k] + g0·u[k−m] + g1·u[k−m−1]: a first-order lag τ behind a transport delay
    D = m·ts + θ, discretised exactly at ts (u[k] drives the lag from k·ts + D on)."""

    phi: float
    g0: float
    g1: float
    m: int
    delay: float
    lag: float

    @classmethod
    def of(cls, delay: float, lag: float, ts: float) -> "ActuatorModel":
        m = int(math.floor(delay / ts + 1e-9))  # a delay of whole periods is m of them
        theta = max(delay - m * ts, 0.0)
        if theta < 1e-9 * ts:
            theta = 0.0
        # within one period the lag is driven by u[k−m−1] for θ, then by u[k−m] for ts − θ
        e_new = math.exp(-(ts - theta) / lag)
        return cls(math.exp(-ts / lag), 1.0 - e_new, e_new * (1.0 - math.exp(-theta / lag)),
                   m, delay, lag)

    def next(self, delta: float, u: float, hist: list[float]) -> float:
        def ago(j: int) -> float:  # u[k−j]; j = 0 is this cycle's command
            return u if j == 0 else (hist[j - 1] if j <= len(hist) else 0.0)
        return self.phi * delta + self.g0 * ago(self.m) + self.g1 * ago(self.m + 1)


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
    preview_index: int = 0  # the point δ_ff's curvature came from
    e_phi_ss: float = 0.0
    act_pred: float = 0.0   # this cycle's δ as predicted last cycle
    act_delta: float = 0.0  # δ̂ used this cycle
    flags: int = 0


def predict(x: float, y: float, phi: float, vx: float, vy: float, yaw_rate: float,
            t_s: float) -> tuple[float, float, float]:
    """Module 6: the pose after t_s at constant body velocities and yaw rate (t_s ≤ 0: the pose
    itself). The map velocity is (vx + i·vy)·e^{i(φ + ω·s)}, so the displacement is
    (vx + i·vy)·e^{iφ}·(e^{iωt} − 1)/(iω), or (vx + i·vy)·e^{iφ}·t at ω = 0."""
    if not t_s > 0:
        return x, y, phi
    w = yaw_rate
    if abs(w * t_s) < 1e-6:  # (e^{iωt} − 1)/(iω) = t·(1 + iωt/2 + O((ωt)²)): 1e-12 relative
        factor = t_s * complex(1.0, w * t_s / 2.0)
    else:
        factor = (complex(math.cos(w * t_s), math.sin(w * t_s)) - 1.0) / complex(0.0, w)
    d = complex(vx, vy) * complex(math.cos(phi), math.sin(phi)) * factor
    return x + d.real, y + d.imag, phi + w * t_s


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


def steady_state(vf: VehicleFile, vx: float, kappa: float) -> tuple[float, float]:
    """(δ_ss, e_φ_ss) of the linear model driving a circle of curvature κ at vx:
    φ̇ = vx·κ, vy = b·φ̇ + vx·(m·vx·φ̇·a/L)/cr, δ_ss = (vy + a·φ̇)/vx − (m·vx·φ̇·b/L)/cf,
    e_φ_ss = −vy/vx (at vx = 0 their limits κ·L and −κ·b)."""
    ch = vf.chassis
    L = ch.a + ch.b
    if vx == 0.0:
        return kappa * L, -kappa * ch.b
    w = vx * kappa
    vy = ch.b * w + vx * (ch.m * vx * w * ch.a / L) / ch.cr
    return (vy + ch.a * w) / vx - (ch.m * vx * w * ch.b / L) / ch.cf, -vy / vx


LEAD_MIN_FRACTION = 0.36  # lat_target.h: 1 + K·vx²/L at or below which there is no lead


def response_lead(vf: VehicleFile, vx: float) -> float:
    """The car's own lead, m (lat_target.h): vx times the low-frequency group delay d1/d0 − b/vx
    of its lateral acceleration behind δ, a_y/δ = Cf·(Iz s² + b·Cr·L/vx s + Cr·L)/(m·Iz s² +
    d1 s + d0); 0 where that is negative and for an oversteering car once d0 has fallen to
    LEAD_MIN_FRACTION of its neutral value Cf·Cr·L²/vx² (0.8× its critical speed)."""
    ch = vf.chassis
    if vx == 0.0:
        return 0.0
    cf, cr, L = -ch.cf, -ch.cr, ch.a + ch.b
    neutral = cf * cr * L * L / (vx * vx)
    d0 = neutral - ch.m * (ch.a * cf - ch.b * cr)
    d1 = (ch.m * (ch.a ** 2 * cf + ch.b ** 2 * cr) + ch.iz * (cf + cr)) / vx
    if d0 <= LEAD_MIN_FRACTION * neutral:
        return 0.0
    return max(vx * d1 / d0 - ch.b, 0.0)


def walk_ahead(points: np.ndarray, start: int, distance: float) -> int:
    """The first point at a path (chord) distance ≥ `distance` ahead of `start`, or the last."""
    j, walked = start, 0.0
    while j + 1 < len(points) and walked < distance:
        walked += math.hypot(points[j + 1, 0] - points[j, 0], points[j + 1, 1] - points[j, 1])
        j += 1
    return j


def limit_increment(du: float, c0: float, max_steer: float, max_rate: float,
                    dt: float) -> tuple[float, int]:
    """The dare-actuator limits: Δu to ±max_rate·dt, then c0 + Δu to ±max_steer."""
    flags = 0
    step = max_rate * dt
    if abs(du) > step:
        du, flags = math.copysign(step, du), flags | FLAG_RATE_LIMIT
    u = c0 + du
    if abs(u) > max_steer:
        u, flags = math.copysign(max_steer, u), flags | FLAG_ANGLE_LIMIT
    return u, flags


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
          dt: float, use_feedforward: bool = True, force_index: int | None = None,
          actuator: ActuatorModel | None = None, force_preview: int | None = None) -> Result:
    """One control cycle: predict → nearest → errors → K(vx) → the law of vf.method → limits →
    command history and actuator estimate.
    use_feedforward=False drops δ_f (to show what it is for; the core always applies it);
    force_index evaluates at that point instead of the nearest (to compare with a float32
    search that picked the other of two points at equal distance), force_preview likewise for
    the curvature preview point. actuator: the road-wheel model of the dare-actuator law
    (default: ActuatorModel.of the vehicle file's actuator_delay, actuator_lag and ts)."""
    res = Result(delta=ctx.last_delta, act_pred=ctx.act_pred, act_delta=ctx.act_pred)
    if not all(math.isfinite(v) for v in (st.phi, st.vx, st.vy, st.yaw_rate)):
        res.flags = FLAG_BAD_INPUT
        return res
    augmented = vf.method == "dare-actuator"
    act = None
    if augmented:
        act = actuator or ActuatorModel.of(vf.actuator_delay, vf.actuator_lag,  # type: ignore[attr-defined]
                                           vf.ts)
    x = (st.x_mm - traj.origin_x_mm) / 1000.0
    y = (st.y_mm - traj.origin_y_mm) / 1000.0
    px, py, pphi = predict(x, y, st.phi, st.vx, st.vy, st.yaw_rate, vf.preview_time)
    res.pred = (px, py, pphi)
    i = nearest(traj.points, px, py) if force_index is None else force_index
    flags = FLAG_FULL_SEARCH
    if i in (0, len(traj.points) - 1):
        flags |= FLAG_PATH_END
    res.match_index = res.preview_index = i
    res.e, res.e_s, guarded = errors(traj.points[i], px, py, pphi, st.vx, st.vy, st.yaw_rate,
                                     vf.theta_ref)
    if guarded:
        flags |= FLAG_CURV_GUARD
    res.k_r = float(traj.points[i, 3])
    res.k = np.asarray(gain_fn(st.vx), dtype=float)
    measured_bad = ctx.measured is not None and not math.isfinite(ctx.measured)
    dhat = ctx.measured if ctx.measured is not None and not measured_bad else ctx.act_pred
    res.act_delta = dhat
    du = 0.0
    if act is not None:
        j = (walk_ahead(traj.points, i, st.vx * (act.delay + act.lag) + response_lead(vf, st.vx))
             if force_preview is None else force_preview)
        res.preview_index = j
        res.delta_ff, _ = steady_state(vf, st.vx, float(traj.points[j, 3]))
        _, res.e_phi_ss = steady_state(vf, st.vx, res.k_r)
        alpha = min(max(ctx.blend, 0.0), 1.0)
        emax = vf.max_feedback_lat_error  # type: ignore[attr-defined]
        n_delay = len(res.k) - 5
        xt = np.concatenate([
            [min(max(res.e[0], -emax), emax) * alpha, res.e[1] * alpha,
             (res.e[2] - res.e_phi_ss) * alpha, res.e[3] * alpha, dhat - res.delta_ff],
            np.asarray(ctx.hist[:n_delay]) - res.delta_ff])
        du = -float(res.k @ xt)
        res.delta_unlimited = ctx.last_delta + du
    else:
        res.delta_ff = feedforward(vf, st.vx, res.k_r, res.k) if use_feedforward else 0.0
        res.delta_unlimited = res.delta_ff - float(res.k @ res.e)
    if (not (math.isfinite(dt) and dt > 0) or not np.all(np.isfinite(res.e)) or measured_bad
            or not math.isfinite(res.delta_unlimited) or (augmented and math.isnan(ctx.blend))):
        flags |= FLAG_BAD_INPUT
    if st.vx < 0:
        flags |= FLAG_REVERSE
    elif st.vx < vf.engage_speed:
        flags |= FLAG_BELOW_ENGAGE
    if not flags & HOLD_FLAGS:
        if augmented:
            res.delta, lim = limit_increment(du, ctx.last_delta, vf.max_steer,
                                             vf.max_steer_rate, dt)
        else:
            res.delta, lim = limit(res.delta_unlimited, ctx.last_delta, vf.max_steer,
                                   vf.max_steer_rate, dt)
        flags |= lim
    # what was sent, held or not, is history; without an actuator model δ̂ follows it
    ctx.act_pred = act.next(dhat, res.delta, ctx.hist) if act is not None else res.delta
    ctx.act_delta = dhat
    ctx.hist = [res.delta] + ctx.hist[:-1]
    ctx.last_delta = res.delta
    res.flags = flags
    return res
