"""Drive the emulated vehicle against a controller, cycle by cycle, and record what happened.

Two clocks:
- lock-step: send a sample, wait for latctld's answer to it (`latctld --trigger frame`),
  apply it, advance the vehicle by one period. Deterministic and as fast as the two processes
  can exchange frames, however slow the machine.
- real time: samples go out on a 100 Hz wall-clock schedule and replies are applied when they
  arrive (the vehicle is integrated up to each reply's arrival time), like a car on a bus.

A controller is anything with `exchange(meas, inj, t_s) -> Answer | None` (lock-step); the CAN
one is `CanController`; tests and the offline tuner may use an in-process one.
"""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .canio import NO_INJECTION, OUTPUTS, Injection, Reply, VehicleBus
from .plant import Plant
from .sensors import Measurement

Injector = Callable[[int, float], Injection]
"""Cycle number and time → the faults to inject in that cycle."""

Watch = Callable[[Plant, Measurement], "str | None"]
"""Called with the vehicle and what it is about to report, before every sample: a sentence
(why the run cannot go on: the car diverged, a signal left its DBC range) stops the run there,
None lets it go on."""


@dataclass(frozen=True)
class Answer:
    """What the controller said in one cycle (STEERING_CMD, LATCTL_STATUS and
    LATCTL_ENGAGE_STATUS)."""

    steer_rad: float
    active: bool
    state: int = -1
    faults: int = 0
    lat_error_m: float = float("nan")
    heading_error_rad: float = float("nan")
    frames_ok: bool = True  # every output frame had a good CRC and counter
    reason: int = -1        # INACTIVE_REASON (−1: no LATCTL_ENGAGE_STATUS came)
    clamp: bool = False     # ENVELOPE_CLAMP
    clamp_count: int = 0    # ENVELOPE_CLAMP_COUNT


class Controller(Protocol):
    def exchange(self, meas: Measurement, inj: Injection, t_s: float) -> Answer | None: ...


COLUMNS = ("t", "x", "y", "phi", "vx", "vy", "yaw_rate", "delta_cmd", "active", "delta",
           "state", "faults", "lat_error", "heading_error", "answered", "frames_ok",
           "injected", "late_s", "reason", "clamp", "clamp_count", "torque")


@dataclass
class Recording:
    """One row per cycle; columns as in COLUMNS (answered/active/frames_ok/injected 0 or 1;
    state −1 when no LATCTL_STATUS came)."""

    rows: list[tuple[float, ...]] = field(default_factory=list)
    late_ticks: int = 0  # real time: samples sent more than half a period late
    # every STEERING_CMD in arrival order: (cycle, STEER_ANGLE, ACTIVE); in real time a tick
    # may see two of them, and the "no wild frame" check must compare frames, not rows
    commands: list[tuple[int, float, bool]] = field(default_factory=list)
    stopped: str | None = None  # the watch's reason, with the time, when it stopped the run

    def add(self, t: float, plant: Plant, ans: Answer | None, inj: Injection,
            last: Answer, late_s: float = 0.0) -> None:
        s = plant.state
        a = ans if ans is not None else last
        self.rows.append((t, s.x_m, s.y_m, s.phi_rad, s.vx_m_s, s.vy_m_s, s.yaw_rate_rad_s,
                          a.steer_rad, float(a.active), plant.delta_rad, float(a.state),
                          float(a.faults), a.lat_error_m, a.heading_error_rad,
                          float(ans is not None), float(a.frames_ok), float(inj.any), late_s,
                          float(a.reason), float(a.clamp), float(a.clamp_count),
                          float(getattr(plant, "driver_torque_nm", 0.0))))

    def array(self) -> dict[str, np.ndarray]:
        data = np.array(self.rows, dtype=float).reshape(-1, len(COLUMNS))
        return {c: data[:, i] for i, c in enumerate(COLUMNS)}


def _answer(cmd: Reply, status: Reply | None, engage: Reply | None = None) -> Answer:
    st = status.signals if status is not None else {}
    en = engage.signals if engage is not None else {}
    ok = cmd.crc_ok and cmd.counter_ok and all(r.crc_ok and r.counter_ok
                                               for r in (status, engage) if r is not None)
    return Answer(steer_rad=float(cmd.signals["STEER_ANGLE"]),
                  active=int(cmd.signals["ACTIVE"]) == 1,
                  state=int(st.get("STATE", -1)), faults=int(st.get("FAULTS", 0)),
                  lat_error_m=float(st.get("LAT_ERROR", float("nan"))),
                  heading_error_rad=float(st.get("HEADING_ERROR", float("nan"))),
                  frames_ok=ok, reason=int(en.get("INACTIVE_REASON", -1)),
                  clamp=int(en.get("ENVELOPE_CLAMP", 0)) == 1,
                  clamp_count=int(en.get("ENVELOPE_CLAMP_COUNT", 0)))


