"""What a scenario is: a path, a speed profile, a start pose, pass criteria, and optionally the
faults it injects and the reaction it expects.

A scenario is one module in this package defining `SCENARIO = Scenario(...)`; the registry
(latctl.scenarios.registry) finds it by itself. Figures are computed against the true vehicle
state of the emulator, not against what latctld reports.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..emulator.canio import Injection
from ..emulator.eps import EpsScript
from ..paths import Path2D

SpeedProfile = Callable[[float], float]


def constant(v_m_s: float) -> SpeedProfile:
    return lambda t: v_m_s


def ramp(v0_m_s: float, v1_m_s: float, t0_s: float, t1_s: float) -> SpeedProfile:
    """v0 until t0, linear to v1 at t1, v1 after."""
    def v(t: float) -> float:
        u = min(max((t - t0_s) / (t1_s - t0_s), 0.0), 1.0)
        return v0_m_s + u * (v1_m_s - v0_m_s)
    return v


@dataclass(frozen=True)
class Criteria:
    """Pass criteria; None = not checked. Errors are measured from `from_s` on (after the
    scenario's start transient, if it has one); the steady-state bound from `steady_from_s`."""

    max_abs_e_d_m: float | None = None
    rms_e_d_m: float | None = None
    max_abs_e_phi_rad: float | None = None
    max_steer_rate_rad_s: float | None = 0.41  # the actuator's 0.4 rad/s plus quantisation
    from_s: float = 0.0
    steady_from_s: float | None = None
    steady_max_abs_e_d_m: float | None = None
    settle_s: float = 2.0            # the last settle_s seconds must be calm (no oscillation)
    settle_max_abs_e_d_m: float | None = 0.05
    allowed_faults: int = 0          # FAULTS bits that may appear (all others fail the run)
    must_engage: bool = True


@dataclass(frozen=True)
class FaultWindow:
    """Faults injected in the cycles from `first_s` to `last_s` (inclusive, scenario time) and
    the reaction expected: ACTIVE=0 with one of `fault_bits` within `detect_within_cycles`
    cycles of the first injected one, ACTIVE=1 again within `recover_within_s` after the last."""

    first_s: float
    last_s: float
    injection: Injection
    fault_bits: int
    detect_within_cycles: int
    recover_within_s: float
    active_until_detect: bool = False  # must keep steering until the fault is due (the
                                       # last good trajectory stays in use meanwhile)


Event = Callable[["RunContext", int], None]
"""Called at the start of every cycle with the cycle number (the trajectory-fault scenarios
use it to act on the publisher)."""


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    path: Callable[[], Path2D]
    speed: SpeedProfile
    duration_s: float
    criteria: Criteria
    start_offset_m: float = 0.0          # start left of the path's first point, m
    start_heading_rad: float = 0.0       # start heading relative to the path's
    start_cornering: bool = False        # start in the steady turn of the path's first κ (a
                                         # driver steering it; the EPS holds that angle)
    faults: tuple[FaultWindow, ...] = ()
    event: Event | None = None
    expect_no_engage_bits: int = 0       # e.g. TABLE_INVALID: never ACTIVE, this bit shown
    refusal_exit_status: int | None = None  # or: latctld refuses to start with this status
    daemon_table: str | None = None      # "corrupt": start latctld on a corrupted table copy
    realtime_only: bool = False          # needs the timer trigger (a stream stops entirely)
    realtime_hz: float | None = None     # its own real-time rate (None: the runner's)
    offline_ok: bool = True              # meaningful with the in-process reference controller
    origin: tuple[float, float] = (1200.0, -800.0)  # map position of the path's start, m
    eps: EpsScript | None = None         # the EPS, driver, ENGAGE and pose as reported
                                         # (emulator/eps.py); None: ideal EPS, hands off, ENGAGE=1
    vehicle: str | None = None           # a profile in tables/ (e.g. "sedan-track.toml"):
                                         # its keys that differ from sedan.toml (no table key)
                                         # set in the run's file; None: the run's file as is

    def injector(self) -> Callable[[int, float], Injection] | None:
        if not self.faults:
            return None
        windows = self.faults

        def inj(k: int, t: float) -> Injection:
            for w in windows:
                if w.first_s - 1e-9 <= t <= w.last_s + 1e-9:
                    return w.injection
            return Injection()
        return inj


@dataclass
class RunContext:
    """What an Event may act on (filled by the runner)."""

    traj_name: str
    map_points: np.ndarray
    publish: Callable[[], None]            # a fresh publish (new seq), as a planner's
    kill_writer_mid_write: Callable[[], None]  # a writer process SIGKILLed with seq left odd
    stop_heartbeat: Callable[[], None]     # the runner republishes every HEARTBEAT_CYCLES...
    resume_heartbeat: Callable[[], None]   # ...unless stopped
    notes: dict[str, float] = field(default_factory=dict)


# FAULTS bits (dbc/latctl.dbc VAL_ table)
TABLE_INVALID, SPEED_TIMEOUT, YAW_RATE_TIMEOUT, POSE_TIMEOUT = 1 << 0, 1 << 1, 1 << 2, 1 << 3
CHECKSUM_ERROR, COUNTER_ERROR, RANGE_ERROR, TRAJ_INVALID = 1 << 4, 1 << 5, 1 << 6, 1 << 7
TRAJ_STALE, NO_TRAJ = 1 << 8, 1 << 9

# The track profile: the default sedan with a wider safety envelope (and engaging from further
# off), for the scenarios beyond ISO 11270's 3.59 m/s² / 5 m/s³ (tables/sedan-track.toml)
TRACK_PROFILE = "sedan-track.toml"

FAULT_SPEED_M_S = 15.0
ENGAGE_HOLD_S = 0.5       # latctld's default --engage-hold-ms 500
TRAJ_STALE_S = 1.0        # latctld's default --traj-stale-ms 1000
RECOVER_S = ENGAGE_HOLD_S + 0.15  # the hold plus a counter/timeout resync


def clothoid(length: float, kappa1: float, ds: float = 0.5) -> Path2D:
    """A transition from the origin heading +x: κ rises linearly from 0 to kappa1 over
    `length` (the way roads enter a bend; its lateral jerk at speed v is v³·kappa1/length)."""
    s = np.linspace(0.0, length, int(round(length / ds)) + 1)
    kappa = kappa1 * s / length
    theta = 0.5 * kappa1 * s * s / length
    # the position by the trapezoid rule on a fine grid (exact enough at 0.05 m)
    fine = np.linspace(0.0, length, 20 * (len(s) - 1) + 1)
    th = 0.5 * kappa1 * fine * fine / length
    dx, dy = np.cos(th), np.sin(th)
    h = fine[1] - fine[0]
    x = np.concatenate([[0.0], np.cumsum(0.5 * h * (dx[1:] + dx[:-1]))])[::20]
    y = np.concatenate([[0.0], np.cumsum(0.5 * h * (dy[1:] + dy[:-1]))])[::20]
    return Path2D(x, y, theta, kappa)


def fault_course() -> Path2D:
    """Where the fault scenarios drive: a short straight, then a gentle left bend (R = 150 m,
    1.5 m/s² at 15 m/s) entered over a 15 m clothoid (1.5 m/s³, within ISO 11270's jerk, as a
    road would) from 0.7 s on, so a held or wild steering angle shows in the lateral error
    (94 m of bend: 6 s at 15 m/s)."""
    from .. import paths
    return join(paths.straight(10.0), clothoid(15.0, 1.0 / 150.0),
                paths.circle(150.0, turns=0.1))


def highway_dlc(kmh: float, duration_s: float) -> Scenario:
    """The highway double lane change (3.5 m, transitions sized for 3 m/s²) at `kmh`, within
    the issue's 0.10 m."""
    from .. import paths
    v = kmh / 3.6
    return Scenario(
        name=f"highway-dlc-{kmh:g}",
        description=f"highway double lane change, 3.5 m, 3 m/s2 peak, at {kmh:g} km/h",
        path=lambda: paths.highway_double_lane_change(speed=v, peak_accel=3.0, lane_length=80.0,
                                                      straight_length=60.0),
        speed=constant(v),
        duration_s=duration_s,
        criteria=Criteria(max_abs_e_d_m=0.10),
        vehicle=TRACK_PROFILE,  # its 3 m/s² transitions need 7 m/s³ of lateral jerk
    )


def trajectory_outage(name: str, description: str, kill_writer: bool) -> Scenario:
    """The planner stops publishing at 1.5 s (its last heartbeat was at 1.4 s), optionally
    killing a writer in the middle of a write, and is back at 3 s. latctld must keep steering
    on the last good trajectory until it is 1 s old, then show TRAJ_STALE with ACTIVE=0, and
    engage again after the fresh publish."""
    stop_s, back_s, last_publish_s = 1.5, 3.0, 1.4  # the runner republishes every 0.2 s

    def event(ctx: RunContext, k: int) -> None:
        if k == round(stop_s * 100):
            ctx.stop_heartbeat()
            if kill_writer:
                ctx.kill_writer_mid_write()
        elif k == round(back_s * 100):
            ctx.publish()
            ctx.resume_heartbeat()

    return Scenario(
        name=name, description=description, path=fault_course,
        speed=constant(FAULT_SPEED_M_S), duration_s=4.5, event=event,
        faults=(FaultWindow(stop_s, back_s, Injection(), TRAJ_STALE,
                            round((last_publish_s + TRAJ_STALE_S - stop_s) * 100) + 2,
                            RECOVER_S, active_until_detect=True),),
        criteria=Criteria(max_abs_e_d_m=0.3, settle_s=0.5,  # a torn write is also rejected
                          allowed_faults=TRAJ_STALE | (TRAJ_INVALID if kill_writer else 0)),
        offline_ok=False,
    )


def join(*pieces: Path2D) -> Path2D:
    """Paths end to start: each piece (starting at its origin heading +x, as every path of
    latctl.paths does) is moved to the end pose of the previous one; the duplicate joint
    point is dropped."""
    out = pieces[0]
    for p in pieces[1:]:
        q = p.moved(float(out.x[-1]), float(out.y[-1]), float(out.theta[-1]))
        out = Path2D(np.concatenate([out.x, q.x[1:]]), np.concatenate([out.y, q.y[1:]]),
                     np.concatenate([out.theta, q.theta[1:]]),
                     np.concatenate([out.kappa, q.kappa[1:]]))
    return out