class CanController:
    """latctld over the bus, lock-step: one sample out, its STEERING_CMD, LATCTL_STATUS and
    LATCTL_ENGAGE_STATUS back."""

    def __init__(self, bus: VehicleBus, reply_timeout_s: float = 5.0,
                 no_reply_wait_s: float = 0.1) -> None:
        self.bus = bus
        self.reply_timeout_s = reply_timeout_s
        self.no_reply_wait_s = no_reply_wait_s

    def exchange(self, meas: Measurement, inj: Injection, t_s: float) -> Answer | None:
        self.bus.send_sample(meas, inj)
        # POSE_HEADING closes the sample, valid or not; without it no cycle runs
        closes = "POSE_HEADING" not in inj.drop
        wait = self.reply_timeout_s if closes else self.no_reply_wait_s
        got: dict[str, Reply] = {}
        deadline = time.monotonic() + wait
        while len(got) < len(OUTPUTS):
            r = self.bus.receive(max(0.0, deadline - time.monotonic()))
            if r is None:
                break
            got[r.name] = r
            if r.name == "STEERING_CMD":
                deadline = min(deadline, time.monotonic() + 0.5)  # its status follows at once
        cmd = got.get("STEERING_CMD")
        return (_answer(cmd, got.get("LATCTL_STATUS"), got.get("LATCTL_ENGAGE_STATUS"))
                if cmd is not None else None)


def _stop(rec: Recording, watch: Watch | None, plant: Plant, meas: Measurement, t: float) -> bool:
    why = watch(plant, meas) if watch else None
    if why is not None:
        rec.stopped = f"{why} at t = {t:.2f} s"
    return why is not None


def run_lockstep(plant: Plant, ctl: Controller, duration_s: float, dt_s: float = 0.01,
                 injector: Injector | None = None,
                 progress: Callable[[int, int], None] | None = None,
                 watch: Watch | None = None) -> Recording:
    rec = Recording()
    last = Answer(0.0, False)
    n = int(round(duration_s / dt_s))
    for k in range(n):
        t = k * dt_s
        meas = plant.measure()
        if _stop(rec, watch, plant, meas, t):
            break
        inj = injector(k, t) if injector else NO_INJECTION
        ans = ctl.exchange(meas, inj, t)
        if ans is not None:
            rec.commands.append((k, ans.steer_rad, ans.active))
            if ans.active:
                plant.command(ans.steer_rad)
            last = ans
        rec.add(t, plant, ans, inj, last)
        plant.advance(dt_s)
        if progress and k % 100 == 0:
            progress(k, n)
    return rec


def run_realtime(plant: Plant, bus: VehicleBus, duration_s: float, dt_s: float = 0.01,
                 injector: Injector | None = None, watch: Watch | None = None) -> Recording:
    """Samples every dt_s on the wall clock; the vehicle's time is the wall clock since start.
    The row of a cycle holds the last STEERING_CMD/LATCTL_STATUS received before the next
    tick. A tick that comes late is not made up for: its sample goes out late, as on a
    loaded ECU (`late_ticks` in the caller's notes says how often)."""
    rec = Recording()
    last = Answer(0.0, False)
    t0 = time.monotonic()
    n = int(round(duration_s / dt_s))
    for k in range(n):
        tick = k * dt_s
        lag = tick - plant.t_s
        if lag > 0:
            plant.advance(lag)
        inj = injector(k, tick) if injector else NO_INJECTION
        late_s = time.monotonic() - t0 - tick
        if late_s > 0.5 * dt_s:
            rec.late_ticks += 1
        meas = plant.measure()
        if _stop(rec, watch, plant, meas, tick):
            break
        bus.send_sample(meas, inj)
        cmd: Reply | None = None
        status: Reply | None = None
        engage: Reply | None = None
        while True:
            left = t0 + tick + dt_s - time.monotonic()
            if left <= 0:
                break
            r = bus.receive(left)
            if r is None:
                break
            rx = r.rx_time_s - t0
            if rx > plant.t_s:
                plant.advance(rx - plant.t_s)
            if r.name == "STEERING_CMD":
                cmd = r
                on = int(r.signals["ACTIVE"]) == 1
                rec.commands.append((k, float(r.signals["STEER_ANGLE"]), on))
                if on:
                    plant.command(float(r.signals["STEER_ANGLE"]))
            elif r.name == "LATCTL_STATUS":
                status = r
            else:
                engage = r
        ans = _answer(cmd, status, engage) if cmd is not None else None
        if ans is not None:
            last = ans
        rec.add(tick, plant, ans, inj, last, late_s)
    return rec
